//! The `bppt plan --json` contract other tools rely on, and bad input on the command line.

mod common;

use common::cli::{run as bppt, run_json as bppt_json};
use common::independent;

#[test]
fn plan_json_has_the_contract_and_its_spline_reproduces_the_curve() {
    let seed = common::FixedRun::SEED.to_string();
    let v = bppt_json(&[
        "plan",
        "maps/paper-area-1.json",
        "--mode",
        "paper",
        "--samples",
        "200",
        "--step",
        "5",
        "--seed",
        &seed,
        "--json",
    ]);
    assert_eq!(v["status"], "found");
    for key in [
        "samples",
        "free_samples",
        "positions_used",
        "iterations",
        "length",
        "max_curvature",
        "clearance_kept",
        "plan_ms",
    ] {
        assert!(v["stats"][key].is_number(), "stats.{key} missing");
    }
    assert_eq!(
        v["stats"]["length"].as_f64(),
        Some(common::FixedRun::LENGTH)
    );
    // The spline alone, evaluated by a textbook Cox–de Boor sum, runs from start to goal.
    let k = v["spline"]["degree"].as_u64().unwrap() as usize;
    let knots: Vec<f64> = v["spline"]["knots"]
        .as_array()
        .unwrap()
        .iter()
        .map(|x| x.as_f64().unwrap())
        .collect();
    let cps: Vec<bppt::Point> =
        serde_json::from_value(v["spline"]["control_points"].clone()).unwrap();
    assert_eq!(
        knots.len(),
        cps.len() + k + 1,
        "the full clamped knot vector"
    );
    let s = bppt::BSpline::new(k, knots, cps).unwrap();
    let poly = independent::dense(&s, 2000);
    let map = bppt::Map::from_json_str(common::PAPER_AREA_1).unwrap();
    assert!(poly[0].distance(map.start) < 1e-9 && poly.last().unwrap().distance(map.goal) < 1e-9);
    let len: f64 = poly.windows(2).map(|w| w[0].distance(w[1])).sum();
    assert!((len - common::FixedRun::LENGTH).abs() < 1e-3 * len);
}

#[test]
fn bad_input_exits_2_with_one_line_naming_the_problem() {
    let dir = common::cli::temp_dir("cli", "plan");
    let bad = dir.join("bad.json");
    std::fs::write(&bad, r#"{"version": 1, "width": 200, "height": 150, "start": [1, 1], "goal": [9, 9], "obstacles": [{"x": 5, "y": 5, "w": -2, "h": 3}]}"#).unwrap();
    let cases: [(&[&str], &str); 4] = [
        (
            &["plan", bad.to_str().unwrap()],
            "obstacles[0].w must be > 0, got -2",
        ),
        (
            &["plan", "maps/paper-area-1.json", "--samples", "many"],
            "invalid value 'many' for '--samples <L>'",
        ),
        (
            &["plan", "maps/paper-area-1.json", "--degree", "9"],
            "degree must be in 1..=7, got 9",
        ),
        (
            &["plan", "no/such/map.json"],
            "cannot read no/such/map.json",
        ),
    ];
    for (args, needle) in cases {
        let out = bppt(args);
        assert_eq!(out.status.code(), Some(2), "{args:?}");
        let err = String::from_utf8_lossy(&out.stderr);
        assert!(err.contains(needle), "{args:?}: {err}");
        assert_eq!(
            err.trim_end().lines().count(),
            1,
            "{args:?}: one line, got {err}"
        );
        assert!(out.stdout.is_empty());
    }
}

/// Regression: `--max-turn-rate NaN` was blamed on a missing `--fly` (NaN is not equal to
/// itself, so the flight options looked changed); the vehicle is named with its limits.
#[test]
fn a_bad_vehicle_is_named_with_its_limits() {
    for extra in [&[][..], &["--fly"][..]] {
        let out = bppt(
            &[
                &["plan", "maps/paper-area-1.json", "--max-turn-rate", "NaN"][..],
                extra,
            ]
            .concat(),
        );
        assert_eq!(out.status.code(), Some(2));
        let err = String::from_utf8_lossy(&out.stderr);
        assert!(
            err.contains("max_turn_rate must be a turn rate in [0.0001, 100] rad/s, got NaN"),
            "{err}"
        );
    }
    let out = bppt(&["plan", "maps/paper-area-1.json", "--speed", "-3"]);
    assert!(
        String::from_utf8_lossy(&out.stderr).contains("speed must be a speed in [0.01, 1000] m/s")
    );
}

/// The vertical limits and the band are checked like the others, each named in one line.
#[test]
fn a_bad_band_or_vertical_limit_is_named_in_one_line() {
    for (args, want) in [
        (
            &["--max-altitude", "5"][..],
            "max_altitude must be a height in [10, 10000] m (at or above min_altitude), got 5",
        ),
        (
            &["--max-climb-rate", "0"][..],
            "max_climb_rate must be a vertical speed in [0.01, 1000] m/s, got 0",
        ),
        (
            &["--roof-clearance", "-1"][..],
            "roof_clearance must be a height in [0, 1000] m, got -1",
        ),
        (
            &["--vehicle", "fixed-wing", "--min-altitude", "NaN"][..],
            "min_altitude must be a height in [0, 10000] m, got NaN",
        ),
    ] {
        let out = bppt(&[&["plan", "maps/paper-area-1.json"][..], args].concat());
        assert_eq!(out.status.code(), Some(2), "{args:?}");
        let err = String::from_utf8_lossy(&out.stderr);
        assert_eq!(err.lines().count(), 1, "{err}");
        assert!(err.contains(want), "{err}");
    }
}
