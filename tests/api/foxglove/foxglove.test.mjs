// The Foxglove WebSocket endpoint (docs/foxglove.md) against the real `bopbop serve`, through
// Foxglove's own client library: the handshake and its subprotocols, serverInfo and the
// channels, /tf and /joint_states decoded and compared with /ws's state frames of the same
// simulated times, the clock, the latched channels, the parameters (read, set, refused, and the
// walk changing at the next step), what a client may send wrongly while others are served, the
// access token, the origin policy and the connection cap.
import assert from 'node:assert/strict';
import { readFileSync } from 'node:fs';
import path from 'node:path';
import { after, before, describe, test } from 'node:test';
import { fileURLToPath } from 'node:url';
import WebSocket from 'ws';

import { api, startServer, until } from '../../support/bopbop_server.mjs';
import { FoxgloveSession, StateStream, handshake } from './foxglove_client.mjs';

const root = path.resolve(path.dirname(fileURLToPath(import.meta.url)), '../../..');
const binary = process.env.BOPBOP ?? path.join(root, 'build', 'release', 'server', 'bopbop');
const web = path.join(root, 'web');
const TOKEN = 'foxglove-test-token-0123';
const TICK = 1 / 60;  // s, the display period (api.md: state frames at 60 Hz of simulated time)
const MOTION_PERIOD = 1e-3;  // s: a frame's time is the motion's, whole 1 kHz cycles (docs/online.md)
// /ws and these channels write 6 significant digits: positions to a few µm, angles to µrad.
const POSITION_TOLERANCE = 2e-5;  // m, after composing a link's pose down the URDF's tree
const ANGLE_TOLERANCE = 1e-5;     // rad
const ORIENTATION_TOLERANCE = 2e-5;  // quaternion components, after composing down the tree

const start = (extra = []) => startServer({ binary, web, extra });
const foxgloveUrl = (server, query = '') => `ws://127.0.0.1:${server.port}/foxglove${query}`;
const wsUrl = (server) => `ws://127.0.0.1:${server.port}/ws`;

// ---- quaternions (x, y, z, w) and poses ---------------------------------------------------------

function multiply(a, b) {
  return {
    w: a.w * b.w - a.x * b.x - a.y * b.y - a.z * b.z,
    x: a.w * b.x + a.x * b.w + a.y * b.z - a.z * b.y,
    y: a.w * b.y - a.x * b.z + a.y * b.w + a.z * b.x,
    z: a.w * b.z + a.x * b.y - a.y * b.x + a.z * b.w,
  };
}

function rotate(q, v) {
  const p = multiply(multiply(q, { w: 0, ...v }), { w: q.w, x: -q.x, y: -q.y, z: -q.z });
  return { x: p.x, y: p.y, z: p.z };
}

// Every link's world pose from a FrameTransforms message, each composed down to "world".
function worldPoses(message) {
  const byChild = new Map(message.transforms.map((t) => [t.child_frame_id, t]));
  const poses = new Map([['world', { position: { x: 0, y: 0, z: 0 }, rotation: { x: 0, y: 0, z: 0, w: 1 } }]]);
  const poseOf = (frame) => {
    if (poses.has(frame)) return poses.get(frame);
    const t = byChild.get(frame);
    const parent = poseOf(t.parent_frame_id);
    const offset = rotate(parent.rotation, t.translation);
    const pose = {
      position: { x: parent.position.x + offset.x, y: parent.position.y + offset.y, z: parent.position.z + offset.z },
      rotation: multiply(parent.rotation, t.rotation),
    };
    poses.set(frame, pose);
    return pose;
  };
  for (const child of byChild.keys()) poseOf(child);
  return poses;
}

// How far apart two unit quaternions are, whatever their signs: the norm of their difference
// (about half the angle between them, rad, when small).
function quaternionDistance(a, b) {
  const minus = Math.hypot(a.x - b.x, a.y - b.y, a.z - b.z, a.w - b.w);
  const plus = Math.hypot(a.x + b.x, a.y + b.y, a.z + b.z, a.w + b.w);
  return Math.min(minus, plus);
}

const seconds = (ns) => Number(ns) / 1e9;
const sleep = (ms) => new Promise((resolve) => setTimeout(resolve, ms));

// The durations (s) between successive step events at or after `from` (simulated s).
function stepDurations(events, from) {
  const starts = events.filter((e) => e.message.event === 'step' && seconds(e.timestamp) >= from)
    .map((e) => seconds(e.timestamp));
  return starts.slice(1).map((t, i) => t - starts[i]);
}

