//! The planning methods and parameters the page offers, as data: the parameters panel, the
//! compare panel, the many-seeds panel and the share link all read these lists, so a new
//! method (PRM, RRT) or a new parameter (the vehicle's limits) is added here, once.

/**
 * The methods of the core's `mode` parameter; the first is the default. `label` is the menu
 * text, `short` the column heading in comparisons, `help` one sentence under the menu, `uses`
 * the parameters that mean something for it (the others are hidden while it is chosen);
 * `baseline` ('roadmap' or 'tree') marks the methods whose result is a polyline, animated as
 * their graph grows.
 */
export const METHODS = [
  {
    id: 'certified', label: 'Flyable (default, certified)', short: 'Certified',
    help: 'Shortest path over a roadmap of the same positions and the building corners, then a fit proven clear everywhere and proven within the UAV\'s turn limit (curvature ≤ turn rate / speed). The speed and turn rate below shape the path.',
    uses: ['samples', 'step', 'degree', 'subarea_samples', 'margin', 'seed'],
  },
  {
    id: 'paper', label: 'Paper (Steps 1–9 as printed)', short: 'Paper',
    help: 'The method as printed: a greedy chain of the nearest unused positions (it may step back), then fit, check at Δ and remove control points. Fast; can fail, double back or cut a corner between check points, and knows nothing of the UAV\'s turn limit. The readings are the project\'s own additions, off by default.',
    uses: ['samples', 'step', 'degree', 'subarea_samples', 'criterion', 'readings', 'seed'],
  },
  {
    id: 'prm', label: 'PRM baseline (roadmap, eq. 1)', short: 'PRM', baseline: 'roadmap',
    help: 'The method B-PPT builds on (§1.1): every pair of free positions closer than maxdistance is joined when the straight line is clear, then the shortest path is taken. A polyline: clear, but its corners cannot be flown smoothly.',
    uses: ['samples', 'step', 'subarea_samples', 'seed'],
  },
  {
    id: 'rrt', label: 'RRT baseline (tree, eq. 2)', short: 'RRT', baseline: 'tree',
    help: 'The other method B-PPT builds on (§1.2): a tree grows from the start toward random positions by steps of at most Δ until it reaches the goal. A jagged polyline.',
    uses: ['step', 'seed'],
  },
  {
    id: 'rrt_connect', label: 'RRT-Connect baseline (two trees)', short: 'RRT-Connect', baseline: 'tree',
    help: 'Two trees, one from the start and one from the goal, grown toward each other by steps of at most Δ (Kuffner & LaValle). Usually far faster than one tree.',
    uses: ['step', 'seed'],
  },
];

/** The method with id `id`, or the first. */
export function method(id) {
  return METHODS.find((m) => m.id === id) || METHODS[0];
}

/**
 * Every parameter: `key` is the request or flight key, `id` the input of the parameters panel,
 * `kind` how it parses (`choice`, `int`, `number`, `positive`), `label` its name in messages
 * and tables, `vehicle` true for the UAV's limits (they go to `plan`, which keeps the curve
 * within them, and to `fly`), `flight` true for those that go to `fly` only.
 */
