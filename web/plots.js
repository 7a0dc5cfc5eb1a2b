// Live plots with uPlot: the total required power and, per joint, the signal chosen (power,
// torque, angle or velocity) over a rolling window, with the step boundaries marked, their axes
// in units and the values under the cursor in the legend. Frames are appended to preallocated
// columns; the charts are redrawn at most once per displayed frame, whatever the message rate.
// Only a walk is plotted: the plots stop where BopBop falls, and start again from its reset.
import uPlot from 'uplot';
import { PARTS } from './history.js';

const WINDOW = 6;    // s of simulation time shown
const CAPACITY = 1024;  // samples kept in view: 6 s at up to 170 Hz
const BOUNDARIES = 16;
const JOINT_COLOURS = ['#2458c6', '#5b8ff9', '#0f9d58', '#7fc97f', '#d9480f', '#f59f00', '#8a2be2', '#c2255c'];
const DEG = 180 / Math.PI;

// The per-joint signals of a state frame: its field, the axis label and the factor to that unit.
export const SIGNALS = {
  power: { field: 'joint_power', label: 'power P·q̇ (W)', scale: 1 },
  torque: { field: 'torque', label: 'torque (N·m)', scale: 1 },
  angle: { field: 'q', label: 'joint angle (deg)', scale: DEG },
  velocity: { field: 'qd', label: 'joint velocity (deg/s)', scale: DEG },
};
const SIGNAL_NAMES = Object.keys(SIGNALS);

// Columns of numbers with room for twice the window: appending is a store, and once in a while
// the newest half is copied to the front.
class Columns {
  constructor(count) {
    this.data = Array.from({ length: count }, () => new Float64Array(2 * CAPACITY));
    this.start = 0;
    this.end = 0;
  }

  clear() {
    this.start = this.end = 0;
  }

  get last() {
    return this.end > this.start ? this.data[0][this.end - 1] : -Infinity;
  }

  append(row, earliest) {
    if (this.end === 2 * CAPACITY) {
      for (const column of this.data) column.copyWithin(0, this.end - CAPACITY, this.end);
      this.start = Math.max(0, this.start - (this.end - CAPACITY));
      this.end = CAPACITY;
    }
    for (let c = 0; c < row.length; ++c) this.data[c][this.end] = row[c];
    this.end += 1;
    const time = this.data[0];
    while (this.start < this.end && (time[this.start] < earliest || this.end - this.start > CAPACITY)) this.start += 1;
  }

  views() {
    return this.data.map((column) => column.subarray(this.start, this.end));
  }
}

// Dashed vertical lines at the step boundaries, labelled with the foot that takes the support.
function boundaryPlugin(boundaries) {
  return {
    hooks: {
      draw: (u) => {
        const { ctx, bbox } = u;
        const [min, max] = [u.scales.x.min, u.scales.x.max];
        ctx.save();
        ctx.strokeStyle = '#6b7280';
        ctx.fillStyle = '#6b7280';
        ctx.setLineDash([4 * devicePixelRatio, 4 * devicePixelRatio]);
        ctx.font = `${11 * devicePixelRatio}px system-ui, sans-serif`;
        for (const { time, support } of boundaries) {
          if (time < min || time > max) continue;
          const x = Math.round(u.valToPos(time, 'x', true));
          ctx.beginPath();
          ctx.moveTo(x, bbox.top);
          ctx.lineTo(x, bbox.top + bbox.height);
          ctx.stroke();
          ctx.fillText(support === 'left' ? 'L' : 'R', x + 3 * devicePixelRatio, bbox.top + 11 * devicePixelRatio);
        }
        ctx.restore();
      },
    },
  };
}

