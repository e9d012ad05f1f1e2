// Plan time of the default mode in WebAssembly (Node's V8, the engine of Chromium) beside the
// native build, on every map of the page's collection, in the same run: medians of N plans.
// "wasm plan ms" is the core's own plan time; the call columns add reading the map from JS
// (cached when it is the same map as the last call, as when the page plans and then flies);
// "start moved" is a new map whose obstacles are the last call's (the core keeps their index),
// "map changed" one whose obstacles changed (as while a building is dragged). "edited" is what
// the page's worker does while a building is dragged: the map loaded once, then only the moved
// building sent (`editMap`) and the loaded map planned (`planLoaded`). "fly ms" flies the plan
// with the page's default vehicle (eq. 10, 5 m/s, 1 rad/s) over the loaded map (`flyLoaded`), as
// the worker does after every plan.
//
//   node scripts/bench-wasm.mjs [--runs N]     (after scripts/build-wasm.sh and cargo build --release)
import { readFileSync } from 'node:fs';
import { execFileSync } from 'node:child_process';
import { fileURLToPath } from 'node:url';
import { dirname, join } from 'node:path';

const root = join(dirname(fileURLToPath(import.meta.url)), '..');
const args = process.argv.slice(2);
const runsAt = args.indexOf('--runs');
const runs = runsAt >= 0 ? Number(args[runsAt + 1]) : 15;
if (!Number.isInteger(runs) || runs < 1) {
  console.error(`bench-wasm: --runs must be a positive integer, not '${args[runsAt + 1]}'`);
  process.exit(2);
}
const pkg = await import(join(root, 'www/pkg/bppt.js'));
pkg.initSync({ module: readFileSync(join(root, 'www/pkg/bppt_bg.wasm')) });
const native = join(root, 'target/release/bppt');

const median = (xs) => {
  const s = [...xs].sort((a, b) => a - b);
  return s.length % 2 ? s[(s.length - 1) / 2] : (s[s.length / 2 - 1] + s[s.length / 2]) / 2;
};

const index = JSON.parse(readFileSync(join(root, 'maps/index.json'), 'utf8'));
console.log(`| map | obstacles | status | wasm plan ms | call ms, same map | call ms, start moved | call ms, map changed | call ms, edited | fly ms | native plan ms | wasm / native |`);
console.log(`|---|---|---|---|---|---|---|---|---|---|---|`);
for (const entry of index) {
  const file = join(root, 'maps', entry.file);
  const map = pkg.parseMap(readFileSync(file, 'utf8'));
  const inner = [];
  const outer = [];
  const moved = [];
  const started = [];
  let status = '';
  pkg.plan(map, {}); // warm-up
  for (let i = 0; i < runs; i++) {
    const t0 = performance.now();
    const r = pkg.plan(map, {});
    outer.push(performance.now() - t0);
    inner.push(r.stats.plan_ms);
    status = r.status;
  }
  for (let i = 0; i < runs; i++) {
    // As while the start is dragged: a new map, the same obstacles.
    const dragged = { ...map, start: [map.start[0] + 1e-6 * (i + 1), map.start[1]] };
    const t1 = performance.now();
    pkg.plan(dragged, {});
    started.push(performance.now() - t1);
  }
  for (let i = 0; i < runs; i++) {
    // As while a building is dragged: a new map each time (the core's cache of the last map misses).
    const dragged = { ...map, obstacles: map.obstacles.map((o, k) => (k === 0 ? { ...o, x: o.x + 1e-6 * (i + 1) } : o)) };
    const t1 = performance.now();
    pkg.plan(dragged, {});
    moved.push(performance.now() - t1);
  }
  const edited = [];
  const flown = [];
  pkg.loadMap(map);
  const flight = { speed: 5, max_turn_rate: 1, model: 'eq10' };
  for (let i = 0; i < runs; i++) {
    const o = map.obstacles[0];
    const t1 = performance.now();
    if (o) pkg.editMap({ obstacles: [[0, { ...o, x: o.x + 1e-6 * (i + 1) }]] });
    const r = pkg.planLoaded({});
    edited.push(performance.now() - t1);
    if (r.status === 'found') {
      const t2 = performance.now();
      pkg.flyLoaded(r.spline, flight);
      flown.push(performance.now() - t2);
    }
  }
  const nat = [];
  for (let i = 0; i < runs; i++) {
    const out = JSON.parse(execFileSync(native, ['plan', file, '--json'], { encoding: 'utf8' }));
    nat.push(out.stats.plan_ms);
  }
  const w = median(inner);
  const n = median(nat);
  console.log(
    `| ${entry.file} | ${map.obstacles.length} | ${status} | ${w.toFixed(2)} | ${median(outer).toFixed(2)} | ${median(started).toFixed(2)} | ${median(moved).toFixed(2)} | ${median(edited).toFixed(2)} | ${flown.length ? median(flown).toFixed(2) : '–'} | ${n.toFixed(2)} | ${(w / n).toFixed(2)} |`,
  );
}
