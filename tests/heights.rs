//! Over or around (issue 28): a plan in three dimensions against closed forms, the plan round
//! everything, and a dense independent check of its clearance and vertical limits (a
//! cross-check of the proof, never the proof).

mod common;

use bppt::planner::height::HeightPlan;
use bppt::world::map::Obstacle;
use bppt::{Map, Plan, PlanRequest, Planner, Point, Vehicle};
use common::independent;

fn map_file(name: &str) -> Map {
    let text = std::fs::read_to_string(format!("maps/{name}")).unwrap();
    Map::from_json_str(&text).unwrap()
}

/// A textbook Cox–de Boor evaluation of a scalar spline (apart from the core's de Boor).
fn eval_h(knots: &[f64], c: &[f64], s: f64) -> f64 {
    let end = *knots.last().unwrap();
    let x = s.clamp(0.0, end);
    (0..c.len())
        .map(|i| c[i] * independent::basis(knots, i, 3, x, end))
        .sum()
}

/// Dense points of the plan's curve with their arc length (a polyline of 20,000 chords).
fn dense_with_arc(plan: &Plan) -> Vec<(Point, f64)> {
    let pts = independent::dense(plan.spline.as_ref().unwrap(), 20_000);
    let mut s = 0.0;
    let mut out = vec![(pts[0], 0.0)];
    for w in pts.windows(2) {
        s += w[0].distance(w[1]);
        out.push((w[1], s));
    }
    out
}

fn inside(o: &Obstacle, p: Point, grow: f64) -> bool {
    p.x >= o.x - grow && p.x <= o.x + o.w + grow && p.y >= o.y - grow && p.y <= o.y + o.h + grow
}

/// The dense cross-check of a 3D plan: no point inside a box `rect x [0, height]` (unlimited
/// heights included), the roof clearance kept over every building flown over, the band kept,
/// and the climb, descent, vertical acceleration and speed along the 3D path within the
/// vehicle's limits at the profile's speed (finite differences of the independent `h`).
fn cross_check(map: &Map, plan: &Plan, v: &Vehicle) -> usize {
    let hp: &HeightPlan = plan.height.as_ref().unwrap();
    let (t, c) = (hp.spline.knots(), hp.spline.control_values());
    let profile = plan.profile.as_ref().unwrap();
    let (len, dense) = (profile.length(), dense_with_arc(plan));
    // The dense polyline's length is within a millimetre of the curve's.
    assert!((dense.last().unwrap().1 - len).abs() < 1e-3);
    let alt = map.altitude.unwrap_or(0.0);
    let mut over = 0;
    for &(p, s) in &dense {
        let h = eval_h(t, c, s);
        assert!(
            h >= hp.cruise_altitude - 1e-9 && h <= v.max_altitude + 1e-9,
            "h({s}) = {h}"
        );
        for (i, o) in map.obstacles.iter().enumerate() {
            if o.height.is_some_and(|b| b < alt) || !inside(o, p, map.clearance) {
                continue;
            }
            let roof = o.height.unwrap_or(f64::INFINITY);
            assert!(
                h >= roof + v.roof_clearance - 1e-9,
                "obstacles[{i}] at s = {s}: h = {h}"
            );
            assert!(hp.overflown.contains(&i));
            over += 1;
        }
        let e = 0.01;
        if s > e && s < len - e {
            let d1 = (eval_h(t, c, s + e) - eval_h(t, c, s - e)) / (2.0 * e);
            let d2 = (eval_h(t, c, s + e) - 2.0 * h + eval_h(t, c, s - e)) / (e * e);
            let (speed, accel) = (profile.speed_at(s), profile.accel_at(s));
            let rate = d1 * speed;
            assert!(
                rate <= v.max_climb_rate * (1.0 + 1e-6) + 1e-6,
                "climb {rate} at {s}"
            );
            assert!(
                -rate <= v.max_descent_rate * (1.0 + 1e-6) + 1e-6,
                "descent {rate}"
            );
            let va = d2 * speed * speed + d1 * accel;
            assert!(
                va.abs() <= v.max_vertical_accel * (1.0 + 1e-3) + 1e-4,
                "vert {va} at {s}"
            );
            assert!(speed * (1.0 + d1 * d1).sqrt() <= v.speed * (1.0 + 1e-6));
        }
    }
    over
}

