// The access token in the browser, against a server started with --token: the page watches
// without asking, the first change asks once, later changes and reloads do not ask again, a
// wrong token is asked for again, and cancelling leaves the server as it was. One server, one
// browser and one page for the file; each test sets up the token kept (or not) and the state of
// the simulation it starts from, so any one of them can run alone, and checks that the page
// logged no console error meanwhile beyond the refusals it asked for.
import assert from 'node:assert/strict';
import { after, before, beforeEach, describe, test } from 'node:test';
import { launchBrowser, openPage, robotDrawn, startServer, until } from './harness.mjs';

const TOKEN = 'lab-token-for-the-class';
const KEPT = 'bopbop.token';  // where web/token.js keeps it in localStorage

describe('a server with an access token', () => {
  let server, browser, page, errors;
  const sim = async () => (await fetch(new URL('/api/sim', server.url))).json();
  const paused = async () => (await sim()).paused;
  const dialogOpen = () => page.locator('#token-dialog').evaluate((d) => d.open);
  const keptToken = () => page.evaluate((key) => localStorage.getItem(key), KEPT);
  const pauseLabel = () => page.locator('#sim-pause').textContent();

  // The walk running, and the page showing it (its Pause button sends the opposite of what it shows).
  const running = async () => {
    if (await paused()) {
      const response = await fetch(new URL('/api/sim', server.url), {
        method: 'PUT', headers: { 'Content-Type': 'application/json', Authorization: `Bearer ${TOKEN}` }, body: '{"paused":false}',
      });
      assert.ok(response.ok, `PUT /api/sim: ${response.status}`);
    }
    await until(async () => (await pauseLabel()) === 'Pause', { message: 'the page to show the walk running' });
  };
  // The token kept in this browser, or none (null).
  const keep = (token) => page.evaluate(([key, value]) => {
    if (value === null) localStorage.removeItem(key);
    else localStorage.setItem(key, value);
  }, [KEPT, token]);
  const noErrorsButRefusals = () => assert.deepEqual(errors.filter((e) => !e.includes('401')), []);

  before(async () => {
    server = await startServer({ extra: ['--token', TOKEN] });
    browser = await launchBrowser();
    ({ page, errors } = await openPage(browser.context, server.url));
  });

  beforeEach(() => {
    errors.length = 0;
  });

  after(async () => {
    await browser?.close();
    await server?.stop();
    server?.removeData();
  });

  test('watching asks for nothing', async () => {
    await keep(null);
    await page.reload();
    await robotDrawn(page);
    // A second of frames watched: the start-up requests are done, the stream is live.
    await page.waitForFunction(() => globalThis.bopbop.metrics().apply.count >= 60, null, { polling: 50 });
    assert.equal(await dialogOpen(), false);
    noErrorsButRefusals();
  });

  test('cancelling the question changes nothing and shows the refusal', async () => {
    await robotDrawn(page);
    await keep(null);
    await running();
    await page.click('#sim-pause');
    await until(dialogOpen, { message: 'the question' });
    await page.click('#token-dialog button[value="cancel"]');
    await until(async () => (await page.locator('#sim .error[data-field=""]').textContent()).includes('access token'), { message: 'the refusal' });
    assert.equal(await paused(), false);
    noErrorsButRefusals();
  });

  test('a wrong token is asked for again; the right one is taken and kept', async () => {
    await robotDrawn(page);
    await keep(null);
    await running();
    await page.click('#sim-pause');
    await until(dialogOpen, { message: 'the question' });
    assert.equal(await page.locator('#token-refused').isHidden(), true);
    await page.fill('#token-input', 'not-the-token');
    await page.click('#token-dialog button[value="ok"]');
    await until(async () => (await dialogOpen()) && (await page.locator('#token-refused').isVisible()), { message: 'the question again' });
    await page.fill('#token-input', TOKEN);
    await page.click('#token-dialog button[value="ok"]');
    await until(paused, { message: 'paused' });
    assert.equal(await dialogOpen(), false);
    assert.equal(await keptToken(), TOKEN);
    noErrorsButRefusals();
  });

  test('later changes, and a reload, do not ask again', async () => {
    await robotDrawn(page);
    await keep(TOKEN);  // as the right answer to the question leaves it (the test above)
    await running();
    await page.click('#sim-pause');
    await until(paused, { message: 'paused' });
    await until(async () => (await pauseLabel()) === 'Resume', { message: 'the Resume label' });
    await page.click('#sim-pause');
    await until(async () => !(await paused()), { message: 'resumed' });
    await page.reload();
    await robotDrawn(page);
    await until(async () => (await pauseLabel()) === 'Pause', { message: 'the page to show the walk running' });
    await page.click('#sim-pause');
    await until(paused, { message: 'paused after the reload' });
    assert.equal(await dialogOpen(), false);
    await until(async () => (await pauseLabel()) === 'Resume', { message: 'the Resume label' });
    await page.click('#sim-pause');
    await until(async () => !(await paused()), { message: 'resumed' });
    assert.equal(await dialogOpen(), false);
    noErrorsButRefusals();
  });
});
