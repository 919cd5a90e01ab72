// The lesson through the paper, compare mode and MovingAI .scen queries (issue 17 items 3, 4, 5),
// driven as a user does: buttons, keys (PageDown / PageUp / Esc), deep links, the file chooser.
// Costs are checked against an independent Dijkstra written in the harness (oracleCost) and the
// .scen lengths against the benchmark file's own column, read here without the core.

import { test } from 'node:test';
import assert from 'node:assert/strict';
import { existsSync, readFileSync } from 'node:fs';
import { join } from 'node:path';
import { REPO, openPage, shot, lastResult, status, mapOf, settle, idle, oracleCost, rect, pageSuite } from './harness.mjs';

const env = pageSuite();
const PHONE = { width: 390, height: 844 };
const DESK = { width: 1280, height: 800 };
const FIX = join(REPO, 'tests', 'e2e', 'fixtures');
const MOVINGAI = join(REPO, '..', 'shared', 'movingai');

/** What the lesson shows now: its step line, title, equation and the page's layers and map. */
async function lessonView(page) {
  await idle(page);
  return page.evaluate(() => ({
    hidden: document.getElementById('lesson').hidden,
    count: document.getElementById('lesson-count').textContent,
    title: document.getElementById('lesson-title').textContent,
    eq: document.getElementById('lesson-eq').textContent,
    hash: location.hash,
    map: window.amrplan.state.mapName,
    layers: { ...window.amrplan.state.layers },
    algorithm: window.amrplan.session.settings().search.algorithm,
    ok: Boolean(window.amrplan.lastResult?.ok),
  }));
}

/** Whether the element is inside the viewport horizontally (fits a phone: no sideways scroll). */
async function fitsWidth(page, sel) {
  return page.evaluate((sel) => {
    const r = document.querySelector(sel).getBoundingClientRect();
    return r.left >= -1 && r.right <= innerWidth + 1 && document.documentElement.scrollWidth <= innerWidth + 1;
  }, sel);
}

async function skipReplay(page) {
  const skip = page.locator('#tl-skip');
  if (await skip.isVisible()) await skip.click();
  await settle(page);
}

test('lesson: the Lesson button opens step 1 (grid, zones off, later stages off); Next goes to the risk zones', async () => {
  const page = await openPage(env.browser.context, env.server.url, DESK);
  await page.click('#lesson-btn');
  let v = await lessonView(page);
  assert.equal(v.hidden, false);
  assert.match(v.count, /^Step 1 of 8/);
  assert.equal(v.hash, '#lesson=1');
  assert.equal(v.map, 'lesson-grid.map');
  assert.ok(v.ok, 'step 1 plans a path');
  assert.deepEqual(v.layers, { zones: false, explored: true, search: true, pruned: false, spline: false, teb: false });
  assert.match(v.eq, /hM\(m\) = \|xG − xm\| \+ \|yG − ym\|/);
  const r1 = await lastResult(page);
  assert.ok(r1.stages.every((s) => s.stage !== 'teb'), 'a later stage (TEB) is off, in the core too');
  // Zones off on the lesson grid: A*'s cost is the plain shortest path (the independent Dijkstra).
  assert.ok(Math.abs(r1.cost - oracleCost(await mapOf(page), { x: 2, y: 12 }, { x: 21, y: 12 })) < 1e-9);
  await skipReplay(page);
  await shot(page, 'lesson-step1-1280');

  await page.click('#lesson-next');
  v = await lessonView(page);
  assert.match(v.count, /^Step 2 of 8/);
  assert.equal(v.map, 'narrow-gaps.map');
  assert.equal(v.layers.zones, true);
  assert.equal(v.layers.spline, false);
  assert.deepEqual(page.errors, []);
  await page.close();
});

test('lesson: PageDown and PageUp step through A* and JPS; in a form control they stay the control\'s', async () => {
  const page = await openPage(env.browser.context, env.server.url, DESK, { path: '#lesson=2' });
  await page.waitForFunction(() => window.amrplan.lesson?.step === 2);
  let v = await lessonView(page);
  assert.equal(v.map, 'narrow-gaps.map');
  // The keyboard, with the focus on the map (not in a form control).
  await page.focus('#map');
  await page.keyboard.press('PageDown');
  v = await lessonView(page);
  assert.match(v.count, /^Step 3 of 8/);
  assert.equal(v.hash, '#lesson=3');
  assert.match(v.eq, /f\(m\) = h\(m\) \+ g\(m\) \+ k\(m\)/);
  assert.equal(v.algorithm, 'astar');
  await page.keyboard.press('PageDown');
  v = await lessonView(page);
  assert.match(v.title, /Jump point/);
  assert.equal(v.algorithm, 'jps');
  await page.keyboard.press('PageUp');
  v = await lessonView(page);
  assert.match(v.count, /^Step 3 of 8/);

  // In a form control PageDown belongs to the control.
  await page.focus('#algorithm');
  await page.keyboard.press('PageDown');
  assert.match((await lessonView(page)).count, /^Step 3 of 8/);

  assert.deepEqual(page.errors, []);
  await page.close();
});

