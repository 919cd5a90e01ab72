// Loading maps: presets, .map text, scenario files, ROS maps, new and generated maps, and
// adopting a new core session.

import { Session } from './pkg/amrplan.js';
import { $, mapImage, traceImage } from './dom.js';
import { inMap, setTool } from './edit.js';
import { showPresetCaption } from './guide.js';
import { maze, mazeRoom, randomObstacles } from './gen.js';
import { schedule } from './loop.js';
import { applyPalette } from './palette.js';
import { autosaveSoon, pushUndo } from './persist.js';
import { mapEdited, planner, showMapNote } from './plan.js';
import { applyRestoredSettings, applySettings, presetSettings, usePageSettings } from './settings.js';
import { api, app, pending, state, timeline, work } from './state.js';
import { setStatus, setSticky } from './status.js';
import { demoNextPlan, skipDemo } from './timeline.js';
import { fitView } from './viewport.js';

export async function loadIndex() {
  const sel = $('preset');
  try {
    const res = await fetch('maps/index.json');
    if (!res.ok) throw new Error(`HTTP ${res.status}`);
    const index = await res.json();
    app.presets = index.maps || [];
  } catch (e) {
    setStatus(`Could not read maps/index.json (${e.message}); starting with an empty map.`, true);
    app.presets = [];
  }
  sel.replaceChildren(...app.presets.map((p, i) => new Option(p.title, String(i))));
  sel.append(new Option('(custom)', 'custom'));
}

export async function loadPreset(i) {
  const p = app.presets[i];
  if (!p) return false;
  try {
    const res = await fetch(`maps/${p.file}`);
    if (!res.ok) throw new Error(`HTTP ${res.status} — the map file is not there yet`);
    const text = await res.text();
    usePageSettings(presetSettings(p));
    const ok = loadMapText(text, p.file, p.start, p.goals);
    if (ok) {
      showPresetCaption(p);
      demoNextPlan();
      if (p.description) setStatus(`${p.title}: ${p.description}`);
    }
    return ok;
  } catch (e) {
    setStatus(`maps/${p.file}: ${e.message}. The previous map is kept.`, true);
    return false;
  }
}

/** Parses `.map` text; on a bad file shows the core's line-numbered error and keeps the old map. */
export function loadMapText(text, name, start = null, goals = [], undoable = true) {
  let next;
  try {
    next = Session.fromMapText(text);
  } catch (e) {
    setStatus(`${name}: ${e.message}. The previous map is kept.`, true);
    api.lastLoadError = `${name}: ${e.message}`;
    return false;
  }
  if (undoable) pushUndo();
  adopt(next, name, start, goals);
  setStatus(`Loaded ${name} (${next.width}×${next.height}).`);
  return true;
}

export function adopt(next, name, start, goals, _keep) {
  // A plan still running for the old map is of no use any more.
  work.epoch++;
  if (work.running) planner.cancel();
  work.again = false;
  work.slowMap = false;
  mapEdited();
  if (app.session) {
    try { app.session.free(); } catch { /* a session broken by a trap cannot be freed */ }
  }
  app.session = next;
  state.mapName = name;
  const inMap = (p) => p && p[0] >= 0 && p[1] >= 0 && p[0] < next.width && p[1] < next.height;
  state.start = inMap(start) ? { x: start[0], y: start[1] } : null;
  state.goals = (goals || []).filter(inMap).map(([x, y]) => ({ x, y }));
  state.nextPlace = 'start';
  state.result = null;
  state.stale = false;
  state.paths = { search: new Int32Array(0), waypoints: new Int32Array(0), teb: new Float64Array(0), pruned: new Float64Array(0), spline: new Float64Array(0) };
  state.tebHistory = [];
  state.trace = new Uint32Array(0);
  state.rectAnchor = null;
  api.lastResult = null;
  showMapNote('');
  showPresetCaption(null);
  setTool(state.tool); // its hint depends on whether S and G1 are there
  skipDemo();
  applySettings(false);
  applyPalette();
  mapImage.width = traceImage.width = next.width;
  mapImage.height = traceImage.height = next.height;
  timeline.drawn = -1;
  fitView();
  pending.mapDirty = true;
  pending.replan = true;
  schedule();
  autosaveSoon();
}

