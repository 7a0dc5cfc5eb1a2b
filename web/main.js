// BopBop's page: connects the stream, fetches the model and the live gait, builds the view and
// the controls, then draws what the stream sends. Each module has one job; this one only wires
// them, in the steps that start() at the bottom names.
import * as api from './api.js';
import { PaperFigures, Sweep } from './analysis.js';
import { CameraRig } from './cameras.js';
import { StreamClient } from './client.js';
import { ConnectionIndicator } from './connection.js';
import { GaitControls } from './controls.js';
import { FallNotice } from './fall.js';
import { clearUnreachable } from './errors.js';
import { Ghost } from './ghost.js';
import { bindShortcuts } from './keyboard.js';
import { FrameHistory, PARTS } from './history.js';
import { GroundMarks } from './marks.js';
import { Metrics } from './metrics.js';
import { BodyControls } from './body.js';
import { ModelErrorControls } from './model_error.js';
import { SensorNoiseControls } from './sensor_noise.js';
import { LivePlots } from './plots.js';
import { Presets } from './presets.js';
import { Preview } from './preview.js';
import { PreviewSummary } from './preview_summary.js';
import { historyOf } from './recording.js';
import { Recordings } from './recordings.js';
import { Robot } from './robot.js';
import { SimControls } from './sim.js';
import { SoleDrawing } from './sole_drawing.js';
import { GaitSummary } from './summary.js';
import { Tabs } from './tabs.js';
import { Timeline } from './timeline.js';
import { Viewer } from './viewer.js';

const $ = (id) => document.getElementById(id);
const connection = new ConnectionIndicator($('connection'));
const metrics = new Metrics();

// The page's diagnostic handle, for the browser tests and for a person in the console.
// camera(), plots(), preview(), timeline(), drawnPose() and replayFrames() are set once the view
// is built.
const diagnostics = {
  metrics: (since) => metrics.summary(since), camera: () => null, plots: () => null, preview: () => null,
  timeline: () => null, drawnPose: () => null, replayFrames: () => null,
};
const HISTORY_FRAMES = 7200;  // 120 s of frames at the display rate (60 Hz)
globalThis.bopbop = diagnostics;

// The server's session, named by the stream's hello: another id than the last one is a
// restarted server.
class ServerSession {
  constructor() {
    this.id = null;  // none before the first hello
  }

  // Takes the session id of `hello`; true when it is not the one before (the first is no restart).
  restartedBy(hello) {
    const restarted = this.id !== null && hello.session !== this.id;
    this.id = hello.session;
    return restarted;
  }
}

// The stream connects first, while the page is built. Until wireStream gives it the page's
// handlers, frames are not drawn (the next one is 17 ms behind) and a hello only sets the
// session, so that a later one tells a restart.
function connectStream() {
  const session = new ServerSession();
  const client = new StreamClient(`${location.protocol === 'https:' ? 'wss' : 'ws'}://${location.host}/ws`)
    .onStatus((state, detail) => {
      if (state === 'open') {
        metrics.mark('stream-open');
        clearUnreachable(document);
      }
      connection.show(state, detail);
    })
    .on('hello', (hello) => session.restartedBy(hello));
  client.connect();
  return { client, session };
}

// {model, openapi, liveGait}. Until the server answers: retry with backoff rather than leave a
// dead page.
async function fetchStartup() {
  for (let delay = 500; ; delay = Math.min(2 * delay, 5000)) {
    try {
      const [model, openapi, liveGait] = await Promise.all([api.get('/api/model'), api.get('/api/openapi.json'), api.get('/api/gait')]);
      return { model, openapi, liveGait };
    } catch (error) {
      connection.show('failed', `${error.message}; retrying`);
      await new Promise((resolve) => setTimeout(resolve, delay));
    }
  }
}

// The HUD over the 3D view; it writes text only when the text changes.
class Hud {
  constructor() {
    this.fields = { time: $('hud-time'), step: $('hud-step'), support: $('hud-support'), speed: $('hud-speed'), control: $('hud-control') };
    this.shown = {};
  }

  set(key, text) {
    if (this.shown[key] !== text) this.fields[key].textContent = this.shown[key] = text;
  }

  show(frame) {
    this.set('time', frame.time.toFixed(2));
    this.set('step', String(frame.step));
    this.set('support', frame.support_foot);
    this.set('speed', String(frame.speed));
    // Who is in charge of the torques: an external controller shows its missed deadlines.
    const misses = frame.controller_misses === 1 ? '1 miss' : `${frame.controller_misses} misses`;
    this.set('control', frame.controller === 'external' ? `external, ${misses}` : 'built-in');
  }
}

