// Recordings read back by Foxglove's own MCAP reader (@mcap/core, pinned in this folder's
// lockfile), never by BopBop's code: `bopbop walk --record` against the CSV of the same walk, and
// the server's recordings over REST (docs/api.md, "Recordings"): start and stop, the last N
// seconds, list, download, delete, the caps and the refusals, and SIGKILL during the writes.
import assert from 'node:assert/strict';
import { spawnSync } from 'node:child_process';
import { mkdtempSync, readdirSync, readFileSync, rmSync } from 'node:fs';
import { tmpdir } from 'node:os';
import path from 'node:path';
import { after, before, describe as suite, test } from 'node:test';
import { fileURLToPath } from 'node:url';

import { api, startServer, until } from '../../support/bopbop_server.mjs';
import { describe, indexedReader } from './mcap_check.mjs';

const root = path.resolve(path.dirname(fileURLToPath(import.meta.url)), '../../..');
const binary = process.env.BOPBOP ?? path.join(root, 'build', 'release', 'server', 'bopbop');
const web = path.join(root, 'web');
const urdf = readFileSync(path.join(root, 'models', 'bopbop.urdf'), 'utf8');
const ns = (seconds) => Math.round(seconds * 1e9);
const FRAME_TOPICS = ['/tf', '/joint_states', '/bopbop/power', '/bopbop/zmp', '/bopbop/state'];  // one message a frame
const decoder = new TextDecoder();

// CSV rows as objects of numbers (the '#' lines skipped).
function parseCsv(text) {
  const lines = text.split('\n').filter((line) => line && !line.startsWith('#'));
  const columns = lines[0].split(',');
  return lines.slice(1).map((line) => Object.fromEntries(line.split(',').map((v, i) => [columns[i], Number(v)])));
}

async function download(server, name, query = '') {
  const response = await fetch(new URL(`/api/recordings/${name}${query}`, server.url));
  return { status: response.status, type: response.headers.get('content-type'),
    bytes: new Uint8Array(await response.arrayBuffer()) };
}

async function messages(bytes, args) {
  const reader = await indexedReader(bytes);
  const found = [];
  for await (const m of reader.readMessages(args)) found.push(m);
  return found;
}

// Every record and the summary agree with each other and with `frames` (one per display tick).
function checkFile(file, frames, first, last) {
  assert.equal(file.first, 'Header');
  assert.equal(file.last, 'Footer');
  assert.equal(file.records.DataEnd, 1);
  assert.equal(file.records.Statistics, 1);
  assert.equal(file.statistics.chunkCount, file.records.Chunk);
  assert.equal(file.chunkIndexes, file.records.Chunk);
  assert.equal(file.records.ChunkIndex, file.records.Chunk);
  assert.ok(file.records.MessageIndex >= file.records.Chunk, 'a Message Index after every chunk');
  assert.deepEqual(file.summaryOffsets, [0x03, 0x04, 0x08, 0x0b, 0x0d], 'schemas, channels, chunk indexes, statistics, metadata indexes');
  assert.notEqual(file.footer.summaryCrc, 0);
  assert.equal(file.statistics.schemaCount, 8);
  assert.equal(file.statistics.channelCount, 8);
  assert.equal(file.records.Schema, 16, 'each schema in the data section and in the summary');
  assert.equal(file.records.Message, file.statistics.messageCount);
  let counted = 0;
  for (const [topic, channel] of Object.entries(file.channels)) {
    assert.equal(channel.messageEncoding, 'json', topic);
    assert.equal(channel.schemaEncoding, 'jsonschema', topic);
    assert.equal(channel.schemaTitle, channel.schemaName, topic);
    assert.equal(channel.streamed.length, channel.counted, `${topic}: statistics against a streamed read`);
    assert.deepEqual(channel.indexed, channel.streamed, `${topic}: an indexed read against a streamed one`);
    counted += channel.counted;
  }
  assert.equal(counted, file.statistics.messageCount);
  for (const topic of FRAME_TOPICS) assert.equal(file.channels[topic].counted, frames, topic);
  assert.equal(file.channels['/robot_description'].counted, 1);
  assert.equal(file.channels['/tf'].schemaName, 'foxglove.FrameTransforms');
  assert.equal(file.channels['/joint_states'].schemaName, 'foxglove.JointStates');
  assert.equal(file.channels['/bopbop/zmp'].schemaName, 'foxglove.SceneUpdate');
  assert.equal(file.channels['/bopbop/state'].schemaName, 'bopbop.State');
  assert.equal(file.statistics.messageStartTime, ns(first));
  assert.equal(file.statistics.messageEndTime, ns(last));
  assert.deepEqual(file.metadata[0].entries.frames, String(frames));
}

