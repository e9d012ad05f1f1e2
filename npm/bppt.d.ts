// Hand-written TypeScript definitions of the bppt WebAssembly core (src/wasm.rs), checked by
// tests/npm/types.ts (tsc --strict) and against real results by tests/npm/consumer.mjs.
// Points are [x, y] in metres (x east, y north); bulk point lists are flat Float64Arrays
// [x0, y0, x1, y1, ...]. Every function throws an Error whose message is the core's text.

/** A position in the map plane, metres: [east, north]. */
export type Point = [number, number];

/** An axis-aligned building footprint, metres from the map's south-west corner. */
export interface Obstacle {
  x: number;
  y: number;
  w: number;
  h: number;
  /** Height above ground, metres; an obstacle lower than the map's altitude is flown over. */
  height?: number;
  label?: string;
}

/** A photo under the map, in map metres. */
export interface Background {
  /** A relative path inside the map's folder. */
  image: string;
  x: number;
  y: number;
  width: number;
  height: number;
}

/** The WGS84 position of the map's (0, 0) corner. */
export interface GeoOrigin {
  lat: number;
  lon: number;
  /** Bearing of the map's +y axis, degrees clockwise from true north (default 0). */
  rotation?: number;
}

/** A map (the project's map file format, maps/README.md). */
export interface BpptMap {
  /** The map format's version: 1 (required, so that a later format is refused, not misread). */
  version: 1;
  name?: string;
  width: number;
  height: number;
  start: Point;
  goal: Point;
  /** The flight altitude, metres. */
  altitude?: number;
  /** The clearance kept from every obstacle, metres (default 0). */
  clearance?: number;
  obstacles: Obstacle[];
  background?: Background;
  origin?: GeoOrigin;
  attribution?: string;
}

/** Which planner runs. */
export type Mode = 'certified' | 'paper' | 'prm' | 'rrt' | 'rrt_connect';

/** The selection criterion of Step 5: eq. (3) or eq. (4). */
export type Criterion = 'nearest' | 'closer_of_two';

/** Plan parameters; every one optional (the CLI's defaults). Unknown keys are refused. */
export interface PlanRequest extends Partial<Vehicle> {
  /** L: random positions over the whole area (Step 3). Default 200. */
  samples?: number;
  /** Δ, metres: the grid positions lie on and the check spacing. Default 5. */
  step?: number;
  /** The seed of every random draw (below 2^53). Default 1. */
  seed?: number;
  /** The spline degree, 1 to 7. Default 3. */
  degree?: number;
  criterion?: Criterion;
  /** M: extra positions in the sub-area round each obstacle (§4). */
  subarea_samples?: number;
  /** Default 'certified'. */
  mode?: Mode;
  max_iterations?: number;
  /** Roadmap neighbours per node (certified mode). */
  neighbours?: number;
  /** Distance, metres, first kept from buildings (certified mode). */
  margin?: number;
  /** Record the steps for animation (`trace` in the result). */
  trace?: boolean;
  /** The start speed, m/s (default: at rest for a vehicle that hovers, else as fast as the curve allows). */
  start_speed?: number | null;
  /** The goal speed, m/s (default: a hover for a vehicle that hovers, else as fast as the curve allows). */
  end_speed?: number | null;
}

/**
 * A vehicle's limits, as a plan request takes them (its fields stand in the request itself;
 * a field left out takes the default multirotor's). `vehicles()` gives the named presets.
 */
export interface Vehicle {
  /** The cruise speed v_max, m/s. Multirotor default 5. */
  speed: number;
  /** The largest turn rate u_max, rad/s: |κ| v <= u_max. Multirotor default 1. */
  max_turn_rate: number;
  /** The least speed v_min, m/s: 0 for a vehicle that hovers, a stall margin for a fixed wing. */
  min_speed: number;
  /** The acceleration and braking limit along the path a_max, m/s². */
  max_accel: number;
  /** The lateral acceleration limit a_lat, m/s²: |κ| v² <= a_lat. */
  max_lateral_accel: number;
  /** The largest climb rate, m/s. Multirotor default 3. */
  max_climb_rate: number;
  /** The largest descent rate, m/s (positive). Multirotor default 2. */
  max_descent_rate: number;
  /** The largest vertical acceleration, m/s². Multirotor default 2. */
  max_vertical_accel: number;
  /** The altitude band's floor, metres above the ground. Multirotor default 10. */
  min_altitude: number;
  /** The altitude band's ceiling, metres above the ground (120 by default; equal to the floor: never climbs). */
  max_altitude: number;
  /** The height kept above a roof flown over, metres. Multirotor default 5. */
  roof_clearance: number;
}

/** The named vehicles (the CLI's `--vehicle`). */
export type VehicleKind = 'multirotor' | 'fixed-wing' | 'constant';

