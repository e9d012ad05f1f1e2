// A consumer of the npm package in plain Node (ES modules): run from a folder where
// `npm install target/npm/bppt-VERSION.tgz` put it in node_modules (scripts/test-npm.sh).
// Checks the package against the native CLI (same plan and speed profile: same-plan.mjs), its
// errors, and writes results.ts: real results of every entry point as TypeScript literals
// typed by the package's bppt.d.ts, which tsc --strict then checks (a field the definitions
// lack is an excess property, a missing or mistyped one a type error).
//   BPPT_REPO=... BPPT_BIN=.../bppt node --test consumer.mjs
import * as bppt from 'bppt';
import { execFileSync } from 'node:child_process';
import { readFileSync, writeFileSync } from 'node:fs';
import { createRequire } from 'node:module';
import { join } from 'node:path';
import { pathToFileURL } from 'node:url';
import { after, test } from 'node:test';
import assert from 'node:assert/strict';
import { assertSamePlan } from './same-plan.mjs';

const REPO = process.env.BPPT_REPO;
const BIN = process.env.BPPT_BIN;
const require = createRequire(import.meta.url);
const PKG_DIR = join(require.resolve('bppt/package.json'), '..');
const DTS = readFileSync(join(PKG_DIR, 'bppt.d.ts'), 'utf8');
const mapText = (name) => readFileSync(join(REPO, 'maps', name), 'utf8');

/** The native CLI's `plan --json` on a map file of the repository. */
function nativePlan(name, args) {
  const out = execFileSync(BIN, ['plan', join(REPO, 'maps', name), '--json', ...args], { encoding: 'utf8', maxBuffer: 1 << 28 });
  return JSON.parse(out);
}

/** `value` as a TypeScript expression: typed arrays as `new Float64Array(n)` and the like,
 *  arrays cut to their first three items (a point [x, y] stays whole). */
function literal(value) {
  if (ArrayBuffer.isView(value)) return `new ${value.constructor.name}(${value.length})`;
  if (Array.isArray(value)) return `[${value.slice(0, 3).map(literal).join(', ')}]`;
  if (value && typeof value === 'object') {
    const fields = Object.entries(value).filter(([, v]) => v !== undefined);
    return `{${fields.map(([k, v]) => `${JSON.stringify(k)}: ${literal(v)}`).join(', ')}}`;
  }
  if (typeof value === 'number' && !Number.isFinite(value)) return 'NaN';
  return JSON.stringify(value);
}

/** Real results, each with the type bppt.d.ts gives it, for results.ts. */
const typed = [];
const keep = (type, value) => {
  typed.push([type, value]);
  return value;
};
after(() => {
  const names = [...new Set(typed.flatMap(([t]) => t.match(/\b[A-Z]\w*/g)))].filter((n) => n !== 'Record').sort();
  const lines = typed.map(([t, v], i) => `export const r${i}: ${t} = ${literal(v)};`);
  writeFileSync('results.ts', `import type { ${names.join(', ')} } from 'bppt';\n${lines.join('\n')}\n`);
});

test('the package is versioned with the crate', () => {
  const pkg = JSON.parse(readFileSync(join(PKG_DIR, 'package.json'), 'utf8'));
  const cargo = readFileSync(join(REPO, 'Cargo.toml'), 'utf8').match(/^version = "(.*)"$/m)[1];
  assert.equal(pkg.version, cargo);
  assert.equal(bppt.version(), cargo);
});

test('every function the package exports is declared in bppt.d.ts, and every declared one exported', () => {
  const declared = new Set([...DTS.matchAll(/^export (?:default )?function (\w+)/gm)].map((m) => m[1]));
  const exported = Object.keys(bppt).map((k) => (k === 'default' ? 'init' : k));
  assert.deepEqual(exported.filter((k) => !declared.has(k)), [], 'exported, not declared');
  // vehicles() comes with the page's vehicle panel; a core built before it lacks only it.
  const lacking = [...declared].filter((k) => !exported.includes(k));
  assert.deepEqual(lacking, typeof bppt.vehicles === 'function' ? [] : ['vehicles'], 'declared, not exported');
});

test('a paper-mode plan is the native CLI\'s', () => {
  const r = keep('PlanResult', bppt.plan(mapText('paper-area-1.json'), { mode: 'paper', samples: 200, step: 5, seed: 7 }));
  assertSamePlan(r, nativePlan('paper-area-1.json', ['--mode', 'paper', '--samples', '200', '--step', '5', '--seed', '7']));
});

