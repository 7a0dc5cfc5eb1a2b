// The analysis view. First the paper's Figures 4 to 7, drawn from GET /api/figures: the same
// document `bopbop figures` writes as figures.json, so the page and the PNGs show the same
// numbers. Under them, a sweep of the user's own over step period or step length
// (POST /api/sweeps) with a progress bar, then mean power and energy per metre against the swept
// value, and the pen paths of a few of its gaits. Both are drawn by figure_plot.js.
import * as api from './api.js';
import { clearErrors, showError } from './errors.js';
import { drawPanel } from './figure_plot.js';

const PEN_PATHS = 5;  // gaits solved again with samples for the pen paths
const POLL = 1000;    // ms: progress is also asked for, in case the stream is down
const DEFAULTS = {
  step_period: { from: 0.6, to: 1.0, step: 0.05, unit: 's', name: 'step period', symbol: 'T' },
  step_length: { from: 0.1, to: 0.3, step: 0.02, unit: 'm', name: 'step length', symbol: 'L' },
};

function element(tag, className, text) {
  const e = document.createElement(tag);
  if (className) e.className = className;
  if (text !== undefined) e.textContent = text;
  return e;
}

// The paper's figures, asked for when the view is first shown: the server makes them once (two
// sweeps, 60 gaits, about a second) and answers from its cache after that.
export class PaperFigures {
  constructor(container, status) {
    this.container = container;
    this.status = status;
    this.loading = null;
  }

  show() {
    this.loading ??= this.load();
  }

  async load() {
    this.setStatus('The server is solving the paper\'s two sweeps (60 gaits)…');
    try {
      this.draw(await api.get('/api/figures'));
    } catch (error) {
      this.loading = null;  // shown again, the view asks again
      this.setStatus(`No figures: ${error.message}`, 'warn');
    }
  }

  setStatus(text, kind = '') {
    this.status.textContent = text;
    this.status.dataset.kind = kind;
  }

  // One card per figure: its title, its panels, and what each claim of the paper comes to.
  draw(doc) {
    const drawn = [];
    const cards = doc.figures.map((figure) => {
      const card = element('figure', 'card paper-figure');
      card.dataset.figure = figure.number;
      const caption = element('figcaption');
      caption.append(element('h3', '', figure.title), element('span', 'paper-caption', `The paper's caption: ${figure.paper_caption}`));
      card.append(caption);
      for (const panel of figure.panels) {
        const plot = element('div', 'figure-plot');
        card.append(plot);
        drawn.push([plot, panel]);
      }
      const claims = element('ul', 'claims');
      for (const claim of doc.claims.filter((c) => c.figure === figure.number)) {
        const item = element('li');
        item.append(element('strong', `verdict ${claim.verdict.replace(' ', '-')}`, `${claim.verdict[0].toUpperCase()}${claim.verdict.slice(1)}:`),
          ` “${claim.paper}” BopBop: ${claim.bopbop}.`);
        claims.append(item);
      }
      card.append(claims);
      return card;
    });
    this.container.replaceChildren(...cards);
    for (const [plot, panel] of drawn) drawPanel(plot, panel);  // in the page: their width is known
    const { step_period: T, step_length: L } = doc.reference_gait;
    const failed = doc.infeasible.map((r) => `T = ${r.gait.step_period} s, L = ${r.gait.step_length} m: ${r.error.message}`);
    this.setStatus(`Solved around the paper's reference gait (T = ${T} s, L = ${L} m, its ZMP table): the data that `
      + 'bopbop figures writes.' + (failed.length ? ` Left out, no gait: ${failed.join('; ')}.` : ''), failed.length ? 'warn' : 'ok');
  }
}

// A sweep over the user's own range, around the gait being walked.
export class Sweep {
  constructor(form, plotElement, penElement, openapi) {
    this.form = form;
    this.plotElement = plotElement;
    this.penElement = penElement;
    this.openapi = openapi;
    this.parameter = form.querySelector('#sweep-parameter');
    this.inputs = ['from', 'to', 'step'].map((name) => form.querySelector(`#sweep-${name}`));
    this.progress = form.querySelector('#sweep-progress');
    this.status = form.querySelector('#sweep-status');
    this.fixed = form.querySelector('#sweep-fixed');
    this.runButton = form.querySelector('#sweep-run');
    this.cancelButton = form.querySelector('#sweep-cancel');
    this.caption = plotElement.parentElement.querySelector('figcaption');
    this.job = null;  // {id, total}
    this.walking = null;

    this.parameter.addEventListener('change', () => this.chooseParameter());
    form.addEventListener('submit', (event) => {
      event.preventDefault();
      this.run();
    });
    this.cancelButton.addEventListener('click', () => {
      if (this.job) api.del(`/api/sweeps/${this.job.id}`).catch((error) => showError(this.form, error));
    });
    this.chooseParameter();
  }

  chooseParameter() {
    const defaults = DEFAULTS[this.parameter.value];
    const p = this.openapi.components.schemas.GaitParameters.properties[this.parameter.value];
    const [from, to, step] = this.inputs;
    for (const input of [from, to]) Object.assign(input, { min: p.minimum, max: p.maximum, step: 'any' });
    step.step = 'any';
    from.value = defaults.from;
    to.value = defaults.to;
    step.value = defaults.step;
    for (const unit of this.form.querySelectorAll('[data-unit]')) unit.textContent = defaults.unit;
    this.describeFixed();
  }

