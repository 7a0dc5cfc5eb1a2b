// The connection indicator in the header: live, connecting, gone and retrying, or failed (the
// server cannot be reached, or its simulation stopped), with the reason.

export class ConnectionIndicator {
  constructor(element) {
    this.element = element;
  }

  show(state, detail) {
    const text = {
      connecting: 'connecting…',
      open: 'live',
      reconnecting: `server gone: retrying in ${((detail ?? 0) / 1000).toFixed(1)} s`,
      failed: detail,
    }[state];
    this.element.dataset.state = state;
    this.element.textContent = text;
  }
}