test('a certified plan on the Helsinki map is the native CLI\'s, with its speed profile, and flies and exports', () => {
  const map = JSON.parse(mapText('helsinki.json'));
  const r = keep('PlanResult', bppt.plan(map, { seed: 3 }));
  assertSamePlan(r, nativePlan('helsinki.json', ['--seed', '3']));
  assert.equal(r.status, 'found');
  assert.equal(r.stats.flyable, true);
  // The profile covers the curve and its time is the plan's flight time.
  const last = r.profile.phases.at(-1);
  assert.ok(Math.abs(last.s0 + last.length - r.stats.length) < 1e-6 * r.stats.length);
  assert.equal(r.profile.duration_s, r.stats.flight_time_s);
  // Flown at the plan's cruise speed, the flight follows the profile (rows [t, x, y, psi, u, v, h]).
  const flight = keep('Flight', bppt.fly(r.spline, map, { speed: 5 }));
  assert.equal(flight.profile_duration_s, r.stats.flight_time_s);
  assert.equal(flight.trajectory.length % flight.columns, 0);
  assert.ok(flight.collision_free && flight.reached_goal, flight.end);
  assert.ok(flight.max_speed_flown <= 5 + 1e-9);
  const e = keep('ExportResult', bppt.exportPath(map, r.spline, 'plan', {}));
  const mission = JSON.parse(e.text);
  assert.equal(mission.fileType, 'Plan');
  assert.ok(e.notes.length > 0 && e.notes.every((n) => typeof n === 'string'));
});

test('another vehicle plans as the native CLI\'s, and a curve too tight says so as it does', () => {
  const fixed = { speed: 12, max_turn_rate: 0.6, min_speed: 9, max_accel: 1.5, max_lateral_accel: 5.66 };
  const r = keep('PlanResult', bppt.plan(mapText('paper-area-2.json'), { seed: 2, ...fixed }));
  const args = ['--seed', '2', '--speed', '12', '--max-turn-rate', '0.6', '--min-speed', '9', '--max-accel', '1.5', '--max-lateral-accel', '5.66'];
  assertSamePlan(r, nativePlan('paper-area-2.json', args));
  const tight = { speed: 40, max_turn_rate: 0.2, min_speed: 40, max_accel: 100, max_lateral_accel: 8 };
  const t = keep('PlanResult', bppt.plan(mapText('paper-area-1.json'), { seed: 7, ...tight }));
  const targs = ['--seed', '7', '--speed', '40', '--max-turn-rate', '0.2', '--min-speed', '40', '--max-accel', '100', '--max-lateral-accel', '8'];
  assertSamePlan(t, nativePlan('paper-area-1.json', targs));
  assert.equal(t.status, 'not_flyable');
  assert.ok(t.stats.flyable_speed > 0 && t.stats.flyable_speed < 40 && t.reason.includes('not flyable'));
  // The fixed wing's mission: its five limits are export options too.
  const csv = bppt.exportPath(mapText('paper-area-2.json'), r.spline, 'csv', { ...fixed, vehicle: 'fixed_wing' });
  assert.ok(csv.text.split('\n').length > 10, csv.text.slice(0, 200));
  // The eq. (8) flight of another speed: a constant-speed flight with speed and height columns.
  const f8 = keep('Flight', bppt.fly(r.spline, mapText('paper-area-2.json'), { model: 'eq8', speed: 10 }));
  assert.equal(f8.columns, 7);
  assert.equal(f8.profile_duration_s, undefined);
});

