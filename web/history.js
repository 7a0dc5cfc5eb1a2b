// The frames the page has received, for the timeline: a ring of preallocated typed arrays, one
// per group of a `state` frame's fields (docs/api.md), and the marks of what happened in them
// (step boundaries, gait changes, pushes, resets, falls). Pushing a frame stores numbers and
// allocates nothing; frameAt() fills one reused object shaped like a `state` frame, so that the
// robot, the ground marks, the plots and the HUD draw a frame of the past as they draw a live one.
// The replay of a recording builds one the same way: new FrameHistory(model, capacity), push()
// per frame and mark() per event, in the order they happened.

const SUPPORT = ['right', 'left'];
const WALK = ['walking', 'falling', 'fallen'];
const POSE = 7;      // numbers per link: x, y, z (m), then w, x, y, z of the unit quaternion
const MARKS = 1024;  // marks kept: a step every 0.3 s or more is 400 in 120 s
export const JOINT_FIELDS = ['q', 'qd', 'torque', 'joint_power'];  // by joint name, in this order
// What frameAt() fills besides the time, step, states, power and points: the links' poses, the
// joints' values. Redrawing the ground marks over many frames needs neither for most of them.
export const PARTS = { POSES: 1, JOINTS: 2, ALL: 3, POINTS: 0 };

export class FrameHistory {
  // model: GET /api/model (its links and joints name the frames' fields); capacity: frames kept,
  // the oldest pushed out first.
  constructor(model, capacity) {
    this.capacity = capacity;
    this.linkNames = model.links.map((link) => link.name);
    this.jointNames = model.joints.map((joint) => joint.name);
    const column = (width) => new Float64Array(width * capacity);
    this.time = column(1);     // s, simulated
    this.index = column(1);    // the frame's index since the start or the last reset
    this.step = column(1);
    this.flags = column(5);    // support foot, walk state (indices of SUPPORT, WALK), paused, tipping, speed
    this.power = column(1);    // W
    this.points = column(12);  // zmp, com, pen (m), push (N)
    this.poses = column(POSE * this.linkNames.length);
    this.joints = JOINT_FIELDS.map(() => column(this.jointNames.length));
    this.pushed = 0;           // frames pushed since made; frame `serial` is the pushed-th
    this.markRing = Array.from({ length: MARKS }, () => ({ time: NaN, kind: '', label: '', serial: -1 }));
    this.marked = 0;           // marks made since made
    this.frame = this.scratchFrame();
  }

  // Frames held: index 0 is the oldest, length - 1 the newest.
  get length() {
    return Math.min(this.pushed, this.capacity);
  }

  // The serial number (count since made) of the frame at index 0: frames pushed out before it.
  get first() {
    return this.pushed - this.length;
  }

  scratchFrame() {
    const byName = (names, make) => Object.fromEntries(names.map((name) => [name, make()]));
    return {
      type: 'state', index: 0, time: 0, step: 0, support_foot: 'right', paused: false, speed: 1, walk: 'walking', tipping: false,
      ...Object.fromEntries(JOINT_FIELDS.map((field) => [field, byName(this.jointNames, () => 0)])),
      links: byName(this.linkNames, () => ({ position: [0, 0, 0], orientation: [1, 0, 0, 0] })),
      zmp: [0, 0, 0], com: [0, 0, 0], pen: [0, 0, 0], push: [0, 0, 0], power: 0,
    };
  }

  // frame: a `state` message. A frame that shows nothing new (paused or lying: the same time,
  // state and speed as the last) is not kept, so that 120 s of history are 120 s of walking.
  push(frame) {
    if (this.pushed > 0 && this.repeats(frame)) return;
    const previous = this.pushed > 0 ? this.pushed - 1 : -1;
    const slot = this.pushed % this.capacity;
    this.pushed += 1;
    this.store(slot, frame);
    this.markChanges(previous, slot, frame);
  }

  repeats(frame) {
    const last = (this.pushed - 1) % this.capacity, flags = 5 * last;
    return frame.time === this.time[last] && WALK[this.flags[flags + 1]] === frame.walk
      && Boolean(this.flags[flags + 2]) === frame.paused && this.flags[flags + 4] === frame.speed;
  }

  store(slot, frame) {
    this.time[slot] = frame.time;
    this.index[slot] = frame.index;
    this.step[slot] = frame.step;
    const flags = 5 * slot;
    this.flags[flags] = SUPPORT.indexOf(frame.support_foot);
    this.flags[flags + 1] = WALK.indexOf(frame.walk);
    this.flags[flags + 2] = frame.paused ? 1 : 0;
    this.flags[flags + 3] = frame.tipping ? 1 : 0;
    this.flags[flags + 4] = frame.speed;
    this.power[slot] = frame.power ?? NaN;  // null: not finite (api.md)
    storeVector(this.points, 12 * slot, frame.zmp, 3);
    storeVector(this.points, 12 * slot + 3, frame.com, 3);
    storeVector(this.points, 12 * slot + 6, frame.pen, 3);
    storeVector(this.points, 12 * slot + 9, frame.push, 3);
    this.storePoses(slot, frame.links);
    this.storeJoints(slot, frame);
  }

  storePoses(slot, links) {
    for (let l = 0; l < this.linkNames.length; ++l) {
      const pose = links[this.linkNames[l]], at = POSE * (slot * this.linkNames.length + l);
      storeVector(this.poses, at, pose?.position, 3);
      storeVector(this.poses, at + 3, pose?.orientation, 4);
    }
  }

