// Times the TEB optimiser of the wasm build (Node) beside the native build, in one run, on the same
// scenarios (`amrplan::teb::bench`), and prints the wasm/native ratio per scenario.
//   node crate/benches/node/teb.mjs [runs] [baseline-package-dir]
// Needs `target/release/amrplan` and the Node wasm package in `target/pkg-node/` (.ci/bench builds both).
// With a second package directory (another build's `target/pkg-node`, e.g. of the previous commit)
// its wasm is timed in the same run, alternating with the current one run by run, and printed beside it.
import { execFileSync } from 'node:child_process';
import { createRequire } from 'node:module';
import { fileURLToPath } from 'node:url';
import path from 'node:path';

const root = path.resolve(path.dirname(fileURLToPath(import.meta.url)), '../../..');
const runs = Number(process.argv[2] ?? 31);
const baselineDir = process.argv[3];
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
  bench.run(i); // warm-up: first-call compilation
  const j = old ? [...Array(old.count()).keys()].find((k) => old.name(k) === name) : undefined;
  if (j !== undefined) old.run(j);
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
    old: oldTimes.length ? median(oldTimes) : null,
  });
}
console.log(`TEB optimisation, median of ${runs} runs (µs); native = target/release/amrplan, wasm = Node ${process.version}`);
if (baseline) {
  console.log(`wasm old = ${baselineDir}, alternating run by run with the current wasm`);
  console.log('| scenario | poses | LM iterations | native µs | wasm µs | wasm / native | wasm old µs | old / new |');
  console.log('|---|---:|---:|---:|---:|---:|---:|---:|');
} else {
  console.log('| scenario | poses | LM iterations | native µs | wasm µs | wasm / native |');
  console.log('|---|---:|---:|---:|---:|---:|');
}
for (const r of rows) {
  const base = `| ${r.name} | ${r.poses} | ${r.iters} | ${r.native.toFixed(0)} | ${r.wasm.toFixed(0)} | ${(r.wasm / r.native).toFixed(2)} |`;
  const extra = baseline ? (r.old === null ? ' – | – |' : ` ${r.old.toFixed(0)} | ${(r.old / r.wasm).toFixed(2)} |`) : '';
  console.log(base + extra);
}
