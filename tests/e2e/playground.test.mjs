// The playground page (issue 7) driven like a user in headless Chromium: pointer drags that
// draw obstacles, algorithm switches checked against an independent Dijkstra, the risk-zone
// slider, the animation timeline, the help dialog, a phone-sized viewport and a 1024×1024 map.
// Screenshots of every state go to target/e2e/.

import { test } from 'node:test';
import assert from 'node:assert/strict';
import { openPage, shot, cellPoint, clickCell, lastResult, status, mapOf, oracleCost, walk, settle, idle, setRange, rect, pageSuite } from './harness.mjs';

const env = pageSuite();

/** A fresh 40×24 empty map with S at the left and G1 at the right, planned. */
async function emptyMap(page, w = 40, h = 24) {
  await page.click('#new-map-btn');
  await page.fill('#new-w', String(w));
  await page.fill('#new-h', String(h));
  await page.click('#new-ok');
  const r = await lastResult(page);
  assert.ok(r && r.ok, `plan on the new map: ${r && r.error}`);
  return r;
}

async function drag(page, from, to, steps = 6) {
  const a = await cellPoint(page, from.x, from.y);
  const b = await cellPoint(page, to.x, to.y);
  await page.mouse.move(a.x, a.y);
  await page.mouse.down();
  await page.mouse.move(b.x, b.y, { steps });
  await page.mouse.up();
  await settle(page);
}

test('a wall drawn across the path by a pointer drag is avoided', async () => {
  const page = await openPage(env.browser.context, env.server.url);
  const r0 = await emptyMap(page);
  const { y: sy } = r0.start;
  // A vertical wall through the middle, leaving a gap at the bottom, drawn with a fast drag
  // (few pointer samples): the stroke must still be gap-free.
  await page.keyboard.press('b');
  await setRange(page, '#brush', 0);
  await drag(page, { x: 20, y: 0 }, { x: 20, y: 20 }, 3);
  const map = await mapOf(page);
  for (let y = 0; y <= 20; y++) assert.equal(map.blocked[y * map.width + 20], 1, `wall cell (20, ${y})`);
  const r = await lastResult(page);
  assert.ok(r.ok, r.error);
  assert.notDeepEqual(r.pathCells, r0.pathCells, 'the path changed');
  assert.ok(walk(map, r.pathCells) !== null, 'the new path crosses no obstacle');
  const truth = oracleCost(map, r.start, r.goals[0]);
  assert.ok(Math.abs(r.cost - truth) < 1e-9, `${r.cost} vs oracle ${truth}`);
  assert.ok(r.cost > r0.cost, 'the detour is longer');
  assert.ok(r.pathCells.some((v, i) => i % 2 === 1 && v > 20), 'the path goes round the bottom of the wall');
  console.log(`# start row ${sy}: cost ${r0.cost.toFixed(3)} → ${r.cost.toFixed(3)}; screenshot ${await shot(page, 'playground-wall')}`);

  // Closing the gap makes the goal unreachable: the page says so and keeps the old path.
  await page.keyboard.press('r');
  await drag(page, { x: 20, y: 21 }, { x: 20, y: 23 }, 2);
  const bad = await lastResult(page);
  assert.equal(bad.ok, false);
  const s = await status(page);
  assert.ok(s.error && /cannot be reached/.test(s.text), s.text);
  const kept = await page.evaluate(() => window.amrplan.state.result.cost);
  assert.equal(kept, r.cost, 'the previous result stays on screen');
  console.log(`# screenshot ${await shot(page, 'playground-unreachable')}`);

  // Erasing a stretch of the wall wider than the inner zone opens it again.
  await page.keyboard.press('e');
  await drag(page, { x: 20, y: 8 }, { x: 20, y: 13 }, 2);
  const open = await lastResult(page);
  assert.ok(open.ok, open.error);
  assert.ok(Math.abs(open.cost - oracleCost(await mapOf(page), open.start, open.goals[0])) < 1e-9);
  assert.deepEqual(page.errors, []);
  await page.close();
});

