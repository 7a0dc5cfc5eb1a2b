// The gait form: step period and step length (slider and number, with units and the accepted
// range read from the server's OpenAPI document, so the page never disagrees with the server),
// the ZMP schedule editor, and Apply. The server is the judge of every value: the form sends what
// was typed and shows the server's message next to the field it names.
import * as api from './api.js';
import { clearErrors, showError } from './errors.js';

// {min, max} of a number property of an OpenAPI schema.
function rangeOf(openapi, schema, property) {
  const p = openapi.components.schemas[schema].properties[property];
  return { min: p.minimum, max: p.maximum };
}

class NumberPair {
  constructor(range, number, hint, { min, max }, step, unit) {
    this.range = range;
    this.number = number;
    for (const input of [range, number]) Object.assign(input, { min, max });
    range.step = step;
    number.step = 'any';  // any value may be typed; the server says whether it is accepted
    hint.textContent = `accepted: ${min} to ${max} ${unit}`;
    range.addEventListener('input', () => { number.value = range.value; });
    number.addEventListener('input', () => { range.value = number.value; });
  }

  get value() {
    return this.number.value === '' ? null : Number(this.number.value);
  }

  set value(v) {
    this.number.value = String(v);
    this.range.value = String(v);
  }
}

export class GaitControls {
  // model: GET /api/model; openapi: GET /api/openapi.json; hooks:
  //   onSchedule(rows): the schedule edited, its complete rows only;
  //   onChange(): the form's values changed, typed, dragged or filled (values(), differs() say how);
  //   onApply(): the form is sent;
  //   onAccepted(): a change was accepted (the page shows where its summary will be).
  constructor(form, model, openapi, hooks) {
    this.form = form;
    this.hooks = hooks;
    this.period = new NumberPair(form.querySelector('#period-range'), form.querySelector('#period-number'),
      form.querySelector('#period-hint'), rangeOf(openapi, 'GaitParameters', 'step_period'), 0.005, 's');
    this.length = new NumberPair(form.querySelector('#length-range'), form.querySelector('#length-number'),
      form.querySelector('#length-hint'), rangeOf(openapi, 'GaitParameters', 'step_length'), 0.002, 'm');
    this.rows = form.querySelector('#zmp-rows');
    this.status = form.querySelector('#gait-status');
    this.apply = form.querySelector('#gait-apply');
    const halfLength = (model.sole.length / 2) * 1000, halfWidth = (model.sole.width / 2) * 1000;
    form.querySelector('#zmp-hint').textContent =
      `until: phases rising to 1; x within ±${halfLength.toFixed(0)} mm and y within ±${halfWidth.toFixed(1)} mm of the sole centre`;
    this.fallen = form.querySelector('#gait-fallen');
    this.choice = form.querySelector('#gait-choice');
    this.choiceText = this.choice.querySelector('p');
    this.differsLine = form.querySelector('#gait-differs');
    this.walking = null;    // the gait being walked, for Revert
    this.dirty = false;     // edited since last filled: a gait announced by the server must not overwrite it
    this.awaiting = false;  // this page's change is accepted and on its way: the form holds where it goes
    this.busy = false;      // a PUT /api/gait of this page's is unanswered
    this.refusal = '';      // the message of this page's last refused change
    this.arrivedEarly = null;  // a change's arrival the stream told while this page's PUT was unanswered

    this.choice.querySelector('button').addEventListener('click', () => this.submit({ fromReset: true }));

    this.addButton = form.querySelector('#zmp-add');
    this.maxRows = openapi.components.schemas.GaitParameters.properties.zmp_schedule.maxItems;
    this.addButton.addEventListener('click', () => {
      this.splitLastRow();
      this.edited();
    });
    form.querySelector('#gait-revert').addEventListener('click', () => this.walking && this.fill(this.walking));
    form.addEventListener('input', () => this.edited());
    form.addEventListener('submit', (event) => {
      event.preventDefault();
      this.submit();
    });
  }

  edited() {
    this.dirty = true;
    this.showDifference();
    this.hooks.onSchedule(this.schedule().filter((s) => [s.until, s.x, s.y].every(Number.isFinite)));
    this.hooks.onChange();
  }

