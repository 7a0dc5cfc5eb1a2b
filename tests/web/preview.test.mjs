// The preview while dragging (docs/web.md "Preview while dragging") in a real browser against
// the real server: a drag of the gait form shows the candidate's ghost and summary, which the
// test checks against its own POST /api/solve of the same gait; the live walk (GET /api/gait)
// does not change until Apply. One server, one browser and one page for the file; each test
// starts from the server's starting gait walked and the form holding it, so any one can run
// alone (node --test --test-name-pattern=...).
import assert from 'node:assert/strict';
import { after, before, describe, test } from 'node:test';
import { isDeepStrictEqual } from 'node:util';
import { api, launchBrowser, openPage, pixelTools, rendered, robotDrawn, screenshot, startServer, until } from './harness.mjs';

const DEG = 180 / Math.PI;
// The rows of the preview's table: its label, the summary field, the unit, the factor from SI
// and the decimals shown (as a person reads them in docs/web.md).
const ROWS = [
  ['mean power', 'mean_power', ' W', 1, 2], ['peak power', 'peak_power', ' W', 1, 2],
  ['energy per metre', 'energy_per_metre', ' J/m', 1, 2], ['trunk incl. mean', 'trunk_inclination_mean', '°', DEG, 1],
  ['trunk pitch mean', 'trunk_pitch_mean', '°', DEG, 1], ['trunk pitch max', 'trunk_pitch_max', '°', DEG, 1],
  ['trunk roll max', 'trunk_roll_max', '°', DEG, 1],
];
const shown = (value, unit, decimals) => `${value.toFixed(decimals)}${unit}`;
const signed = (value, unit, decimals) => {
  const rounded = Number(value.toFixed(decimals));
  return `${rounded > 0 ? '+' : ''}${(rounded === 0 ? 0 : rounded).toFixed(decimals)}${unit}`;
};
const same = (a, b) => isDeepStrictEqual(a, b);  // gaits, whatever the order of their keys

