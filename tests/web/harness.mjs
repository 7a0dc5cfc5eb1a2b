// What the browser tests share: the real `bopbop serve` on a free loopback port, Debian's
// chromium through playwright-core (never a downloaded browser), a strict Content-Security-Policy
// on the page, and pixel comparisons of screenshots.
import { createHash } from 'node:crypto';
import { mkdirSync, mkdtempSync, readFileSync, rmSync } from 'node:fs';
import { tmpdir } from 'node:os';
import path from 'node:path';
import { fileURLToPath } from 'node:url';
import { chromium } from 'playwright-core';
import { startServer as startBopbop } from '../support/bopbop_server.mjs';

export { api, until } from '../support/bopbop_server.mjs';

export const root = path.resolve(path.dirname(fileURLToPath(import.meta.url)), '../..');
export const webDir = path.join(root, 'web');
export const artifacts = path.join(root, 'build', 'web-artifacts');
const binary = process.env.BOPBOP ?? path.join(root, 'build', 'release', 'server', 'bopbop');
// The built page (web/tools/build.mjs), in the build folder beside the executable's server/.
export const builtWebDir = path.resolve(process.env.BOPBOP_WEB_BUILT ?? path.join(path.dirname(binary), '..', 'web'));

// Starts `bopbop serve` (support/bopbop_server.mjs) with the front end of web/ (the unbundled
// modules), or of `options.web`.
export function startServer(options = {}) {
  return startBopbop({ binary, web: webDir, ...options });
}

// The policy the page sets itself (a <meta> in index.html) and the hash its import map needs.
export function pagePolicy() {
  const html = readFileSync(path.join(webDir, 'index.html'), 'utf8');
  const importMap = /<script type="importmap">([\s\S]*?)<\/script>/.exec(html)[1];
  return {
    policy: /<meta http-equiv="Content-Security-Policy" content="([^"]*)">/.exec(html)?.[1] ?? '',
    importMapHash: `'sha256-${createHash('sha256').update(importMap).digest('base64')}'`,
  };
}

const CHROMIUM_ARGS = [
  '--headless', '--no-sandbox', '--disable-gpu', '--disable-quic', '--no-first-run',
  '--disable-background-networking', '--disable-component-update', '--disable-sync',
  // WebGL in software: SwiftShader through ANGLE, asked for rather than fallen back to (which
  // Chromium warns about on the console).
  '--use-angle=swiftshader', '--enable-unsafe-swiftshader',
];

// A fresh profile each time, so that no localStorage or cache leaks between runs.
export async function launchBrowser({ width = 1600, height = 900 } = {}) {
  const profile = mkdtempSync(path.join(tmpdir(), 'bopbop-chromium-'));
  const context = await chromium.launchPersistentContext(profile, {
    executablePath: process.env.CHROMIUM ?? '/usr/bin/chromium',
    headless: true,
    args: CHROMIUM_ARGS,
    viewport: { width, height },
  });
  return {
    context,
    async close() {
      await context.close();
      rmSync(profile, { recursive: true, force: true });
    },
  };
}

// A page of BopBop with every console error and uncaught exception collected.
export async function openPage(context, url) {
  const page = await context.newPage();
  const errors = [];
  page.on('console', (message) => {
    if (message.type() === 'error') errors.push(message.text());
  });
  page.on('pageerror', (error) => errors.push(`uncaught: ${error.message}`));
  await page.goto(url);
  return { page, errors };
}

// Resolves when the page has drawn the robot once.
export function robotDrawn(page, timeout = 30000) {
  return page.waitForFunction(() => globalThis.bopbop && !Number.isNaN(globalThis.bopbop.metrics().firstRobot), null, { timeout });
}

// Resolves once the page has drawn `draws` more times than when called: a change requested
// before the call is on the screen.
export async function rendered(page, draws = 1, timeout = 10000) {
  const count = await page.evaluate(() => globalThis.bopbop.metrics().render.count);
  await page.waitForFunction((n) => globalThis.bopbop.metrics().render.count >= n, count + draws, { polling: 50, timeout });
}

export async function screenshot(locator, name) {
  mkdirSync(artifacts, { recursive: true });
  return locator.screenshot({ path: path.join(artifacts, `${name}.png`) });
}

// Pixel statistics of PNG screenshots, decoded by the browser itself (no image library) in a
// blank page of its own: BopBop's page forbids data: fetches by its policy.
export async function pixelTools(context) {
  const page = await context.newPage();
  await page.evaluate(() => {
    globalThis.decode = async (base64) => {
      const bitmap = await createImageBitmap(await (await fetch(`data:image/png;base64,${base64}`)).blob());
      const canvas = new OffscreenCanvas(bitmap.width, bitmap.height);
      const ctx = canvas.getContext('2d');
      ctx.drawImage(bitmap, 0, 0);
      return ctx.getImageData(0, 0, bitmap.width, bitmap.height).data;
    };
  });
  return {
    // {differing, total}: pixels whose colour moved by more than 30 (sum over r, g, b).
    differ: (a, b) => page.evaluate(async ([pa, pb]) => {
      const [da, db] = await Promise.all([globalThis.decode(pa), globalThis.decode(pb)]);
      let differing = 0;
      for (let i = 0; i < da.length; i += 4) {
        if (Math.abs(da[i] - db[i]) + Math.abs(da[i + 1] - db[i + 1]) + Math.abs(da[i + 2] - db[i + 2]) > 30) differing += 1;
      }
      return { differing, total: da.length / 4 };
    }, [a.toString('base64'), b.toString('base64')]),
    // Pixels of the trunk's saturated blue, which nothing else in the scene has in quantity.
    trunkPixels: (png) => page.evaluate(async (base64) => {
      const data = await globalThis.decode(base64);
      let count = 0;
      for (let i = 0; i < data.length; i += 4) {
        const [r, g, b] = [data[i], data[i + 1], data[i + 2]];
        if (b > 120 && b - r > 80 && b - g > 40 && r < 110) count += 1;
      }
      return count;
    }, png.toString('base64')),
  };
}