/** A clamped B-spline: `knots.length === control_points.length + degree + 1`. */
export interface Spline {
  degree: number;
  knots: number[];
  control_points: Point[];
}

export type Status = 'found' | 'no_path' | 'invalid_start' | 'invalid_goal' | 'not_flyable';

/** The numbers of a run. */
export interface Stats {
  samples: number;
  free_samples: number;
  selected: number;
  positions_used: number;
  iterations: number;
  removed: number;
  check_points: number;
  /** Metres. */
  length: number;
  /** Largest |κ| along the curve, 1/m: a proven upper bound (not sampled). */
  max_curvature: number;
  /** Proven clear everywhere, not only at the check points. */
  continuous_clear: boolean;
  corner_cut_at?: Point;
  roadmap_edges: number;
  sharp_corners: number;
  /** The margin the certified search asked of its roadmap, metres (a setting, not a distance kept). */
  margin_used: number;
  /**
   * The least distance from the curve to an obstacle footprint at the flight altitude, metres
   * (proven, within 1 mm below the true distance); null without a curve or such obstacles.
   */
  clearance_kept: number | null;
  /** The curvature bound at cruise speed, max_turn_rate / speed, 1/m. */
  curvature_bound: number;
  /** Clear everywhere, smooth, within the tightest curvature the vehicle flies, and its speed profile keeps every limit. */
  flyable: boolean;
  /** The speed profile's flight time, seconds (absent without a curve or a profile). */
  flight_time_s?: number;
  /** The profile's least speed, m/s. */
  min_profile_speed?: number;
  /** For a curve too tight: the speed at which it is flyable, m/s. */
  flyable_speed?: number;
  /** For a curve too tight: where. */
  tight_at?: Point;
  roadmap_nodes: number;
  densify_rounds: number;
  heading_expansions: number;
  /** Milliseconds of the plan, measured in the core's host (performance.now()). */
  plan_ms: number;
}

/** One fit of the paper's Steps 6 to 9. */
export interface FitTrace {
  control_points: Float64Array;
  /** Indices of the control points removed after this fit. */
  removed: Uint32Array;
  /** Check points that hit a building. */
  hits: Float64Array;
  curve: Float64Array;
}

/** What `trace: true` records, for animation. */
export interface Trace {
  samples: Float64Array;
  /** 1 where the sample is free, per sample. */
  free: Uint8Array;
  /** Where each sample came from (the core's codes), per sample. */
  sample_origin: Int32Array;
  /** Flat [x0, y0, x1, y1, ...] per sub-area rectangle. */
  subareas: Float64Array;
  chain: Float64Array;
  /** Flat segment end points, two points per edge. */
  roadmap_edges: Float64Array;
  shortcut: Float64Array;
  fits: FitTrace[];
  curve: Float64Array;
}

/** The vehicle limits a speed profile was made for. */
export interface SpeedLimits {
  max_speed: number;
  min_speed: number;
  max_accel: number;
  max_lateral_accel: number;
  max_turn_rate: number;
}

/** One phase of constant acceleration along the path. */
export interface Phase {
  /** Arc length where it starts, metres. */
  s0: number;
  /** Metres. */
  length: number;
  /** Time when it starts, seconds. */
  t0: number;
  /** Seconds. */
  duration: number;
  /** Speed at its start, m/s. */
  v0: number;
  /** Acceleration along the path, m/s² (+a_max, 0 or -a_max). */
  accel: number;
}

/** What holds the speed below cruise on a stretch. */
export type Cap = 'cruise' | 'turn_rate' | 'lateral_accel' | 'corner' | 'climb' | 'descent' | 'vertical_accel';

/** Where the vehicle flies below its cruise speed, and why. */
export interface SlowSection {
  s_start: number;
  s_end: number;
  /** The least speed cap in it, m/s. */
  speed: number;
  why: Cap;
}

/** The time-optimal speed v(s) along the curve for the request's vehicle. */
export interface SpeedProfile {
  limits: SpeedLimits;
  /** Seconds. */
  duration_s: number;
  /** Metres. */
  length: number;
  /** m/s. */
  min_speed: number;
  /** In order, covering the whole length. */
  phases: Phase[];
  slow_sections: SlowSection[];
}

/** The result of a plan: a `found` plan has a spline; the others say why in `reason`. */
export interface PlanResult {
  status: Status;
  reason?: string;
  /** The curve: present when found, and when not flyable (the curve for `stats.flyable_speed`). */
  spline: Spline | null;
  /** The speed along the curve (absent without a curve, or where no profile keeps the limits). */
  profile?: SpeedProfile;
  /** The height profile, where the plan flies over buildings (absent: one altitude throughout). */
  height?: HeightPlan;
  stats: Stats;
  trace?: Trace;
}

