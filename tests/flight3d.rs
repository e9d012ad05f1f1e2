//! The flight of a plan in three dimensions (issue 28): eq. (8)'s height loop commanded by
//! `h(s)` against a closed form (a straight line over one box), the kinematic vertical
//! channel of eqs. (9) and (10), and the 3D touch test catching a flight through a roof.

mod common;

use bppt::planner::height::{HeightPlan, HeightSpline};
use bppt::uav::flight::fly_over;
use bppt::uav::flight::vertical::{Boxes, HeightTrack};
use bppt::{Flight, FlightModel, FlightRequest, Map, Plan, PlanRequest};

/// `h(s)` by the textbook Cox–de Boor recursion (apart from the core's de Boor).
fn h_independent(h: &HeightSpline, s: f64) -> f64 {
    let (t, c) = (h.knots(), h.control_values());
    let end = *t.last().unwrap();
    (0..c.len())
        .map(|i| c[i] * common::independent::basis(t, i, 3, s.clamp(0.0, end), end))
        .sum()
}

fn plan_and_fly(model: FlightModel) -> (Map, Plan, Flight) {
    let map = common::one_box(40.0);
    let req = PlanRequest::default();
    let plan = bppt::plan(&map, &req).unwrap();
    let request = FlightRequest {
        model,
        ..FlightRequest::of(req.vehicle)
    };
    let flight = fly_over(
        plan.spline.as_ref().unwrap(),
        &Boxes::new(&map),
        &request,
        plan.profile.as_ref(),
        HeightTrack::of(plan.height.as_ref().unwrap()),
    )
    .unwrap();
    (map, plan, flight)
}

#[test]
fn eq8_climbs_over_the_box_within_a_metre_of_h_and_never_below_the_roof_clearance() {
    let (map, plan, f) = plan_and_fly(FlightModel::Eq8);
    let hp: &HeightPlan = plan.height.as_ref().unwrap();
    let roof_clearance = PlanRequest::default().vehicle.roof_clearance;
    assert!(f.reached_goal && f.collision_free, "{:?}", f.collision_at);
    assert!(f.max_cross_track <= 0.5, "{}", f.max_cross_track);
    // The line is straight: the arc length of a point is x - 20, so h(s) is known at every
    // sample without the core's tracker.
    let (mut worst, mut over_roof) = (0.0f64, 0);
    let o = &map.obstacles[0];
    for r in &f.trajectory {
        assert!((r.y - 150.0).abs() < 0.5);
        let h = r.speed_height.expect("eq. (8) rows carry the height").h;
        worst = worst.max((h - h_independent(&hp.spline, r.x - 20.0)).abs());
        if r.x >= o.x - map.clearance && r.x <= o.x + o.w + map.clearance {
            // h(s) is at the roof plus its clearance where the climb levels off over the box's
            // edge; the loop, its command held over each 0.05 s step, is within 0.1 mm of it.
            assert!(
                h >= 40.0 + roof_clearance - 1e-4,
                "h = {h} over the roof at x = {}",
                r.x
            );
            over_roof += 1;
        }
    }
    // The target is 1 m; the feed-forward makes h(s) a solution of the loop, so what is left
    // is the command held over each step (2 mm, seen).
    assert!(worst <= 0.05, "{worst} m from h(s)");
    assert!(over_roof > 100, "{over_roof} samples over the roof");
    // It starts on the profile, at the cruise altitude, and ends there.
    let first = f.trajectory[0].speed_height.unwrap().h;
    let last = f.trajectory.last().unwrap().speed_height.unwrap().h;
    assert_eq!(first, hp.cruise_altitude);
    assert!((last - hp.cruise_altitude).abs() < 0.1, "{last}");
    // What the flight reports agrees with the above and with the plan's proven rates.
    let v = f.vertical.as_ref().unwrap();
    assert!(
        (v.max_height_error - worst).abs() < 0.05,
        "{} vs {worst}",
        v.max_height_error
    );
    assert!(v.least_height_above_roofs.unwrap() >= roof_clearance - 1e-4);
    assert!(v.height_range[1] >= 45.0 - 1e-4 && v.height_range[1] <= hp.top_altitude + 1.0);
    // No faster than the profile where it is, so no steeper than the proven climb and descent.
    assert!(v.max_climb_rate <= hp.max_climb_rate * 1.01, "{v:?}");
    assert!(v.max_descent_rate <= hp.max_descent_rate * 1.01, "{v:?}");
    assert!(v.max_climb_rate > 0.5 && v.max_descent_rate > 0.5);
    // The flight keeps the plan's schedule.
    let planned = plan.stats.flight_time_s.unwrap();
    assert!((f.duration_s - planned).abs() < 0.02 * planned);
}

