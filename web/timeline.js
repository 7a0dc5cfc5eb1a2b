// The timeline under the 3D view: a track over the frames a FrameHistory holds, with its marks,
// a cursor to drag, Pause and Play of the view at 0.1x to 4x, a frame back or forward, and Live.
// The view is 'live' (each frame drawn as it comes), 'review' (the live history drawn at the
// cursor while new frames keep filling it) or 'replay' (another history, a recording, drawn the
// same way; read-only). The walk on the server never stops for it. A span set on the track is
// what the video and the CSV export.
import { csvOf, download, VideoRecorder } from './export.js';

const DISPLAY_RATE = 60;     // frames per s of wall time: the stream's display rate (api.md)
const TRAIL_FRAMES = 1800;   // frames drawn again into the ground marks on a jump: the pen trail's length (marks.js)
const MARK_COLOURS = { step: '#9aa4b2', gait: '#e89a00', push: '#c0262d', reset: '#1d2330', fall: '#8a2be2' };

export class Timeline {
  // elements: the timeline's controls (index.html, #timeline); view: main.js's LiveView (draw,
  // drawSpan, marks, plots, viewer, restoreSchedule); history: the live FrameHistory.
  constructor(elements, view, history) {
    this.elements = elements;
    this.view = view;
    this.liveHistory = history;
    this.shown = history;
    this.mode = 'live';
    this.name = '';
    this.position = 0;          // the serial (FrameHistory.pushed count) of the frame at the cursor; fractional while playing
    this.drawnSerial = NaN;     // the serial drawn, in `shown`
    this.drawnTime = NaN;       // s: the simulated time of the frame drawn, live or not
    this.playing = false;
    this.speed = 1;
    this.span = null;           // {from, to}: serials in `shown`
    this.spanStart = NaN;
    this.recorder = null;       // a VideoRecorder while a video is made
    this.spanVideo = false;     // the video stops at the span's end
    this.lastTick = NaN;
    this.shownLabel = '';
    this.trackDrawn = '';       // what the track was drawn from, so that a still page draws nothing
    this.sourceListeners = [];
    this.bindControls();
  }

  // 'live' | 'review' | 'replay'.
  source() {
    return this.mode;
  }

  // listener(source) when the view changes source ('live', 'review', 'replay'): e.g. a replay's
  // panel hidden once the view is live again.
  onSource(listener) {
    this.sourceListeners.push(listener);
    return this;
  }

  // frame: a live `state` message. Kept in the live history; drawn only when the view is live.
  takeLive(frame) {
    this.liveHistory.push(frame);
    if (this.mode !== 'live') return;
    this.view.draw(frame);
    this.drawnTime = frame.time;
  }

  // The live history's walk is another one (a restarted server): it starts empty.
  clearLive() {
    this.liveHistory.clear();
    if (this.mode === 'review') this.live();
  }

  // Shows `history` (a recording) instead of the live one, from its start, playing; `name` is
  // said on the timeline and `gait` (api.md's gait object, if known) drawn on the sole.
  replay(history, { name, gait } = {}) {
    this.enter('replay', history);
    this.name = name ?? 'recording';
    if (gait) this.view.marks.setSchedule(gait.zmp_schedule, gait.step_period);
    this.position = history.first;
    this.playing = true;
  }

  // Back to the live view: the newest live frame is drawn, and every frame after it.
  live() {
    if (this.mode === 'replay') this.view.restoreSchedule();
    this.enter('live', this.liveHistory);
    if (this.liveHistory.length > 0) this.drawSerial(this.liveHistory.pushed - 1);
    this.view.plots.resume(this.liveHistory);
  }

  enter(mode, history) {
    const changed = mode !== this.mode;
    this.mode = mode;
    this.shown = history;
    this.playing = false;
    this.drawnSerial = NaN;
    this.span = null;
    this.spanStart = NaN;
    this.spanVideo = false;  // a video being made goes on until stopped
    if (changed) for (const listener of this.sourceListeners) listener(mode);
  }

  // Into review at the newest live frame, when the view is live.
  review() {
    if (this.mode !== 'live') return;
    this.enter('review', this.liveHistory);
    this.position = this.liveHistory.pushed - 1;
  }

  togglePlay() {
    if (this.mode === 'live' || this.playing) this.pause();
    else this.playing = true;
  }

  pause() {
    this.review();
    this.playing = false;
  }

  // Moves the cursor `frames` on (negative: back); the view pauses.
  stepBy(frames) {
    this.pause();
    this.position = this.clampSerial(Math.round(this.position) + frames);
  }

  clampSerial(serial) {
    return Math.min(this.shown.pushed - 1, Math.max(this.shown.first, serial));
  }

  // Once per animation frame (the viewer's beforeRender): plays on, draws the frame at the
  // cursor when it moved, and the track.
  tick(now) {
    const elapsed = Number.isFinite(this.lastTick) ? Math.min(now - this.lastTick, 250) : 0;  // ms; a hidden tab does not jump
    this.lastTick = now;
    if (this.mode !== 'live') {
      if (this.playing) this.playOn(elapsed);
      this.position = this.clampSerial(this.position);
      if (this.shown.length > 0 && Math.floor(this.position) !== this.drawnSerial) this.drawSerial(Math.floor(this.position));
    }
    this.drawTrack();
    this.showState();
  }

