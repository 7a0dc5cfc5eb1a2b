// What is drawn on the ground besides the robot: footprints of past steps with the support foot
// marked, the ZMP and the ground projection of the centre of mass, the ZMP schedule drawn on the
// support sole, and the trail of the pen at the top of the trunk (the paper's Figures 4 and 6,
// live). Everything is made once and moved per frame; only a new ZMP schedule makes new objects.
import * as THREE from 'three';

const FOOTPRINTS = 16;     // past steps kept on the ground
const TRAIL_POINTS = 1800; // pen points kept: 30 s at 60 Hz
const LIFT = 0.0012;       // m above the ground, so the marks do not flicker with the floor

// Shared with the preview's ghost (ghost.js), which draws the same quantities of a candidate gait.
export const colour = { zmp: 0xe0332b, com: 0x1f6fe0, pen: 0x8a2be2, schedule: 0xe89a00, print: 0x6b7280, support: 0x1e8a4c };

// Marks on the sole must show through the foot that stands on them (and the preview's ghost with them).
export function overlay(material) {
  material.depthTest = false;
  material.transparent = true;
  return material;
}

export class GroundMarks {
  constructor(model, robot) {
    this.robot = robot;
    this.sole = model.sole;
    this.group = new THREE.Group();
    this.group.name = 'marks';
    this.scratch = { point: new THREE.Vector3(), euler: new THREE.Euler() };

    this.makeFootprints();
    this.makePoints();
    this.makeTrail();
    this.makeSchedule();

    this.step = null;
    this.stepStart = NaN;  // s: simulation time at which the current step began, once seen
    this.lastTime = -Infinity;
  }

  makeFootprints() {
    const { length, width } = this.sole;
    const fill = new THREE.PlaneGeometry(length, width);
    const edge = new THREE.EdgesGeometry(fill);
    this.printMaterial = new THREE.MeshBasicMaterial({ color: colour.print, transparent: true, opacity: 0.25 });
    this.printEdge = new THREE.LineBasicMaterial({ color: colour.print });
    this.supportPrintMaterial = new THREE.MeshBasicMaterial({ color: colour.support, transparent: true, opacity: 0.35 });
    this.supportEdge = new THREE.LineBasicMaterial({ color: colour.support });
    this.prints = [];
    for (let i = 0; i < FOOTPRINTS; ++i) {
      const print = new THREE.Group();
      print.add(new THREE.Mesh(fill, this.printMaterial), new THREE.LineSegments(edge, this.printEdge));
      print.visible = false;
      this.prints.push(print);
      this.group.add(print);
    }
    this.nextPrint = 0;
    this.currentPrint = null;
  }

  makePoints() {
    this.zmp = new THREE.Mesh(new THREE.CircleGeometry(0.009, 20), overlay(new THREE.MeshBasicMaterial({ color: colour.zmp })));
    this.comFoot = new THREE.Mesh(new THREE.RingGeometry(0.008, 0.013, 24), overlay(new THREE.MeshBasicMaterial({ color: colour.com })));
    // A plumb line from the centre of mass down to its projection.
    // Its dash distances are kept by hand: Line.computeLineDistances() would allocate per frame.
    const plumbGeometry = new THREE.BufferGeometry()
      .setAttribute('position', new THREE.BufferAttribute(new Float32Array(6), 3))
      .setAttribute('lineDistance', new THREE.BufferAttribute(new Float32Array(2), 1));
    this.plumb = new THREE.Line(plumbGeometry, new THREE.LineDashedMaterial({ color: colour.com, dashSize: 0.02, gapSize: 0.012 }));
    this.plumb.frustumCulled = false;
    this.zmp.renderOrder = this.comFoot.renderOrder = 10;
    this.group.add(this.zmp, this.comFoot, this.plumb);
  }

  makeTrail() {
    this.trailPositions = new Float32Array(3 * TRAIL_POINTS);
    const attribute = new THREE.BufferAttribute(this.trailPositions, 3);
    attribute.setUsage(THREE.DynamicDrawUsage);
    const geometry = new THREE.BufferGeometry().setAttribute('position', attribute);
    geometry.setDrawRange(0, 0);
    this.trail = new THREE.Line(geometry, new THREE.LineBasicMaterial({ color: colour.pen }));
    this.trail.frustumCulled = false;  // its bounding sphere would have to be recomputed per frame
    this.trailCount = 0;
    this.penTip = new THREE.Mesh(new THREE.SphereGeometry(0.008, 12, 8), new THREE.MeshBasicMaterial({ color: colour.pen }));
    this.group.add(this.trail, this.penTip);
  }

  makeSchedule() {
    // Follows the support foot's link frame; the schedule sits at the sole centre, y mirrored for
    // the left foot because the schedule's +y points inwards (api.md, engine/gait.hpp).
    this.soleFrame = new THREE.Group();
    this.schedule = new THREE.Group();
    const [cx, cy, cz] = this.sole.centre;
    this.schedule.position.set(cx, cy, cz + LIFT);
    this.soleFrame.add(this.schedule);
    this.soleFrame.visible = false;
    this.scheduleMaterial = overlay(new THREE.MeshBasicMaterial({ color: colour.schedule }));
    this.scheduleLine = overlay(new THREE.LineBasicMaterial({ color: colour.schedule }));
    this.scheduleMarker = new THREE.PlaneGeometry(0.007, 0.007);
    this.segments = [];  // {until, marker}
    this.group.add(this.soleFrame);
  }

