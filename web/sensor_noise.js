// The sensor noise of the live walk (PUT /api/sim {"noise"}): the built-in feedback reads its
// encoders and the sole's pressure with seeded Gaussian noise from the next motion cycle
// (docs/online.md, "Sensor noise on the built-in feedback"); Clear has it read the true state.
import * as api from './api.js';
import { clearErrors, showError } from './errors.js';

// "encoders 0.5 mrad, 5 mrad/s; pressure 2 mm; seed 1" for GET /api/sim's noise, "none" for null.
export function describeNoise(noise) {
  if (!noise) return 'none';
  const milli = (x) => Math.round(x * 1e4) / 10;
  return `encoders ${milli(noise.encoder_angle)} mrad, ${milli(noise.encoder_rate)} mrad/s; pressure ${milli(noise.cop)} mm; seed ${noise.seed}`;
}

export class SensorNoiseControls {
  constructor(fieldset) {
    this.section = fieldset.closest('section');  // errors find their slot from there: the fieldset is data-field="noise"
    this.inputs = {
      encoder_angle: fieldset.querySelector('#noise-angle'),
      encoder_rate: fieldset.querySelector('#noise-rate'),
      cop: fieldset.querySelector('#noise-cop'),
      seed: fieldset.querySelector('#noise-seed'),
    };
    this.now = fieldset.querySelector('#noise-now');
    fieldset.querySelector('#noise-set').addEventListener('click', () => this.set());
    fieldset.querySelector('#noise-clear').addEventListener('click', () => this.send(null));
    api.get('/api/sim').then((sim) => this.show(sim.noise), () => {});
  }

  // The fields in their page units (mrad, mrad/s, mm) to the API's (rad, rad/s, m); a blank one is
  // left out (no noise there, seed 1).
  set() {
    const scales = { encoder_angle: 1e-3, encoder_rate: 1e-3, cop: 1e-3, seed: 1 };
    const noise = {};
    for (const [name, input] of Object.entries(this.inputs)) if (input.value !== '') noise[name] = Number(input.value) * scales[name];
    return this.send(noise);
  }

  async send(noise) {
    clearErrors(this.section);
    try {
      this.show((await api.put('/api/sim', { noise })).sim.noise);
    } catch (error) {
      showError(this.section, error, (field) => this.inputs[field.replace(/^noise\./, '')] ?? null);
    }
  }

  show(noise) {
    this.now.textContent = describeNoise(noise);
  }
}
