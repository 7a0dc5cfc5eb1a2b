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
  // model: GET /api/model; openapi: GET /api/openapi.json; onSchedule(rows): the edited schedule
  constructor(form, model, openapi, onSchedule) {
    this.form = form;
    this.onSchedule = onSchedule;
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
    this.walking = null;  // the gait being walked, for Revert
    this.dirty = false;   // edited since last filled: a gait announced by the server must not overwrite it

    form.querySelector('#zmp-add').addEventListener('click', () => {
      this.addRow();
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
    this.onSchedule(this.schedule().filter((s) => [s.until, s.x, s.y].every(Number.isFinite)));
  }

  // gait: {step_period, step_length, zmp_schedule}
  fill(gait) {
    this.period.value = gait.step_period;
    this.length.value = gait.step_length;
    this.rows.replaceChildren();
    for (const segment of gait.zmp_schedule) this.addRow(segment);
    this.dirty = false;
    clearErrors(this.form);
    this.onSchedule(gait.zmp_schedule);
  }

  // The server announced the gait it walks: shown unless the person is editing another one.
  walkingGait(gait) {
    this.walking = gait;
    if (!this.dirty) this.fill(gait);
  }

  addRow(segment = { until: 1, x: 0, y: 0 }) {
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
    this.rows.append(row);
    this.relabel();
  }

  // Row numbers in the labels follow the rows, and match the server's zmp_schedule[i] (from 0).
  relabel() {
    [...this.rows.rows].forEach((row, i) => {
      for (const input of row.querySelectorAll('input')) input.setAttribute('aria-label', `ZMP row ${i + 1} ${input.dataset.key}`);
      row.querySelector('button').setAttribute('aria-label', `Remove ZMP row ${i + 1}`);
    });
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

  async submit() {
    clearErrors(this.form);
    this.setStatus('Solving…');
    this.apply.disabled = true;
    try {
      const solved = await api.put('/api/gait', this.values());
      this.dirty = false;
      this.setStatus(`Solved (${(solved.summary.solve_time * 1000).toFixed(0)} ms): applies at the next step boundary.`, 'ok');
    } catch (error) {
      this.setStatus('');
      if (error.status === 422) {
        showError(this.form, { message: `Not applied, no periodic gait: ${error.message}. BopBop keeps walking the previous gait.` });
      } else {
        showError(this.form, error, (field) => this.inputFor(field));
      }
    } finally {
      this.apply.disabled = false;
    }
  }
}