// Sends setParameters with an id and resolves with the parameterValues that answer it.
async function setParameters(session, parameters) {
  const id = `set-${Math.random()}`;
  session.client.setParameters(parameters, id);
  return until(() => session.parameterValues.find((v) => v.id === id), { message: `the answer to ${id}` });
}

async function getParameters(session) {
  const id = `get-${Math.random()}`;
  session.client.getParameters([], id);
  const answer = await until(() => session.parameterValues.find((v) => v.id === id), { message: 'parameterValues' });
  return Object.fromEntries(answer.parameters.map((p) => [p.name, p.value]));
}

// ---- one server for the protocol ---------------------------------------------------------------

describe('the Foxglove endpoint', () => {
  let server;
  before(async () => {
    server = await start();
  });
  after(async () => {
    await server.stop();
    server.removeData();
  });

  test('selects a subprotocol it speaks, in the client\'s order, and refuses an upgrade without one', async () => {
    assert.deepEqual(await handshake(foxgloveUrl(server), ['foxglove.websocket.v1']),
      { status: 101, protocol: 'foxglove.websocket.v1' });
    assert.deepEqual(await handshake(foxgloveUrl(server), ['foxglove.sdk.v1']), { status: 101, protocol: 'foxglove.sdk.v1' });
    assert.deepEqual(await handshake(foxgloveUrl(server), ['foxglove.sdk.v1', 'foxglove.websocket.v1']),
      { status: 101, protocol: 'foxglove.sdk.v1' });
    assert.equal((await handshake(foxgloveUrl(server), ['some.other.v1'])).status, 400);
    assert.equal((await handshake(foxgloveUrl(server), [])).status, 400);
    assert.equal((await api(server, 'GET', '/foxglove')).status, 426);
  });

  test('greets with serverInfo, then advertises every channel with its JSON Schema', async () => {
    const session = new FoxgloveSession(foxgloveUrl(server));
    try {
      const info = await session.serverInfo;
      const health = (await api(server, 'GET', '/api/health')).body;
      assert.equal(info.sessionId, health.session);
      assert.match(info.name, /^BopBop /);
      assert.ok(info.capabilities.includes('time') && info.capabilities.includes('parameters'), info.capabilities);
      assert.deepEqual(info.supportedEncodings, ['json']);
      const channels = await session.advertised;
      const schemaNames = Object.fromEntries(channels.map((c) => [c.topic, c.schemaName]));
      assert.deepEqual(schemaNames, {
        '/robot_description': 'std_msgs/String',
        '/tf': 'foxglove.FrameTransforms',
        '/joint_states': 'foxglove.JointStates',
        '/bopbop/power': 'bopbop.Power',
        '/bopbop/zmp': 'foxglove.SceneUpdate',
        '/bopbop/gait': 'bopbop.Gait',
        '/bopbop/events': 'foxglove.Log',
      });
      for (const channel of channels) {
        assert.equal(channel.encoding, 'json');
        assert.equal(channel.schemaEncoding, 'jsonschema');
        const schema = JSON.parse(channel.schema);
        assert.equal(schema.title, channel.schemaName);
        assert.equal(schema.type, 'object');
      }
    } finally {
      await session.close();
    }
  });

  test('the layout in docs/ imports onto what the server advertises', async () => {
    const layout = JSON.parse(readFileSync(path.join(root, 'docs', 'foxglove_layout.json'), 'utf8'));
    const session = new FoxgloveSession(foxgloveUrl(server));
    try {
      const topics = new Set((await session.advertised).map((c) => c.topic));
      const used = [];
      for (const [id, config] of Object.entries(layout.configById)) {
        for (const p of config.paths ?? []) used.push(p.value.split(/[.[]/)[0]);
        if (config.topicToRender) used.push(config.topicToRender);
        if (id.startsWith('3D!')) used.push(...Object.keys(config.topics));
      }
      assert.ok(used.length >= 8);
      for (const topic of used) assert.ok(topics.has(topic), `the layout uses ${topic}, which is not advertised`);
      // And the fields its plots read are in the messages.
      await session.subscribe('/bopbop/power');
      await session.subscribe('/joint_states');
      await until(() => session.received('/bopbop/power').length && session.received('/joint_states').length,
        { message: 'a message of each plotted channel' });
      const power = session.received('/bopbop/power')[0].message;
      const joints = session.received('/joint_states')[0].message.joints.map((j) => j.name);
      for (const p of Object.values(layout.configById).flatMap((c) => c.paths ?? [])) {
        const joint = /\.joints\.(\w+)$/.exec(p.value)?.[1] ?? /name=="(\w+)"/.exec(p.value)?.[1];
        if (p.value === '/bopbop/power.total') assert.equal(typeof power.total, 'number');
        else assert.ok(joints.includes(joint) && joint in power.joints, `${p.value} reads no joint`);
      }
    } finally {
      await session.close();
    }
  });

  test('/tf and /joint_states match /ws\'s frames of the same simulated times, at 60 frames a simulated second', async () => {
    await api(server, 'PUT', '/api/sim', { paused: false, speed: 1 });
    const state = new StateStream(wsUrl(server));
    await state.opened;
    const session = new FoxgloveSession(foxgloveUrl(server));
    try {
      await session.subscribe('/tf');
      await session.subscribe('/joint_states');
      await session.subscribe('/bopbop/power');
      await until(() => session.received('/tf').length >= 90, { timeout: 3000, message: '90 /tf messages' });
      const transforms = session.received('/tf');
      const joints = session.received('/joint_states');
      const power = session.received('/bopbop/power');
      // Simulated time goes up one display period per message (to the motion cycle it falls in):
      // none lost, none repeated.
      for (let i = 1; i < transforms.length; ++i) {
        const dt = seconds(transforms[i].timestamp - transforms[i - 1].timestamp);
        assert.ok(Math.abs(dt - TICK) <= MOTION_PERIOD, `/tf messages ${i - 1} and ${i} are ${dt} s apart`);
      }
      const span = seconds(transforms.at(-1).timestamp - transforms[0].timestamp);
      assert.ok(Math.abs(span / (transforms.length - 1) - TICK) < MOTION_PERIOD / (transforms.length - 1) + 1e-9);
      let compared = 0;
      for (const { timestamp, message } of transforms) {
        const frame = state.at(timestamp);
        if (!frame) continue;  // the first frames came before /ws was reading, or after it stopped
        assert.equal(message.transforms[0].timestamp.sec * 1e9 + message.transforms[0].timestamp.nsec, Number(timestamp));
        const poses = worldPoses(message);
        for (const [link, pose] of Object.entries(frame.links)) {
          const world = poses.get(link);
          assert.ok(world, `no transform reaches ${link}`);
          const [x, y, z] = pose.position;
          const error = Math.hypot(world.position.x - x, world.position.y - y, world.position.z - z);
          assert.ok(error < POSITION_TOLERANCE, `${link} at t = ${frame.time}: ${error} m from /ws's`);
          const [w, qx, qy, qz] = pose.orientation;
          const distance = quaternionDistance(world.rotation, { w, x: qx, y: qy, z: qz });
          assert.ok(distance < ORIENTATION_TOLERANCE, `${link} at t = ${frame.time}: ${distance} from /ws's orientation`);
        }
        ++compared;
      }
      assert.ok(compared >= 60, `only ${compared} /tf messages had a /ws frame of their time`);
      compared = 0;
      for (const { timestamp, message } of joints) {
        const frame = state.at(timestamp);
        if (!frame) continue;
        assert.deepEqual(message.joints.map((j) => j.name), Object.keys(frame.q));
        for (const joint of message.joints) {
          assert.ok(Math.abs(joint.position - frame.q[joint.name]) < ANGLE_TOLERANCE, `${joint.name} at ${frame.time}`);
          // /ws's joint power is P_i q̇_i: Foxglove's effort times velocity must give it.
          const expected = frame.joint_power[joint.name];
          assert.ok(Math.abs(joint.effort * joint.velocity - expected) <= 1e-4 * Math.max(1, Math.abs(expected)),
            `${joint.name} at ${frame.time}: effort ${joint.effort} × velocity ${joint.velocity} against ${expected} W`);
          assert.ok(Number.isFinite(joint.acceleration));
        }
        ++compared;
      }
      assert.ok(compared >= 60, `only ${compared} /joint_states messages had a /ws frame of their time`);
      for (const { timestamp, message } of power) {
        const frame = state.at(timestamp);
        if (!frame) continue;
        assert.ok(Math.abs(message.total - frame.power) <= 1e-5 * Math.max(1, frame.power));
        assert.deepEqual(message.joints, frame.joint_power);
      }
      // The clock: the time message of a frame comes before its data, so the last clock reading
      // is at least every timestamp received, and it never goes back while nothing resets.
      assert.ok(session.times.length >= transforms.length);
      for (let i = 1; i < session.times.length; ++i) assert.ok(session.times[i] >= session.times[i - 1]);
      assert.ok(session.times.at(-1) >= transforms.at(-1).timestamp);
      assert.deepEqual(session.errors, []);
    } finally {
      state.close();
      await session.close();
    }
  });

  test('the clock stops while the walk is paused, and goes on after', async () => {
    const session = new FoxgloveSession(foxgloveUrl(server));
    try {
      await session.serverInfo;
      await until(() => session.times.length > 5, { message: 'time messages' });
      assert.equal((await api(server, 'PUT', '/api/sim', { paused: true })).status, 200);
      await sleep(300);
      const paused = session.times.length;
      await sleep(500);
      const still = session.times.slice(paused);
      assert.ok(still.length > 10, 'time messages keep coming while paused');
      assert.ok(still.every((t) => t === still[0]), 'the clock moved while paused');
      assert.equal((await api(server, 'PUT', '/api/sim', { paused: false })).status, 200);
      await until(() => session.times.at(-1) > still[0], { message: 'the clock to go on' });
    } finally {
      await api(server, 'PUT', '/api/sim', { paused: false });
      await session.close();
    }
  });

  test('/robot_description and /bopbop/gait give their last message to a new subscriber', async () => {
    const session = new FoxgloveSession(foxgloveUrl(server));
    try {
      await session.subscribe('/robot_description');
      await session.subscribe('/bopbop/gait');
      await until(() => session.received('/robot_description').length && session.received('/bopbop/gait').length,
        { message: 'the latched messages' });
      const urdf = readFileSync(path.join(root, 'models', 'bopbop.urdf'), 'utf8');
      assert.equal(session.received('/robot_description')[0].message.data, urdf);
      const live = (await api(server, 'GET', '/api/gait')).body;
      const gait = session.received('/bopbop/gait').at(-1).message;
      assert.equal(gait.status, 'walking');
      assert.deepEqual(gait.gait, live.gait);
      assert.equal(gait.summary.mean_power, live.summary.mean_power);
    } finally {
      await session.close();
    }
  });

  test('a change of body closes the Foxglove clients, and one connecting again is given the new body\'s URDF', async () => {
    const before = new FoxgloveSession(foxgloveUrl(server));
    try {
      await before.subscribe('/robot_description');
      await until(() => before.received('/robot_description').length, { message: 'the latched URDF' });
      const changed = await api(server, 'PUT', '/api/body', { parameters: { height: 1.6, mass: 60 } });
      assert.equal(changed.status, 200, JSON.stringify(changed.body));
      await before.closed;  // told to go away, as Foxglove reconnects by itself
      const after = new FoxgloveSession(foxgloveUrl(server));
      try {
        await after.subscribe('/robot_description');
        await until(() => after.received('/robot_description').length, { message: 'the new body\'s URDF' });
        const urdf = await fetch(`${server.url}api/body/urdf`).then((r) => r.text());
        assert.equal(after.received('/robot_description')[0].message.data, urdf);
        assert.match(urdf, /height=1\.6 m mass=60 kg/);
      } finally {
        await after.close();
      }
    } finally {
      assert.equal((await api(server, 'PUT', '/api/body', { parameters: {} })).status, 200);
    }
  });

  test('/bopbop/zmp draws the ZMP, the centre of mass and the support sole, and the pen\'s trail', async () => {
    const state = new StateStream(wsUrl(server));
    await state.opened;
    const session = new FoxgloveSession(foxgloveUrl(server));
    try {
      await session.subscribe('/bopbop/zmp');
      await until(() => session.received('/bopbop/zmp').length > 30, { message: '/bopbop/zmp messages' });
      const { timestamp, message } = session.received('/bopbop/zmp').at(-1);
      const frame = await until(() => state.at(timestamp), { message: 'the /ws frame of that time' });
      const [marks, trail] = message.entities;
      assert.equal(marks.id, 'marks');
      assert.equal(marks.frame_id, 'world');
      const [zmp, com] = marks.spheres.map((s) => s.pose.position);
      assert.deepEqual([zmp.x, zmp.y, zmp.z], frame.zmp);
      assert.deepEqual([com.x, com.y], frame.com.slice(0, 2));
      assert.equal(marks.cubes.length, 1);
      assert.match(trail.id, /^pen_trail\/\d+$/);
      const last = trail.lines[0].points.at(-1);
      assert.deepEqual([last.x, last.y, last.z], frame.pen);
    } finally {
      state.close();
      await session.close();
    }
  });

  test('getParameters reads the live gait and the simulation, as REST does', async () => {
    const session = new FoxgloveSession(foxgloveUrl(server));
    try {
      await session.serverInfo;
      const values = await getParameters(session);
      const gait = (await api(server, 'GET', '/api/gait')).body;
      const sim = (await api(server, 'GET', '/api/sim')).body;
      const latest = (gait.pending ?? gait).gait;
      assert.deepEqual(values, {
        '/gait/step_period': latest.step_period,
        '/gait/step_length': latest.step_length,
        '/gait/zmp_schedule': latest.zmp_schedule,
        '/sim/speed': sim.speed,
        '/sim/paused': sim.paused,
      });
    } finally {
      await session.close();
    }
  });

  test('setParameters changes the walk from the next step, through PUT /api/gait\'s checks', async () => {
    await api(server, 'PUT', '/api/sim', { paused: false, speed: 1 });
    const session = new FoxgloveSession(foxgloveUrl(server));
    try {
      await session.subscribe('/bopbop/events');
      await session.subscribe('/bopbop/gait');
      await until(() => session.received('/bopbop/gait').length, { message: 'the walked gait' });
      const old = session.received('/bopbop/gait').at(-1).message.gait.step_period;
      const period = Math.abs(old - 0.6) > 0.05 ? 0.6 : 0.9;
      const answer = await setParameters(session, [{ name: '/gait/step_period', value: period, type: 'float64' }]);
      assert.equal(answer.parameters.find((p) => p.name === '/gait/step_period').value, period);
      const taken = await until(() => session.received('/bopbop/gait').find((g) => g.message.gait.step_period === period),
        { timeout: 15000, message: 'the new gait walked' });
      assert.equal(taken.message.status, 'walking');
      assert.equal((await api(server, 'GET', '/api/gait')).body.gait.step_period, period);
      // Step events from the gait's step boundary on are `period` apart.
      await until(() => stepDurations(session.received('/bopbop/events'), seconds(taken.timestamp)).length >= 2,
        { timeout: 15000, message: 'two steps of the new gait' });
      for (const duration of stepDurations(session.received('/bopbop/events'), seconds(taken.timestamp)))
        assert.ok(Math.abs(duration - period) < 2 * TICK, `a step of ${duration} s with a period of ${period} s`);
      assert.ok(session.received('/bopbop/events').some((e) => e.message.event === 'gait'));
      // And the simulation's parameters, as PUT /api/sim takes them.
      await setParameters(session, [{ name: '/sim/speed', value: 2, type: 'float64' }]);
      await until(async () => (await api(server, 'GET', '/api/sim')).body.speed === 2, { message: 'speed 2' });
      await setParameters(session, [{ name: '/sim/speed', value: 1, type: 'float64' }]);
    } finally {
      await api(server, 'PUT', '/api/sim', { speed: 1 });
      await session.close();
    }
  });

  test('a refused value is answered with a status naming the parameter and its range, and changes nothing', async () => {
    const session = new FoxgloveSession(foxgloveUrl(server));
    try {
      await session.serverInfo;
      const before = await getParameters(session);
      const gaitBefore = (await api(server, 'GET', '/api/gait')).body;
      const refusals = [
        [[{ name: '/gait/step_period', value: 5 }], /\/gait\/step_period.*between 0\.5 and 1\.2 s, got 5/],
        [[{ name: '/gait/step_length', value: 'long' }], /\/gait\/step_length.*must be a number/],
        [[{ name: '/sim/speed', value: 10 }], /\/sim\/speed.*between 0\.1 and 4/],
        [[{ name: '/sim/paused', value: 'yes' }], /\/sim\/paused.*true or false/],
        [[{ name: '/gait/stride', value: 1 }], /unknown parameter \/gait\/stride/],
        [[{ name: '/sim/speed' }], /\/sim\/speed cannot be unset/],
        // Both parts at once: the simulation's valid change is not made when the gait's is refused.
        [[{ name: '/sim/speed', value: 3 }, { name: '/gait/zmp_schedule', value: [{ until: 0.5, x: 0 }] }],
          /\/gait\/zmp_schedule/],
        // Well-formed, but no periodic gait exists: the solver's refusal (PUT /api/gait's 422).
        [[{ name: '/gait/step_period', value: 0.5 }, { name: '/gait/step_length', value: 0.34 },
          { name: '/gait/zmp_schedule', value: [{ until: 1, x: 0.076, y: -0.0275 }] }], /infeasible|periodic|walked live/],
      ];
      for (const [parameters, expected] of refusals) {
        const first = session.statuses.length;
        const answer = await setParameters(session, parameters);
        const status = session.statuses.slice(first).find((s) => s.level === 2);
        assert.ok(status, `no error status for ${JSON.stringify(parameters)}`);
        assert.match(status.message, expected);
        const values = Object.fromEntries(answer.parameters.map((p) => [p.name, p.value]));
        assert.deepEqual(values, before, `${JSON.stringify(parameters)} changed the values`);
      }
      const gaitAfter = (await api(server, 'GET', '/api/gait')).body;
      assert.deepEqual(gaitAfter.gait, gaitBefore.gait);
      assert.equal(gaitAfter.pending, null);
      assert.equal((await api(server, 'GET', '/api/sim')).body.speed, before['/sim/speed']);
    } finally {
      await session.close();
    }
  });

  test('unknown channels, bad subscriptions, malformed JSON and binary garbage are answered, and everyone else is served', async () => {
    const watcher = new FoxgloveSession(foxgloveUrl(server));
    const state = new StateStream(wsUrl(server));
    await state.opened;
    await watcher.subscribe('/tf');
    const raw = new WebSocket(foxgloveUrl(server), ['foxglove.websocket.v1']);
    const statuses = [];
    raw.on('message', (data, isBinary) => {
      if (!isBinary) {
        const message = JSON.parse(data.toString());
        if (message.op === 'status') statuses.push(message);
      }
    });
    await new Promise((resolve) => raw.once('open', resolve));
    try {
      await until(() => watcher.received('/tf').length > 5, { message: '/tf before the garbage' });
      const wrongs = [
        [JSON.stringify({ op: 'subscribe', subscriptions: [{ id: 1, channelId: 999 }] }), /no channel with that id/],
        [JSON.stringify({ op: 'subscribe', subscriptions: [{ id: 2, channelId: 2 }] }), null],
        [JSON.stringify({ op: 'subscribe', subscriptions: [{ id: 2, channelId: 3 }] }), /subscription id is in use/],
        [JSON.stringify({ op: 'subscribe', subscriptions: [{ id: 3, channelId: 2 }] }), /already subscribed/],
        [JSON.stringify({ op: 'subscribe', subscriptions: [{ id: -1, channelId: 'x' }] }), /unsigned 32-bit/],
        [JSON.stringify({ op: 'unsubscribe', subscriptionIds: [77] }), /no subscription 77/],
        ['{"op": "subscribe", "subscriptions": [', /malformed JSON/],
        ['[1, 2, 3]', /string "op"/],
        [JSON.stringify({ op: 'fly' }), /op fly is not supported/],
        [Buffer.from([0x01, 0xff, 0x00, 0x13, 0x37, 0xde, 0xad]), /binary messages are not taken/],
        [Buffer.from([0x02, 0, 0, 0, 0]), /binary messages are not taken/],
      ];
      for (const [message, expected] of wrongs) {
        const first = statuses.length;
        raw.send(message);
        if (expected === null) continue;
        await until(() => statuses.length > first, { message: `a status for ${message}` });
        assert.match(statuses.at(-1).message, expected);
      }
      const seen = watcher.received('/tf').length, frames = state.count;
      await until(() => watcher.received('/tf').length > seen + 15, { timeout: 500, message: '/tf to the other client' });
      await until(() => state.count > frames + 15, { timeout: 500, message: 'frames to the /ws client' });
      assert.equal(raw.readyState, WebSocket.OPEN, 'a client that sent garbage is answered, not cut');
      // A message over the transport's limit (4 KiB) is another matter: closed with 1009, as on /ws.
      const closed = new Promise((resolve) => raw.once('close', resolve));
      raw.send(JSON.stringify({ op: 'getParameters', parameterNames: ['x'.repeat(5000)] }));
      assert.equal(await closed, 1009);
      await sleep(200);
      const still = watcher.received('/tf').length;
      await until(() => watcher.received('/tf').length > still, { timeout: 300, message: '/tf after the close' });
    } finally {
      raw.terminate();
      state.close();
      await watcher.close();
    }
  });
});

// ---- access: the token, the origins, the connection cap -----------------------------------------

describe('access to the Foxglove endpoint', () => {
  let server;
  before(async () => {
    server = await start(['--token', TOKEN, '--allow-origins', 'https://lab.example:8443', '--max-connections', '6']);
  });
  after(async () => {
    await server.stop();
    server.removeData();
  });

  test('watching is open; setParameters needs the token, in the query or the Authorization header', async () => {
    const period = async () => (await api(server, 'GET', '/api/gait')).body.gait.step_period;
    const before = await period();
    const value = Math.abs(before - 0.8) > 0.05 ? 0.8 : 0.7;
    for (const [query, headers] of [['', {}], ['?token=wrong-token-000', {}], ['', { Authorization: 'Bearer nope-nope-nope' }]]) {
      const session = new FoxgloveSession(foxgloveUrl(server, query), { headers });
      try {
        await session.subscribe('/tf');
        await until(() => session.received('/tf').length > 0, { message: 'watching without the token' });
        const first = session.statuses.length;
        const answer = await setParameters(session, [{ name: '/gait/step_period', value }]);
        assert.match(session.statuses.slice(first).find((s) => s.level === 2).message, /access token/);
        assert.equal(answer.parameters.find((p) => p.name === '/gait/step_period').value, before);
      } finally {
        await session.close();
      }
    }
    assert.equal(await period(), before);
    assert.equal((await api(server, 'GET', '/api/gait')).body.pending, null);
    for (const [query, headers] of [[`?token=${TOKEN}`, {}], ['', { Authorization: `Bearer ${TOKEN}` }]]) {
      const session = new FoxgloveSession(foxgloveUrl(server, query), { headers });
      try {
        await session.serverInfo;
        const first = session.statuses.length;
        const answer = await setParameters(session, [{ name: '/sim/speed', value: 1.5 }]);
        assert.equal(session.statuses.slice(first).filter((s) => s.level === 2).length, 0);
        assert.equal(answer.parameters.find((p) => p.name === '/sim/speed').value !== undefined, true);
        await until(async () => (await api(server, 'GET', '/api/sim')).body.speed === 1.5, { message: 'speed 1.5' });
        await setParameters(session, [{ name: '/sim/speed', value: 1 }]);
      } finally {
        await session.close();
      }
    }
    assert.ok(!server.log().includes(TOKEN), 'the access log holds the token');
  });

  test('other sites\' pages are refused, as on /ws; an allowed origin is taken', async () => {
    const url = foxgloveUrl(server);
    const offered = ['foxglove.websocket.v1'];
    assert.equal((await handshake(url, offered, { Origin: 'https://evil.example' })).status, 403);
    assert.equal((await handshake(url, offered, { Origin: 'https://lab.example:8443' })).status, 101);
    assert.equal((await handshake(url, offered, { Origin: `http://127.0.0.1:${server.port}` })).status, 101);
  });

  test('Foxglove clients count against the connection cap with everyone else', async () => {
    // Open Foxglove connections until the server refuses one (HTTP clients of this test hold a
    // slot or two meanwhile): the cap is the server's, shared with /ws and HTTP.
    const open = [];
    let refused = 0;
    try {
      for (let i = 0; i < 10 && !refused; ++i) {
        const ws = new WebSocket(foxgloveUrl(server), ['foxglove.websocket.v1']);
        refused = await new Promise((resolve) => {
          ws.once('open', () => resolve(0));
          ws.once('unexpected-response', (request, response) => {
            request.destroy();
            resolve(response.statusCode);
          });
        });
        if (!refused) open.push(ws);
      }
      assert.equal(refused, 503);
      assert.ok(open.length >= 4 && open.length <= 6, `${open.length} connections taken under a cap of 6`);
      const closed = new Promise((resolve) => open[0].once('close', resolve));
      open.shift().close();
      await closed;
      const stats = await until(async () => {
        const answer = await api(server, 'GET', '/api/stats');
        return answer.status === 200 && answer.body.server.foxglove.clients === open.length ? answer.body : undefined;
      }, { message: 'GET /api/stats once a connection is free' });
      assert.equal(stats.server.foxglove.clients, open.length);
    } finally {
      open.forEach((ws) => ws.terminate());
    }
  });
});