/** A plan's height profile h(s) and what it proves (docs/heights.md). */
export interface HeightPlan {
  /** h(s), metres above the ground, a clamped cubic B-spline of the arc length. */
  spline: { degree: number; knots: number[]; control_values: number[] };
  cruise_altitude: number;
  top_altitude: number;
  /** Indices of the obstacles flown over. */
  overflown: number[];
  /** The least proven height above their roofs, metres. */
  roof_margin: number | null;
  max_climb_rate: number;
  max_descent_rate: number;
  max_vertical_accel: number;
  /** The flight time of the plan round every building, seconds (null: none found). */
  around_flight_time_s: number | null;
}

export type FlightModel = 'eq8' | 'eq9' | 'eq10';

/** Flight parameters; every one optional. Unknown keys are refused. */
export interface FlightRequest {
  /**
   * The commanded speed, m/s (default 5). A flight of the last plan's curve at that plan's
   * cruise speed follows the plan's speed profile; another speed is flown constant.
   */
  speed?: number;
  /** rad/s; null for a 30° bank at the speed. */
  max_turn_rate?: number | null;
  /** Seconds. */
  dt?: number;
  model?: FlightModel;
  gains?: { alpha_psi?: number; alpha_v?: number; alpha_h?: number; alpha_h_dot?: number };
  /** Eq. (8): the commanded height, metres. */
  altitude?: number | null;
  initial_speed?: number | null;
  initial_altitude?: number | null;
  lookahead_time?: number;
  heading_gain?: number;
  goal_tolerance?: number;
  max_steps?: number;
  timing_spacing?: number;
  feed_forward_ahead?: boolean;
}

export type TimingColumn =
  | 's'
  | 'time'
  | 't'
  | 'param_rate'
  | 'param_acceleration'
  | 'curvature'
  | 'turn_rate';

/** A part of the curve tighter than the vehicle turns. */
export interface TightSection {
  s_start: number;
  s_end: number;
  max_curvature: number;
  at: Point;
}

/** The time law along the curve at the vehicle's speed. */
export interface PathTiming {
  speed: number;
  max_turn_rate: number;
  length: number;
  duration_s: number;
  curvature_limit: number;
  max_curvature: number;
  feasible: boolean;
  tight_sections: TightSection[];
  /** Flat rows named by profile_columns (NaN: no value). */
  profile: Float64Array;
  profile_columns: TimingColumn[];
}

/** A flight of the UAV model along a spline. */
export interface Flight {
  model: FlightModel;
  speed: number;
  turn_rate_limit: number;
  dt: number;
  /** Eq. (8) only: the commanded height (absent where it follows the plan's height profile). */
  altitude?: number;
  /** Flat rows [t, x, y, psi, u], plus v, h for eq. (8) and a flight that follows the plan's speed or height profile: `columns` numbers a row. */
  trajectory: Float64Array;
  columns: 5 | 7;
  duration_s: number;
  max_cross_track: number;
  rms_cross_track: number;
  max_turn_rate: number;
  collision_free: boolean;
  /** Seconds into the flight of the first collision. */
  collision_at?: number;
  reached_goal: boolean;
  end: 'reached_goal' | 'passed_goal' | 'step_budget';
  final_distance_to_goal: number;
  timing: PathTiming;
  /** The planned flight time of the speed profile the flight followed, seconds (absent: a constant-speed flight). */
  profile_duration_s?: number;
  /** The highest speed flown, m/s. */
  max_speed_flown: number;
  /** A flight of the last plan's height profile h(s) (issue 28), checked in 3D against every box. */
  vertical?: VerticalFlight;
}

/** How a flight flew the plan's height profile. */
export interface VerticalFlight {
  /** Largest |h - h(s)| at the trajectory samples, m. */
  max_height_error: number;
  /** The least height above a roof passed over (within the clearance of its footprint), m; null: over none. */
  least_height_above_roofs: number | null;
  /** The lowest and highest heights flown, m. */
  height_range: [number, number];
  /** The largest climb rate flown, m/s. */
  max_climb_rate: number;
  /** The largest descent rate flown, m/s. */
  max_descent_rate: number;
  /** The clearance the touch test kept round every box, m. */
  clearance: number;
}

/** What `editMap` changes on the loaded map; each key optional. */
export interface MapEdit {
  /** [index, obstacle] pairs: the obstacle at that index is replaced. */
  obstacles?: Array<[number, Obstacle]>;
  start?: Point;
  goal?: Point;
}

export interface ImportOptions {
  /** Cell size, metres (grids, images, cells cover). Default 1. */
  cell?: number;
  /** How a footprint becomes rectangles. Default 'bbox'. */
  cover?: 'bbox' | 'cells';
  /** The map's (0, 0) as [lat, lon], degrees. */
  origin?: [number, number];
}

