// The Live / Analysis tabs, in the WAI-ARIA tabs pattern: click or arrow keys between the tabs.

export class Tabs {
  constructor(tablist, onShow) {
    this.tabs = [...tablist.querySelectorAll('[role="tab"]')];
    this.onShow = onShow;
    for (const tab of this.tabs) tab.addEventListener('click', () => this.show(tab.getAttribute('aria-controls')));
    tablist.addEventListener('keydown', (event) => {
      if (event.key !== 'ArrowLeft' && event.key !== 'ArrowRight') return;
      const i = this.tabs.indexOf(document.activeElement);
      const next = this.tabs[(i + (event.key === 'ArrowRight' ? 1 : this.tabs.length - 1)) % this.tabs.length];
      this.show(next.getAttribute('aria-controls'));
      next.focus();
    });
  }

  show(panelId) {
    for (const tab of this.tabs) {
      const selected = tab.getAttribute('aria-controls') === panelId;
      tab.setAttribute('aria-selected', String(selected));
      tab.tabIndex = selected ? 0 : -1;
      document.getElementById(tab.getAttribute('aria-controls')).hidden = !selected;
    }
    this.onShow(panelId);
  }
}
