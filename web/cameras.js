// The Drawer's virtual camera (paper, section 3.3): translated, rotated, zoomed, following the
// robot or keeping a static viewpoint. Modes:
//   orbit   free: rotate, pan, zoom; stays where it is put.
//   follow  tracks the robot, keeping the offset the person chose by rotating and zooming.
//   side, front, top   fixed directions that track the robot; zoom only.
// The mode and each mode's view are saved to localStorage when they change, and restored.
import * as THREE from 'three';
import { OrbitControls } from 'three/addons/controls/OrbitControls.js';
import { load, save } from './settings.js';

const CAMERA_MODES = ['orbit', 'follow', 'side', 'front', 'top'];

const LOOK_HEIGHT = 0.42;  // m: about the robot's middle, which is what a person looks at
const SMOOTHING = 0.25;    // s: time constant of the tracking, so the lateral sway does not shake the view
const JUMP = 0.5;          // m: a larger move (reset, restart) is followed at once, not glided to

// Offsets of the camera from the tracked point (m). Top looks down with forward up the screen;
// its tiny x keeps the orbit maths away from the pole.
const DEFAULT_OFFSETS = {
  follow: [0.9, -1.6, 0.55],
  side: [0, -1.9, 0.12],
  front: [1.9, 0, 0.12],
  top: [-0.002, 0, 2.3],
};
const DEFAULT_ORBIT = { position: [0.6, -1.8, 0.9], target: [0, 0, LOOK_HEIGHT] };

export class CameraRig {
  constructor(camera, domElement, onChange) {
    this.camera = camera;
    this.controls = new OrbitControls(camera, domElement);
    this.controls.enableDamping = true;
    this.controls.listenToKeyEvents(domElement);  // arrows pan while the 3D view has the focus
    this.controls.addEventListener('change', onChange);
    this.controls.addEventListener('end', () => this.persist());

    const saved = load('camera', {});
    this.offsets = { ...DEFAULT_OFFSETS, ...saved.offsets };
    this.orbit = { ...DEFAULT_ORBIT, ...saved.orbit };
    this.mode = CAMERA_MODES.includes(saved.mode) ? saved.mode : 'follow';
    this.listeners = [];

    this.robot = new THREE.Vector3();     // the tracked point, as last sent
    this.smoothed = new THREE.Vector3();  // what the camera looks at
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

  apply(mode) {
    this.mode = mode;
    const controls = this.controls;
    controls.enableRotate = mode === 'orbit' || mode === 'follow';
    controls.enablePan = mode === 'orbit';  // elsewhere the tracking owns the target
    if (mode === 'orbit') {
      this.camera.position.fromArray(this.orbit.position);
      controls.target.fromArray(this.orbit.target);
    } else {
      controls.target.copy(this.smoothed);
      this.camera.position.fromArray(this.offsets[mode]).add(this.smoothed);
    }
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
    if (this.tracking && this.mode !== 'orbit' && dt > 0) {
      this.next.subVectors(this.robot, this.smoothed).multiplyScalar(1 - Math.exp(-dt / SMOOTHING));
      if (this.next.lengthSq() > 1e-12) this.moveTarget(this.next.add(this.smoothed));
    }
    this.controls.update();
  }

  moveTarget(point) {
    if (this.mode !== 'orbit') {
      this.delta.subVectors(point, this.controls.target);
      this.camera.position.add(this.delta);
      this.controls.target.add(this.delta);
    }
    this.smoothed.copy(point);
  }

  persist() {
    const position = this.camera.position.toArray(), target = this.controls.target.toArray();
    if (this.mode === 'orbit') this.orbit = { position, target };
    else this.offsets[this.mode] = position.map((v, i) => v - target[i]);
    save('camera', { mode: this.mode, orbit: this.orbit, offsets: this.offsets });
  }
}
