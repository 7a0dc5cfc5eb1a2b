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

  summary() {
    const n = Math.min(this.count, KEPT);
    const sorted = Array.from(this.values.subarray(0, n)).sort((a, b) => a - b);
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

  summary() {
    const stages = Object.fromEntries(performance.getEntriesByType('mark')
      .filter((m) => m.name.startsWith('bopbop:')).map((m) => [m.name.slice(7), m.startTime]));
    return { firstRobot: this.firstRobot, stages, apply: this.apply.summary(), plots: this.plots.summary(), render: this.render.summary(),
      preview: this.preview.summary(), previewApply: this.previewApply.summary() };
  }
}
