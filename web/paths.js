// Drawing the stage paths: cell paths, fractional-cell polylines, dots, the TEB band and trajectory.

import { canvas, ctx } from './dom.js';
import { colour, tebHue } from './palette.js';
import { cellSizeM, trackWidthM } from './settings.js';
import { state, view } from './state.js';

/** One band snapshot of the TEB timeline: the poses as a polyline with dots. */
export function drawBand(xy) {
  const s = view.scale;
  ctx.save();
  ctx.strokeStyle = colour('teb');
  ctx.fillStyle = colour('teb');
  ctx.lineWidth = 2;
  ctx.beginPath();
  for (let i = 0; i < xy.length; i += 2) {
    const x = view.ox + xy[i] * s, y = view.oy + xy[i + 1] * s;
    if (i === 0) ctx.moveTo(x, y); else ctx.lineTo(x, y);
  }
  ctx.stroke();
  for (let i = 0; i < xy.length; i += 2) {
    ctx.beginPath();
    ctx.arc(view.ox + xy[i] * s, view.oy + xy[i + 1] * s, 3, 0, Math.PI * 2);
    ctx.fill();
  }
  ctx.restore();
}

/** The TEB trajectory: poses coloured by time (early blue-violet to late magenta) with headings,
 *  and the robot footprint (a disc of half the track width) at a few poses. An infeasible one
 *  (`feasible` false) is drawn dashed and grey: it is not a trajectory the robot can drive. */
export function drawTrajectory(p, feasible = true) {
  const s = view.scale;
  const n = p.length / 4;
  if (n < 1) return;
  const tEnd = p[4 * (n - 1) + 3] || 1;
  const footR = (trackWidthM() / 2 / cellSizeM()) * s;
  const grey = colour('infeasible');
  ctx.save();
  ctx.strokeStyle = feasible ? colour('teb') : grey;
  ctx.lineWidth = 2.5;
  if (!feasible) ctx.setLineDash([7, 5]);
  ctx.beginPath();
  for (let i = 0; i < n; i++) {
    const x = view.ox + p[4 * i] * s, y = view.oy + p[4 * i + 1] * s;
    if (i === 0) ctx.moveTo(x, y); else ctx.lineTo(x, y);
  }
  ctx.stroke();
  ctx.setLineDash([]);
  const every = Math.max(1, Math.round(n / 8));
  for (let i = 0; i < n; i++) {
    const x = view.ox + p[4 * i] * s, y = view.oy + p[4 * i + 1] * s;
    const th = p[4 * i + 2], t = p[4 * i + 3];
    ctx.strokeStyle = ctx.fillStyle = feasible ? `hsl(${tebHue(t / tEnd)} 75% 50%)` : grey;
    // World headings are counter-clockwise with y up; the canvas y points down.
    const L = Math.max(6, s * 0.6);
    ctx.lineWidth = 1.5;
    ctx.beginPath();
    ctx.moveTo(x, y);
    ctx.lineTo(x + L * Math.cos(th), y - L * Math.sin(th));
    ctx.stroke();
    ctx.beginPath();
    ctx.arc(x, y, 2.5, 0, Math.PI * 2);
    ctx.fill();
    if (i % every === 0 || i === n - 1) {
      ctx.globalAlpha = 0.5;
      if (!feasible) ctx.setLineDash([3, 3]);
      ctx.beginPath();
      ctx.arc(x, y, Math.max(3, footR), 0, Math.PI * 2);
      ctx.stroke();
      ctx.setLineDash([]);
      ctx.globalAlpha = 1;
    }
  }
  ctx.restore();
}

/** Where a TEB band stops at its horizon (the leg goes on): a bar across the last pose and a
 *  label, so a band that ends mid-way is not read as a failure. */
export function drawHorizonEnd(p, horizonM) {
  const n = p.length / 4;
  if (n < 1) return;
  const s = view.scale;
  const x = view.ox + p[4 * (n - 1)] * s, y = view.oy + p[4 * (n - 1) + 1] * s;
  const th = p[4 * (n - 1) + 2];
  // Across the heading (world y up, canvas y down).
  const nx = -Math.sin(th), ny = -Math.cos(th);
  const L = 10;
  ctx.save();
  ctx.strokeStyle = ctx.fillStyle = colour('teb');
  ctx.lineWidth = 3;
  ctx.beginPath();
  ctx.moveTo(x - L * nx, y - L * ny);
  ctx.lineTo(x + L * nx, y + L * ny);
  ctx.stroke();
  ctx.font = '12px system-ui, sans-serif';
  ctx.textAlign = 'left';
  ctx.textBaseline = 'top';
  const text = `TEB horizon${typeof horizonM === 'number' ? ` ${horizonM} m` : ''}: the robot re-plans the rest`;
  ctx.lineWidth = 3;
  ctx.strokeStyle = colour('free');
  // Beside the bar, below the band's end (the band comes from above or the side).
  ctx.strokeText(text, x + 12, y + 8);
  ctx.fillText(text, x + 12, y + 8);
  ctx.restore();
}