test('Dijkstra, A* and JPS show the same optimal cost as an independent Dijkstra', async () => {
  const page = await openPage(env.browser.context, env.server.url);
  await page.selectOption('#preset', { index: 2 });
  await page.waitForFunction(() => window.amrplan.lastResult && window.amrplan.state.mapName.startsWith('maze'));
  const map = await mapOf(page);
  const costs = {};
  for (const [key, algo] of [['1', 'dijkstra'], ['2', 'astar'], ['3', 'jps']]) {
    await page.locator('#map').focus();
    await page.keyboard.press(key);
    const r = await lastResult(page);
    assert.equal(await page.locator('#algorithm').inputValue(), algo);
    assert.ok(r.ok, r.error);
    const truth = oracleCost(map, r.start, r.goals[0]);
    assert.ok(Math.abs(r.cost - truth) < 1e-9, `${algo}: ${r.cost} vs ${truth}`);
    const shown = await page.locator('#metrics tr[data-metric="cost"] td[data-stage="search"]').textContent();
    assert.equal(shown, r.cost.toFixed(3), `${algo}: the table shows the cost`);
    costs[algo] = { cost: r.cost, expanded: r.expanded, ran: r.algorithm };
    await shot(page, `playground-algo-${algo}`);
  }
  assert.ok(costs.dijkstra.expanded >= costs.astar.expanded, `Dijkstra expands at least as many cells as A*: ${JSON.stringify(costs)}`);
  assert.deepEqual([costs.dijkstra.ran, costs.astar.ran, costs.jps.ran], ['dijkstra', 'astar', 'jps'], 'each algorithm really ran');
  console.log(`# ${JSON.stringify(costs)}`);
  await page.close();
});

test('the timeline steps forward and back over the recorded plan', async () => {
  const page = await openPage(env.browser.context, env.server.url);
  const r = await lastResult(page);
  assert.ok(r.ok, r.error);
  const tl = async () => page.evaluate(() => ({ ...window.amrplan.timeline }));
  const t0 = await tl();
  assert.ok(t0.total > 1, `the timeline has ${t0.total} steps`);
  assert.equal(t0.step, t0.total, 'instant speed shows the finished plan');
  await page.click('#tl-back');
  await page.click('#tl-back');
  assert.equal((await tl()).step, t0.total - 2);
  await page.click('#tl-fwd');
  assert.equal((await tl()).step, t0.total - 1);
  await page.locator('#map').focus();
  await page.keyboard.press('ArrowLeft');
  assert.equal((await tl()).step, t0.total - 2);
  assert.equal(await page.locator('#tl-out').getAttribute('data-step'), String(t0.total - 2));
  // Scrub to the middle and screenshot the half-drawn path.
  await setRange(page, '#tl-scrub', Math.floor(t0.total / 2));
  assert.equal((await tl()).step, Math.floor(t0.total / 2));
  console.log(`# screenshot ${await shot(page, 'playground-timeline-half')}`);
  // Play at a slow speed: the position moves forward on its own, and pause stops it.
  await page.selectOption('#tl-speed', '120');
  await setRange(page, '#tl-scrub', 0);
  await page.click('#tl-play');
  await page.waitForFunction(() => window.amrplan.timeline.step > 0);
  await page.click('#tl-play');
  const paused = (await tl()).step;
  await page.waitForTimeout(150);
  assert.equal((await tl()).step, paused, 'paused stays put');
  await page.close();
});

