// One panel of a figure drawn with uPlot, in the shape of figures.json (docs/results.md, "The
// data for the web analysis view"): {title, x_label, y_label, y2_label, y2_range, markers,
// series: [{label, axis: 'y' | 'y2', dashed, points, x, y}]}. The paper's figures come in that
// shape from GET /api/figures; the analysis view's own sweep is put in it, so both are drawn here.
import uPlot from 'uplot';

const HEIGHT = 320;  // CSS px of the plotting area and its axes; the title and the legend add their lines
const LABEL_FONT = '600 11px system-ui, sans-serif';  // long axis labels (figures.json's) fit the height
const COLOURS = ['#2458c6', '#d9480f', '#0f9d58', '#8a2be2', '#c2255c', '#b86e00'];
const charts = new WeakMap();  // element -> what drawPanel put in it, to be replaced by the next

// uPlot draws every series against one ascending x. Series of figures.json are ascending in x (a
// sweep's grid, the pen moving forward); where their x differ, uPlot.join takes the union and
// leaves each series undefined at the others' points, which its lines span.
function sharedX(series) {
  return uPlot.join(series.map((s) => [s.x, s.y]));
}

// Dashed reference lines with their labels on an opaque box, as the PNGs have them: vertical
// lines at an x value, labelled from the bottom up (past the middle, leftwards); horizontal lines
// at a y2 value, labelled above the line at the left. The two kinds of label cannot meet.
function markerPlugin(markers) {
  return {
    hooks: {
      draw: (u) => {
        const { ctx, bbox } = u;
        const px = devicePixelRatio;
        ctx.save();
        ctx.font = `${11 * px}px system-ui, sans-serif`;
        ctx.textBaseline = 'bottom';
        let stacked = 0;  // vertical lines labelled so far
        for (const marker of markers) {
          const vertical = marker.axis === 'x';
          const at = u.valToPos(marker.value, marker.axis, true);
          ctx.strokeStyle = '#6b7280';
          ctx.setLineDash([3 * px, 3 * px]);
          ctx.beginPath();
          if (vertical) {
            ctx.moveTo(at, bbox.top);
            ctx.lineTo(at, bbox.top + bbox.height);
          } else {
            ctx.moveTo(bbox.left, at);
            ctx.lineTo(bbox.left + bbox.width, at);
          }
          ctx.stroke();
          const width = ctx.measureText(marker.label).width + 6 * px;
          const leftwards = vertical && at > bbox.left + bbox.width / 2;
          const x = vertical ? (leftwards ? at - width - 3 * px : at + 3 * px) : bbox.left + 3 * px;
          const y = vertical ? bbox.top + bbox.height - (3 + 16 * stacked++) * px : at - 2 * px;  // the box's bottom
          ctx.fillStyle = 'rgb(255 255 255 / 0.85)';
          ctx.fillRect(x, y - 15 * px, width, 15 * px);
          ctx.fillStyle = '#374151';
          ctx.fillText(marker.label, x + 3 * px, y - 2 * px);
        }
        ctx.restore();
      },
    },
  };
}

function options(panel, width) {
  const y2 = panel.series.some((s) => s.axis === 'y2');
  const aligned = panel.series.every((s) => s.x.length === panel.series[0].x.length
    && s.x.every((v, i) => v === panel.series[0].x[i]));
  return {
    title: panel.title || undefined,
    width,
    height: HEIGHT,
    scales: { x: { time: false }, y: {}, ...(y2 && { y2: panel.y2_range ? { range: panel.y2_range } : {} }) },
    series: [
      { label: panel.x_label },
      ...panel.series.map((s, i) => ({
        label: s.label,
        scale: s.axis,
        stroke: COLOURS[i % COLOURS.length],
        width: 2,
        ...(s.dashed && { dash: [6, 4] }),
        points: { show: s.points, size: 5 },
        spanGaps: true,
      })),
    ],
    axes: [
      { label: panel.x_label, labelFont: LABEL_FONT },
      { scale: 'y', label: panel.y_label, labelFont: LABEL_FONT },
      ...(y2 ? [{ scale: 'y2', label: panel.y2_label, labelFont: LABEL_FONT, side: 1, grid: { show: false } }] : []),
    ],
    // Values under the cursor only where every series has one there: a sweep's curves.
    legend: { live: aligned },
    plugins: [markerPlugin(panel.markers ?? [])],
  };
}

// Draws `panel` into `element`, replacing what was drawn there (nothing stays when it has no
// series), and keeps it as wide as the element.
export function drawPanel(element, panel) {
  charts.get(element)?.destroy();
  charts.delete(element);
  if (!panel.series.length) return;
  const plot = new uPlot(options(panel, Math.max(element.clientWidth, 200)), sharedX(panel.series), element);
  // uPlot draws the axis labels on the canvas: they are said in words too, for screen readers.
  const axes = [panel.y_label, panel.y2_label].filter(Boolean).join(' and ');
  plot.ctx.canvas.setAttribute('role', 'img');
  plot.ctx.canvas.setAttribute('aria-label', `${panel.title ? `${panel.title}: ` : ''}${axes} against ${panel.x_label}`);
  const observer = new ResizeObserver(() => {
    if (element.clientWidth > 0 && element.clientWidth !== plot.width) plot.setSize({ width: element.clientWidth, height: HEIGHT });
  });
  observer.observe(element);
  charts.set(element, {
    destroy() {
      observer.disconnect();
      plot.destroy();
    },
  });
}