test('lesson: the step dots reach pruning, the B-spline and the TEB; Leave brings the map back', async () => {
  const page = await openPage(env.browser.context, env.server.url, DESK);
  await page.selectOption('#algorithm', 'dijkstra');
  await idle(page);
  // An edit of the page's own, so there is an undo history to keep apart from the lesson's.
  await rect(page, { x: 1, y: 1 }, { x: 2, y: 1 });
  await idle(page);
  const before = await mapOf(page);
  const captionBefore = await page.textContent('#caption');
  const undoBefore = await page.isDisabled('#undo');
  assert.equal(undoBefore, false, 'the edit is undoable');
  await page.click('#lesson-btn');
  await idle(page); // the step's map is fetched first
  assert.equal(await page.isDisabled('#lesson-back'), true, 'Back is off on the first step');
  await page.click('#lesson-dots li:nth-child(5) button');
  let v = await lessonView(page);
  assert.match(v.title, /redundant/);
  assert.deepEqual([v.layers.search, v.layers.pruned, v.layers.spline, v.layers.teb], [true, true, false, false]);
  await page.click('#lesson-dots li:nth-child(6) button');
  v = await lessonView(page);
  assert.deepEqual([v.layers.pruned, v.layers.spline, v.layers.teb], [true, true, false]);
  assert.match(v.eq, /B\(u\) = Σ/);
  await page.click('#lesson-next');
  v = await lessonView(page);
  assert.match(v.title, /elastic band/);
  assert.equal(v.layers.teb, true);
  assert.equal(await page.isDisabled('#undo'), true, 'a lesson step is not an undo step');
  const r = await lastResult(page);
  assert.ok(r.stages.some((s) => s.stage === 'teb'), 'the TEB step runs the TEB stage');

  await page.click('#lesson-leave');
  v = await lessonView(page);
  assert.equal(v.hidden, true);
  assert.equal(v.hash, '');
  assert.equal(v.map, 'demo-small.map');
  assert.deepEqual((await mapOf(page)).blocked, before.blocked, 'the map from before the lesson is back');
  assert.ok(Object.values(v.layers).every(Boolean), 'every layer is back on');
  assert.equal(v.algorithm, 'dijkstra', 'the settings from before the lesson are back');
  assert.ok(captionBefore.length > 10, `the preset's prompt was under the menu: "${captionBefore}"`);
  assert.equal(await page.textContent('#caption'), captionBefore, "the preset's prompt is back");
  assert.equal(await page.isDisabled('#undo'), undoBefore, 'the undo history from before the lesson is back');
  await page.click('#undo');
  await idle(page);
  assert.notDeepEqual((await mapOf(page)).blocked, before.blocked, "undo takes back the page's own edit, not a lesson step");
  assert.deepEqual(page.errors, []);
  await page.close();
});

test('lesson: a deep link #lesson=3 opens that step; Esc leaves it for the normal page', async () => {
  const page = await openPage(env.browser.context, env.server.url, PHONE, { path: '#lesson=3' });
  await page.waitForFunction(() => window.amrplan.lesson?.step === 3);
  const v = await lessonView(page);
  assert.match(v.count, /^Step 3 of 8/);
  assert.equal(v.map, 'fig10a-three-obstacles.map');
  assert.deepEqual(v.layers, { zones: true, explored: true, search: true, pruned: false, spline: false, teb: false });
  // A*'s cost on the step's map is the optimum (the independent Dijkstra).
  const r = await lastResult(page);
  const map = await mapOf(page);
  assert.ok(Math.abs(r.cost - oracleCost(map, { x: 0, y: 0 }, { x: 49, y: 49 })) < 1e-9);
  await skipReplay(page);
  await page.evaluate(() => scrollTo(0, 0));
  assert.ok(await fitsWidth(page, '#lesson'), 'the lesson card fits a phone');
  const mapTop = await page.evaluate(() => document.getElementById('map').getBoundingClientRect().top);
  assert.ok(mapTop < 844 * 0.6, `the map starts on the first screen (${mapTop} px)`);
  await shot(page, 'lesson-step3-390');
  await page.focus('#map');
  await page.keyboard.press('Escape');
  const after = await lessonView(page);
  assert.equal(after.hidden, true);
  assert.equal(after.map, 'demo-small.map');
  assert.equal(after.hash, '');
  assert.deepEqual(page.errors, []);
  await page.close();
});

