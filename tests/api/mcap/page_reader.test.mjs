// The page's MCAP reader (web/mcap.js) against Foxglove's (@mcap/core): on a file BopBop wrote
// it finds every channel and message the stream reader finds, in the same order with the same
// bytes; it reads a file @mcap/core wrote (another writer); and a file cut short, damaged, not
// MCAP or compressed is refused with an error that says which.
import assert from 'node:assert/strict';
import { spawnSync } from 'node:child_process';
import { mkdtempSync, readFileSync, rmSync } from 'node:fs';
import { tmpdir } from 'node:os';
import path from 'node:path';
import { after, before, test } from 'node:test';
import { fileURLToPath } from 'node:url';

import { McapWriter, TempBuffer } from '@mcap/core';
import { readMcap } from '../../../web/mcap.js';
import { streamRecords } from './mcap_check.mjs';

const root = path.resolve(path.dirname(fileURLToPath(import.meta.url)), '../../..');
const binary = process.env.BOPBOP ?? path.join(root, 'build', 'release', 'server', 'bopbop');
const encoder = new TextEncoder();

let dir, bytes;
before(() => {
  dir = mkdtempSync(path.join(tmpdir(), 'bopbop-page-reader-'));
  const file = path.join(dir, 'walk.mcap');
  const run = spawnSync(binary, ['walk', '--steps', '6', '--record', file], { encoding: 'utf8' });
  assert.equal(run.status, 0, run.stderr);
  bytes = new Uint8Array(readFileSync(file));
});
after(() => rmSync(dir, { recursive: true, force: true }));

// The messages of @mcap/core's streamed read, as the page's reader gives them.
function foxgloveMessages(file) {
  return streamRecords(file).filter((r) => r.type === 'Message')
    .map((m) => ({ channelId: m.channelId, logTime: Number(m.logTime), data: m.data }));
}

test("on BopBop's file: the channels, schemas and every message as @mcap/core reads them", () => {
  const read = readMcap(bytes.buffer.slice(bytes.byteOffset, bytes.byteOffset + bytes.byteLength));
  const records = streamRecords(bytes);
  // Each Channel record is in the data section and again in the summary: the first of each id.
  const channels = records.filter((r, i, all) => r.type === 'Channel' && all.findIndex((c) => c.type === 'Channel' && c.id === r.id) === i);
  assert.deepEqual([...read.channels.keys()], channels.map((c) => c.id));
  for (const c of channels) {
    assert.equal(read.channels.get(c.id).topic, c.topic);
    assert.equal(read.channels.get(c.id).messageEncoding, c.messageEncoding);
    const schema = records.find((r) => r.type === 'Schema' && r.id === c.schemaId);
    assert.equal(read.schemas.get(c.schemaId).name, schema.name);
    assert.deepEqual(read.schemas.get(c.schemaId).data, schema.data);
  }
  const expected = foxgloveMessages(bytes);
  assert.ok(expected.length > 1000, `${expected.length} messages`);
  assert.equal(read.messages.length, expected.length);
  read.messages.forEach((m, i) => assert.deepEqual(m, expected[i], `message ${i}`));
});

test('on a file @mcap/core wrote, in chunks and without', async () => {
  for (const useChunks of [true, false]) {
    const { file, channelId } = await writeWithMcapCore({ useChunks, chunkSize: 64 }, 20);
    const read = readMcap(file.buffer);
    assert.equal(read.channels.get(channelId).topic, '/x');
    assert.deepEqual(read.messages.map((m) => JSON.parse(new TextDecoder().decode(m.data)).i), [...Array(20).keys()]);
    assert.deepEqual(read.messages.map((m) => m.logTime), [...Array(20).keys()].map((i) => i * 1e6));
  }
});

test('a file cut short anywhere is refused as cut short', () => {
  for (const keep of [9, 100, Math.floor(bytes.length / 2), bytes.length - 30, bytes.length - 1]) {
    assert.throws(() => readMcap(bytes.slice(0, keep).buffer), /cut short/, `${keep} of ${bytes.length} bytes`);
  }
});

test('a damaged record, a file that is not MCAP and a compressed chunk are refused, saying which', async () => {
  const damaged = bytes.slice();
  // The Header record's length (bytes 9 to 16), made to run past the end of the file.
  new DataView(damaged.buffer).setBigUint64(9, 1n << 40n, true);
  assert.throws(() => readMcap(damaged.buffer), /the record at byte 8 runs past the end of the file/);
  assert.throws(() => readMcap(encoder.encode('{"type": "state"}\n'.repeat(10)).buffer), /not an MCAP file/);
  // A chunk that names a compression (its bytes left as they are).
  const { file: compressed } = await writeWithMcapCore({ compressChunk: (data) => ({ compression: 'fake', compressedData: data }) }, 1);
  assert.throws(() => readMcap(compressed.buffer), /compressed \(fake\)/);
});

// {file, channelId}: a file by @mcap/core (`options` its writer's) of `count` messages
// {"i": i} at i ms on one channel /x.
async function writeWithMcapCore(options, count) {
  const out = new TempBuffer();
  const writer = new McapWriter({ writable: out, ...options });
  await writer.start({ profile: '', library: 'test' });
  const schemaId = await writer.registerSchema({ name: 'x', encoding: 'jsonschema', data: encoder.encode('{}') });
  const channelId = await writer.registerChannel({ schemaId, topic: '/x', messageEncoding: 'json', metadata: new Map() });
  for (let i = 0; i < count; ++i) {
    await writer.addMessage({ channelId, sequence: i, logTime: BigInt(i * 1e6), publishTime: 0n, data: encoder.encode(`{"i":${i}}`) });
  }
  await writer.end();
  return { file: out.get().slice(), channelId };
}
