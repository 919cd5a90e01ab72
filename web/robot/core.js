// The robot simulation's own wasm module (web/pkg/amrplan_sim.js: the core with its robot
// simulation), loaded once, when the panel starts: its script is imported then too, not with the
// page, so the page's first load holds the planner's module alone. It has its own memory and its
// own panic message. The bindings below are live: they hold the module's exports once
// `loadSim()` has resolved (and are undefined before).

export let SimSession;
export let lastSimPanic;
/** `rosMapAsText(yamlText, pgmBytes)` → `{text, resolutionM}`: the ROS map readers live here. */
export let rosMapAsText;

let ready = null;

/** Loads the simulation module (once); resolves when SimSession can be used. */
export function loadSim() {
  ready ??= import('../pkg/amrplan_sim.js').then(async (mod) => {
    await mod.default();
    SimSession = mod.SimSession;
    lastSimPanic = mod.last_panic_message;
    rosMapAsText = mod.rosMapAsText;
  });
  return ready;
}