suite('bopbop walk --record', () => {
  const dir = mkdtempSync(path.join(tmpdir(), 'bopbop-record-'));
  const mcapPath = path.join(dir, 'walk.mcap');
  let bytes, rows, file;
  before(async () => {
    const run = spawnSync(binary, ['walk', '--steps', '8', '--format', 'csv', '--out', path.join(dir, 'walk.csv'),
      '--record', mcapPath], { encoding: 'utf8' });
    assert.equal(run.status, 0, run.stderr);
    rows = parseCsv(readFileSync(path.join(dir, 'walk.csv'), 'utf8'));
    bytes = new Uint8Array(readFileSync(mcapPath));
    file = await describe(bytes);
  });
  after(() => rmSync(dir, { recursive: true, force: true }));

  test('every record, the summary and its statistics agree with the frames of the same walk', () => {
    checkFile(file, rows.length, rows[0].time, rows[rows.length - 1].time);
    assert.ok(file.records.Chunk >= 2, `several chunks (${file.records.Chunk}) for the index to mean something`);
    assert.deepEqual(file.channels['/tf'].streamed, rows.map((r) => ns(r.time)));
  });

  test('an indexed read by time range gives exactly the frames in it, forwards and backwards', async () => {
    const [a, b] = [rows[100].time, rows[250].time];
    const found = await messages(bytes, { topics: ['/joint_states'], startTime: BigInt(ns(a)), endTime: BigInt(ns(b)) });
    assert.equal(found.length, 151);
    assert.deepEqual(found.map((m) => Number(m.logTime)), rows.slice(100, 251).map((r) => ns(r.time)));
    const reversed = await messages(bytes, { topics: ['/joint_states'], startTime: BigInt(ns(a)), endTime: BigInt(ns(b)), reverse: true });
    assert.deepEqual(reversed.map((m) => m.logTime), found.map((m) => m.logTime).reverse());
    for (const [k, m] of found.entries()) {
      const joints = JSON.parse(decoder.decode(m.data)).joints;
      for (const joint of joints) assert.ok(Math.abs(joint.position - rows[100 + k][`q:${joint.name}`]) < 1e-5, joint.name);
    }
  });

  test("each frame's /bopbop/state is the CSV row of the same frame, which another writer wrote", async () => {
    const states = (await messages(bytes, { topics: ['/bopbop/state'] })).map((m) => JSON.parse(decoder.decode(m.data)));
    assert.equal(states.length, rows.length);
    for (const [k, state] of states.entries()) {
      const row = rows[k];
      assert.equal(state.type, 'state');
      assert.equal(state.index, row.index);
      assert.ok(Math.abs(state.time - row.time) < 1e-8, `frame ${k}: ${state.time} against ${row.time}`);
      assert.ok(Math.abs(state.power - row.power) <= 1e-5 * Math.max(1, Math.abs(row.power)), `power at frame ${k}`);
      for (const [joint, q] of Object.entries(state.q)) assert.ok(Math.abs(q - row[`q:${joint}`]) < 1e-5, `${joint} at frame ${k}`);
      for (const [link, pose] of Object.entries(state.links)) {
        const csv = ['x', 'y', 'z', 'qw', 'qx', 'qy', 'qz'].map((c) => row[`${link}:${c}`]);
        [...pose.position, ...pose.orientation].forEach((v, i) => assert.ok(Math.abs(v - csv[i]) < 1e-5, `${link} at frame ${k}`));
      }
    }
  });

  test('the URDF, the gait and a step event each step', async () => {
    const [description] = await messages(bytes, { topics: ['/robot_description'] });
    assert.equal(JSON.parse(decoder.decode(description.data)).data, urdf);
    const [gait] = await messages(bytes, { topics: ['/bopbop/gait'] });
    const walked = JSON.parse(decoder.decode(gait.data));
    assert.equal(walked.gait.step_period, 0.75);
    assert.ok(walked.summary.mean_power > 0);
    const events = (await messages(bytes, { topics: ['/bopbop/events'] })).map((m) => JSON.parse(decoder.decode(m.data)));
    assert.deepEqual(events.map((e) => e.step), [1, 2, 3, 4, 5, 6, 7]);
  });

  test('a summary with a byte changed is refused by its CRC', async () => {
    const changed = bytes.slice();
    changed[changed.length - 200] ^= 0xff;  // inside the summary section
    await assert.rejects(indexedReader(changed), /crc/i);
  });

  test('a bad --record is refused naming the flag, and nothing is written', () => {
    for (const [record, reason] of [['walk.txt', /--record must name a FILE\.mcap/], [path.join(dir, 'no', 'such.mcap'), /--record: cannot write/]]) {
      const run = spawnSync(binary, ['walk', '--steps', '1', '--record', record], { encoding: 'utf8' });
      assert.equal(run.status, 2);
      assert.match(run.stderr, reason);
    }
  });
});

