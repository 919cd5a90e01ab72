// The TEB optimiser timed in headless Chromium, in the very module the page's robot panel loads
// (web/pkg/amrplan_sim.js, .ci/build-web's build), beside the native build in the same run, on
// the fixed scenarios of `amrplan::teb::bench` (figures, never assertions):
//
//   node tests/e2e/teb-browser.mjs [runs] [--warmup=N]
//
// The browser is where the page's wasm runs, and its engine is not Node's: Chromium inlines small
// wasm functions and tiers code up on its own schedule. Each scenario is called N times (default
// 30) before its timed runs, as in crate/benches/node/teb.mjs, and the median of those calls is
// printed as "first calls". The page is served cross-origin isolated (COOP/COEP headers), so
// performance.now() ticks in microseconds instead of the 100 µs a plain page gets.
// Needs target/release/amrplan (cargo build --release) and web/pkg (.ci/build-web).

import { createServer } from 'node:http';
import { execFileSync } from 'node:child_process';
import { readFile, mkdtemp, rm } from 'node:fs/promises';
import { existsSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { join, resolve, dirname, normalize, sep } from 'node:path';
import { fileURLToPath } from 'node:url';
import { chromium } from 'playwright-core';

const REPO = resolve(dirname(fileURLToPath(import.meta.url)), '..', '..');
const PKG = join(REPO, 'web', 'pkg');
const NATIVE = join(REPO, 'target', 'release', 'amrplan');

const args = process.argv.slice(2);
const flags = args.filter((a) => a.startsWith('--'));
const positional = args.filter((a) => !a.startsWith('--'));
const runs = Number(positional[0] ?? 31);
const warmupFlag = flags.find((f) => f.startsWith('--warmup='));
const warmup = warmupFlag ? Number(warmupFlag.slice('--warmup='.length)) : 30;
const fail = (msg) => {
  console.error(`teb-browser: ${msg}`);
  process.exit(2);
};
for (const [name, v, lo] of [['runs', runs, 1], ['--warmup', warmup, 0]]) {
  if (!Number.isInteger(v) || v < lo || v > 10000) fail(`${name} ${positional[0] ?? v}: give a whole number from ${lo} to 10000`);
}
const unknown = flags.find((f) => !f.startsWith('--warmup='));
if (unknown) fail(`unknown option ${unknown}; accepted: --warmup=N`);
if (!existsSync(join(PKG, 'amrplan_sim_bg.wasm'))) fail(`${PKG}/amrplan_sim_bg.wasm is missing: build the page first (.ci/build-web)`);
if (!existsSync(NATIVE)) fail(`${NATIVE} is missing: build it first (cargo build --release)`);

// web/pkg alone, cross-origin isolated; an empty document at / to run the module from.
const server = createServer(async (req, res) => {
  const isolation = { 'cross-origin-opener-policy': 'same-origin', 'cross-origin-embedder-policy': 'require-corp' };
  const path = decodeURIComponent(new URL(req.url, 'http://x').pathname);
  if (path === '/') {
    res.writeHead(200, { 'content-type': 'text/html; charset=utf-8', ...isolation });
    res.end('<!doctype html><title>amrplan TEB bench</title>');
    return;
  }
  const file = normalize(join(PKG, path.slice(1)));
  if (!file.startsWith(PKG + sep)) {
    res.writeHead(404);
    res.end();
    return;
  }
  try {
    const body = await readFile(file);
    const type = file.endsWith('.wasm') ? 'application/wasm' : 'text/javascript; charset=utf-8';
    res.writeHead(200, { 'content-type': type, ...isolation });
    res.end(body);
  } catch {
    res.writeHead(404);
    res.end();
  }
});
await new Promise((ok) => server.listen(0, '127.0.0.1', ok));
const url = `http://127.0.0.1:${server.address().port}/`;

const profile = await mkdtemp(join(tmpdir(), 'amrplan-teb-'));
const context = await chromium.launchPersistentContext(profile, {
  executablePath: process.env.AMRPLAN_CHROMIUM || '/usr/bin/chromium',
  headless: true,
  args: ['--headless', '--no-sandbox', '--disable-gpu', '--no-first-run', '--disable-background-networking', '--disable-component-update', '--disable-sync'],
});
try {
  const page = context.pages()[0] ?? (await context.newPage());
  await page.goto(url);
  const browser = await page.evaluate(
    async ({ runs, warmup }) => {
      const mod = await import('/amrplan_sim.js');
      await mod.default();
      const bench = new mod.TebBench();
      const median = (xs) => [...xs].sort((a, b) => a - b)[Math.floor(xs.length / 2)];
      const time = (i) => {
        const t0 = performance.now();
        bench.run(i);
        return (performance.now() - t0) * 1000;
      };
      const out = [];
      for (let i = 0; i < bench.count(); i++) {
        const first = [];
        for (let r = 0; r < warmup; r++) first.push(time(i));
        const times = [];
        for (let r = 0; r < runs; r++) times.push(time(i));
        out.push({ name: bench.name(i), micros: median(times), first: first.length ? median(first) : null });
      }
      return { rows: out, isolated: self.crossOriginIsolated, agent: navigator.userAgent };
    },
    { runs, warmup },
  );
  const native = execFileSync(NATIVE, ['bench', 'teb', '--json', '--runs', String(runs)], { encoding: 'utf8' })
    .trim()
    .split('\n')
    .map((l) => JSON.parse(l));
  const version = browser.agent.match(/Chrome\/[\d.]+/)?.[0] ?? browser.agent;
  console.log(
    `TEB optimisation, median of ${runs} runs after ${warmup} warm-up calls (µs); native = target/release/amrplan, wasm = web/pkg/amrplan_sim in headless ${version}${browser.isolated ? '' : ' (not cross-origin isolated: 100 µs clock)'}; first calls = median of the warm-up calls`,
  );
  console.log('| scenario | native µs | Chromium wasm µs | wasm / native | Chromium first calls µs |');
  console.log('|---|---:|---:|---:|---:|');
  for (const r of browser.rows) {
    const nat = native.find((n) => n.scenario === r.name);
    const natUs = nat ? nat.median_micros : NaN;
    const first = r.first === null ? '–' : r.first.toFixed(0);
    console.log(`| ${r.name} | ${natUs.toFixed(0)} | ${r.micros.toFixed(0)} | ${(r.micros / natUs).toFixed(2)} | ${first} |`);
  }
} finally {
  await context.close();
  await rm(profile, { recursive: true, force: true });
  server.close();
}