export const PARAMS = [
  { key: 'mode', id: 'p-mode', kind: 'choice', label: 'Method', default: 'certified' },
  { key: 'samples', id: 'p-samples', kind: 'int', label: 'L', default: 200 },
  { key: 'step', id: 'p-step', kind: 'number', label: 'Δ', unit: 'm', default: 5 },
  { key: 'degree', id: 'p-degree', kind: 'int', label: 'degree', default: 3 },
  { key: 'subarea_samples', id: 'p-subarea', kind: 'int', label: 'M', default: 0 },
  { key: 'criterion', id: 'p-criterion', kind: 'choice', label: 'Selection', default: 'nearest' },
  // The project's readings of the paper (the core's `Readings`), one menu choice: none, one or all.
  { key: 'readings', id: 'p-readings', kind: 'choice', label: 'readings', default: 'none' },
  { key: 'margin', id: 'p-margin', kind: 'number', label: 'margin', unit: 'm', default: 2 },
  { key: 'seed', id: 'p-seed', kind: 'int', label: 'seed', default: 1 },
  // The vehicle: a kind (the page's only; it fills the limits below from its preset) and the
  // limits the plan keeps. The multirotor's are the defaults (the core's `Vehicle::default()`).
  { key: 'vehicle', id: 'p-vehicle', kind: 'choice', label: 'vehicle', default: 'multirotor', preset: true },
  { key: 'speed', id: 'p-speed', kind: 'positive', label: 'speed', unit: 'm/s', default: 5, vehicle: true },
  { key: 'max_turn_rate', id: 'p-turn', kind: 'positive', label: 'turn rate', unit: 'rad/s', default: 1, vehicle: true },
  { key: 'min_speed', id: 'p-vmin', kind: 'number', label: 'least speed', unit: 'm/s', default: 0, vehicle: true, limit: true },
  { key: 'max_accel', id: 'p-accel', kind: 'positive', label: 'acceleration', unit: 'm/s²', default: 3, vehicle: true, limit: true },
  { key: 'max_lateral_accel', id: 'p-alat', kind: 'positive', label: 'lateral acceleration', unit: 'm/s²', default: 4, vehicle: true, limit: true },
  // The vertical limits and the altitude band: a plan over buildings keeps them (the map's
  // heights and a band of more than one altitude make the certified mode plan in 3D).
  { key: 'max_climb_rate', id: 'p-climb', kind: 'positive', label: 'climb rate', unit: 'm/s', default: 3, vehicle: true },
  { key: 'max_descent_rate', id: 'p-descent', kind: 'positive', label: 'descent rate', unit: 'm/s', default: 2, vehicle: true },
  { key: 'max_vertical_accel', id: 'p-vaccel', kind: 'positive', label: 'vertical acceleration', unit: 'm/s²', default: 2, vehicle: true },
  { key: 'min_altitude', id: 'p-floor', kind: 'number', label: 'floor', unit: 'm', default: 10, vehicle: true },
  { key: 'max_altitude', id: 'p-ceiling', kind: 'number', label: 'ceiling', unit: 'm', default: 120, vehicle: true },
  { key: 'roof_clearance', id: 'p-roof', kind: 'number', label: 'roof clearance', unit: 'm', default: 5, vehicle: true },
  { key: 'model', id: 'p-model', kind: 'choice', label: 'UAV model', default: 'eq10', flight: true },
];

/** The UAV models the flight offers (the core's `FlightRequest.model`). */
export const FLIGHT_MODELS = [
  { id: 'eq10', label: 'Eq. (10): path generator' },
  { id: 'eq9', label: 'Eq. (9): course autopilot' },
  { id: 'eq8', label: 'Eq. (8): + speed and height' },
];

/** The multirotor's vertical limits and band (also the constant-speed helicopter's: the
 *  core's `Vehicle::constant`). */
const MULTIROTOR_VERTICAL = { max_climb_rate: 3, max_descent_rate: 2, max_vertical_accel: 2, min_altitude: 10, max_altitude: 120, roof_clearance: 5 };

/**
 * The vehicles the panel offers, as the core's `vehicles()` has them (a browser test holds the
 * two equal): `limits` are the plan request's vehicle fields, the vertical ones included; the
 * constant-speed vehicle's least speed, acceleration and lateral acceleration follow from its
 * speed and turn rate.
 */
