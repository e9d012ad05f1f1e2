//! The WebAssembly bindings: a thin layer over the core for the page's worker and for anyone
//! embedding the planner. Plain JSON-like values in and out (serde-wasm-bindgen), bulk point
//! data as flat `Float64Array`s `[x0, y0, x1, y1, ...]`, every error a thrown `Error` whose
//! message is the core's error text.
//!
//! ```js
//! import init, { plan } from './pkg/bppt.js';
//! await init();
//! const map = await (await fetch('maps/paper-area-1.json')).json();
//! const result = plan(map, { samples: 200, step: 5, seed: 7, trace: true });
//! console.log(result.status, result.stats.length, result.stats.plan_ms);
//! ```

use crate::curve::bspline::BSpline;
use crate::geometry::point::Point;
use crate::planner::trace::Trace;
use crate::planner::{Plan, PlanRequest};
use crate::world::map::Map;
use js_sys::{Array, Float64Array, Int32Array, Object, Reflect, Uint8Array, Uint32Array};
use serde::Serialize;
use wasm_bindgen::prelude::*;

/// Installs the panic hook, so that a bug prints a readable message to the console.
#[wasm_bindgen(start)]
pub fn start() {
    console_error_panic_hook::set_once();
}

/// The crate version, for the page's footer and bug reports.
#[wasm_bindgen]
pub fn version() -> String {
    env!("CARGO_PKG_VERSION").to_string()
}

/// A fresh seed from the browser's entropy (`crypto.getRandomValues`), below `2^53` so that
/// JavaScript holds it exactly. The planner itself never draws entropy: this is for the
/// page's "new seed" button.
#[wasm_bindgen(js_name = randomSeed)]
pub fn random_seed() -> Result<f64, JsError> {
    let v = getrandom::u64().map_err(|e| JsError::new(&format!("no entropy source: {e}")))?;
    Ok((v & ((1u64 << 53) - 1)) as f64)
}

/// Validates a map object and returns it normalised (defaults filled in); throws naming the
/// first field that is wrong.
#[wasm_bindgen(js_name = validateMap)]
pub fn validate_map(map: JsValue) -> Result<JsValue, JsError> {
    let map = read_map(map)?;
    to_js(&map)
}

/// Validates plan parameters against a map; throws naming the parameter that is wrong.
#[wasm_bindgen(js_name = validateRequest)]
pub fn validate_request(map: JsValue, request: JsValue) -> Result<(), JsError> {
    let map = read_map(map)?;
    read_request(request)?
        .validate(&map)
        .map_err(|e| JsError::new(&e.to_string()))
}

/// Plans on `map` with `request` (any subset of `samples, step, seed, degree, criterion,
/// subarea_samples, mode, max_iterations, neighbours, trace`).
///
/// Returns `{status, reason?, spline, stats: {..., plan_ms}, trace?}`; trace point lists are
/// flat `Float64Array`s.
#[wasm_bindgen]
pub fn plan(map: JsValue, request: JsValue) -> Result<JsValue, JsError> {
    plan_on(&read_map(map)?, request)
}

/// Keeps `map` (an object or its JSON text, read as [`plan`] reads it) as the loaded map,
/// which [`edit_map`] changes and [`plan_loaded`] and [`fly_loaded`] use: the page's worker
/// is sent a city once, then only what each drag changed. A bad map is refused, naming the
/// field, and the map loaded before is kept.
#[wasm_bindgen(js_name = loadMap)]
pub fn load_map(map: JsValue) -> Result<(), JsError> {
    let map = read_map(map)?;
    LOADED.set(Some(map));
    Ok(())
}

/// Applies an edit to the loaded map: `{obstacles: [[index, obstacle], ...], start: [x, y],
/// goal: [x, y]}` (each key optional; an object or its JSON text), in place
/// ([`Map::apply`]); a bad edit is refused, naming the field (`obstacles[12].w must be > 0`),
/// and the loaded map stays as it was.
#[wasm_bindgen(js_name = editMap)]
pub fn edit_map(edit: JsValue) -> Result<(), JsError> {
    let text = json_text(&edit, "map edit")?;
    let edit = crate::world::map::MapEdit::from_json_str(&text)
        .map_err(|e| JsError::new(&format!("map edit: {e}")))?;
    LOADED.with_borrow_mut(|loaded| {
        let map = loaded.as_mut().ok_or_else(no_map_loaded)?;
        map.apply(&edit)
            .map_err(|e| JsError::new(&format!("map edit: {e}")))
    })
}

