// The ghost of a candidate gait in the 3D view: its pen path, ZMP trace and centre-of-mass trace
// over one step, as POST /api/solve sends them (samples in the support-foot frame of a step on
// the right foot, axes parallel to the world's: physics.md), drawn as faint lines at the live
// robot's current support foot, mirrored in y when that is the left foot. The page draws the
// server's points as they are; it computes nothing of the gait.
import * as THREE from 'three';
import { colour, overlay } from './marks.js';

const MAX_POINTS = 256;  // samples per trace kept: a 1.2 s step at 60 Hz is 73, and `rate` may be higher
const LIFT = 0.0015;     // m above the ground: over the live marks' 1.2 mm, under nothing else

// One trace: a line on a preallocated buffer, so that an answer allocates nothing in three.js.
function makeTrace(hex) {
  const positions = new Float32Array(3 * MAX_POINTS);
  const attribute = new THREE.BufferAttribute(positions, 3);
  attribute.setUsage(THREE.DynamicDrawUsage);
  const geometry = new THREE.BufferGeometry().setAttribute('position', attribute);
  geometry.setDrawRange(0, 0);
  // Seen through the robot and the sole, as the live marks are: the ghost lies where the robot stands.
  const material = overlay(new THREE.LineBasicMaterial({ color: hex, opacity: 0.7, depthWrite: false }));
  const line = new THREE.Line(geometry, material);
  line.frustumCulled = false;  // its bounding sphere would have to be recomputed per answer
  line.renderOrder = 12;       // over the live marks it is compared with
  return line;
}

export class Ghost {
  constructor(model, robot) {
    this.robot = robot;
    this.sole = model.sole;
    this.group = new THREE.Group();
    this.group.name = 'ghost';
    this.group.visible = false;
    this.pen = makeTrace(colour.pen);
    this.zmp = makeTrace(colour.zmp);
    this.com = makeTrace(colour.com);
    this.group.add(this.pen, this.zmp, this.com);
    this.step = null;  // the step the ghost was placed for
    this.point = new THREE.Vector3();
  }

  // samples: POST /api/solve's `samples` ({zmp, com, pen}: one [x, y, z] per sample, m).
  show(samples) {
    this.fill(this.pen, samples.pen, (p) => p[2]);
    this.fill(this.zmp, samples.zmp, () => LIFT);
    this.fill(this.com, samples.com, () => LIFT);  // its ground projection, as the live ring shows it
    this.group.visible = true;
  }

  clear() {
    this.group.visible = false;
  }

  get shown() {
    return this.group.visible;
  }

  // What is drawn, for bopbop.preview(): per trace the points and the first of them (m, in the
  // ghost's frame), and where the ghost stands.
  state() {
    const trace = (line) => {
      const { array } = line.geometry.attributes.position;
      return { points: line.geometry.drawRange.count, first: [array[0], array[1], array[2]] };
    };
    return {
      shown: this.group.visible, pen: trace(this.pen), zmp: trace(this.zmp), com: trace(this.com),
      position: [this.group.position.x, this.group.position.y], mirrored: this.group.scale.y < 0,
    };
  }

  // height(p): the z to draw point p at (m).
  fill(line, points, height) {
    const attribute = line.geometry.attributes.position;
    const n = Math.min(points.length, MAX_POINTS);
    for (let i = 0; i < n; ++i) attribute.setXYZ(i, points[i][0], points[i][1], height(points[i]));
    attribute.needsUpdate = true;
    line.geometry.setDrawRange(0, n);
  }

  // frame: a `state` message. The ghost moves to the support foot when a step begins.
  follow(frame) {
    if (frame.step === this.step) return;
    this.step = frame.step;
    const foot = this.robot.link(this.robot.feet[frame.support_foot]);
    const [cx, cy, cz] = this.sole.centre;
    this.point.set(cx, cy, cz).applyQuaternion(foot.quaternion).add(foot.position);
    this.group.position.set(this.point.x, this.point.y, 0);
    this.group.scale.y = frame.support_foot === 'left' ? -1 : 1;  // a left step is the right one mirrored
  }
}
