// The robot panel's elements, its status line and the outcome numbers.

import { DRAG_HORIZON_S, LAYERS, SIM_SCENARIOS, SPEEDS, st, ui } from './state.js';

export function el(tag, attrs = {}, ...kids) {
  const e = document.createElement(tag);
  for (const [k, v] of Object.entries(attrs)) {
    if (k === 'class') e.className = v;
    else if (k === 'text') e.textContent = v;
    else e.setAttribute(k, v);
  }
  e.append(...kids);
  return e;
}

export function errorText(e) {
  return e && e.message ? e.message : String(e);
}


// ------------------------------------------------------------ status

export function setStatus(text, isError = false) {
  ui.status.textContent = text;
  ui.status.classList.toggle('error', isError);
  ui.status.dataset.kind = isError ? 'error' : 'ok';
}

export function showSummary() {
  const sm = st.summary;
  if (!sm) return;
  const o = sm.outcome;
  const d = ui.status.dataset;
  d.status = o.status;
  d.goalsReached = String(o.goals_reached);
  d.goalsTotal = String(o.goals_total);
  d.collisions = String(o.collisions);
  d.finished = String(sm.finished);
  const rate = st.perf.wallMs > 0 ? st.perf.simS / (st.perf.wallMs / 1000) : 0;
  const text = `${o.controller.toUpperCase()} · ${o.status.replace('_', ' ')}${st.error ? ' — ' + st.error : o.status !== 'running' ? ' — ' + o.message : ''}`;
  // Every end but "completed" is a failure the user must see: unreachable, stuck, out of time.
  const failed = o.status !== 'running' && o.status !== 'completed';
  setStatus(text, !!st.error || failed || o.collisions > 0);
  const cells = [
    ['goals', `${o.goals_reached} / ${o.goals_total}`], ['time', `${o.time_s.toFixed(1)} s`],
    ['distance', `${o.distance_m.toFixed(2)} m`], ['min clearance', `${Number.isFinite(o.min_clearance_m) ? o.min_clearance_m.toFixed(3) : '∞'} m`],
    ['collisions', String(o.collisions)], ['replans', String(o.replans)],
    ['tracking error', `${o.mean_tracking_error_m.toFixed(3)} m`], ['TEB runs', `${sm.tebOptimisations}`],
    ['max wheel speed', `${o.max_wheel_speed_mps.toFixed(3)} m/s`],
    ['RMS dα/dt', `${o.rms_alpha_rate_radps3.toFixed(2)} rad/s³`], ['α sign changes', `${o.alpha_sign_changes_per_s.toFixed(2)} /s`],
    ['sim speed', rate ? `${rate.toFixed(1)}× real time` : '–'],
  ];
  ui.numbers.replaceChildren(...cells.map(([k, v]) => el('div', { class: 'num', 'data-key': k }, el('span', { class: 'k', text: k }), el('b', { text: v }))));
}