#[test]
fn a_low_box_across_a_straight_line_is_flown_over_quicker_than_the_detour() {
    let map = common::one_box(40.0);
    let req = PlanRequest::default();
    let v = req.vehicle;
    let plan = bppt::plan(&map, &req).unwrap();
    let hp = plan.height.as_ref().expect("flown over");
    assert_eq!(hp.overflown, vec![0]);
    // Straight over the box: 260 m.
    assert!(
        (plan.stats.length - 260.0).abs() < 1e-6,
        "{}",
        plan.stats.length
    );
    // Over the 40 m roof by at least the 5 m clearance, never above the ceiling.
    assert!(hp.roof_margin.unwrap() >= v.roof_clearance - 1e-12);
    assert!(hp.top_altitude >= 45.0 && hp.top_altitude <= v.max_altitude);
    assert_eq!(hp.spline.control_values()[0], 20.0);
    // By hand: no flight of 260 m from rest to rest at up to 5 m/s and 3 m/s² is quicker than
    // L / v + v / a = 53.67 s; no detour round the box is shorter than the two chords to its
    // far corners and its depth, 2 sqrt(100² + 130²) + 60 = 388.0 m, flown no quicker than
    // 388.0 / 5 + 5 / 3 = 79.3 s.
    let t = plan.stats.flight_time_s.unwrap();
    let fastest = 260.0 / 5.0 + 5.0 / 3.0;
    let detour = (2.0 * (100f64.powi(2) + 130f64.powi(2)).sqrt() + 60.0) / 5.0 + 5.0 / 3.0;
    assert!(
        t >= fastest - 1e-9 && t < detour,
        "{t} vs {fastest}, {detour}"
    );
    let around = hp.around_flight_time_s.unwrap();
    assert!(around >= detour - 1e-9, "{around}");
    assert_eq!(plan.profile.as_ref().unwrap().duration(), t);
    // The proven vertical bounds are within the vehicle's limits.
    assert!(hp.max_climb_rate <= v.max_climb_rate && hp.max_descent_rate <= v.max_descent_rate);
    assert!(hp.max_vertical_accel <= v.max_vertical_accel * (1.0 + 1e-12));
    assert!(cross_check(&map, &plan, &v) > 0);
}

#[test]
fn a_box_above_the_ceiling_or_a_flat_band_goes_round() {
    let tall = common::one_box(118.0); // 118 + 5 m is above the 120 m ceiling
    let req = PlanRequest::default();
    let mut planner = Planner::default();
    let plan = planner.plan(&tall, &req).unwrap();
    assert!(plan.height.is_none());
    assert_eq!(plan, planner.plan_around(&tall, &req).unwrap());
    let low = common::one_box(40.0);
    for (lo, hi) in [(20.0, 20.0), (10.0, 30.0)] {
        let mut r = req.clone();
        (r.vehicle.min_altitude, r.vehicle.max_altitude) = (lo, hi);
        let plan = planner.plan(&low, &r).unwrap();
        assert!(plan.height.is_none(), "band {lo}..{hi}");
        assert_eq!(plan, planner.plan_around(&low, &r).unwrap());
    }
    // The paper's mode stays as published: one altitude.
    let r = PlanRequest {
        mode: bppt::Mode::Paper,
        ..req
    };
    assert!(planner.plan(&low, &r).unwrap().height.is_none());
}

#[test]
fn a_map_without_heights_or_a_flat_band_plans_exactly_as_round_everything() {
    let mut planner = Planner::default();
    for name in ["paper-area-1.json", "paper-area-2.json", "atlanta.json"] {
        let map = map_file(name);
        for kind in bppt::VehicleKind::NAMES {
            let mut req = PlanRequest {
                vehicle: kind.parse::<bppt::VehicleKind>().unwrap().vehicle(),
                ..PlanRequest::default()
            };
            req.vehicle.max_altitude = req.vehicle.min_altitude;
            let flat = planner.plan(&map, &req).unwrap();
            assert!(flat.height.is_none());
            assert_eq!(
                flat,
                planner.plan_around(&map, &req).unwrap(),
                "{name} {kind}"
            );
            let mut bare = map.clone();
            bare.obstacles.iter_mut().for_each(|o| o.height = None);
            let req = PlanRequest {
                vehicle: kind.parse::<bppt::VehicleKind>().unwrap().vehicle(),
                ..PlanRequest::default()
            };
            let plan = planner.plan(&bare, &req).unwrap();
            assert!(plan.height.is_none());
            assert_eq!(
                plan,
                planner.plan_around(&bare, &req).unwrap(),
                "{name} {kind}"
            );
        }
    }
}

#[test]
fn on_the_paper_maps_a_3d_plan_is_never_slower_and_passes_the_dense_check() {
    let mut planner = Planner::default();
    let mut lifted = 0;
    for name in ["paper-area-1.json", "paper-area-2.json"] {
        let map = map_file(name);
        for kind in [bppt::VehicleKind::Multirotor, bppt::VehicleKind::FixedWing] {
            for seed in 1..=3 {
                let req = PlanRequest {
                    seed,
                    vehicle: kind.vehicle(),
                    ..PlanRequest::default()
                };
                let plan = planner.plan(&map, &req).unwrap();
                let around = planner.plan_around(&map, &req).unwrap();
                let (t, t0) = (plan.stats.flight_time_s, around.stats.flight_time_s);
                if let Some(t0) = t0 {
                    assert!(t.unwrap() <= t0, "{name} {kind} {seed}: {t:?} > {t0}");
                }
                if plan.height.is_some() {
                    lifted += 1;
                    assert!(plan.stats.flyable);
                    cross_check(&map, &plan, &req.vehicle);
                }
            }
        }
    }
    assert!(lifted > 0, "no paper-map plan climbed");
}

#[test]
fn a_start_over_a_low_roof_is_refused_as_round_everything_refuses_it() {
    let mut map = common::one_box(40.0);
    map.start = Point::new(150.0, 150.0);
    let req = PlanRequest::default();
    let plan = bppt::plan(&map, &req).unwrap();
    assert_eq!(plan.status, bppt::Status::InvalidStart);
    assert!(plan.height.is_none());
}
