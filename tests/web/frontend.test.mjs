// BopBop's front end in a real browser against the real server. One server, one browser and one
// page for the file, to spare a start-up per test; each test sets up what it needs (the walk
// running, the gait it expects walked, the form filled, the tab, the camera, the window size)
// rather than rely on the tests before it, so any one of them can run alone
// (node --test --test-name-pattern=...). Waits are on conditions, never on fixed delays.
import assert from 'node:assert/strict';
import { spawn } from 'node:child_process';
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

  // The Simulation card's folded "imperfect world" part (model error, sensor noise), opened.
  const openImperfect = async () => {
    if (!(await page.locator('#imperfect').evaluate((d) => d.open))) await page.locator('#imperfect > summary').click();
  };
  // What most tests start from: the Live tab at the usual size with the robot drawn, the walk
  // running at real time and not tipped, and the page showing it; `camera` chosen if given.
  const live = async ({ camera } = {}) => {
    await page.setViewportSize(SIZE);
    await robotDrawn(page);
    if ((await page.locator('#tab-live').getAttribute('aria-selected')) !== 'true') await page.locator('#tab-live').click();
    const { body: sim } = await api(server, 'GET', '/api/sim');
    if (sim.walk !== 'walking') await api(server, 'POST', '/api/sim/reset');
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
    await until(async () => /^(Solved|Walking the new gait)/.test(await page.locator('#gait-status').textContent()), { timeout: 20000, message: 'the solve' });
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
    // The server's message, with the field named as the form labels it.
    const message = refused.body.error.message.replace('step_period', 'step period');
    assert.match(message, /^step period must be between/);
    await until(async () => (await slot.textContent()) === message, { message: 'the error text' });
    assert.equal(await page.locator('#period-number').getAttribute('aria-invalid'), 'true');

    // A ZMP point off the sole names its row.
    await page.locator('#gait-revert').click();
    await page.locator('#zmp-rows tr:nth-child(2) input[data-key="x"]').fill('0.5');
    await page.locator('#gait-apply').click();
    const zmpSlot = page.locator('[data-field="zmp_schedule"] .error');
    // In the page's terms: the row as the editor numbers it, not the server's zmp_schedule[1].x.
    await until(async () => /^ZMP row 2 x /.test(await zmpSlot.textContent()), { message: 'the ZMP error' });
    assert.doesNotMatch(await zmpSlot.textContent(), /zmp_schedule/);
    // Editing the value marked takes the mark and its message away.
    await page.getByLabel('ZMP row 2 x').fill('0.01');
    assert.equal(await zmpSlot.textContent(), '');
    assert.equal(await page.getByLabel('ZMP row 2 x').getAttribute('aria-invalid'), null);

    // An empty number field is "not a number", not the server's "got null".
    await page.locator('#gait-revert').click();
    await page.locator('#period-number').fill('');
    await page.locator('#gait-apply').click();
    await until(async () => (await slot.textContent()) === 'step period: not a number', { message: 'the empty field\'s error' });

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

  // A push of 300 N sideways for 0.2 s: BopBop falls over the sole's edge.
  const pushHard = async () => {
    await page.locator('#push-x').fill('0');
    await page.locator('#push-y').fill('300');
    await page.locator('#push-duration').fill('0.2');
    await page.locator('#push').click();
  };
  const pushGently = async () => {
    await page.locator('#push-y').fill('10');
    await page.locator('#push-duration').fill('0.1');
  };
  const banner = () => page.locator('#tipping');
  // The fall in words: which way, and what gave (the ZMP beyond the sole's edge by so many mm, a
  // foot lifting off, ...); no vectors.
  const FALL_WORDS = /^BopBop (is falling|has fallen)\. BopBop fell (forwards|backwards|to its left|to its right): [^[\]{}]+ at t = \d+\.\d\d s\.$/;
  const plotted = () => page.evaluate(() => globalThis.bopbop.plots());

  test('a hard push tips the robot: falling then lying, said in words, the plots stop, and its Reset walks again', async () => {
    await live({ camera: 'side' });
    // Every text the notice shows, however briefly: falling comes before lying.
    await page.evaluate(() => {
      const notice = document.querySelector('#tipping .fall-text');
      globalThis.fallTexts = [];
      new globalThis.MutationObserver(() => globalThis.fallTexts.push(notice.textContent)).observe(notice, { childList: true, characterData: true, subtree: true });
    });
    const upright = await canvasShot('upright');
    await pushHard();
    await until(() => banner().isVisible(), { timeout: 10000, message: 'the fall notice' });
    await until(async () => /^BopBop has fallen\./.test(await page.locator('#tipping .fall-text').textContent()),
      { timeout: 10000, message: 'BopBop lying' });
    const texts = await page.evaluate(() => globalThis.fallTexts);
    assert.ok(texts.some((t) => t.startsWith('BopBop is falling.')), `falling shown before lying: ${JSON.stringify(texts)}`);
    assert.match(await page.locator('#tipping .fall-text').textContent(), FALL_WORDS);
    assert.equal(await page.locator('#fall-reset').isVisible(), true);
    // The frames draw the toppled pose: lying is not the upright robot.
    const lying = await canvasShot('fallen');
    assert.ok((await pixels.differ(upright, lying)).differing > 500, 'the robot is drawn lying');
    // The plots stopped at the fall while the frames go on: no flat line, no time running on.
    const stopped = await plotted();
    const frames = await page.evaluate(() => globalThis.bopbop.metrics().apply.count);
    await page.waitForFunction((n) => globalThis.bopbop.metrics().apply.count > n + 30, frames, { polling: 50 });
    assert.equal((await plotted()).last, stopped.last, 'nothing plotted after the fall');
    const { body: sim } = await api(server, 'GET', '/api/sim');
    assert.equal(sim.walk, 'fallen');
    assert.ok(stopped.last <= sim.fall.time + 0.05, `plotted up to ${stopped.last} s, fell at ${sim.fall.time} s`);
    await screenshot(page, 'tipping');

    await page.locator('#fall-reset').click();
    await until(async () => !(await banner().isVisible()), { message: 'the walk to restart' });
    assert.ok(await hudTime() < 5, 'reset goes back to the start of the gait');
    // The plots start again from the reset, their time axis never below 0.
    await until(async () => (await plotted()).last !== null && (await plotted()).last < 5, { message: 'the plots to start again' });
    assert.ok((await plotted()).x[0] >= 0, `time axis from ${(await plotted()).x[0]} s`);
    await pushGently();
  });

  test('a gait applied while fallen says it starts from a reset, and does', async () => {
    await live();
    await walkReference();
    await pushHard();
    await until(async () => (await api(server, 'GET', '/api/sim')).body.walk === 'fallen', { timeout: 10000, message: 'the fall' });
    await until(() => page.locator('#gait-fallen').isVisible(), { message: 'the form to say Apply starts from a reset' });
    await page.locator('#period-number').fill('0.8');
    await page.locator('#gait-apply').click();
    await until(async () => /walking it now, from the start: BopBop had fallen/.test(await text('#gait-status')),
      { timeout: 20000, message: 'the restart said' });
    await until(async () => !(await banner().isVisible()), { message: 'the walk to start again' });
    assert.ok(await hudTime() < 3, 'walked from the start');
    assert.equal(await page.locator('#gait-fallen').isVisible(), false);
    assert.equal((await api(server, 'GET', '/api/gait')).body.gait.step_period, 0.8);
    await until(async () => (await page.locator('#summary-list').textContent()).includes('0.800 s'), { message: 'the summary' });
    await pushGently();
  });

  test('a change that cannot be walked is offered as a choice: reset and start the new gait', async () => {
    await live();
    await walkReference();
    // One ZMP point far forward and inwards, changed to while walking: walked ahead, BopBop falls.
    await page.getByRole('button', { name: 'Remove ZMP row 1' }).click();
    await page.getByRole('button', { name: 'Remove ZMP row 1' }).click();
    await page.getByLabel('ZMP row 1 x').fill('0.05');
    await page.getByLabel('ZMP row 1 y').fill('0.02');
    await page.locator('#gait-apply').click();
    const choice = page.locator('#gait-choice');
    await until(() => choice.isVisible(), { timeout: 20000, message: 'the choice' });
    assert.match(await choice.locator('p').textContent(), /^Not applied: this change cannot be walked from the walk as it is: .*BopBop keeps walking its gait\.$/);
    assert.doesNotMatch(await choice.locator('p').textContent(), /PUT|from=reset/);
    assert.equal(await page.locator('#gait-form .error[data-field=""]').textContent(), '', 'a choice, not an error');
    assert.equal(await text('#connection'), 'live', 'the stream\'s refusal is not a connection failure');
    assert.deepEqual((await api(server, 'GET', '/api/gait')).body.gait, reference, 'the walk goes on untouched');
    await screenshot(page, 'transition-refused');

    await page.getByRole('button', { name: 'Reset and start the new gait' }).click();
    await until(async () => /walking it now, from the start: as asked/.test(await text('#gait-status')), { timeout: 20000, message: 'the restart' });
    assert.equal(await choice.isVisible(), false);
    const { body } = await api(server, 'GET', '/api/gait');
    assert.deepEqual(body.gait.zmp_schedule, [{ until: 1, x: 0.05, y: 0.02 }]);
    assert.ok(await hudTime() < 3, 'walked from the start');
  });

  test('an accepted change is watched to its arrival, and the status lines then say so', async () => {
    await live();
    await walkReference();
    await page.locator('#length-number').fill('0.22');
    await page.locator('#gait-apply').click();
    // Solved and waiting, unless the stream told the arrival first (a step boundary right after the solve).
    await until(async () => /^(Solved \(\d+ ms\): applies (at the next step boundary|over the next \d+ steps)|Walking the new gait)/.test(await text('#gait-status')),
      { timeout: 20000, message: 'the solve' });
    // The summary, where the new gait will show, is in view next to Apply.
    const inView = await page.locator('#summary').evaluate((card) => {
      const box = card.getBoundingClientRect(), panel = card.parentElement.getBoundingClientRect();
      return box.top >= panel.top && box.top < panel.bottom;
    });
    assert.ok(inView, 'the summary in view after Apply');
    await until(async () => /^Walking the new gait since step \d+\.$/.test(await text('#gait-status')),
      { timeout: 20000, message: 'the arrival' }).catch(async (e) => { throw new Error(`${e.message}: ${await text('#gait-status')} / ${await text('#summary-pending')}`); });
    // The pending line is GET /api/gait's, read again on the arrival: a moment after the status.
    await until(async () => (await text('#summary-pending')) === '', { timeout: 5000, message: 'no "on its way" once it has arrived' });
    assert.match(await page.locator('#summary-list').textContent(), /0\.220 m/);
    assert.equal(await page.locator('#gait-differs').isVisible(), false);
    // The form tells when it holds another gait than the one walked.
    await page.locator('#length-number').fill('0.2');
    assert.equal(await page.locator('#gait-differs').isVisible(), true);
    await page.locator('#gait-revert').click();
    assert.equal(await page.locator('#gait-differs').isVisible(), false);
    // Another page's change arrives: this page's "Walking the new gait" is no longer true.
    assert.equal((await api(server, 'PUT', '/api/gait', reference)).status, 200);
    await until(async () => (await text('#gait-status')) === '', { timeout: 20000, message: 'the old status cleared' });
    assert.match(await page.locator('#summary-list').textContent(), /0\.204 m/);
  });

  test('a reset drops a change on its way, and the status lines say so rather than wait for it', async () => {
    await live();
    await walkReference();
    // Paused, the change stays on its way: walking, its first steps could be taken (the status
    // then says "On its way") before a loaded machine's poll has read "applies over".
    await page.locator('#sim-pause').click();
    await until(async () => (await text('#sim-pause')) === 'Resume', { message: 'the Resume label' });
    await page.locator('#period-number').fill('0.5');
    await page.locator('#length-number').fill('0.3');
    await page.locator('#gait-apply').click();
    await until(async () => /^Solved \(\d+ ms\): applies over the next \d+ steps/.test(await text('#gait-status')), { timeout: 20000, message: 'a change over several steps' })
      .catch(async (e) => { throw new Error(`${e.message}: ${await text('#gait-status')}`); });
    await page.locator('#sim-reset').click();
    await until(async () => (await text('#gait-status')) === 'The reset dropped the change on its way: Apply to walk it.', { message: 'the dropped change said' });
    assert.equal(await text('#summary-pending'), '');
    assert.equal((await api(server, 'GET', '/api/gait')).body.pending, null);
    assert.equal(await page.locator('#period-number').inputValue(), '0.5', 'the form keeps the change to apply again');
    assert.equal(await page.locator('#gait-differs').isVisible(), true);
  });

  test('in sequence: change the gait, watch it arrive, push until it falls, read why, apply a gait while fallen, walk from the start', async () => {
    await live({ camera: 'follow' });
    await walkReference();
    // Change the gait and watch it arrive.
    await page.locator('#length-number').fill('0.22');
    await page.locator('#gait-apply').click();
    await until(async () => /^Walking the new gait since step \d+\.$/.test(await text('#gait-status')), { timeout: 20000, message: 'the arrival' });
    assert.equal(await text('#summary-pending'), '');
    assert.match(await page.locator('#summary-list').textContent(), /0\.220 m/);
    // Push harder and harder until it falls.
    await page.locator('#push-x').fill('0');
    await page.locator('#push-duration').fill('0.1');
    let pushes = 0;
    for (const force of [10, 30, 90, 300, 600]) {
      await page.locator('#push-y').fill(String(force));
      await page.locator('#push').click();
      pushes += 1;
      // A push BopBop survives is over within 3 s: the walk goes on, and a harder one follows.
      const fell = await until(() => banner().isVisible(), { timeout: 3000, message: `a fall after ${force} N` }).then(() => true, () => false);
      if (fell) break;
    }
    assert.ok(pushes > 1, 'the gentler pushes did not tip it');
    await until(async () => /^BopBop has fallen\./.test(await page.locator('#tipping .fall-text').textContent()), { timeout: 10000, message: 'lying' });
    assert.match(await page.locator('#tipping .fall-text').textContent(), FALL_WORDS);
    assert.equal(await page.locator('#fall-reset').isVisible(), true);
    // Apply a gait while fallen: the form says it starts from a reset, and it does.
    assert.equal(await page.locator('#gait-fallen').isVisible(), true);
    await page.locator('#period-number').fill('0.8');
    await page.locator('#gait-apply').click();
    await until(async () => /walking it now, from the start: BopBop had fallen/.test(await text('#gait-status')), { timeout: 20000, message: 'the restart' });
    await until(async () => !(await banner().isVisible()), { message: 'walking again' });
    assert.ok(await hudTime() < 3, 'from the start');
    await until(async () => (await page.locator('#summary-list').textContent()).includes('0.800 s'), { message: 'the summary of the new gait' });
    const { body } = await api(server, 'GET', '/api/gait');
    assert.equal(body.gait.step_period, 0.8);
    assert.equal(body.gait.step_length, 0.22);
    const t0 = await hudTime();
    await until(async () => (await hudTime()) > t0 + 1, { message: 'a second of walking the new gait' });
    assert.equal((await api(server, 'GET', '/api/sim')).body.walk, 'walking');
    await pushGently();
  });

  // The in-page confirmation: its question, then the button pressed.
  const answer = async (question, button) => {
    const dialog = page.locator('#confirm-dialog');
    await until(() => dialog.isVisible(), { message: 'the confirmation' });
    assert.match(await dialog.locator('#confirm-question').textContent(), question);
    await dialog.getByRole('button', { name: button }).click();
    await until(async () => !(await dialog.isVisible()), { message: 'the confirmation closed' });
  };
  const presetNames = () => page.locator('#preset-select option').allTextContents();

  test('a preset is saved and listed, overwriting and deleting ask first, and another page\'s save appears', async () => {
    await live();
    await walkReference();
    const name = `web_test_${Date.now()}`;  // not listed before, whatever ran on this page earlier
    await page.locator('#period-number').fill('0.8');
    await page.locator('#preset-name').fill(name);
    await page.locator('#preset-save').click();
    await until(async () => (await presetNames()).includes(name), { message: 'the preset listed' });
    assert.equal(await text('#preset-status'), `Saved as preset ${name}.`);
    assert.equal((await api(server, 'GET', `/api/presets/${name}`)).body.gait.step_period, 0.8);
    await page.locator('#period-number').fill('0.9');
    await page.locator('#preset-select').selectOption(name);
    await page.locator('#preset-load').click();
    await until(async () => (await page.locator('#period-number').inputValue()) === '0.8', { message: 'the preset in the form' });
    assert.match(await page.locator('#gait-status').textContent(), /Apply to walk it/);

    // Overwriting asks: cancelled, the preset stays; confirmed, it is replaced.
    await page.locator('#period-number').fill('0.85');
    await page.locator('#preset-save').click();
    await answer(new RegExp(`^Overwrite the preset ${name}`), 'Cancel');
    assert.equal((await api(server, 'GET', `/api/presets/${name}`)).body.gait.step_period, 0.8);
    await page.locator('#preset-save').click();
    await answer(new RegExp(`^Overwrite the preset ${name}`), 'Overwrite');
    await until(async () => (await api(server, 'GET', `/api/presets/${name}`)).body.gait.step_period === 0.85, { message: 'the overwrite' });

    // Another page's save and delete reach this page's list through the stream.
    const other = `${name}_other`;
    assert.equal((await api(server, 'PUT', `/api/presets/${other}`, { step_period: 0.7 })).status, 201);
    await until(async () => (await presetNames()).includes(other), { message: 'another page\'s preset listed' });
    assert.equal((await api(server, 'DELETE', `/api/presets/${other}`)).status, 204);
    await until(async () => !(await presetNames()).includes(other), { message: 'another page\'s delete' });

    // Deleting asks: cancelled, it stays; confirmed, it goes.
    await page.locator('#preset-select').selectOption(name);
    await page.locator('#preset-delete').click();
    await answer(new RegExp(`^Delete the preset ${name}\\?`), 'Cancel');
    assert.equal((await api(server, 'GET', `/api/presets/${name}`)).status, 200);
    await page.locator('#preset-delete').click();
    await answer(new RegExp(`^Delete the preset ${name}\\?`), 'Delete');
    await until(async () => !(await presetNames()).includes(name), { message: 'the preset deleted' });
    assert.equal((await api(server, 'GET', `/api/presets/${name}`)).status, 404);
    assert.equal(await text('#preset-status'), `Preset ${name} deleted.`);
  });

  test('a refused preset name says why, in the name as typed, and leaves no stale line', async () => {
    await live();
    errors.length = 0;
    const line = page.locator('#presets .error[data-field=""]');
    await page.locator('#preset-name').fill('fine_name');
    await page.locator('#preset-save').click();
    await until(async () => (await text('#preset-status')) === 'Saved as preset fine_name.', { message: 'a save' });
    for (const [typed, why] of [['', /^Type a name/], ['not a name', /preset name must be .*got 'not a name'/],
      ['gång', /preset name must be .*got 'gång'/], ['../x', /preset name must be .*got '\.\.\/x'/]]) {
      await page.locator('#preset-name').fill(typed);
      await page.locator('#preset-save').click();
      await until(async () => why.test(await line.textContent()), { message: `the refusal of '${typed}'` });
      assert.equal(await text('#preset-status'), '', `no "Saved as" left after '${typed}'`);
    }
    assert.deepEqual(errors.filter((e) => e.startsWith('uncaught')), [], 'no uncaught errors');
    await page.locator('#preset-select').selectOption('fine_name');
    await page.locator('#preset-delete').click();
    await answer(/^Delete the preset fine_name/, 'Delete');
    await until(async () => !(await presetNames()).includes('fine_name'), { message: 'the clean-up' });
  });

  test('Add row splits the last segment so that the schedule applies, up to the server\'s maximum', async () => {
    await live();
    await walkReference();
    const rows = page.locator('#zmp-rows tr');
    await page.locator('#zmp-add').click();
    assert.equal(await rows.count(), reference.zmp_schedule.length + 1);
    const untils = await page.locator('#zmp-rows input[data-key="until"]').evaluateAll((inputs) => inputs.map((i) => Number(i.value)));
    assert.equal(untils.at(-1), 1, 'the schedule still ends at 1');
    assert.ok(untils.every((u, i) => i === 0 || u > untils[i - 1]), `rising: ${untils}`);
    await page.locator('#gait-apply').click();
    await until(async () => /^(Solved|Walking the new gait)/.test(await text('#gait-status')), { timeout: 20000, message: 'the schedule with the new row applied' });
    const { maxItems } = (await api(server, 'GET', '/api/openapi.json')).body.components.schemas.GaitParameters.properties.zmp_schedule;
    while (!(await page.locator('#zmp-add').isDisabled())) await page.locator('#zmp-add').click();
    assert.equal(await rows.count(), maxItems, 'Add row stops at the server\'s maximum');
    await page.locator('#gait-revert').click();
    assert.equal(await page.locator('#zmp-add').isDisabled(), false);
  });

  test('the camera keys do nothing on the Analysis tab, and Space pauses after a button was clicked', async () => {
    await live({ camera: 'follow' });
    await page.locator('#tab-analysis').click();
    await page.keyboard.press('3');
    await page.keyboard.press('c');
    await page.locator('#tab-live').click();
    assert.equal(await page.locator('[data-camera="follow"]').getAttribute('aria-pressed'), 'true');
    await page.locator('[data-camera="side"]').click();  // the clicked button has the focus
    await page.keyboard.press(' ');
    await until(async () => (await api(server, 'GET', '/api/sim')).body.paused === true, { message: 'Space to pause' });
    assert.equal(await page.locator('[data-camera="side"]').getAttribute('aria-pressed'), 'true');
    await until(async () => (await text('#sim-pause')) === 'Resume', { message: 'the page to show the pause' });
    await page.keyboard.press(' ');
    await until(async () => (await api(server, 'GET', '/api/sim')).body.paused === false, { message: 'Space to resume' });
  });

  const camera = () => page.evaluate(() => globalThis.bopbop.camera());
  const direction = ({ position, target }) => {
    const d = position.map((v, i) => v - target[i]);
    const n = Math.hypot(...d);
    return d.map((v) => v / n);
  };

  test('Orbit circles the robot and stays above the ground, Reset view restores, and Side is exactly side after a drag', async () => {
    await live({ camera: 'orbit' });
    const box = await page.locator('#scene').boundingBox();
    const drag = async (dx, dy) => {
      await page.mouse.move(box.x + box.width / 2, box.y + box.height / 2);
      await page.mouse.down();
      await page.mouse.move(box.x + box.width / 2 + dx, box.y + box.height / 2 + dy, { steps: 8 });
      await page.mouse.up();
    };
    // Dragged down as far as it goes: the camera looks up at the robot from above the ground.
    await drag(0, -box.height);
    await rendered(page, 10);
    const low = await camera();
    assert.ok(low.position[2] >= low.target[2] - 1e-6 && low.position[2] > 0, `camera at z ${low.position[2]}`);
    // The target follows the robot: after two seconds of walking it is still at the pelvis.
    const t0 = await hudTime();
    await until(async () => (await hudTime()) > t0 + 2, { message: 'two seconds of walking' });
    await rendered(page, 30);
    const pelvis = (await api(server, 'GET', '/api/sim')).body;  // the walk's progress, as a check that it moved
    assert.ok(pelvis.time > t0);
    const followed = await camera();
    const metricsTarget = followed.target;
    const walkedFrom = low.target;
    assert.ok(Math.hypot(metricsTarget[0] - walkedFrom[0], metricsTarget[1] - walkedFrom[1]) > 0.2, 'the target moved with the robot');

    // Reset view: Orbit's own framing again, about the robot.
    await page.locator('#camera-reset').click();
    await rendered(page, 5);
    const reset = await camera();
    const expected = [0.6, -1.8, 0.48];
    direction(reset).forEach((v, i) => assert.ok(Math.abs(v - expected[i] / Math.hypot(...expected)) < 0.02, `reset direction ${direction(reset)}`));

    // A drag, then Side at once: the drag's momentum does not turn the side view.
    await drag(box.width / 3, 0);
    await page.keyboard.press('3');
    await rendered(page, 10);
    const side = direction(await camera());
    const sideOffset = [0, -1.9, 0.12], n = Math.hypot(...sideOffset);
    side.forEach((v, i) => assert.ok(Math.abs(v - sideOffset[i] / n) < 1e-6, `side direction ${side}`));
    await page.locator('[data-camera="follow"]').click();
  });

  test('the live plots have units on their axes, read values under the cursor, and plot the signal chosen per joint', async () => {
    await page.setViewportSize({ width: 1440, height: 900 });
    await live();
    for (const [id, label] of [['#plot-total', 'power (W) against simulated time (s)'], ['#plot-joints', 'power P·q̇ (W) against simulated time (s)']]) {
      assert.equal(await page.locator(`${id} canvas`).getAttribute('aria-label'), label);
    }
    const joints = await page.locator('#plot-joints canvas').boundingBox();
    assert.ok(joints.height >= 180, `per-joint plot ${joints.height} px high at 1440x900`);
    // Hovering shows the values at the cursor in the legend.
    await page.mouse.move(joints.x + joints.width * 0.6, joints.y + joints.height / 2);
    await until(async () => (await page.locator('#plot-joints .u-legend .u-value').allTextContents()).every((v) => /^-?\d+\.\d\d$/.test(v)),
      { message: 'values under the cursor' });
    await page.locator('#joint-signal').selectOption('angle');
    assert.equal(await page.locator('#plot-joints canvas').getAttribute('aria-label'), 'joint angle (deg) against simulated time (s)');
    assert.equal((await plotted()).signal, 'angle');
    await page.mouse.move(joints.x + joints.width * 0.6, joints.y + joints.height / 2 + 1);
    await until(async () => {
      const values = (await page.locator('#plot-joints .u-legend .u-value').allTextContents()).slice(1).map(Number);
      return values.length === 8 && values.every(Number.isFinite) && values.some((v) => Math.abs(v) > 5);  // degrees, not radians
    }, { message: 'joint angles in degrees under the cursor' });
    await page.locator('#joint-signal').selectOption('power');
    await page.mouse.move(0, 0);
    await page.setViewportSize(SIZE);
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

  test('at 1024x700 the Simulation card is in view, and at a phone\'s 390x844 the header is one row and the plots usable', async () => {
    await page.setViewportSize({ width: 1024, height: 700 });
    await live();
    const inView = (selector) => page.locator(selector).evaluate((el) => {
      const box = el.getBoundingClientRect();
      return box.top >= 0 && box.bottom <= innerHeight && box.left >= 0 && box.right <= innerWidth;
    });
    // Wherever the panel is scrolled to.
    for (const scroll of [0, 1e6]) {
      await page.locator('.panel').evaluate((panel, top) => panel.scrollTo(0, top), scroll);
      for (const selector of ['#sim-pause', '#sim-reset', '#speed-number']) assert.ok(await inView(selector), `${selector} in view at 1024x700, panel scrolled to ${scroll}`);
    }

    await page.setViewportSize({ width: 390, height: 844 });
    await page.waitForFunction(() => document.getElementById('plot-total').clientWidth < 400, null, { polling: 50 });
    await rendered(page, 2);
    const phone = await page.evaluate(() => {
      const bar = document.querySelector('.bar').getBoundingClientRect();
      // One row: every item of the header spans one same height.
      const items = [...document.querySelectorAll('.bar > *')].map((el) => el.getBoundingClientRect());
      const oneRow = Math.max(...items.map((b) => b.top)) < Math.min(...items.map((b) => b.bottom));
      const plots = ['plot-total', 'plot-joints'].map((id) => document.querySelector(`#${id} canvas`).getBoundingClientRect());
      return { barHeight: bar.height, oneRow, overflow: document.documentElement.scrollWidth > innerWidth,
        plots: plots.map((p) => [p.width, p.height]) };
    });
    assert.ok(phone.oneRow, 'the header\'s items on one row');
    assert.ok(phone.barHeight < 50, `header ${phone.barHeight} px high`);
    assert.equal(phone.overflow, false, 'no horizontal scrolling on a phone');
    for (const [width, height] of phone.plots) assert.ok(width > 330 && height > 120, `plot ${width}x${height} on a phone`);
    assert.ok(await page.locator('#connection').isVisible(), 'the connection indicator fits');
    await screenshot(page, 'page-390x844');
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
    // A change tried meanwhile says that the server cannot be reached, until it can again.
    const simLine = page.locator('#sim .error[data-field=""]');
    await page.locator('#sim-reset').click();
    await until(async () => (await simLine.textContent()) === 'the server cannot be reached', { message: 'the unreachable server said' });
    server = await startServer({ port, data: dataDir });
    await until(async () => (await indicator.getAttribute('data-state')) === 'open', { timeout: 20000, message: 'the reconnection' });
    await until(async () => (await simLine.textContent()) === '', { message: 'the line cleared once reconnected' });
    await until(async () => (await hudTime()) < oldTime, { message: 'frames of the new server' });
    const t0 = await hudTime();
    await until(async () => (await hudTime()) > t0, { message: 'frames to flow again' });
    assert.equal(await page.locator('[data-camera="side"]').getAttribute('aria-pressed'), 'true');
  });
  test('the HUD shows an external controller in charge while examples/controller.py drives, then the built-in control', async () => {
    await live();
    assert.equal(await text('#hud-control'), 'built-in');
    const url = server.url.replace(/^http/, 'ws') + 'controller';
    const controller = spawn('/usr/bin/python3', [path.join(root, 'examples', 'controller.py'), '--url', url,
      '--timing', 'real-time', '--seconds', '3'], { stdio: ['ignore', 'pipe', 'pipe'] });
    const exited = new Promise((resolve) => controller.on('exit', resolve));
    await until(async () => (await text('#hud-control')).startsWith('external, '),
      { message: 'the HUD to show the external controller' });
    assert.equal(await exited, 0);
    await until(async () => (await text('#hud-control')) === 'built-in', { message: 'the built-in control back' });
    assert.equal((await api(server, 'GET', '/api/sim')).body.controller.released, 'the controller disconnected');
  });
  test('a body set in the Body card is walked and drawn on every page, a bad one is refused by its field, and Reference goes back', async () => {
    await live();
    const pelvisHeight = async () => (await page.evaluate(() => globalThis.bopbop.drawnPose())).pelvis.position[2];
    const before = await pelvisHeight();
    const other = await openPage(browser.context, server.url);  // a second page, told by the stream
    await robotDrawn(other.page);
    await page.locator('#body-height').fill('1.6');
    await page.locator('#body-mass').fill('60');
    await page.locator('#body-apply').click();
    for (const p of [page, other.page]) {
      await until(async () => (await p.locator('#body-now').textContent()).startsWith('1.6 m, 60 kg'),
        { timeout: 20000, message: 'the new body shown after the page loaded again' });
      await robotDrawn(p);
    }
    assert.equal((await api(server, 'GET', '/api/body')).body.mass, 60);
    // The robot drawn is the taller one: the pelvis stands about 1.6 times as high.
    const ratio = (await pelvisHeight()) / before;
    assert.ok(ratio > 1.45 && ratio < 1.75, `pelvis height ratio ${ratio}`);
    const t0 = await hudTime();
    await until(async () => (await hudTime()) > t0 + 1, { message: 'a second walked on the new body' });
    await other.page.close();

    await page.locator('#body-height').fill('9');
    await page.locator('#body-apply').click();
    await until(async () => (await page.locator('#body-height').getAttribute('aria-invalid')) === 'true',
      { message: 'the height marked invalid' });
    assert.match(await text('#body .error[data-field=""]'), /0\.3/);
    assert.equal((await api(server, 'GET', '/api/body')).body.mass, 60);  // the refused one changed nothing

    await page.locator('#body-reference').click();
    await until(async () => (await page.locator('#body-now').textContent()).startsWith('1 m, 30 kg'),
      { timeout: 20000, message: 'the reference body back' });
    await robotDrawn(page);
  });
  test('sensor noise set from the Simulation card is read by the feedback and shown, a bad one is refused by its field, and Clear ends it', async () => {
    await live();
    await openImperfect();
    const now = () => text('#noise-now');
    await page.locator('#noise-angle').fill('0.5');
    await page.locator('#noise-rate').fill('5');
    await page.locator('#noise-cop').fill('2');
    await page.locator('#noise-seed').fill('7');
    await page.locator('#noise-set').click();
    await until(async () => (await now()) === 'encoders 0.5 mrad, 5 mrad/s; pressure 2 mm; seed 7', { message: 'the noise shown' });
    const { body: sim } = await api(server, 'GET', '/api/sim');
    assert.deepEqual([sim.noise.encoder_angle, sim.noise.encoder_rate, sim.noise.cop, sim.noise.seed], [0.0005, 0.005, 0.002, 7]);
    const t0 = await hudTime();
    await until(async () => (await hudTime()) > t0 + 1, { message: 'a second walked on noisy sensors' });
    assert.ok(await page.locator('#tipping').isHidden());

    await page.locator('#noise-cop').fill('80');
    await page.locator('#noise-set').click();
    await until(async () => (await page.locator('#noise-cop').getAttribute('aria-invalid')) === 'true',
      { message: 'the pressure noise marked invalid' });
    assert.match(await text('#sensor-noise .error'), /0 and 0\.05/);
    assert.equal((await api(server, 'GET', '/api/sim')).body.noise.seed, 7);  // the refused one changed nothing

    await page.locator('#noise-clear').click();
    await until(async () => (await now()) === 'none', { message: 'the noise cleared' });
    assert.equal((await api(server, 'GET', '/api/sim')).body.noise, null);
  });
  test('a model error set from the Simulation card is walked and shown, a bad one is refused by its field, and Clear ends it', async () => {
    await live();
    await openImperfect();
    const now = () => text('#mismatch-now');
    await page.locator('#mismatch-link').selectOption('trunk');
    await page.locator('#mismatch-mass').fill('1.15');
    await page.locator('#mismatch-shift').fill('20');
    await page.locator('#mismatch-set').click();
    await until(async () => (await now()) === 'trunk: mass ×1.15, mass centre +20 mm', { message: 'the model error shown' });
    const { body: sim } = await api(server, 'GET', '/api/sim');
    assert.deepEqual(sim.mismatch, [{ link: 'trunk', mass_scale: 1.15, inertia_scale: 1.15, com_shift: [0.02, 0, 0] }]);
    const t0 = await hudTime();
    await until(async () => (await hudTime()) > t0 + 1, { message: 'a second walked on the heavier trunk' });
    assert.ok(await page.locator('#tipping').isHidden());

    await page.locator('#mismatch-mass').fill('3');
    await page.locator('#mismatch-set').click();
    await until(async () => (await page.locator('#mismatch-mass').getAttribute('aria-invalid')) === 'true',
      { message: 'the mass marked invalid' });
    assert.match(await text('#model-error .error'), /0\.5 and 2/);
    assert.equal((await api(server, 'GET', '/api/sim')).body.mismatch.length, 1);  // the refused one changed nothing

    await page.locator('#mismatch-clear').click();
    await until(async () => (await now()) === 'none', { message: 'the model error cleared' });
    assert.deepEqual((await api(server, 'GET', '/api/sim')).body.mismatch, []);
  });
});
