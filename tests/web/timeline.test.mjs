// The timeline under the 3D view (web/timeline.js, web/history.js) against the real server: a
// WebSocket client of the test's own keeps every frame it receives, and the robot the page draws
// (read from three.js through bopbop.drawnPose()) is compared with the frame of the time the
// timeline says it shows. Then the exports: the PNG, a WebM of a span and its CSV, each parsed
// here. One server, browser and page for the file; each test sets up what it needs.
import assert from 'node:assert/strict';
import { readFileSync } from 'node:fs';
import { after, before, describe, test } from 'node:test';
import WebSocket from 'ws';
import { api, launchBrowser, openPage, robotDrawn, startServer, until } from './harness.mjs';

const TOLERANCE = 1e-6;

// Every `state` frame of the server's stream, by its simulated time (the same bytes the page gets).
function recordFrames(url) {
  const frames = new Map();
  const socket = new WebSocket(url.replace(/^http/, 'ws').replace(/\/?$/, '/ws'));
  socket.on('message', (data) => {
    const message = JSON.parse(String(data));
    if (message.type !== 'state') return;
    frames.delete(message.time);  // a time seen again (after a reset) goes last, in the order received
    frames.set(message.time, message);
  });
  return { frames, close: () => socket.close(), opened: new Promise((resolve) => socket.once('open', resolve)) };
}

// The frame after `time` in the order the test's client received them.
function nextAfter(frames, time) {
  let found = false;
  for (const t of frames.keys()) {
    if (found) return t;
    if (t === time) found = true;
  }
  return undefined;
}

function assertPose(drawn, frame) {
  for (const [name, { position, orientation }] of Object.entries(frame.links)) {
    const got = drawn[name];
    assert.ok(got, `link ${name} drawn`);
    [...position, ...orientation].forEach((value, i) => {
      const actual = [...got.position, ...got.orientation][i];
      assert.ok(Math.abs(actual - value) <= TOLERANCE, `${name}[${i}] at t = ${frame.time}: drawn ${actual}, frame ${value}`);
    });
  }
}

// The 4-byte PNG signature check and the IHDR's width and height (big-endian, bytes 16 to 24).
function pngSize(bytes) {
  assert.deepEqual([...bytes.subarray(0, 8)], [0x89, 0x50, 0x4e, 0x47, 0x0d, 0x0a, 0x1a, 0x0a]);
  assert.equal(bytes.toString('latin1', 12, 16), 'IHDR');
  return { width: bytes.readUInt32BE(16), height: bytes.readUInt32BE(20) };
}

// EBML: an element id (its length marker kept), then a size (the marker taken off).
function vint(bytes, at, keepMarker) {
  const first = bytes[at];
  let length = 1;
  while (length <= 8 && !(first & (0x80 >> (length - 1)))) length += 1;
  let value = keepMarker ? first : first & (0xff >> length);
  for (let i = 1; i < length; ++i) value = value * 256 + bytes[at + i];
  const unknown = !keepMarker && value === 2 ** (7 * length) - 1;
  return { value: unknown ? Infinity : value, length };
}

const SEGMENT = 0x18538067, INFO = 0x1549a966, TIMECODE_SCALE = 0x2ad7b1, CLUSTER = 0x1f43b675, TIMECODE = 0xe7;
const BLOCK_GROUP = 0xa0, BLOCK = 0xa1, SIMPLE_BLOCK = 0xa3;

// {blocks, first, last, gap} of a WebM: the blocks' times (s) from the clusters' timecodes and
// the blocks' own offsets. Chromium's MediaRecorder writes no Duration, so this is its length.
function webmTimes(bytes) {
  let scale = 1e6, cluster = 0;  // ns per tick; the default TimecodeScale
  const times = [];
  const walk = (start, end) => {
    for (let at = start; at < end;) {
      const id = vint(bytes, at, true), size = vint(bytes, at + id.length, false);
      const body = at + id.length + size.length, stop = Math.min(end, body + size.value);
      if ([SEGMENT, INFO, CLUSTER, BLOCK_GROUP].includes(id.value)) walk(body, stop);
      else if (id.value === TIMECODE_SCALE || id.value === TIMECODE) {
        const value = bytes.readUIntBE(body, size.value);
        if (id.value === TIMECODE) cluster = value;
        else scale = value;
      } else if (id.value === SIMPLE_BLOCK || id.value === BLOCK) {
        const track = vint(bytes, body, false);
        times.push(((cluster + bytes.readInt16BE(body + track.length)) * scale) / 1e9);
      }
      at = stop;
    }
  };
  walk(0, bytes.length);
  const sorted = [...times].sort((a, b) => a - b);
  const gap = Math.max(0, ...sorted.slice(1).map((t, i) => t - sorted[i]));
  return { blocks: times.length, first: sorted[0], last: sorted.at(-1), gap };
}