suite('recordings over REST', () => {
  let server;
  before(async () => {
    server = await startServer({ binary, web });
  });
  after(async () => {
    await server.stop();
    server.removeData();
  });

  test('start, a push, a pause, stop: every frame and event, read back in MCAP and CSV', async () => {
    assert.equal((await api(server, 'GET', '/api/recorder')).body.recording, false);
    const started = await api(server, 'POST', '/api/recorder/start', { name: 'walk-1' });
    assert.equal(started.status, 200);
    assert.equal(started.body.recording, true);
    assert.equal((await api(server, 'POST', '/api/recorder/start', { name: 'walk-2' })).status, 409);
    await until(async () => (await api(server, 'GET', '/api/recorder')).body.frames >= 30, { message: '30 frames' });
    assert.equal((await api(server, 'POST', '/api/sim/push', { force: [5, 0, 0], duration: 0.1 })).status, 200);
    assert.equal((await api(server, 'PUT', '/api/sim', { paused: true })).status, 200);
    await new Promise((resolve) => setTimeout(resolve, 300));
    assert.equal((await api(server, 'PUT', '/api/sim', { paused: false })).status, 200);
    const heavy = [{ link: 'trunk', mass_scale: 1.1 }];
    assert.equal((await api(server, 'PUT', '/api/sim', { mismatch: heavy })).status, 200);
    await until(async () => (await api(server, 'GET', '/api/recorder')).body.frames >= 90, { message: '90 frames' });
    assert.equal((await api(server, 'PUT', '/api/sim', { mismatch: [], noise: { cop: 0.001, seed: 5 } })).status, 200);
    // An external controller in charge for a second of the recording: examples/controller.py, in real time.
    const controller = spawnSync('/usr/bin/python3', [path.join(root, 'examples', 'controller.py'), '--url',
      server.url.replace(/^http/, 'ws') + 'controller', '--timing', 'real-time', '--seconds', '1'], { encoding: 'utf8' });
    assert.equal(controller.status, 0, controller.stderr);
    await until(async () => (await api(server, 'GET', '/api/sim')).body.controller.in_charge === 'built-in',
      { message: 'the built-in control back' });
    const stopped = await api(server, 'POST', '/api/recorder/stop');
    assert.equal(stopped.status, 201, JSON.stringify(stopped.body));
    assert.equal(stopped.body.name, 'walk-1');
    assert.equal((await api(server, 'POST', '/api/recorder/stop')).status, 409);

    const mcap = await download(server, 'walk-1');
    assert.equal(mcap.status, 200);
    assert.equal(mcap.type, 'application/x-mcap');
    assert.equal(mcap.bytes.length, stopped.body.bytes.mcap);
    const file = await describe(mcap.bytes);
    // Paused frames repeat the first paused one: one frame of the pause, so the times strictly increase but once.
    checkFile(file, stopped.body.frames, stopped.body.start, stopped.body.end);
    const events = (await messages(mcap.bytes, { topics: ['/bopbop/events'] })).map((m) => JSON.parse(decoder.decode(m.data)).event);
    for (const event of ['push', 'pause', 'resume']) assert.ok(events.includes(event), `${event} in ${events}`);
    // The model error is recorded with the run, as it was set.
    const logs = (await messages(mcap.bytes, { topics: ['/bopbop/events'] })).map((m) => JSON.parse(decoder.decode(m.data)));
    const mismatch = logs.find((e) => e.event === 'mismatch');
    assert.ok(mismatch, `a mismatch event in ${events}`);
    assert.deepEqual(JSON.parse(mismatch.message.slice(mismatch.message.indexOf('['))),
      [{ link: 'trunk', mass_scale: 1.1, inertia_scale: 1.1, com_shift: [0, 0, 0] }]);
    // So are the controller's terms, as its hello asked, and the built-in control's return.
    const control = logs.filter((e) => e.event === 'control').map((e) => e.message);
    assert.equal(control.length, 2, control.join('; '));
    const terms = JSON.parse(control[0].slice(control[0].indexOf('{')));
    assert.deepEqual([terms.rate, terms.timing, terms.feedback, terms.noise.seed], [200, 'real-time', true, 1]);
    assert.equal(control[1], 'the built-in control is in charge');
    // And the noise the built-in feedback read, with its seed.
    const noise = logs.find((e) => e.event === 'noise');
    assert.ok(noise, `a noise event in ${events}`);
    const read = JSON.parse(noise.message.slice(noise.message.indexOf('{')));
    assert.deepEqual([read.cop, read.seed, read.encoder_angle], [0.001, 5, 0]);
    assert.equal(noise.level, 3);  // foxglove.LogLevel WARNING, as a model error's: the world is not ideal
    const csv = await download(server, 'walk-1', '?format=csv');
    assert.equal(csv.type, 'text/csv');
    const rows = parseCsv(decoder.decode(csv.bytes));
    assert.equal(rows.length, stopped.body.frames);
    assert.equal(rows[0].t, stopped.body.start);
    assert.ok('pelvis:qw' in rows[0] && 'q:right_knee_pitch' in rows[0] && 'pen_z' in rows[0], Object.keys(rows[0]).join());
  });

  test('the last N seconds of the ring, listed, downloaded and deleted', async () => {
    const kept = await api(server, 'POST', '/api/recordings', { name: 'last-1', last: 1 });
    assert.equal(kept.status, 201, JSON.stringify(kept.body));
    assert.equal(kept.body.frames, 60);
    checkFile(await describe((await download(server, 'last-1')).bytes), 60, kept.body.start, kept.body.end);
    const listed = (await api(server, 'GET', '/api/recordings')).body;
    assert.deepEqual(listed.recordings.map((r) => r.name), ['last-1', 'walk-1']);
    assert.deepEqual(listed.recordings[0].bytes, kept.body.bytes);
    assert.equal((await api(server, 'DELETE', '/api/recordings/last-1')).status, 204);
    assert.equal((await api(server, 'DELETE', '/api/recordings/last-1')).status, 404);
    assert.equal((await download(server, 'last-1')).status, 404);
  });

  test('refusals name the field and the range, and change nothing', async () => {
    const before_ = (await api(server, 'GET', '/api/recordings')).body;
    const refused = [
      [{ name: 'walk-1', last: 1 }, 409, 'name'],
      [{ name: 'bad name', last: 1 }, 400, 'name', /1 to 64 of A-Z a-z 0-9 _ -/],
      [{ name: 'x', last: 500 }, 400, 'last', /0\.1/],
      [{ name: 'x', last: 0 }, 400, 'last', /120/],
      [{ name: 'x' }, 400, 'last'],
      [{ name: 'x', last: 1, speed: 2 }, 400, 'speed'],
    ];
    for (const [body, status, field, message] of refused) {
      const answer = await api(server, 'POST', '/api/recordings', body);
      assert.equal(answer.status, status, JSON.stringify(body));
      assert.equal(answer.body.error.field, field, JSON.stringify(answer.body));
      if (message) assert.match(answer.body.error.message, message);
    }
    assert.equal((await api(server, 'POST', '/api/recorder/start', { name: '../x' })).body.error.field, 'name');
    assert.equal((await api(server, 'GET', '/api/recordings/nothing')).status, 404);
    assert.equal((await download(server, 'walk-1', '?format=bag')).status, 400);
    assert.deepEqual((await api(server, 'GET', '/api/recordings')).body, before_);
  });

  test('past the cap in number, a clear 429', async () => {
    const cap = (await api(server, 'GET', '/api/recordings')).body.max_recordings;
    for (let k = (await api(server, 'GET', '/api/recordings')).body.recordings.length; k < cap; ++k)
      assert.equal((await api(server, 'POST', '/api/recordings', { name: `fill-${k}`, last: 0.1 })).status, 201);
    const past = await api(server, 'POST', '/api/recordings', { name: 'one-more', last: 0.1 });
    assert.equal(past.status, 429);
    assert.equal(past.body.error.code, 'too_many_recordings');
    assert.match(past.body.error.message, new RegExp(`at most ${cap} recordings`));
    assert.equal((await api(server, 'POST', '/api/recorder/start', { name: 'one-more' })).status, 429);
    assert.equal((await api(server, 'GET', '/api/recordings')).body.recordings.length, cap);
  });
});