// The camera rig and its buttons in the header, which show the mode in force.
function buildCameras(viewer) {
  const cameras = new CameraRig(viewer.camera, viewer.canvas, () => viewer.requestRender());
  const buttons = [...document.querySelectorAll('[data-camera]')];
  for (const button of buttons) button.addEventListener('click', () => cameras.setMode(button.dataset.camera));
  $('camera-reset').addEventListener('click', () => cameras.resetView());
  cameras.onModeChange((mode) => {
    for (const button of buttons) button.setAttribute('aria-pressed', String(button.dataset.camera === mode));
    viewer.requestRender();
  });
  return cameras;
}

// What the Live tab draws from the state frames: the 3D view (robot, ground marks, cameras), the
// HUD and the live plots. draw(frame) takes a frame in; the view draws at its next animation frame.
class LiveView {
  constructor(model) {
    this.pelvis = model.pelvis;
    this.viewer = new Viewer($('scene'));
    this.viewer.init();
    metrics.mark('renderer');
    this.robot = new Robot(model);
    this.marks = new GroundMarks(model, this.robot);
    this.ghost = new Ghost(model, this.robot);
    this.viewer.scene.add(this.robot.root, this.marks.group, this.ghost.group);
    // Only a head start: the first draw compiles whatever is left, and three.js reports a shader
    // that fails there itself. A failure here costs time, not the picture: a warning says so.
    this.viewer.prepare().catch((error) => console.warn('BopBop: shaders not compiled ahead of the first draw:', error));
    this.cameras = buildCameras(this.viewer);
    this.plots = new LivePlots($('plot-total'), $('plot-joints'), $('joint-signal'), model.joints.map((j) => j.name));
    this.hud = new Hud();
    this.framesSinceDraw = 0;  // frames taken since the last draw: the first draw with one shows the robot
    this.schedule = [[], NaN];  // the walked gait's ZMP schedule and step period, drawn again after a replay

    this.viewer.beforeRender.push((now) => {
      this.cameras.update(now);
      const begin = performance.now();
      if (this.plots.redraw()) metrics.plots.add(performance.now() - begin);
    });
    this.viewer.afterRender.push((now, cost) => {
      metrics.render.add(cost);
      if (this.framesSinceDraw > 0) metrics.robotDrawn();
      this.framesSinceDraw = 0;
    });
  }

  // frame: a `state` message.
  draw(frame) {
    this.robot.apply(frame);
    if (!this.viewer.started) {
      metrics.mark('first-frame');
      this.viewer.start();  // nothing to draw before the first frame: no empty first render
    }
    this.marks.apply(frame);
    this.plots.push(frame);
    this.showAt(frame);
    this.framesSinceDraw += 1;
  }

  // What follows the frame drawn, live or of the past: the ghost at its support foot, the
  // cameras and the ground at its pelvis, the HUD; then a render.
  showAt(frame) {
    this.ghost.follow(frame);
    const pelvis = frame.links[this.pelvis].position;
    this.cameras.track(pelvis[0], pelvis[1]);
    this.viewer.centreGround(pelvis[0], pelvis[1]);
    this.hud.show(frame);
    this.viewer.requestRender();
  }

  // The frames `from` to `to` (indices) of `history` into the ground marks, the robot and the
  // rest drawn at `to`: a frame of the past drawn as a live one is, without the live plots.
  // The robot is placed only where the marks read it (a step's first frame) and at `to`.
  drawSpan(history, from, to) {
    let frame;
    for (let i = from; i <= to; ++i) {
      const placed = i === to || i === from || history.stepAt(i) !== history.stepAt(i - 1);
      frame = history.frameAt(i, placed ? PARTS.POSES : PARTS.POINTS);
      if (placed) this.robot.apply(frame);
      this.marks.apply(frame);
    }
    this.showAt(frame);
  }

  // rows, period: the ZMP schedule to draw on the sole, kept to be drawn again after a replay.
  setSchedule(rows, period) {
    this.schedule = [rows, period];
    this.marks.setSchedule(rows, period);
  }

  restoreSchedule() {
    this.marks.setSchedule(...this.schedule);
  }

  // {link name: {position, orientation (w, x, y, z)}} of the robot as three.js draws it.
  drawnPose() {
    const pose = {};
    for (const [name, group] of this.robot.links) {
      const { position: p, quaternion: q } = group;
      pose[name] = { position: [p.x, p.y, p.z], orientation: [q.w, q.x, q.y, q.z] };
    }
    return pose;
  }

  // A restarted server walks from its own start: the marks and plots of the old walk go.
  clear() {
    this.marks.clear();
    this.plots.clear();
  }
}