test('lesson: the robot step opens the robot panel with the Fig. 11 scenario', async () => {
  const page = await openPage(env.browser.context, env.server.url, DESK, { path: '#lesson=8' });
  await page.waitForFunction(() => window.amrplan.lesson?.step === 8);
  await page.waitForFunction(() => window.amrplan.robot?.state?.scenario?.file === 'fig11-paper.json' && window.amrplan.robot.session, null, { timeout: 15000 });
  const v = await lessonView(page);
  assert.match(v.title, /robot/);
  assert.match(v.eq, /ω = \(VR − VL\) \/ D/);
  assert.equal(await page.inputValue('#robot-scenario'), 'fig11-paper.json');
  const inView = await page.evaluate(() => {
    const r = document.getElementById('robot-panel').getBoundingClientRect();
    return r.top < innerHeight && r.bottom > 0;
  });
  assert.ok(inView, 'the robot panel is scrolled into view');
  // The card is out of sight now: the small lesson bar keeps Back / Next at hand.
  await page.waitForSelector('#lesson-mini', { state: 'visible' });
  await shot(page, 'lesson-robot-1280');
  // A step fetches its map before it shows (step 7's is not cached yet): wait for the step.
  await page.click('#lesson-mini-back');
  await page.waitForFunction(() => window.amrplan.lesson?.step === 7);
  assert.match((await lessonView(page)).count, /^Step 7 of 8/);
  await page.keyboard.press('PageDown');
  await page.waitForFunction(() => window.amrplan.lesson?.step === 8);
  assert.match((await lessonView(page)).count, /^Step 8 of 8/);
  assert.deepEqual(page.errors, []);
  await page.close();
});

/** The difference table as the page shows it: metric → [A, B, B − A] texts. */
async function compareTable(page) {
  await idle(page);
  await page.waitForFunction(() => !document.getElementById('compare-table').hidden);
  return page.evaluate(() => Object.fromEntries([...document.querySelectorAll('#compare-table tbody tr')]
    .map((tr) => [tr.dataset.metric, [...tr.querySelectorAll('td')].map((td) => td.textContent)])));
}

test('compare: plan B beside plan A, the difference table from both core reports, B drawn dashed', async () => {
  const page = await openPage(env.browser.context, env.server.url, DESK);
  const a = await lastResult(page);
  await page.click('#compare-btn');
  await page.selectOption('#cmp-algorithm', 'dijkstra');
  let t = await compareTable(page);
  // Dijkstra and A* are both optimal: the same cost, and Dijkstra expands at least as much.
  assert.equal(t.cost[0], a.cost.toFixed(3));
  assert.equal(t.cost[1], a.cost.toFixed(3));
  assert.match(t.cost[2], /^±0\.000$/);
  assert.ok(Number(t.expanded[1]) >= Number(t.expanded[0]));
  assert.equal(t.expanded[0], String(a.expanded));
  assert.ok(t.length && t.turn && t.clearance && t.compute, 'length, turn, clearance and compute rows');
  const legend = await page.evaluate(() => [...document.querySelectorAll('#legend .key')].map((k) => k.dataset.key));
  assert.ok(legend.includes('plan-a') && legend.includes('plan-b'), `legend keys ${legend}`);

  // B without zones: its cost is the plain shortest path of the independent Dijkstra.
  await page.selectOption('#cmp-zones', 'off');
  await page.selectOption('#cmp-algorithm', 'greedy');
  await page.selectOption('#cmp-algorithm', 'astar');
  t = await compareTable(page);
  const map = await mapOf(page);
  const bare = { ...map, zones: map.zones.map((z) => (z === 3 ? 3 : 0)), k: map.blocked.map(() => 0) };
  const want = oracleCost(bare, a.start, a.goals[0]);
  assert.equal(t.cost[1], want.toFixed(3));
  assert.equal(t.cost[2], `${want - a.cost < 0 ? '−' : '+'}${Math.abs(want - a.cost).toFixed(3)}`);
  const b = await page.evaluate(() => window.amrplan.compare.result);
  assert.equal(t.compute[1], b.totalMs.toFixed(1), 'compute time from B\'s own report');

  // B's dashed stroke is on the canvas in its colour.
  const orange = await page.evaluate(() => {
    const c = document.getElementById('map');
    const d = c.getContext('2d').getImageData(0, 0, c.width, c.height).data;
    let n = 0;
    for (let i = 0; i < d.length; i += 4) if (Math.abs(d[i] - 0xd9) < 12 && Math.abs(d[i + 1] - 0x73) < 12 && Math.abs(d[i + 2] - 0x0d) < 12) n++;
    return n;
  });
  assert.ok(orange > 50, `plan B drawn (${orange} px)`);
  await shot(page, 'compare-1280');

  // A greedy B: no cost guarantee, never cheaper than the optimum.
  await page.selectOption('#cmp-zones', 'same');
  await page.selectOption('#cmp-algorithm', 'greedy');
  t = await compareTable(page);
  assert.ok(Number(t.cost[1]) >= Number(t.cost[0]) - 1e-9);
  // Off again: no table, no B in the legend.
  await page.click('#compare-btn');
  await settle(page);
  assert.equal(await page.isHidden('#compare-table'), true);
  assert.equal(await page.locator('#legend [data-key="plan-b"]').count(), 0);
  assert.deepEqual(page.errors, []);
  await page.close();
});