  // The cursor moves on by the frames of `elapsed` ms at the playback speed; at the end of the
  // span being filmed the video stops, at the newest live frame the view is live again, at the
  // end of a recording it pauses.
  playOn(elapsed) {
    this.position += (elapsed / 1000) * DISPLAY_RATE * this.speed;
    if (this.spanVideo && this.position >= this.span.to) {
      this.position = this.span.to;
      this.playing = false;
      this.stopVideo().catch((error) => this.exportFailed('video', error));
    } else if (this.position >= this.shown.pushed - 1) {
      if (this.mode === 'review') this.live();
      else this.playing = false;
    }
  }

  // Draws the frame of `serial`: after the one drawn (playing on), the frames between go into the
  // ground marks; otherwise they are drawn again from up to a trail's length before it.
  drawSerial(serial) {
    const history = this.shown, to = serial - history.first;
    const drawn = this.drawnSerial - history.first;
    let from;
    if (drawn >= 0 && to > drawn && to - drawn <= TRAIL_FRAMES && history.walkStart(to) <= drawn) {
      from = drawn + 1;
    } else {
      this.view.marks.clear();
      from = Math.max(history.walkStart(to), to - TRAIL_FRAMES + 1);
    }
    this.view.drawSpan(history, from, to);
    this.view.plots.review(history, to);
    this.drawnSerial = serial;
    this.drawnTime = history.timeAt(to);
  }

  // The span to export starts (or ends) at the cursor.
  spanFrom() {
    this.spanStart = Math.round(this.cursorSerial());
    this.span = null;
  }

  spanTo() {
    const end = Math.round(this.cursorSerial());
    const start = Number.isFinite(this.spanStart) ? this.spanStart : this.shown.first;
    this.span = { from: Math.min(start, end), to: Math.max(start, end) };
  }

  cursorSerial() {
    return this.mode === 'live' ? this.shown.pushed - 1 : this.position;
  }

  // The span to export as indices of the history shown: the span set (what is still held of
  // it), else all it holds.
  exportRange() {
    const first = this.shown.first;
    if (this.span && this.span.to >= first) return { from: Math.max(0, this.span.from - first), to: this.span.to - first };
    return { from: 0, to: this.shown.length - 1 };
  }

  async exportPng() {
    download(await this.view.viewer.capture(), `bopbop-${this.fileTime()}.png`);
  }

  exportCsv() {
    const { from, to } = this.exportRange();
    download(new Blob([csvOf(this.shown, from, to)], { type: 'text/csv' }), `bopbop-${this.fileTime()}.csv`);
  }

  // A video of the span set, played back at the playback speed; without a span, of the view
  // from now until the button is pressed again.
  async toggleVideo() {
    if (this.recorder) return this.stopVideo();
    const span = this.span !== null && this.span.to >= this.shown.first ? this.span : null;
    this.recorder = new VideoRecorder(this.view.viewer.canvas, DISPLAY_RATE);
    if (span) {
      this.pause();  // a span set while live: its frames are played back, not the live ones
      this.span = span;
      this.position = this.clampSerial(span.from);
      this.drawSerial(this.position);
    }
    this.spanVideo = span !== null;
    // The recorder takes frames from start() on; its start event may come a while later on a
    // busy machine, and a span played only then would begin with that wait as a still frame.
    const started = this.recorder.start();
    if (this.spanVideo) this.playing = true;
    await started;
  }

  async stopVideo() {
    const recorder = this.recorder;
    this.recorder = null;
    this.spanVideo = false;
    download(await recorder.stop(), `bopbop-${this.fileTime()}.webm`);
  }

  // A browser without MediaRecorder or WebM, or a canvas it cannot read: nothing is downloaded,
  // and the console says why.
  exportFailed(what, error) {
    this.recorder = null;
    this.spanVideo = false;
    console.warn(`BopBop: the ${what} could not be made:`, error);
  }

  fileTime() {
    return `${this.mode === 'replay' ? `${this.name}-` : ''}t${this.drawnTime.toFixed(2)}`;
  }

  // What the diagnostic handle gives: {source, playing, speed, index and time (s) of the frame
  // drawn, cursor (the index the cursor is on, drawn at the next animation frame), frames,
  // start and end (s, the oldest and newest held), span, recording, marks}.
  state() {
    const history = this.shown, frames = history.length;
    const marks = [];
    history.forEachMark(({ time, kind, label }, index) => marks.push({ time, kind, label, index }));
    return {
      source: this.mode, playing: this.playing, speed: this.speed, frames, time: this.drawnTime,
      index: this.mode === 'live' ? frames - 1 : this.drawnSerial - history.first,
      cursor: this.mode === 'live' ? frames - 1 : Math.floor(this.clampSerial(this.position)) - history.first,
      start: frames ? history.timeAt(0) : null, end: frames ? history.timeAt(frames - 1) : null,
      span: this.span && this.exportRange(), recording: this.recorder !== null, marks,
    };
  }