// A solid vertical line at the time the timeline's cursor is on (NaN: none, the view is live).
function cursorPlugin(plots) {
  return {
    hooks: {
      draw: (u) => {
        const time = plots.cursorTime;
        if (!(time >= u.scales.x.min && time <= u.scales.x.max)) return;
        const { ctx, bbox } = u;
        const x = Math.round(u.valToPos(time, 'x', true));
        ctx.save();
        ctx.fillStyle = '#2458c6';
        ctx.fillRect(x - devicePixelRatio, bbox.top, 2 * devicePixelRatio, bbox.height);
        ctx.restore();
      },
    },
  };
}

// right_knee_pitch -> R knee: eight names must fit one line of legend under a small plot.
function shortName(joint) {
  return joint.replace(/^right_/, 'R ').replace(/^left_/, 'L ').replace(/_pitch$/, '').replace(/_/g, ' ')
    .replace(/^waist$/, 'waist pitch');
}

const value = (digits) => (u, v) => (v == null ? '–' : v.toFixed(digits));

// The window ends at the newest sample, and starts at 0 until the walk is older than the window.
const windowRange = (u, min, max) => (max > WINDOW ? [max - WINDOW, max] : [0, WINDOW]);

function chart(element, series, plots, yLabel) {
  const options = {
    width: Math.max(element.clientWidth, 100),
    height: Math.max(element.clientHeight - 30, 60),
    series: [{ label: 't (s)', value: value(2) }, ...series.map((s) => ({ value: value(2), ...s }))],
    scales: { x: { time: false, range: windowRange } },
    axes: [{ label: 'simulated time (s)', size: 30, labelSize: 16 }, { label: yLabel, size: 46, labelSize: 16 }],
    legend: { live: true },  // the values under the cursor, read while hovering
    cursor: { drag: { x: false, y: false } },
    plugins: [boundaryPlugin(plots.boundaries), cursorPlugin(plots)],
  };
  const plot = new uPlot(options, [[], ...series.map(() => [])], element);
  plot.ctx.canvas.setAttribute('role', 'img');
  plot.ctx.canvas.setAttribute('aria-label', `${yLabel} against simulated time (s)`);
  return plot;
}

// Fits the chart to its box; the legend under it takes what it needs.
function fit(plot, element) {
  const legend = element.querySelector('.u-legend');
  const height = element.clientHeight - (legend ? legend.offsetHeight : 0);
  if (element.clientWidth > 0 && height > 40) plot.setSize({ width: element.clientWidth, height });
}

export class LivePlots {
  // signalSelect: the <select> of the per-joint signal, its options named as SIGNALS.
  constructor(totalElement, jointsElement, signalSelect, jointNames) {
    this.jointNames = jointNames;
    this.boundaries = [];
    this.cursorTime = NaN;  // s: where the timeline's cursor is while the view is in the past
    this.total = new Columns(2);
    // Time, then every signal of every joint: the signal shown can change without losing the window.
    this.joints = new Columns(1 + SIGNAL_NAMES.length * jointNames.length);
    this.row = new Float64Array(2);
    this.jointRow = new Float64Array(1 + SIGNAL_NAMES.length * jointNames.length);
    this.lastStep = null;
    this.dirty = false;
    this.totalElement = totalElement;
    this.jointsElement = jointsElement;
    this.totalPlot = chart(totalElement, [{ label: 'required power (W)', stroke: '#d9480f', width: 1.5, fill: 'rgba(217,72,15,0.08)' }],
      this, 'power (W)');
    this.signal = SIGNALS[signalSelect.value] ? signalSelect.value : 'power';
    this.jointsPlot = this.jointsChart();
    signalSelect.addEventListener('change', () => this.show(signalSelect.value));
    new ResizeObserver(() => this.fit()).observe(totalElement.parentElement.parentElement);
    this.fit();
  }

  jointsChart() {
    return chart(this.jointsElement, this.jointNames.map((name, i) => ({
      label: shortName(name), stroke: JOINT_COLOURS[i % JOINT_COLOURS.length], width: 1,
    })), this, SIGNALS[this.signal].label);
  }

