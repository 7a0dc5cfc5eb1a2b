// The fall, said in words over the 3D view: what happened (the server's fall.message: which foot,
// which way, beyond which edge, by how many mm) and a Reset button. The frames carry the walk's
// state (walking, falling, fallen); the words come with the stream's `fall` message, or from
// GET /api/sim when the page arrives after the fall.
import * as api from './api.js';

export class FallNotice {
  // element: the overlay, holding .fall-text and a Reset button; reset(): walks again.
  constructor(element, reset) {
    this.element = element;
    this.text = element.querySelector('.fall-text');
    this.walk = 'walking';
    this.fall = null;  // the fall's fields, once known
    element.querySelector('button').addEventListener('click', () => reset());
  }

  // frame: a `state` message whose walk state is not the last one's.
  show(frame) {
    this.walk = frame.walk;
    this.element.hidden = frame.walk === 'walking';
    if (frame.walk === 'walking') this.fall = null;
    else if (!this.fall) this.readFall();
    this.write();
  }

  // fall: the stream's `fall` message, or GET /api/sim's `fall`.
  fell(fall) {
    this.fall = fall;
    this.write();
  }

  // The words as the walk is: falling (toppling over the sole's edge) or fallen (lying).
  write() {
    if (this.walk === 'walking') return;
    const state = this.walk === 'falling' ? 'BopBop is falling.' : 'BopBop has fallen.';
    this.text.textContent = this.fall ? `${state} ${this.fall.message}.` : state;
  }

  // A page that arrives after the fall missed its message: the simulation's status has it.
  async readFall() {
    try {
      const { fall } = await api.get('/api/sim');
      if (fall && this.walk !== 'walking') this.fell(fall);
    } catch (error) {
      this.text.textContent = `BopBop fell (what happened could not be read: ${error.message}).`;
    }
  }
}