test('a traced plan, a baseline, a curve evaluation, the limits and a normalised map are typed by the definitions', () => {
  const r = keep('PlanResult', bppt.plan(mapText('paper-area-1.json'), { mode: 'paper', seed: 2, trace: true }));
  assert.ok(r.trace.samples instanceof Float64Array && r.trace.fits.length > 0);
  assert.equal(r.trace.free.length * 2, r.trace.samples.length);
  const b = keep('PlanResult', bppt.plan(mapText('paper-area-1.json'), { mode: 'rrt_connect', seed: 2 }));
  assert.equal(b.spline.degree, 1);
  const [lo, hi] = [r.spline.knots[0], r.spline.knots.at(-1)];
  const ev = keep('CurveEval', bppt.evalCurve(r.spline, [lo, (lo + hi) / 2, hi]));
  assert.equal(ev.points.length, 6);
  assert.deepEqual([ev.points[0], ev.points[1]], r.spline.control_points[0]);
  assert.equal(bppt.pointsAtSpacing(r.spline, 5).length % 2, 0);
  // No obstacle: a straight curve, and no clearance to report (null).
  const open = keep('PlanResult', bppt.plan({ version: 1, width: 50, height: 40, start: [5, 5], goal: [45, 35], obstacles: [] }, {}));
  assert.equal(open.stats.clearance_kept, null);
  assert.ok(Math.abs(open.stats.length - 50) < 1e-9, String(open.stats.length));
  keep('Limits', bppt.limits());
  keep('BpptMap', bppt.validateMap(mapText('helsinki.json')));
  keep('BpptMap', bppt.parseMap(mapText('paper-area-1.json')));
});

test('the named vehicles are the CLI\'s presets', { skip: typeof bppt.vehicles !== 'function' && 'this build has no vehicles()' }, () => {
  const v = keep('Record<VehicleKind, Vehicle>', bppt.vehicles());
  assert.deepEqual(Object.keys(v).sort(), ['constant', 'fixed-wing', 'multirotor']);
  const r = bppt.plan(mapText('paper-area-2.json'), { seed: 2, ...v['fixed-wing'] });
  assertSamePlan(r, nativePlan('paper-area-2.json', ['--seed', '2', '--vehicle', 'fixed-wing']));
});

test('a loaded map replans after an edit as a fresh plan on the edited map', () => {
  const map = JSON.parse(mapText('paper-area-1.json'));
  bppt.loadMap(map);
  const moved = { ...map.obstacles[0], x: map.obstacles[0].x + 1 };
  bppt.editMap({ obstacles: [[0, moved]] });
  const edited = { ...map, obstacles: map.obstacles.map((o, i) => (i === 0 ? moved : o)) };
  const a = bppt.planLoaded({ seed: 4 });
  const b = bppt.plan(edited, { seed: 4 });
  assert.deepEqual(a.spline, b.spline);
  const fa = bppt.flyLoaded(a.spline, {});
  assert.equal(fa.reached_goal, true);
  assert.throws(() => bppt.editMap({ obstacles: [[0, { ...moved, w: -1 }]] }), /obstacles\[0\]\.w must be > 0/);
});

test('an import, and errors as thrown Errors with the core\'s text', () => {
  const grid = new TextEncoder().encode('type octile\nheight 4\nwidth 6\nmap\n......\n..@@..\n..@@..\n......\n');
  const map = keep('BpptMap', bppt.importFile('g.map', grid, { cell: 5 }));
  assert.equal(map.width, 30);
  assert.equal(map.obstacles.length, 1);
  const bad = JSON.parse(mapText('paper-area-1.json'));
  bad.obstacles = [{ x: 1, y: 1, w: -2, h: 3 }];
  assert.throws(() => bppt.plan(bad, {}), (e) => e instanceof Error && /obstacles\[0\]\.w must be > 0, got -2/.test(e.message));
  assert.throws(() => bppt.plan(mapText('paper-area-1.json'), { sampels: 3 }), /unknown field `sampels`/);
  assert.throws(() => bppt.validateRequest(mapText('paper-area-1.json'), { speed: -1 }), /speed/);
  assert.throws(() => bppt.importFile('city.kml', new Uint8Array(3)), /told by the extension/);
  assert.throws(() => bppt.exportPath(mapText('paper-area-1.json'), { degree: 3, knots: [0, 1], control_points: [] }, 'plan'), /spline/);
});

test('the web entry, a fresh instance, loads in Node from the wasm bytes and plans the same', async () => {
  // A query makes a second module instance, not yet initialised (as in a browser).
  const web = await import(`${pathToFileURL(join(PKG_DIR, 'bppt.js')).href}?fresh`);
  assert.throws(() => web.version());
  await web.default({ module_or_path: readFileSync(join(PKG_DIR, 'bppt_bg.wasm')) });
  const request = { mode: 'paper', samples: 200, step: 5, seed: 7 };
  const a = web.plan(mapText('paper-area-1.json'), request);
  const b = bppt.plan(mapText('paper-area-1.json'), request);
  assert.deepEqual(a.spline, b.spline);
});
