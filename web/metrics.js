// What the page costs, measured where it is spent: the time from opening the page to the first
// drawn robot, and per state frame the cost of applying it (parse, poses, marks, plot buffers)
// and of redrawing the plots, and the preview's time from a change of the form to its drawing.
// Read in the browser as bopbop.metrics() (docs/performance.md).

const KEPT = 600;  // the last 10 s at 60 Hz

class Samples {
  constructor() {
    this.values = new Float64Array(KEPT);
    this.count = 0;
  }

  add(value) {
    this.values[this.count % KEPT] = value;
    this.count += 1;
  }

  // since: the count from which on to summarise (the samples taken meanwhile, up to the last KEPT).
  summary(since = 0) {
    const n = Math.max(0, Math.min(this.count - since, KEPT));
    const sorted = [];
    for (let i = this.count - n; i < this.count; ++i) sorted.push(this.values[i % KEPT]);
    sorted.sort((a, b) => a - b);
    const at = (q) => (n ? sorted[Math.min(n - 1, Math.floor(q * n))] : NaN);
    return { count: this.count, mean: n ? sorted.reduce((a, b) => a + b, 0) / n : NaN, p50: at(0.5), p95: at(0.95), max: n ? sorted[n - 1] : NaN };
  }
}

export class Metrics {
  constructor() {
    this.firstRobot = NaN;  // ms since navigation start
    this.apply = new Samples();
    this.plots = new Samples();
    this.render = new Samples();
    this.preview = new Samples();       // from a change of the gait form to its preview drawn
    this.previewApply = new Samples();  // to put a preview's answer into the ghost and the summary
  }

  // The stages of startup, once each, as User Timing marks (DevTools shows them on its timeline).
  mark(stage) {
    if (performance.getEntriesByName(`bopbop:${stage}`).length === 0) performance.mark(`bopbop:${stage}`);
  }

  robotDrawn() {
    if (!Number.isNaN(this.firstRobot)) return;
    this.firstRobot = performance.now();
    this.mark('first-robot');
  }

  // since: {apply, plots, ...: a count} to summarise only what came after it (a benchmark's window).
  summary(since = {}) {
    const stages = Object.fromEntries(performance.getEntriesByType('mark')
      .filter((m) => m.name.startsWith('bopbop:')).map((m) => [m.name.slice(7), m.startTime]));
    const of = (name) => this[name].summary(since[name]);
    return { firstRobot: this.firstRobot, stages, apply: of('apply'), plots: of('plots'), render: of('render'),
      preview: of('preview'), previewApply: of('previewApply') };
  }
}