export type ExportFormat = 'plan' | 'wpl' | 'geojson' | 'svg' | 'csv';

/** Mission options (the CLI's defaults); give spacing or tolerance, not both. */
export interface ExportOptions {
  /** Waypoints every so many metres of arc length. */
  spacing?: number;
  /** Waypoints as few as keep every chord within so many metres of the curve. */
  tolerance?: number;
  /** The vehicle's limits (as a plan request's; the default multirotor's where left out): the
   *  mission commands each leg at the speed its profile allows. */
  speed?: number;
  max_turn_rate?: number;
  min_speed?: number;
  max_accel?: number;
  max_lateral_accel?: number;
  max_climb_rate?: number;
  max_descent_rate?: number;
  max_vertical_accel?: number;
  min_altitude?: number;
  max_altitude?: number;
  roof_clearance?: number;
  /** The airframe the mission is for. */
  vehicle?: 'multirotor' | 'fixed_wing';
  end?: 'land' | 'rtl' | 'loiter';
  yaw?: 'unchanged' | 'heading';
  /** Most vertices of the geofence (0: none). */
  fence_vertices?: number;
  fence_reach?: number;
  /** Metres above mean sea level. */
  home_altitude?: number;
}

/** An exported file and what the autopilot will do with it, in sentences. */
export interface ExportResult {
  text: string;
  notes: string[];
}

export interface CurveEval {
  points: Float64Array;
  d1: Float64Array;
  d2: Float64Array;
  curvature: Float64Array;
}

/** The core's resource limits. */
export interface Limits {
  maxInputBytes: number;
  maxObstacles: number;
  maxImagePixels: number;
  maxGridCells: number;
  maxAreaSide: number;
}

/** A map object or its JSON text. */
export type MapInput = BpptMap | string;

/** The named vehicles (`multirotor`, `fixed-wing`, `constant`), each with its limits. */
export function vehicles(): Record<VehicleKind, Vehicle>;
/** Installs the panic hook (init runs it). */
export function start(): void;
/** The crate version. */
export function version(): string;
/** A fresh seed from the platform's entropy, below 2^53. */
export function randomSeed(): number;
/** The map normalised (defaults filled in); throws naming the first field that is wrong. */
export function validateMap(map: MapInput): BpptMap;
/** Throws naming the parameter that is wrong. */
export function validateRequest(map: MapInput, request?: PlanRequest | null): void;
/** Plans on `map`. Keeps the obstacle index of the last map for the next plan. */
export function plan(map: MapInput, request?: PlanRequest | null): PlanResult;
/** Keeps `map` as the loaded map for editMap, planLoaded and flyLoaded. */
export function loadMap(map: MapInput): void;
/** Changes the loaded map in place; a bad edit is refused and the map kept. */
export function editMap(edit: MapEdit | string): void;
/** plan on the loaded map. */
export function planLoaded(request?: PlanRequest | null): PlanResult;
/** fly over the loaded map's obstacles. */
export function flyLoaded(spline: Spline, flight?: FlightRequest | null): Flight;
/** Flies a planned spline with the UAV model of eq. (8), (9) or (10). */
export function fly(spline: Spline, map: MapInput, flight?: FlightRequest | null): Flight;
/** Parses a map file's text strictly (unknown or duplicate keys refused). */
export function parseMap(text: string): BpptMap;
export function limits(): Limits;
/** A file (.geojson/.json footprints, Moving AI .map, occupancy .png) into a new map. */
export function importFile(name: string, bytes: Uint8Array, options?: ImportOptions | null): BpptMap;
/** A planned spline on `map` as a file of `format`; `height`: the plan's, where it climbs over
 *  buildings (the mission then flies that profile). */
export function exportPath(
  map: MapInput,
  spline: Spline,
  format: ExportFormat,
  options?: ExportOptions | null,
  height?: HeightPlan | null,
): ExportResult;
/** Points, derivatives and curvature at the parameters `ts` (within the spline's domain). */
export function evalCurve(spline: Spline, ts: Float64Array | number[]): CurveEval;
/** Points along the spline every `step` metres of arc length, flat. */
export function pointsAtSpacing(spline: Spline, step: number): Float64Array;

/** What init and initSync take: the wasm bytes, a compiled module, or where to fetch it. */
export type InitInput = RequestInfo | URL | Response | BufferSource | WebAssembly.Module;

/**
 * Loads the wasm core; call once before anything else (in Node, `bppt/node` does it for you).
 * With no argument it fetches `bppt_bg.wasm` beside the module (bundlers copy it).
 */
export default function init(
  options?: { module_or_path: InitInput | Promise<InitInput> },
): Promise<WebAssembly.Exports>;
/** Loads the wasm core synchronously from bytes or a compiled module. */
export function initSync(options: { module: BufferSource | WebAssembly.Module }): WebAssembly.Exports;
