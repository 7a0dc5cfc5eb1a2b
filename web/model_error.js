// The model error of the live walk (PUT /api/sim {"mismatch"}): one link's mass scaled and its
// mass centre moved forward, simulated from the next motion cycle while the controller keeps the
// model it knows (docs/online.md, "Model uncertainty"); Clear simulates the model itself again.
import * as api from './api.js';
import { clearErrors, showError } from './errors.js';

// "trunk: mass ×1.15, mass centre +20 mm" for GET /api/sim's mismatch, "none" for [].
export function describeMismatch(mismatch) {
  if (!mismatch?.length) return 'none';
  return mismatch.map((m) => `${m.link}: mass ×${m.mass_scale}, mass centre ${m.com_shift[0] >= 0 ? '+' : ''}${Math.round(m.com_shift[0] * 1000)} mm`).join('; ');
}

export class ModelErrorControls {
  // fieldset: #model-error; model: GET /api/model (the links with mass are offered).
  constructor(fieldset, model) {
    this.section = fieldset.closest('section');  // errors find their slot from there: the fieldset is data-field="mismatch"
    this.link = fieldset.querySelector('#mismatch-link');
    this.mass = fieldset.querySelector('#mismatch-mass');
    this.shift = fieldset.querySelector('#mismatch-shift');
    this.now = fieldset.querySelector('#mismatch-now');
    for (const link of model.links.filter((l) => l.mass > 0)) this.link.add(new Option(link.name, link.name, link.name === 'trunk', link.name === 'trunk'));
    fieldset.querySelector('#mismatch-set').addEventListener('click', () => this.set());
    fieldset.querySelector('#mismatch-clear').addEventListener('click', () => this.send([]));
    api.get('/api/sim').then((sim) => this.show(sim.mismatch), () => {});
  }

  set() {
    const number = (input) => (input.value === '' ? null : Number(input.value));
    const shift = number(this.shift);
    return this.send([{ link: this.link.value, mass_scale: number(this.mass), com_shift: [shift === null ? null : shift / 1000, 0, 0] }]);
  }

  async send(mismatch) {
    clearErrors(this.section);
    try {
      this.show((await api.put('/api/sim', { mismatch })).sim.mismatch);
    } catch (error) {
      const inputs = { mass_scale: this.mass, com_shift: this.shift, link: this.link };
      showError(this.section, error, (field) => inputs[field.replace(/^mismatch\[\d+\]\./, '').replace(/\[\d+\]$/, '')] ?? null);
    }
  }

  show(mismatch) {
    this.now.textContent = describeMismatch(mismatch);
  }
}
