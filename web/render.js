// Drawing the map canvas: the grid image, the trace, the paths, the previews and the markers.

import { drawCompare } from './compare.js';
import { canvas, ctx, mapCtx, mapImage, traceImage } from './dom.js';
import { colour } from './palette.js';
import { drawBand, drawCellDots, drawCellPath, drawFloatPath, drawHorizonEnd, drawTrajectory, tracePolyline } from './paths.js';
import { tebStage } from './feasibility.js';
import { api, app, pending, state, timeline, view } from './state.js';
import { drawRecentScans, traceEvents, updateTraceImage } from './timeline.js';

export function renderMapImage() {
  const ptr = app.session.renderRgba();
  const len = app.session.rgbaLen();
  const pixels = new Uint8ClampedArray(app.wasm.memory.buffer, ptr, len);
  mapCtx.putImageData(new ImageData(pixels, app.session.width, app.session.height), 0, 0);
}

export function draw() {
  const W = canvas.width, H = canvas.height;
  ctx.setTransform(1, 0, 0, 1, 0, 0);
  ctx.clearRect(0, 0, W, H);
  if (!app.session) return;
  ctx.setTransform(view.dpr, 0, 0, view.dpr, 0, 0);
  ctx.imageSmoothingEnabled = false;
  const s = view.scale;
  const mw = app.session.width * s, mh = app.session.height * s;
  ctx.drawImage(mapImage, view.ox, view.oy, mw, mh);
  if (state.layers.explored && state.trace.length) {
    updateTraceImage();
    ctx.drawImage(traceImage, view.ox, view.oy, mw, mh);
  }
  if (state.layers.explored && state.trace.length) drawRecentScans();
  if (s >= 12) drawGridLines();
  ctx.strokeStyle = colour('border');
  ctx.lineWidth = 1;
  ctx.strokeRect(view.ox - 0.5, view.oy - 0.5, mw + 1, mh + 1);

  const done = timeline.step >= timeline.total;
  api.drawn.teb = 'none';
  if (state.layers.search) {
    const revealed = Math.max(0, timeline.step - traceEvents());
    drawCellPath(state.paths.search, colour('search'), revealed);
  }
  const pathShown = timeline.step >= traceEvents() + state.paths.search.length / 2;
  if (state.layers.pruned && pathShown && state.paths.pruned?.length) {
    // Fractional cells: corner pulling moves the bends off the cell centres.
    drawCellPath(state.paths.pruned, colour('pruned'), Infinity, 0.22, 0);
    drawCellDots(state.paths.pruned, colour('pruned'), false, 0);
  }
  if (state.layers.pruned && pathShown && state.result?.algorithm === 'jps' && state.paths.waypoints?.length) {
    drawCellDots(state.paths.waypoints, colour('pruned'), true);
  }
  if (state.layers.spline && pathShown && state.paths.spline?.length) drawFloatPath(state.paths.spline, colour('spline'));
  if (state.layers.teb) {
    const into = timeline.step - traceEvents() - state.paths.search.length / 2;
    const hist = state.tebHistory || [];
    if (into > 0 && into <= hist.length && !done) drawBand(hist[into - 1]);
    else if (done && state.paths.teb?.length) {
      const feasible = tebStage()?.feasible !== false;
      drawTrajectory(state.paths.teb, feasible);
      api.drawn.teb = feasible ? 'feasible' : 'infeasible';
      // A band that ends at the horizon says so where it ends, not only in the table.
      if (tebStage()?.partial) drawHorizonEnd(state.paths.teb, state.settings?.stages?.teb_horizon_m);
    }
  }
  drawCompare(); // plan B of compare mode, dashed over plan A
  if (app.drag?.kind === 'rect' || state.rectAnchor) drawRectPreview();
  if (app.drag?.kind === 'stroke' && !pending.strokePainted) drawStrokePreview();
  drawMarkers();
}

/** A stroke not painted into the core yet (big maps paint on release): a line as wide as the
 *  brush's disc, in the obstacle or the free colour. */