  storeJoints(slot, frame) {
    const count = this.jointNames.length;
    for (let f = 0; f < JOINT_FIELDS.length; ++f) {
      const values = frame[JOINT_FIELDS[f]], column = this.joints[f];
      for (let j = 0; j < count; ++j) column[slot * count + j] = values?.[this.jointNames[j]] ?? NaN;
    }
  }

  // What a frame tells by differing from the one before: a step boundary, a reset (the time
  // going back), a push starting (whoever made it), the walk's fall.
  markChanges(previous, slot, frame) {
    if (previous < 0) return;
    const before = previous % this.capacity;
    if (frame.time < this.time[before]) this.mark(frame.time, 'reset', 'reset');
    else if (frame.step !== this.step[before]) this.mark(frame.time, 'step', `step ${frame.step} (${frame.support_foot})`);
    if (pushing(this.points, 12 * slot + 9) && !pushing(this.points, 12 * before + 9)) {
      this.mark(frame.time, 'push', `push [${frame.push.map((f) => Number(f.toFixed(1))).join(', ')}] N`);
    }
    if (frame.walk === 'falling' && this.flags[5 * before + 1] === 0) this.mark(frame.time, 'fall', 'falling');
  }

  // An event at simulated `time` (s): kind 'step' | 'gait' | 'push' | 'reset' | 'fall', and its
  // label. It belongs to the newest frame pushed: mark in the order things happened.
  mark(time, kind, label) {
    const mark = this.markRing[this.marked % MARKS];
    this.marked += 1;
    mark.time = time;
    mark.kind = kind;
    mark.label = label;
    mark.serial = this.pushed - 1;
  }

  // Calls visit(mark, index) for each mark of a frame still held, oldest first; index: the frame's.
  forEachMark(visit) {
    for (let m = Math.max(0, this.marked - MARKS); m < this.marked; ++m) {
      const mark = this.markRing[m % MARKS];
      if (mark.serial >= this.first) visit(mark, mark.serial - this.first);
    }
  }

  // The simulated time of the frame at `index` (0: the oldest held).
  timeAt(index) {
    return this.time[this.slot(index)];
  }

  stepAt(index) {
    return this.step[this.slot(index)];
  }

  slot(index) {
    return (this.first + index) % this.capacity;
  }

  // The index of the newest frame at or before `index` whose time is `time` or earlier, within
  // the walk `index` is in (no reset between); the walk's first frame if none.
  indexBefore(index, time) {
    let i = index;
    while (i > 0 && this.timeAt(i) > time && this.timeAt(i - 1) <= this.timeAt(i)) i -= 1;
    return i;
  }

  // The index of the first frame of the walk `index` is in: the frame after the last reset.
  walkStart(index) {
    let i = index;
    while (i > 0 && this.timeAt(i - 1) <= this.timeAt(i)) i -= 1;
    return i;
  }

  // The frame at `index` (0: the oldest held), shaped like a `state` message. The object is
  // reused: the next call overwrites it. `parts` (PARTS) leaves out the poses or the joints'
  // values, which then hold those of an earlier call.
  frameAt(index, parts = PARTS.ALL) {
    const slot = this.slot(index), frame = this.frame, flags = 5 * slot;
    frame.time = this.time[slot];
    frame.index = this.index[slot];
    frame.step = this.step[slot];
    frame.support_foot = SUPPORT[this.flags[flags]];
    frame.walk = WALK[this.flags[flags + 1]];
    frame.paused = this.flags[flags + 2] === 1;
    frame.tipping = this.flags[flags + 3] === 1;
    frame.speed = this.flags[flags + 4];
    frame.power = this.power[slot];
    loadVector(frame.zmp, this.points, 12 * slot, 3);
    loadVector(frame.com, this.points, 12 * slot + 3, 3);
    loadVector(frame.pen, this.points, 12 * slot + 6, 3);
    loadVector(frame.push, this.points, 12 * slot + 9, 3);
    if (parts & PARTS.POSES) this.loadPoses(slot, frame.links);
    if (parts & PARTS.JOINTS) this.loadJoints(slot, frame);
    return frame;
  }

  loadPoses(slot, links) {
    for (let l = 0; l < this.linkNames.length; ++l) {
      const pose = links[this.linkNames[l]], at = POSE * (slot * this.linkNames.length + l);
      loadVector(pose.position, this.poses, at, 3);
      loadVector(pose.orientation, this.poses, at + 3, 4);
    }
  }

  loadJoints(slot, frame) {
    const count = this.jointNames.length;
    for (let f = 0; f < JOINT_FIELDS.length; ++f) {
      const values = frame[JOINT_FIELDS[f]], column = this.joints[f];
      for (let j = 0; j < count; ++j) values[this.jointNames[j]] = column[slot * count + j];
    }
  }

  // Forgets every frame and mark (a restarted server's walk is another one).
  clear() {
    this.pushed = 0;
    this.marked = 0;
  }
}

// Copies `count` numbers of `values` (null, or missing: NaN) into `column` from `at`.
function storeVector(column, at, values, count) {
  for (let i = 0; i < count; ++i) column[at + i] = values?.[i] ?? NaN;
}

function loadVector(values, column, at, count) {
  for (let i = 0; i < count; ++i) values[i] = column[at + i];
}

// Whether the push stored at `at` (3 numbers, N) acts; NaN (a frame without one) does not.
function pushing(points, at) {
  return Math.abs(points[at]) > 0 || Math.abs(points[at + 1]) > 0 || Math.abs(points[at + 2]) > 0;
}
