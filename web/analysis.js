// The analysis view: a sweep over step period or step length (POST /api/sweeps) with a progress
// bar, then mean power and energy per metre against the swept value (the paper's Figures 5 and
// 7), and the pen paths of a few of the gaits side by side (Figures 4 and 6).
import uPlot from 'uplot';
import * as api from './api.js';
import { clearErrors, showError } from './errors.js';
import { drawPenPaths, penPath } from './penpaths.js';

const PEN_PATHS = 5;  // gaits solved again with samples for the pen paths
const POLL = 1000;    // ms: progress is also asked for, in case the stream is down
const DEFAULTS = {
  step_period: { from: 0.6, to: 1.0, step: 0.05, unit: 's', name: 'step period' },
  step_length: { from: 0.1, to: 0.3, step: 0.02, unit: 'm', name: 'step length' },
};

export class Analysis {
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
    this.plot = null;

    this.parameter.addEventListener('change', () => this.chooseParameter());
    form.addEventListener('submit', (event) => {
      event.preventDefault();
      this.run();
    });
    this.cancelButton.addEventListener('click', () => {
      if (this.job) api.del(`/api/sweeps/${this.job.id}`).catch((error) => showError(this.form, error));
    });
    new ResizeObserver(() => this.fitPlot()).observe(plotElement);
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
    const data = [
      solved.map((r) => r.gait[parameter]),
      solved.map((r) => r.summary.mean_power),
      solved.map((r) => r.summary.energy_per_metre),
    ];
    this.caption.textContent = `Mean required power (W) and energy per metre (J/m) against ${name} (${unit}) — the paper's Figure ${parameter === 'step_period' ? 5 : 7}`;
    this.plot?.destroy();
    this.plot = new uPlot({
      width: Math.max(this.plotElement.clientWidth, 200),
      height: Math.max(this.plotElement.clientHeight - 30, 150),
      scales: { x: { time: false }, W: {}, J: {} },
      series: [
        { label: `${name} (${unit})` },
        { label: 'mean power (W)', scale: 'W', stroke: '#d9480f', width: 2, points: { show: true } },
        { label: 'energy per metre (J/m)', scale: 'J', stroke: '#2458c6', width: 2, points: { show: true } },
      ],
      axes: [
        { label: `${name} (${unit})` },
        { scale: 'W', label: 'W', stroke: '#d9480f' },
        { scale: 'J', label: 'J/m', side: 1, stroke: '#2458c6', grid: { show: false } },
      ],
    }, data, this.plotElement);
  }

  fitPlot() {
    if (!this.plot || this.plotElement.clientWidth === 0) return;
    const legend = this.plotElement.querySelector('.u-legend');
    this.plot.setSize({ width: this.plotElement.clientWidth, height: Math.max(this.plotElement.clientHeight - (legend?.offsetHeight ?? 0), 150) });
  }

  // A few gaits evenly along the sweep, solved again with their samples.
  async plotPenPaths(parameter, solved) {
    const count = Math.min(PEN_PATHS, solved.length);
    const picked = [...new Set(Array.from({ length: count }, (_, i) => Math.round((i * (solved.length - 1)) / Math.max(count - 1, 1))))]
      .map((i) => solved[i]);
    const { unit } = DEFAULTS[parameter];
    try {
      const solutions = await Promise.all(picked.map((r) => api.post('/api/solve?rate=100', r.gait)));
      drawPenPaths(this.penElement, solutions.map((s, i) => ({
        label: `${parameter === 'step_period' ? 'T' : 'L'} = ${picked[i].gait[parameter].toFixed(3)} ${unit}`,
        points: penPath(s),
      })));
    } catch (error) {
      showError(this.form, error);
    }
  }
}
