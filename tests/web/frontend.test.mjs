// BopBop's front end in a real browser against the real server. One server, one browser and one
// page for the file, to spare a start-up per test; each test sets up what it needs (the walk
// running, the gait it expects walked, the form filled, the tab, the camera, the window size)
// rather than rely on the tests before it, so any one of them can run alone
// (node --test --test-name-pattern=...). Waits are on conditions, never on fixed delays.
import assert from 'node:assert/strict';
import { copyFileSync, existsSync, readdirSync, readFileSync } from 'node:fs';
import path from 'node:path';
import { after, before, describe, test } from 'node:test';
import {
  api, artifacts, launchBrowser, openPage, pagePolicy, pixelTools, rendered, robotDrawn, root, screenshot, startServer, until, webDir,
} from './harness.mjs';

const SIZE = { width: 1600, height: 900 };

describe('BopBop in the browser', () => {
  let server, browser, page, errors, pixels;
  let reference;  // the gait the server starts with: {step_period, step_length, zmp_schedule}

  before(async () => {
    server = await startServer();
    reference = (await api(server, 'GET', '/api/gait')).body.gait;
    browser = await launchBrowser(SIZE);
    pixels = await pixelTools(browser.context);
    ({ page, errors } = await openPage(browser.context, server.url));
  });

  after(async () => {
    await browser?.close();
    await server?.stop();
    server?.removeData();
  });

  const hudTime = async () => Number(await page.locator('#hud-time').textContent());
  const text = (selector) => page.locator(selector).textContent();
  // The series named in a uPlot legend, without the x axis's entry (shown when values follow the cursor).
  const seriesLegend = async (plot, xLabel) => (await plot.locator('.u-legend .u-series .u-label').allTextContents())
    .filter((label) => label !== xLabel);
  // The 3D view once it has drawn the last change: two draws later, the first of them composited.
  const canvasShot = async (name) => {
    await rendered(page, 2);
    return screenshot(page.locator('#scene'), name);
  };

  // What most tests start from: the Live tab at the usual size with the robot drawn, the walk
  // running at real time and not tipped, and the page showing it; `camera` chosen if given.
  const live = async ({ camera } = {}) => {
    await page.setViewportSize(SIZE);
    await robotDrawn(page);
    if ((await page.locator('#tab-live').getAttribute('aria-selected')) !== 'true') await page.locator('#tab-live').click();
    const { body: sim } = await api(server, 'GET', '/api/sim');
    if (sim.tipping) await api(server, 'POST', '/api/sim/reset');
    if (sim.paused || sim.speed !== 1) await api(server, 'PUT', '/api/sim', { paused: false, speed: 1 });
    await until(async () => (await text('#sim-pause')) === 'Pause' && (await text('#hud-speed')) === '1'
      && (await page.locator('#tipping').isHidden()), { message: 'the page to show the walk running' });
    if (camera) {
      await page.locator(`[data-camera="${camera}"]`).click();
      assert.equal(await page.locator(`[data-camera="${camera}"]`).getAttribute('aria-pressed'), 'true');
    }
  };

  // The server's starting gait walked with nothing pending, the page's summary showing it, and
  // the gait form holding it (Revert).
  const walkReference = async () => {
    const same = (gait) => JSON.stringify(gait) === JSON.stringify(reference);
    const { body } = await api(server, 'GET', '/api/gait');
    if (body.pending || !same(body.gait)) {
      assert.equal((await api(server, 'PUT', '/api/gait', reference)).status, 200);
      await until(async () => {
        const { body: now } = await api(server, 'GET', '/api/gait');
        return !now.pending && same(now.gait);
      }, { timeout: 20000, message: 'the starting gait to be walked' });
    }
    const shown = `${reference.step_period.toFixed(3)} s${reference.step_length.toFixed(3)} m`;
    await until(async () => (await page.locator('#summary-list dd').allTextContents()).slice(0, 2).join('') === shown
      && (await text('#summary-pending')) === '', { message: 'the summary of the starting gait' });
    await page.locator('#gait-revert').click();
    assert.equal(Number(await page.locator('#period-number').inputValue()), reference.step_period);
    assert.equal(await page.locator('#zmp-rows tr').count(), reference.zmp_schedule.length);
  };

  test('the page loads and draws the robot with no console errors', async () => {
    errors.length = 0;  // what earlier tests asked for (refused values, a stopped server) is not this test's
    await page.reload();
    await robotDrawn(page);
    // Live, with a second of frames applied: past the start-up requests and the first step boundary.
    await until(async () => (await page.locator('#connection').getAttribute('data-state')) === 'open', { message: 'the stream' });
    await page.waitForFunction(() => globalThis.bopbop.metrics().apply.count >= 60, null, { polling: 50 });
    assert.deepEqual(errors, []);
  });

  test('the page runs under its own strict policy: no inline script or style, nothing from elsewhere', () => {
    const { policy, importMapHash } = pagePolicy();
    assert.match(policy, /default-src 'self'/);
    assert.match(policy, /style-src 'self'(;|$)/);
    assert.ok(policy.includes(`script-src 'self' ${importMapHash};`), `script-src allows the import map by its hash ${importMapHash}`);
    assert.doesNotMatch(policy, /unsafe-(inline|eval)/);
  });

  test('index.html asks for every module up front, and each exists', () => {
    const html = readFileSync(path.join(webDir, 'index.html'), 'utf8');
    const preloaded = [...html.matchAll(/<link rel="modulepreload" href="([^"]+)">/g)].map((m) => m[1]);
    const modules = readdirSync(webDir).filter((f) => f.endsWith('.js') && f !== 'main.js');
    assert.deepEqual(modules.filter((m) => !preloaded.includes(m)), [], 'modules missing from the modulepreload list');
    for (const href of preloaded) assert.ok(existsSync(path.join(webDir, href)), `${href} exists`);
  });

  test('the canvas shows the robot', async () => {
    await live({ camera: 'follow' });
    const shot = await canvasShot('robot');
    const blue = await pixels.trunkPixels(shot);
    assert.ok(blue > 1000, `trunk-coloured pixels: ${blue}; the empty scene has none`);
  });

  test('frames arrive and the robot moves', async () => {
    await live({ camera: 'follow' });
    const t0 = await hudTime();
    const before = await canvasShot('moving-1');
    await until(async () => (await hudTime()) >= t0 + 1, { message: 'a second of simulated time' });
    const later = await canvasShot('moving-2');
    const { differing } = await pixels.differ(before, later);
    assert.ok(differing > 500, `pixels changed: ${differing}`);
  });

  test('frames make no three.js objects: poses are copied into the ones built at start', async () => {
    await live();
    const { made, frames } = await page.evaluate(async () => {
      // The page's own three (the import map gives the same module), whose ids count every
      // Object3D, BufferGeometry and Material made since it loaded.
      const THREE = await import('three');
      const ids = () => [new THREE.Object3D().id, new THREE.BufferGeometry().id, new THREE.MeshBasicMaterial().id];
      const applied = () => globalThis.bopbop.metrics().apply.count;
      const before = ids(), count = applied();
      // 90 frames: 1.5 s of walking at 60 Hz, two step boundaries with their new footprints.
      await new Promise((resolve) => {
        const check = () => (applied() >= count + 90 ? resolve() : setTimeout(check, 50));
        check();
      });
      const after = ids();
      return { made: after.map((id, i) => id - before[i] - 1), frames: globalThis.bopbop.metrics().apply.count - count };
    });
    assert.ok(frames >= 90, `frames applied meanwhile: ${frames}`);
    assert.deepEqual(made, [0, 0, 0], 'Object3D, BufferGeometry and Material made during the frames');
  });

  test('switching camera changes the view, and a reload keeps it', async () => {
    await live({ camera: 'follow' });
    const follow = await canvasShot('camera-follow');
    await page.locator('#scene').focus();
    await page.keyboard.press('3');
    assert.equal(await page.locator('[data-camera="side"]').getAttribute('aria-pressed'), 'true');
    const side = await canvasShot('camera-side');
    const { differing, total } = await pixels.differ(follow, side);
    assert.ok(differing > 0.05 * total, `pixels changed: ${differing} of ${total}`);
    await page.locator('[data-camera="top"]').click();
    const top = await canvasShot('camera-top');
    assert.ok((await pixels.differ(side, top)).differing > 0.05 * total);

    await page.reload();
    await robotDrawn(page);
    assert.equal(await page.locator('[data-camera="top"]').getAttribute('aria-pressed'), 'true');
    await page.locator('[data-camera="follow"]').click();
  });

  test('a gait applied through the controls reaches GET /api/gait', async () => {
    await live();
    await walkReference();
    assert.notEqual(reference.step_period, 0.8);
    await page.locator('#period-number').fill('0.8');
    await page.locator('#gait-apply').click();
    await until(async () => /Solved/.test(await page.locator('#gait-status').textContent()), { timeout: 20000, message: 'the solve' });
    await until(async () => (await api(server, 'GET', '/api/gait')).body.gait.step_period === 0.8,
      { timeout: 10000, message: 'the gait to be walked' });
    await until(async () => (await page.locator('#summary-list').textContent()).includes('0.800 s'), { message: 'the summary' });
  });

  test('a bad value shows the server\'s error next to its field, and the walk goes on', async () => {
    await live();
    await walkReference();
    const refused = await api(server, 'PUT', '/api/gait', { step_period: -1 });
    assert.equal(refused.status, 400);
    await page.locator('#period-number').fill('-1');
    await page.locator('#gait-apply').click();
    const slot = page.locator('[data-field="step_period"] .error');
    await until(async () => (await slot.textContent()) === refused.body.error.message, { message: 'the error text' });
    assert.equal(await page.locator('#period-number').getAttribute('aria-invalid'), 'true');

    // A ZMP point off the sole names its row.
    await page.locator('#gait-revert').click();
    await page.locator('#zmp-rows tr:nth-child(2) input[data-key="x"]').fill('0.5');
    await page.locator('#gait-apply').click();
    const zmpSlot = page.locator('[data-field="zmp_schedule"] .error');
    await until(async () => /zmp_schedule\[1\]/.test(await zmpSlot.textContent()), { message: 'the ZMP error' });

    const t0 = await hudTime();
    await until(async () => (await hudTime()) > t0, { message: 'the robot to keep walking' });
    assert.deepEqual((await api(server, 'GET', '/api/gait')).body.gait, reference);
    await page.locator('#gait-revert').click();
    assert.equal(await zmpSlot.textContent(), '');
    await screenshot(page, 'error-shown');
  });

  test('an infeasible gait says why, and the robot keeps walking the old one', async () => {
    await live();
    await walkReference();
    assert.equal(reference.zmp_schedule.length, 3);
    // One ZMP point far forward and inwards: the trunk would have to leave its joint limits.
    const rows = page.locator('#zmp-rows tr');
    await page.getByRole('button', { name: 'Remove ZMP row 1' }).click();
    await page.getByRole('button', { name: 'Remove ZMP row 1' }).click();
    assert.equal(await rows.count(), 1);
    await page.getByLabel('ZMP row 1 x').fill('0.07');
    await page.getByLabel('ZMP row 1 y').fill('0.025');
    await page.locator('#gait-apply').click();
    const general = page.locator('#gait-form .error[data-field=""]');
    await until(async () => /no periodic gait: .*joint limits.*keeps walking the previous gait/.test(await general.textContent()),
      { timeout: 20000, message: 'the infeasible message' });
    const t0 = await hudTime();
    await until(async () => (await hudTime()) > t0, { message: 'the robot to keep walking' });
    const { body } = await api(server, 'GET', '/api/gait');
    assert.deepEqual(body.gait, reference);
    assert.equal(body.pending, null);
    await screenshot(page, 'infeasible');
    await page.locator('#gait-revert').click();
    assert.equal(await rows.count(), 3);
  });

  test('the plot updates', async () => {
    await live();
    const plot = page.locator('#plot-total canvas');
    const first = await screenshot(plot, 'plot-1');
    const drawn = (await page.evaluate(() => globalThis.bopbop.metrics().plots.count));
    const t0 = await hudTime();
    // A second of the 6 s window scrolled by, and the plot redrawn since.
    await until(async () => (await hudTime()) >= t0 + 1, { message: 'a second of simulated time' });
    await page.waitForFunction((n) => globalThis.bopbop.metrics().plots.count > n, drawn + 10, { polling: 50 });
    const second = await screenshot(plot, 'plot-2');
    assert.ok((await pixels.differ(first, second)).differing > 100);
    assert.ok((await page.evaluate(() => globalThis.bopbop.metrics().plots.count)) > drawn + 10);
  });

  test('pause, speed and resume reach the simulation', async () => {
    await live();
    await page.locator('#sim-pause').click();
    await until(async () => (await api(server, 'GET', '/api/sim')).body.paused === true, { message: 'paused' });
    await until(async () => (await text('#sim-pause')) === 'Resume', { message: 'the Resume label' });
    // Paused, the server's time stands still and the page shows that time.
    const { body: sim } = await api(server, 'GET', '/api/sim');
    await until(async () => (await hudTime()) === Number(sim.time.toFixed(2)), { message: 'the HUD at the paused time' });
    assert.equal((await api(server, 'GET', '/api/sim')).body.time, sim.time);
    await page.locator('#speed-number').fill('2');
    await page.locator('#speed-number').press('Enter');
    await until(async () => (await api(server, 'GET', '/api/sim')).body.speed === 2, { message: 'speed 2' });
    await page.locator('#speed-number').fill('9');
    await page.locator('#speed-number').press('Enter');
    await until(async () => /speed/.test(await page.locator('[data-field="speed"] .error').textContent()), { message: 'the speed error' });
    await page.locator('#sim-pause').click();
    await until(async () => (await api(server, 'GET', '/api/sim')).body.paused === false, { message: 'resumed' });
    await page.locator('#speed-number').fill('1');
    await page.locator('#speed-number').press('Enter');
    await until(async () => (await api(server, 'GET', '/api/sim')).body.speed === 1, { message: 'speed 1' });
  });

  test('a hard push tips the robot, the page says why, and reset walks again', async () => {
    await live();
    await page.locator('#push-x').fill('0');
    await page.locator('#push-y').fill('300');
    await page.locator('#push-duration').fill('0.2');
    await page.locator('#push').click();
    const banner = page.locator('#tipping');
    await until(() => banner.isVisible(), { timeout: 10000, message: 'the tipping banner' });
    await until(async () => /BopBop fell (forwards|backwards|to its left|to its right)/.test(await banner.textContent()), { message: 'the reason' });
    await screenshot(page, 'tipping');
    await page.locator('#sim-reset').click();
    await until(async () => !(await banner.isVisible()), { message: 'the walk to restart' });
    assert.ok(await hudTime() < 5, 'reset goes back to the start of the gait');
    await page.locator('#push-y').fill('10');
    await page.locator('#push-duration').fill('0.1');
  });

  test('a preset is saved and listed, and a bad name is refused with the server\'s reason', async () => {
    await live();
    await walkReference();
    const name = `web_test_${Date.now()}`;  // not listed before, whatever ran on this page earlier
    await page.locator('#period-number').fill('0.8');
    await page.locator('#preset-name').fill(name);
    await page.locator('#preset-save').click();
    await until(async () => (await page.locator('#preset-select option').allTextContents()).includes(name), { message: 'the preset listed' });
    const { body } = await api(server, 'GET', `/api/presets/${name}`);
    assert.equal(body.gait.step_period, 0.8);
    await page.locator('#period-number').fill('0.9');
    await page.locator('#preset-select').selectOption(name);
    await page.locator('#preset-load').click();
    await until(async () => (await page.locator('#period-number').inputValue()) === '0.8', { message: 'the preset in the form' });
    assert.match(await page.locator('#gait-status').textContent(), /Apply to walk it/);

    await page.locator('#preset-name').fill('not a name');
    await page.locator('#preset-save').click();
    await until(async () => /preset name/.test(await text('#presets .error')), { message: 'the refusal' });
  });

  test('every control is labelled and the page fits a laptop and a 1920x1080 screen', async () => {
    await live();
    const unlabelled = await page.evaluate(() => [...document.querySelectorAll('input, select, button, canvas[tabindex]')]
      .filter((el) => !(el.labels?.length || el.getAttribute('aria-label') || el.textContent.trim()))
      .map((el) => el.outerHTML));
    assert.deepEqual(unlabelled, []);
    for (const [width, height] of [[1366, 768], [1920, 1080]]) {
      await page.setViewportSize({ width, height });
      // The renderer follows the new layout (a ResizeObserver) and draws at the new size.
      await page.waitForFunction(() => {
        const canvas = document.getElementById('scene');
        return canvas.width === Math.floor(canvas.parentElement.clientWidth * Math.min(devicePixelRatio, 2));
      }, null, { polling: 50 });
      await rendered(page, 2);
      const fit = await page.evaluate(() => {
        const canvas = document.getElementById('scene').getBoundingClientRect();
        const apply = document.getElementById('gait-apply').getBoundingClientRect();
        return { overflow: document.documentElement.scrollWidth > innerWidth, canvas: [canvas.width, canvas.height], applyVisible: apply.bottom <= innerHeight };
      });
      assert.equal(fit.overflow, false, `no horizontal scrolling at ${width}x${height}`);
      assert.ok(fit.canvas[0] > 700 && fit.canvas[1] > 350, `3D view ${fit.canvas} at ${width}x${height}`);
      assert.ok(fit.applyVisible, `Apply in view at ${width}x${height}`);
      await screenshot(page, `page-${width}x${height}`);
    }
    // The README's screenshot, renewed only when asked for: a test run leaves the source tree as it was.
    if (process.env.UPDATE_SCREENSHOT) copyFileSync(path.join(artifacts, 'page-1920x1080.png'), path.join(root, 'docs', 'screenshot.png'));
    await page.setViewportSize(SIZE);
  });

  test('the analysis tab draws the paper\'s Figures 4 to 7 from GET /api/figures', async () => {
    await page.setViewportSize(SIZE);
    await robotDrawn(page);
    await page.locator('#tab-analysis').click();
    const cards = page.locator('#paper-figures .paper-figure');
    await until(async () => (await cards.count()) === 4, { timeout: 60000, message: 'the four figures' });
    assert.equal(await page.locator('#paper-status').getAttribute('data-kind'), 'ok');
    const { body: doc } = await api(server, 'GET', '/api/figures');
    // Pen paths at 6 step periods (Figure 4) and 5 step lengths (Figure 6, on the plane and fore-aft);
    // three curves against the swept parameter in Figures 5 and 7.
    assert.deepEqual(doc.figures.map((f) => f.panels.map((p) => p.series.length)), [[6], [3], [5, 5], [3]]);
    for (const [i, figure] of doc.figures.entries()) {
      const card = cards.nth(i);
      assert.match(await card.locator('h3').textContent(), new RegExp(`^Pires & Lima, Figure ${figure.number}, by BopBop: `));
      const plots = card.locator('.figure-plot');
      assert.equal(await plots.count(), figure.panels.length, `figure ${figure.number}: one plot per panel`);
      for (const [j, panel] of figure.panels.entries()) {
        const plot = plots.nth(j);
        assert.deepEqual(await seriesLegend(plot, panel.x_label), panel.series.map((s) => s.label), `figure ${figure.number} legend`);
        const described = await plot.locator('canvas').getAttribute('aria-label');  // uPlot draws the axis labels
        for (const label of [panel.x_label, panel.y_label, panel.y2_label].filter(Boolean)) assert.ok(described.includes(label), `axis ${label}`);
        // The curves are drawn: pixels of saturated colour, which the axes and grid (grey) have none of.
        const coloured = await plot.locator('canvas').evaluate((canvas) => {
          const { data } = canvas.getContext('2d').getImageData(0, 0, canvas.width, canvas.height);
          let count = 0;
          for (let k = 0; k < data.length; k += 4) if (Math.max(data[k], data[k + 1], data[k + 2]) - Math.min(data[k], data[k + 1], data[k + 2]) > 80) count += 1;
          return count;
        });
        assert.ok(coloured > 500, `figure ${figure.number} panel ${j}: ${coloured} coloured pixels`);
      }
      assert.equal(await card.locator('.claims li').count(), doc.claims.filter((c) => c.figure === figure.number).length);
    }
    await screenshot(page.locator('#paper-figures'), 'paper-figures');
  });

  test('a sweep of one\'s own runs and plots', async () => {
    if (await text('#sweep-status')) await page.reload();  // no earlier sweep's status or plots to mistake for this one's
    await live();
    await walkReference();  // the sweep's other parameter, the step period, is the walked gait's
    await page.locator('#tab-analysis').click();
    await page.locator('#sweep-parameter').selectOption('step_length');
    await page.locator('#sweep-from').fill('0.18');
    await page.locator('#sweep-to').fill('0.22');
    await page.locator('#sweep-step').fill('0.02');
    await page.locator('#sweep-run').click();
    await until(async () => /^(Done|Cancelled)/.test(await page.locator('#sweep-status').textContent()), { timeout: 60000, message: 'the sweep' });
    assert.match(await page.locator('#sweep-status').textContent(), /^Done: 3 gaits solved/);
    assert.equal(await page.locator('#sweep-progress').evaluate((p) => [p.value, p.max].join('/')), '3/3');
    const pens = page.locator('#pen-paths');
    await until(async () => (await pens.locator('.u-legend').count()) === 1, { timeout: 30000, message: 'the pen paths' });
    assert.deepEqual(await seriesLegend(pens, 'forward x (m), from the support foot'), ['L = 0.180 m', 'L = 0.200 m', 'L = 0.220 m']);
    assert.deepEqual(await seriesLegend(page.locator('#plot-sweep'), 'step length (m)'),
      ['mean required power (W, left axis)', 'energy per metre (J/m, right axis)']);
    await screenshot(page.locator('.own-sweep'), 'analysis');
  });

  test('the page reconnects after a server restart and keeps its camera', async () => {
    await live({ camera: 'side' });
    // The restarted server walks from its own start: its frames show an earlier time than the old
    // server's last ones once the old walk is further along than the new one can be when the page
    // reconnects (its retries are at most 5 s apart).
    await until(async () => (await hudTime()) > 10, { timeout: 20000, message: 'ten seconds of walking' });
    const { port, dataDir } = server;
    const oldTime = await hudTime();
    await server.stop();
    const indicator = page.locator('#connection');
    await until(async () => (await indicator.getAttribute('data-state')) === 'reconnecting', { message: 'the page to notice' });
    await screenshot(page, 'disconnected');
    server = await startServer({ port, data: dataDir });
    await until(async () => (await indicator.getAttribute('data-state')) === 'open', { timeout: 20000, message: 'the reconnection' });
    await until(async () => (await hudTime()) < oldTime, { message: 'frames of the new server' });
    const t0 = await hudTime();
    await until(async () => (await hudTime()) > t0, { message: 'frames to flow again' });
    assert.equal(await page.locator('[data-camera="side"]').getAttribute('aria-pressed'), 'true');
  });
});
