// Measures the front end in Chromium against the real server (docs/performance.md, "Web front
// end"): the time from opening the page to the first drawn robot, over fresh profiles (no cache),
// and the per-frame cost of applying a state frame and of redrawing the plots. --web names the
// folder served: web/ (the unbundled modules, the default) or the built page, build/release/web.
//   node tests/web/measure.mjs [--web DIR] [--loads N] [--seconds S]
import { parseArgs } from 'node:util';
import path from 'node:path';
import { launchBrowser, openPage, robotDrawn, startServer, webDir } from './harness.mjs';

const { values } = parseArgs({ options: { web: { type: 'string', default: webDir }, loads: { type: 'string', default: '7' }, seconds: { type: 'string', default: '10' } } });
const median = (xs) => [...xs].sort((a, b) => a - b)[Math.floor(xs.length / 2)];
const ms = (x) => `${x.toFixed(2)} ms`;

const server = await startServer({ web: path.resolve(values.web) });
console.log(`serving ${path.resolve(values.web)}`);
try {
  const firstRobot = [], stages = {};
  for (let i = 0; i < Number(values.loads); ++i) {
    const browser = await launchBrowser({ width: 1920, height: 1080 });
    const { page } = await openPage(browser.context, server.url);
    await robotDrawn(page);
    const m = await page.evaluate(() => globalThis.bopbop.metrics());
    firstRobot.push(m.firstRobot);
    for (const [stage, t] of Object.entries(m.stages)) (stages[stage] ??= []).push(t);
    await browser.close();
  }
  console.log(`first drawn robot, ${firstRobot.length} loads in fresh profiles at 1920x1080: median ${ms(median(firstRobot))}, `
    + `min ${ms(Math.min(...firstRobot))}, max ${ms(Math.max(...firstRobot))}`);
  console.log(`  median time of each stage since navigation start: ${Object.entries(stages)
    .sort((a, b) => median(a[1]) - median(b[1])).map(([stage, ts]) => `${stage} ${median(ts).toFixed(0)} ms`).join(', ')}`);

  const browser = await launchBrowser({ width: 1920, height: 1080 });
  const { page } = await openPage(browser.context, server.url);
  await robotDrawn(page);
  await page.waitForTimeout(1000);
  const before = await page.evaluate(() => globalThis.bopbop.metrics());
  await page.waitForTimeout(1000 * Number(values.seconds));
  const m = await page.evaluate(() => globalThis.bopbop.metrics());
  await browser.close();
  const row = (name, s) => console.log(`${name.padEnd(34)} count ${String(s.count).padStart(5)}  mean ${ms(s.mean)}  p50 ${ms(s.p50)}  p95 ${ms(s.p95)}  max ${ms(s.max)}`);
  console.log(`over the last ${values.seconds} s (${m.apply.count - before.apply.count} frames received, ${m.plots.count - before.plots.count} plot redraws):`);
  row('apply a state frame (parse+scene)', m.apply);
  row('redraw both live plots', m.plots);
  row('render the 3D scene (SwiftShader)', m.render);
} finally {
  await server.stop();
  server.removeData();
}
