//! The Python bindings' native half (`bppt._core`): the core's plan, flight, import and export
//! behind JSON text, the contract `bppt plan --json` prints; the Python half (`bppt/__init__.py`)
//! turns dicts into that text and the curves and trajectories into numpy arrays. Every error
//! is a `bppt.BpptError` (a `ValueError`) whose message is the core's text.

use bppt::curve::BSpline;
use bppt::geometry::Point;
use bppt::vehicle::profile::SpeedProfile;
use bppt::{FlightRequest, Map, PlanRequest, Planner, VehicleKind};
use pyo3::create_exception;
use pyo3::prelude::*;
use std::sync::{LazyLock, Mutex};

create_exception!(
    _core,
    BpptError,
    pyo3::exceptions::PyValueError,
    "A map, a request, a file or a curve the core refused; the message names what is wrong."
);

/// The planner, which keeps the last map's obstacle index (its plans are a fresh one's), and
/// the last plans' curves and speed profiles: a flight of one of those curves at its plan's
/// cruise speed follows its profile (the wasm core keeps only the last; a notebook plans
/// several vehicles, then flies each).
struct State {
    planner: Planner,
    last_profiles: std::collections::VecDeque<LastProfile>,
    /// The last map read and its text: a notebook plans many seeds on one city, whose text
    /// is then read once (Helsinki's 5,105 rectangles: most of a plan's time).
    last_map: Option<(String, Map)>,
}

/// Plans whose profile a flight may follow (a few MB at most: a profile holds at most
/// 65,536 stretches).
const KEPT_PROFILES: usize = 16;

/// A plan's curve, as a flight request will bring it back, and its profile.
struct LastProfile {
    /// The curve read back from the JSON it was returned as: serde_json's float parser (not
    /// correctly rounded, as `float_roundtrip` would make it) may read a printed coordinate
    /// one unit in the last place off, so the curve Python sends back is compared with this.
    read_back: BSpline,
    /// The curve as planned, which the flight then flies.
    curve: BSpline,
    profile: SpeedProfile,
    /// Its height profile: its flight flies it, checked in 3D against every box.
    height: Option<bppt::planner::height::HeightPlan>,
}

static STATE: LazyLock<Mutex<State>> = LazyLock::new(|| {
    Mutex::new(State {
        planner: Planner::default(),
        last_profiles: std::collections::VecDeque::new(),
        last_map: None,
    })
});

fn state() -> std::sync::MutexGuard<'static, State> {
    // A panic while planning (a bug) poisons the lock; the state is still a valid planner.
    STATE.lock().unwrap_or_else(|e| e.into_inner())
}

fn err(e: impl std::fmt::Display) -> PyErr {
    BpptError::new_err(e.to_string())
}

/// A map file's JSON text, read strictly (unknown or duplicate keys, numbers that are not
/// finite and a missing `version` refused, naming the field); the last one read is kept.
fn read_map(st: &mut State, text: &str) -> PyResult<Map> {
    if let Some((_, map)) = st.last_map.as_ref().filter(|(t, _)| t == text) {
        return Ok(map.clone());
    }
    let map = Map::from_json_str(text).map_err(|e| match e {
        bppt::MapError::Json(_) => err(format!("map: {e}")),
        e => err(e),
    })?;
    st.last_map = Some((text.to_owned(), map.clone()));
    Ok(map)
}

/// An options object's JSON text (`{}`: the defaults); errors start with `what`.
fn read_options<T: serde::de::DeserializeOwned>(text: &str, what: &str) -> PyResult<T> {
    serde_json::from_str(text).map_err(|e| err(format!("{what}: {e}")))
}

fn read_spline(text: &str) -> PyResult<BSpline> {
    #[derive(serde::Deserialize)]
    #[serde(deny_unknown_fields)]
    struct Raw {
        degree: usize,
        knots: Vec<f64>,
        control_points: Vec<Point>,
    }
    let raw: Raw = read_options(text, "spline")?;
    BSpline::new(raw.degree, raw.knots, raw.control_points).map_err(|e| err(format!("spline: {e}")))
}

fn to_json<T: serde::Serialize>(value: &T) -> PyResult<String> {
    serde_json::to_string(value).map_err(err)
}

/// The crate version.
#[pyfunction]
fn version() -> &'static str {
    env!("CARGO_PKG_VERSION")
}

/// Plans on a map (its JSON text) with a request (JSON text of any subset of the request's
/// fields); returns the plan report's JSON text, `plan_ms` measured here.
#[pyfunction]
fn plan(map: &str, request: &str) -> PyResult<String> {
    let mut st = state();
    let map = read_map(&mut st, map)?;
    let request: PlanRequest = read_options(request, "request")?;
    let started = std::time::Instant::now();
    let result = st.planner.plan(&map, &request).map_err(err)?;
    let plan_ms = started.elapsed().as_secs_f64() * 1e3;
    let text = to_json(&result.report(plan_ms))?;
    if let (Some(curve), Some(profile)) = (&result.spline, &result.profile) {
        if st.last_profiles.len() == KEPT_PROFILES {
            st.last_profiles.pop_front();
        }
        st.last_profiles.push_back(LastProfile {
            read_back: read_spline(&to_json(curve)?)?,
            curve: curve.clone(),
            profile: profile.clone(),
            height: result.height.clone(),
        });
    }
    Ok(text)
}

