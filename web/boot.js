// The amrplan playground's entry point: wires the page's controls to one wasm `Session`, loads
// the first map (a share link, the autosaved work or the first preset) and installs the robot
// panel. Everything that plans happens in the core; the page's modules only edit, draw and show
// numbers:
//   state.js      every state field          settings.js  form ⇄ core settings, defaults
//   maps.js       loading and adopting maps  plan.js      planning here or in the worker
//   timeline.js   the replay of the search   transform.js cell ⇄ screen ⇄ world
//   render.js     the map and markers        paths.js     the stage paths and the TEB
//   loop.js       the frame loop             edit.js      pointer editing
//   persist.js    undo, autosave             share.js     links, export
//   metrics.js    numbers, inspector         layers.js    the layer list
//   wire.js       event wiring               keys.js      keyboard shortcuts
//   lesson.js     the lesson (lesson-steps)  compare.js   plan B beside plan A
//   scen.js       MovingAI .scen queries
//
// Where plans run: maps up to SYNC_PLAN_CELLS plan here, in the frame of the edit, so dragging
// gets the path in the same frame; bigger maps (and any map whose plan here turned out slow) plan
// in a module worker (worker.js, planner.js) holding a copy of the map, one plan at a time with
// the newest request queued, so the page keeps drawing and panning. Cancel / Esc terminate that
// worker and start a fresh one; a trap in the core (a panic) is reported and recovered from in
// both places, and the last good result stays on screen.

import init from './pkg/amrplan.js';
import { $ } from './dom.js';
import { setTool } from './edit.js';
import { installCompare } from './compare.js';
import { installWelcome } from './guide.js';
import { installLesson, lessonStepOfHash, openLesson } from './lesson.js';
import { buildLayers } from './layers.js';
import { loadIndex, loadMapText, loadPreset, newMap } from './maps.js';
import { redo, restoreAutosave, syncUndoButtons, undo } from './persist.js';
import { cancelWork, planner, recoverFromCrash, replan } from './plan.js';
import { draw } from './render.js';
import { installRobot } from './robot/panel.js';
import { coreDefaults, coreResolutionM, readSettings, showSettings, usePageSettings } from './settings.js';
import { installScen } from './scen.js';
import { openLink, share } from './share.js';
import { api, app, compare, lesson, pending, undoStack, work } from './state.js';
import { installStatus, setStatus, setSticky } from './status.js';
import { cellToClient, resizeCanvas } from './viewport.js';
import { wire } from './wire.js';

// The test and console hook: read-only views of what the page shows, plus a few helpers.
Object.defineProperties(api, Object.getOwnPropertyDescriptors({
  get session() { return app.session; },
  cellToClient,
  loadMapText,
  setTool,
  replanNow: () => { replan(); draw(); return api.lastResult; },
  undo: () => undo(),
  redo: () => redo(),
  share: () => share(),
  get history() { return undoStack; },
  /** Compare mode's plan B: its choices and its last result (compare.js). */
  get compare() { return compare; },
  /** True while a plan runs in the worker, an edit waits for one or a lesson step's map loads. */
  get busy() { return work.running || work.again || (pending.replan && !app.drag) || lesson.fetching > 0; },
  cancel: () => cancelWork('api'),
  get planner() { return planner; },
  recoverFromCrash: (e, where) => recoverFromCrash(e, where),
}));
window.amrplan = api;

async function main() {
  buildLayers();
  wire();
  setTool('draw');
  installWelcome();
  installStatus();
  installLesson();
  installCompare();
  installScen();
  try {
    app.wasm = await init();
  } catch (e) {
    setStatus(`The planner (web/pkg/amrplan_bg.wasm) could not be loaded: ${e.message}. Build it with the serve command.`, true);
    return;
  }
  // The form starts from the core's defaults, whatever index.html holds.
  usePageSettings({ settings: coreDefaults(), resolutionM: coreResolutionM() });
  readSettings();
  showSettings();
  await loadIndex();
  resizeCanvas();
  let ok = false;
  if (location.hash.startsWith('#v')) ok = openLink(location.hash);
  const linkError = !ok && location.hash.startsWith('#v') ? $('status').textContent : '';
  if (!ok) ok = restoreAutosave();
  if (!ok && app.presets.length) {
    ok = await loadPreset(0);
    if (ok) $('preset').value = '0';
  }
  if (!ok) newMap(64, 48);
  if (linkError) setSticky(linkError);
  undoStack.undo = [];
  undoStack.redo = [];
  syncUndoButtons();
  api.ready = true;
  // The robot simulation panel (web/robot/) lives in its own section and canvas.
  installRobot(api);
  // A lesson link (#lesson=3) opens that step over the page just loaded (leaving it comes back).
  if (lessonStepOfHash() >= 0) await openLesson(lessonStepOfHash());
  document.body.dataset.ready = 'true';
}

main();