test('the inner-zone slider changes the zones and the path keeps the new clearance', async () => {
  const page = await openPage(env.browser.context, env.server.url);
  await page.selectOption('#preset', { index: 1 });
  await page.waitForFunction(() => window.amrplan.state.mapName === 'narrow-gaps.map' && window.amrplan.lastResult);
  const before = await lastResult(page);
  const map1 = await mapOf(page);
  assert.ok(before.ok, before.error);
  // Clearance by brute force: the distance from the path's polyline (through the cell centres)
  // to every obstacle-cell centre, independent of the core's distance field.
  const segDist = (px, py, ax, ay, bx, by) => {
    const dx = bx - ax, dy = by - ay, l2 = dx * dx + dy * dy;
    const t = l2 > 0 ? Math.max(0, Math.min(1, ((px - ax) * dx + (py - ay) * dy) / l2)) : 0;
    return Math.hypot(px - (ax + t * dx), py - (ay + t * dy));
  };
  const minClearance = (map, cells) => {
    let best = Infinity;
    for (let i = 0; i < map.blocked.length; i++) {
      if (!map.blocked[i]) continue;
      const ox = i % map.width, oy = Math.floor(i / map.width);
      for (let j = 0; j + 3 < cells.length; j += 2) best = Math.min(best, segDist(ox, oy, cells[j], cells[j + 1], cells[j + 2], cells[j + 3]));
    }
    return best;
  };
  assert.ok(minClearance(map1, before.pathCells) > 1, 'inner zone 1: every path cell is more than 1 cell from an obstacle');
  await shot(page, 'playground-inner-1');

  await setRange(page, '#inner', 2);
  const r = await lastResult(page);
  const map2 = await mapOf(page);
  assert.deepEqual(await page.evaluate(() => window.amrplan.session.settings().risk.inner_width), { value: 2, unit: 'cells' });
  assert.notDeepEqual(map2.zones, map1.zones, 'the zones changed');
  assert.ok(map2.zones.filter((z) => z === 2).length > map1.zones.filter((z) => z === 2).length, 'the inner zone grew');
  assert.ok(r.ok, r.error);
  assert.notDeepEqual(r.pathCells, before.pathCells, 'the path changed (the 3-cell gap closed)');
  const c2 = minClearance(map2, r.pathCells);
  assert.ok(c2 > 2, `inner zone 2: the path keeps more than 2 cells of clearance (${c2})`);
  assert.ok(Math.abs(r.stages[0].minClearanceCells - c2) < 1e-9, `the table's clearance ${r.stages[0].minClearanceCells} vs ${c2}`);
  assert.ok(Math.abs(r.cost - oracleCost(map2, r.start, r.goals[0])) < 1e-9);
  console.log(`# inner 1 → 2: cost ${before.cost.toFixed(3)} → ${r.cost.toFixed(3)}, clearance ${c2.toFixed(2)} cells; screenshot ${await shot(page, 'playground-inner-2')}`);

  // Wider still closes every gap of one wall: the page says why and keeps the last path.
  await setRange(page, '#inner', 3);
  const none = await lastResult(page);
  assert.equal(none.ok, false);
  assert.match((await status(page)).text, /cannot be reached/);
  await shot(page, 'playground-inner-3');
  await page.close();
});

test('pruning and the B-spline follow the search path (never longer, same ends)', async () => {
  const page = await openPage(env.browser.context, env.server.url);
  const r = await lastResult(page);
  assert.ok(r.ok, r.error);
  const by = Object.fromEntries(r.stages.map((st) => [st.stage, st]));
  assert.deepEqual(Object.keys(by), ['search', 'pruned', 'spline', 'teb'], `stages ${Object.keys(by)}; ${r.splineError || ''}`);
  assert.ok(by.pruned.nodes < by.search.nodes, 'pruning removes nodes');
  assert.ok(by.pruned.lengthCells <= by.search.lengthCells + 1e-9, 'the pruned path is never longer');
  const { pruned, spline } = await page.evaluate(() => ({
    pruned: Array.from(window.amrplan.session.prunedPath()),
    spline: Array.from(window.amrplan.session.splinePath()),
  }));
  // Fractional cells (centres at +0.5): corner pulling moves the bends off the centres.
  assert.deepEqual(pruned.slice(0, 2), [r.start.x + 0.5, r.start.y + 0.5]);
  assert.deepEqual(pruned.slice(-2), [r.goals[0].x + 0.5, r.goals[0].y + 0.5]);
  assert.ok(Math.hypot(spline[0] - r.start.x - 0.5, spline[1] - r.start.y - 0.5) < 1e-6, 'the spline starts at S');
  assert.ok(Math.hypot(spline.at(-2) - r.goals[0].x - 0.5, spline.at(-1) - r.goals[0].y - 0.5) < 1e-6, 'and ends at G1');
  // The spline keeps out of the inner zone: at least the inner width from every obstacle centre.
  const map = await mapOf(page);
  const inner = (await page.evaluate(() => window.amrplan.session.settings())).risk.inner_width.value;
  for (let i = 0; i < spline.length; i += 2) {
    for (let j = 0; j < map.blocked.length; j++) {
      if (!map.blocked[j]) continue;
      const d = Math.hypot(spline[i] - (j % map.width) - 0.5, spline[i + 1] - Math.floor(j / map.width) - 0.5);
      assert.ok(d >= inner - 1e-6, `spline sample ${i / 2} is ${d} cells from an obstacle`);
    }
  }
  await page.close();
});

