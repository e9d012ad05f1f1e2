//! The JavaScript-facing API, run in Node by `wasm-pack test --node -- --test wasm` (scripts/test.sh).
#![cfg(target_arch = "wasm32")]

mod common;

use common::{FixedRun, PAPER_AREA_1};
use js_sys::{Float64Array, JSON, Reflect, Uint8Array};
use wasm_bindgen::{JsCast, JsValue};
use wasm_bindgen_test::wasm_bindgen_test;

fn get(v: &JsValue, key: &str) -> JsValue {
    Reflect::get(v, &JsValue::from_str(key)).unwrap()
}

fn num(v: &JsValue, key: &str) -> f64 {
    get(v, key)
        .as_f64()
        .unwrap_or_else(|| panic!("{key} is not a number"))
}

fn map() -> JsValue {
    JSON::parse(PAPER_AREA_1).unwrap()
}

fn request(extra: &str) -> JsValue {
    JSON::parse(&format!(
        r#"{{"mode": "paper", "samples": {}, "step": {}, "seed": {}{extra}}}"#,
        FixedRun::SAMPLES,
        FixedRun::STEP,
        FixedRun::SEED
    ))
    .unwrap()
}

fn error_message(e: JsValue) -> String {
    let e: js_sys::Error = e.dyn_into().expect("a thrown Error");
    e.message().into()
}

#[wasm_bindgen_test]
fn fixed_seed_plan_matches_the_native_numbers() {
    let result = bppt::wasm::plan(map(), request(""))
        .map_err(JsValue::from)
        .unwrap();
    assert_eq!(get(&result, "status").as_string().unwrap(), "found");
    let stats = get(&result, "stats");
    assert_eq!(num(&stats, "free_samples") as usize, FixedRun::FREE_SAMPLES);
    assert_eq!(num(&stats, "selected") as usize, FixedRun::SELECTED);
    assert_eq!(
        num(&stats, "positions_used") as usize,
        FixedRun::POSITIONS_USED
    );
    assert_eq!(num(&stats, "iterations") as usize, FixedRun::ITERATIONS);
    assert_eq!(num(&stats, "length"), FixedRun::LENGTH);
    assert!(num(&stats, "plan_ms") >= 0.0);
    let spline = get(&result, "spline");
    assert_eq!(num(&spline, "degree"), 3.0);
    let cps: js_sys::Array = get(&spline, "control_points").dyn_into().unwrap();
    assert_eq!(cps.length() as usize, FixedRun::POSITIONS_USED);
}