  // Row i's point moved to (x, y) m (the sole drawing): the table takes it as if typed.
  setPoint(i, x, y) {
    const row = this.rows.rows[i];
    if (!row) return;
    for (const [key, value] of [['x', x], ['y', y]]) {
      const input = row.querySelector(`input[data-key="${key}"]`);
      if (Number(input.value) === value && input.value !== '') continue;
      input.value = String(value);
      input.dispatchEvent(new Event('input'));  // not bubbling: the input's own listeners (its error mark), not the form's
    }
    this.edited();
  }

  // gait: {step_period, step_length, zmp_schedule}
  fill(gait) {
    this.period.value = gait.step_period;
    this.length.value = gait.step_length;
    this.rows.replaceChildren();
    for (const segment of gait.zmp_schedule) this.addRow(segment);
    this.dirty = false;
    clearErrors(this.form);
    this.hooks.onSchedule(gait.zmp_schedule);
    this.showDifference();
    this.hooks.onChange();
  }

  // The server announced the gait it walks: shown unless the person is editing another one, or
  // the form holds the gait a change of this page's is on its way to.
  walkingGait(gait) {
    this.walking = gait;
    if (!this.dirty && !this.awaiting) this.fill(gait);
    this.showDifference();
  }

  // Whether the form holds another gait than the one walked (or none is known yet).
  differs() {
    return !this.walking || JSON.stringify(this.values()) !== JSON.stringify({
      step_period: this.walking.step_period, step_length: this.walking.step_length,
      zmp_schedule: this.walking.zmp_schedule.map(({ until, x, y }) => ({ until, x, y: y ?? 0 })),
    });
  }

  // Says when the form holds another gait than the one walked: its values are not what is seen.
  showDifference() {
    this.differsLine.hidden = !this.differs() || this.awaiting;
  }

  // Add row: the last segment split in two at the middle of its phases, so that the schedule
  // still rises to exactly 1 and can be applied as it is; the new row is the first half.
  splitLastRow() {
    const rows = this.schedule();
    if (rows.length >= this.maxRows) return;
    const last = rows.at(-1) ?? { until: 1, x: 0, y: 0 };
    const from = rows.length > 1 ? rows.at(-2).until : 0;
    const until = Math.round(((from + (last.until ?? 1)) / 2) * 1000) / 1000;
    this.addRow({ until, x: last.x, y: last.y }, this.rows.rows[rows.length - 1] ?? null);
  }

  // segment: {until, x, y}, inserted before the row `before` (null: at the end).
  addRow(segment, before = null) {
    const row = document.createElement('tr');
    for (const key of ['until', 'x', 'y']) {
      const cell = document.createElement('td');
      const input = document.createElement('input');
      input.type = 'number';
      input.step = key === 'until' ? '0.01' : '0.001';
      input.dataset.key = key;
      input.value = String(segment[key] ?? 0);
      cell.append(input);
      row.append(cell);
    }
    const cell = document.createElement('td');
    const remove = document.createElement('button');
    remove.type = 'button';
    remove.textContent = '×';
    remove.addEventListener('click', () => {
      row.remove();
      this.relabel();
      this.edited();
    });
    cell.append(remove);
    row.append(cell);
    this.rows.insertBefore(row, before);
    this.relabel();
  }

  // Row numbers in the labels follow the rows, and match the server's zmp_schedule[i] (from 0).
  relabel() {
    [...this.rows.rows].forEach((row, i) => {
      for (const input of row.querySelectorAll('input')) input.setAttribute('aria-label', `ZMP row ${i + 1} ${input.dataset.key}`);
      row.querySelector('button').setAttribute('aria-label', `Remove ZMP row ${i + 1}`);
    });
    const full = this.rows.rows.length >= this.maxRows;
    this.addButton.disabled = full;
    this.addButton.title = full ? `The server takes at most ${this.maxRows} segments` : 'Split the last segment in two';
  }

  schedule() {
    return [...this.rows.rows].map((row) => {
      const segment = {};
      for (const input of row.querySelectorAll('input')) segment[input.dataset.key] = input.value === '' ? null : Number(input.value);
      return segment;
    });
  }

  values() {
    return { step_period: this.period.value, step_length: this.length.value, zmp_schedule: this.schedule() };
  }

