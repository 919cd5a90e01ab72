// The numbers: the metrics table (stages as columns, metrics as rows with their unit once in the
// row's name, so it fits the side panel and a phone without sideways scrolling; a stage that is
// infeasible, and every stage while the result on screen is stale, carries a coloured badge) and
// the cell inspector.

import { compareResultShown } from './compare.js';
import { $, metricRow } from './dom.js';
import { renderScen } from './scen.js';
import { cellSizeM } from './settings.js';
import { app, state } from './state.js';

const ALGO = { dijkstra: 'Dijkstra', astar: 'A*', jps: 'JPS', 'jps-uniform': 'JPS (uniform)', bfs: 'BFS', greedy: 'greedy', 'weighted-astar': 'weighted A*', 'bidirectional-astar': 'bidirectional A*', 'theta-star': 'Theta*' };

/** The rows: id, name with unit, and the value of a stage (null: not measured for it). */
const ROWS = [
  ['nodes', 'nodes', (st) => String(st.nodes)],
  ['length', 'length, m', (st, res) => (st.lengthCells * res).toFixed(2)],
  ['length-cells', 'length, cells', (st) => st.lengthCells.toFixed(2)],
  ['turn', 'avg turn, °', (st) => st.avgTurnDeg.toFixed(1)],
  ['clearance', 'min clearance, m', (st, res) => (st.minClearanceCells === undefined || st.minClearanceCells === null ? null : (st.minClearanceCells * res).toFixed(2))],
  ['cost', 'search cost, cells', (st) => (st.stage === 'search' ? st.cost.toFixed(3) : null)],
  ['expanded', 'expanded', (st, res, r) => (st.stage === 'search' ? String(r.expanded) : null)],
  ['time', 'travel time, s', (st) => (st.timeS === undefined || st.timeS === null ? null : st.timeS.toFixed(2))],
  ['compute', 'compute, ms', (st) => (typeof st.computeMs === 'number' ? st.computeMs.toFixed(1) : null)],
];

function badge(text, kind, title) {
  const b = document.createElement('span');
  b.className = `badge ${kind}`;
  b.textContent = text;
  if (title) b.title = title;
  return b;
}

/** Redraws the table from the result on screen. */
export function renderMetrics() {
  const table = $('metrics');
  const head = table.querySelector('thead');
  const body = table.querySelector('tbody');
  const r = state.result;
  body.replaceChildren();
  head.replaceChildren();
  const note = $('metrics-note');
  note.hidden = true;
  note.textContent = '';
  // Plan B and the benchmark readout follow every result shown.
  compareResultShown();
  renderScen();
  if (!r) return;
  const res = cellSizeM();
  const stages = r.stages || [];
  const names = { search: ALGO[r.algorithm] || 'search', pruned: 'pruned', spline: 'B-spline', teb: 'TEB' };
  const hr = document.createElement('tr');
  const corner = document.createElement('th');
  corner.textContent = 'stage';
  corner.scope = 'col';
  hr.append(corner);
  for (const st of stages) {
    const th = document.createElement('th');
    th.scope = 'col';
    th.dataset.stage = st.stage;
    th.append(names[st.stage] || st.stage);
    if (state.stale) th.append(badge('stale', 'stale', 'This result belongs to an older map or settings'));
    else if (st.feasible === false) th.append(badge('infeasible', 'bad', 'The trajectory breaks a limit or comes closer to an obstacle than min_obstacle_dist'));
    else if (st.stage === 'teb') th.append(badge('feasible', 'good'));
    if (!state.stale && st.partial) {
      // A receding horizon: the band covers the legs' first metres only, and says so beside its
      // figures (the core's words) so its length and time are never read as the route's.
      th.append(badge('partial', 'partial', st.partial));
      note.textContent = `TEB ${st.partial}.`;
      note.hidden = false;
    }
    hr.append(th);
  }
  head.append(hr);
  for (let [id, label, value] of ROWS) {
    const cells = stages.map((st) => value(st, res, r));
    if (id === 'expanded' && r.algorithm === 'jps') label = 'jump points expanded';
    let compute = false;
    if (id === 'compute' && cells.every((v) => v === null)) compute = true;
    else if (cells.every((v) => v === null)) continue;
    const tr = metricRow(id, label);
    if (compute) {
      // The core reports one time for the whole plan: one cell across the stages.
      const td = document.createElement('td');
      td.colSpan = stages.length;
      td.dataset.stage = 'all';
      td.textContent = `${r.planMs.toFixed(1)} (all stages)`;
      tr.append(td);
    } else {
      stages.forEach((st, i) => {
        const td = document.createElement('td');
        td.dataset.stage = st.stage;
        td.textContent = cells[i] ?? '–';
        tr.append(td);
      });
    }
    body.append(tr);
  }
}

/**
 * g along a path the worker planned: the main session did not plan it, so its own answer would be
 * about an older path. The cost is summed here the way the core sums it (step length plus k of the
 * cell entered, k read from this session, which holds the same map and settings), once per result.
 */
export function renderInspector() {
  const el = $('inspector');
  const c = state.hover;
  if (!app.session || !c) return;
  const g1 = state.goals[0] || c;
  let info;
  try {
    info = app.session.cellInfo(c.x, c.y, g1.x, g1.y);
  } catch (e) {
    el.textContent = e.message;
    return;
  }
  if (!info.inMap) {
    el.textContent = `(${c.x}, ${c.y}) is off the map.`;
    return;
  }
  const fmt = (v) => (v === null || v === undefined ? '–' : Number(v).toFixed(3));
  const f = info.g === null || info.g === undefined ? null : info.g + info.h + info.k;
  el.innerHTML = '';
  const line = document.createElement('div');
  let parent = '';
  if (info.onPath) {
    const p = state.paths.search;
    for (let i = 2; i < p.length; i += 2) if (p[i] === c.x && p[i + 1] === c.y) { parent = ` · parent (${p[i - 2]}, ${p[i - 1]})`; break; }
  }
  line.textContent = `cell (${c.x}, ${c.y}) · ${info.zone}${info.onPath ? ' · on the path' : ''}${parent}`;
  const nums = document.createElement('div');
  nums.textContent = `g ${fmt(info.g)} · h ${fmt(info.h)} · k ${fmt(info.k)} · f ${fmt(f)} · clearance ${fmt(info.clearanceCells)} cells`;
  el.append(line, nums);
  el.dataset.cell = `${c.x},${c.y}`;
}
