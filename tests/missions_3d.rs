//! Missions over buildings (issue 28): the `.plan` and WPL of a plan that climbs carry each
//! waypoint's altitude, and every straight leg an autopilot flies between them is checked
//! here, densely and apart from the exporter's own clipping, above every roof it passes over
//! (roof + roof clearance), within the band's ceiling and the vehicle's climb and descent rates.

mod common;

use bppt::io::export::{Climb, ClimbInput, Mission, MissionOptions, build_mission};
use bppt::world::map::GeoOrigin;
use bppt::{Map, Plan, PlanRequest, Point, Vehicle};

/// Issue 28's one-box map (a 40 m box across a 260 m line flown at 20 m), geo-referenced.
fn one_box() -> Map {
    let mut m = common::one_box(40.0);
    m.origin = Some(GeoOrigin::new(60.17, 24.94));
    m
}

fn planned(map: &Map) -> Plan {
    let plan = bppt::plan(map, &PlanRequest::default()).unwrap();
    assert!(plan.height.is_some(), "the plan goes round the box");
    plan
}

fn mission(map: &Map, plan: &Plan, climb: &Climb) -> Mission {
    let o = MissionOptions {
        vehicle: PlanRequest::default().vehicle,
        ..MissionOptions::default()
    };
    build_mission(map, plan.spline.as_ref().unwrap(), Some(climb), &o, "test").unwrap()
}

/// The least altitude, over 2,000 points of each straight leg (altitude linear along it), at
/// a point within `reach` of the footprint of a building flown over, minus the level it must
/// keep there (roof + clearance); positive when every leg clears every roof.
fn least_roof_margin(m: &Mission, map: &Map, reach: f64, clearance: f64) -> f64 {
    let mut least = f64::INFINITY;
    for i in 1..m.path.len() {
        let (a, b) = (m.path[i - 1], m.path[i]);
        let (ha, hb) = (m.altitudes[i - 1], m.altitudes[i]);
        for k in 0..=2000 {
            let u = k as f64 / 2000.0;
            let p = Point::new(a.x + u * (b.x - a.x), a.y + u * (b.y - a.y));
            let h = ha + u * (hb - ha);
            for &j in &m.overflown {
                let o = &map.obstacles[j];
                let dx = (o.x - p.x).max(p.x - (o.x + o.w)).max(0.0);
                let dy = (o.y - p.y).max(p.y - (o.y + o.h)).max(0.0);
                if dx.hypot(dy) <= reach {
                    least = least.min(h - (o.height.unwrap() + clearance));
                }
            }
        }
    }
    least
}

/// Every leg climbs and descends within the vehicle's rates at its commanded speed (read as
/// horizontal speed) and stays within the band's ceiling.
fn assert_within_vertical_limits(m: &Mission, v: &Vehicle) {
    for (i, &speed) in m.speeds.legs.iter().enumerate() {
        let d = m.path[i].distance(m.path[i + 1]);
        let rise = m.altitudes[i + 1] - m.altitudes[i];
        let rate = if rise > 0.0 {
            v.max_climb_rate
        } else {
            v.max_descent_rate
        };
        assert!(
            speed * rise.abs() <= rate * d + 1e-9 || m.speeds.below_step.contains(&i),
            "leg {i}: {speed} m/s over {d} m climbing {rise} m"
        );
    }
    assert!(m.altitudes.iter().all(|&h| h <= v.max_altitude + 1e-9));
}

#[test]
fn a_mission_over_a_box_climbs_over_it_on_every_leg_and_lands_where_it_took_off_from() {
    let map = one_box();
    let plan = planned(&map);
    let climb = Climb::from(plan.height.as_ref().unwrap());
    let m = mission(&map, &plan, &climb);
    let v = PlanRequest::default().vehicle;
    assert_eq!(m.overflown, vec![0]);
    // Takeoff at the map's 20 m, over the 40 m box at 40 + 5 m or more, back to 20 m.
    assert_eq!(m.altitude, 20.0);
    assert_eq!(m.altitudes[0], 20.0);
    assert!((m.altitudes[m.altitudes.len() - 1] - 20.0).abs() < 1e-9);
    let top = m.altitudes.iter().copied().fold(0.0, f64::max);
    assert!((45.0..=120.0).contains(&top), "top {top}");
    // Every straight leg is above the roof wherever it is within the reach the mission states
    // (the map's clearance, the turn's stray and the edge margin), by an independent check.
    let reach = map.clearance + (m.deviation_bound - m.chord_error) + 2.0;
    let margin = least_roof_margin(&m, &map, reach, v.roof_clearance);
    assert!(
        margin >= -1e-9,
        "a leg passes {margin} m below roof + clearance"
    );
    assert_within_vertical_limits(&m, &v);
    // The waypoints follow h(s): the mission climbs where the plan does, not at once.
    let rising = m
        .altitudes
        .windows(2)
        .filter(|w| w[1] > w[0] + 1e-9)
        .count();
    assert!(rising >= 3, "{:?}", m.altitudes);
    // The box is flown over, so it is not a no-fly polygon of the fence.
    assert!(m.fence.polygons.is_empty(), "{:?}", m.fence.polygons);
    assert!(
        m.notes
            .iter()
            .any(|n| n.starts_with("Climbs over 1 building(s)"))
    );
    assert!(
        !m.notes
            .iter()
            .any(|n| n.contains("pass through a building"))
    );
    // The same curve without its height profile: one altitude, through the block, and said.
    let o = MissionOptions {
        vehicle: v,
        ..MissionOptions::default()
    };
    let flat = build_mission(&map, plan.spline.as_ref().unwrap(), None, &o, "test").unwrap();
    assert!(flat.altitudes.iter().all(|&h| h == 20.0));
    assert!(
        flat.notes
            .iter()
            .any(|n| n.starts_with("Warning: ") && n.contains("legs pass through a building")),
        "{:?}",
        flat.notes
    );
}

