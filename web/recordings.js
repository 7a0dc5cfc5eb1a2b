// The Recordings card (docs/web.md): record the live walk on the server (start and stop, or keep
// its last seconds), the server's recordings listed with Replay, their MCAP and CSV, and Delete,
// and a local .mcap file opened or dropped on the 3D view. A replay goes to the timeline, with
// the gaits the recording walked shown here, read-only, until the timeline is back to live.
import * as api from './api.js';
import { confirmAction } from './confirm.js';
import { runInCard, showError } from './errors.js';
import { readRecording, seconds } from './recording.js';

const MIB = 1024 * 1024;

// A name for a recording nobody named: the local date and time, as the server accepts names.
function timestampName() {
  const d = new Date();
  const two = (n) => String(n).padStart(2, '0');
  return `walk-${d.getFullYear()}${two(d.getMonth() + 1)}${two(d.getDate())}-${two(d.getHours())}${two(d.getMinutes())}${two(d.getSeconds())}`;
}

function size(bytes) {
  return bytes >= MIB ? `${(bytes / MIB).toFixed(1)} MiB` : `${Math.max(1, Math.round(bytes / 1024))} KiB`;
}

// "0.75 s, 0.204 m, 3 ZMP segments".
function gaitText(gait) {
  return `${gait.step_period} s, ${gait.step_length} m, ${gait.zmp_schedule.length} ZMP segments`;
}

export class Recordings {
  // replay(recording, name): hands a recording (readRecording's) to the timeline.
  constructor(section, dropZone, replay) {
    this.section = section;
    this.replay = replay;
    const $ = (selector) => section.querySelector(selector);
    this.name = $('#recording-name');
    this.last = $('#recording-last');
    this.recordButton = $('#recording-record');
    this.list = $('#recording-list');
    this.status = $('#recording-status');
    this.walked = $('#recording-walked');
    this.recording = false;  // the server's recorder is running
    this.recordButton.addEventListener('click', () => this.run(() => (this.recording ? this.stop() : this.start())));
    $('#recording-keep').addEventListener('click', () => this.run(() => this.keepLast()));
    $('#recording-file').addEventListener('change', (event) => this.openFiles(event.target.files));
    this.acceptDrops(dropZone);
  }

  run(action) {
    return runInCard(this.section, this.status, action);
  }

  // The name typed, or a timestamp (shown in the field, so that the person sees what it was called).
  chosenName() {
    if (this.name.value === '') this.name.value = timestampName();
    return this.name.value;
  }

  async start() {
    const name = this.chosenName();
    await api.post('/api/recorder/start', { name });
    this.showRecorder(true);
    this.status.textContent = `Recording ${name}…`;
  }

  async stop() {
    const kept = await api.post('/api/recorder/stop');
    this.showRecorder(false);
    this.name.value = '';
    await this.kept(kept);
  }

  async keepLast() {
    const kept = await api.post('/api/recordings', { name: this.chosenName(), last: Number(this.last.value) });
    this.name.value = '';
    await this.kept(kept);
  }

  async kept(recording) {
    await this.refresh();
    this.status.textContent = `Kept ${recording.name}: ${recording.frames} frames, ${(recording.end - recording.start).toFixed(1)} s of the walk.`;
  }

  showRecorder(recording) {
    this.recording = recording;
    this.recordButton.textContent = recording ? 'Stop recording' : 'Record';
    this.recordButton.setAttribute('aria-pressed', String(recording));
  }

  // The recorder's state and the list, for the page rather than a button (start-up, a restart).
  async reload() {
    try {
      this.showRecorder((await api.get('/api/recorder')).recording);
      await this.refresh();
    } catch (error) {
      showError(this.section, new Error(`The recordings could not be listed: ${error.message}`));
    }
  }

  async refresh() {
    const { recordings } = await api.get('/api/recordings');
    this.list.replaceChildren(...recordings.map((r) => this.item(r)));
    if (recordings.length === 0) this.list.append(Object.assign(document.createElement('li'), { textContent: '(none kept)' }));
  }

  // One recording: its name and size, Replay, its two downloads, Delete.
  item({ name, bytes, href }) {
    const li = document.createElement('li');
    li.dataset.name = name;
    const label = Object.assign(document.createElement('span'), { textContent: `${name} (${size(bytes.mcap)})` });
    const replay = Object.assign(document.createElement('button'), { type: 'button', textContent: 'Replay' });
    replay.addEventListener('click', () => this.run(() => this.replayKept(name, href.mcap)));
    const links = [['MCAP', href.mcap], ['CSV', href.csv]].map(([text, url]) => Object.assign(document.createElement('a'),
      { textContent: text, href: url, download: `${name}.${text.toLowerCase()}` }));
    const remove = Object.assign(document.createElement('button'), { type: 'button', textContent: 'Delete' });
    remove.addEventListener('click', () => this.run(() => this.remove(name)));
    li.append(label, replay, ...links, remove);
    return li;
  }

  async replayKept(name, href) {
    const response = await fetch(href);
    if (!response.ok) throw new Error(`${name} could not be downloaded (HTTP ${response.status})`);
    this.show(name, readRecording(await response.arrayBuffer()));
  }

  async remove(name) {
    if (!(await confirmAction(`Delete the recording ${name}? This cannot be undone.`, 'Delete'))) return;
    await api.del(`/api/recordings/${encodeURIComponent(name)}`);
    await this.refresh();
    this.status.textContent = `Recording ${name} deleted.`;
  }

  // A file the person chose or dropped: read in the page, never sent to the server.
  async openFiles(files) {
    const file = files?.[0];
    if (!file) return;
    await this.run(async () => this.show(file.name, readRecording(await file.arrayBuffer())));
  }

  acceptDrops(zone) {
    zone.addEventListener('dragover', (event) => {
      if ([...event.dataTransfer.types].includes('Files')) event.preventDefault();  // allows the drop
    });
    zone.addEventListener('drop', (event) => {
      event.preventDefault();
      this.openFiles(event.dataTransfer.files);
    });
  }

  // recording: readRecording's; what was walked is listed, then the timeline replays it.
  show(name, recording) {
    const items = recording.gaits.map((g) => Object.assign(document.createElement('li'),
      { textContent: `from ${seconds(g.timestamp).toFixed(2)} s: ${gaitText(g.gait)}` }));
    this.walked.querySelector('ul').replaceChildren(...items);
    this.walked.querySelector('span').textContent = name;
    this.walked.hidden = false;
    this.replay(recording, name);
    this.status.textContent = `Replaying ${name}: ${recording.states.length} frames.`;
  }

  // The timeline is back to live: the replayed gaits are no longer what is shown.
  live() {
    this.walked.hidden = true;
  }
}
