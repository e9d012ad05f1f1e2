// Compiled with tsc --strict --noEmit against the installed package (scripts/test-npm.sh):
// the definitions are valid, they type real uses, and they are not `any` (each line marked
// to expect an error must be one, or tsc fails).
import { plan, fly, exportPath, importFile, editMap, type BpptMap, type PlanResult, type Flight, type Vehicle, type Cap, type Phase } from 'bppt';
import init, { plan as webPlan } from 'bppt/web';

const map: BpptMap = {
  version: 1,
  width: 100,
  height: 60,
  start: [5, 5],
  goal: [95, 55],
  obstacles: [{ x: 40, y: 0, w: 10, h: 45, height: 20 }],
};
const r: PlanResult = plan(map, { mode: 'certified', seed: 7, speed: 12, max_turn_rate: 0.6, min_speed: 9, max_accel: 1.5, max_lateral_accel: 5.7, end_speed: null });
const fixedWing: Vehicle = {
  speed: 12, max_turn_rate: 0.6, min_speed: 9, max_accel: 1.5, max_lateral_accel: 5.7,
  max_climb_rate: 2.5, max_descent_rate: 2, max_vertical_accel: 1, min_altitude: 30, max_altitude: 120, roof_clearance: 10,
};
plan(map, { ...fixedWing, seed: 2 });
if (r.spline) exportPath(map, r.spline, 'csv', { ...fixedWing, vehicle: 'fixed_wing' });
const flightTime: number | undefined = r.stats.flight_time_s;
const clearance: number | null = r.stats.clearance_kept;
const slowBecause: Cap | undefined = r.profile?.slow_sections[0]?.why;
const phases: Phase[] = r.profile?.phases ?? [];
const status: 'found' | 'no_path' | 'invalid_start' | 'invalid_goal' | 'not_flyable' = r.status;
const length: number = r.stats.length;
const firstPoint: [number, number] | undefined = r.spline?.control_points[0];
if (r.spline) {
  const f: Flight = fly(r.spline, map, { model: 'eq8', dt: 0.05 });
  const rows: Float64Array = f.trajectory;
  const cols: 5 | 7 = f.columns;
  const text: string = exportPath(map, r.spline, 'plan', { vehicle: 'fixed_wing', end: 'rtl' }).text;
  console.log(rows.length / cols, text.length, f.timing.profile_columns[0]);
}
const imported: BpptMap = importFile('g.map', new Uint8Array(8), { cell: 2, cover: 'cells' });
editMap({ obstacles: [[0, { x: 1, y: 1, w: 2, h: 2 }]], start: [1, 2] });
await init();
webPlan(JSON.stringify(map));
console.log(status, length, firstPoint, imported.width, flightTime, clearance, slowBecause, phases.length);

// @ts-expect-error a status is one of five names, not a number
const notANumber: number = r.status;
// @ts-expect-error unknown request fields are refused
plan(map, { sampels: 3 });
// @ts-expect-error the mode names are fixed
plan(map, { mode: 'astar' });
// @ts-expect-error a point is [x, y]
const p: { x: number } = map.start;
// @ts-expect-error a map says its format version
const unversioned: BpptMap = { width: 10, height: 10, start: [1, 1], goal: [9, 9], obstacles: [] };
// @ts-expect-error an obstacle needs its size
const o: BpptMap = { ...map, obstacles: [{ x: 1, y: 1 }] };
// @ts-expect-error the export formats are fixed
exportPath(map, r.spline!, 'kml');
// @ts-expect-error the stats are typed, not any
const s: string = r.stats.flyable;
// @ts-expect-error the clearance may be null (no curve, no obstacle at the altitude)
const c: number = r.stats.clearance_kept;
// @ts-expect-error a vehicle has all its limits
const v: Vehicle = { speed: 5, max_turn_rate: 1 };
// @ts-expect-error the profile is absent without a curve
const d: number = r.profile.duration_s;
// @ts-expect-error a slow section's cause is one of four names
const why: Cap = 'wind';
console.log(notANumber, p, o, s, c, v, d, why, unversioned);
