// Every piece of the playground's state, declared in one place. Other modules read and change
// these objects (never replace them), so each field here is the only declaration of it.

import { LAYERS } from './explain.js';

/** What the user built and sees: the map's name, the query, the tool, the settings, the plan. */
export const state = {
  mapName: '',
  /** The start cell {x, y}, or null. */
  start: null,
  /** The goal cells [{x, y}], G1 first. */
  goals: [],
  tool: 'draw',
  /** What the Place tool puts down next: 'start' or 'goal'. */
  nextPlace: 'start',
  /** Brush radius, cells. */
  brush: 1,
  /** The settings object sent to the core, in its one schema (PlannerConfig; settings.js builds
   *  it from the form over the settings in effect). */
  settings: null,
  /** The cell size, metres per cell (the map's, sent beside the settings). */
  resolutionM: null,
  /** The core's full prune settings (fields the page has no control for are kept). */
  corePrune: null,
  /** The last corner-pulling corridor in use, cells (for when pulling is ticked again). */
  pullCorridor: 0,
  /** The core's TEB parameters in effect (teb_local_planner names), or null. */
  teb: null,
  /** Which layers are shown, by id (explain.js). */
  layers: Object.fromEntries(LAYERS.map((l) => [l.id, true])),
  result: null, // the last successful plan
  stale: false, // the shown paths belong to an older map or settings
  /** The stage paths of `result` as flat typed arrays. */
  paths: { search: new Int32Array(0) },
  /** The TEB band after each optimiser iteration, one Float64Array of (x, y) each. */
  tebHistory: [],
  /** The recorded search events, flat triples (kind, from, to). */
  trace: new Uint32Array(0),
  /** The first corner of a two-click rectangle, or null. */
  rectAnchor: null,
  /** The cell under the pointer, or null. */
  hover: null,
};

/** The core session, the wasm instance, the drag in progress and the preset list. */
export const app = {
  wasm: null,
  /** The wasm `Session` holding the map, its zones and settings. */
  session: null,
  /** The pointer drag in progress ({kind: 'pan' | 'pinch' | 'marker' | 'stroke' | 'rect', …}), or null. */
  drag: null,
  /** maps/index.json's entries. */
  presets: [],
};

/** The replay of the recorded search, path and band. */
export const timeline = {
  step: 0, total: 0, playing: false, lastTime: 0, carry: 0, drawn: -1,
  /** The first plan of a preset replays by itself: 'pending' (asked), 'playing' or 'off'. */
  demo: 'off',
  /** Events per second of that replay (0: the speed menu's). */
  demoRate: 0,
};
/** The map's placement on the canvas: CSS pixels per cell and the map's top-left corner. */
// `auto`: the view is the fitted one (no zoom or pan since), so it is fitted again when the map's
// area changes size (a panel, a note or the lesson card taking or giving back height).
export const view = { scale: 8, ox: 0, oy: 0, dpr: 1, fitted: false, auto: false };
/** The performance readout's recent frames. */
export const perf = { last: null, maxFrameMs: 0, maxDrawingFrameMs: 0, frames: [], drawingFrames: [] };
/** Work the next frame does: a stroke to paint, the map image to redraw, a plan to run. */
export const pending = { stroke: [], strokeBlocked: true, strokePainted: false, strokeEnd: false, mapDirty: false, replan: false };

/** The worker's side of planning: one plan in flight, the next one queued behind it. */
export const work = {
  running: false,
  again: false, // an edit came in while the worker planned: plan again when it answers
  epoch: 0, // bumped when a new map is adopted, so an answer for the old map is dropped
  mapVersion: 0, // bumped on every edit of the map, so the worker gets the map only when needed
  slowMap: false, // this map's main-thread plan was slow: plan it in the worker from now on
  busyTimer: 0,
  lastMs: 0,
};

/** The guided lesson (lesson.js): on or off, the step shown (0-based), what the page showed
 *  before it started, and a counter that drops a step's map load overtaken by a later one. */
export const lesson = { active: false, step: 0, before: null, loading: 0, /** step maps being fetched */ fetching: 0, /** map file → text */ maps: new Map() };

/** Compare mode (compare.js): plan B's choices (the settings that differ from plan A's), its own
 *  core session on a copy of the map, and its last answer. */
export const compare = {
  on: false,
  /** B's choices: algorithm, heuristic, zones ('same' | 'off' | 'wide'), prune method, spline mode. */
  b: { algorithm: 'jps', heuristic: 'octile', zones: 'same', prune: 'fixpoint', spline: 'corners' },
  session: null,
  mapVersion: -1,
  epoch: -1,
  settingsKey: '',
  /** Plan A's result B was planned beside (B is planned again when A's changes). */
  forResult: null,
  result: null,
  paths: null,
  /** The timer of a B plan asked for and not run yet. */
  timer: 0,
};

/** The MovingAI `.scen` queries (scen.js): the file, the map it names, its queries checked
 *  against the map, the one shown, and a file waiting for its map. */
export const scen = { name: '', text: '', mapFile: '', queries: [], index: -1, waiting: false, attachedTo: '' };

/** Whole-map snapshots for undo and redo. */
export const undoStack = { undo: [], redo: [] };

/**
 * The test and console hook (window.amrplan): read-only views of what the page shows, plus a few
 * helpers that boot.js adds. The fields below are written by the modules as things happen.
 */
export const api = {
  ready: false,
  lastResult: null,
  state,
  perf,
  timeline,
  lastLoadError: undefined,
  lastLinkError: undefined,
  lastSettingsError: undefined,
  lastShareLink: undefined,
  lastCancel: undefined,
  lastCrash: undefined,
  cancelledBy: undefined,
  restoredFrom: undefined,
  savedAt: undefined,
  autosaveSkipped: undefined,
  robot: undefined,
  /** The lesson step shown ({step, of, title}, 1-based), or undefined. */
  lesson: undefined,
  /** How the last frame drew the TEB trajectory: 'none', 'feasible' or 'infeasible'. */
  drawn: { teb: 'none' },
  /** The trace image's pixels as last painted (timeline.js). */
  _traceData: null,
};
