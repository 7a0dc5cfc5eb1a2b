// What the page exports, each a download: a CSV of frames of a FrameHistory (the columns of the
// server's recording CSV, docs/api.md, that the stream's frames carry), and a WebM video of the
// 3D view's canvas. The PNG is the viewer's (Viewer.capture).
import { JOINT_FIELDS } from './history.js';

// The CSV's quantity per joint field, as `bopbop solve --format csv` names them (power: P_i q̇_i).
const JOINT_COLUMNS = { q: 'q', qd: 'qd', torque: 'torque', joint_power: 'power' };
const POSE_COLUMNS = ['x', 'y', 'z', 'qw', 'qx', 'qy', 'qz'];

// The recording's header without its qdd columns: a state frame carries no joint acceleration.
export function csvHeader(history) {
  const columns = ['t'];
  for (const field of JOINT_FIELDS) for (const joint of history.jointNames) columns.push(`${JOINT_COLUMNS[field]}:${joint}`);
  columns.push('zmp_x', 'zmp_y', 'com_x', 'com_y', 'com_z', 'pen_x', 'pen_y', 'pen_z');
  for (const link of history.linkNames) for (const c of POSE_COLUMNS) columns.push(`${link}:${c}`);
  return columns.join(',');
}

// A number as C++'s ostream writes a non-finite one, so that the server's and the page's files read alike.
const cell = (v) => (Number.isFinite(v) ? String(v) : v > 0 ? 'inf' : v < 0 ? '-inf' : 'nan');

function csvRow(frame, history) {
  const cells = [frame.time];
  for (const field of JOINT_FIELDS) for (const joint of history.jointNames) cells.push(frame[field][joint]);
  cells.push(frame.zmp[0], frame.zmp[1], ...frame.com, ...frame.pen);
  for (const link of history.linkNames) cells.push(...frame.links[link].position, ...frame.links[link].orientation);
  return cells.map(cell).join(',');
}

// The frames `from` to `to` (indices, both kept) of `history` as CSV text.
export function csvOf(history, from, to) {
  const lines = [
    '# bopbop page export: one row per frame the page received (60 Hz of wall time); t is the simulated time (s)',
    '# world frame: x forward, y left, z up; m, rad, rad/s, N m, W; link orientations are unit quaternions qw qx qy qz;'
      + ' no qdd columns: the stream\'s frames carry no joint acceleration',
    csvHeader(history),
  ];
  for (let i = from; i <= to; ++i) lines.push(csvRow(history.frameAt(i), history));
  return `${lines.join('\n')}\n`;
}

// Saves `blob` as `name` through a link's download; the URL is let go once the click is handled.
export function download(blob, name) {
  const link = document.createElement('a');
  link.href = URL.createObjectURL(blob);
  link.download = name;
  link.click();
  setTimeout(() => URL.revokeObjectURL(link.href), 0);
}

// A WebM of a canvas at `rate` frames per s, from start() to stop().
export class VideoRecorder {
  constructor(canvas, rate) {
    const type = ['video/webm;codecs=vp9', 'video/webm;codecs=vp8', 'video/webm'].find((t) => MediaRecorder.isTypeSupported(t));
    this.recorder = new MediaRecorder(canvas.captureStream(rate), { mimeType: type });
    this.chunks = [];
    this.recorder.addEventListener('dataavailable', (event) => this.chunks.push(event.data));
  }

  // Resolves once the recorder runs.
  start() {
    return new Promise((resolve) => {
      this.recorder.addEventListener('start', resolve, { once: true });
      this.recorder.start();
    });
  }

  // Resolves with the video.
  stop() {
    return new Promise((resolve) => {
      this.recorder.addEventListener('stop', () => resolve(new Blob(this.chunks, { type: 'video/webm' })), { once: true });
      this.recorder.stop();
      for (const track of this.recorder.stream.getTracks()) track.stop();
    });
  }
}
