// The live simulation's controls (PUT /api/sim, POST /api/sim/reset, POST /api/sim/push): pause
// and resume, speed, reset, push. What they show comes back in the state frames, so that two
// pages on one server agree.
import * as api from './api.js';
import { clearErrors, showError } from './errors.js';

export class SimControls {
  constructor(section, openapi) {
    this.section = section;
    this.pauseButton = section.querySelector('#sim-pause');
    this.speedRange = section.querySelector('#speed-range');
    this.speedNumber = section.querySelector('#speed-number');
    const speed = openapi.components.schemas.SimChange?.properties?.speed;
    if (speed?.minimum !== undefined) {
      for (const input of [this.speedRange, this.speedNumber]) Object.assign(input, { min: speed.minimum, max: speed.maximum });
    }
    section.querySelector('#speed-hint').textContent = `accepted: ${this.speedRange.min} to ${this.speedRange.max}× real time`;
    this.paused = null;  // unknown until the first frame
    this.speed = NaN;

    this.pauseButton.addEventListener('click', () => this.togglePause());
    section.querySelector('#sim-reset').addEventListener('click', () => this.reset());
    section.querySelector('#push').addEventListener('click', () => this.push());
    this.speedRange.addEventListener('input', () => { this.speedNumber.value = this.speedRange.value; });
    this.speedRange.addEventListener('change', () => this.setSpeed(Number(this.speedRange.value)));
    this.speedNumber.addEventListener('change', () => this.setSpeed(this.speedNumber.value === '' ? null : Number(this.speedNumber.value)));
  }

  async send(action) {
    clearErrors(this.section);
    try {
      await action();
    } catch (error) {
      showError(this.section, error, (field) => (field === 'speed' ? this.speedNumber : null));
    }
  }

  togglePause() {
    return this.send(() => api.put('/api/sim', { paused: !this.paused }));
  }

  reset() {
    return this.send(() => api.post('/api/sim/reset'));
  }

  setSpeed(speed) {
    return this.send(() => api.put('/api/sim', { speed }));
  }

  // One press of the speed keys: steps of 0.1 at or below real time, of 0.25 above it.
  nudgeSpeed(direction) {
    const fine = direction > 0 ? this.speed < 1 : this.speed <= 1;
    const next = Math.round((this.speed + direction * (fine ? 0.1 : 0.25)) * 100) / 100;
    return this.setSpeed(Math.min(Number(this.speedRange.max), Math.max(Number(this.speedRange.min), next)));
  }

  push() {
    const number = (id) => {
      const value = this.section.querySelector(id).value;
      return value === '' ? null : Number(value);
    };
    return this.send(() => api.post('/api/sim/push', { force: [number('#push-x'), number('#push-y'), 0], duration: number('#push-duration') }));
  }

  // frame: a `state` message. The controls show the server's state, except the field being edited.
  showState(frame) {
    if (frame.paused !== this.paused) {
      this.paused = frame.paused;
      this.pauseButton.textContent = frame.paused ? 'Resume' : 'Pause';
      this.pauseButton.setAttribute('aria-pressed', String(frame.paused));
    }
    if (frame.speed !== this.speed) {
      this.speed = frame.speed;
      if (document.activeElement !== this.speedNumber) this.speedNumber.value = String(frame.speed);
      if (document.activeElement !== this.speedRange) this.speedRange.value = String(frame.speed);
    }
  }
}
