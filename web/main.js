// BopBop's page: fetches the model and the live gait, builds the view and the controls, then
// draws what the WebSocket stream sends. Each module has one job; this one only wires them.
import * as api from './api.js';
import { PaperFigures, Sweep } from './analysis.js';
import { CameraRig } from './cameras.js';
import { StreamClient } from './client.js';
import { ConnectionIndicator } from './connection.js';
import { GaitControls } from './controls.js';
import { bindShortcuts } from './keyboard.js';
import { GroundMarks } from './marks.js';
import { Metrics } from './metrics.js';
import { LivePlots } from './plots.js';
import { Presets } from './presets.js';
import { Robot } from './robot.js';
import { SimControls } from './sim.js';
import { GaitSummary } from './summary.js';
import { Tabs } from './tabs.js';
import { Viewer } from './viewer.js';

const $ = (id) => document.getElementById(id);
const connection = new ConnectionIndicator($('connection'));
const metrics = new Metrics();

// The page's diagnostic handle, for the browser tests and for a person in the console.
globalThis.bopbop = Object.freeze({ metrics: () => metrics.summary() });

// Until the server answers: retry with backoff rather than leave a dead page.
async function fetchStartup() {
  for (let delay = 500; ; delay = Math.min(2 * delay, 5000)) {
    try {
      return await Promise.all([api.get('/api/model'), api.get('/api/openapi.json'), api.get('/api/gait')]);
    } catch (error) {
      connection.show('failed', `${error.message}; retrying`);
      await new Promise((resolve) => setTimeout(resolve, delay));
    }
  }
}

// The HUD over the 3D view; it writes text only when the text changes.
function hud() {
  const fields = { time: $('hud-time'), step: $('hud-step'), support: $('hud-support'), speed: $('hud-speed') };
  const tipping = $('tipping');
  const last = {};
  const set = (key, text) => {
    if (last[key] !== text) fields[key].textContent = last[key] = text;
  };
  return (frame) => {
    set('time', frame.time.toFixed(2));
    set('step', String(frame.step));
    set('support', frame.support_foot);
    set('speed', String(frame.speed));
    if (tipping.hidden !== frame.tipping) return;
    tipping.hidden = !frame.tipping;
    // The frame says that it tips; the simulation's status says why.
    if (frame.tipping) {
      api.get('/api/sim').then((sim) => {
        if (sim.tipping_reason) tipping.textContent = `BopBop is falling: ${sim.tipping_reason}. Reset to walk again.`;
      }).catch(() => {});
    }
  };
}