test('the TEB stage gives a timed trajectory whose band the timeline replays', async () => {
  const page = await openPage(env.browser.context, env.server.url);
  const r = await lastResult(page);
  assert.ok(r.ok, r.error);
  const teb = r.stages.find((st) => st.stage === 'teb');
  assert.ok(teb, `stages: ${r.stages.map((st) => st.stage)}; tebError: ${r.tebError}`);
  assert.ok(teb.timeS > 0 && teb.nodes >= 3, JSON.stringify(teb));
  const poses = await page.evaluate(() => Array.from(window.amrplan.session.tebPoses()));
  const n = poses.length / 4;
  assert.equal(n, teb.nodes);
  // Times increase along the trajectory; it starts at S and ends at G1 (cell centres at +0.5).
  for (let i = 1; i < n; i++) assert.ok(poses[4 * i + 3] > poses[4 * (i - 1) + 3], `time at pose ${i}`);
  assert.ok(Math.hypot(poses[0] - (r.start.x + 0.5), poses[1] - (r.start.y + 0.5)) < 1e-6);
  assert.ok(Math.hypot(poses[4 * (n - 1)] - (r.goals[0].x + 0.5), poses[4 * (n - 1) + 1] - (r.goals[0].y + 0.5)) < 1e-6);
  assert.ok(r.tebSnapshots > 1, `${r.tebSnapshots} band snapshots`);
  // Step back into the band's iterations: the timeline total counts them.
  const tl = await page.evaluate(() => ({ ...window.amrplan.timeline }));
  await page.click('#tl-back');
  assert.equal(await page.evaluate(() => window.amrplan.timeline.step), tl.total - 1);
  await shot(page, 'playground-teb-band');
  const row = `${await page.locator('#metrics th[data-stage="teb"]').textContent()} ${await page.locator('#metrics tr[data-metric="time"]').textContent()}`;
  assert.match(row, /TEB.* s.*\d\.\d\d/);
  // Turning the layer off drops the stage.
  await page.click('#layer-teb');
  const off = await lastResult(page);
  assert.ok(!off.stages.some((st) => st.stage === 'teb'));
  await page.close();
});

test('? opens the help dialog and Escape closes it', async () => {
  const page = await openPage(env.browser.context, env.server.url);
  await page.locator('#map').focus();
  await page.keyboard.press('?');
  assert.ok(await page.locator('#help').isVisible());
  assert.match(await page.locator('#help').textContent(), /Shortcuts|shortcut|Space/);
  console.log(`# screenshot ${await shot(page, 'playground-help')}`);
  await page.keyboard.press('Escape');
  assert.equal(await page.locator('#help').isVisible(), false);
  await page.close();
});

test('dark mode follows prefers-color-scheme and reduced motion skips the animation', async () => {
  const page = await openPage(env.browser.context, env.server.url, null, { media: { colorScheme: 'dark', reducedMotion: 'reduce' } });
  const bg = await page.evaluate(() => getComputedStyle(document.body).backgroundColor);
  const [r, g, b] = bg.match(/\d+/g).map(Number);
  assert.ok(r + g + b < 150, `dark background ${bg}`);
  // The map image comes from wasm memory in the dark palette: a free cell is dark too.
  const free = await page.evaluate(() => {
    const s = window.amrplan.session;
    const zones = s.zones();
    const i = zones.indexOf(0);
    return Array.from(s.rgba().slice(4 * i, 4 * i + 3));
  });
  assert.ok(free[0] + free[1] + free[2] < 200, `free cell colour ${free}`);
  await page.selectOption('#tl-speed', '20');
  await page.click('#tl-back');
  await page.click('#tl-play');
  await settle(page);
  const tl = await page.evaluate(() => ({ ...window.amrplan.timeline }));
  assert.equal(tl.step, tl.total, 'reduced motion: play jumps to the end');
  console.log(`# screenshot ${await shot(page, 'playground-dark')}`);
  await page.close();
});

test('a phone-sized viewport still shows the map and the controls', async () => {
  const page = await openPage(env.browser.context, env.server.url, { width: 390, height: 844 });
  const box = await page.locator('#map').boundingBox();
  assert.ok(box && box.width >= 300 && box.height >= 250, `map box ${JSON.stringify(box)}`);
  for (const sel of ['[data-tool="brush"]', '#tl-play', '#help-btn']) {
    const b = await page.locator(sel).boundingBox();
    assert.ok(b && b.width >= 24 && b.height >= 24, `${sel} is a target of at least 24 px: ${JSON.stringify(b)}`);
  }
  const docWidth = await page.evaluate(() => document.documentElement.scrollWidth);
  assert.ok(docWidth <= 390 + 1, `no horizontal scrolling (${docWidth} px)`);
  // Tapping two cells plans a path here too.
  await page.keyboard.press('p');
  await clickCell(page, 1, 1);
  await clickCell(page, 30, 20);
  const r = await lastResult(page);
  assert.ok(r.ok, r.error);
  console.log(`# screenshot ${await shot(page, 'playground-phone')}`);
  await page.locator('#algorithm').scrollIntoViewIfNeeded();
  assert.ok(await page.locator('#algorithm').isVisible());
  await shot(page, 'playground-phone-controls');
  await page.close();
});