  fit() {
    fit(this.totalPlot, this.totalElement);
    fit(this.jointsPlot, this.jointsElement);
  }

  // signal: a name of SIGNALS, for the per-joint plot.
  show(signal) {
    if (!SIGNALS[signal] || signal === this.signal) return;
    this.signal = signal;
    this.jointsPlot.destroy();
    this.jointsPlot = this.jointsChart();
    this.fit();
    this.dirty = true;
  }

  clear() {
    this.total.clear();
    this.joints.clear();
    this.boundaries.length = 0;
    this.lastStep = null;
    this.dirty = true;
  }

  // frame: a `state` message.
  push(frame) {
    if (frame.walk !== 'walking') return;  // falling or lying: no walk to plot, and no time running on
    const t = frame.time;
    if (t < this.total.last) this.clear();  // the walk restarted
    if (t === this.total.last) return;      // paused: the same instant again
    if (this.lastStep !== null && frame.step !== this.lastStep) {
      if (this.boundaries.length === BOUNDARIES) this.boundaries.shift();
      this.boundaries.push({ time: t, support: frame.support_foot });
    }
    this.lastStep = frame.step;
    const earliest = t - WINDOW;
    this.row[0] = t;
    this.row[1] = frame.power;
    this.total.append(this.row, earliest);
    this.jointRow[0] = t;
    const joints = this.jointNames.length;
    for (let k = 0; k < SIGNAL_NAMES.length; ++k) {
      const { field, scale } = SIGNALS[SIGNAL_NAMES[k]];
      const values = frame[field];
      for (let i = 0; i < joints; ++i) this.jointRow[1 + k * joints + i] = (values?.[this.jointNames[i]] ?? NaN) * scale;
    }
    this.joints.append(this.jointRow, earliest);
    this.dirty = true;
  }

  // The timeline's cursor at the frame at `index` of `history` (history.js): the plots show the
  // frames of the window around it, the cursor in the middle unless the walk starts or ends
  // nearer, with a line at it.
  review(history, index) {
    this.fill(history, index, WINDOW / 2);
    this.cursorTime = history.timeAt(index);
  }

  // Live again: the window ending at the newest frame of `history`, which live frames extend.
  resume(history) {
    if (history.length > 0) this.fill(history, history.length - 1, 0);
    this.cursorTime = NaN;
    this.dirty = true;
  }

  // The frames of the walk `index` is in, from a window before it to `ahead` s after it.
  fill(history, index, ahead) {
    const time = history.timeAt(index);
    let to = index;
    while (to + 1 < history.length && history.timeAt(to + 1) >= history.timeAt(to) && history.timeAt(to + 1) <= time + ahead) to += 1;
    const from = history.indexBefore(index, history.timeAt(to) - WINDOW);
    this.clear();
    for (let i = from; i <= to; ++i) this.push(history.frameAt(i, PARTS.JOINTS));
  }

  // What the plots show: {signal, x: [first, last] s of the time axis, last: the newest time
  // plotted, or null, cursor: the timeline's cursor (s), or null}, for the page's diagnostic handle.
  shown() {
    const { min, max } = this.totalPlot.scales.x;
    return { signal: this.signal, x: [min, max], last: Number.isFinite(this.total.last) ? this.total.last : null,
      cursor: Number.isFinite(this.cursorTime) ? this.cursorTime : null };
  }

  // Once per drawn frame; hidden plots (the analysis view) wait until they are shown.
  redraw() {
    if (!this.dirty || this.totalElement.clientWidth === 0) return false;
    this.dirty = false;
    this.totalPlot.setData(this.total.views());
    const columns = this.joints.views();
    const first = 1 + SIGNAL_NAMES.indexOf(this.signal) * this.jointNames.length;
    this.jointsPlot.setData([columns[0], ...columns.slice(first, first + this.jointNames.length)]);
    return true;
  }
}