#[test]
fn eqs_9_and_10_carry_the_height_profile_in_a_kinematic_channel() {
    for model in [FlightModel::Eq9, FlightModel::Eq10] {
        let (_, plan, f) = plan_and_fly(model);
        let hp = plan.height.as_ref().unwrap();
        assert!(f.reached_goal && f.collision_free, "{model:?}");
        // Each row flies h at its own closest point: here s = x - 20 within the cross-track.
        for r in &f.trajectory {
            let h = r.speed_height.unwrap().h;
            assert!((h - h_independent(&hp.spline, r.x - 20.0)).abs() < 0.05);
        }
        let least = f
            .vertical
            .as_ref()
            .unwrap()
            .least_height_above_roofs
            .unwrap();
        assert!(least >= 5.0 - 1e-9, "{least}");
        assert_eq!(f.trajectory[0].row().len(), 7);
    }
}

#[test]
fn a_height_profile_that_does_not_climb_is_caught_flying_through_the_roof() {
    // The plan's curve flown at a flat 20 m: through the 40 m box, which the 3D test catches
    // where the flight reaches its footprint (x = 120); at 50 m it is clear.
    let map = common::one_box(40.0);
    let plan = bppt::plan(&map, &PlanRequest::default()).unwrap();
    let spline = plan.spline.as_ref().unwrap();
    let len = plan.profile.as_ref().unwrap().length();
    let boxes = Boxes::new(&map);
    for (level, clear) in [(20.0, false), (50.0, true)] {
        let flat = HeightSpline::uniform(len, 1, vec![level; 4]);
        let track = HeightTrack { spline: &flat };
        for model in [FlightModel::Eq8, FlightModel::Eq10] {
            let request = FlightRequest {
                model,
                ..FlightRequest::default()
            };
            let f = fly_over(spline, &boxes, &request, None, track).unwrap();
            assert_eq!(f.collision_free, clear, "{model:?} at {level} m");
            if !clear {
                let t = f.collision_at.unwrap();
                let at = f.trajectory.iter().find(|r| r.t == t).unwrap();
                assert!((at.x - 120.0).abs() < 1.0, "touched at x = {}", at.x);
            }
        }
    }
    // A 2D check holds the one altitude of the map: with the map's altitude above the roof
    // the box is not an obstacle to it, and the flight at 20 m through the box passes it.
    let mut high = map.clone();
    high.altitude = Some(60.0);
    let flat = HeightSpline::uniform(len, 1, vec![20.0; 4]);
    let request = FlightRequest {
        altitude: Some(20.0),
        ..FlightRequest::default()
    };
    let flat_2d = bppt::uav::flight::fly_profiled(spline, &bppt::World::new(&high), &request, None);
    assert!(flat_2d.unwrap().collision_free);
    let track = HeightTrack { spline: &flat };
    assert!(
        !fly_over(spline, &Boxes::new(&high), &request, None, track)
            .unwrap()
            .collision_free
    );
}