/// [`plan`] on the loaded map ([`load_map`], [`edit_map`]).
#[wasm_bindgen(js_name = planLoaded)]
pub fn plan_loaded(request: JsValue) -> Result<JsValue, JsError> {
    LOADED.with_borrow(|loaded| plan_on(loaded.as_ref().ok_or_else(no_map_loaded)?, request))
}

/// [`fly`] over the loaded map's obstacles.
#[wasm_bindgen(js_name = flyLoaded)]
pub fn fly_loaded(spline: JsValue, request: JsValue) -> Result<JsValue, JsError> {
    LOADED.with_borrow(|loaded| fly_on(spline, loaded.as_ref().ok_or_else(no_map_loaded)?, request))
}

fn no_map_loaded() -> JsError {
    JsError::new("no map is loaded: call loadMap(map) first")
}

fn plan_on(map: &Map, request: JsValue) -> Result<JsValue, JsError> {
    let request = read_request(request)?;
    let started = now_ms();
    // The page replans on every drag of the start or the goal: the obstacles' index is kept.
    let result = PLANNER
        .with_borrow_mut(|planner| planner.plan(map, &request))
        .map_err(|e| JsError::new(&e.to_string()))?;
    let plan_ms = now_ms() - started;
    LAST_PROFILE.set(
        result
            .spline
            .clone()
            .zip(result.profile.clone())
            .map(|(c, p)| (c, p, result.height.clone())),
    );
    plan_to_js(&result, plan_ms)
}

/// Flies a planned spline with the UAV model of eq. (8), (9) or (10) (paper §3).
///
/// `request` takes any of `speed, max_turn_rate, dt, model ('eq8' | 'eq9' | 'eq10'),
/// altitude, initial_speed, initial_altitude, ...` (see `FlightRequest`). Returns the flight
/// with `trajectory` as a flat `Float64Array` of rows `[t, x, y, psi, u]` (eq. 8 adds `v, h`),
/// `columns` (5 or 7), and `duration_s, max_cross_track, rms_cross_track, max_turn_rate,
/// collision_free, reached_goal, timing, altitude (eq. 8), vertical (the last plan's height
/// profile flown, checked in 3D), ...`; `timing.profile` is a flat
/// `Float64Array` of rows named by `timing.profile_columns` (`s, time, t, param_rate,
/// param_acceleration, curvature, turn_rate`; NaN where the parametrisation stops).
#[wasm_bindgen]
pub fn fly(spline: JsValue, map: JsValue, request: JsValue) -> Result<JsValue, JsError> {
    fly_on(spline, &read_map(map)?, request)
}

fn fly_on(spline: JsValue, map: &Map, request: JsValue) -> Result<JsValue, JsError> {
    let s = read_spline(spline)?;
    let request: crate::uav::flight::FlightRequest = read_options(request, "flight")?;
    // The last plan's speed profile, when this is its curve flown at its vehicle's cruise
    // speed: the flight follows it (another speed asked is a constant-speed flight); its
    // height profile whatever the speed (one altitude would fly through what it climbs over).
    let (profile, height) = last_plan_of(&s).unzip();
    let profile = profile.filter(|p| p.limits().max_speed == request.speed);
    let height = height.flatten();
    // A plan with a height profile flies it, checked in 3D against every box; else the
    // planner's index of these obstacles, when it has one (it just planned on them).
    let mut flight = match &height {
        Some(h) => crate::uav::flight::fly_over(
            &s,
            &crate::uav::flight::vertical::Boxes::new(map),
            &request,
            profile.as_ref(),
            crate::uav::flight::vertical::HeightTrack::of(h),
        ),
        None => PLANNER.with_borrow_mut(|planner| {
            let world = planner.obstacle_world(map);
            crate::uav::flight::fly_profiled(&s, world, &request, profile.as_ref())
        }),
    }
    .map_err(|e| JsError::new(&e.to_string()))?;
    let rows = std::mem::take(&mut flight.trajectory);
    let profile = std::mem::take(&mut flight.timing.profile);
    let out = to_js(&flight)?;
    let flat: Vec<f64> = rows.iter().flat_map(|r| r.row()).collect();
    let columns = flat.len().checked_div(rows.len()).unwrap_or(5);
    let obj: Object = out.clone().into();
    set(&obj, "trajectory", &Float64Array::from(flat.as_slice()))?;
    set(&obj, "columns", &JsValue::from(columns as u32))?;
    // The timing profile, thousands of samples, flat as the trajectory is (NaN: no value).
    let timing: Object = Reflect::get(&obj, &"timing".into())
        .map_err(|_| JsError::new("flight: no timing"))?
        .into();
    let none = |v: Option<f64>| v.unwrap_or(f64::NAN);
    let flat: Vec<f64> = profile
        .iter()
        .flat_map(|p| {
            let (rate, acc) = (none(p.param_rate), none(p.param_acceleration));
            [p.s, p.time, p.t, rate, acc, p.curvature, p.turn_rate]
        })
        .collect();
    set(&timing, "profile", &Float64Array::from(flat.as_slice()))?;
    let names = PROFILE_COLUMNS.iter().map(|&c| JsValue::from_str(c));
    set(&timing, "profile_columns", &names.collect::<Array>())?;
    Ok(out)
}

