// The body walked (GET and PUT /api/body): Winter's proportions for a height and a mass, each
// other parameter Winter's when left blank, or a URDF of one's own. A change restarts the walk on
// the new body, and every page, told by the stream's hello, loads again to draw it (main.js).
import * as api from './api.js';
import { clearErrors, showError } from './errors.js';

const FIELDS = ['height', 'mass', 'hip_width', 'foot_length', 'foot_width', 'trunk_mass_share'];

// "1.6 m, 60 kg (Winter's proportions); sole 243 × 88 mm" for GET /api/body.
export function describeBody(body) {
  const sole = `sole ${Math.round(body.sole.length * 1000)} × ${Math.round(body.sole.width * 1000)} mm`;
  if (!body.parameters) return `your own URDF: ${body.description}; ${sole}`;
  return `${body.parameters.height} m, ${body.parameters.mass} kg; ${sole}`;
}

export class BodyControls {
  // section: #body; reload: what a changed body does to the page (it loads again).
  constructor(section, reload = () => window.location.reload()) {
    this.section = section;
    this.reload = reload;
    this.inputs = Object.fromEntries(FIELDS.map((name) => [name, section.querySelector(`#body-${name}`)]));
    this.now = section.querySelector('#body-now');
    this.urdf = section.querySelector('#body-urdf');
    section.querySelector('#body-apply').addEventListener('click', () => this.send({ parameters: this.parameters() }));
    section.querySelector('#body-reference').addEventListener('click', () => this.send({ parameters: {} }));
    this.urdf.addEventListener('change', async () => {
      const [file] = this.urdf.files;
      if (file) await this.send({ urdf: await file.text() });
      this.urdf.value = '';
    });
    api.get('/api/body').then((body) => this.show(body), () => {});
  }

  // The fields typed; a blank one is left out (Winter's proportion, or the default height and mass).
  parameters() {
    const parameters = {};
    for (const [name, input] of Object.entries(this.inputs)) if (input.value !== '') parameters[name] = Number(input.value);
    return parameters;
  }

  async send(request) {
    clearErrors(this.section);
    try {
      this.show(await api.put('/api/body', request));
      this.reload();
    } catch (error) {
      showError(this.section, error, (field) => this.inputs[field] ?? null);
    }
  }

  show(body) {
    this.now.textContent = describeBody(body);
    for (const [name, input] of Object.entries(this.inputs)) input.value = body.parameters?.[name] ?? '';
  }
}