export const VEHICLES = [
  {
    id: 'multirotor', label: 'Helicopter or multirotor',
    help: 'Slows for a tight corner and speeds up on the straight, starts from a hover and ends in one: every clear path can be flown, a little slower where it turns tight.',
    limits: { speed: 5, max_turn_rate: 1, min_speed: 0, max_accel: 3, max_lateral_accel: 4, ...MULTIROTOR_VERTICAL },
  },
  {
    id: 'fixed-wing', label: 'Fixed wing',
    help: 'Never flies below its stall margin, so a corner tighter than that speed allows cannot be flown: the plan says where.',
    limits: {
      speed: 12, max_turn_rate: 0.6, min_speed: 9, max_accel: 1.5, max_lateral_accel: 9.80665 * Math.tan(Math.PI / 6),
      max_climb_rate: 2.5, max_descent_rate: 2, max_vertical_accel: 1, min_altitude: 30, max_altitude: 120, roof_clearance: 10,
    },
  },
  {
    id: 'constant', label: 'Constant speed: eq. (10) as printed',
    help: 'The paper\'s UAV: one speed from start to goal, turning at most at its turn rate, so every turn must be at least speed ÷ turn rate in radius.',
    limits: { speed: 5, max_turn_rate: 1, ...MULTIROTOR_VERTICAL },
  },
];

/** The vehicle kind `id`, or the first. */
export function vehicleKind(id) {
  return VEHICLES.find((v) => v.id === id) || VEHICLES[0];
}

/** Defaults of a new scenario. */
export const DEFAULT_PARAMS = Object.fromEntries(PARAMS.map((p) => [p.key, p.default]));
/** The keys that go to the planner (the flight's own and the vehicle kind stay on the page). */
export const REQUEST_KEYS = PARAMS.filter((p) => !p.flight && !p.preset).map((p) => p.key);

/** The least speed, acceleration and lateral acceleration of the constant-speed vehicle of
 *  `speed` and `turn` (the core's `Vehicle::constant`: only the turn rate binds). */
export function constantLimits(speed, turn) {
  return { min_speed: speed, max_accel: 100, max_lateral_accel: Math.min(speed * turn, 100) };
}

/** Seeds the "New seed" button draws lie in 1..NEW_SEED_MAX: short enough to read out in class. */
export const NEW_SEED_MAX = 99999;

/** A short seed from the core's entropy (`randomSeed` gives up to 2^53). */
export function shortSeed(wasm) {
  return 1 + (wasm.randomSeed() % NEW_SEED_MAX);
}

/** The readings of the paper mode, by the name the menu gives them. */
export const READING_NAMES = ['progress', 'dense_check', 'distinct'];

/** The request's `readings` object for the menu's value (`none`, a reading's name or `all`). */
export function readingsRequest(value) {
  return Object.fromEntries(READING_NAMES.map((r) => [r, value === 'all' || value === r]));
}

/** The readings of a request in words: "as printed" when none is on. */
export function readingsText(readings) {
  const on = READING_NAMES.filter((r) => readings?.[r]);
  return on.length ? on.join(', ').replace('_', ' ') : 'none (as printed)';
}

/** The planner request for parameter values `v`; `trace` asks for what the animation draws. */
export function requestFrom(v, trace = true) {
  const req = { trace };
  for (const key of REQUEST_KEYS) req[key] = v[key];
  req.readings = readingsRequest(v.readings);
  // Eq. (10) as printed: one constant speed, whatever the limit fields hold.
  const [speed, turn] = [req.speed, req.max_turn_rate];
  if (v.vehicle === 'constant' && typeof speed === 'number' && typeof turn === 'number' && speed > 0 && turn > 0) {
    Object.assign(req, constantLimits(speed, turn));
  }
  return req;
}

/** A short description of the values in `v` that differ from `base` ("seed 7, L = 400"). */
export function describeChange(v, base) {
  const parts = [];
  for (const p of PARAMS) {
    if (p.flight || v[p.key] === base[p.key]) continue;
    if (p.key === 'mode') parts.push(method(v.mode).short);
    else if (p.key === 'vehicle') parts.push(vehicleKind(v.vehicle).label.toLowerCase());
    else parts.push(`${p.label} = ${v[p.key]}${p.unit ? ` ${p.unit}` : ''}`);
  }
  return parts.join(', ') || 'same parameters';
}