// How far a video's length may be from its span's: a frame at each end, as often as the page
// draws one (SwiftShader on a busy machine: every 0.15 to 0.5 s), and never less than 0.3 s.
function slack({ gap }) {
  return Math.max(0.3, 2 * gap);
}

describe('the timeline', () => {
  let server, browser, page, errors, stream;

  before(async () => {
    server = await startServer();
    stream = recordFrames(server.url);
    await stream.opened;
    browser = await launchBrowser({ width: 1600, height: 900 });
    ({ page, errors } = await openPage(browser.context, server.url));
  });

  after(async () => {
    stream?.close();
    await browser?.close();
    await server?.stop();
    server?.removeData();
  });

  const timeline = () => page.evaluate(() => globalThis.bopbop.timeline());
  const drawn = () => page.evaluate(() => ({ timeline: globalThis.bopbop.timeline(), pose: globalThis.bopbop.drawnPose() }));

  // The walk running at real time, the page live with at least `seconds` of history.
  const liveWith = async (seconds) => {
    await robotDrawn(page);
    const { body: sim } = await api(server, 'GET', '/api/sim');
    if (sim.walk !== 'walking') await api(server, 'POST', '/api/sim/reset');
    if (sim.paused || sim.speed !== 1) await api(server, 'PUT', '/api/sim', { paused: false, speed: 1 });
    if ((await timeline()).source !== 'live') await page.locator('#timeline-live').click();
    await page.waitForFunction((s) => {
      const t = globalThis.bopbop.timeline();
      return t.source === 'live' && t.frames > 0 && t.end - t.start >= s && t.marks.every((m) => m.kind !== 'reset' || m.time + s < t.end);
    }, seconds, { polling: 100, timeout: 60000 });
  };

  // Drags the cursor on the track to the frame of about `time` (s), then steps with the keys the
  // frames left: the history grows while the mouse moves, so a drag lands near, not on it.
  const dragTo = async (time) => {
    const box = await page.locator('#timeline-track').boundingBox();
    const y = box.y + box.height / 2;
    for (let tries = 0; tries < 2; ++tries) {
      const { frames, index, time: at } = await timeline();
      const x = (i) => box.x + 1 + (i / (frames - 1)) * (box.width - 2);
      await page.mouse.move(x(index), y);
      await page.mouse.down();
      await page.mouse.move(x(index - (at - time) * 60), y, { steps: 4 });  // 60 frames a second at speed 1
      await page.mouse.up();
      await drawnAtCursor();
    }
    const frames = Math.round(((await timeline()).time - time) * 60);
    for (let i = 0; i < Math.floor(Math.abs(frames) / 60); ++i) await page.keyboard.press(frames > 0 ? '<' : '>');
    for (let i = 0; i < Math.abs(frames) % 60; ++i) await page.keyboard.press(frames > 0 ? ',' : '.');
    await drawnAtCursor();
    const { time: at } = await timeline();
    assert.ok(Math.abs(at - time) < 0.05, `dragged to t = ${at} s, not ${time} s`);
  };

  // Resolves once the frame the cursor is on is drawn (at the page's next animation frame).
  const drawnAtCursor = () => page.waitForFunction(() => {
    const t = globalThis.bopbop.timeline();
    return t.index === t.cursor;
  }, null, { polling: 20 });

  test('scrubbed back 5 s, the drawn robot is the frame of that time; a frame forward, the next one; Live moves it again', async () => {
    await liveWith(8);
    await page.keyboard.press('k');
    await drawnAtCursor();
    const paused = await timeline();
    assert.equal(paused.source, 'review');
    await dragTo(paused.time - 5);
    const back = await drawn();
    assert.equal(back.timeline.source, 'review');
    assert.ok(Math.abs(paused.time - back.timeline.time - 5) < 0.2, `scrubbed from ${paused.time} to ${back.timeline.time}`);
    const frame = stream.frames.get(back.timeline.time);
    assert.ok(frame, `the test's client got the frame of t = ${back.timeline.time}`);
    assertPose(back.pose, frame);

    await page.keyboard.press('.');
    await page.waitForFunction((i) => globalThis.bopbop.timeline().index === i + 1, back.timeline.index);
    const forward = await drawn();
    assert.equal(forward.timeline.time, nextAfter(stream.frames, back.timeline.time));
    assertPose(forward.pose, stream.frames.get(forward.timeline.time));

    // Live frames do not move the robot while the view is in the past.
    await page.waitForTimeout(300);
    assertPose((await drawn()).pose, stream.frames.get(forward.timeline.time));

    await page.locator('#timeline-live').click();
    await page.waitForFunction((t) => globalThis.bopbop.timeline().source === 'live' && globalThis.bopbop.timeline().time > t + 1,
      paused.time, { polling: 50 });
    const live = await drawn();
    const liveFrame = stream.frames.get(live.timeline.time);
    assert.ok(liveFrame);
    assertPose(live.pose, liveFrame);
    assert.deepEqual(errors, []);
  });

  test('while the view is in the past the history keeps growing', async () => {
    await liveWith(2);
    await page.keyboard.press('k');
    const first = await timeline();
    await page.waitForFunction((n) => globalThis.bopbop.timeline().frames >= n + 60, first.frames, { polling: 100 });
    const later = await timeline();
    assert.equal(later.source, 'review');
    assert.equal(later.index, first.index, 'the cursor stays on its frame');
    assert.equal(later.time, first.time);
    assert.ok(later.end > first.end);
    await page.keyboard.press('End');
    assert.equal((await timeline()).source, 'live');
  });

  test('the PNG is the 3D view at the canvas size', async () => {
    await liveWith(1);
    const [download] = await Promise.all([page.waitForEvent('download'), page.locator('#timeline-png').click()]);
    assert.match(download.suggestedFilename(), /\.png$/);
    const bytes = readFileSync(await download.path());
    const canvas = await page.evaluate(() => ({ width: document.getElementById('scene').width, height: document.getElementById('scene').height }));
    assert.deepEqual(pngSize(bytes), canvas);
    assert.ok(bytes.length > 10000, `${bytes.length} bytes`);
  });

  test('a 2 s span: its WebM lasts 2 s, its CSV has the recording\'s columns and a row per frame', async () => {
    await liveWith(4);
    await page.keyboard.press('k');
    await page.keyboard.press(']');       // the span ends at the newest frame
    await page.keyboard.press('<');
    await page.keyboard.press('<');
    await page.keyboard.press('[');       // and starts 120 frames before
    await page.keyboard.press('.');       // anywhere, then the end again: the frame kept, not
    await page.keyboard.press(',');       // the newest (live frames go on arriving while paused)
    await page.keyboard.press('>');
    await page.keyboard.press('>');
    await page.keyboard.press(']');
    const { span } = await timeline();
    assert.equal(span.to - span.from, 120);

    const [csvDownload] = await Promise.all([page.waitForEvent('download'), page.locator('#timeline-csv').click()]);
    const lines = readFileSync(await csvDownload.path(), 'utf8').trimEnd().split('\n').filter((line) => !line.startsWith('#'));
    // The server's recording CSV (api.md) has the same columns and qdd's besides.
    await api(server, 'POST', '/api/recordings', { name: 'columns', last: 1 });
    const recording = await fetch(new URL('/api/recordings/columns?format=csv', server.url)).then((r) => r.text());
    const serverColumns = recording.split('\n').find((line) => !line.startsWith('#')).split(',');
    assert.deepEqual(lines[0].split(','), serverColumns.filter((column) => !column.startsWith('qdd:')));
    assert.equal(lines.length - 1, 121);
    const first = lines[1].split(',').map(Number);
    const frame = stream.frames.get(first[0]);
    assert.ok(frame, `the span's first row, t = ${first[0]}, is a frame of the stream`);
    assert.equal(first[lines[0].split(',').indexOf('zmp_x')], frame.zmp[0]);

    const [video] = await Promise.all([page.waitForEvent('download', { timeout: 20000 }), page.locator('#timeline-video').click()]);
    const bytes = readFileSync(await video.path());
    assert.deepEqual([...bytes.subarray(0, 4)], [0x1a, 0x45, 0xdf, 0xa3]);
    const times = webmTimes(bytes);
    const { blocks, first: start, last } = times;
    // 121 frames played back at 1x: 2 s, give or take a frame at each end.
    assert.ok(blocks > 5, `${blocks} video frames`);  // as many as SwiftShader draws in 2 s on a busy machine
    assert.ok(Math.abs(last - start - 2) < slack(times), `the video lasts ${last - start} s, its frames up to ${times.gap} s apart`);
    assert.equal((await timeline()).index, span.to);
    assert.deepEqual(errors, []);
  });

  test('a span set while live is played back into its video', async () => {
    await liveWith(1);
    await page.keyboard.press('[');
    await page.waitForTimeout(1000);
    await page.keyboard.press(']');
    const { span, source } = await timeline();
    assert.equal(source, 'live');
    const [video] = await Promise.all([page.waitForEvent('download', { timeout: 20000 }), page.locator('#timeline-video').click()]);
    const times = webmTimes(readFileSync(await video.path()));
    const { first: start, last } = times;
    const expected = (span.to - span.from) / 60;
    assert.ok(Math.abs(last - start - expected) < slack(times),
      `the video lasts ${last - start} s, the span ${expected} s, its frames up to ${times.gap} s apart`);
    assert.equal((await timeline()).source, 'review');
    assert.deepEqual(errors, []);
  });

  test('frames replayed as a recording is: the label says so, the robot is drawn from them, Live goes back', async () => {
    await liveWith(3);
    const frames = [...stream.frames.values()].slice(-120);
    await page.evaluate((f) => globalThis.bopbop.replayFrames(f, { name: 'mine' }), frames);
    assert.equal((await timeline()).source, 'replay');
    await until(async () => (await page.locator('#timeline-status').textContent()).startsWith('Replaying mine'), { message: 'the label' });
    // It plays from its start to its end and stops there, while the live frames go on arriving.
    await page.waitForFunction(() => globalThis.bopbop.timeline().playing === false, null, { polling: 50, timeout: 20000 });
    const end = await drawn();
    assert.deepEqual([end.timeline.source, end.timeline.frames, end.timeline.index], ['replay', 120, 119]);
    assertPose(end.pose, frames[119]);
    await page.keyboard.press(',');
    await drawnAtCursor();
    const back = await drawn();
    assert.equal(back.timeline.time, frames[118].time);
    assertPose(back.pose, frames[118]);
    await page.locator('#timeline-live').click();
    await page.waitForFunction((t) => globalThis.bopbop.timeline().source === 'live' && globalThis.bopbop.timeline().time > t,
      frames[119].time, { polling: 50 });
    assert.deepEqual(errors, []);
  });

  // The Recordings card: keep the last 2 s on the server, Replay it from the list.
  const keepAndReplay = async (name) => {
    await page.locator('#recording-name').fill(name);
    await page.locator('#recording-last').fill('2');
    await page.locator('#recording-keep').click();
    const item = page.locator(`#recording-list li[data-name="${name}"]`);
    await item.waitFor({ timeout: 20000 });
    await item.getByRole('button', { name: 'Replay' }).click();
    await page.waitForFunction(() => globalThis.bopbop.timeline().source === 'replay', null, { polling: 50, timeout: 20000 });
  };

  test('a recording kept on the server replays with the poses the live run had, its gaits listed read-only', async () => {
    await liveWith(3);
    await keepAndReplay('kept-1');
    assert.match(await page.locator('#timeline-status').textContent(), /^Replaying kept-1/);
    assert.equal(await page.locator('#recording-walked').isHidden(), false);
    assert.match(await page.locator('#recording-walked li').first().textContent(), /0\.75 s, 0\.204 m/);
    await page.keyboard.press('k');  // paused where it is
    for (const key of [',', ',', '.', '<']) {
      await page.keyboard.press(key);
      await drawnAtCursor();
      const { timeline: at, pose } = await drawn();
      const live = stream.frames.get(at.time);
      assert.ok(live, `the test's client saw a frame at ${at.time}`);
      assertPose(pose, live);
    }
    const replayed = await timeline();
    assert.ok(replayed.frames >= 110 && replayed.frames <= 120, `${replayed.frames} frames in 2 s`);
    await page.locator('#timeline-live').click();
    await page.waitForFunction(() => globalThis.bopbop.timeline().source === 'live', null, { polling: 50 });
    assert.equal(await page.locator('#recording-walked').isHidden(), true);
    assert.deepEqual(errors, []);
  });

  test('an .mcap file opened or dropped replays; one cut short, damaged or not MCAP is refused, saying why, and the view stays live', async () => {
    await liveWith(3);
    const kept = await api(server, 'POST', '/api/recordings', { name: 'kept-2', last: 1 });
    assert.equal(kept.status, 201);
    const bytes = Buffer.from(await (await fetch(new URL('/api/recordings/kept-2', server.url))).arrayBuffer());
    const error = page.locator('#recordings .error[data-field=""]');
    const cases = [
      ['cut.mcap', bytes.subarray(0, bytes.length - 100), /cut short/],
      ['text.mcap', Buffer.from('{"type": "state"}\n'.repeat(20)), /not an MCAP file/],
      ['damaged.mcap', Buffer.concat([bytes.subarray(0, 9), Buffer.alloc(8, 0xff), bytes.subarray(17)]), /runs past the end of the file/],
    ];
    for (const [name, buffer, reason] of cases) {
      await page.locator('#recording-file').setInputFiles({ name, mimeType: 'application/octet-stream', buffer });
      await until(async () => reason.test(await error.textContent()), { message: `${name} refused: ${await error.textContent()}` });
      assert.equal((await timeline()).source, 'live', name);
    }
    // Dropped on the 3D view: a DataTransfer holding the file, as a drag from the desktop makes.
    const transfer = await page.evaluateHandle((data) => {
      const dt = new globalThis.DataTransfer();  // in the page
      dt.items.add(new globalThis.File([new Uint8Array(data)], 'kept-2.mcap'));
      return dt;
    }, [...bytes]);
    await page.locator('#scene').dispatchEvent('drop', { dataTransfer: transfer });
    await page.waitForFunction(() => globalThis.bopbop.timeline().source === 'replay', null, { polling: 50, timeout: 20000 });
    assert.equal(await error.textContent(), '');
    assert.match(await page.locator('#timeline-status').textContent(), /^Replaying kept-2\.mcap/);
    await page.locator('#timeline-live').click();
    await page.waitForFunction(() => globalThis.bopbop.timeline().source === 'live', null, { polling: 50 });
  });

  test('a session: change the gait, push, scrub back over the push, return to live, the robot walks on', async () => {
    await liveWith(2);
    await page.locator('#period-number').fill('0.6');
    await page.locator('#gait-apply').click();
    await until(async () => (await timeline()).marks.some((m) => m.kind === 'gait'), { timeout: 20000, message: 'a gait mark' });
    await page.locator('#push-y').fill('5');
    await page.locator('#push').click();
    await until(async () => (await timeline()).marks.some((m) => m.kind === 'push'), { message: 'a push mark' });
    // A push by another client (here over REST) is marked too: the frames carry it. It waits for
    // the first push's 0.1 s to end: a push given while one acts replaces it, one mark for both.
    const first = (await timeline()).marks.find((m) => m.kind === 'push');
    await page.waitForFunction((t) => globalThis.bopbop.timeline().time > t + 0.2, first.time, { polling: 50 });
    assert.equal((await api(server, 'POST', '/api/sim/push', { force: [0, -5, 0], duration: 0.1 })).status, 200);
    await until(async () => (await timeline()).marks.filter((m) => m.kind === 'push').length >= 2, { message: 'a second push mark' });
    await page.waitForTimeout(1000);

    await page.keyboard.press('k');
    const push = (await timeline()).marks.findLast((m) => m.kind === 'push');
    await dragTo(push.time - 0.5);
    const before = await drawn();
    assertPose(before.pose, stream.frames.get(before.timeline.time));
    assert.ok(before.timeline.time < push.time && before.timeline.time > push.time - 1.5, JSON.stringify([before.timeline, push]));
    await page.locator('#timeline-play').click();
    await page.waitForFunction((i) => globalThis.bopbop.timeline().index > i + 30, push.index, { polling: 50 });

    await page.locator('#timeline-live').click();
    const live = await timeline();
    await page.waitForFunction((t) => globalThis.bopbop.timeline().time > t + 1, live.time, { polling: 100 });
    const { body: sim } = await api(server, 'GET', '/api/sim');
    assert.equal(sim.walk, 'walking');
    assert.equal((await timeline()).source, 'live');
    assert.deepEqual(errors, []);
  });
});
