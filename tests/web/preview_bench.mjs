// Benchmarks the preview while dragging (docs/performance.md, issue 13) in Chromium against the
// real server: the step-period slider is moved for --seconds with an input event every 16 ms
// while the live walk and its plots run, and the page's own metrics (bopbop.metrics(), taken
// over the drag only) give the time from each input event to its preview drawn (the render after
// the answer that covers it was applied), the time to apply an answer, and the per-frame cost of
// applying a state frame meanwhile. Not a test: it prints numbers and passes no judgement.
//   node tests/web/preview_bench.mjs [--web DIR] [--seconds S] [--runs N] [--size WIDTHxHEIGHT]
import { parseArgs } from 'node:util';
import path from 'node:path';
import { launchBrowser, openPage, robotDrawn, startServer, webDir } from './harness.mjs';

const { values } = parseArgs({ options: { web: { type: 'string', default: webDir }, seconds: { type: 'string', default: '2' }, runs: { type: 'string', default: '3' },
  size: { type: 'string', default: '1920x1080' } } });
const [width, height] = values.size.split('x').map(Number);
const ms = (x) => `${x.toFixed(2)} ms`;
const quantiles = (xs) => {
  const sorted = [...xs].sort((a, b) => a - b), at = (q) => sorted[Math.min(sorted.length - 1, Math.floor(q * sorted.length))];
  return { p50: at(0.5), p95: at(0.95), max: sorted.at(-1) };
};
const INTERVAL = 16;  // ms between input events: a mouse moving at 60 Hz

// In the page: moves the slider to and fro over 0.80 to 0.95 s (never the walked 0.75 s,
// which is no candidate), one input event per tick, as the
// browser sends them while a person drags. Resolves with the number of events, the last value
// and how long the drag took (ms: more than asked when the page's timers run late).
// dispatch false: the same ticks without events, the baseline of how late the page's timers run.
function drag({ seconds, interval, dispatch }) {
  const range = document.getElementById('period-range');
  const values = [];
  for (let v = 0.8; v <= 0.95 + 1e-9; v += 0.005) values.push(v.toFixed(3));
  const ticks = Math.round((1000 * seconds) / interval);
  const begin = performance.now();
  return new Promise((resolve) => {
    let i = 0;
    const timer = setInterval(() => {
      const k = i % (2 * values.length - 2);
      range.value = values[k < values.length ? k : 2 * values.length - 2 - k];
      if (dispatch) range.dispatchEvent(new Event('input', { bubbles: true }));
      if (++i === ticks) {
        clearInterval(timer);
        resolve({ events: i, last: Number(range.value), took: performance.now() - begin });
      }
    }, interval);
  });
}

const server = await startServer({ web: path.resolve(values.web) });
console.log(`serving ${path.resolve(values.web)} at ${width}x${height}; ${values.runs} drags of ${values.seconds} s, an input event every ${INTERVAL} ms`);
try {
  const browser = await launchBrowser({ width, height });
  const { page, errors } = await openPage(browser.context, server.url);
  await robotDrawn(page);
  await page.waitForTimeout(1000);  // past the start-up: the walk and its plots running
  // Each preview request's round trip as the browser saw it, and the server's solve time in it.
  let trips = [], solves = [];
  page.on('requestfinished', async (request) => {
    if (!request.url().includes('/api/solve?client=')) return;
    const timing = request.timing();
    trips.push(timing.responseEnd);  // ms from the request's start
    const answer = await (await request.response())?.json().catch(() => null);
    if (answer?.summary) solves.push(1000 * answer.summary.solve_time);
  });
  for (let run = 1; run <= Number(values.runs); ++run) {
    await page.locator('#gait-revert').click();  // no preview: each drag starts from the walked gait
    trips = [];
    solves = [];
    const idle = await page.evaluate(drag, { seconds: Number(values.seconds), interval: INTERVAL, dispatch: false });
    const before = await page.evaluate(() => globalThis.bopbop.metrics());
    const sentBefore = (await page.evaluate(() => globalThis.bopbop.preview())).sent;
    const { events, last, took } = await page.evaluate(drag, { seconds: Number(values.seconds), interval: INTERVAL, dispatch: true });
    // The drag's last value previewed and drawn: every input event of it has its time.
    await page.waitForFunction((n) => globalThis.bopbop.metrics().preview.count >= n, before.preview.count + events, { timeout: 30000 });
    const shown = await page.evaluate(() => globalThis.bopbop.preview());
    if (shown.candidate?.gait.step_period !== last) throw new Error(`the last value ${last} is not the one previewed`);
    const since = Object.fromEntries(['apply', 'plots', 'render', 'preview', 'previewApply'].map((k) => [k, before[k].count]));
    const m = await page.evaluate((s) => globalThis.bopbop.metrics(s), since);
    const row = (name, s, count) => console.log(`  ${name.padEnd(38)} n ${String(count).padStart(4)}  p50 ${ms(s.p50)}  p95 ${ms(s.p95)}  max ${ms(s.max)}`);
    console.log(`run ${run}: ${events} input events over ${(took / 1000).toFixed(2)} s (the same ticks with no event: `
      + `${(idle.took / 1000).toFixed(2)} s), ${shown.sent - sentBefore} requests sent (one in flight at most)`);
    row('input event -> preview drawn', m.preview, m.preview.count - before.preview.count);
    row('request round trip (browser)', quantiles(trips), trips.length);
    row('solve time in the answer (server)', quantiles(solves), solves.length);
    row('apply an answer (ghost + summary)', m.previewApply, m.previewApply.count - before.previewApply.count);
    row('apply a state frame (during the drag)', m.apply, m.apply.count - before.apply.count);
    row('redraw both live plots (during the drag)', m.plots, m.plots.count - before.plots.count);
    row('render the 3D scene (during the drag)', m.render, m.render.count - before.render.count);
  }
  if (errors.length) console.log(`page errors: ${errors.join('; ')}`);
  await browser.close();
} finally {
  await server.stop();
  server.removeData();
}
