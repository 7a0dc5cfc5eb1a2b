// The WebSocket stream (/ws): one dispatcher on the message `type`, and a reconnect with
// exponential backoff and jitter so that many pages do not knock on a restarted server at once.

const FIRST_DELAY = 250;  // ms
const MAX_DELAY = 5000;   // ms

export class StreamClient {
  constructor(url) {
    this.url = url;
    this.handlers = new Map();
    this.statusListeners = [];
    this.delay = FIRST_DELAY;
    this.socket = null;
    this.timer = 0;
  }

  on(type, handler) {
    this.handlers.set(type, handler);
    return this;
  }

  // status(state, detail): state is 'connecting', 'open' or 'reconnecting' (detail: ms to the retry).
  onStatus(listener) {
    this.statusListeners.push(listener);
    return this;
  }

  connect() {
    clearTimeout(this.timer);
    this.status('connecting');
    const socket = new WebSocket(this.url);
    this.socket = socket;
    socket.onopen = () => {
      this.delay = FIRST_DELAY;
      this.status('open');
    };
    socket.onmessage = (event) => this.dispatch(event.data);
    // An error is always followed by a close: the retry is planned there, once.
    socket.onclose = () => {
      if (this.socket !== socket) return;
      this.socket = null;
      const wait = this.delay * (0.8 + 0.4 * Math.random());
      this.delay = Math.min(this.delay * 2, MAX_DELAY);
      this.status('reconnecting', wait);
      this.timer = setTimeout(() => this.connect(), wait);
    };
  }

  // Handlers get the time the message arrived, so that the cost of a frame counts its parsing.
  dispatch(text) {
    const arrived = performance.now();
    let message;
    try {
      message = JSON.parse(text);
    } catch {
      return;  // not ours to draw: a documented binary encoding or garbage; the next frame comes soon
    }
    // Unknown types are skipped: a newer server may announce more than this page knows.
    this.handlers.get(message.type)?.(message, arrived);
  }

  status(state, detail) {
    for (const listener of this.statusListeners) listener(state, detail);
  }
}
