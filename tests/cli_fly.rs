//! `bppt plan --fly`: the flight block of the JSON contract and the bad-input exits.

mod common;

use common::cli::{run as bppt, run_json as bppt_json};
use serde_json::Value;

#[test]
fn plan_json_with_fly_has_the_flight_block() {
    let v = bppt_json(&[
        "plan",
        "maps/paper-area-1.json",
        "--mode",
        "certified",
        "--samples",
        "400",
        "--fly",
        "--speed",
        "2",
        "--model",
        "eq9",
        "--json",
    ]);
    let f = &v["flight"];
    for key in [
        "duration_s",
        "max_cross_track",
        "rms_cross_track",
        "max_turn_rate",
        "turn_rate_limit",
        "final_distance_to_goal",
    ] {
        assert!(f[key].is_number(), "{key}: {}", f[key]);
    }
    assert_eq!(
        (f["collision_free"].as_bool(), f["reached_goal"].as_bool()),
        (Some(true), Some(true))
    );
    assert_eq!(
        (f["model"].as_str(), f["end"].as_str()),
        (Some("eq9"), Some("reached_goal"))
    );
    // Flown by the speed profile: each row carries the speed (and the height).
    let traj = f["trajectory"].as_array().unwrap();
    assert!(traj.len() > 100 && traj.iter().all(|s| s.as_array().unwrap().len() == 7));
    assert_eq!(traj[1][0].as_f64(), Some(0.05));
    assert!(
        traj.iter()
            .all(|s| (0.0..=5.0).contains(&s[5].as_f64().unwrap()))
    );
    let planned = v["profile"]["duration_s"].as_f64().unwrap();
    assert_eq!(f["profile_duration_s"].as_f64(), Some(planned));
    assert!(f["timing"]["feasible"].as_bool().unwrap() && f["timing"]["profile"].is_array());
}

#[test]
fn plan_without_fly_has_no_flight_block_and_summary_has_a_flight_line() {
    let out = bppt(&["plan", "maps/paper-area-1.json", "--json"]);
    let v: Value = serde_json::from_slice(&out.stdout).unwrap();
    assert!(v.get("flight").is_none());
    let out = bppt(&[
        "plan",
        "maps/paper-area-1.json",
        "--mode",
        "certified",
        "--samples",
        "400",
        "--fly",
    ]);
    let text = String::from_utf8(out.stdout).unwrap();
    // The plan's vehicle flies it: the default 5 m/s and 1 rad/s shaped the curve.
    assert!(
        text.contains("  flight (eq10, 5 m/s, u_max 1.000 rad/s): reached the goal"),
        "{text}"
    );
    assert!(text.contains("collision-free"), "{text}");
    assert!(
        text.contains("  flyable at up to 5 m/s with a turn rate of 1 rad/s"),
        "{text}"
    );
    assert!(!text.contains("curve too tight"), "{text}");
    // The paper's curve is not shaped by the vehicle: flown at a constant 10 m/s (eq. 10 as
    // printed) it is too tight; a multirotor of the same cruise speed slows for its corners.
    let paper_at_10 = |vehicle: &str| {
        let out = bppt(&[
            "plan",
            "maps/paper-area-1.json",
            "--mode",
            "paper",
            // The walk as printed zig-zags into near-cusps that no vehicle flies at speed;
            // the progress reading gives a chain a multirotor flies by slowing down (seed 2).
            "--readings",
            "progress",
            "--seed",
            "2",
            "--vehicle",
            vehicle,
            "--speed",
            "10",
            "--max-turn-rate",
            "0.566",
            "--fly",
        ]);
        String::from_utf8(out.stdout).unwrap()
    };
    let text = paper_at_10("constant");
    assert!(text.contains("NOT flyable at 10 m/s"), "{text}");
    assert!(text.contains("curve too tight"), "{text}");
    let text = paper_at_10("multirotor");
    assert!(text.contains("  flyable at up to 10 m/s"), "{text}");
    assert!(text.contains("slows to"), "{text}");
}

#[test]
fn bad_flight_options_exit_2_naming_the_field() {
    let out = bppt(&["plan", "maps/paper-area-1.json", "--fly", "--speed", "-1"]);
    assert_eq!(out.status.code(), Some(2));
    assert_eq!(
        String::from_utf8_lossy(&out.stderr).trim(),
        "bppt: speed must be a speed in [0.01, 1000] m/s, got -1"
    );
    let out = bppt(&["plan", "maps/paper-area-1.json", "--dt", "0.1"]);
    assert_eq!(out.status.code(), Some(2));
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(
        err.contains("required arguments were not provided: --fly") && err.lines().count() == 1,
        "{err}"
    );
}

#[test]
fn fly_with_eq8_adds_speed_and_height_columns_at_the_map_altitude() {
    // Eq. (10) as printed: one commanded speed, which the autopilot climbs to.
    let args = [
        "plan",
        "maps/paper-area-1.json",
        "--samples",
        "400",
        "--vehicle",
        "constant",
        "--fly",
        "--model",
        "eq8",
    ];
    let v = bppt_json(&[&args[..], &["--json"]].concat());
    let f = &v["flight"];
    // paper-area-1 flies at 20 m: the climb starts 5 m below, at 0.8 of the plan's 5 m/s.
    assert_eq!(
        (f["model"].as_str(), f["altitude"].as_f64()),
        (Some("eq8"), Some(20.0))
    );
    let traj = f["trajectory"].as_array().unwrap();
    assert!(traj.iter().all(|s| s.as_array().unwrap().len() == 7));
    assert_eq!(
        (traj[0][5].as_f64(), traj[0][6].as_f64()),
        (Some(4.0), Some(15.0))
    );
    let last = traj.last().unwrap();
    assert!((last[5].as_f64().unwrap() - 5.0).abs() < 0.01, "{last:?}");
    assert!((last[6].as_f64().unwrap() - 20.0).abs() < 0.01, "{last:?}");
    let text = String::from_utf8(bppt(&args).stdout).unwrap();
    assert!(
        text.contains("  autopilot (eq8): speed 5.00 m/s and height 20.00 m"),
        "{text}"
    );
    // A multirotor's autopilot is commanded the profile: from rest, to a hover at the goal.
    let v = bppt_json(&[&args[..4], &["--fly", "--model", "eq8", "--json"]].concat());
    let traj = v["flight"]["trajectory"].as_array().unwrap();
    assert_eq!(traj[0][5].as_f64(), Some(0.0));
    let last = traj.last().unwrap()[5].as_f64().unwrap();
    assert!(last < 2.5, "{last} m/s at the end");
    assert!(v["flight"]["reached_goal"].as_bool().unwrap());
}