/**
 * Adds a polyline of `n` points (`at(i)` gives its screen position) to the current path, leaving
 * out points within 1.5 pixels of the last one kept (the lines are at least 2 px wide) and
 * points far outside the canvas: a path over a 2048² maze has hundreds of thousands of points,
 * which would otherwise cost a fraction of a second on every frame of a pan.
 */
export function tracePolyline(n, at) {
  const cw = canvas.width / view.dpr, ch = canvas.height / view.dpr;
  let lx = NaN, ly = NaN, lastOut = false, px = 0, py = 0, gap = false;
  for (let i = 0; i < n; i++) {
    const [x, y] = at(i);
    const out = x < -cw || y < -ch || x > 2 * cw || y > 2 * ch;
    const inner = i > 0 && i < n - 1;
    if (inner && Math.abs(x - lx) < 1.5 && Math.abs(y - ly) < 1.5) continue;
    if (inner && out && lastOut) { px = x; py = y; gap = true; continue; }
    // Back from a stretch far off the canvas: start again at its last point, so no straight
    // line is drawn across the view where the path never went.
    if (gap) { ctx.moveTo(px, py); gap = false; }
    if (i === 0) ctx.moveTo(x, y); else ctx.lineTo(x, y);
    lx = x; ly = y; lastOut = out;
  }
}

/** Dots at cells (`at` = 0.5: `flat` holds cell indices) or at fractional cells (`at` = 0). */
export function drawCellDots(flat, color, hollow = false, at = 0.5) {
  const s = view.scale;
  const r = Math.max(2.5, Math.min(6, s * 0.3)) * (hollow ? 1.5 : 1);
  const cw = canvas.width / view.dpr, ch = canvas.height / view.dpr;
  ctx.fillStyle = ctx.strokeStyle = color;
  ctx.lineWidth = 1.5;
  // One path for all dots; dots on top of the last one drawn or off the canvas are left out.
  ctx.beginPath();
  let lx = -1e9, ly = -1e9;
  for (let i = 0; i < flat.length; i += 2) {
    const x = view.ox + (flat[i] + at) * s, y = view.oy + (flat[i + 1] + at) * s;
    if (x < -r || y < -r || x > cw + r || y > ch + r) continue;
    if (Math.abs(x - lx) < r && Math.abs(y - ly) < r) continue;
    ctx.moveTo(x + r, y);
    ctx.arc(x, y, r, 0, Math.PI * 2);
    lx = x; ly = y;
  }
  if (hollow) ctx.stroke(); else ctx.fill();
}

/** A polyline in fractional cells (cell centres at +0.5), e.g. the B-spline samples. */
export function drawFloatPath(xy, color) {
  const s = view.scale;
  ctx.save();
  ctx.beginPath();
  tracePolyline(xy.length / 2, (i) => [view.ox + xy[2 * i] * s, view.oy + xy[2 * i + 1] * s]);
  ctx.strokeStyle = color;
  ctx.lineWidth = Math.max(2, Math.min(4, s * 0.2));
  if (state.stale) { ctx.setLineDash([6, 5]); ctx.globalAlpha = 0.6; }
  ctx.stroke();
  ctx.restore();
}

/** A polyline through cells (`at` = 0.5) or fractional cells (`at` = 0). */
export function drawCellPath(flat, color, nodes = Infinity, widthFactor = 0.3, at = 0.5) {
  const n = Math.min(flat.length / 2, nodes);
  if (n < 1) return;
  const s = view.scale;
  ctx.save();
  ctx.beginPath();
  tracePolyline(n, (i) => [view.ox + (flat[2 * i] + at) * s, view.oy + (flat[2 * i + 1] + at) * s]);
  ctx.strokeStyle = color;
  ctx.lineWidth = Math.max(2, Math.min(5, s * widthFactor));
  ctx.lineJoin = 'round';
  ctx.lineCap = 'round';
  if (state.stale) {
    ctx.setLineDash([6, 5]);
    ctx.globalAlpha = 0.6;
  }
  ctx.stroke();
  ctx.restore();
}