/// The columns of a flight's `timing.profile` rows.
const PROFILE_COLUMNS: [&str; 7] = [
    "s",
    "time",
    "t",
    "param_rate",
    "param_acceleration",
    "curvature",
    "turn_rate",
];

/// Parses and validates a map file's text: unknown or duplicate keys and numbers that are not
/// finite are refused, naming the field (`JSON.parse` would keep the last of two keys).
#[wasm_bindgen(js_name = parseMap)]
pub fn parse_map(text: &str) -> Result<JsValue, JsError> {
    let map = Map::from_json_str(text).map_err(|e| JsError::new(&e.to_string()))?;
    to_js(&map)
}

/// The vehicles offered by name, each with its limits as a plan request takes them:
/// `{multirotor: {speed, max_turn_rate, min_speed, max_accel, max_lateral_accel},
/// "fixed-wing": {...}, constant: {...}}` (the CLI's `--vehicle` presets).
#[wasm_bindgen]
pub fn vehicles() -> Result<JsValue, JsError> {
    use crate::vehicle::VehicleKind;
    let out = Object::new();
    for kind in [
        VehicleKind::Multirotor,
        VehicleKind::FixedWing,
        VehicleKind::Constant,
    ] {
        set(&out, &kind.to_string(), &to_js(&kind.vehicle())?)?;
    }
    Ok(out.into())
}

/// The core's resource limits (the CLI's too), for the page to check a size before it reads
/// or sends anything: `{maxInputBytes, maxObstacles, maxImagePixels, maxGridCells,
/// maxAreaSide}`.
#[wasm_bindgen]
pub fn limits() -> Result<JsValue, JsError> {
    use crate::limits as l;
    let out = Object::new();
    for (key, v) in [
        ("maxInputBytes", l::MAX_INPUT_BYTES as f64),
        ("maxObstacles", l::MAX_OBSTACLES as f64),
        ("maxImagePixels", l::MAX_IMAGE_PIXELS as f64),
        ("maxGridCells", l::MAX_GRID_CELLS as f64),
        ("maxAreaSide", l::MAX_AREA_SIDE),
    ] {
        set(&out, key, &JsValue::from_f64(v))?;
    }
    Ok(out.into())
}

/// Imports a dropped file by its name's extension (`.geojson`/`.json` building footprints,
/// Moving AI `.map`, occupancy `.png`) into a new map; throws naming what is wrong. Nothing of
/// the current map is touched: the page replaces it only with what this returns.
///
/// `options`: `{cell?: metres, cover?: 'bbox' | 'cells', origin?: {lat, lon}}`.
#[wasm_bindgen(js_name = importFile)]
pub fn import_file(name: &str, bytes: &[u8], options: JsValue) -> Result<JsValue, JsError> {
    #[derive(serde::Deserialize, Default)]
    #[serde(deny_unknown_fields, default)]
    struct Raw {
        cell: Option<f64>,
        cover: Option<String>,
        origin: Option<[f64; 2]>,
    }
    let raw: Raw = read_options(options, "import options")?;
    let cover = match raw.cover.as_deref() {
        None => crate::io::import::Cover::default(),
        Some(c) => c.parse().map_err(|e: String| JsError::new(&e))?,
    };
    let opts = crate::io::import::DroppedFileOptions {
        cell: raw.cell,
        cover,
        origin: raw
            .origin
            .map(|[lat, lon]| crate::world::map::GeoOrigin::new(lat, lon)),
    };
    let map = crate::io::import::import_by_name(name, bytes, &opts)
        .map_err(|e| JsError::new(&format!("{name}: {e}")))?;
    to_js(&map)
}

