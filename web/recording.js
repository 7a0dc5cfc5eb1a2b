// A BopBop recording (docs/api.md, "Recordings") read for a replay: its MCAP file's
// /bopbop/state frames, which are the stream's own `state` messages, the gaits it walked
// (/bopbop/gait) and its events (/bopbop/events). The page draws a replayed frame as it drew it
// live; nothing is recomputed.
import { FrameHistory } from './history.js';
import { readMcap } from './mcap.js';

const decoder = new TextDecoder();
const WANTED = new Set(['/bopbop/state', '/bopbop/gait', '/bopbop/events']);

// The events the timeline marks from the recording; steps, resets, pushes and falls it marks
// itself from the frames (history.js).
const MARKED = { gait: 'gait' };

// {states: [state message], gaits: [gait message], events: [foxglove.Log message]}, each in
// file order, each event with `frame`, the index of the state it came with. Throws an Error
// saying why when the file is not a BopBop recording.
export function readRecording(buffer) {
  const file = readMcap(buffer);
  const topic = new Map([...file.channels].map(([id, channel]) => [id, channel.topic]));
  const found = { '/bopbop/state': [], '/bopbop/gait': [], '/bopbop/events': [] };
  file.messages.forEach((message, i) => {
    const name = topic.get(message.channelId);
    if (!WANTED.has(name)) return;
    const parsed = parse(message.data, name, i);
    // A frame's messages are written together, its state before its events (recording_files.cpp).
    if (name === '/bopbop/events') parsed.frame = found['/bopbop/state'].length - 1;
    found[name].push(parsed);
  });
  const states = found['/bopbop/state'];
  if (states.length === 0) throw new Error('MCAP: no /bopbop/state frames in this file: it is not a BopBop recording');
  if (states.some((s) => s.type !== 'state' || typeof s.time !== 'number' || typeof s.links !== 'object')) {
    throw new Error('MCAP: a /bopbop/state message is not a state frame (type, time, links)');
  }
  return { states, gaits: found['/bopbop/gait'], events: found['/bopbop/events'] };
}

function parse(bytes, topic, index) {
  try {
    return JSON.parse(decoder.decode(bytes));
  } catch {
    throw new Error(`MCAP: message ${index} (on ${topic}) is not JSON: the file is damaged`);
  }
}

// The recording as the timeline replays it: its frames in a history of their own, with its gait
// changes marked on the frames they came with.
export function historyOf(model, { states, events }) {
  const history = new FrameHistory(model, states.length);
  const marked = events.filter((event) => MARKED[event.event] && event.frame >= 0);
  let next = 0;
  states.forEach((state, i) => {
    history.push(state);
    for (; next < marked.length && marked[next].frame === i; ++next) history.mark(state.time, MARKED[marked[next].event], marked[next].message);
  });
  return history;
}

// The simulated time (s) of a foxglove time {sec, nsec}.
export function seconds({ sec, nsec }) {
  return sec + nsec * 1e-9;
}
