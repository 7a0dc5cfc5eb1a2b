// What the Node tests of the real server share (tests/web, tests/api/foxglove): `bopbop serve`
// on a free loopback port, a JSON request to it, and waiting on a condition. Node's standard
// library only, so that any test folder can import it whatever its own packages.
import { spawn } from 'node:child_process';
import { mkdtempSync, rmSync } from 'node:fs';
import { tmpdir } from 'node:os';
import path from 'node:path';

// Starts `binary serve` on `port` (0: a free one, read from what it prints) serving the folder
// `web`, with its own presets folder and any `extra` flags; resolves once it answers /api/health.
export async function startServer({ binary, web, port = 0, data, extra = [] }) {
  const dataDir = data ?? mkdtempSync(path.join(tmpdir(), 'bopbop-test-data-'));
  const child = spawn(binary, ['serve', '--host', '127.0.0.1', '--port', String(port), '--web', web, '--data', dataDir, ...extra],
    { stdio: ['ignore', 'pipe', 'pipe'] });
  let log = '';
  child.stderr.on('data', (chunk) => { log += chunk; });
  const url = await new Promise((resolve, reject) => {
    const timer = setTimeout(() => reject(new Error(`bopbop serve did not start in 60 s:\n${log}`)), 60000);
    let out = '';
    child.stdout.on('data', (chunk) => {
      out += chunk;
      const match = /serving (http:\/\/[^\s/]+\/)/.exec(out);
      if (match) {
        clearTimeout(timer);
        resolve(match[1]);
      }
    });
    child.once('exit', (code) => {
      clearTimeout(timer);
      reject(new Error(`bopbop serve exited with ${code}:\n${log}`));
    });
    child.once('error', (error) => {
      clearTimeout(timer);
      reject(new Error(`cannot run ${binary} (set BOPBOP to the executable): ${error.message}`));
    });
  });
  for (let i = 0; i < 100; ++i) {
    try {
      if ((await fetch(new URL('/api/health', url))).ok) break;
    } catch {
      await new Promise((resolve) => setTimeout(resolve, 100));
    }
  }
  const exited = new Promise((resolve) => child.once('exit', resolve));
  return {
    url,
    port: Number(new URL(url).port),
    dataDir,
    log: () => log,
    kill(signal) {
      child.kill(signal);
      return exited;
    },
    async stop() {
      if (child.exitCode === null) child.kill('SIGTERM');
      const timer = setTimeout(() => child.kill('SIGKILL'), 5000);
      await exited;
      clearTimeout(timer);
    },
    removeData() {
      rmSync(dataDir, { recursive: true, force: true });
    },
  };
}

// `method pathname` with a JSON `body` (if any): {status, body parsed}.
export async function api(server, method, pathname, body) {
  const response = await fetch(new URL(pathname, server.url), {
    method,
    headers: body === undefined ? {} : { 'Content-Type': 'application/json' },
    body: body === undefined ? undefined : JSON.stringify(body),
  });
  const text = await response.text();
  return { status: response.status, body: text ? JSON.parse(text) : null };
}

// Every wait is stretched by BOPBOP_TEST_TIME_SCALE (scripts/test-sanitized sets it, since ASan
// slows the server several times over): the tests assert what happens, not how fast.
export const TIME_SCALE = Number(process.env.BOPBOP_TEST_TIME_SCALE || 1);

// Resolves with the first truthy value of `condition()`, asked every `interval` ms, within
// `timeout` ms (times TIME_SCALE).
export async function until(condition, { timeout = 10000, interval = 100, message = 'condition' } = {}) {
  timeout *= TIME_SCALE;
  const end = Date.now() + timeout;
  for (;;) {
    const value = await condition();
    if (value) return value;
    if (Date.now() > end) throw new Error(`timed out after ${timeout} ms waiting for ${message}`);
    await new Promise((resolve) => setTimeout(resolve, interval));
  }
}
