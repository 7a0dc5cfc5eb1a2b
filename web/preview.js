// The preview while dragging (docs/web.md "Preview while dragging"): each change of the gait
// form asks the server to solve the candidate (POST /api/solve?client=ID&rate=60, api.md) and
// shows the answer as the ghost in the 3D view and the candidate's summary beside the live one.
// Nothing of the live walk changes: only Apply sends PUT /api/gait.
//
// At most one request is in flight: while one is unanswered, later changes only replace the
// value waiting, and the newest is sent when the answer comes, so a drag never queues work on
// the server. An answer overtaken by a newer request (409 superseded) is dropped; a 429 waits
// its Retry-After and sends the newest value then.
import * as api from './api.js';
import { inPageTerms } from './errors.js';

const RATE = 60;           // samples per second of the ghost: 46 points for a 0.75 s step
const BUSY_WAIT = 1;       // s to wait after a 429 that names no Retry-After

// A random id for this page load: 16 hex digits, within the server's 1 to 64 of A-Z a-z 0-9 _ -.
function randomClient() {
  const bytes = crypto.getRandomValues(new Uint8Array(8));
  return `page-${[...bytes].map((b) => b.toString(16).padStart(2, '0')).join('')}`;
}

// The words shown in the preview's place for a refused candidate; null: nothing to show.
function refusal(error) {
  if (error.status === 422) return `Infeasible, no periodic gait: ${error.message}.`;
  if (error.status === 400) return `Not a gait the server takes: ${inPageTerms(error.message)}.`;
  if (error.status === 401) return 'The preview needs the access token: Apply asks for it.';
  if (error.status === 0) return 'No preview: the server cannot be reached.';
  return `No preview: ${error.message}.`;
}

export class Preview {
  // ghost: Ghost; key: its entry in the view's legend; summary: PreviewSummary; metrics: Metrics;
  // render(): asks the 3D view to draw.
  constructor({ ghost, key, summary, metrics, render }) {
    this.ghost = ghost;
    this.key = key;
    this.summary = summary;
    this.metrics = metrics;
    this.render = render;
    this.path = `/api/solve?client=${randomClient()}&rate=${RATE}`;
    this.waiting = null;     // the newest gait not yet sent, or null
    this.inputs = [];        // performance.now() of the changes the waiting gait answers
    this.busy = false;       // a request is in flight, or a 429's wait runs
    this.generation = 0;     // raised by clear(): an answer to an older generation is not shown
    this.undrawn = [];       // input times of the answer shown, until the view has drawn it
    this.shown = null;       // {gait, summary} of the candidate on show, for bopbop.preview()
    this.sent = 0;           // requests sent, for bopbop.preview()
  }

  // gait: the form's values; differs: whether they are another gait than the one walked (the
  // same one is no candidate: the preview goes).
  want(gait, differs) {
    if (!differs) {
      this.clear();
      return;
    }
    this.waiting = gait;
    this.inputs.push(performance.now());
    if (!this.busy) this.send();
  }

  // Apply, Revert, or the form back at the walked gait: the ghost and the candidate go, and an
  // answer still on its way is not shown.
  clear() {
    this.generation += 1;
    this.waiting = null;
    this.inputs = [];
    this.undrawn = [];
    this.showGhost(null);
    this.summary.clear();
    this.render();
  }

  async send() {
    const gait = this.waiting, inputs = this.inputs, generation = this.generation;
    this.waiting = null;
    this.inputs = [];
    this.busy = true;
    this.sent += 1;
    let retryAfter = 0;
    try {
      this.take(await api.post(this.path, gait, { askToken: false }), inputs, generation);
    } catch (error) {
      retryAfter = this.failed(error, gait, inputs, generation);
    }
    if (retryAfter > 0) await new Promise((resolve) => setTimeout(resolve, 1000 * retryAfter));
    this.busy = false;
    if (this.waiting) this.send();
  }

  // solved: POST /api/solve's answer for the gait sent by the changes at `inputs`.
  take(solved, inputs, generation) {
    if (generation !== this.generation) return;
    const begin = performance.now();
    this.showGhost(solved);
    this.summary.show(solved.summary);
    this.metrics.previewApply.add(performance.now() - begin);
    this.drawnLater(inputs);
  }

  // Returns the seconds to wait before the next request (a 429's), else 0.
  failed(error, gait, inputs, generation) {
    if (generation !== this.generation || error.code === 'superseded') return 0;  // dropped: a newer one counts
    if (error.status === 429) {
      // The server is full: this gait, or a newer one, goes when it has room again.
      this.waiting ??= gait;
      this.inputs = [...inputs, ...this.inputs];
      const wait = Number.isFinite(error.retryAfter) && error.retryAfter > 0 ? error.retryAfter : BUSY_WAIT;
      this.summary.note(`The server is busy: the preview waits ${wait} s.`, 'warn');
      return wait;
    }
    this.showGhost(null);
    this.summary.refused(refusal(error));
    this.drawnLater(inputs);
    return 0;
  }

  // solved: the candidate's answer, or null for no ghost.
  showGhost(solved) {
    if (solved) this.ghost.show(solved.samples);
    else this.ghost.clear();
    this.key.hidden = !solved;
    this.shown = solved && { gait: solved.gait, summary: solved.summary };
  }

  drawnLater(inputs) {
    this.undrawn.push(...inputs);
    this.render();
  }

  // The 3D view has drawn (viewer.afterRender): the changes answered are on the screen.
  drawn() {
    if (this.undrawn.length === 0) return;
    const now = performance.now();
    for (const input of this.undrawn) this.metrics.preview.add(now - input);
    this.undrawn = [];
  }

  // For bopbop.preview(): what the page shows, as the browser tests read it.
  state() {
    return { path: this.path, sent: this.sent, ghost: this.ghost.state(), candidate: this.shown };
  }
}
