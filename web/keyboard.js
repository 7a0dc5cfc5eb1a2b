// Single-key shortcuts (docs/web.md). They never fire while a person types in a field, and Space
// and Enter stay with a button reached by the keyboard, so the shortcuts cannot steal ordinary
// typing. A button that was clicked keeps the focus but not Space: Space pauses, as it does
// everywhere else on the page.

const TYPING = new Set(['INPUT', 'SELECT', 'TEXTAREA']);

// actions: {key: () => void}, keys as KeyboardEvent.key in lower case (' ' for Space).
export function bindShortcuts(actions) {
  // The button that has the focus because it was clicked (not reached by Tab), if any.
  let clicked = null;
  window.addEventListener('pointerdown', (event) => { clicked = event.target.closest?.('button') ?? null; }, true);
  window.addEventListener('focusin', (event) => {
    if (event.target !== clicked) clicked = null;
  });
  window.addEventListener('keydown', (event) => {
    if (event.ctrlKey || event.metaKey || event.altKey || event.defaultPrevented) return;
    const target = event.target;
    if (TYPING.has(target.tagName) || target.isContentEditable) return;
    if ((event.key === ' ' || event.key === 'Enter') && target.tagName === 'BUTTON' && target !== clicked) return;
    if (target.closest?.('dialog')) return;
    const action = actions[event.key.toLowerCase()];
    if (!action) return;
    event.preventDefault();
    action();
  });
}