suite('recordings past the bytes cap (--max-recordings-mib 1)', () => {
  let server;
  before(async () => {
    server = await startServer({ binary, web, extra: ['--max-recordings-mib', '1'] });
  });
  after(async () => {
    await server.stop();
    server.removeData();
  });

  test('the one that would pass 1 MiB is refused with a clear 429, and what is kept stays whole', async () => {
    const listed = (await api(server, 'GET', '/api/recordings')).body;
    assert.equal(listed.max_bytes, 1 << 20);
    await until(async () => (await api(server, 'GET', '/api/sim')).body.time >= 1.5, { message: '1 s of walk in the ring' });
    const first = await api(server, 'POST', '/api/recordings', { name: 'first', last: 1 });
    assert.equal(first.status, 201, JSON.stringify(first.body));
    const size = first.body.bytes.mcap + first.body.bytes.csv;
    assert.ok(size > (1 << 19) && size < (1 << 20), `one second is ${size} bytes: the second passes the cap`);
    const past = await api(server, 'POST', '/api/recordings', { name: 'second', last: 1 });
    assert.equal(past.status, 429, JSON.stringify(past.body));
    assert.match(past.body.error.message, new RegExp(`at most ${1 << 20} bytes of recordings are kept`));
    const after_ = (await api(server, 'GET', '/api/recordings')).body.recordings;
    assert.deepEqual(after_.map((r) => r.name), ['first']);
    const kept = await download(server, 'first');
    assert.equal(kept.bytes.length, first.body.bytes.mcap);
    checkFile(await describe(kept.bytes), 60, first.body.start, first.body.end);
  });
});