describe('the preview while dragging', () => {
  let server, browser, page, errors, pixels;
  let reference;  // the gait the server starts with

  before(async () => {
    server = await startServer();
    reference = (await api(server, 'GET', '/api/gait')).body.gait;
    browser = await launchBrowser({ width: 1600, height: 900 });
    pixels = await pixelTools(browser.context);
    ({ page, errors } = await openPage(browser.context, server.url));
    await robotDrawn(page);
  });

  after(async () => {
    await browser?.close();
    await server?.stop();
    server?.removeData();
  });

  const preview = () => page.evaluate(() => globalThis.bopbop.preview());
  const liveGait = async () => (await api(server, 'GET', '/api/gait')).body;
  const formValues = () => page.evaluate(() => {
    const number = (id) => Number(document.getElementById(id).value);
    const schedule = [...document.querySelectorAll('#zmp-rows tr')].map((row) => Object.fromEntries(
      [...row.querySelectorAll('input')].map((input) => [input.dataset.key, Number(input.value)])));
    return { step_period: number('period-number'), step_length: number('length-number'), zmp_schedule: schedule };
  });
  // The table's rows as shown: {label: {candidate, live, difference}}.
  const table = () => page.evaluate(() => Object.fromEntries([...document.querySelectorAll('#preview tbody tr')].map((row) => [
    row.querySelector('th').textContent,
    Object.fromEntries([...row.querySelectorAll('td')].map((cell) => [cell.dataset.key, cell.textContent])),
  ])));

  // The server's starting gait walked with nothing pending, the walk running, and the form
  // holding the walked gait (Revert), so no preview is shown.
  const fromReference = async () => {
    const { body: sim } = await api(server, 'GET', '/api/sim');
    if (sim.walk !== 'walking') await api(server, 'POST', '/api/sim/reset');
    if (sim.paused) await api(server, 'PUT', '/api/sim', { paused: false });
    const now = await liveGait();
    if (now.pending || !same(now.gait, reference)) {
      assert.equal((await api(server, 'PUT', '/api/gait', reference)).status, 200);
      await until(async () => {
        const walked = await liveGait();
        return !walked.pending && same(walked.gait, reference);
      }, { timeout: 20000, message: 'the starting gait to be walked' });
    }
    await until(async () => (await page.locator('#summary-pending').textContent()) === '', { message: 'nothing on its way' });
    await page.locator('#gait-revert').click();
    assert.deepEqual(await formValues(), reference);
    await until(async () => page.locator('#preview').isHidden(), { message: 'no preview of the walked gait' });
  };

  // The box of `locator` scrolled to the middle of the panel and still there, with nothing over
  // it (the Simulation card stays at the top of the panel as it scrolls): the mouse acts on what
  // is on the screen.
  const inView = async (locator) => {
    let box = null;
    await until(async () => {
      const hit = await locator.evaluate((element) => new Promise((resolve) => {
        element.scrollIntoView({ block: 'center' });
        globalThis.requestAnimationFrame(() => globalThis.requestAnimationFrame(() => {
          const r = element.getBoundingClientRect();
          resolve(document.elementFromPoint(r.x + r.width / 2, r.y + r.height / 2) === element);
        }));
      }));
      box = await locator.boundingBox();
      return hit;
    }, { message: 'the control in view' });
    return box;
  };

  // Drags the slider `locator` with the mouse from `from` to `to` (fractions of its width) in
  // `steps` moves, while `during()` runs; returns what during() gave.
  const dragSlider = async (locator, from, to, steps, during = async () => null) => {
    const box = await inView(locator);
    const x = (f) => box.x + f * box.width, y = box.y + box.height / 2;
    await page.mouse.move(x(from), y);
    await page.mouse.down();
    const [result] = await Promise.all([during(), (async () => {
      for (let i = 1; i <= steps; ++i) await page.mouse.move(x(from + ((to - from) * i) / steps), y);
    })()]);
    await page.mouse.up();
    return result;
  };

  // Drags the sole drawing's point of row `row` (from 0) by (dx, dy) CSS pixels.
  const dragPoint = async (row, dx, dy) => {
    const point = page.locator(`.sole-point[data-row="${row}"]`);
    const box = await inView(point);
    const cx = box.x + box.width / 2, cy = box.y + box.height / 2;
    await page.mouse.move(cx, cy);
    await page.mouse.down();
    await page.mouse.move(cx + dx, cy + dy, { steps: 8 });
    await page.mouse.up();
  };

  // Resolves once the page shows the preview of the form's values as they are now.
  const previewOfForm = async () => {
    const values = await formValues();
    await until(async () => same((await preview()).candidate?.gait, values), { timeout: 20000, message: 'the preview of the form' })
      .catch(async (error) => {
        error.message += `: the form ${JSON.stringify(values)}, the preview ${JSON.stringify((await preview()).candidate?.gait)}, `
          + `its line "${await page.locator('#preview .preview-line').textContent()}"`;
        throw error;
      });
    return values;
  };

  // The page's candidate against the test's own solve of `gait`: the ghost's traces and the
  // table's numbers (candidate, live, difference) as the server's answers give them.
  const checkAgainstServer = async (gait) => {
    const { status, body: solved } = await api(server, 'POST', '/api/solve?rate=60', gait);
    assert.equal(status, 200);
    const { ghost, candidate } = await preview();
    assert.ok(ghost.shown, 'the ghost is shown');
    for (const trace of ['pen', 'zmp', 'com']) {
      assert.equal(ghost[trace].points, solved.samples[trace].length, `${trace}: one point per sample`);
      const [x, y] = solved.samples[trace][0];
      assert.ok(Math.hypot(ghost[trace].first[0] - x, ghost[trace].first[1] - y) < 1e-5, `${trace}'s first point ${ghost[trace].first} is the server's ${x}, ${y}`);
    }
    assert.ok(Math.abs(ghost.pen.first[2] - solved.samples.pen[0][2]) < 1e-5, 'the pen drawn at its height');
    for (const [, field] of ROWS) {
      assert.ok(Math.abs(candidate.summary[field] - solved.summary[field]) <= 1e-6 * Math.max(1, Math.abs(solved.summary[field])),
        `${field}: the page's ${candidate.summary[field]}, the server's ${solved.summary[field]}`);
    }
    const live = (await liveGait()).summary;
    const rows = await table();
    for (const [label, field, unit, factor, decimals] of ROWS) {
      assert.deepEqual(rows[label], {
        candidate: shown(solved.summary[field] * factor, unit, decimals),
        live: shown(live[field] * factor, unit, decimals),
        difference: signed((solved.summary[field] - live[field]) * factor, unit, decimals),
      }, label);
    }
  };

  // The page's first POST /api/solve from now answered by the test with `status` and `error`
  // (and `headers`), the later ones by the server. {sent(): requests seen, remove()}.
  const answerFirstSolve = async (status, error, headers = {}) => {
    let sent = 0;
    const solve = (url) => url.pathname === '/api/solve';
    await page.route(solve, (route) => {
      if (sent++ > 0) return route.continue();
      return route.fulfill({ status, headers, contentType: 'application/json', body: JSON.stringify({ error: { field: '', ...error } }) });
    });
    return { sent: () => sent, remove: () => page.unroute(solve) };
  };

  test('dragging a slider shows the ghost and the candidate beside the live gait, as POST /api/solve answers it; the walk is untouched', async () => {
    await fromReference();
    const walked = await liveGait();
    // Every /api/solve request of the page, with how many were in flight when it was sent.
    const solves = [];
    let inFlight = 0;
    const isSolve = (request) => request.url().includes('/api/solve');
    const done = (request) => { if (isSolve(request)) inFlight -= 1; };
    const sent = (request) => {
      if (!isSolve(request)) return;
      inFlight += 1;
      solves.push({ url: new URL(request.url()), inFlight });
    };
    page.on('request', sent);
    page.on('requestfinished', done);
    page.on('requestfailed', done);
    await page.evaluate(() => {
      globalThis.sliderInputs = 0;
      document.getElementById('period-range').addEventListener('input', () => { globalThis.sliderInputs += 1; });
    });
    // GET /api/gait read again and again while the mouse drags.
    const duringDrag = await dragSlider(page.locator('#period-range'), 0.36, 0.6, 30, async () => {
      const seen = [];
      for (let i = 0; i < 6; ++i) seen.push((await liveGait()).gait);
      return seen;
    });
    for (const gait of duringDrag) assert.deepEqual(gait, walked.gait, 'the walked gait during the drag');
    const values = await previewOfForm();
    page.off('request', sent);
    page.off('requestfinished', done);
    page.off('requestfailed', done);
    assert.notEqual(values.step_period, reference.step_period, 'the drag moved the step period');
    await checkAgainstServer(values);

    // At most one request in flight, all from one client at 60 samples per second, and fewer
    // requests than input events whenever the server is slower than the mouse.
    const moves = await page.evaluate(() => globalThis.sliderInputs);
    assert.ok(solves.length >= 1 && solves.length <= moves, `${solves.length} requests for ${moves} input events`);
    assert.deepEqual([...new Set(solves.map((s) => s.inFlight))], [1], 'never two requests in flight');
    assert.equal(new Set(solves.map((s) => s.url.searchParams.get('client'))).size, 1);
    assert.match(solves[0].url.searchParams.get('client'), /^[A-Za-z0-9_-]{1,64}$/);
    assert.equal(solves[0].url.searchParams.get('rate'), '60');
    assert.deepEqual((await liveGait()).gait, walked.gait, 'the walked gait after the drag');

    // The ghost is drawn: the paused view with it and without it (Revert) differ.
    await api(server, 'PUT', '/api/sim', { paused: true });
    await page.locator('[data-camera="top"]').click();
    await rendered(page, 3);
    const withGhost = await screenshot(page.locator('#scene'), 'preview-ghost');
    assert.ok(await page.locator('#ghost-key').isVisible(), 'the legend names the ghost');
    await page.locator('#gait-revert').click();
    assert.equal((await preview()).ghost.shown, false);
    await rendered(page, 3);
    const without = await screenshot(page.locator('#scene'), 'preview-ghost-gone');
    const { differing } = await pixels.differ(withGhost, without);
    assert.ok(differing > 100, `pixels of the ghost: ${differing}`);
    assert.ok(await page.locator('#preview').isHidden());
    await api(server, 'PUT', '/api/sim', { paused: false });
    await page.locator('[data-camera="follow"]').click();
  });

  test('an infeasible candidate says why in the preview\'s place, in the server\'s words', async () => {
    await fromReference();
    // The first two ZMP points dragged past the sole's toe corner, where the drawing keeps them:
    // the trunk would have to leave its joint limits.
    await dragPoint(0, 400, -200);
    await dragPoint(1, 400, -200);
    const values = await formValues();
    const corner = values.zmp_schedule[0];
    assert.ok(corner.x > 0.07 && corner.y > 0.025, `point 1 at the toe corner: ${JSON.stringify(corner)}`);
    // Asked as a preview of another client, warm from the walked gait as the page's is: the same
    // solve, so the same words (a cold solve may fail at another point of the same limit).
    const refused = await api(server, 'POST', '/api/solve?client=test-infeasible&rate=60', values);
    assert.equal(refused.status, 422);
    const line = page.locator('#preview .preview-line');
    const reason = `Infeasible, no periodic gait: ${refused.body.error.message}.`;
    await until(async () => (await line.textContent()) === reason, { timeout: 20000, message: `the reason, "${reason}"` });
    assert.ok(await page.locator('#preview table').isHidden(), 'no numbers for an infeasible candidate');
    assert.equal((await preview()).ghost.shown, false, 'no ghost for an infeasible candidate');
    assert.deepEqual((await liveGait()).gait, reference, 'the walk untouched');
    await screenshot(page, 'preview-infeasible');
    await page.locator('#gait-revert').click();
    await until(async () => page.locator('#preview').isHidden(), { message: 'Revert to take the preview away' });
  });

  test('a ZMP point dragged or moved by the keys changes the table, the table moves the point, and both are previewed', async () => {
    await fromReference();
    const point = page.locator('.sole-point[data-row="2"]');
    const before = (await formValues()).zmp_schedule[2];
    // Right is forward, up is inwards (+y).
    await dragPoint(2, 12, -8);
    let after = (await formValues()).zmp_schedule[2];
    assert.ok(after.x > before.x && after.y > before.y, `dragged from ${JSON.stringify(before)} to ${JSON.stringify(after)}`);
    assert.equal(after.until, before.until);
    await previewOfForm();
    await checkAgainstServer(await formValues());

    await point.focus();
    await page.keyboard.press('ArrowUp');
    const up = (await formValues()).zmp_schedule[2];
    assert.equal(Math.round((up.y - after.y) * 1e6), 1000, 'ArrowUp: 1 mm inwards');
    await page.keyboard.press('Shift+ArrowLeft');
    after = (await formValues()).zmp_schedule[2];
    assert.equal(Math.round((up.x - after.x) * 1e6), 5000, 'Shift+ArrowLeft: 5 mm back');
    assert.equal(await page.evaluate(() => document.activeElement?.dataset.row), '2', 'the point keeps the focus');
    const previewed = await previewOfForm();
    assert.deepEqual(previewed.zmp_schedule[2], after);

    // The table's numbers move the drawing's point: x to the right, +y up (SVG's y is down).
    await page.getByLabel('ZMP row 3 x').fill('0.01');
    await page.getByLabel('ZMP row 3 y').fill('-0.005');
    assert.equal(Number(await point.getAttribute('cx')), 10);
    assert.equal(Number(await point.getAttribute('cy')), 5);
    await previewOfForm();
    assert.deepEqual((await liveGait()).gait, reference, 'the walk untouched');
  });

  test('a 429 waits and then previews the newest value', async () => {
    await fromReference();
    const busy = await answerFirstSolve(429, { code: 'too_many_requests', message: 'busy' }, { 'Retry-After': '1' });
    try {
      await page.locator('#length-number').fill('0.22');
      await until(async () => /^The server is busy: the preview waits 1 s\.$/.test(await page.locator('#preview .preview-line').textContent()),
        { message: 'the wait said' });
      const begin = Date.now();
      await previewOfForm();
      assert.ok(Date.now() - begin > 500, 'the preview came after the wait');
      assert.equal(busy.sent(), 2, 'sent once more, after the wait');
      assert.equal(await page.locator('#preview .preview-line').textContent(), '');
    } finally {
      await busy.remove();
    }
    await page.locator('#gait-revert').click();
  });

  test('a superseded answer is dropped, and a value the server does not take says why in the page\'s terms', async () => {
    await fromReference();
    // The first request answered as one that a newer request of the same client overtook.
    const overtaken = await answerFirstSolve(409, { code: 'superseded', message: 'a newer preview from this client replaced this one' });
    try {
      await page.locator('#length-number').fill('0.22');
      await until(async () => overtaken.sent() === 1, { message: 'the first request' });
      await rendered(page, 2);
      assert.ok(await page.locator('#preview').isHidden(), 'nothing shown for a superseded answer');
      assert.equal((await preview()).candidate, null);
      await page.locator('#length-number').fill('0.23');
      await previewOfForm();
      assert.equal(await page.locator('#preview .preview-line').textContent(), '');
    } finally {
      await overtaken.remove();
    }
    // An empty field: the server's 400, in the words the form uses.
    const refused = await api(server, 'POST', '/api/solve', { ...(await formValues()), step_period: null });
    assert.equal(refused.status, 400);
    await page.locator('#period-number').fill('');
    await until(async () => (await page.locator('#preview .preview-line').textContent()) === 'Not a gait the server takes: step period: not a number.',
      { message: `the refusal (the server's: "${refused.body.error.message}")` });
    assert.match(refused.body.error.message, /^step_period must be a number, got null/);
    assert.equal((await preview()).ghost.shown, false);
    await page.locator('#gait-revert').click();
  });

  test('in sequence: drag, see the preview, apply, watch the walk take it, drag to something infeasible, cancel', async () => {
    await fromReference();
    errors.length = 0;
    await dragSlider(page.locator('#length-range'), 0.55, 0.62, 15);
    const candidate = await previewOfForm();
    assert.notEqual(candidate.step_length, reference.step_length);
    await checkAgainstServer(candidate);
    assert.deepEqual((await liveGait()).gait, reference, 'nothing walked before Apply');

    await page.locator('#gait-apply').click();
    await until(async () => page.locator('#preview').isHidden(), { message: 'Apply to take the preview away' });
    assert.equal((await preview()).ghost.shown, false);
    await until(async () => (await liveGait()).gait.step_length === candidate.step_length, { timeout: 20000, message: 'GET /api/gait to take the candidate' });
    await until(async () => /^Walking the new gait since step \d+\.$/.test(await page.locator('#gait-status').textContent()),
      { timeout: 30000, message: 'the walk to take it' });
    const walked = (await liveGait()).gait;
    assert.deepEqual(walked, candidate);
    assert.equal((await preview()).ghost.shown, false, 'no ghost once the form is the walked gait');

    await dragPoint(0, 400, -200);
    await dragPoint(1, 400, -200);
    await until(async () => /^Infeasible, no periodic gait: .*joint limits/.test(await page.locator('#preview .preview-line').textContent()),
      { timeout: 20000, message: 'the infeasible candidate said' });
    await page.locator('#gait-revert').click();
    await until(async () => page.locator('#preview').isHidden(), { message: 'Revert to cancel the preview' });
    assert.deepEqual(await formValues(), walked);
    assert.deepEqual((await liveGait()).gait, walked, 'the walk keeps the gait applied');
    // The browser logs each answer that is not a success itself: the infeasible candidates' 422s
    // are the answers expected. Nothing else: no uncaught exception, no error of the page's.
    assert.deepEqual(errors.filter((e) => !/^Failed to load resource: the server responded with a status of 422 /.test(e)), []);
  });
});