function drawStrokePreview() {
  const p = pending.stroke;
  if (p.length < 2) return;
  const s = view.scale;
  ctx.save();
  ctx.strokeStyle = ctx.fillStyle = colour(pending.strokeBlocked ? 'obstacle' : 'free');
  ctx.lineWidth = Math.max(1, (2 * state.brush + 1) * s);
  ctx.lineCap = ctx.lineJoin = 'round';
  ctx.beginPath();
  tracePolyline(p.length / 2, (i) => [view.ox + (p[2 * i] + 0.5) * s, view.oy + (p[2 * i + 1] + 0.5) * s]);
  if (p.length === 2) ctx.lineTo(view.ox + (p[0] + 0.5) * s + 0.01, view.oy + (p[1] + 0.5) * s);
  ctx.stroke();
  ctx.restore();
}

function drawGridLines() {
  const s = view.scale;
  const cw = canvas.width / view.dpr, ch = canvas.height / view.dpr;
  const x0 = Math.max(0, Math.floor(-view.ox / s)), x1 = Math.min(app.session.width, Math.ceil((cw - view.ox) / s));
  const y0 = Math.max(0, Math.floor(-view.oy / s)), y1 = Math.min(app.session.height, Math.ceil((ch - view.oy) / s));
  ctx.beginPath();
  for (let x = x0; x <= x1; x++) {
    const px = Math.round(view.ox + x * s) + 0.5;
    ctx.moveTo(px, view.oy + y0 * s);
    ctx.lineTo(px, view.oy + y1 * s);
  }
  for (let y = y0; y <= y1; y++) {
    const py = Math.round(view.oy + y * s) + 0.5;
    ctx.moveTo(view.ox + x0 * s, py);
    ctx.lineTo(view.ox + x1 * s, py);
  }
  ctx.strokeStyle = 'rgba(128,128,128,0.18)';
  ctx.lineWidth = 1;
  ctx.stroke();
}

function drawRectPreview() {
  const a = app.drag?.kind === 'rect' ? app.drag.a : state.rectAnchor;
  const b = app.drag?.kind === 'rect' ? app.drag.b : state.hover || a;
  if (!a || !b) return;
  const s = view.scale;
  const x = view.ox + Math.min(a.x, b.x) * s, y = view.oy + Math.min(a.y, b.y) * s;
  const w = (Math.abs(a.x - b.x) + 1) * s, h = (Math.abs(a.y - b.y) + 1) * s;
  ctx.save();
  ctx.fillStyle = app.drag?.erase ? 'rgba(255,255,255,0.35)' : 'rgba(30,30,30,0.35)';
  ctx.fillRect(x, y, w, h);
  ctx.setLineDash([4, 3]);
  ctx.strokeStyle = colour('accent');
  ctx.strokeRect(x + 0.5, y + 0.5, w - 1, h - 1);
  ctx.restore();
}

function drawMarker(c, label, color) {
  const s = view.scale;
  const x = view.ox + (c.x + 0.5) * s, y = view.oy + (c.y + 0.5) * s;
  const r = Math.max(9, Math.min(16, s * 0.55));
  ctx.beginPath();
  ctx.arc(x, y, r, 0, Math.PI * 2);
  ctx.fillStyle = color;
  ctx.fill();
  ctx.lineWidth = 2;
  ctx.strokeStyle = '#fff';
  ctx.stroke();
  ctx.fillStyle = '#fff';
  ctx.font = `bold ${Math.round(r * (label.length > 2 ? 0.85 : 1.05))}px system-ui, sans-serif`;
  ctx.textAlign = 'center';
  ctx.textBaseline = 'middle';
  ctx.fillText(label, x, y + 0.5);
}

function drawMarkers() {
  state.goals.forEach((g, i) => drawMarker(g, `G${i + 1}`, colour('goal')));
  if (state.start) drawMarker(state.start, 'S', colour('start'));
}