// The panel and the Analysis tab: the gait form, presets, simulation controls, the summary of the
// gait being walked, the paper's figures and the sweep, and the tabs between Live and Analysis.
class Controls {
  constructor(model, openapi, view) {
    this.walkingPeriod = NaN;  // the step period of the gait being walked, which times the schedule on the sole
    this.walk = undefined;     // the walk's state in the last frame (none yet)
    this.lastTime = -Infinity; // the simulated time of the last frame
    this.summary = new GaitSummary($('summary-list'), $('summary-pending'));
    this.previewSummary = new PreviewSummary($('preview'));
    this.preview = new Preview({ ghost: view.ghost, key: $('ghost-key'), summary: this.previewSummary, metrics,
      render: () => view.viewer.requestRender() });
    view.viewer.afterRender.push(() => this.preview.drawn());
    this.sole = new SoleDrawing($('sole-drawing'), model.sole, (i, x, y) => this.gait.setPoint(i, x, y));
    this.gait = new GaitControls($('gait-form'), model, openapi, {
      onSchedule: (rows) => view.setSchedule(rows, this.walkingPeriod),
      // Every change of the form is previewed; the drawing follows the table's numbers.
      onChange: () => {
        this.sole.show(this.gait.schedule());
        this.preview.want(this.gait.values(), this.gait.differs());
      },
      onApply: () => this.preview.clear(),
      onAccepted: () => $('summary').scrollIntoView({ block: 'nearest' }),
    });
    this.presets = new Presets($('presets'), this.gait);
    this.onReplay = () => {};  // (recording, name): set by the timeline
    this.recordings = new Recordings($('recordings'), $('scene'), (recording, name) => this.onReplay(recording, name));
    this.sim = new SimControls($('sim'), openapi);
    this.modelError = new ModelErrorControls($('model-error'), model);
    this.sensorNoise = new SensorNoiseControls($('sensor-noise'));
    this.body = new BodyControls($('body'));
    this.fall = new FallNotice($('tipping'), () => this.sim.reset());
    this.paperFigures = new PaperFigures($('paper-figures'), $('paper-status'));
    this.sweep = new Sweep($('sweep-form'), $('plot-sweep'), $('pen-paths'), openapi);
    this.tabs = new Tabs(document.querySelector('.tabs'), (panel) => {
      view.viewer.onWindowResize();
      if (panel === 'analysis') this.paperFigures.show();
    });
  }

  // solved: {gait, summary, support_foot} of the gait being walked.
  showWalking(solved) {
    this.walkingPeriod = solved.gait.step_period;
    this.summary.show(solved);
    this.previewSummary.live(solved.summary);
    this.gait.walkingGait(solved.gait);
    this.sweep.walkingGait(solved.gait);
  }

  // live: GET /api/gait, the gait being walked and the one waiting for the next step boundary.
  showGait(live) {
    this.showWalking(live);
    this.summary.showPending(live.pending);
    if (!live.pending) this.gait.noneOnItsWay();
  }

  // message: a `gait` message: a change accepted (pending), or a gait of it taken (walking; the
  // change has arrived when steps_left is 0).
  gaitAnnounced(message) {
    if (message.status !== 'walking') {
      this.summary.showPending(message);
      return;
    }
    this.showWalking(message);
    this.gait.taken(message);
    if (message.steps_left === 0) this.summary.showPending(null);
  }

  // frame: a `state` message; what follows the walk's state (walking, falling, fallen) and its
  // restarts.
  follow(frame) {
    const restarted = frame.time < this.lastTime;  // a reset, or a gait started from one
    this.lastTime = frame.time;
    if (frame.walk !== this.walk) {
      this.walk = frame.walk;
      this.fall.show(frame);
      this.gait.walkState(frame.walk);
      if (frame.walk !== 'walking') {
        this.gait.fellBeforeArrival();
        this.summary.showPending(null);  // no change arrives while BopBop lies
      }
    }
    // A reset drops a change on its way: the gait is read again rather than wait for it.
    if (restarted) this.refreshGait();
  }

  // A console warning rather than the page when it fails: this only catches up on what the
  // stream's `gait` messages did not tell (a change missed while away, one a reset dropped). Its
  // failure is nearly always the server going away again, which the connection indicator shows
  // already, and the next hello or restart reads it again.
  async refreshGait() {
    try {
      this.showGait(await api.get('/api/gait'));
    } catch (error) {
      console.warn('BopBop: the gait being walked could not be read again:', error);
    }
  }
}