#[wasm_bindgen_test]
fn trace_has_the_expected_shape() {
    let result = bppt::wasm::plan(map(), request(r#", "trace": true"#))
        .map_err(JsValue::from)
        .unwrap();
    let trace = get(&result, "trace");
    let samples: Float64Array = get(&trace, "samples").dyn_into().unwrap();
    let free: Uint8Array = get(&trace, "free").dyn_into().unwrap();
    assert_eq!(samples.length() as usize, 2 * FixedRun::SAMPLES);
    assert_eq!(free.length() as usize, FixedRun::SAMPLES);
    assert_eq!(
        free.to_vec().iter().filter(|&&f| f == 1).count(),
        FixedRun::FREE_SAMPLES
    );
    let chain: Float64Array = get(&trace, "chain").dyn_into().unwrap();
    assert_eq!(chain.length() as usize, 2 * (FixedRun::SELECTED + 2));
    let fits: js_sys::Array = get(&trace, "fits").dyn_into().unwrap();
    assert_eq!(fits.length() as usize, FixedRun::ITERATIONS);
    let first = fits.get(0);
    let removed: js_sys::Uint32Array = get(&first, "removed").dyn_into().unwrap();
    assert!(
        removed.length() > 0,
        "the first fit of this run hits a building"
    );
    let last = fits.get(fits.length() - 1);
    let cp: Float64Array = get(&last, "control_points").dyn_into().unwrap();
    assert_eq!(cp.length() as usize, 2 * FixedRun::POSITIONS_USED);
    let curve: Float64Array = get(&trace, "curve").dyn_into().unwrap();
    assert!(curve.length() > 100);
}

#[wasm_bindgen_test]
fn bad_maps_throw_naming_the_field() {
    let mut bad = map();
    Reflect::set(
        &Reflect::get(&get(&bad, "obstacles"), &JsValue::from(3)).unwrap(),
        &"w".into(),
        &JsValue::from(-2),
    )
    .unwrap();
    let e = bppt::wasm::plan(bad.clone(), request(""))
        .map_err(JsValue::from)
        .unwrap_err();
    assert_eq!(error_message(e), "obstacles[3].w must be > 0, got -2");
    bad = map();
    Reflect::set(&bad, &"start".into(), &JSON::parse("[250, 10]").unwrap()).unwrap();
    let e = bppt::wasm::validate_map(bad)
        .map_err(JsValue::from)
        .unwrap_err();
    assert_eq!(
        error_message(e),
        "start [250, 10] lies outside the 200 x 150 m area"
    );
    let e = bppt::wasm::validate_map(JsValue::from_str("not a map"))
        .map_err(JsValue::from)
        .unwrap_err();
    assert!(error_message(e).starts_with("map"), "names the map");
}

#[wasm_bindgen_test]
fn bad_parameters_throw_naming_the_parameter() {
    let e = bppt::wasm::plan(map(), request(r#", "degree": 9"#))
        .map_err(JsValue::from)
        .unwrap_err();
    assert_eq!(error_message(e), "degree must be in 1..=7, got 9");
    let e = bppt::wasm::plan(map(), JSON::parse(r#"{"step": 0}"#).unwrap())
        .map_err(JsValue::from)
        .unwrap_err();
    assert_eq!(error_message(e), "step must be a number >= 0.001 m, got 0");
    let e = bppt::wasm::plan(map(), JSON::parse(r#"{"samplez": 10}"#).unwrap())
        .map_err(JsValue::from)
        .unwrap_err();
    assert!(
        error_message(e).contains("samplez"),
        "names the unknown field"
    );
    let e = bppt::wasm::plan(map(), JSON::parse(r#"{"criterion": "best"}"#).unwrap())
        .map_err(JsValue::from)
        .unwrap_err();
    assert!(error_message(e).contains("best"));
}

#[wasm_bindgen_test]
fn curve_evaluation_matches_the_planned_spline() {
    let result = bppt::wasm::plan(map(), request(""))
        .map_err(JsValue::from)
        .unwrap();
    let spline = get(&result, "spline");
    let out = bppt::wasm::eval_curve(spline.clone(), &[0.0, 1.0])
        .map_err(JsValue::from)
        .unwrap();
    let pts: Float64Array = get(&out, "points").dyn_into().unwrap();
    let m: bppt::Map = bppt::Map::from_json_str(PAPER_AREA_1).unwrap();
    assert_eq!(pts.to_vec(), vec![m.start.x, m.start.y, m.goal.x, m.goal.y]);
    let e = bppt::wasm::eval_curve(spline.clone(), &[2.0])
        .map_err(JsValue::from)
        .unwrap_err();
    assert_eq!(
        error_message(e),
        "ts[0] must be a parameter in [0, 1], got 2"
    );
    let check = bppt::wasm::points_at_spacing(spline, 5.0)
        .map_err(JsValue::from)
        .unwrap();
    assert!(check.length() > 2 * 60);
}

#[wasm_bindgen_test]
fn random_seeds_are_safe_integers() {
    let a = bppt::wasm::random_seed().map_err(JsValue::from).unwrap();
    let b = bppt::wasm::random_seed().map_err(JsValue::from).unwrap();
    assert!(a.fract() == 0.0 && a < 9007199254740992.0);
    assert_ne!(a, b);
}

#[wasm_bindgen_test]
fn flying_the_fixed_plan_gives_a_flat_trajectory() {
    let result = bppt::wasm::plan(map(), request(""))
        .map_err(JsValue::from)
        .unwrap();
    let spline = get(&result, "spline");
    let req = JSON::parse(r#"{"speed": 2, "model": "eq10"}"#).unwrap();
    let flight = bppt::wasm::fly(spline.clone(), map(), req)
        .map_err(JsValue::from)
        .unwrap();
    let traj: Float64Array = get(&flight, "trajectory").dyn_into().unwrap();
    assert!(traj.length() > 50 && traj.length().is_multiple_of(5));
    let rows = traj.to_vec();
    let m = bppt::Map::from_json_str(PAPER_AREA_1).unwrap();
    assert_eq!((rows[0], rows[1], rows[2]), (0.0, m.start.x, m.start.y));
    // Constant speed: the duration is about the length over the speed.
    assert!(
        (num(&flight, "duration_s") - FixedRun::LENGTH / 2.0).abs() < 0.05 * FixedRun::LENGTH / 2.0
    );
    // The timing profile is flat too, its rows those of the native timing law.
    let timing = get(&flight, "timing");
    let profile: Float64Array = get(&timing, "profile").dyn_into().unwrap();
    let names: js_sys::Array = get(&timing, "profile_columns").dyn_into().unwrap();
    assert_eq!(names.length(), 7);
    assert_eq!(names.get(5).as_string().unwrap(), "curvature");
    let fixed = bppt::PlanRequest {
        mode: bppt::Mode::Paper,
        samples: FixedRun::SAMPLES,
        step: FixedRun::STEP,
        seed: FixedRun::SEED,
        ..bppt::PlanRequest::default()
    };
    let native_spline = bppt::plan(&m, &fixed).unwrap().spline.unwrap();
    let flown = bppt::fly(
        &native_spline,
        &bppt::World::new(&m),
        &bppt::FlightRequest {
            speed: 2.0,
            ..bppt::FlightRequest::default()
        },
    )
    .unwrap();
    let flat = profile.to_vec();
    assert_eq!(flat.len(), 7 * flown.timing.profile.len());
    for (row, p) in flat.chunks(7).zip(&flown.timing.profile) {
        assert_eq!(
            (row[0], row[1], row[5], row[6]),
            (p.s, p.time, p.curvature, p.turn_rate)
        );
    }
    let bad = JSON::parse(r#"{"speed": -1}"#).unwrap();
    let e = bppt::wasm::fly(spline, map(), bad)
        .map_err(JsValue::from)
        .unwrap_err();
    assert_eq!(
        error_message(e),
        "speed must be a speed in [0.01, 1000] m/s, got -1"
    );
}

#[wasm_bindgen_test]
fn eq8_flight_has_seven_columns_with_speed_and_height() {
    let result = bppt::wasm::plan(map(), request(""))
        .map_err(JsValue::from)
        .unwrap();
    let req = JSON::parse(r#"{"speed": 4, "model": "eq8"}"#).unwrap();
    let flight = bppt::wasm::fly(get(&result, "spline"), map(), req)
        .map_err(JsValue::from)
        .unwrap();
    let traj: Float64Array = get(&flight, "trajectory").dyn_into().unwrap();
    let rows = traj.to_vec();
    assert_eq!(num(&flight, "columns"), 7.0);
    assert!(rows.len() > 70 && rows.len().is_multiple_of(7));
    // paper-area-1 flies at 20 m: from 0.8 v^c and 5 m below, towards v^c and h^c.
    assert_eq!(
        (num(&flight, "altitude"), rows[5], rows[6]),
        (20.0, 3.2, 15.0)
    );
    let last = &rows[rows.len() - 7..];
    assert!(
        (last[5] - 4.0).abs() < 0.01 && (last[6] - 20.0).abs() < 0.01,
        "{last:?}"
    );
    let eq9 = JSON::parse(r#"{"speed": 4, "model": "eq9"}"#).unwrap();
    let nine = bppt::wasm::fly(get(&result, "spline"), map(), eq9)
        .map_err(JsValue::from)
        .unwrap();
    assert_eq!(num(&nine, "columns"), 5.0);
}

#[wasm_bindgen_test]
fn a_dropped_grid_file_imports_and_a_bad_one_throws() {
    let grid = "type octile\nheight 3\nwidth 4\nmap\n....\n.@@.\n....\n";
    let map = bppt::wasm::import_file(
        "tiny.map",
        grid.as_bytes(),
        JSON::parse(r#"{"cell": 2}"#).unwrap(),
    )
    .map_err(JsValue::from)
    .unwrap();
    assert_eq!(num(&map, "width"), 8.0);
    assert_eq!(num(&map, "height"), 6.0);
    let obstacles: js_sys::Array = get(&map, "obstacles").dyn_into().unwrap();
    assert_eq!(
        obstacles.length(),
        1,
        "the two blocked cells merge into one rectangle"
    );
    let e = bppt::wasm::import_file(
        "tiny.map",
        b"type octile\nheight 3\nwidth 4\nmap\n....\n",
        JsValue::UNDEFINED,
    )
    .map_err(JsValue::from)
    .unwrap_err();
    assert!(error_message(e).starts_with("tiny.map: "), "names the file");
    let e = bppt::wasm::import_file("city.geojson", b"{\"type\": \"Point\"}", JsValue::UNDEFINED)
        .map_err(JsValue::from)
        .unwrap_err();
    assert!(error_message(e).starts_with("city.geojson: "));
}

#[wasm_bindgen_test]
fn exports_parse_back() {
    let result = bppt::wasm::plan(map(), request(""))
        .map_err(JsValue::from)
        .unwrap();
    let spline = get(&result, "spline");
    let out = bppt::wasm::export_path(
        map(),
        spline.clone(),
        "geojson",
        JsValue::UNDEFINED,
        JsValue::UNDEFINED,
    )
    .map_err(JsValue::from)
    .unwrap();
    let text = get(&out, "text").as_string().unwrap();
    assert!(js_sys::Array::from(&get(&out, "notes")).length() >= 1);
    let v: serde_json::Value = serde_json::from_str(&text).unwrap();
    assert_eq!(
        v["geometry"]["type"]
            .as_str()
            .or(v["features"][0]["geometry"]["type"].as_str()),
        Some("LineString")
    );
    // The paper map has no geographic origin: a QGroundControl mission cannot be placed.
    let e = bppt::wasm::export_path(
        map(),
        spline.clone(),
        "plan",
        JsValue::UNDEFINED,
        JsValue::UNDEFINED,
    )
    .map_err(JsValue::from)
    .unwrap_err();
    assert_eq!(
        error_message(e),
        "a QGroundControl plan needs latitude and longitude, but the map has no \"origin\""
    );
    let csv = bppt::wasm::export_path(
        map(),
        spline.clone(),
        "csv",
        JSON::parse(r#"{"speed": 3}"#).unwrap(),
        JsValue::UNDEFINED,
    )
    .map_err(JsValue::from)
    .unwrap();
    let csv = get(&csv, "text").as_string().unwrap();
    assert!(csv.starts_with("t,x,y,psi,u\n") && csv.lines().count() > 10);
    let e = bppt::wasm::export_path(
        map(),
        spline.clone(),
        "csv",
        JSON::parse(r#"{"vehicle": "boat"}"#).unwrap(),
        JsValue::UNDEFINED,
    )
    .map_err(JsValue::from)
    .unwrap_err();
    assert!(error_message(e).contains("boat"));
    let e = bppt::wasm::export_path(map(), spline, "kml", JsValue::UNDEFINED, JsValue::UNDEFINED)
        .map_err(JsValue::from)
        .unwrap_err();
    assert_eq!(
        error_message(e),
        "format must be one of geojson, plan, wpl, svg, csv, got 'kml'"
    );
}

/// Issue 10: hostile input through the wasm API throws an `Error` with the core's text (the
/// same limits as the CLI), never traps.
#[wasm_bindgen_test]
fn hostile_input_throws_the_cores_words() {
    let throws = |r: Result<JsValue, wasm_bindgen::JsError>| {
        error_message(r.map_err(JsValue::from).unwrap_err())
    };
    let twice = r#"{"version": 1, "width": 100, "width": 5, "height": 100, "start": [1, 1], "goal": [9, 9]}"#;
    assert_eq!(throws(bppt::wasm::parse_map(twice)), "width is given twice");
    let typo = r#"{"version": 1, "width": 100, "height": 100, "start": [1, 1], "goal": [9, 9], "obstacle": []}"#;
    assert!(
        throws(bppt::wasm::validate_map(JSON::parse(typo).unwrap()))
            .starts_with("obstacle is not a map field")
    );
    let huge = r#"{"version": 1, "width": 1e300, "height": 100, "start": [1, 1], "goal": [9, 9]}"#;
    assert_eq!(
        throws(bppt::wasm::parse_map(huge)),
        "the map's width is 1e300 m, over the limit of 1000000 m"
    );
    let limits = bppt::wasm::limits().unwrap();
    assert_eq!(
        num(&limits, "maxInputBytes"),
        bppt::limits::MAX_INPUT_BYTES as f64
    );
    let grid = "type octile\nheight 1000000\nwidth 1000000\nmap\n.\n";
    let e = throws(bppt::wasm::import_file(
        "g.map",
        grid.as_bytes(),
        JsValue::UNDEFINED,
    ));
    assert!(e.contains("over the limit of 100000000 cells"), "{e}");
}

#[wasm_bindgen_test]
fn a_loaded_map_edited_plans_and_flies_as_the_whole_edited_map_does() {
    use bppt::wasm::{edit_map, fly, fly_loaded, load_map, plan, plan_loaded};
    let certified = || JSON::parse(r#"{"seed": 3}"#).unwrap();
    let stats_json = |r: &JsValue| {
        JSON::stringify(&get(r, "stats"))
            .unwrap()
            .as_string()
            .unwrap()
    };
    // Before any map is loaded, the loaded-map calls say so.
    let none = plan_loaded(certified()).map_err(JsValue::from).unwrap_err();
    assert!(error_message(none).contains("call loadMap(map) first"));
    load_map(map()).map_err(JsValue::from).unwrap();
    // Move the first building and the start, as a drag does.
    let edit = r#"{"obstacles": [[0, {"x": 20, "y": 30, "w": 40, "h": 25}]], "start": [12, 15]}"#;
    edit_map(JsValue::from_str(edit))
        .map_err(JsValue::from)
        .unwrap();
    let whole = map();
    let obstacles: js_sys::Array = get(&whole, "obstacles").dyn_into().unwrap();
    obstacles.set(
        0,
        JSON::parse(r#"{"x": 20, "y": 30, "w": 40, "h": 25}"#).unwrap(),
    );
    Reflect::set(&whole, &"start".into(), &JSON::parse("[12, 15]").unwrap()).unwrap();
    let a = plan_loaded(certified()).map_err(JsValue::from).unwrap();
    let b = plan(whole.clone(), certified())
        .map_err(JsValue::from)
        .unwrap();
    assert_eq!(get(&a, "status").as_string().unwrap(), "found");
    let mut sa = stats_json(&a);
    let mut sb = stats_json(&b);
    for s in [&mut sa, &mut sb] {
        // Everything but the clock.
        let v: serde_json::Value = serde_json::from_str(s).unwrap();
        let mut v = v.as_object().unwrap().clone();
        v.remove("plan_ms");
        *s = serde_json::Value::Object(v).to_string();
    }
    assert_eq!(sa, sb);
    let flight = JSON::parse(r#"{"speed": 5, "max_turn_rate": 1}"#).unwrap();
    let fa = fly_loaded(get(&a, "spline"), flight.clone())
        .map_err(JsValue::from)
        .unwrap();
    let fb = fly(get(&b, "spline"), whole, flight)
        .map_err(JsValue::from)
        .unwrap();
    assert_eq!(num(&fa, "max_cross_track"), num(&fb, "max_cross_track"));
    assert_eq!(get(&fa, "collision_free"), get(&fb, "collision_free"));
    // A bad edit names the field and loses nothing: the next plan is the same.
    let bad = edit_map(JsValue::from_str(
        r#"{"obstacles": [[0, {"x": 20, "y": 30, "w": 0, "h": 25}]]}"#,
    ))
    .map_err(JsValue::from)
    .unwrap_err();
    assert!(error_message(bad).contains("map edit: obstacles[0].w must be > 0"));
    let past = edit_map(JsValue::from_str(
        r#"{"obstacles": [[99, {"x": 1, "y": 1, "w": 1, "h": 1}]]}"#,
    ))
    .map_err(JsValue::from)
    .unwrap_err();
    assert!(error_message(past).contains("obstacles[99] is not on the map"));
    let again = plan_loaded(certified()).map_err(JsValue::from).unwrap();
    assert_eq!(
        num(&get(&again, "stats"), "length"),
        num(&get(&a, "stats"), "length")
    );
}

/// The message a call threw.
fn thrown(r: Result<JsValue, wasm_bindgen::JsError>) -> String {
    error_message(r.map_err(JsValue::from).unwrap_err())
}

/// The wasm core's memory now, bytes.
fn wasm_memory_bytes() -> f64 {
    let memory: js_sys::WebAssembly::Memory = wasm_bindgen::memory().dyn_into().unwrap();
    let buffer: js_sys::ArrayBuffer = memory.buffer().dyn_into().unwrap();
    f64::from(buffer.byte_length())
}

/// The cap `.cargo/config.toml` sets on the wasm memory (`--max-memory`), bytes.
const WASM_MEMORY_CAP: f64 = 1024.0 * 1024.0 * 1024.0;

/// `side x side` cells of a checkerboard as `.map` rows.
fn checker_rows(side: usize) -> String {
    (0..side)
        .map(|r| {
            (0..side)
                .map(|c| if (r + c) % 2 == 0 { '.' } else { '@' })
                .collect::<String>()
                + "\n"
        })
        .collect()
}

/// Issue 30 through the page's Import (`importFile`, `parseMap`, as the worker calls them):
/// small files that caused huge work (a checkerboard PNG of 25 kB and its `.map`, a long
/// label over many polygons, a count over the limit, a cover of too many cells) each throw
/// one line, and the core's memory stays far below its cap.
#[wasm_bindgen_test]
fn hostile_imports_throw_one_line_in_bounded_memory() {
    use bppt::io::import::imagery::encode_gray_png;
    let one_line = |what: &str, e: String, needle: &str| {
        assert!(e.contains(needle), "{what}: {e}");
        assert!(!e.contains('\n'), "{what}: {e}");
    };
    let side = 1500;
    let px: Vec<u8> = (0..side * side)
        .map(|i| {
            if (i % side + i / side) % 2 == 0 {
                0
            } else {
                255
            }
        })
        .collect();
    let png = encode_gray_png(side as u32, side as u32, &px).unwrap();
    assert!(png.len() < 100_000);
    let rectangles = "need more than 1000000 rectangles, the limit of obstacles in a map";
    let e = thrown(bppt::wasm::import_file("c.png", &png, JsValue::UNDEFINED));
    one_line("checkerboard PNG", e, rectangles);
    let grid = format!(
        "type octile\nheight {side}\nwidth {side}\nmap\n{}",
        checker_rows(side)
    );
    let e = thrown(bppt::wasm::import_file(
        "c.map",
        grid.as_bytes(),
        JsValue::UNDEFINED,
    ));
    one_line("checkerboard .map", e, rectangles);
    let squares: Vec<String> = (0..400)
        .map(|i| {
            let (x, y) = (
                24.94 + (i % 20) as f64 * 1e-4,
                60.17 + (i / 20) as f64 * 1e-4,
            );
            let (x1, y1) = (x + 5e-5, y + 5e-5);
            format!("[[[{x}, {y}], [{x1}, {y}], [{x1}, {y1}], [{x}, {y1}], [{x}, {y}]]]")
        })
        .collect();
    let label = format!(
        r#"{{"type": "Feature", "properties": {{"name": "{}"}}, "geometry": {{"type": "MultiPolygon", "coordinates": [{}]}}}}"#,
        "x".repeat(200_000),
        squares.join(", ")
    );
    for cover in ["bbox", "cells"] {
        let options = JSON::parse(&format!(r#"{{"cover": "{cover}"}}"#)).unwrap();
        let e = thrown(bppt::wasm::import_file(
            "label.geojson",
            label.as_bytes(),
            options,
        ));
        one_line("long label", e, "the labels' bytes");
    }
    let footprints: Vec<String> = (0..100)
        .map(|i| {
            let (x, y) = (24.0 + (i % 10) as f64 * 0.03, 60.0 + (i / 10) as f64 * 0.015);
            let (x1, y1) = (x + 0.026, y + 0.013);
            format!(
                r#"{{"type": "Feature", "properties": {{}}, "geometry": {{"type": "Polygon", "coordinates": [[[{x}, {y}], [{x1}, {y}], [{x1}, {y1}], [{x}, {y1}], [{x}, {y}]]]}}}}"#
            )
        })
        .collect();
    let big = format!(
        r#"{{"type": "FeatureCollection", "features": [{}]}}"#,
        footprints.join(", ")
    );
    let e = thrown(bppt::wasm::import_file(
        "big.geojson",
        big.as_bytes(),
        JSON::parse(r#"{"cover": "cells"}"#).unwrap(),
    ));
    one_line("cover cells", e, "use a larger cell or the bbox cover");
    let n = bppt::limits::MAX_OBSTACLES + 1;
    let mut many = String::from(
        r#"{"version":1,"width":1000,"height":1000,"start":[1,1],"goal":[999,999],"obstacles":["#,
    );
    many.push_str(&vec![r#"{"x":5,"y":5,"w":1,"h":1}"#; n].join(","));
    many.push_str("]}");
    let e = thrown(bppt::wasm::parse_map(&many));
    one_line("count", e, "over the limit of 1000000");
    drop(many);
    let used = wasm_memory_bytes();
    assert!(
        used < WASM_MEMORY_CAP / 2.0,
        "the core grew to {used} bytes of memory"
    );
}

/// The wasm memory cannot grow past its cap: an allocation of the whole cap fails (without
/// the cap, wasm32 grows to 4 GiB and this succeeds), and the core still answers after it.
#[wasm_bindgen_test]
fn the_wasm_memory_is_capped_at_one_gibibyte() {
    let mut v: Vec<u8> = Vec::new();
    assert!(
        v.try_reserve_exact(WASM_MEMORY_CAP as usize).is_err(),
        "an allocation of 1 GiB succeeded: the memory is not capped"
    );
    let mut w: Vec<u8> = Vec::new();
    assert!(w.try_reserve_exact(64 << 20).is_ok(), "64 MiB must fit");
    drop(w);
    let result = bppt::wasm::plan(map(), request(""))
        .map_err(JsValue::from)
        .unwrap();
    assert_eq!(get(&result, "status").as_string().unwrap(), "found");
}

#[wasm_bindgen_test]
fn the_vehicle_presets_are_the_cli_kinds_and_each_plans_as_its_request() {
    let presets = bppt::wasm::vehicles().unwrap();
    for kind in [
        bppt::VehicleKind::Multirotor,
        bppt::VehicleKind::FixedWing,
        bppt::VehicleKind::Constant,
    ] {
        let v = get(&presets, &kind.to_string());
        let want = kind.vehicle();
        assert_eq!(num(&v, "speed"), want.speed);
        assert_eq!(num(&v, "max_turn_rate"), want.max_turn_rate);
        assert_eq!(num(&v, "min_speed"), want.min_speed);
        assert_eq!(num(&v, "max_accel"), want.max_accel);
        assert_eq!(num(&v, "max_lateral_accel"), want.max_lateral_accel);
        assert_eq!(num(&v, "max_climb_rate"), want.max_climb_rate);
        assert_eq!(num(&v, "max_descent_rate"), want.max_descent_rate);
        assert_eq!(num(&v, "max_vertical_accel"), want.max_vertical_accel);
        assert_eq!(num(&v, "min_altitude"), want.min_altitude);
        assert_eq!(num(&v, "max_altitude"), want.max_altitude);
        assert_eq!(num(&v, "roof_clearance"), want.roof_clearance);
        // A preset is a plan request's vehicle as it stands: it plans, and the plan's profile
        // keeps its least speed.
        let plan = bppt::wasm::plan(
            JSON::parse(PAPER_AREA_1).unwrap(),
            JSON::parse(&JSON::stringify(&v).unwrap().as_string().unwrap()).unwrap(),
        )
        .unwrap();
        let profile = get(&plan, "profile");
        if !profile.is_null() && !profile.is_undefined() {
            assert!(num(&profile, "min_speed") >= want.min_speed * (1.0 - 1e-9));
        }
    }
}

/// Issue 28: the last plan climbs over a 40 m box; its flight flies the height profile,
/// checked in 3D, and its CSV carries the height flown.
#[wasm_bindgen_test]
fn a_plan_over_a_building_is_flown_and_exported_at_its_height_profile() {
    let over = || {
        JSON::parse(
            r#"{"version": 1, "width": 300, "height": 300, "start": [20, 150], "goal": [280, 150],
                "altitude": 20, "obstacles": [{"x": 120, "y": 20, "w": 60, "h": 260, "height": 40}]}"#,
        )
        .unwrap()
    };
    let result = bppt::wasm::plan(over(), JsValue::UNDEFINED)
        .map_err(JsValue::from)
        .unwrap();
    let top = num(&get(&result, "height"), "top_altitude");
    let spline = get(&result, "spline");
    let req = JSON::parse(r#"{"speed": 5, "max_turn_rate": 1, "model": "eq8"}"#).unwrap();
    let flight = bppt::wasm::fly(spline.clone(), over(), req)
        .map_err(JsValue::from)
        .unwrap();
    assert_eq!(get(&flight, "collision_free").as_bool(), Some(true));
    let vertical = get(&flight, "vertical");
    assert!(num(&vertical, "max_height_error") < 1.0);
    assert!(num(&vertical, "least_height_above_roofs") >= 5.0 - 1e-3);
    let rows: Float64Array = get(&flight, "trajectory").dyn_into().unwrap();
    let rows = rows.to_vec();
    let highest = rows.chunks(7).map(|r| r[6]).fold(0.0, f64::max);
    assert!(highest >= 45.0 - 1e-3 && highest <= top + 1.0, "{highest}");
    let csv = bppt::wasm::export_path(
        over(),
        spline,
        "csv",
        JsValue::UNDEFINED,
        JsValue::UNDEFINED,
    )
    .map_err(JsValue::from)
    .unwrap();
    let text = get(&csv, "text").as_string().unwrap();
    assert!(text.starts_with("t,x,y,psi,u,h\n"), "{}", &text[..40]);
    let notes = js_sys::Array::from(&get(&csv, "notes"));
    assert!(
        notes
            .iter()
            .any(|n| n.as_string().unwrap().contains("touching no building"))
    );
}

/// Issue 28: the page passes a plan's `height` to `exportPath`, and the mission climbs over the
/// 40 m box with it; a broken profile is refused, naming it.
#[wasm_bindgen_test]
fn export_path_flies_the_height_it_is_given_and_refuses_a_broken_one() {
    let over = || {
        JSON::parse(
            r#"{"version": 1, "width": 300, "height": 300, "start": [20, 150], "goal": [280, 150],
                "altitude": 20, "origin": [60.17, 24.94],
                "obstacles": [{"x": 120, "y": 20, "w": 60, "h": 260, "height": 40}]}"#,
        )
        .unwrap()
    };
    let result = bppt::wasm::plan(over(), JsValue::UNDEFINED)
        .map_err(JsValue::from)
        .unwrap();
    let (spline, height) = (get(&result, "spline"), get(&result, "height"));
    let wpl = bppt::wasm::export_path(over(), spline.clone(), "wpl", JsValue::UNDEFINED, height)
        .map_err(JsValue::from)
        .unwrap();
    let text = get(&wpl, "text").as_string().unwrap();
    let top = text
        .lines()
        .skip(2)
        .map(|l| l.split('\t').collect::<Vec<_>>())
        .filter(|f| f[3] == "16")
        .map(|f| f[10].parse::<f64>().unwrap())
        .fold(0.0, f64::max);
    assert!(
        top >= 45.0,
        "the waypoints stay at {top} m, under the roof + 5 m"
    );
    let broken = JSON::parse(
        r#"{"spline": {"degree": 2, "knots": [0, 0, 0, 1, 1, 1], "control_values": [1, 2, 3]},
            "overflown": [0]}"#,
    )
    .unwrap();
    let e = bppt::wasm::export_path(over(), spline, "plan", JsValue::UNDEFINED, broken)
        .map_err(JsValue::from)
        .unwrap_err();
    assert!(error_message(e).starts_with("height: a height profile is cubic"));
}