test('compare: fits a phone and follows an edit of the map', async () => {
  const page = await openPage(env.browser.context, env.server.url, PHONE);
  const a0 = await lastResult(page);
  await page.click('#compare-btn');
  await page.selectOption('#cmp-algorithm', 'dijkstra');
  let t = await compareTable(page);
  assert.equal(t.cost[1], a0.cost.toFixed(3));
  // A block on A's path: A pays more, and B (optimal too) follows A's edited map to the same cost.
  const p = a0.pathCells;
  const mid = { x: p[(p.length >> 2) * 2], y: p[(p.length >> 2) * 2 + 1] };
  await page.evaluate(() => scrollTo(0, 0));
  await page.focus('#map');
  await rect(page, { x: mid.x - 1, y: mid.y - 1 }, { x: mid.x + 1, y: mid.y + 1 });
  const a = await lastResult(page);
  assert.ok(a.ok, a.error);
  assert.ok(a.cost > a0.cost + 1e-9, `the block is on A's path (${a0.cost} → ${a.cost})`);
  t = await compareTable(page);
  assert.equal(t.cost[0], a.cost.toFixed(3));
  assert.equal(t.cost[1], a.cost.toFixed(3), 'B planned again on the edited map');
  assert.equal(t.cost[2], '±0.000', 'equal optimal costs differ by nothing, whatever their last bits');
  await page.locator('#compare-box').scrollIntoViewIfNeeded();
  assert.ok(await fitsWidth(page, '#compare-table'), 'the difference table fits 390 px');
  await shot(page, 'compare-390');
  assert.deepEqual(page.errors, []);
  await page.close();
});

/** A .scen's queries read here, without the core: start, goal and column 9. */
function scenLines(file) {
  return readFileSync(file, 'utf8').trim().split('\n').slice(1).map((l) => {
    const f = l.trim().split(/\s+/);
    return { start: { x: +f[4], y: +f[5] }, goal: { x: +f[6], y: +f[7] }, optimal: +f[8] };
  });
}

async function readout(page) {
  await idle(page);
  await page.waitForFunction(() => !/planning/.test(document.getElementById('scen-readout').textContent));
  return page.evaluate(() => ({
    text: document.getElementById('scen-readout').textContent,
    verdict: document.getElementById('scen-readout').dataset.verdict,
    start: window.amrplan.state.start,
    goals: window.amrplan.state.goals,
    pos: document.getElementById('scen-pos').textContent,
  }));
}

