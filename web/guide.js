// The first 30 seconds: the first-visit panel (dismissed once, remembered in this browser) and
// the caption under the preset menu, which keeps the preset's teaching prompt until the first
// edit of its map.

import { $ } from './dom.js';

const WELCOME_KEY = 'amrplan.welcome.v1';

/** Shows the first-visit panel unless it was dismissed before in this browser. */
export function installWelcome() {
  const panel = $('welcome');
  if (!panel) return;
  let seen = false;
  try { seen = localStorage.getItem(WELCOME_KEY) === 'dismissed'; } catch { /* storage off: show it */ }
  panel.hidden = seen;
  $('welcome-close').addEventListener('click', () => {
    panel.hidden = true;
    try { localStorage.setItem(WELCOME_KEY, 'dismissed'); } catch { /* kept for this visit only */ }
    // The map got the panel's height: fit it again.
    window.dispatchEvent(new Event('resize'));
  });
}

/** The preset whose prompt the caption shows, until its map is edited. */
const caption = { preset: null, edited: false };

/** Puts a preset's teaching prompt under the menu (null: a map that is not a preset). */
export function showPresetCaption(preset) {
  caption.preset = preset;
  caption.edited = false;
  renderCaption();
}

/** The caption's state, to put back later with {@link restoreCaption} (the lesson keeps it). */
export function captionState() {
  return { ...caption };
}

/** Puts back a state from {@link captionState}. */
export function restoreCaption(saved) {
  caption.preset = saved?.preset ?? null;
  caption.edited = Boolean(saved?.edited);
  renderCaption();
}

/** The map was edited: the prompt gives way to a line saying how to get the preset back. */
export function captionEdited() {
  if (!caption.preset || caption.edited) return;
  caption.edited = true;
  renderCaption();
}

function renderCaption() {
  const el = $('caption');
  if (!el) return;
  const p = caption.preset;
  let text = '';
  if (p && !caption.edited) text = `${p.title}: ${p.description || ''}`;
  else if (p) text = `Your edit of “${p.title}”. Undo goes back; choosing the preset again reloads it.`;
  el.textContent = text;
  el.title = text;
  el.dataset.state = p ? (caption.edited ? 'edited' : 'prompt') : 'none';
}