suite('recordings survive SIGKILL', () => {
  const data = mkdtempSync(path.join(tmpdir(), 'bopbop-recordings-'));
  after(() => rmSync(data, { recursive: true, force: true }));

  // Writes and deletes its own names until the server dies; `kept` is what it acknowledged, and
  // it resolves with how many recordings it wrote.
  async function writer(server, prefix, kept, inFlight) {
    for (let k = 0; ; ++k) {
      const name = `${prefix}-${k}`;
      try {
        inFlight.add(name);
        const answer = await api(server, 'POST', '/api/recordings', { name, last: 0.2 });
        assert.equal(answer.status, 201, JSON.stringify(answer.body));
        kept.set(name, answer.body);
        inFlight.delete(name);
        const old = `${prefix}-${k - 2}`;
        if (kept.has(old)) {
          inFlight.add(old);
          assert.equal((await api(server, 'DELETE', `/api/recordings/${old}`)).status, 204);
          kept.delete(old);
          inFlight.delete(old);
        }
      } catch (error) {
        if (error instanceof assert.AssertionError) throw error;
        return k;  // the server was killed: k recordings were acknowledged
      }
    }
  }

  test('every acknowledged recording is there, whole, after each kill', async () => {
    const kept = new Map();
    let acknowledged = 0;
    for (let round = 0; round < 3; ++round) {
      const server = await startServer({ binary, web, data });
      const inFlight = new Set();
      await until(async () => (await api(server, 'GET', '/api/recorder')).body.recording === false);
      await new Promise((resolve) => setTimeout(resolve, 300));  // frames in the ring
      const writers = [0, 1].map((w) => writer(server, `r${round}w${w}`, kept, inFlight));
      await new Promise((resolve) => setTimeout(resolve, 500 + 1000 * Math.random()));
      await server.kill('SIGKILL');
      for (const written of await Promise.all(writers)) acknowledged += written;
      const restarted = await startServer({ binary, web, data });
      try {
        const listed = new Set((await api(restarted, 'GET', '/api/recordings')).body.recordings.map((r) => r.name));
        // A write or a delete unanswered at the kill landed or did not: either way what is listed is whole.
        for (const name of inFlight) {
          if (listed.has(name)) kept.set(name, null);
          else kept.delete(name);
        }
        for (const [name, body] of kept) {
          assert.ok(listed.has(name), `round ${round}: ${name} acknowledged, not listed`);
          const mcap = await download(restarted, name);
          const file = await describe(mcap.bytes);
          if (body === null) continue;
          assert.equal(mcap.bytes.length, body.bytes.mcap, name);
          checkFile(file, body.frames, body.start, body.end);
        }
        for (const name of listed) assert.ok(kept.has(name), `round ${round}: ${name} listed, never written`);
        const hidden = readdirSync(path.join(data, 'recordings')).filter((f) => f.startsWith('.'));
        assert.deepEqual(hidden, [], 'no temporary file left once a server has started');
      } finally {
        await restarted.stop();
      }
    }
    assert.ok(acknowledged > 6, `too few writes (${acknowledged}) to mean anything`);
  });
});
