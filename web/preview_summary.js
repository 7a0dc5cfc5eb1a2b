// The preview's numbers beside the live ones: for the candidate gait being dragged, its mean and
// peak power, energy per metre and trunk angles, the gait being walked's, and the difference
// (candidate minus live, signed, with its unit). A candidate the server refuses says why in the
// same place, instead of the numbers.

const DEG = 180 / Math.PI;

// [label, summary field, unit, factor from the server's SI unit, decimals]
const ROWS = [
  ['mean power', 'mean_power', 'W', 1, 2],
  ['peak power', 'peak_power', 'W', 1, 2],
  ['energy per metre', 'energy_per_metre', 'J/m', 1, 2],
  ['trunk incl. mean', 'trunk_inclination_mean', '°', DEG, 1],
  ['trunk pitch mean', 'trunk_pitch_mean', '°', DEG, 1],
  ['trunk pitch max', 'trunk_pitch_max', '°', DEG, 1],
  ['trunk roll max', 'trunk_roll_max', '°', DEG, 1],
];

const format = (value, unit, decimals) => `${value.toFixed(decimals)}${unit === '°' ? '' : ' '}${unit}`;
// Signed: "+1.25 W", "-0.40 W"; a difference that rounds to zero is "0.00 W", with no sign.
const signed = (value, unit, decimals) => {
  const rounded = Number(value.toFixed(decimals));
  return `${rounded > 0 ? '+' : ''}${format(rounded === 0 ? 0 : rounded, unit, decimals)}`;
};

export class PreviewSummary {
  // box: the element holding the table and the line (hidden while there is no preview).
  constructor(box) {
    this.box = box;
    this.table = box.querySelector('table');
    this.body = box.querySelector('tbody');
    this.line = box.querySelector('.preview-line');
    this.liveSummary = null;  // the summary of the gait being walked
    this.candidate = null;    // the summary shown, to redo the difference when the live gait changes
    this.cells = ROWS.map(([label]) => this.makeRow(label));
  }

  makeRow(label) {
    const row = document.createElement('tr');
    const name = document.createElement('th');
    name.scope = 'row';
    name.textContent = label;
    const cells = ['candidate', 'live', 'difference'].map((key) => {
      const cell = document.createElement('td');
      cell.dataset.key = key;
      return cell;
    });
    row.append(name, ...cells);
    this.body.append(row);
    return cells;
  }

  // summary: the summary of the gait being walked.
  live(summary) {
    this.liveSummary = summary;
    if (this.candidate) this.show(this.candidate);
  }

  // summary: the candidate's, from POST /api/solve.
  show(summary) {
    this.candidate = summary;
    ROWS.forEach(([, field, unit, factor, decimals], i) => {
      const [candidate, live, difference] = this.cells[i];
      const c = summary[field] * factor, l = this.liveSummary ? this.liveSummary[field] * factor : NaN;
      candidate.textContent = format(c, unit, decimals);
      live.textContent = Number.isFinite(l) ? format(l, unit, decimals) : '';
      difference.textContent = Number.isFinite(l) ? signed(c - l, unit, decimals) : '';
    });
    this.say('');
    this.table.hidden = false;
    this.box.hidden = false;
  }

  // text: why there is no candidate to show (infeasible, refused, the server busy), in its place.
  // kind: the status line's colour ('warn', or '' for news).
  refused(text, kind = 'warn') {
    this.candidate = null;
    this.table.hidden = true;
    this.say(text, kind);
    this.box.hidden = false;
  }

  // A passing word over what is shown (the server busy): the numbers, if any, stay.
  note(text, kind) {
    this.say(text, kind);
    this.box.hidden = false;
  }

  say(text, kind = '') {
    this.line.textContent = text;
    this.line.dataset.kind = kind;
  }

  clear() {
    this.candidate = null;
    this.box.hidden = true;
  }
}
