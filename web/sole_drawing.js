// A drawing of the support sole seen from above with the ZMP schedule's points on it, joined in
// order, beside the schedule table. A point drags with the pointer, or moves by the arrow keys
// when it has the focus (1 mm, 5 mm with Shift); each move goes to the table through onMove, and
// the table's numbers come back through show(), so the two never disagree. The drawing is in the
// schedule's frame (physics.md): x forward to the right, +y (inwards) up, in mm.
const SVG = 'http://www.w3.org/2000/svg';
const MARGIN = 6;        // mm of drawing around the sole
const STEP = 1, BIG_STEP = 5;  // mm per arrow key press, and with Shift
const KEYS = { ArrowLeft: [-1, 0], ArrowRight: [1, 0], ArrowUp: [0, 1], ArrowDown: [0, -1] };

function element(name, attributes = {}) {
  const node = document.createElementNS(SVG, name);
  for (const [key, value] of Object.entries(attributes)) node.setAttribute(key, String(value));
  return node;
}

const clamp = (v, limit) => Math.min(limit, Math.max(-limit, v));
// m, to a tenth of a millimetre: what a drag can place, and what the table then reads.
const metres = (mm) => Math.round(mm * 10) / 10000;

export class SoleDrawing {
  // svg: the <svg> element; sole: GET /api/model's sole (m); onMove(i, x, y): point i dragged to
  // (x, y) in m.
  constructor(svg, sole, onMove) {
    this.svg = svg;
    this.onMove = onMove;
    this.half = { x: (sole.length / 2) * 1000, y: (sole.width / 2) * 1000 };
    const { x: hx, y: hy } = this.half;
    svg.setAttribute('viewBox', `${-hx - MARGIN} ${-hy - MARGIN} ${2 * (hx + MARGIN)} ${2 * (hy + MARGIN)}`);
    svg.append(element('rect', { class: 'sole-outline', x: -hx, y: -hy, width: 2 * hx, height: 2 * hy, rx: 4 }));
    this.path = element('polyline', { class: 'sole-path' });
    svg.append(this.path);
    this.points = [];  // one <circle> per schedule row
    this.schedule = [];
    this.dragging = -1;
  }

  // schedule: the table's rows, {until, x, y} in m (a field not a number is null: its point is
  // not drawn). The points are kept while the row count stays, so a drag and the focus go on.
  show(schedule) {
    this.schedule = schedule;
    while (this.points.length > schedule.length) this.points.pop().remove();
    while (this.points.length < schedule.length) this.points.push(this.makePoint(this.points.length));
    const drawn = [];
    schedule.forEach(({ x, y }, i) => {
      const point = this.points[i];
      const ok = Number.isFinite(x) && Number.isFinite(y);
      point.setAttribute('visibility', ok ? 'visible' : 'hidden');
      if (!ok) return;
      point.setAttribute('cx', String(x * 1000));
      point.setAttribute('cy', String(-y * 1000));  // SVG's y points down; the schedule's +y is up
      point.setAttribute('aria-label', `ZMP row ${i + 1} point: x ${(x * 1000).toFixed(1)} mm, y ${(y * 1000).toFixed(1)} mm`);
      drawn.push(`${x * 1000},${-y * 1000}`);
    });
    this.path.setAttribute('points', drawn.join(' '));
  }

  makePoint(i) {
    const point = element('circle', { class: 'sole-point', r: 3.2, tabindex: 0, role: 'button', 'aria-roledescription': 'draggable point' });
    point.dataset.row = String(i);
    point.addEventListener('pointerdown', (event) => {
      event.preventDefault();
      point.focus();
      point.setPointerCapture(event.pointerId);
      this.dragging = i;
    });
    point.addEventListener('pointermove', (event) => {
      if (this.dragging === i) this.moveTo(i, this.toSole(event));
    });
    const stop = () => { this.dragging = -1; };
    point.addEventListener('pointerup', stop);
    point.addEventListener('pointercancel', stop);
    point.addEventListener('keydown', (event) => this.nudge(i, event));
    this.svg.append(point);
    return point;
  }

  // The pointer's position in the drawing's mm.
  toSole(event) {
    const at = new DOMPoint(event.clientX, event.clientY).matrixTransform(this.svg.getScreenCTM().inverse());
    return { x: at.x, y: -at.y };
  }

  nudge(i, event) {
    const [dx, dy] = KEYS[event.key] ?? [];
    const { x, y } = this.schedule[i] ?? {};
    if (dx === undefined || !Number.isFinite(x) || !Number.isFinite(y)) return;
    event.preventDefault();  // no page scroll, and no camera pan by the shortcuts
    const step = event.shiftKey ? BIG_STEP : STEP;
    this.moveTo(i, { x: x * 1000 + dx * step, y: y * 1000 + dy * step });
  }

  // at: mm in the drawing; kept on the sole, which is where the server takes ZMP points.
  moveTo(i, at) {
    this.onMove(i, metres(clamp(at.x, this.half.x)), metres(clamp(at.y, this.half.y)));
  }
}