/// Exports a planned spline on `map`: `format` is `plan` (QGroundControl mission), `wpl`
/// (QGC WPL 110), `geojson` (the mission's waypoints, lon/lat when the map is
/// geo-referenced), `svg` (the map and path) or `csv` (the eq. (10) flight of the vehicle).
///
/// `options`: `{tolerance?: chord error m | spacing?: m, speed?: m/s, max_turn_rate?: rad/s,
/// vehicle?: 'multirotor' | 'fixed_wing', end?: 'land' | 'rtl' | 'loiter',
/// yaw?: 'unchanged' | 'heading', fence_vertices?, fence_reach?: m, home_altitude?: m AMSL}`;
/// the defaults are the CLI's. `height`: the plan's `height` (its profile over buildings;
/// `undefined` or `null` for a plan at one altitude), which the mission then flies. Returns
/// `{text, notes}`: the file, and what the autopilot will do with it in sentences.
#[wasm_bindgen(js_name = exportPath)]
pub fn export_path(
    map: JsValue,
    spline: JsValue,
    format: &str,
    options: JsValue,
    height: JsValue,
) -> Result<JsValue, JsError> {
    let map = read_map(map)?;
    let s = read_spline(spline)?;
    let climb = if height.is_undefined() || height.is_null() {
        None
    } else {
        let raw: crate::io::export::ClimbInput = serde_wasm_bindgen::from_value(height)
            .map_err(|e| JsError::new(&format!("height: {e}")))?;
        Some(raw.climb().map_err(|e| JsError::new(&e))?)
    };
    let choices: crate::io::export::MissionChoices = read_options(options, "export options")?;
    let mission = choices
        .options()
        .map_err(|e| JsError::new(&e.to_string()))?;
    let format: crate::io::export::TextFormat = format
        .parse()
        .map_err(|e: crate::io::export::ExportError| JsError::new(&e.to_string()))?;
    // The last plan's speed and height profiles, when this is its curve: the CSV flies them.
    let (profile, height) = last_plan_of(&s).unzip();
    let height = height.flatten();
    let planned = crate::io::export::Planned {
        profile: profile.as_ref(),
        height: height.as_ref(),
        climb: climb.as_ref(),
    };
    let e = crate::io::export::path_export(&map, &s, format, &mission, planned)
        .map_err(|e| JsError::new(&e.to_string()))?;
    let out = Object::new();
    set(&out, "text", &JsValue::from_str(&e.text))?;
    let notes = js_sys::Array::new();
    for n in &e.notes {
        notes.push(&JsValue::from_str(n));
    }
    set(&out, "notes", &notes)?;
    Ok(out.into())
}

/// Evaluates a spline `{degree, knots, control_points}` at the parameters `ts`.
///
/// Returns `{points, d1, d2}` as flat `Float64Array`s and `curvature` as a `Float64Array`.
#[wasm_bindgen(js_name = evalCurve)]
pub fn eval_curve(spline: JsValue, ts: &[f64]) -> Result<JsValue, JsError> {
    let s = read_spline(spline)?;
    let d = s.derivatives();
    let (lo, hi) = s.domain();
    let mut points = Vec::with_capacity(ts.len());
    let mut d1 = Vec::with_capacity(ts.len());
    let mut d2 = Vec::with_capacity(ts.len());
    let mut curvature = Vec::with_capacity(ts.len());
    for (i, &t) in ts.iter().enumerate() {
        if !t.is_finite() || t < lo || t > hi {
            return Err(JsError::new(&format!(
                "ts[{i}] must be a parameter in [{lo}, {hi}], got {t}"
            )));
        }
        points.push(s.eval(t));
        d1.push(d.d1.eval(t).to_point());
        d2.push(d.d2.eval(t).to_point());
        curvature.push(d.curvature(t));
    }
    let out = Object::new();
    set(&out, "points", &flat(&points))?;
    set(&out, "d1", &flat(&d1))?;
    set(&out, "d2", &flat(&d2))?;
    set(&out, "curvature", &Float64Array::from(curvature.as_slice()))?;
    Ok(out.into())
}

