// The guided lesson through the paper (the steps are in lesson-steps.js): one stage at a time,
// each step loading its map with the layers of that stage on and the later ones off, its
// sentence of why, what to try and its equation. Back / Next, the keyboard (PageUp / PageDown,
// the arrows inside the panel), deep links `#lesson=3` (1-based). Leaving the lesson puts back the
// map, settings, layers, preset caption and undo history the page had before it started. The
// steps are not undo steps: within a step, undo takes back the student's own edits of that step's
// map; the page's history is set aside for the lesson and comes back with the page's map.

import { $ } from './dom.js';
import { captionState, restoreCaption } from './guide.js';
import { renderLegend } from './legend.js';
import { LESSON } from './lesson-steps.js';
import { loadMapText, loadPreset } from './maps.js';
import { syncUndoButtons } from './persist.js';
import { presetSettings, usePageSettings } from './settings.js';
import { api, app, lesson, state, undoStack } from './state.js';
import { setStatus } from './status.js';
import { demoNextPlan } from './timeline.js';
import { resizeCanvas } from './viewport.js';

/** The step a `#lesson=N` fragment asks for (0-based), or -1 when it is not a lesson link. */
export function lessonStepOfHash(hash = location.hash) {
  const m = /^#lesson=(\d+)$/.exec(hash);
  if (!m) return -1;
  return Math.min(LESSON.length, Math.max(1, Number(m[1]))) - 1;
}

/** Whether the lesson is on. */
export function inLesson() {
  return lesson.active;
}

/** Starts the lesson (or moves within it) at step `i` (0-based). */
export async function openLesson(i = 0) {
  if (!app.session) return false;
  if (!lesson.active) {
    lesson.before = snapshot();
    // The page's undo history waits for the lesson's end (undo inside a step is that step's).
    undoStack.undo = [];
    undoStack.redo = [];
    syncUndoButtons();
    lesson.active = true;
    document.body.classList.add('in-lesson');
    $('lesson').hidden = false;
    $('lesson-btn')?.setAttribute('aria-pressed', 'true');
    resizeCanvas(); // the card took height from the map: the step's map is fitted to what is left
  }
  return showStep(i);
}

/** The next or the previous step (`delta` ±1); Next on the last step ends the lesson. */
export function stepLesson(delta) {
  if (!lesson.active) return;
  const i = lesson.step + delta;
  if (i >= LESSON.length) { leaveLesson(); return; }
  if (i >= 0) showStep(i);
}

/** Ends the lesson; `restore` puts back what the page showed before it (false: the user opened
 *  another map meanwhile, which stays). */
export async function leaveLesson(restore = true) {
  if (!lesson.active) return;
  lesson.active = false;
  lesson.loading++;
  document.body.classList.remove('in-lesson');
  $('lesson').hidden = true;
  $('lesson-mini').hidden = true;
  $('lesson-btn')?.setAttribute('aria-pressed', 'false');
  resizeCanvas();
  if (location.hash.startsWith('#lesson')) history.replaceState(null, '', location.pathname + location.search);
  const before = lesson.before;
  lesson.before = null;
  // The lesson's own edits are not the page's history: the page's comes back either way.
  undoStack.undo = before ? before.undo : [];
  undoStack.redo = before ? before.redo : [];
  syncUndoButtons();
  if (!restore) return;
  if (!before) { await loadPreset(0); $('preset').value = '0'; return; }
  setLayers(before.layers);
  usePageSettings({ settings: before.settings, resolutionM: before.resolutionM });
  const pt = (c) => [c.x, c.y];
  loadMapText(before.mapText, before.name, before.start && pt(before.start), before.goals.map(pt), false);
  $('preset').value = before.preset;
  restoreCaption(before.caption);
  setStatus('Left the lesson: your map is back.');
}

/** What the page showed before the lesson: map, query, settings, layers, preset menu. */
function snapshot() {
  return {
    mapText: app.session.mapText(),
    name: state.mapName,
    start: state.start && { ...state.start },
    goals: state.goals.map((g) => ({ ...g })),
    settings: structuredClone(state.settings),
    resolutionM: state.resolutionM,
    layers: { ...state.layers },
    preset: $('preset').value,
    caption: captionState(),
    undo: undoStack.undo,
    redo: undoStack.redo,
  };
}

/** Shows and hides layers without replanning once per layer (the map load plans once). */
function setLayers(layers) {
  for (const [id, on] of Object.entries(layers)) {
    state.layers[id] = on;
    const cb = $(`layer-${id}`);
    if (cb) cb.checked = on;
  }
}

async function mapText(file) {
  if (!lesson.maps.has(file)) {
    const res = await fetch(`maps/${file}`);
    if (!res.ok) throw new Error(`maps/${file}: HTTP ${res.status}`);
    lesson.maps.set(file, await res.text());
  }
  return lesson.maps.get(file);
}