test('50×50 and 512×512 edits replan every stage within a frame; the readout reports it', async () => {
  const page = await openPage(env.browser.context, env.server.url);
  const figures = {};
  for (const n of [50, 512]) {
    await emptyMap(page, n, n);
    await page.keyboard.press('b');
    const a = await cellPoint(page, Math.floor(n * 0.5), Math.floor(n * 0.1));
    const b = await cellPoint(page, Math.floor(n * 0.5), Math.floor(n * 0.9));
    await page.mouse.move(a.x, a.y);
    await page.mouse.down();
    await page.mouse.move(b.x, b.y, { steps: 20 });
    await page.mouse.up();
    await settle(page);
    const perf = await page.evaluate(() => ({ frames: window.amrplan.perf.drawingFrames.slice(), last: window.amrplan.perf.last }));
    const r = await lastResult(page);
    assert.ok(r.ok, r.error);
    assert.ok(perf.frames.length >= 5, `${n}: ${perf.frames.length} frames measured`);
    const sorted = perf.frames.slice().sort((x, y) => x - y);
    figures[n] = { frames: sorted.length, median: sorted[sorted.length >> 1], max: sorted[sorted.length - 1], planMs: perf.last.planMs };
    await shot(page, `playground-edit-${n}`);
  }
  for (const [n, f] of Object.entries(figures)) {
    console.log(`# ${n}×${n} stroke, replanning every frame: ${f.frames} frames, median ${f.median.toFixed(1)} ms, max ${f.max.toFixed(1)} ms (budgets: 16 ms at 50×50, 100 ms at 512×512; printed, not asserted)`);
  }
  await page.close();
});