/// Points along a spline at arc-length spacing `step` (Step 7's check points), flat.
#[wasm_bindgen(js_name = pointsAtSpacing)]
pub fn points_at_spacing(spline: JsValue, step: f64) -> Result<Float64Array, JsError> {
    let s = read_spline(spline)?;
    if !step.is_finite() || step < crate::planner::MIN_STEP {
        return Err(JsError::new(&format!(
            "step must be a number >= {} m, got {step}",
            crate::planner::MIN_STEP
        )));
    }
    crate::limits::check_points(s.length(), step).map_err(|e| JsError::new(&e.to_string()))?;
    let pts: Vec<Point> = s
        .points_at_spacing(step)
        .into_iter()
        .map(|c| c.point)
        .collect();
    Ok(flat(&pts))
}

/// `value` as JSON text: itself when it is a string, else `JSON.stringify` of it.
fn json_text(value: &JsValue, what: &str) -> Result<String, JsError> {
    match value.as_string() {
        Some(text) => Ok(text),
        None => js_sys::JSON::stringify(value)
            .ok()
            .and_then(|t| t.as_string())
            .ok_or_else(|| JsError::new(&format!("{what}: expected an object or its JSON text"))),
    }
}

/// A map object (or its JSON text), read through `JSON.stringify` and typed serde: for a city
/// of thousands of obstacles several times faster than serde-wasm-bindgen's walk over the
/// object's properties.
fn read_map(map: JsValue) -> Result<Map, JsError> {
    let text = json_text(&map, "map")?;
    if let Some(map) = LAST_MAP.with_borrow(|last| {
        last.as_ref()
            .filter(|(t, _)| *t == text)
            .map(|(_, m)| m.clone())
    }) {
        return Ok(map);
    }
    // Typed when well formed, else the strict reader, which names what is wrong.
    let map = Map::from_json_str(&text).map_err(|e| match e {
        // Not JSON at all: say it is the map that is not.
        crate::world::map::MapError::Json(_) => JsError::new(&format!("map: {e}")),
        e => JsError::new(&e.to_string()),
    })?;
    LAST_MAP.set(Some((text, map.clone())));
    Ok(map)
}

thread_local! {
    /// The last map read and its JSON text: the page's worker plans and then flies the same
    /// map, and reads it once.
    static LAST_MAP: std::cell::RefCell<Option<(String, Map)>> = const { std::cell::RefCell::new(None) };
    /// The map [`load_map`] keeps and [`edit_map`] changes.
    static LOADED: std::cell::RefCell<Option<Map>> = const { std::cell::RefCell::new(None) };
    /// The planner, which keeps the last map's obstacle index (plans as a fresh one would).
    static PLANNER: std::cell::RefCell<crate::planner::Planner> = std::cell::RefCell::new(crate::planner::Planner::default());
    /// The last plan's curve, speed profile and height profile: a flight of that curve
    /// follows them.
    static LAST_PROFILE: std::cell::RefCell<Option<LastPlan>> = const { std::cell::RefCell::new(None) };
}

/// The last plan's curve, speed profile and height profile.
type LastPlan = (
    crate::curve::BSpline,
    crate::vehicle::profile::SpeedProfile,
    Option<crate::planner::height::HeightPlan>,
);

/// The last plan's speed and height profiles, when `curve` is its curve.
fn last_plan_of(
    curve: &BSpline,
) -> Option<(
    crate::vehicle::profile::SpeedProfile,
    Option<crate::planner::height::HeightPlan>,
)> {
    LAST_PROFILE.with_borrow(|last| {
        last.as_ref()
            .filter(|(c, _, _)| c == curve)
            .map(|(_, p, h)| (p.clone(), h.clone()))
    })
}

fn read_request(request: JsValue) -> Result<PlanRequest, JsError> {
    read_options(request, "request")
}