  // A new schedule (the gait being walked changed): rebuild the few marker meshes.
  setSchedule(schedule, period) {
    this.period = period;
    for (const child of [...this.schedule.children]) {
      this.schedule.remove(child);
      if (child.isLine) child.geometry.dispose();
    }
    this.segments = schedule.map(({ until, x, y }) => {
      const marker = new THREE.Mesh(this.scheduleMarker, this.scheduleMaterial);
      marker.position.set(x, y, 0);
      marker.renderOrder = 11;
      this.schedule.add(marker);
      return { until, marker };
    });
    const points = schedule.map(({ x, y }) => new THREE.Vector3(x, y, 0));
    const path = new THREE.Line(new THREE.BufferGeometry().setFromPoints(points), this.scheduleLine);
    path.renderOrder = 11;
    this.schedule.add(path);
    this.activeSegment = -1;
  }

  // Walk restarted (reset, or a new server): the old marks belong to another walk.
  clear() {
    for (const print of this.prints) print.visible = false;
    this.nextPrint = 0;
    this.currentPrint = null;
    this.trailCount = 0;
    this.trail.geometry.setDrawRange(0, 0);
    this.step = null;
    this.stepStart = NaN;
    this.lastTime = -Infinity;
  }

  apply(frame) {
    if (frame.time < this.lastTime) this.clear();
    this.lastTime = frame.time;
    const footName = this.robot.feet[frame.support_foot];
    const foot = this.robot.link(footName);
    if (frame.step !== this.step) {
      if (this.step !== null) this.stepStart = frame.time;
      this.step = frame.step;
      this.placeFootprint(foot);
    }
    this.placeSole(foot, frame.support_foot);
    this.placePoints(frame);
    this.extendTrail(frame.pen);
  }

  placeFootprint(foot) {
    if (this.currentPrint) this.paint(this.currentPrint, this.printMaterial, this.printEdge);
    const print = this.prints[this.nextPrint];
    this.nextPrint = (this.nextPrint + 1) % FOOTPRINTS;
    const { point, euler } = this.scratch;
    const [cx, cy, cz] = this.sole.centre;
    foot.localToWorld(point.set(cx, cy, cz));
    euler.setFromQuaternion(foot.quaternion, 'ZYX');
    print.position.set(point.x, point.y, LIFT * 0.5);
    print.rotation.set(0, 0, euler.z);
    print.visible = true;
    this.paint(print, this.supportPrintMaterial, this.supportEdge);
    this.currentPrint = print;
  }

  paint(print, fill, edge) {
    print.children[0].material = fill;
    print.children[1].material = edge;
  }

  placeSole(foot, side) {
    this.soleFrame.position.copy(foot.position);
    this.soleFrame.quaternion.copy(foot.quaternion);
    this.schedule.scale.y = side === 'left' ? -1 : 1;
    this.soleFrame.visible = this.segments.length > 0;
    this.highlightSegment(this.lastTime);
  }

  // The segment in force is drawn larger; the phase is known once a step boundary has been seen.
  highlightSegment(time) {
    let active = -1;
    if (Number.isFinite(this.stepStart) && this.period > 0) {
      const phase = (time - this.stepStart) / this.period;
      for (let i = 0; i < this.segments.length && active < 0; ++i) if (phase < this.segments[i].until) active = i;
    }
    if (active === this.activeSegment) return;
    for (let i = 0; i < this.segments.length; ++i) this.segments[i].marker.scale.setScalar(i === active ? 1.8 : 1);
    this.activeSegment = active;
  }

  placePoints(frame) {
    const [zx, zy] = frame.zmp, [cx, cy, cz] = frame.com;
    this.zmp.position.set(zx, zy, LIFT);
    this.comFoot.position.set(cx, cy, LIFT);
    const plumb = this.plumb.geometry.attributes.position;
    plumb.setXYZ(0, cx, cy, cz);
    plumb.setXYZ(1, cx, cy, 0);
    plumb.needsUpdate = true;
    const distance = this.plumb.geometry.attributes.lineDistance;
    distance.setX(1, cz);
    distance.needsUpdate = true;
  }

  extendTrail(pen) {
    const positions = this.trailPositions;
    const attribute = this.trail.geometry.attributes.position;
    if (this.trailCount === TRAIL_POINTS) {
      // Full: drop the oldest half at once, so that copying is rare rather than per frame.
      const keep = TRAIL_POINTS / 2;
      positions.copyWithin(0, 3 * keep);
      this.trailCount = keep;
      attribute.clearUpdateRanges();
      attribute.addUpdateRange(0, 3 * keep);
    }
    const i = 3 * this.trailCount;
    positions[i] = pen[0];
    positions[i + 1] = pen[1];
    positions[i + 2] = pen[2];
    attribute.addUpdateRange(i, 3);
    attribute.needsUpdate = true;
    this.trailCount += 1;
    this.trail.geometry.setDrawRange(0, this.trailCount);
    this.penTip.position.set(pen[0], pen[1], pen[2]);
  }
}
