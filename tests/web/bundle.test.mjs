// The built page (web/tools/build.mjs; what `bopbop serve` serves by default) in the browser:
// it draws the robot with no console errors, asks for nothing outside its origin and nothing of
// node_modules, loads one module and one stylesheet gzipped, and a reload takes them from the
// browser's cache without asking the server (immutable). The unbundled page is frontend.test.mjs's.
import assert from 'node:assert/strict';
import { existsSync } from 'node:fs';
import path from 'node:path';
import { after, before, describe, test } from 'node:test';
import { builtWebDir, launchBrowser, openPage, robotDrawn, startServer, until } from './harness.mjs';

describe('the built page', { skip: !existsSync(path.join(builtWebDir, 'index.html')) && `no built page in ${builtWebDir}` }, () => {
  let server, browser, page, errors;
  const requests = [];
  const responses = new Map();  // path -> headers

  before(async () => {
    server = await startServer({ web: builtWebDir });
    browser = await launchBrowser({ width: 1600, height: 900 });
    browser.context.on('request', (request) => requests.push(request.url()));
    browser.context.on('response', (response) => responses.set(new URL(response.url()).pathname, response.headers()));
    ({ page, errors } = await openPage(browser.context, server.url));
  });

  after(async () => {
    await browser?.close();
    await server?.stop();
    server?.removeData();
  });

  test('draws the robot with no console errors', async () => {
    await robotDrawn(page);
    await page.waitForFunction(() => globalThis.bopbop.metrics().apply.count >= 60, null, { polling: 50 });
    assert.deepEqual(errors, []);
  });

  test('asks for nothing outside its origin and nothing of node_modules', async () => {
    await robotDrawn(page);
    const origin = new URL(server.url);
    const outside = requests.filter((url) => {
      const u = new URL(url);
      return u.host !== origin.host || !['http:', 'ws:'].includes(u.protocol);
    });
    assert.deepEqual(outside, []);
    assert.deepEqual(requests.filter((url) => url.includes('node_modules')), []);
  });

  test('one module and one stylesheet, content-hashed, gzipped and immutable', async () => {
    await robotDrawn(page);
    const scripts = requests.filter((url) => url.endsWith('.js'));
    const sheets = requests.filter((url) => url.endsWith('.css'));
    assert.equal(scripts.length, 1, scripts.join(' '));
    assert.equal(sheets.length, 1, sheets.join(' '));
    for (const url of [...scripts, ...sheets]) {
      const { pathname } = new URL(url);
      assert.match(pathname, /^\/assets\/(main|style)\.[0-9a-f]{16}\.(js|css)$/);
      const headers = responses.get(pathname);
      assert.equal(headers['content-encoding'], 'gzip', pathname);
      assert.equal(headers['cache-control'], 'public, max-age=31536000, immutable', pathname);
    }
    assert.equal(responses.get('/')['content-encoding'], 'gzip');
    assert.equal(responses.get('/')['cache-control'], 'no-cache');
  });

  test('a reload takes the hashed files from the cache, without asking the server', async () => {
    await robotDrawn(page);
    const count = (pattern) => server.log().split('\n').filter((line) => pattern.test(line)).length;
    const assets = count(/ GET \/assets\//), pages = count(/ GET \/ (200|304) /);
    await page.reload();
    await robotDrawn(page);
    // The page itself is revalidated (no-cache): once its request is in the log, so would the assets' be.
    await until(async () => count(/ GET \/ (200|304) /) > pages, { message: 'the page asked for again' });
    assert.equal(count(/ GET \/assets\//), assets);
    assert.deepEqual(errors, []);
  });
});
