// The pen at the top of the trunk over one step, seen from above (the paper's Figures 4 and 6):
// one small canvas per gait, side by side, all at the same scale so they compare by eye.
// Forward is drawn relative to the uniform advance L·t/T, the trunk's back-and-forth motion.

const SIZE = 190;  // CSS px per canvas
const MARGIN = 30;
const COLOUR = '#8a2be2';

// solution: POST /api/solve's answer. Returns [lateral, fore-aft] points in mm.
export function penPath(solution) {
  const { t, pen } = solution.samples;
  const T = solution.gait.step_period, L = solution.gait.step_length;
  return pen.map(([x, y], i) => [y * 1000, (x - L * (t[i] / T - 0.5)) * 1000]);
}

function niceStep(span) {
  const raw = span / 4, power = 10 ** Math.floor(Math.log10(raw));
  return [1, 2, 5, 10].map((m) => m * power).find((s) => s >= raw);
}

// paths: [{label, points}] with points from penPath().
export function drawPenPaths(container, paths) {
  let half = 1;  // mm: half the side of the square all paths fit in, about their own centres
  const centres = paths.map(({ points }) => {
    const xs = points.map((p) => p[0]), ys = points.map((p) => p[1]);
    const [x0, x1, y0, y1] = [Math.min(...xs), Math.max(...xs), Math.min(...ys), Math.max(...ys)];
    half = Math.max(half, (x1 - x0) / 2, (y1 - y0) / 2);
    return [(x0 + x1) / 2, (y0 + y1) / 2];
  });
  half *= 1.1;
  const step = niceStep(2 * half);
  const ratio = window.devicePixelRatio || 1;
  const figures = paths.map(({ label, points }, k) => {
    const canvas = document.createElement('canvas');
    canvas.width = canvas.height = SIZE * ratio;
    canvas.setAttribute('role', 'img');
    canvas.setAttribute('aria-label', `Pen path, ${label}`);
    const ctx = canvas.getContext('2d');
    ctx.scale(ratio, ratio);
    const [cx, cy] = centres[k];
    const scale = (SIZE - 2 * MARGIN) / (2 * half);
    // Seen from above with forward up: +y (left) is to the left of the picture.
    const px = (lateral) => SIZE / 2 - (lateral - cx) * scale;
    const py = (forward) => SIZE / 2 - (forward - cy) * scale;
    ctx.font = '10px system-ui, sans-serif';
    ctx.strokeStyle = '#e3e6ec';
    ctx.fillStyle = '#5d6678';
    for (let v = Math.ceil((cx - half) / step) * step; v <= cx + half; v += step) {
      ctx.beginPath();
      ctx.moveTo(px(v), MARGIN / 2);
      ctx.lineTo(px(v), SIZE - MARGIN);
      ctx.stroke();
      ctx.fillText(v.toFixed(0), px(v) - 8, SIZE - MARGIN + 12);
    }
    for (let v = Math.ceil((cy - half) / step) * step; v <= cy + half; v += step) {
      ctx.beginPath();
      ctx.moveTo(MARGIN, py(v));
      ctx.lineTo(SIZE - MARGIN / 2, py(v));
      ctx.stroke();
      ctx.fillText(v.toFixed(0), 12, py(v) + 3);
    }
    ctx.fillText('lateral y (mm)', SIZE / 2 - 30, SIZE - 2);
    ctx.save();
    ctx.translate(10, SIZE / 2 + 30);
    ctx.rotate(-Math.PI / 2);
    ctx.fillText('fore-aft (mm)', 0, 0);
    ctx.restore();
    ctx.strokeStyle = COLOUR;
    ctx.lineWidth = 1.5;
    ctx.beginPath();
    points.forEach(([lateral, forward], i) => (i ? ctx.lineTo : ctx.moveTo).call(ctx, px(lateral), py(forward)));
    ctx.stroke();
    ctx.fillStyle = COLOUR;
    ctx.beginPath();
    ctx.arc(px(points[0][0]), py(points[0][1]), 3, 0, 2 * Math.PI);  // where the step starts
    ctx.fill();
    const figure = document.createElement('figure');
    const caption = document.createElement('figcaption');
    caption.textContent = label;
    figure.append(canvas, caption);
    return figure;
  });
  container.replaceChildren(...figures);
}
