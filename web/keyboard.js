// Single-key shortcuts (docs/web.md). They never fire while a person types in a field, and Space
// and Enter stay with a focused button, so the keyboard shortcuts cannot steal ordinary typing.

const TYPING = new Set(['INPUT', 'SELECT', 'TEXTAREA']);

// actions: {key: () => void}, keys as KeyboardEvent.key in lower case (' ' for Space).
export function bindShortcuts(actions) {
  window.addEventListener('keydown', (event) => {
    if (event.ctrlKey || event.metaKey || event.altKey || event.defaultPrevented) return;
    const target = event.target;
    if (TYPING.has(target.tagName) || target.isContentEditable) return;
    if ((event.key === ' ' || event.key === 'Enter') && target.tagName === 'BUTTON') return;
    if (target.closest?.('dialog')) return;
    const action = actions[event.key.toLowerCase()];
    if (!action) return;
    event.preventDefault();
    action();
  });
}