test('a 1024×1024 map is editable and the performance readout reports the frame times', async () => {
  const page = await openPage(env.browser.context, env.server.url);
  await emptyMap(page, 1024, 1024);
  await page.keyboard.press('b');
  // A long scribble across the map in many small moves, as a user drawing would make.
  const a = await cellPoint(page, 100, 100);
  const b = await cellPoint(page, 900, 900);
  await page.mouse.move(a.x, a.y);
  await page.mouse.down();
  await page.mouse.move(b.x, a.y + 40, { steps: 40 });
  await page.mouse.move(b.x - 60, b.y, { steps: 40 });
  await page.mouse.up();
  await settle(page);
  const max = Number(await page.locator('#perf').getAttribute('data-max-drawing-frame-ms'));
  const frames = await page.evaluate(() => window.amrplan.perf.drawingFrames.slice());
  const replan = await page.evaluate(() => window.amrplan.lastResult.planMs);
  assert.ok(Number.isFinite(max) && frames.length > 10, `readout: ${max} ms over ${frames.length} frames`);
  const map = await mapOf(page);
  assert.ok(map.blocked.some((v) => v === 1), 'the stroke painted obstacles');
  const r = await lastResult(page);
  assert.ok(r.ok, r.error);
  // The route is longer than the TEB's horizon: the band covers the horizon, and the page says so
  // in the table (badge and note, the core's words) and where the band ends.
  const teb = r.stages.find((st) => st.stage === 'teb');
  const horizon = await page.evaluate(() => window.amrplan.state.settings.stages.teb_horizon_m);
  assert.ok(teb.routeM > teb.coveredM, `route ${teb.routeM} m, covered ${teb.coveredM} m`);
  assert.ok(Math.abs(teb.coveredM - horizon) < 1e-6, `covered ${teb.coveredM} m, horizon ${horizon} m`);
  assert.match(teb.partial || '', /covers .* of the route's/);
  assert.equal(await page.locator('#metrics th[data-stage="teb"] .badge.partial').count(), 1, 'the TEB column carries a partial badge');
  assert.match(await page.textContent('#metrics-note'), /^TEB covers/);
  assert.equal(await page.isHidden('#metrics-note'), false);
  const sorted = frames.slice().sort((x, y) => x - y);
  console.log(`# 1024×1024 drawing: ${frames.length} frames, median ${sorted[sorted.length >> 1].toFixed(1)} ms, max ${max.toFixed(1)} ms (budget 100 ms; the machine is shared, so this is printed, not asserted); replan on release ${replan.toFixed(1)} ms`);
  // An opt-in hard budget for quiet machines.
  if (process.env.AMRPLAN_PERF_BUDGET_MS) assert.ok(max <= Number(process.env.AMRPLAN_PERF_BUDGET_MS), `max frame ${max} ms`);
  console.log(`# screenshot ${await shot(page, 'playground-1024')}`);
  await page.close();
});

/** Whether the segment p → q (fractional cells) touches a blocked cell's closed square. */
function touchesBlocked(map, p, q) {
  const free = (x, y) => x >= 0 && y >= 0 && x < map.width && y < map.height && map.zones[y * map.width + x] < 2;
  const steps = Math.ceil(Math.hypot(q[0] - p[0], q[1] - p[1]) * 200) + 1;
  for (let i = 0; i <= steps; i++) {
    const x = p[0] + ((q[0] - p[0]) * i) / steps, y = p[1] + ((q[1] - p[1]) * i) / steps;
    // A point on a cell edge touches both cells: look a hair either side.
    for (const [dx, dy] of [[-1e-6, -1e-6], [1e-6, -1e-6], [-1e-6, 1e-6], [1e-6, 1e-6]]) {
      if (!free(Math.floor(x + dx), Math.floor(y + dy))) return true;
    }
  }
  return false;
}

test('the pruned path is pulled taut around corners, and the control turns it off and travels in links', async () => {
  const page = await openPage(env.browser.context, env.server.url);
  await emptyMap(page, 40, 24);
  // No outer zone: with one, pruning keeps the path where k is low, off the corner.
  await setRange(page, '#outer', 0);
  await rect(page, { x: 14, y: 4 }, { x: 18, y: 19 });
  await idle(page); // a loaded machine may have moved this map's plans to the worker
  const pruned = () => page.evaluate(() => Array.from(window.amrplan.session.prunedPath()));
  const length = (f) => { let s = 0; for (let i = 2; i < f.length; i += 2) s += Math.hypot(f[i] - f[i - 2], f[i + 1] - f[i - 1]); return s; };
  const pulled = await pruned();
  const map = await mapOf(page);
  const pts = []; for (let i = 0; i < pulled.length; i += 2) pts.push([pulled[i], pulled[i + 1]]);
  for (let i = 1; i < pts.length; i++) assert.ok(!touchesBlocked(map, pts[i - 1], pts[i]), `segment ${pts[i - 1]} → ${pts[i]} touches a blocked cell`);
  const offCentre = pts.slice(1, -1).filter(([x, y]) => Math.abs((x % 1) - 0.5) > 0.1 || Math.abs((y % 1) - 0.5) > 0.1);
  assert.ok(offCentre.length > 0, `some bend sits beside a corner, not at a cell centre: ${JSON.stringify(pts)}`);
  await shot(page, 'playground-pulled');

  await page.click('#pull-corners');
  await idle(page);
  const centres = await pruned();
  for (let i = 0; i < centres.length; i++) assert.ok(Math.abs((centres[i] % 1) - 0.5) < 1e-9, `vertex coordinate ${centres[i]} is a cell centre`);
  assert.ok(length(pulled) < length(centres) - 1e-6, `pulled ${length(pulled)} is shorter than cell-centre ${length(centres)}`);
  assert.equal(await page.evaluate(() => window.amrplan.session.settings().prune.corridor_cells), 0);

  // The choice travels in a share link.
  const link = await page.evaluate(() => window.amrplan.share());
  const fresh = await openPage(env.browser.context, env.server.url, null, { path: link.slice(link.indexOf('#')) });
  assert.equal(await fresh.locator('#pull-corners').isChecked(), false, 'the link keeps corner pulling off');
  assert.deepEqual(await fresh.evaluate(() => Array.from(window.amrplan.session.prunedPath())), centres);
  console.log(`# pulled ${length(pulled).toFixed(3)} cells vs cell-centre ${length(centres).toFixed(3)}; ${await shot(page, 'playground-centres')}`);
  assert.deepEqual(page.errors, []);
  assert.deepEqual(fresh.errors, []);
  await page.close();
  await fresh.close();
});