async function showStep(i) {
  const step = LESSON[Math.min(LESSON.length - 1, Math.max(0, i))];
  const token = ++lesson.loading;
  let text;
  // The page counts as busy while a step's map is fetched (tests and the API wait for it).
  lesson.fetching++;
  try {
    text = await mapText(step.map);
  } catch (e) {
    setStatus(`The lesson's map ${e.message}; the lesson stays on step ${lesson.step + 1}.`, true);
    return false;
  } finally {
    lesson.fetching--;
  }
  if (token !== lesson.loading) return false; // a later step was asked for meanwhile
  lesson.step = LESSON.indexOf(step);
  // The card's text first: its height decides the map's, which the map load fits the map to.
  renderPanel(step);
  resizeCanvas();
  setLayers(step.layers);
  usePageSettings(presetSettings({ settings: step.settings, resolution_m: step.resolutionM }));
  const ok = loadMapText(text, step.map, step.start, step.goals, false);
  if (ok) {
    // Undo within a step is that step's: never back into another step's map.
    undoStack.undo = [];
    undoStack.redo = [];
    syncUndoButtons();
  }
  const preset = app.presets.findIndex((p) => p.file === step.map);
  $('preset').value = preset >= 0 ? String(preset) : 'custom';
  if (ok && step.layers.explored) demoNextPlan();
  renderLegend();
  history.replaceState(null, '', `${location.pathname}${location.search}#lesson=${lesson.step + 1}`);
  api.lesson = { step: lesson.step + 1, of: LESSON.length, title: step.title };
  if (step.robot) openRobot(step.robot, token);
  return ok;
}

/** The robot panel with the step's scenario, through the panel's own entry points. */
async function openRobot(file, token) {
  const robot = api.robot;
  if (!robot) return;
  try {
    await robot.ready;
    if (token !== lesson.loading) return;
    await robot.load(file);
  } catch (e) {
    setStatus(`The robot panel could not open ${file}: ${e.message}`, true);
    return;
  }
  if (token !== lesson.loading) return;
  $('robot-panel').scrollIntoView({ block: 'start' });
}

function renderPanel(step) {
  const i = lesson.step;
  $('lesson-count').textContent = `Step ${i + 1} of ${LESSON.length} · ${step.source}`;
  $('lesson-mini-text').textContent = `Lesson ${i + 1}/${LESSON.length}: ${step.title}`;
  $('lesson-mini-next').setAttribute('aria-label', i === LESSON.length - 1 ? 'Finish the lesson' : 'Next lesson step');
  $('lesson-title').textContent = step.title;
  $('lesson-why').innerHTML = step.why;
  $('lesson-try').innerHTML = `<b>Try:</b> ${step.try}`;
  $('lesson-eq').innerHTML = step.eq;
  $('lesson-back').disabled = i === 0;
  $('lesson-next').textContent = i === LESSON.length - 1 ? 'Finish ✓' : 'Next →';
  $('lesson-robot').hidden = !step.robot;
  const dots = $('lesson-dots');
  if (dots.children.length !== LESSON.length) {
    dots.replaceChildren(...LESSON.map((s, k) => {
      const li = document.createElement('li');
      const b = document.createElement('button');
      b.type = 'button';
      b.textContent = String(k + 1);
      b.title = s.title;
      b.setAttribute('aria-label', `Step ${k + 1}: ${s.title}`);
      b.addEventListener('click', () => showStep(k));
      li.append(b);
      return li;
    }));
  }
  [...dots.querySelectorAll('button')].forEach((b, k) => {
    if (k === i) b.setAttribute('aria-current', 'step'); else b.removeAttribute('aria-current');
  });
}

/** Wires the lesson's buttons (boot). */
export function installLesson() {
  $('lesson-btn').addEventListener('click', () => (lesson.active ? leaveLesson() : openLesson(0)));
  $('lesson-back').addEventListener('click', () => stepLesson(-1));
  $('lesson-next').addEventListener('click', () => stepLesson(1));
  $('lesson-leave').addEventListener('click', () => leaveLesson());
  $('lesson-robot').addEventListener('click', () => $('robot-panel').scrollIntoView({ block: 'start' }));
  $('lesson-mini-back').addEventListener('click', () => stepLesson(-1));
  $('lesson-mini-next').addEventListener('click', () => stepLesson(1));
  $('lesson-mini-up').addEventListener('click', () => $('lesson').scrollIntoView({ block: 'nearest' }));
  // While the card is scrolled out of sight (the robot step, a phone), a small bar keeps the
  // lesson's Back / Next at hand.
  new IntersectionObserver(([e]) => { $('lesson-mini').hidden = !lesson.active || e.isIntersecting; }).observe($('lesson'));
  // Inside the panel the arrows step too (outside it they step the search replay).
  $('lesson').addEventListener('keydown', (e) => {
    if (e.key === 'ArrowRight' || e.key === 'ArrowLeft') {
      stepLesson(e.key === 'ArrowRight' ? 1 : -1);
      e.preventDefault();
      e.stopPropagation();
    }
  });
}