// The timeline under the 3D view over the live history of frames, and its marks of what the
// stream tells.
function buildTimeline(model, view, controls) {
  const history = new FrameHistory(model, HISTORY_FRAMES);
  const ids = ['play', 'back', 'forward', 'speed', 'live', 'status', 'from', 'to', 'png', 'video', 'csv', 'track'];
  const timeline = new Timeline(Object.fromEntries(ids.map((id) => [id, $(`timeline-${id}`)])), view, history);
  view.viewer.beforeRender.push((now) => timeline.tick(now));
  controls.onReplay = (recording, name) => timeline.replay(historyOf(model, recording), { name, gait: recording.gaits[0]?.gait });
  timeline.onSource((source) => {
    if (source !== 'replay') controls.recordings.live();
  });
  return timeline;
}

// A gait taken by the walk, on the live history at its newest frame.
function markGait(history, message) {
  if (message.status !== 'walking' || history.length === 0) return;
  const { step_period: period, step_length: length } = message.gait;
  history.mark(history.timeAt(history.length - 1), 'gait', `gait ${period} s, ${length} m`);
}

// The stream's messages to the view and the controls.
function wireStream({ client, session }, view, controls, timeline, model) {
  client
    // A restarted server's walk starts over, and its presets may differ. Either way the gait may
    // have changed while the page was away. Another body is another robot to draw: the page
    // loads again for it.
    .on('hello', (hello) => {
      if (hello.body !== model.revision) {
        window.location.reload();
        return;
      }
      if (session.restartedBy(hello)) {
        view.clear();
        timeline.clearLive();
        controls.presets.reload();
        controls.recordings.reload();
      }
      controls.refreshGait();
    })
    .on('state', (frame, arrived) => {
      timeline.takeLive(frame);
      controls.sim.showState(frame);
      controls.follow(frame);
      metrics.apply.add(performance.now() - arrived);
    })
    .on('gait', (message) => {
      controls.gaitAnnounced(message);
      markGait(timeline.liveHistory, message);
    })
    .on('fall', (message) => controls.fall.fell(message))
    .on('presets', () => controls.presets.reload())
    .on('sweep', (message) => controls.sweep.onMessage(message))
    .on('error', (message) => {
      if (message.code === 'infeasible' || message.code === 'transition_refused') controls.gait.refusedElsewhere(message);
      else connection.show('failed', message.message);
    });
}

// The help dialog and the single-key shortcuts (docs/web.md).
function bindKeys(view, controls, timeline) {
  const { cameras } = view;
  const { sim, tabs } = controls;
  const help = $('help');
  $('help-open').addEventListener('click', () => help.showModal());
  // The camera keys move the 3D view, which only the Live tab shows.
  const onLive = (action) => () => {
    if (!$('live').hidden) action();
  };
  bindShortcuts({
    1: onLive(() => cameras.setMode('orbit')),
    2: onLive(() => cameras.setMode('follow')),
    3: onLive(() => cameras.setMode('side')),
    4: onLive(() => cameras.setMode('front')),
    5: onLive(() => cameras.setMode('top')),
    c: onLive(() => cameras.nextMode()),
    v: onLive(() => cameras.resetView()),
    ' ': () => sim.togglePause(),
    r: () => sim.reset(),
    p: () => sim.push(),
    '+': () => sim.nudgeSpeed(1),
    '=': () => sim.nudgeSpeed(1),
    '-': () => sim.nudgeSpeed(-1),
    k: onLive(() => timeline.togglePlay()),
    ',': onLive(() => timeline.stepBy(-1)),
    '.': onLive(() => timeline.stepBy(1)),
    '<': onLive(() => timeline.stepBy(-60)),  // a second of frames at 60 Hz
    '>': onLive(() => timeline.stepBy(60)),
    '[': onLive(() => timeline.spanFrom()),
    ']': onLive(() => timeline.spanTo()),
    end: onLive(() => timeline.live()),
    l: () => tabs.show('live'),
    a: () => tabs.show('analysis'),
    '?': () => help.showModal(),
  });
}

async function start() {
  const stream = connectStream();
  metrics.mark('modules');
  const { model, openapi, liveGait } = await fetchStartup();
  metrics.mark('fetched');
  const view = new LiveView(model);
  diagnostics.camera = () => view.cameras.view();
  diagnostics.plots = () => view.plots.shown();
  const controls = new Controls(model, openapi, view);
  diagnostics.preview = () => controls.preview.state();
  controls.showGait(liveGait);
  controls.presets.reload();
  controls.recordings.reload();
  const timeline = buildTimeline(model, view, controls);
  diagnostics.timeline = () => timeline.state();
  diagnostics.drawnPose = () => view.drawnPose();
  // frames: `state` messages, replayed as a recording is (docs/web.md, "The timeline").
  diagnostics.replayFrames = (frames, about) => timeline.replay(historyOf(model, { states: frames, events: [] }), about);
  wireStream(stream, view, controls, timeline, model);
  metrics.mark('built');
  bindKeys(view, controls, timeline);
}

start();