async function start() {
  // The stream connects while the page is built. Frames that come before their handler exists
  // are not drawn (the next one is 17 ms behind); the hello is kept, to tell a restart later.
  let session = null;
  let onHello = () => {};  // replaced once the page is built
  const client = new StreamClient(`${location.protocol === 'https:' ? 'wss' : 'ws'}://${location.host}/ws`)
    .onStatus((state, detail) => {
      if (state === 'open') metrics.mark('stream-open');
      connection.show(state, detail);
    })
    .on('hello', (hello) => {
      const restarted = session !== null && hello.session !== session;
      session = hello.session;
      onHello(restarted);
    });
  client.connect();
  metrics.mark('modules');
  const [model, openapi, liveGait] = await fetchStartup();
  metrics.mark('fetched');

  const viewer = new Viewer($('scene'));
  viewer.init();
  metrics.mark('renderer');
  const robot = new Robot(model);
  const marks = new GroundMarks(model, robot);
  viewer.scene.add(robot.root, marks.group);
  viewer.prepare().catch(() => {});  // only a head start: the first draw compiles what is left
  const cameras = new CameraRig(viewer.camera, viewer.canvas, () => viewer.requestRender());
  const cameraButtons = [...document.querySelectorAll('[data-camera]')];
  for (const button of cameraButtons) button.addEventListener('click', () => cameras.setMode(button.dataset.camera));
  cameras.onModeChange((mode) => {
    for (const button of cameraButtons) button.setAttribute('aria-pressed', String(button.dataset.camera === mode));
    viewer.requestRender();
  });

  const plots = new LivePlots($('plot-total'), $('plot-joints'), model.joints.map((j) => j.name));
  const summary = new GaitSummary($('summary-list'), $('summary-pending'));
  let walkingPeriod = liveGait.gait.step_period;
  const gaitControls = new GaitControls($('gait-form'), model, openapi, (rows) => marks.setSchedule(rows, walkingPeriod));
  const presets = new Presets($('presets'), gaitControls);
  const sim = new SimControls($('sim'), openapi);
  const paperFigures = new PaperFigures($('paper-figures'), $('paper-status'));
  const sweep = new Sweep($('sweep-form'), $('plot-sweep'), $('pen-paths'), openapi);
  const tabs = new Tabs(document.querySelector('.tabs'), (panel) => {
    viewer.onWindowResize();
    if (panel === 'analysis') paperFigures.show();
  });

  // solved: {gait, summary, support_foot} of the gait being walked; pending: the one waiting.
  const showWalking = (solved) => {
    walkingPeriod = solved.gait.step_period;
    summary.show(solved);
    gaitControls.walkingGait(solved.gait);
    sweep.walkingGait(solved.gait);
  };
  const refreshGait = async () => {
    const live = await api.get('/api/gait');
    showWalking(live);
    summary.showPending(live.pending);
  };
  showWalking(liveGait);
  summary.showPending(liveGait.pending);
  presets.refresh().catch(() => {});

  const showHud = hud();
  // A new session id is a restarted server: its walk starts over, the marks are of the old one.
  // Either way the gait may have changed while the page was away.
  onHello = (restarted) => {
    if (restarted) {
      marks.clear();
      plots.clear();
      presets.refresh().catch(() => {});
    }
    refreshGait().catch(() => {});
  };
  let drawnFrames = 0;  // frames applied since the last draw; the first draw with one shows the robot
  client
    .on('state', (frame, arrived) => {
      robot.apply(frame);
      if (!viewer.started) {
        metrics.mark('first-frame');
        viewer.start();  // nothing to draw before the first frame: no empty first render
      }
      marks.apply(frame);
      const pelvis = frame.links[model.pelvis].position;
      cameras.track(pelvis[0], pelvis[1]);
      viewer.centreGround(pelvis[0], pelvis[1]);
      plots.push(frame);
      showHud(frame);
      sim.showState(frame);
      viewer.requestRender();
      drawnFrames += 1;
      metrics.apply.add(performance.now() - arrived);
    })
    .on('gait', (message) => {
      if (message.status === 'walking') {
        showWalking(message);
        summary.showPending(null);
      } else {
        summary.showPending(message);
      }
    })
    .on('sweep', (message) => sweep.onMessage(message))
    .on('error', (message) => {
      if (message.code === 'infeasible') gaitControls.setStatus(message.message, 'warn');
      else connection.show('failed', message.message);
    });

  viewer.beforeRender.push((now) => {
    cameras.update(now);
    const begin = performance.now();
    if (plots.redraw()) metrics.plots.add(performance.now() - begin);
  });
  viewer.afterRender.push((now, cost) => {
    metrics.render.add(cost);
    if (drawnFrames > 0) metrics.robotDrawn();
    drawnFrames = 0;
  });

  metrics.mark('built');
  const help = $('help');
  $('help-open').addEventListener('click', () => help.showModal());
  bindShortcuts({
    1: () => cameras.setMode('orbit'),
    2: () => cameras.setMode('follow'),
    3: () => cameras.setMode('side'),
    4: () => cameras.setMode('front'),
    5: () => cameras.setMode('top'),
    c: () => cameras.nextMode(),
    ' ': () => sim.togglePause(),
    r: () => sim.reset(),
    p: () => sim.push(),
    '+': () => sim.nudgeSpeed(1),
    '=': () => sim.nudgeSpeed(1),
    '-': () => sim.nudgeSpeed(-1),
    l: () => tabs.show('live'),
    a: () => tabs.show('analysis'),
    '?': () => help.showModal(),
  });
}

start();