#[test]
fn a_hand_made_profile_that_stays_low_is_raised_over_the_roof_it_names() {
    // The plan's curve over the box, but a profile that never climbs: the exporter does not
    // trust it, and raises every leg over the box to roof + clearance.
    let map = one_box();
    let plan = planned(&map);
    let length = plan.spline.as_ref().unwrap().length();
    let flat: ClimbInput = serde_json::from_value(serde_json::json!({
        "spline": {"degree": 3, "knots": [0.0, 0.0, 0.0, 0.0, length, length, length, length],
                   "control_values": [20.0, 20.0, 20.0, 20.0]},
        "overflown": [0],
        "cruise_altitude": 20.0
    }))
    .unwrap();
    let m = mission(&map, &plan, &flat.climb().unwrap());
    let v = PlanRequest::default().vehicle;
    let reach = map.clearance + (m.deviation_bound - m.chord_error) + 2.0;
    assert!(least_roof_margin(&m, &map, reach, v.roof_clearance) >= -1e-9);
    // The line is one straight leg across the box: both its ends are raised, so the takeoff
    // climbs to the roof's level and the vehicle lands from it.
    assert_eq!(m.path.len(), 2);
    assert_eq!(m.altitudes, vec![45.0, 45.0]);
    assert_eq!(m.altitude, 45.0);
    assert_within_vertical_limits(&m, &v);
}

#[test]
fn a_climb_that_does_not_fit_the_map_or_the_options_is_refused_naming_why() {
    let map = one_box();
    let plan = planned(&map);
    let spline = plan.spline.as_ref().unwrap();
    let good = Climb::from(plan.height.as_ref().unwrap());
    let o = MissionOptions {
        vehicle: PlanRequest::default().vehicle,
        ..MissionOptions::default()
    };
    let err = |c: &Climb, o: &MissionOptions| {
        build_mission(&map, spline, Some(c), o, "test")
            .unwrap_err()
            .to_string()
    };
    let mut c = good.clone();
    c.overflown = vec![3];
    assert!(err(&c, &o).contains("obstacle 3, but the map has 1 obstacles"));
    let mut tall = map.clone();
    tall.obstacles[0].height = None;
    let e = build_mission(&tall, spline, Some(&good), &o, "test").unwrap_err();
    assert!(e.to_string().contains("which has no height"), "{e}");
    tall.obstacles[0].height = Some(118.0);
    let e = build_mission(&tall, spline, Some(&good), &o, "test").unwrap_err();
    assert!(e.to_string().contains("above the 120 m ceiling"), "{e}");
    // A profile of another plan: its length is not the curve's.
    let short: ClimbInput = serde_json::from_value(serde_json::json!({
        "spline": {"degree": 3, "knots": [0, 0, 0, 0, 100, 100, 100, 100],
                   "control_values": [20, 30, 30, 20]},
        "overflown": [0]
    }))
    .unwrap();
    assert!(err(&short.climb().unwrap(), &o).contains("it belongs to another plan"));
    // One altitude asked of a plan that climbs.
    let fixed = MissionOptions {
        altitude: Some(30.0),
        ..o
    };
    assert!(err(&good, &fixed).contains("leave the altitude out"));
    // Broken profiles are refused when read.
    for (spline, says) in [
        (
            serde_json::json!({"degree": 2, "knots": [0, 0, 0, 1, 1, 1], "control_values": [1, 2, 3]}),
            "cubic",
        ),
        (
            serde_json::json!({"degree": 3, "knots": [0, 0, 0, 0, 1, 1, 1], "control_values": [1, 2, 3, 4]}),
            "one knot more",
        ),
        (
            serde_json::json!({"degree": 3, "knots": [0, 0, 0, 0, 2, 1, 1, 1], "control_values": [1, 2, 3, 4]}),
            "must not decrease",
        ),
        (
            serde_json::json!({"degree": 3, "knots": [0, 0, 0, 0.5, 1, 1, 1, 1], "control_values": [1, 2, 3, 4]}),
            "clamped",
        ),
    ] {
        let c: ClimbInput =
            serde_json::from_value(serde_json::json!({"spline": spline, "overflown": []})).unwrap();
        let e = c.climb().unwrap_err();
        assert!(e.contains(says), "{e}");
    }
}

#[test]
fn a_plan_at_one_altitude_writes_one_altitude_as_before() {
    let mut map = one_box();
    map.obstacles[0].height = None;
    let plan = bppt::plan(&map, &PlanRequest::default()).unwrap();
    assert!(plan.height.is_none());
    let m = build_mission(
        &map,
        plan.spline.as_ref().unwrap(),
        None,
        &MissionOptions::default(),
        "test",
    )
    .unwrap();
    assert!(m.overflown.is_empty());
    assert!(m.altitudes.iter().all(|&h| h == 20.0));
    assert!(!m.notes.iter().any(|n| n.starts_with("Climbs over")));
}
