// Times the TEB optimiser of the wasm build (Node) beside the native build, in one run, on the same
// scenarios (`amrplan::teb::bench`), and prints the wasm/native ratio per scenario.
//   node crate/benches/node/teb.mjs [runs] [baseline-package-dir] [--warmup=N]
// V8 first runs wasm through its baseline compiler and tiers hot functions up to the optimising
// one in the background, so the first calls of a scenario are several times slower (measured on
// dense100, 2026-12-20: ~2-27 ms for the first ten calls, then a steady ~1.0 ms). Each scenario is
// therefore called N times (default 30) before the timed runs, and the median of those warm-up
// calls is printed as "first calls" beside the steady figure: what a page visitor's first
// optimisations cost, which the steady median alone would hide.
// Needs `target/release/amrplan` and the Node wasm package in `target/pkg-node/` (.ci/bench builds both).
// With a second package directory (another build's `target/pkg-node`, e.g. of the previous commit)
// its wasm is timed in the same run, alternating with the current one run by run, and printed beside it.
import { execFileSync } from 'node:child_process';
import { createRequire } from 'node:module';
import { fileURLToPath } from 'node:url';
import path from 'node:path';

const root = path.resolve(path.dirname(fileURLToPath(import.meta.url)), '../../..');
const flags = process.argv.slice(2).filter((a) => a.startsWith('--'));
const positional = process.argv.slice(2).filter((a) => !a.startsWith('--'));
const runs = Number(positional[0] ?? 31);
const baselineDir = positional[1];
const warmupFlag = flags.find((f) => f.startsWith('--warmup='));
const warmup = warmupFlag ? Number(warmupFlag.slice('--warmup='.length)) : 30;
for (const [name, v, lo] of [['runs', runs, 1], ['--warmup', warmup, 0]]) {
  if (!Number.isInteger(v) || v < lo || v > 10000) {
    console.error(`${name} ${v}: give a whole number from ${lo} to 10000`);
    process.exit(2);
  }
}
const unknown = flags.find((f) => !f.startsWith('--warmup='));
if (unknown) {
  console.error(`unknown option ${unknown}; accepted: --warmup=N`);
  process.exit(2);
}
const require = createRequire(import.meta.url);
const wasm = require(path.join(root, 'target/pkg-node/amrplan.js'));
const baseline = baselineDir ? require(path.resolve(baselineDir, 'amrplan.js')) : null;

const native = execFileSync(path.join(root, 'target/release/amrplan'), ['bench', 'teb', '--json', '--runs', String(runs)], {
  encoding: 'utf8',
})
  .trim()
  .split('\n')
  .map((l) => JSON.parse(l));

const median = (xs) => [...xs].sort((a, b) => a - b)[Math.floor(xs.length / 2)];
const time = (b, i) => {
  const t0 = performance.now();
  const summary = b.run(i);
  return [(performance.now() - t0) * 1000, summary];
};
const bench = new wasm.TebBench();
const old = baseline ? new baseline.TebBench() : null;
const rows = [];
for (let i = 0; i < bench.count(); i++) {
  const name = bench.name(i);
  const j = old ? [...Array(old.count()).keys()].find((k) => old.name(k) === name) : undefined;
  const firstCalls = [];
  for (let r = 0; r < warmup; r++) {
    firstCalls.push(time(bench, i)[0]);
    if (j !== undefined) old.run(j);
  }
  const times = [];
  const oldTimes = [];
  let summary;
  for (let r = 0; r < runs; r++) {
    let t;
    [t, summary] = time(bench, i);
    times.push(t);
    if (j !== undefined) oldTimes.push(time(old, j)[0]);
  }
  const nat = native.find((n) => n.scenario === name);
  rows.push({
    name,
    poses: summary.poses,
    iters: summary.lm_iterations,
    native: nat.median_micros,
    wasm: median(times),
    first: firstCalls.length ? median(firstCalls) : null,
    old: oldTimes.length ? median(oldTimes) : null,
  });
}
console.log(
  `TEB optimisation, median of ${runs} runs after ${warmup} warm-up calls (µs); native = target/release/amrplan, wasm = Node ${process.version}; wasm first calls = median of the warm-up calls (while V8 tiers the code up)`,
);
if (baseline) {
  console.log(`wasm old = ${baselineDir}, alternating run by run with the current wasm`);
  console.log('| scenario | poses | LM iterations | native µs | wasm µs | wasm / native | wasm first calls µs | wasm old µs | old / new |');
  console.log('|---|---:|---:|---:|---:|---:|---:|---:|---:|');
} else {
  console.log('| scenario | poses | LM iterations | native µs | wasm µs | wasm / native | wasm first calls µs |');
  console.log('|---|---:|---:|---:|---:|---:|---:|');
}
for (const r of rows) {
  const first = r.first === null ? '–' : r.first.toFixed(0);
  const base = `| ${r.name} | ${r.poses} | ${r.iters} | ${r.native.toFixed(0)} | ${r.wasm.toFixed(0)} | ${(r.wasm / r.native).toFixed(2)} | ${first} |`;
  const extra = baseline ? (r.old === null ? ' – | – |' : ` ${r.old.toFixed(0)} | ${(r.old / r.wasm).toFixed(2)} |`) : '';
  console.log(base + extra);
}