export function buildUi(root) {
  const scenario = el('select', { id: 'robot-scenario', 'aria-label': 'Simulation scenario' });
  for (const s of SIM_SCENARIOS) scenario.append(new Option(s.title, s.file));
  const controller = el('select', { id: 'robot-controller', 'aria-label': 'Controller' });
  controller.append(new Option('TEB (timed elastic band)', 'teb'), new Option('preview tracker', 'preview'));
  const speed = el('select', { id: 'robot-speed', 'aria-label': 'Playback speed' });
  for (const [v, t] of SPEEDS) speed.append(new Option(t, v));
  speed.value = '1';
  const play = el('button', { type: 'button', id: 'robot-play', 'aria-pressed': 'false', text: '▶ Play' });
  const step = el('button', { type: 'button', id: 'robot-step', title: 'One tick', text: 'Step' });
  const end = el('button', { type: 'button', id: 'robot-end', title: 'Run to the end of the mission', text: 'Run to end' });
  const reset = el('button', { type: 'button', id: 'robot-reset', title: 'Start again from t = 0 (placed obstacles are dropped)', text: 'Reset' });
  const tools = [
    el('button', { type: 'button', 'data-robot-tool': 'none', 'aria-pressed': 'true', text: 'Look' }),
    el('button', { type: 'button', 'data-robot-tool': 'unknown', 'aria-pressed': 'false', title: 'Click or drag over cells: static obstacles the robot does not know until it senses them', text: '+Unknown obstacle' }),
    el('button', { type: 'button', 'data-robot-tool': 'moving', 'aria-pressed': 'false', title: `Drag from the start point: the disc moves there in ${DRAG_HORIZON_S} s and keeps going`, text: '+Moving obstacle' }),
  ];
  const radius = el('input', { type: 'number', id: 'robot-radius', min: '0.05', max: '2', step: '0.05', value: '0.2', 'aria-label': 'Moving obstacle radius in metres' });
  const status = el('div', { id: 'robot-status', class: 'status', role: 'status', 'aria-live': 'polite', text: 'Loading the simulation…' });
  const busyText = el('span', { id: 'robot-busy-text', text: 'Running…' });
  const cancel = el('button', { type: 'button', id: 'robot-cancel', title: 'Stop the run; what was simulated stays (Esc)', 'aria-keyshortcuts': 'Escape', text: 'Cancel' });
  const busy = el('div', { id: 'robot-busy', class: 'busy' }, el('span', { class: 'spinner', 'aria-hidden': 'true' }), busyText, cancel);
  busy.hidden = true;
  const numbers = el('div', { id: 'robot-numbers', class: 'robot-numbers' });
  const canvas = el('canvas', { id: 'robot-canvas', 'aria-label': 'Robot simulation: true map, robot map, rays, band, footprint' });
  const stage = el('div', { class: 'robot-stage' }, canvas);
  const scrub = el('input', { type: 'range', id: 'robot-scrub', min: '0', max: '0', value: '0', 'aria-label': 'Simulation timeline' });
  const scrubOut = el('output', { id: 'robot-scrub-out' });
  const plots = el('div', { id: 'robot-plots', class: 'robot-plots' });
  const candidates = el('ol', { id: 'robot-candidates', class: 'robot-candidates', 'aria-label': 'TEB candidates of the shown tick and their costs' });
  const layerBoxes = {};
  const layerList = el('div', { class: 'robot-layers' });
  for (const [id, label, on] of LAYERS) {
    const box = el('input', { type: 'checkbox', 'data-layer': id });
    box.checked = on;
    layerBoxes[id] = box;
    layerList.append(el('label', { class: 'inline' }, box, label));
  }
  const tebForm = el('div', { id: 'robot-teb', class: 'teb-form' });
  const apply = el('button', { type: 'button', id: 'robot-apply', text: 'Apply (restart)' });
  const defaults = el('button', { type: 'button', id: 'robot-defaults', text: 'Scenario values' });
  const applyNote = el('span', { class: 'note' });
  const legend = el('p', { class: 'note' },
    'Black: the map the robot is given. Orange hatched: obstacles it does not know (pale: not there yet). ',
    'Purple: cells its lidar has sensed occupied; blue-grey: never seen. Red lines: rays. Wide orange: local window. ',
    'Violet: TEB band; thin coloured lines: the TEB\'s candidates around the obstacles (one per homotopy class), the chosen one bold, costs listed beside the map. Blue disc: footprint; dashed red ring: min_obstacle_dist, dashed orange ring: inflation_dist. Green: path driven.');
  root.replaceChildren(
    el('h2', { text: 'Robot simulation' }),
    el('div', { class: 'toolbar robot-toolbar' },
      el('label', { class: 'inline' }, 'Scenario ', scenario),
      el('label', { class: 'inline' }, 'Controller ', controller),
      el('div', { class: 'group' }, play, step, end, reset),
      el('label', { class: 'inline' }, 'Speed ', speed),
      el('div', { class: 'group', role: 'radiogroup', 'aria-label': 'Robot tool' }, ...tools),
      el('label', { class: 'inline' }, 'radius ', radius, ' m')),
    el('div', { class: 'status-row' }, status, busy), numbers,
    el('div', { class: 'robot-main' },
      el('div', { class: 'robot-left' }, stage, el('div', { class: 'timeline' }, scrub, scrubOut), layerList, legend),
      el('div', { class: 'robot-right' },
        el('div', { class: 'robot-cands' }, el('h3', { text: 'TEB candidates (cost; lower wins, with hysteresis)' }), candidates),
        plots,
        el('details', {}, el('summary', { text: 'TEB parameters (teb_local_planner names)' }), tebForm,
          el('div', { class: 'row' }, apply, defaults, applyNote)))),
  );
  return { scenario, controller, speed, play, step, end, reset, tools, radius, status, busy, busyText, cancel, numbers, canvas, stage, scrub, scrubOut, plots, candidates, layerBoxes, tebForm, apply, defaults, applyNote };
}
