// The Drawer's virtual camera (paper, section 3.3): translated, rotated, zoomed, following the
// robot or keeping a static viewpoint. Every mode tracks the robot (its target follows the
// pelvis, smoothed), keeping the offset the person chose:
//   orbit   rotate, pan (the target moves off the robot by the pan) and zoom, around the robot.
//   follow  rotate and zoom.
//   side, front, top   fixed directions; zoom only.
// No camera goes below the ground. Reset view puts the mode's own framing back. The mode and each
// mode's view are saved to localStorage when they change, and restored.
import * as THREE from 'three';
import { OrbitControls } from 'three/addons/controls/OrbitControls.js';
import { load, save } from './settings.js';

const CAMERA_MODES = ['orbit', 'follow', 'side', 'front', 'top'];

const LOOK_HEIGHT = 0.42;  // m: about the robot's middle, which is what a person looks at
const SMOOTHING = 0.25;    // s: time constant of the tracking, so the lateral sway does not shake the view
const JUMP = 0.5;          // m: a larger move (reset, restart) is followed at once, not glided to
const ABOVE_GROUND = 0.03; // m: the lowest a camera or the orbit's target may go

// Offsets of the camera from the tracked point (m). Top looks down with forward up the screen;
// its tiny x keeps the orbit maths away from the pole.
const DEFAULT_OFFSETS = {
  follow: [0.9, -1.6, 0.55],
  side: [0, -1.9, 0.12],
  front: [1.9, 0, 0.12],
  top: [-0.002, 0, 2.3],
};
// Orbit's camera and target, from the tracked point (m).
const DEFAULT_ORBIT = { position: [0.6, -1.8, 0.48], target: [0, 0, 0] };

export class CameraRig {
  constructor(camera, domElement, onChange) {
    this.camera = camera;
    this.controls = new OrbitControls(camera, domElement);
    this.controls.enableDamping = true;
    this.controls.listenToKeyEvents(domElement);  // arrows pan while the 3D view has the focus
    this.controls.addEventListener('change', onChange);
    this.controls.addEventListener('end', () => this.persist());

    this.controls.maxPolarAngle = Math.PI / 2;  // never under the target's height, which is above the ground

    const saved = load('camera', {});
    this.offsets = { ...DEFAULT_OFFSETS, ...saved.offsets };
    this.orbit = { ...DEFAULT_ORBIT, ...saved.orbitAround };
    this.mode = CAMERA_MODES.includes(saved.mode) ? saved.mode : 'follow';
    this.listeners = [];

    this.robot = new THREE.Vector3();     // the tracked point, as last sent
    this.smoothed = new THREE.Vector3(0, 0, LOOK_HEIGHT);  // what the camera looks at
    this.next = new THREE.Vector3();
    this.delta = new THREE.Vector3();
    this.tracking = false;                // a first position has been seen
    this.lastUpdate = 0;
    this.apply(this.mode);
  }

  onModeChange(listener) {
    this.listeners.push(listener);
    listener(this.mode);
  }

  setMode(mode) {
    if (!CAMERA_MODES.includes(mode) || mode === this.mode) return;
    this.persist();
    this.apply(mode);
    this.persist();
    for (const listener of this.listeners) listener(mode);
  }

  nextMode() {
    this.setMode(CAMERA_MODES[(CAMERA_MODES.indexOf(this.mode) + 1) % CAMERA_MODES.length]);
  }

  // Back to the mode's own framing, as at first start.
  resetView() {
    if (this.mode === 'orbit') this.orbit = { ...DEFAULT_ORBIT };
    else this.offsets[this.mode] = DEFAULT_OFFSETS[this.mode];
    this.apply(this.mode);
    this.persist();
  }

  apply(mode) {
    this.mode = mode;
    const controls = this.controls;
    // A drag's momentum (damping) belongs to the view it was made in: spent on it at once here,
    // so that it does not turn the next one.
    controls.enableDamping = false;
    controls.update();
    controls.enableDamping = true;
    controls.enableRotate = mode === 'orbit' || mode === 'follow';
    controls.enablePan = mode === 'orbit';  // elsewhere the tracking owns the target
    const view = mode === 'orbit' ? this.orbit : { position: this.offsets[mode], target: [0, 0, 0] };
    controls.target.fromArray(view.target).add(this.smoothed);
    this.camera.position.fromArray(view.position).add(this.smoothed);
    controls.update();
  }

  // The robot's position (the pelvis, m, world) from a state frame.
  track(x, y) {
    this.robot.set(x, y, LOOK_HEIGHT);
    if (!this.tracking || this.robot.distanceTo(this.smoothed) > JUMP) {
      this.tracking = true;
      this.moveTarget(this.robot);
    }
  }

  // Per drawn frame: glide the target towards the robot, moving the camera by the same amount.
  update(now) {
    const dt = Math.min((now - this.lastUpdate) / 1000, 0.1);
    this.lastUpdate = now;
    if (this.tracking && dt > 0) {
      this.next.subVectors(this.robot, this.smoothed).multiplyScalar(1 - Math.exp(-dt / SMOOTHING));
      if (this.next.lengthSq() > 1e-12) this.moveTarget(this.next.add(this.smoothed));
    }
    this.controls.update();
    this.keepAboveGround();
  }

  // A pan can take the orbit's target, and so its camera, down through the floor: held above it.
  keepAboveGround() {
    const { target } = this.controls, position = this.camera.position;
    if (target.z >= ABOVE_GROUND && position.z >= ABOVE_GROUND) return;
    const lift = ABOVE_GROUND - Math.min(target.z, position.z);
    target.z += lift;
    position.z += lift;
    this.controls.update();
  }

  moveTarget(point) {
    this.delta.subVectors(point, this.smoothed);
    this.camera.position.add(this.delta);
    this.controls.target.add(this.delta);
    this.smoothed.copy(point);
  }

  // {mode, position, target} of the camera (m, world), for the page's diagnostic handle.
  view() {
    return { mode: this.mode, position: this.camera.position.toArray(), target: this.controls.target.toArray() };
  }

  persist() {
    const position = this.camera.position.toArray(), target = this.controls.target.toArray();
    const around = (v) => v.map((value, i) => value - this.smoothed.getComponent(i));
    if (this.mode === 'orbit') this.orbit = { position: around(position), target: around(target) };
    else this.offsets[this.mode] = position.map((v, i) => v - target[i]);
    save('camera', { mode: this.mode, orbitAround: this.orbit, offsets: this.offsets });
  }
}
