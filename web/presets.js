// Saved gait parameters (GET/PUT/DELETE /api/presets): load one into the gait form, save the
// form under a name, delete one (both asked first when they lose a preset). Presets live on the
// server's disk, shared by every page: the list follows the stream's `presets` messages.
import * as api from './api.js';
import { confirmAction } from './confirm.js';
import { runInCard } from './errors.js';

export class Presets {
  // reloadPage: what a change of body does to the page (it loads again to draw the new body).
  constructor(section, gaitControls, reloadPage = () => window.location.reload()) {
    this.section = section;
    this.gait = gaitControls;
    this.reloadPage = reloadPage;
    this.select = section.querySelector('#preset-select');
    this.name = section.querySelector('#preset-name');
    this.status = section.querySelector('#preset-status');
    this.listError = null;  // what reload() said in the error line, if it failed
    section.querySelector('#preset-load').addEventListener('click', () => this.run(() => this.load()));
    section.querySelector('#preset-save').addEventListener('click', () => this.run(() => this.save()));
    section.querySelector('#preset-delete').addEventListener('click', () => this.run(() => this.remove()));
  }

  run(action) {
    return runInCard(this.section, this.status, action);
  }

  async refresh(selected = this.select.value) {
    const { presets } = await api.get('/api/presets');
    const options = presets.map(({ name }) => new Option(name, name, false, name === selected));
    if (options.length === 0) options.push(new Option('(none saved)', '', true, true));
    this.select.replaceChildren(...options);
  }

  // refresh() for the page rather than a button (at start-up, after a server restart). The list
  // alone would look empty, as if none were saved, so a failure is said in the section's error
  // line, until a later reload succeeds or a button is used.
  async reload() {
    const line = this.section.querySelector('.error[data-field=""]');
    try {
      await this.refresh();
      if (line.textContent === this.listError) line.textContent = '';
    } catch (error) {
      this.listError = line.textContent = `The saved presets could not be listed: ${error.message}`;
    }
  }

  path(name) {
    return `/api/presets/${encodeURIComponent(name)}`;
  }

  // A preset saved on another body walks on that body (asked first: the walk starts again, and the
  // page loads again to draw it); one saved on this body fills the gait form.
  async load() {
    if (!this.select.value) return;
    const { name, gait, body, same_body: sameBody } = await api.get(this.path(this.select.value));
    if (!sameBody) {
      const which = body?.parameters ? `${body.parameters.height} m, ${body.parameters.mass} kg` : 'its own URDF';
      if (!(await confirmAction(`Preset ${name} was saved on another body (${which}). Walk it on that body?`, 'Change body'))) return;
      await api.put('/api/body', { ...(body ?? { parameters: {} }), gait });
      this.reloadPage();
      return;
    }
    this.gait.fill(gait);
    this.gait.dirty = true;  // loaded, not walked: Apply walks it
    this.gait.setStatus(`Preset ${name} loaded into the form: Apply to walk it.`, 'warn');
  }

  // The name as typed: the server judges it, and its refusal names what was typed, not how the
  // path encoded it.
  async save() {
    const name = this.name.value;
    if (name === '') throw new Error('Type a name to save the gait form under.');
    const listed = [...this.select.options].some((option) => option.value === name);
    if (listed && !(await confirmAction(`Overwrite the preset ${name} with the gait form?`, 'Overwrite'))) return;
    try {
      await api.put(this.path(name), this.gait.values());
    } catch (error) {
      error.message = error.message.replaceAll(`'${encodeURIComponent(name)}'`, `'${name}'`);
      throw error;
    }
    await this.refresh(name);
    this.status.textContent = `Saved as preset ${name}.`;
  }

  async remove() {
    const name = this.select.value;
    if (!name || !(await confirmAction(`Delete the preset ${name}? This cannot be undone.`, 'Delete'))) return;
    await api.del(this.path(name));
    await this.refresh('');
    this.status.textContent = `Preset ${name} deleted.`;
  }
}