export function newMap(w, h) {
  let next;
  try {
    next = new Session(w, h);
  } catch (e) {
    setStatus(`Cannot make a ${w}×${h} map: ${e.message}`, true);
    return false;
  }
  const sy = Math.floor(h / 2);
  pushUndo();
  adopt(next, `new-${w}x${h}`, [Math.floor(w * 0.1), sy], [[Math.max(0, Math.ceil(w * 0.9) - 1), sy]]);
  $('preset').value = 'custom';
  setStatus(`New ${w}×${h} map.`);
  return true;
}

export function generate(kind) {
  if (!app.session) return;
  const w = app.session.width, h = app.session.height;
  const seed = Math.max(0, Math.floor(Number($('seed').value) || 0));
  let flags;
  if (kind === 'maze') {
    flags = maze(w, h, seed, 1);
    if (state.start) state.start = mazeRoom(state.start.x, state.start.y, w, h, 1);
    state.goals = state.goals.map((g) => mazeRoom(g.x, g.y, w, h, 1));
  } else {
    flags = randomObstacles(w, h, seed, Number($('density').value), [state.start, ...state.goals]);
  }
  pushUndo();
  try {
    app.session.setBlocked(flags);
  } catch (e) {
    setStatus(e.message, true);
    return;
  }
  mapEdited();
  $('preset').value = 'custom';
  pending.mapDirty = true;
  pending.replan = true;
  schedule();
}

/** The map text a scenario names by file (`"map": {"file": "x.map"}`), fetched from the page's
 *  maps/ folder where the project's scenarios keep theirs; undefined for an inline map. */
async function scenarioMapText(text) {
  let file;
  try {
    file = JSON.parse(text)?.map?.file;
  } catch {
    return undefined; // the core names the JSON error
  }
  if (typeof file !== 'string' || !/^[\w.-]+$/.test(file)) return undefined;
  const res = await fetch(`maps/${file}`);
  return res.ok ? res.text() : undefined;
}

async function openScenario(text, name) {
  let next;
  try {
    next = Session.fromScenarioJson(text, await scenarioMapText(text));
  } catch (e) {
    setStatus(`${name}: ${e.message}. The previous map is kept.`, true);
    api.lastLoadError = `${name}: ${e.message}`;
    return false;
  }
  const r = next.restored();
  pushUndo();
  applyRestoredSettings(next);
  adopt(next, name, r.start, r.goals, false);
  $('preset').value = 'custom';
  const opened = `Opened ${name} (${next.width}×${next.height})${r.settingsNote ? `; ${r.settingsNote}` : ''}.`;
  // A dropped setting must stay readable: the plan that follows would overwrite a plain message.
  if (r.settingsNote) setSticky(opened); else setStatus(opened);
  return true;
}

/** Opens a ROS map_server pair (a .yaml and the .pgm it names) from the picked files. */
async function openRosMap(files) {
  const yaml = files.find((f) => /\.ya?ml$/i.test(f.name));
  const pgmFile = files.find((f) => /\.pgm$/i.test(f.name));
  if (!yaml || !pgmFile) {
    setStatus('A ROS map needs both files: pick the .yaml and its .pgm together (or drop both).', true);
    return false;
  }
  let next;
  try {
    // The ROS readers are in the simulation's module (loaded on demand, like the robot panel's):
    // they hand over the map as .map text and its cell size.
    const sim = await import('./robot/core.js');
    await sim.loadSim();
    const ros = sim.rosMapAsText(await yaml.text(), new Uint8Array(await pgmFile.arrayBuffer()));
    next = Session.fromMapText(ros.text);
    try {
      next.setResolution(ros.resolutionM);
    } catch (e) {
      next.free();
      throw e;
    }
  } catch (e) {
    setStatus(`${yaml.name}: ${e.message}. The previous map is kept.`, true);
    api.lastLoadError = `${yaml.name}: ${e.message}`;
    return false;
  }
  pushUndo();
  applyRestoredSettings(next);
  adopt(next, pgmFile.name, null, [], false);
  $('preset').value = 'custom';
  setStatus(`Opened ${yaml.name} + ${pgmFile.name} (${next.width}×${next.height}, ${next.resolutionM} m per cell). Click a start and a goal.`);
  return true;
}

export async function openFiles(list) {
  const files = Array.from(list || []);
  if (!files.length) return;
  if (files.some((f) => /\.(pgm|ya?ml)$/i.test(f.name))) await openRosMap(files);
  else await openFile(files[0]);
}

async function openFile(f) {
  const text = await f.text();
  const ok = /\.json$/i.test(f.name) || text.trimStart().startsWith('{') ? await openScenario(text, f.name) : loadMapText(text, f.name);
  if (ok) $('preset').value = 'custom';
}