test('.scen: the file chooser takes a benchmark file, asks for its map, and the queries match with the MovingAI rule', async (t) => {
  const scenFile = join(MOVINGAI, 'random-32-32-20-cmapf-random-1.scen');
  if (!existsSync(scenFile)) { t.skip(`no MovingAI data at ${MOVINGAI}`); return; }
  const want = scenLines(scenFile);
  const page = await openPage(env.browser.context, env.server.url, DESK);
  let chooser = page.waitForEvent('filechooser');
  await page.click('label.file-button');
  await (await chooser).setFiles(scenFile);
  await page.waitForFunction(() => /random-32-32-20\.map/.test(document.getElementById('status').textContent));
  assert.match((await status(page)).text, /open it too/);
  chooser = page.waitForEvent('filechooser');
  await page.click('label.file-button');
  await (await chooser).setFiles(join(MOVINGAI, 'random-32-32-20.map'));
  await page.waitForFunction(() => window.amrplan.scen?.count > 0);
  let r = await readout(page);
  assert.deepEqual(r.start, want[0].start);
  assert.deepEqual(r.goals, [want[0].goal]);
  assert.equal(r.pos, `1 / ${want.length}`);
  assert.equal(r.verdict, 'by-design', 'zones on: differs by design');
  assert.match(r.text, /risk zones are on/);

  await page.click('#scen-rule');
  for (let i = 0; i < 3; i++) {
    r = await readout(page);
    assert.deepEqual(r.start, want[i].start);
    assert.equal(r.verdict, 'match', r.text);
    const res = await lastResult(page);
    const ours = res.stages.find((s) => s.stage === 'search').lengthCells;
    assert.ok(Math.abs(ours - want[i].optimal) <= 1e-6 * want[i].optimal, `query ${i + 1}: ${ours} vs ${want[i].optimal}`);
    await page.click('#scen-next');
  }
  await shot(page, 'scen-1280');
  await page.click('#scen-prev');
  await page.click('#scen-prev');
  await page.click('#scen-prev');
  await page.click('#scen-prev');
  r = await readout(page);
  assert.equal(r.pos, `${want.length} / ${want.length}`, 'prev from the first wraps to the last');
  assert.deepEqual(r.start, want[want.length - 1].start);
  // The one failed request: the page looked for the map in maps/ before asking for it.
  assert.deepEqual(page.errors.filter((e) => !/status of 404/.test(e)), []);
  await page.close();
});

test('.scen: picked with its map, on a phone; a .scen for a map in maps/ fetches it; a bad line is named', async (t) => {
  const page = await openPage(env.browser.context, env.server.url, PHONE);
  // Its map is in maps/: fetched by the name the file gives. The corridors' lengths are exact
  // (a straight free corridor of 8 cells, one of 2: the octile lower bound is reached).
  await page.setInputFiles('#file', join(FIX, 'maze-31-corridors.scen'));
  await page.waitForFunction(() => window.amrplan.scen?.count === 2);
  assert.equal(await page.evaluate(() => window.amrplan.state.mapName), 'maze-31.map');
  let r = await readout(page);
  // The default inner zone fills the maze's 1-cell corridors: no path, and the page says why.
  assert.equal(r.verdict, 'by-design', r.text);
  assert.match(r.text, /no path/);
  await page.click('#scen-rule');
  r = await readout(page);
  assert.equal(r.verdict, 'match', r.text);
  assert.match(r.text, /benchmark optimal 8\.000000 cells · ours 8\.000000/);
  await page.click('#scen-next');
  r = await readout(page);
  assert.match(r.text, /ours 2\.000000/);
  await page.locator('#scen-box').scrollIntoViewIfNeeded();
  assert.ok(await fitsWidth(page, '#scen-box'), 'the picker fits 390 px');
  await shot(page, 'scen-390');

  await page.setInputFiles('#file', join(FIX, 'bad-fields.scen'));
  await page.waitForFunction(() => /bad-fields/.test(window.amrplan.lastLoadError || ''));
  const s = await status(page);
  assert.ok(s.error);
  assert.match(s.text, /line 3/);
  assert.match(s.text, /9 fields/);

  const scenFile = join(MOVINGAI, 'room-32-32-4-cmapf-random-1.scen');
  if (existsSync(scenFile)) {
    await page.setInputFiles('#file', [scenFile, join(MOVINGAI, 'room-32-32-4.map')]);
    await page.waitForFunction(() => window.amrplan.state.mapName === 'room-32-32-4.map' && window.amrplan.scen?.count > 0);
    r = await readout(page);
    assert.deepEqual(r.start, scenLines(scenFile)[0].start);
  } else t.diagnostic(`no MovingAI data at ${MOVINGAI}: the two-file pick was not tried`);
  assert.deepEqual(page.errors, []);
  await page.close();
});
