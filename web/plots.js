// Live power plots with uPlot: the total required power and the power of each joint over a
// rolling window, with the step boundaries marked. Frames are appended to preallocated columns;
// the charts are redrawn at most once per displayed frame, whatever the message rate.
import uPlot from 'uplot';

const WINDOW = 6;    // s of simulation time shown
const CAPACITY = 1024;  // samples kept in view: 6 s at up to 170 Hz
const BOUNDARIES = 16;
const JOINT_COLOURS = ['#2458c6', '#5b8ff9', '#0f9d58', '#7fc97f', '#d9480f', '#f59f00', '#8a2be2', '#c2255c'];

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

// right_knee_pitch -> R knee: eight names must fit one line of legend under a small plot.
function shortName(joint) {
  return joint.replace(/^right_/, 'R ').replace(/^left_/, 'L ').replace(/_pitch$/, '').replace(/_/g, ' ')
    .replace(/^waist$/, 'waist pitch');
}

function chart(element, series, boundaries) {
  const options = {
    width: Math.max(element.clientWidth, 100),
    height: Math.max(element.clientHeight - 30, 60),
    series: [{ label: 't (s)', value: (u, v) => (v == null ? '–' : v.toFixed(2)) }, ...series],
    scales: { x: { time: false, range: (u, min, max) => [max - WINDOW, max] } },
    axes: [{ size: 28 }, { size: 44 }],
    legend: { live: false },  // names only: values under a moving cursor would not stand still to be read
    cursor: { drag: { x: false, y: false } },
    plugins: [boundaryPlugin(boundaries)],
  };
  return new uPlot(options, [[], ...series.map(() => [])], element);
}

// Fits the chart to its box; the legend under it takes what it needs.
function fit(plot, element) {
  const legend = element.querySelector('.u-legend');
  const height = element.clientHeight - (legend ? legend.offsetHeight : 0);
  if (element.clientWidth > 0 && height > 40) plot.setSize({ width: element.clientWidth, height });
}

export class LivePlots {
  constructor(totalElement, jointsElement, jointNames) {
    this.jointNames = jointNames;
    this.boundaries = [];
    this.total = new Columns(2);
    this.joints = new Columns(1 + jointNames.length);
    this.row = new Float64Array(2);
    this.jointRow = new Float64Array(1 + jointNames.length);
    this.lastStep = null;
    this.dirty = false;
    this.totalPlot = chart(totalElement, [{ label: 'required power (W)', stroke: '#d9480f', width: 1.5, fill: 'rgba(217,72,15,0.08)' }], this.boundaries);
    this.jointsPlot = chart(jointsElement, jointNames.map((name, i) => ({
      label: shortName(name), stroke: JOINT_COLOURS[i % JOINT_COLOURS.length], width: 1,
    })), this.boundaries);
    this.elements = [totalElement, jointsElement];
    const resize = () => {
      fit(this.totalPlot, totalElement);
      fit(this.jointsPlot, jointsElement);
    };
    new ResizeObserver(resize).observe(totalElement.parentElement);
    resize();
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
    for (let i = 0; i < this.jointNames.length; ++i) this.jointRow[i + 1] = frame.joint_power[this.jointNames[i]] ?? NaN;
    this.joints.append(this.jointRow, earliest);
    this.dirty = true;
  }

  // Once per drawn frame; hidden plots (the analysis view) wait until they are shown.
  redraw() {
    if (!this.dirty || this.elements[0].clientWidth === 0) return false;
    this.dirty = false;
    this.totalPlot.setData(this.total.views());
    this.jointsPlot.setData(this.joints.views());
    return true;
  }
}