  bindControls() {
    const { play, back, forward, speed, live, from, to, png, video, csv } = this.elements;
    play.addEventListener('click', () => this.togglePlay());
    back.addEventListener('click', () => this.stepBy(-1));
    forward.addEventListener('click', () => this.stepBy(1));
    speed.addEventListener('change', () => { this.speed = Number(speed.value); });
    live.addEventListener('click', () => this.live());
    from.addEventListener('click', () => this.spanFrom());
    to.addEventListener('click', () => this.spanTo());
    png.addEventListener('click', () => this.exportPng().catch((error) => this.exportFailed('picture', error)));
    video.addEventListener('click', () => this.toggleVideo().catch((error) => this.exportFailed('video', error)));
    csv.addEventListener('click', () => this.exportCsv());
    this.bindTrack();
  }

  // The cursor follows the pointer while a button is held on the track. The track's scale is
  // the one of the pointer's press until it is let go: the frame under the pointer stays there
  // while the history grows.
  bindTrack() {
    const { track } = this.elements;
    let scale = { first: 0, frames: 0 };  // the history's first serial and length at the press
    const seekTo = (event) => {
      const box = track.getBoundingClientRect();
      const fraction = Math.min(1, Math.max(0, (event.clientX - box.left - 1) / (box.width - 2)));
      this.pause();
      this.position = this.clampSerial(scale.first + Math.round(fraction * (scale.frames - 1)));
    };
    track.addEventListener('pointerdown', (event) => {
      if (this.shown.length === 0) return;
      scale = { first: this.shown.first, frames: this.shown.length };
      track.setPointerCapture(event.pointerId);
      seekTo(event);
    });
    track.addEventListener('pointermove', (event) => {
      if (track.hasPointerCapture(event.pointerId)) seekTo(event);
    });
  }

  // The track: what the history holds left to right, the span, the marks and the cursor.
  drawTrack() {
    const { track } = this.elements;
    const width = Math.round(track.clientWidth * devicePixelRatio), height = Math.round(track.clientHeight * devicePixelRatio);
    if (width === 0) return;  // hidden (the analysis tab)
    if (track.width !== width || track.height !== height) Object.assign(track, { width, height });
    const history = this.shown, cursor = this.mode === 'live' ? history.length - 1 : this.drawnSerial - history.first;
    const drawn = `${this.mode} ${width} ${height} ${history.pushed} ${history.marked} ${cursor} ${this.span?.from} ${this.span?.to}`;
    if (drawn === this.trackDrawn) return;
    this.trackDrawn = drawn;
    const ctx = track.getContext('2d');
    const x = (index) => (history.length > 1 ? (index / (history.length - 1)) * (width - 2) + 1 : width - 1);
    ctx.clearRect(0, 0, width, height);
    ctx.fillStyle = '#e8ebf0';
    ctx.fillRect(0, height * 0.3, width, height * 0.4);
    const span = this.span ? this.exportRange() : null;
    if (span) {
      ctx.fillStyle = 'rgb(36 88 198 / 0.25)';
      ctx.fillRect(x(span.from), 0, Math.max(1, x(span.to) - x(span.from)), height);
    }
    history.forEachMark((mark, index) => {
      ctx.fillStyle = MARK_COLOURS[mark.kind] ?? '#5d6678';
      const tall = mark.kind === 'step' ? 0.3 : 0;
      ctx.fillRect(Math.round(x(index)), height * tall, Math.max(1, devicePixelRatio), height * (1 - 2 * tall));
    });
    ctx.fillStyle = '#2458c6';
    ctx.fillRect(Math.round(x(cursor)) - devicePixelRatio, 0, 2 * devicePixelRatio, height);
  }

  // The buttons and the label say the view's state; text is written only when it changes.
  showState() {
    const { play, status, live, video, track } = this.elements;
    const paused = this.mode === 'live' || !this.playing;
    const label = this.label();
    if (label === this.shownLabel && play.dataset.paused === String(paused) && video.dataset.recording === String(this.recorder !== null)) return;
    this.shownLabel = label;
    status.textContent = label;
    play.dataset.paused = String(paused);
    play.textContent = this.mode !== 'live' && !this.playing ? 'Play' : 'Pause';
    live.disabled = this.mode === 'live';
    video.dataset.recording = String(this.recorder !== null);
    video.textContent = this.recorder ? 'Stop video' : 'Video';
    track.setAttribute('aria-valuetext', label);
  }

  label() {
    if (this.mode === 'live') return 'Live';
    const time = `t ${this.drawnTime.toFixed(2)} s`;
    if (this.mode === 'replay') return `Replaying ${this.name}, ${time}`;
    const behind = this.liveHistory.length > 0 ? (this.liveHistory.pushed - 1 - Math.floor(this.position)) / DISPLAY_RATE : 0;
    return `Reviewing ${time} (${behind.toFixed(1)} s behind live)`;
  }
}