/// Flies a spline (JSON text) over a map's obstacles with the UAV model of eq. (8), (9) or
/// (10); returns the flight's JSON text (trajectory rows `[t, x, y, psi, u]`, then `v, h` for
/// eq. (8) and a profiled flight).
#[pyfunction]
fn fly(spline: &str, map: &str, request: &str) -> PyResult<String> {
    let s = read_spline(spline)?;
    let mut st = state();
    let map = read_map(&mut st, map)?;
    let request: FlightRequest = read_options(request, "flight")?;
    // The profile of the last plan of this curve at this speed (another speed asked is a
    // constant-speed flight); the height profile of the last plan of this curve whatever the
    // speed (one altitude would fly through what it climbs over).
    let of_curve = |l: &&LastProfile| l.read_back == s;
    let profile = st
        .last_profiles
        .iter()
        .rev()
        .filter(of_curve)
        .find(|l| l.profile.limits().max_speed == request.speed)
        .map(|l| l.profile.clone());
    let planned = st.last_profiles.iter().rev().find(of_curve);
    let height = planned.and_then(|l| l.height.clone());
    let s = planned.map_or(s.clone(), |l| l.curve.clone());
    let flight = match &height {
        Some(h) => bppt::uav::flight::fly_over(
            &s,
            &bppt::uav::flight::vertical::Boxes::new(&map),
            &request,
            profile.as_ref(),
            bppt::uav::flight::vertical::HeightTrack::of(h),
        ),
        None => {
            let world = st.planner.obstacle_world(&map);
            bppt::uav::flight::fly_profiled(&s, world, &request, profile.as_ref())
        }
    }
    .map_err(err)?;
    to_json(&flight)
}

/// Imports a file (`.geojson`/`.json` footprints, a Moving AI `.map`, an occupancy `.png`,
/// told by the extension) into a new map; `options`: `{cell?, cover?: 'bbox' | 'cells',
/// origin?: [lat, lon]}`. Returns the map's JSON text.
#[pyfunction]
fn import_file(path: &str, options: &str) -> PyResult<String> {
    #[derive(serde::Deserialize, Default)]
    #[serde(deny_unknown_fields, default)]
    struct Raw {
        cell: Option<f64>,
        cover: Option<String>,
        origin: Option<[f64; 2]>,
    }
    let raw: Raw = read_options(options, "import options")?;
    let cover = match raw.cover.as_deref() {
        None => bppt::io::import::Cover::default(),
        Some(c) => c.parse().map_err(err)?,
    };
    let opts = bppt::io::import::DroppedFileOptions {
        cell: raw.cell,
        cover,
        origin: raw
            .origin
            .map(|[lat, lon]| bppt::world::map::GeoOrigin::new(lat, lon)),
    };
    // The size is checked before the file is read (a shared file may be huge).
    let size = std::fs::metadata(path)
        .map_err(|e| err(format!("{path}: {e}")))?
        .len();
    bppt::limits::check_input_bytes(&format!("'{path}'"), size).map_err(err)?;
    let bytes = std::fs::read(path).map_err(|e| err(format!("{path}: {e}")))?;
    let name = std::path::Path::new(path)
        .file_name()
        .map_or(path.into(), |n| n.to_string_lossy());
    let map = bppt::io::import::import_by_name(&name, &bytes, &opts)
        .map_err(|e| err(format!("{name}: {e}")))?;
    to_json(&map)
}

/// Exports a spline on a map as `format` (`plan`, `wpl`, `geojson`, `svg`, `csv`) with the
/// mission options (JSON text) and the plan's `height` (JSON text; `None` for a plan at one
/// altitude), which the mission then flies; returns the file's text and what it means, in
/// sentences.
#[pyfunction]
#[pyo3(signature = (map, spline, format, options, height=None))]
fn export(
    map: &str,
    spline: &str,
    format: &str,
    options: &str,
    height: Option<&str>,
) -> PyResult<(String, Vec<String>)> {
    let mut st = state();
    let map = read_map(&mut st, map)?;
    let s = read_spline(spline)?;
    let climb = match height {
        None => None,
        Some(h) => {
            let raw: bppt::io::export::ClimbInput = read_options(h, "height")?;
            Some(raw.climb().map_err(err)?)
        }
    };
    let choices: bppt::io::export::MissionChoices = read_options(options, "export options")?;
    let mission = choices.options().map_err(err)?;
    let format: bppt::io::export::TextFormat = format.parse().map_err(err)?;
    // The last plan of this curve: the CSV flies its speed and height profiles.
    let last = st.last_profiles.iter().rev().find(|l| l.read_back == s);
    let planned = bppt::io::export::Planned {
        profile: last.map(|l| &l.profile),
        height: last.and_then(|l| l.height.as_ref()),
        climb: climb.as_ref(),
    };
    let s = last.map_or(s.clone(), |l| l.curve.clone());
    let e = bppt::io::export::path_export(&map, &s, format, &mission, planned).map_err(err)?;
    Ok((e.text, e.notes))
}

/// The named vehicles (the CLI's `--vehicle`) and their limits, JSON text.
#[pyfunction]
fn vehicles() -> PyResult<String> {
    let kinds = [
        VehicleKind::Multirotor,
        VehicleKind::FixedWing,
        VehicleKind::Constant,
    ];
    let map: serde_json::Map<String, serde_json::Value> = kinds
        .iter()
        .map(|k| {
            Ok((
                k.to_string(),
                serde_json::to_value(k.vehicle()).map_err(err)?,
            ))
        })
        .collect::<PyResult<_>>()?;
    to_json(&map)
}

/// The module `bppt._core`.
#[pymodule]
fn _core(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add("BpptError", m.py().get_type::<BpptError>())?;
    m.add_function(wrap_pyfunction!(version, m)?)?;
    m.add_function(wrap_pyfunction!(plan, m)?)?;
    m.add_function(wrap_pyfunction!(fly, m)?)?;
    m.add_function(wrap_pyfunction!(import_file, m)?)?;
    m.add_function(wrap_pyfunction!(export, m)?)?;
    m.add_function(wrap_pyfunction!(vehicles, m)?)?;
    Ok(())
}