#[test]
fn helsinki_plans_over_buildings_are_flown_within_the_targets_touching_nothing() {
    // The shared OpenStreetMap buildings of central Helsinki (skipped when absent): the default
    // plan of seed 5 climbs over buildings; each model flies it within 0.5 m of the curve and
    // 1 m of h(s), touching no box in 3D.
    let data = std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../shared/data/osm-helsinki/buildings.geojson");
    if !data.is_file() {
        eprintln!("skipped: {} is absent", data.display());
        return;
    }
    let out = common::cli::temp_dir("flight3d", "helsinki").join("h.json");
    let (code, _, err) = common::cli::run_text(&[
        "import",
        data.to_str().unwrap(),
        "-o",
        out.to_str().unwrap(),
    ]);
    assert_eq!(code, 0, "{err}");
    let map = Map::from_json_str(&std::fs::read_to_string(&out).unwrap()).unwrap();
    let req = PlanRequest {
        seed: 5,
        ..PlanRequest::default()
    };
    let plan = bppt::plan(&map, &req).unwrap();
    let hp = plan.height.as_ref().expect("seed 5 climbs over buildings");
    assert!(!hp.overflown.is_empty());
    let boxes = Boxes::new(&map);
    for model in [FlightModel::Eq8, FlightModel::Eq9, FlightModel::Eq10] {
        let request = FlightRequest {
            model,
            ..FlightRequest::of(req.vehicle)
        };
        let f = fly_over(
            plan.spline.as_ref().unwrap(),
            &boxes,
            &request,
            plan.profile.as_ref(),
            HeightTrack::of(hp),
        )
        .unwrap();
        let v = f.vertical.as_ref().unwrap();
        assert!(f.reached_goal && f.collision_free, "{model:?}");
        assert!(
            f.max_cross_track <= 0.5 && v.max_height_error <= 1.0,
            "{model:?} {v:?}"
        );
        assert!(v.least_height_above_roofs.unwrap() >= req.vehicle.roof_clearance - 0.05);
        assert!(v.height_range[1] > hp.cruise_altitude + 5.0);
    }
}

#[test]
fn a_height_profile_given_without_its_plan_is_exported_as_csv_along_its_own_3d_profile() {
    // The page and Python give back the plan's height without the plan: the CSV flies it along
    // the 3D speed profile of that height (so within the vehicle's climb), and a profile that
    // does not clear the box is refused.
    use bppt::io::export::{Climb, MissionOptions, Planned, TextFormat, path_export};
    let map = common::one_box(40.0);
    let plan = bppt::plan(&map, &PlanRequest::default()).unwrap();
    let spline = plan.spline.as_ref().unwrap();
    let hp = plan.height.as_ref().unwrap();
    let options = MissionOptions::default();
    let csv = |climb: &Climb| {
        let planned = Planned {
            climb: Some(climb),
            ..Planned::default()
        };
        path_export(&map, spline, TextFormat::Csv, &options, planned)
    };
    let climb = Climb::from(hp);
    let text = csv(&climb).unwrap().text;
    let mut lines = text.lines();
    assert_eq!(lines.next(), Some("t,x,y,psi,u,h"));
    let rows: Vec<Vec<f64>> = lines
        .map(|l| l.split(',').map(|f| f.parse().unwrap()).collect())
        .collect();
    let over: Vec<f64> = rows
        .iter()
        .filter(|r| (120.0..=180.0).contains(&r[1]))
        .map(|r| r[5])
        .collect();
    assert!(!over.is_empty() && over.iter().all(|&h| h >= 45.0 - 1e-3));
    // Its climb rate between rows, within the multirotor's 3 m/s (the 3D profile's cap).
    let v = PlanRequest::default().vehicle;
    for w in rows.windows(2) {
        let rate = (w[1][5] - w[0][5]) / (w[1][0] - w[0][0]);
        assert!(rate <= v.max_climb_rate + 1e-6 && -rate <= v.max_descent_rate + 1e-6);
    }
    // Flat at 30 m: through the 40 m box.
    let low = Climb {
        profile: HeightSpline::uniform(spline.length(), 1, vec![30.0; 4]),
        overflown: vec![0],
    };
    let e = csv(&low).unwrap_err().to_string();
    assert!(e.contains("touches a building"), "{e}");
}