  // The input a server field name refers to: step_period, zmp_schedule[2].x, ...
  inputFor(field) {
    if (field === 'step_period') return this.period.number;
    if (field === 'step_length') return this.length.number;
    const match = /^zmp_schedule\[(\d+)\](?:\.(until|x|y))?$/.exec(field);
    const row = match && this.rows.rows[Number(match[1])];
    return row ? row.querySelector(`input[data-key="${match[2] ?? 'until'}"]`) : null;
  }

  setStatus(text, kind = '') {
    this.status.textContent = text;
    this.status.dataset.kind = kind;
  }

  // walk: the frames' walk state. A fallen robot cannot change gait while walking: Apply starts
  // the new gait from a reset, and the form says so before it is pressed.
  walkState(walk) {
    this.fallen.hidden = walk === 'walking';
  }

  // Sends the form; fromReset: start it from a reset rather than change to it while walking.
  async submit({ fromReset = false } = {}) {
    clearErrors(this.form);
    this.choice.hidden = true;
    this.refusal = '';
    this.arrivedEarly = null;
    this.setStatus('Solving…');
    this.hooks.onApply();
    this.apply.disabled = true;
    this.busy = true;
    try {
      this.accepted(await api.put(fromReset ? '/api/gait?from=reset' : '/api/gait', this.values()));
    } catch (error) {
      this.setStatus('');
      this.refused(error);
    } finally {
      this.apply.disabled = false;
      this.busy = false;
    }
  }

  // solved: PUT /api/gait's answer, a gait walked now (from a reset) or pending (from the next
  // step boundary, or over the next steps).
  accepted(solved) {
    this.dirty = false;
    const solving = `Solved (${(solved.summary.solve_time * 1000).toFixed(0)} ms)`;
    this.awaiting = solved.status === 'pending';
    this.setStatus(this.awaiting ? `${solving}: applies ${solved.applies}.` : `${solving}: walking it ${solved.applies}.`, 'ok');
    // The stream may tell the arrival before the answer comes (a step boundary right after the solve).
    const early = this.arrivedEarly;
    if (this.awaiting && early && JSON.stringify(early.gait) === JSON.stringify(solved.gait)) this.taken(early);
    this.showDifference();
    this.hooks.onAccepted();
  }

  refused(error) {
    this.refusal = error.message;
    if (error.status === 422) {
      showError(this.form, { message: `Not applied, no periodic gait: ${error.message}. BopBop keeps walking the previous gait.` });
    } else if (error.code === 'transition_refused') {
      // Not a failure but a choice: the walk goes on, or it starts again with the new gait.
      this.choiceText.textContent = `Not applied: ${error.message.replace(/\. The walk goes on.*$/, '')}. BopBop keeps walking its gait.`;
      this.choice.hidden = false;
    } else {
      showError(this.form, error, (field) => this.inputFor(field));
    }
  }

  // message: a `gait` message with status "walking": a gait of the change taken at a step
  // boundary, the last one once steps_left is 0.
  taken(message) {
    if (message.steps_left > 0) {
      if (this.awaiting) this.setStatus(`On its way: ${message.steps_left} more step${message.steps_left === 1 ? '' : 's'} through gaits solved on the way.`, 'ok');
      return;
    }
    if (this.busy) this.arrivedEarly = message;
    if (this.awaiting) this.setStatus(`Walking the new gait since step ${message.step}.`, 'ok');
    else if (!this.busy && this.status.dataset.kind === 'ok') this.setStatus('');  // another page's gait: this page's news is old
    this.awaiting = false;
    this.walkingGait(message.gait);
  }

  // The walk fell, or was reset, before this page's change arrived: the change is dropped, the
  // form keeps it to apply again.
  fellBeforeArrival() {
    this.dropped('BopBop fell before the change arrived: Apply starts it from a reset.');
  }

  // GET /api/gait says no change is on its way (read again after a reset).
  noneOnItsWay() {
    this.dropped('The reset dropped the change on its way: Apply to walk it.');
  }

  dropped(why) {
    if (!this.awaiting || this.busy) return;
    this.awaiting = false;
    this.dirty = true;
    this.setStatus(why, 'warn');
    this.showDifference();
  }

  // message: the stream's `error` about a gait another page (or this one) sent. This page's own
  // refusals are said where its Apply answer is; another page's go in the status line.
  refusedElsewhere(message) {
    if (this.busy || (this.refusal && message.message.endsWith(this.refusal))) return;
    this.setStatus(message.message, 'warn');
  }
}
