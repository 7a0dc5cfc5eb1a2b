// A Foxglove client of `bopbop serve` for the tests: @foxglove/ws-protocol's FoxgloveClient (the
// library Foxglove itself was built on) over the `ws` package, recording what the server sends:
// serverInfo, the channels, status messages, parameter values, the clock and every message data
// decoded from its JSON, by topic. A plain /ws client records state frames beside it.
import foxglove from '@foxglove/ws-protocol';
import WebSocket from 'ws';

const { FoxgloveClient } = foxglove;  // a CommonJS package
const decoder = new TextDecoder();

export class FoxgloveSession {
  // Connects to `url` (ws://host:port/foxglove...) offering `protocols`, with `headers` (Origin,
  // Authorization) on the upgrade.
  constructor(url, { protocols = [FoxgloveClient.SUPPORTED_SUBPROTOCOL], headers = {} } = {}) {
    this.ws = new WebSocket(url, protocols, { headers });
    this.client = new FoxgloveClient({ ws: this.ws });
    this.channels = new Map();  // topic -> channel
    this.bySubscription = new Map();  // subscription id -> topic
    this.messages = new Map();  // topic -> [{timestamp (ns, bigint), message}]
    this.statuses = [];
    this.parameterValues = [];
    this.times = [];  // the server's clock, ns (bigint), in arrival order
    this.errors = [];
    this.closed = new Promise((resolve) => this.client.on('close', resolve));
    this.serverInfo = new Promise((resolve) => this.client.on('serverInfo', resolve));
    this.advertised = new Promise((resolve) => this.client.on('advertise', resolve));
    this.client.on('advertise', (channels) => channels.forEach((c) => this.channels.set(c.topic, c)));
    this.client.on('status', (status) => this.statuses.push(status));
    this.client.on('parameterValues', (values) => this.parameterValues.push(values));
    this.client.on('time', ({ timestamp }) => this.times.push(timestamp));
    this.client.on('error', (error) => this.errors.push(error));
    this.client.on('message', ({ subscriptionId, timestamp, data }) => {
      const topic = this.bySubscription.get(subscriptionId) ?? `unknown subscription ${subscriptionId}`;
      if (!this.messages.has(topic)) this.messages.set(topic, []);
      this.messages.get(topic).push({ timestamp, message: JSON.parse(decoder.decode(data)) });
    });
  }

  // Subscribes to `topic` (after the advertisement); returns the subscription id.
  async subscribe(topic) {
    await this.advertised;
    const channel = this.channels.get(topic);
    if (!channel) throw new Error(`${topic} was not advertised`);
    const id = this.client.subscribe(channel.id);
    this.bySubscription.set(id, topic);
    return id;
  }

  received(topic) {
    return this.messages.get(topic) ?? [];
  }

  close() {
    this.client.close();
    return this.closed;
  }
}

// A client of /ws keeping every state frame by its simulated time (ns, as Foxglove's timestamps).
export class StateStream {
  constructor(url) {
    this.ws = new WebSocket(url);
    this.frames = new Map();  // BigInt(round(time * 1e9)) -> frame
    this.count = 0;
    this.ws.on('message', (data) => {
      const message = JSON.parse(data.toString());
      if (message.type !== 'state') return;
      this.frames.set(BigInt(Math.round(message.time * 1e9)), message);
      ++this.count;
    });
    this.opened = new Promise((resolve, reject) => {
      this.ws.once('open', resolve);
      this.ws.once('error', reject);
    });
  }

  // The frame of simulated time `ns`: /ws gives the time at 9 significant digits, so it may
  // differ from Foxglove's rounding by a few tens of ns.
  at(ns) {
    for (const delta of [0n, 1n, -1n, 10n, -10n, 100n, -100n]) {
      const frame = this.frames.get(ns + delta);
      if (frame) return frame;
    }
    for (const [time, frame] of this.frames) if ((time > ns ? time - ns : ns - time) < 1000n) return frame;
    return undefined;
  }

  close() {
    this.ws.close();
  }
}

// The answer to an upgrade of `url` offering `protocols`: {status, protocol} (101 and the one chosen, or the refusal's status).
export function handshake(url, protocols, headers = {}) {
  return new Promise((resolve) => {
    const ws = new WebSocket(url, protocols, { headers });
    ws.once('open', () => {
      resolve({ status: 101, protocol: ws.protocol });
      ws.close();
    });
    ws.once('unexpected-response', (request, response) => {
      resolve({ status: response.statusCode, protocol: '' });
      request.destroy();
    });
    ws.once('error', () => resolve({ status: 0, protocol: '' }));
  });
}