/// An options object (`undefined` or `null`: the defaults), through serde_json, which (unlike
/// serde-wasm-bindgen) sees and refuses unknown keys; errors start with `what`.
fn read_options<T: serde::de::DeserializeOwned + Default>(
    value: JsValue,
    what: &str,
) -> Result<T, JsError> {
    if value.is_undefined() || value.is_null() {
        return Ok(T::default());
    }
    let json: serde_json::Value =
        serde_wasm_bindgen::from_value(value).map_err(|e| JsError::new(&format!("{what}: {e}")))?;
    serde_json::from_value(json).map_err(|e| JsError::new(&format!("{what}: {e}")))
}

fn read_spline(spline: JsValue) -> Result<BSpline, JsError> {
    #[derive(serde::Deserialize)]
    struct Raw {
        degree: usize,
        knots: Vec<f64>,
        control_points: Vec<Point>,
    }
    let raw: Raw = serde_wasm_bindgen::from_value(spline)
        .map_err(|e| JsError::new(&format!("spline: {e}")))?;
    BSpline::new(raw.degree, raw.knots, raw.control_points)
        .map_err(|e| JsError::new(&format!("spline: {e}")))
}

fn to_js<T: Serialize>(value: &T) -> Result<JsValue, JsError> {
    value
        .serialize(&serde_wasm_bindgen::Serializer::json_compatible())
        .map_err(|e| JsError::new(&e.to_string()))
}

fn set(obj: &Object, key: &str, value: &JsValue) -> Result<(), JsError> {
    Reflect::set(obj, &JsValue::from_str(key), value)
        .map(|_| ())
        .map_err(|_| JsError::new("cannot build the result object"))
}

fn flat(points: &[Point]) -> Float64Array {
    let v: Vec<f64> = points.iter().flat_map(|p| [p.x, p.y]).collect();
    Float64Array::from(v.as_slice())
}

/// The core's report of the plan, and its trace as typed arrays.
fn plan_to_js(result: &Plan, plan_ms: f64) -> Result<JsValue, JsError> {
    let out = to_js(&result.report(plan_ms))?;
    if let Some(trace) = &result.trace {
        set(&out.clone().into(), "trace", &trace_to_js(trace)?)?;
    }
    Ok(out)
}

fn trace_to_js(t: &Trace) -> Result<JsValue, JsError> {
    let out = Object::new();
    set(&out, "samples", &flat(&t.samples))?;
    let free: Vec<u8> = t.free.iter().map(|&f| u8::from(f)).collect();
    set(&out, "free", &Uint8Array::from(free.as_slice()))?;
    set(
        &out,
        "sample_origin",
        &Int32Array::from(
            t.sample_origin
                .iter()
                .map(|o| o.code())
                .collect::<Vec<i32>>()
                .as_slice(),
        ),
    )?;
    let subareas: Vec<f64> = t
        .subareas
        .iter()
        .flat_map(|r| [r.x0, r.y0, r.x1, r.y1])
        .collect();
    set(&out, "subareas", &Float64Array::from(subareas.as_slice()))?;
    set(&out, "chain", &flat(&t.chain))?;
    let edges: Vec<Point> = t.roadmap_edges.iter().flat_map(|e| [e[0], e[1]]).collect();
    set(&out, "roadmap_edges", &flat(&edges))?;
    set(&out, "shortcut", &flat(&t.shortcut))?;
    let fits = Array::new();
    for f in &t.fits {
        let o = Object::new();
        set(&o, "control_points", &flat(&f.control_points))?;
        let removed: Vec<u32> = f.removed.iter().map(|&i| i as u32).collect();
        set(&o, "removed", &Uint32Array::from(removed.as_slice()))?;
        set(&o, "hits", &flat(&f.hits))?;
        set(&o, "curve", &flat(&f.curve))?;
        fits.push(&o);
    }
    set(&out, "fits", &fits)?;
    set(&out, "curve", &flat(&t.curve))?;
    Ok(out.into())
}

/// `performance.now()` of the window or worker (never `std::time`, which wasm lacks).
fn now_ms() -> f64 {
    Reflect::get(&js_sys::global(), &JsValue::from_str("performance"))
        .ok()
        .and_then(|p| p.dyn_into::<web_sys::Performance>().ok())
        .map_or(0.0, |p| p.now())
}
