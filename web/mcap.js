// The page's MCAP reader (https://mcap.dev/spec, major version 0): the data section read from
// start to end, its chunks opened, and the schemas, channels and messages in it handed back. It
// reads what a recording needs and no more: no index, no seek, uncompressed chunks only (BopBop
// writes none other). A file that is not MCAP, is cut short or is damaged throws an Error that
// says where, so that the page can say why it cannot replay it.

const MAGIC = [0x89, 0x4d, 0x43, 0x41, 0x50, 0x30, 0x0d, 0x0a];  // "\x89MCAP0\r\n"
const OP = { header: 0x01, footer: 0x02, schema: 0x03, channel: 0x04, message: 0x05, chunk: 0x06, dataEnd: 0x0f };
const FOOTER_RECORD = 1 + 8 + 20;  // opcode, length, summary_start u64, summary_offset_start u64, summary_crc u32

const decoder = new TextDecoder('utf-8', { fatal: true });

// Little-endian fields of one record's body, each read checked against the body's end.
class Fields {
  constructor(view, start, end, where) {
    this.view = view;
    this.at = start;
    this.end = end;
    this.where = where;  // the record's offset in the file, for the error
  }

  take(bytes) {
    if (this.at + bytes > this.end) throw new Error(`MCAP: the record at byte ${this.where} is shorter than its fields`);
    const at = this.at;
    this.at += bytes;
    return at;
  }

  u16() {
    return this.view.getUint16(this.take(2), true);
  }

  u32() {
    return this.view.getUint32(this.take(4), true);
  }

  // A u64 as a Number: exact below 2^53 (ns: 104 days), which every length and time here is.
  u64() {
    return Number(this.view.getBigUint64(this.take(8), true));
  }

  bytes(length) {
    const at = this.take(length);
    return new Uint8Array(this.view.buffer, this.view.byteOffset + at, length);
  }

  string() {
    try {
      return decoder.decode(this.bytes(this.u32()));
    } catch (error) {
      if (error instanceof TypeError) throw new Error(`MCAP: a string in the record at byte ${this.where} is not UTF-8`);
      throw error;
    }
  }

  rest() {
    return this.bytes(this.end - this.at);
  }
}

function checkMagic(bytes, at, what) {
  if (bytes.length < at + MAGIC.length || MAGIC.some((b, i) => bytes[at + i] !== b)) throw new Error(`MCAP: ${what}`);
}

// What the data section holds, in file order: {schemas: Map(id -> {name, encoding, data}),
// channels: Map(id -> {topic, schemaId, messageEncoding}), messages: [{channelId, logTime (ns),
// data: Uint8Array}]}.
export function readMcap(buffer) {
  const bytes = new Uint8Array(buffer);
  checkMagic(bytes, 0, 'not an MCAP file (its first bytes are not the MCAP magic)');
  checkMagic(bytes, bytes.length - MAGIC.length, 'the file is cut short: it does not end with the MCAP magic and footer');
  const footer = bytes.length - MAGIC.length - FOOTER_RECORD;
  if (footer < MAGIC.length || bytes[footer] !== OP.footer) throw new Error('MCAP: the file is cut short: no footer before the closing magic');
  const found = { schemas: new Map(), channels: new Map(), messages: [] };
  const view = new DataView(bytes.buffer, bytes.byteOffset, bytes.byteLength);
  const end = readRecords(view, MAGIC.length, footer, found, true);
  if (end === null) throw new Error('MCAP: no Data End record: the data section is not complete');
  return found;
}

// Reads records from `start` to `end`; a Chunk's records are read in place. The offset after the
// Data End record, or null when there is none (always inside a chunk).
function readRecords(view, start, end, found, topLevel) {
  let at = start;
  while (at < end) {
    if (at + 9 > end) throw new Error(`MCAP: a record at byte ${at} is cut short`);
    const opcode = view.getUint8(at);
    const length = Number(view.getBigUint64(at + 1, true));
    const body = at + 9;
    if (body + length > end) throw new Error(`MCAP: the record at byte ${at} runs past the end of ${topLevel ? 'the file' : 'its chunk'}`);
    if (topLevel && at === start && opcode !== OP.header) throw new Error('MCAP: the first record is not a Header');
    const fields = new Fields(view, body, body + length, at);
    if (opcode === OP.dataEnd && topLevel) return body + length;
    readRecord(opcode, fields, found, topLevel);
    at = body + length;
  }
  return null;
}

function readRecord(opcode, fields, found, topLevel) {
  if (opcode === OP.schema) readSchema(fields, found);
  else if (opcode === OP.channel) readChannel(fields, found);
  else if (opcode === OP.message) readMessage(fields, found);
  else if (opcode === OP.chunk && topLevel) readChunk(fields, found);
  // Every other record (header, indexes, metadata, attachments, ...) holds nothing a replay uses.
}

function readSchema(fields, found) {
  const id = fields.u16();
  found.schemas.set(id, { name: fields.string(), encoding: fields.string(), data: fields.bytes(fields.u32()) });
}

function readChannel(fields, found) {
  const id = fields.u16();
  const schemaId = fields.u16();
  found.channels.set(id, { topic: fields.string(), schemaId, messageEncoding: fields.string() });
}

function readMessage(fields, found) {
  const channelId = fields.u16();
  if (!found.channels.has(channelId)) throw new Error(`MCAP: the message at byte ${fields.where} is on channel ${channelId}, which no Channel record before it names`);
  fields.u32();  // sequence
  const logTime = fields.u64();
  fields.u64();  // publish time
  found.messages.push({ channelId, logTime, data: fields.rest() });
}

function readChunk(fields, found) {
  fields.u64();  // message start time
  fields.u64();  // message end time
  const size = fields.u64();
  fields.u32();  // uncompressed CRC: BopBop's are 0 ("not computed")
  const compression = fields.string();
  if (compression !== '') throw new Error(`MCAP: the chunk at byte ${fields.where} is compressed (${compression}); the page reads uncompressed chunks only`);
  const length = fields.u64();
  if (length !== size) throw new Error(`MCAP: the chunk at byte ${fields.where} says ${size} bytes uncompressed but holds ${length}`);
  const start = fields.take(length);
  readRecords(fields.view, start, start + length, found, false);
}
