// The scene and its renderer, in the three.js examples' shape: init() builds, onWindowResize()
// follows the layout, animate() draws. Nothing is drawn unless something changed (a state frame,
// a camera move, a resize): the page should not keep a laptop's fan on while the robot is paused.
import * as THREE from 'three';

// The server's world is x forward, y left, z up (api.md): make z up for every object and camera
// before any is made, rather than rotating the robot into three's y-up convention.
THREE.Object3D.DEFAULT_UP.set(0, 0, 1);

const GRID_CELL = 0.2;  // m: a step of the reference gait is about one cell
const GRID_CELLS = 60;

export class Viewer {
  constructor(canvas) {
    this.canvas = canvas;
    this.beforeRender = [];  // (now) => void, run in order before each draw
    this.afterRender = [];   // (now, ms the draw took) => void
    this.dirty = true;
    this.started = false;
    this.animate = this.animate.bind(this);
  }

  init() {
    this.renderer = new THREE.WebGLRenderer({ canvas: this.canvas, antialias: true });
    this.renderer.setPixelRatio(Math.min(window.devicePixelRatio, 2));

    this.scene = new THREE.Scene();
    this.scene.background = new THREE.Color(0xdfe6ee);
    this.scene.fog = new THREE.Fog(0xdfe6ee, 6, 14);

    this.camera = new THREE.PerspectiveCamera(40, 1, 0.02, 50);
    this.camera.position.set(0.6, -1.8, 0.9);

    this.scene.add(new THREE.HemisphereLight(0xffffff, 0x8d8d8d, 2.2));
    const sun = new THREE.DirectionalLight(0xffffff, 1.6);
    sun.position.set(1.5, -2, 4);
    this.scene.add(sun);

    // The ground moves with the robot by whole cells, so it looks still and never ends.
    this.ground = new THREE.Group();
    const grid = new THREE.GridHelper(GRID_CELL * GRID_CELLS, GRID_CELLS, 0x7d8796, 0xb3bac6);
    grid.rotation.x = Math.PI / 2;  // GridHelper lies in three's xz plane; ours is xy
    const floor = new THREE.Mesh(new THREE.PlaneGeometry(GRID_CELL * GRID_CELLS, GRID_CELL * GRID_CELLS),
      new THREE.MeshLambertMaterial({ color: 0xeef1f4 }));
    floor.position.z = -0.0005;  // under the grid lines and the marks
    this.ground.add(floor, grid);
    this.scene.add(this.ground);

    window.addEventListener('resize', () => this.onWindowResize());
    // The canvas sits in a grid cell that also changes size without the window doing so.
    new ResizeObserver(() => this.onWindowResize()).observe(this.canvas.parentElement);
    this.onWindowResize();
  }

  onWindowResize() {
    const { clientWidth: width, clientHeight: height } = this.canvas.parentElement;
    if (width === 0 || height === 0) return;  // hidden (the analysis view): keep the last size
    this.camera.aspect = width / height;
    this.camera.updateProjectionMatrix();
    this.renderer.setSize(width, height, false);  // false: CSS sizes the canvas, not inline styles
    this.requestRender();
  }

  // Keeps the grid under the robot: `x`, `y` the point to centre on (m).
  centreGround(x, y) {
    const gx = Math.round(x / GRID_CELL) * GRID_CELL, gy = Math.round(y / GRID_CELL) * GRID_CELL;
    if (gx !== this.ground.position.x || gy !== this.ground.position.y) this.ground.position.set(gx, gy, 0);
  }

  // Shader programs are compiled and linked while the page waits for its first frame, in the
  // GPU process, rather than during the first draw.
  prepare() {
    return this.renderer.compileAsync(this.scene, this.camera);
  }

  // A PNG of the view as it is now. The drawing buffer is not kept after it is shown
  // (preserveDrawingBuffer costs every frame), so the view is drawn again in the same task as
  // the canvas is read.
  capture() {
    this.renderer.render(this.scene, this.camera);
    return new Promise((resolve, reject) => {
      this.canvas.toBlob((blob) => (blob ? resolve(blob) : reject(new Error('the 3D view could not be read as a PNG'))), 'image/png');
    });
  }

  requestRender() {
    this.dirty = true;
  }

  start() {
    this.started = true;
    requestAnimationFrame(this.animate);
  }

  animate(now) {
    requestAnimationFrame(this.animate);
    for (const hook of this.beforeRender) hook(now);
    if (!this.dirty || this.canvas.clientWidth === 0) return;
    this.dirty = false;
    const begin = performance.now();
    this.renderer.render(this.scene, this.camera);
    const cost = performance.now() - begin;
    for (const hook of this.afterRender) hook(now, cost);
  }
}
