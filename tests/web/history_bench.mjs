// The cost of the page's frame history (web/history.js) per frame, in Node.js's V8 (the engine
// of Chromium): push() of a real state frame of the server's stream, and frameAt() of one held
// (whole, and without poses and joints as the ground marks' redraw reads most frames), over a
// full ring of 7200 frames (docs/performance.md, "Web front end"). Not a test: it prints.
//   BOPBOP=build/release/server/bopbop node tests/web/history_bench.mjs [--frames N]
import { parseArgs } from 'node:util';
import WebSocket from 'ws';
import { FrameHistory, PARTS } from '../../web/history.js';
import { api, startServer } from './harness.mjs';

const { values } = parseArgs({ options: { frames: { type: 'string', default: '720000' } } });
const frames = Number(values.frames);
const server = await startServer();
try {
  const model = (await api(server, 'GET', '/api/model')).body;
  const frame = await new Promise((resolve) => {
    const socket = new WebSocket(server.url.replace(/^http/, 'ws').replace(/\/?$/, '/ws'));
    socket.on('message', (data) => {
      const message = JSON.parse(String(data));
      if (message.type === 'state') resolve(message);
      socket.close();
    });
  });
  const history = new FrameHistory(model, 7200);
  const time = (label, run) => {
    const begin = process.hrtime.bigint();
    run();
    const ns = Number(process.hrtime.bigint() - begin) / frames;
    console.log(`${label.padEnd(26)} ${ns.toFixed(0)} ns a frame over ${frames} frames`);
  };
  for (let pass = 0; pass < 2; ++pass) {  // the first pass warms the JIT up
    time('push()', () => {
      for (let i = 0; i < frames; ++i) {
        frame.time += 1 / 60;
        history.push(frame);
      }
    });
    let sum = 0;
    time('frameAt()', () => {
      for (let i = 0; i < frames; ++i) sum += history.frameAt(i % history.length).time;
    });
    time('frameAt(i, PARTS.POINTS)', () => {
      for (let i = 0; i < frames; ++i) sum += history.frameAt(i % history.length, PARTS.POINTS).time;
    });
    if (!(sum > 0)) throw new Error('frameAt() read nothing');
  }
} finally {
  await server.stop();
  server.removeData();
}
