// The access token in the browser (issue 7), against a server started with --token: the page
// watches without asking, the first change asks once, later changes and reloads do not ask
// again, a wrong token is asked for again, and cancelling leaves the server as it was.
import assert from 'node:assert/strict';
import { after, before, describe, test } from 'node:test';
import { launchBrowser, openPage, robotDrawn, startServer, until } from './harness.mjs';

const TOKEN = 'lab-token-for-the-class';

describe('a server with an access token', () => {
  let server, browser, page, errors;
  const paused = async () => (await (await fetch(new URL('/api/sim', server.url))).json()).paused;
  const dialogOpen = () => page.locator('#token-dialog').evaluate((d) => d.open);

  before(async () => {
    server = await startServer({ extra: ['--token', TOKEN] });
    browser = await launchBrowser();
    ({ page, errors } = await openPage(browser.context, server.url));
  });

  after(async () => {
    await browser?.close();
    await server?.stop();
    server?.removeData();
  });

  test('watching asks for nothing', async () => {
    await robotDrawn(page);
    assert.equal(await dialogOpen(), false);
  });

  test('cancelling the question changes nothing and shows the refusal', async () => {
    await page.click('#sim-pause');
    await until(dialogOpen);
    await page.click('#token-dialog button[value="cancel"]');
    await until(async () => (await page.locator('#sim .error[data-field=""]').textContent()).includes('access token'));
    assert.equal(await paused(), false);
  });

  test('a wrong token is asked for again; the right one is taken and kept', async () => {
    await page.click('#sim-pause');
    await until(dialogOpen);
    assert.equal(await page.locator('#token-refused').isHidden(), true);
    await page.fill('#token-input', 'not-the-token');
    await page.click('#token-dialog button[value="ok"]');
    await until(async () => (await dialogOpen()) && (await page.locator('#token-refused').isVisible()));
    await page.fill('#token-input', TOKEN);
    await page.click('#token-dialog button[value="ok"]');
    await until(paused);
    assert.equal(await dialogOpen(), false);
  });

  test('later changes, and a reload, do not ask again', async () => {
    await page.click('#sim-pause');
    await until(async () => !(await paused()));
    await page.reload();
    await robotDrawn(page);
    await page.click('#sim-pause');
    await until(paused);
    assert.equal(await dialogOpen(), false);
    await page.click('#sim-pause');
    await until(async () => !(await paused()));
  });

  test('no console errors beyond the refusals the test asked for', () => {
    assert.deepEqual(errors.filter((e) => !e.includes('401')), []);
  });
});
