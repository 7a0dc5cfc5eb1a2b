// The page's frame history (web/history.js) in Node.js, without a browser or a server: frames
// read back as they were pushed, the ring drops the oldest, repeats of a still robot are not
// kept, and the marks it makes and is given stay with their frames.
import assert from 'node:assert/strict';
import { describe, test } from 'node:test';
import { FrameHistory, PARTS } from '../../web/history.js';

const model = { links: [{ name: 'pelvis' }, { name: 'trunk' }], joints: [{ name: 'right_knee_pitch' }, { name: 'left_knee_pitch' }] };

// A state frame (api.md) whose numbers all follow from `i`.
function frame(i, { time = i / 60, step = Math.floor(i / 30), walk = 'walking', paused = false, push = [0, 0, 0] } = {}) {
  const joints = (k) => ({ right_knee_pitch: i + k, left_knee_pitch: -i - k });
  return {
    type: 'state', index: i, time, step, support_foot: step % 2 ? 'left' : 'right', paused, speed: 1, walk, tipping: walk !== 'walking',
    q: joints(0.1), qd: joints(0.2), torque: joints(0.3), joint_power: joints(0.4),
    links: {
      pelvis: { position: [i, 0.05, 0.5], orientation: [1, 0, i * 1e-3, 0] },
      trunk: { position: [i, 0.05, 0.7], orientation: [0.5, 0.5, 0.5, 0.5] },
    },
    zmp: [i, 1, 0], com: [i, 2, 0.6], pen: [i, 3, 0.9], push, power: 2 * i,
  };
}

describe('FrameHistory', () => {
  test('frameAt gives back each field of the frames pushed, the oldest first', () => {
    const history = new FrameHistory(model, 100);
    for (let i = 0; i < 10; ++i) history.push(frame(i));
    assert.equal(history.length, 10);
    for (let i = 0; i < 10; ++i) assert.deepEqual(history.frameAt(i), frame(i));
    assert.equal(history.frameAt(0), history.frameAt(1), 'one object, reused');
  });

  test('the ring keeps the newest `capacity` frames', () => {
    const history = new FrameHistory(model, 8);
    for (let i = 0; i < 21; ++i) history.push(frame(i));
    assert.equal(history.length, 8);
    assert.equal(history.first, 13);
    assert.deepEqual(history.frameAt(0), frame(13));
    assert.deepEqual(history.frameAt(7), frame(20));
  });

  test('PARTS.POINTS reads neither the poses nor the joints', () => {
    const history = new FrameHistory(model, 8);
    for (let i = 0; i < 3; ++i) history.push(frame(i));
    history.frameAt(0);
    const points = history.frameAt(2, PARTS.POINTS);
    assert.deepEqual([points.time, points.pen, points.links.pelvis.position[0], points.q.right_knee_pitch], [2 / 60, [2, 3, 0.9], 0, 0.1]);
  });

  test('a still robot (paused, or lying) is kept once, and again when it changes', () => {
    const history = new FrameHistory(model, 100);
    history.push(frame(0));
    for (let i = 0; i < 5; ++i) history.push(frame(1, { paused: true, time: 1 / 60 }));
    history.push(frame(1, { time: 1 / 60 }));
    assert.equal(history.length, 3);
  });

  test('steps, pushes, resets and falls are marked by push(frame), other marks at the newest frame', () => {
    const history = new FrameHistory(model, 1000);
    for (let i = 0; i < 36; ++i) history.push(frame(i));
    for (let i = 36; i < 39; ++i) history.push(frame(i, { push: [0, 10, 0] }));  // one push, over three frames
    history.push(frame(39));
    history.mark(history.timeAt(39), 'gait', 'gait 0.6 s, 0.204 m');
    history.push(frame(40, { walk: 'falling' }));
    history.push(frame(0));
    const marks = [];
    history.forEachMark(({ kind, label }, index) => marks.push([kind, index, label]));
    assert.deepEqual(marks.map(([kind, index]) => [kind, index]), [['step', 30], ['push', 36], ['gait', 39], ['fall', 40], ['reset', 41]]);
    assert.equal(marks[1][2], 'push [0, 10, 0] N');
    assert.equal(history.walkStart(41), 41);
    assert.equal(history.walkStart(40), 0);
    assert.equal(history.indexBefore(40, 0.5), 30);
  });

  test('marks go with the frames pushed out', () => {
    const history = new FrameHistory(model, 20);
    for (let i = 0; i < 100; ++i) history.push(frame(i));
    const marks = [];
    history.forEachMark(({ kind }, index) => marks.push([kind, index]));
    assert.deepEqual(marks, [['step', 10]]);  // the step of frame 90
  });
});