  // The gait being walked gives the parameter that is not swept.
  walkingGait(gait) {
    this.walking = gait;
    this.describeFixed();
  }

  describeFixed() {
    if (!this.walking) return;
    this.fixed.textContent = this.parameter.value === 'step_period'
      ? `step length fixed at ${this.walking.step_length.toFixed(3)} m, the gait being walked`
      : `step period fixed at ${this.walking.step_period.toFixed(3)} s, the gait being walked`;
  }

  setStatus(text, kind = '') {
    this.status.textContent = text;
    this.status.dataset.kind = kind;
  }

  async run() {
    clearErrors(this.form);
    const [from, to, step] = this.inputs.map((input) => (input.value === '' ? null : Number(input.value)));
    const parameter = this.parameter.value;
    try {
      const started = await api.post('/api/sweeps', { parameter, from, to, step });
      this.job = { id: started.id, total: started.total, parameter };
      this.runButton.disabled = true;
      this.cancelButton.disabled = false;
      this.showProgress(0, started.total);
      this.poll(started.id);
    } catch (error) {
      showError(this.form, error, (field) => this.inputs[['from', 'to', 'step'].indexOf(field)] ?? null);
    }
  }

  showProgress(done, total) {
    this.progress.max = total;
    this.progress.value = done;
    this.setStatus(`Solving: ${done} of ${total} gaits`);
  }

  // A `sweep` message from the stream: {id, state, done, total}.
  onMessage(message) {
    if (!this.job || message.id !== this.job.id) return;
    if (message.state === 'running') this.showProgress(message.done, message.total);
    else this.finish(message.id);
  }

  async poll(id) {
    while (this.job?.id === id) {
      await new Promise((resolve) => setTimeout(resolve, POLL));
      try {
        const sweep = await api.get(`/api/sweeps/${id}`);
        if (sweep.state !== 'running') return this.finish(id, sweep);
        this.showProgress(sweep.done, sweep.total);
      } catch (error) {
        if (error.status === 404) return this.stop(`The sweep was lost: ${error.message}`);
        // unreachable: the server is restarting; keep asking
      }
    }
  }

  stop(text, kind = '') {
    this.job = null;
    this.runButton.disabled = false;
    this.cancelButton.disabled = true;
    this.setStatus(text, kind);
  }

  // Called by the stream or the poll, whichever sees the end first.
  async finish(id, sweep) {
    if (this.job?.id !== id) return;
    const { parameter } = this.job;
    this.job = null;
    const result = sweep ?? await api.get(`/api/sweeps/${id}`);
    this.progress.max = result.total;
    this.progress.value = result.done;
    const solved = result.results.filter((r) => r.summary).sort((a, b) => a.gait[parameter] - b.gait[parameter]);
    const failed = result.results.filter((r) => r.error);
    const notes = failed.map((r) => `${r.gait[parameter]} ${DEFAULTS[parameter].unit}: ${r.error.message}`);
    this.stop(`${result.state === 'cancelled' ? 'Cancelled' : 'Done'}: ${solved.length} gaits solved in ${result.elapsed.toFixed(1)} s`
      + (failed.length ? `; ${failed.length} infeasible (${notes.join('; ')})` : '.'), failed.length ? 'warn' : 'ok');
    this.plotSweep(parameter, solved);
    await this.plotPenPaths(parameter, solved);
  }

  plotSweep(parameter, solved) {
    const { unit, name } = DEFAULTS[parameter];
    const x = solved.map((r) => r.gait[parameter]);
    const curve = (label, axis, field) => ({ label, axis, dashed: false, points: true, x, y: solved.map((r) => r.summary[field]) });
    this.caption.textContent = `Mean required power and energy per metre against ${name}, as in the paper's Figure ${parameter === 'step_period' ? 5 : 7}`;
    drawPanel(this.plotElement, {
      title: '',
      x_label: `${name} (${unit})`,
      y_label: 'mean required power (W)',
      y2_label: 'energy per metre (J/m)',
      markers: [],
      series: [curve('mean required power (W, left axis)', 'y', 'mean_power'),
        curve('energy per metre (J/m, right axis)', 'y2', 'energy_per_metre')],
    });
  }

  // A few gaits evenly along the sweep, solved again with their samples: the pen over one step on
  // the horizontal plane, as the samples give it (support-foot frame).
  async plotPenPaths(parameter, solved) {
    const count = Math.min(PEN_PATHS, solved.length);
    const picked = [...new Set(Array.from({ length: count }, (_, i) => Math.round((i * (solved.length - 1)) / Math.max(count - 1, 1))))]
      .map((i) => solved[i]);
    const { unit, symbol } = DEFAULTS[parameter];
    try {
      const solutions = await Promise.all(picked.map((r) => api.post('/api/solve?rate=100', r.gait)));
      drawPanel(this.penElement, {
        title: '',
        x_label: 'forward x (m), from the support foot',
        y_label: 'lateral y (m), + left',
        markers: [],
        series: solutions.map((s, i) => ({
          label: `${symbol} = ${picked[i].gait[parameter].toFixed(3)} ${unit}`,
          axis: 'y',
          dashed: false,
          points: false,
          x: s.samples.pen.map((p) => p[0]),
          y: s.samples.pen.map((p) => p[1]),
        })),
      });
    } catch (error) {
      showError(this.form, error);
    }
  }
}
