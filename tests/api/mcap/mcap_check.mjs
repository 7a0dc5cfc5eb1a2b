// Reads an MCAP file with @mcap/core only (Foxglove's reader, not BopBop's code) and describes
// it: every record of a streamed read, the indexed reader's summary (statistics, chunk indexes,
// summary offsets, footer), and each channel's messages with their log times, from both reads.
// `node mcap_check.mjs FILE` prints the description as JSON (tests/api/test_recordings.py).
import { McapIndexedReader, McapStreamReader } from "@mcap/core";
import { readFile } from "node:fs/promises";

const decoder = new TextDecoder();

// Every record of a read from start to end, chunks included and opened, CRCs checked where given.
export function streamRecords(bytes) {
  const reader = new McapStreamReader({ includeChunks: true, validateCrcs: true });
  reader.append(bytes);
  const records = [];
  for (let record; (record = reader.nextRecord()); ) records.push(record);
  if (!reader.done()) throw new Error(`the stream reader is not done: ${reader.bytesRemaining()} bytes left`);
  return records;
}

// The indexed reader on a file in memory: it reads only the footer, the summary and what it seeks.
export function indexedReader(bytes) {
  const readable = {
    size: async () => BigInt(bytes.length),
    read: async (offset, size) => bytes.subarray(Number(offset), Number(offset + size)),
  };
  return McapIndexedReader.Initialize({ readable });
}

export async function describe(bytes) {
  const records = streamRecords(bytes);
  const reader = await indexedReader(bytes);
  const counts = {};
  for (const r of records) counts[r.type] = (counts[r.type] ?? 0) + 1;
  const topicOf = (id) => reader.channelsById.get(id).topic;
  const channels = {};
  for (const [id, c] of reader.channelsById) {
    const schema = reader.schemasById.get(c.schemaId);
    channels[c.topic] = {
      id,
      messageEncoding: c.messageEncoding,
      schemaName: schema.name,
      schemaEncoding: schema.encoding,
      schemaTitle: JSON.parse(decoder.decode(schema.data)).title,
      counted: Number(reader.statistics.channelMessageCounts.get(id) ?? 0n),
      streamed: [],
      indexed: [],
    };
  }
  for (const r of records) if (r.type === "Message") channels[topicOf(r.channelId)].streamed.push(Number(r.logTime));
  for await (const m of reader.readMessages()) channels[topicOf(m.channelId)].indexed.push(Number(m.logTime));
  const s = reader.statistics;
  const metadata = [];
  for await (const m of reader.readMetadata()) metadata.push({ name: m.name, entries: Object.fromEntries(m.metadata) });
  return {
    records: counts,
    first: records[0].type,
    last: records[records.length - 1].type,
    header: { profile: reader.header.profile, library: reader.header.library },
    statistics: {
      messageCount: Number(s.messageCount),
      schemaCount: s.schemaCount,
      channelCount: s.channelCount,
      chunkCount: s.chunkCount,
      metadataCount: s.metadataCount,
      messageStartTime: Number(s.messageStartTime),
      messageEndTime: Number(s.messageEndTime),
    },
    chunkIndexes: reader.chunkIndexes.length,
    summaryOffsets: [...reader.summaryOffsetsByOpcode.keys()].sort((a, b) => a - b),
    footer: { summaryCrc: reader.footer.summaryCrc },
    metadata,
    channels,
  };
}

if (process.argv[1] && process.argv[1].endsWith("mcap_check.mjs")) {
  const bytes = new Uint8Array(await readFile(process.argv[2]));
  process.stdout.write(JSON.stringify(await describe(bytes)) + "\n");
}
