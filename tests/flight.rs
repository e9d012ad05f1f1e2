//! Flights of certified plans on the reconstructed paper maps.
//!
//! A certified curve is clear of every obstacle, but may pass arbitrarily close to one (it can
//! graze a building's corner). A flight of it is therefore collision-free when the curve is
//! flyable (`|κ| <= u_max / v` everywhere) and the flown trajectory, a polyline of RK4 steps,
//! stays closer to the curve than the curve's clearance. Paper area 1 has room everywhere, so
//! every flyable curve must fly clear; on area 2 the test also measures the clearance.

mod common;

use bppt::{
    BSpline, Flight, FlightModel, FlightRequest, Map, Mode, PlanRequest, Point, Status, World, fly,
    plan,
};

const SEEDS: u64 = 8;

/// Speeds to try, m/s: at 10 m/s a 30° bank needs curves of radius >= 17.7 m, which the
/// certified curves around the blocks of these maps do not have; slower flight turns tighter.
const SPEEDS: [f64; 4] = [10.0, 4.0, 2.0, 1.0];

/// Curve points for measuring its clearance.
const CLEARANCE_SAMPLES: usize = 20_000;

fn load(path: &str) -> Map {
    Map::from_json_str(&std::fs::read_to_string(path).unwrap()).unwrap()
}

/// The smallest distance from the curve to an (inflated) obstacle or the area's edge.
fn clearance(spline: &BSpline, world: &World) -> f64 {
    let a = world.area();
    let dist = |p: Point| {
        let edge = (p.x - a.x0).min(a.x1 - p.x).min(p.y - a.y0).min(a.y1 - p.y);
        world
            .obstacles()
            .iter()
            .map(|r| r.distance_to_point(p) - world.clearance())
            .fold(edge, f64::min)
    };
    spline
        .polyline(CLEARANCE_SAMPLES)
        .into_iter()
        .map(dist)
        .fold(f64::INFINITY, f64::min)
}

/// The sag of a chord of the trajectory: `κ h² / 8` for a step of `h` metres.
fn chord_sag(f: &Flight) -> f64 {
    let h = f.speed * f.dt;
    f.timing.curvature_limit * h * h / 8.0
}

/// Flies every seed's certified plan at every speed with both models; returns the flights on
/// flyable curves and how many of those had a clearance larger than the tracking error.
fn flights(path: &str) -> Vec<(u64, f64, Flight, f64)> {
    let map = load(path);
    let mut out = Vec::new();
    for seed in 1..=SEEDS {
        let p = plan(
            &map,
            &PlanRequest {
                mode: Mode::Certified,
                samples: 400,
                seed,
                ..PlanRequest::default()
            },
        )
        .unwrap();
        assert_eq!(p.status, Status::Found, "{path} seed {seed}");
        // A plan over buildings is flown round the others (its height over them is proven).
        let world = World::new(&common::independent::around_map(&map, &p));
        let spline = p.spline.unwrap();
        let room = clearance(&spline, &world);
        for speed in SPEEDS {
            for model in [FlightModel::Eq10, FlightModel::Eq9] {
                let f = fly(
                    &spline,
                    &world,
                    &FlightRequest {
                        speed,
                        model,
                        ..FlightRequest::default()
                    },
                )
                .unwrap();
                assert!(
                    f.max_turn_rate <= f.turn_rate_limit + 1e-12,
                    "{path} seed {seed} v {speed}"
                );
                // Fixed steps, but for the last, partial one that ends abreast of the goal.
                let gaps: Vec<f64> = f.trajectory.windows(2).map(|w| w[1].t - w[0].t).collect();
                let (last, steps) = gaps.split_last().unwrap();
                assert!(
                    steps.iter().all(|g| (g - f.dt).abs() < 1e-9)
                        && *last > 0.0
                        && *last <= f.dt + 1e-9,
                    "fixed step"
                );
                out.push((seed, speed, f, room));
            }
        }
    }
    out
}

#[test]
fn certified_plans_on_paper_area_1_fly_collision_free_when_feasible() {
    let all = flights("maps/paper-area-1.json");
    let feasible: Vec<_> = all.iter().filter(|(.., f, _)| f.timing.feasible).collect();
    assert!(
        feasible.len() >= all.len() / 4,
        "only {} of {} flights had a flyable curve",
        feasible.len(),
        all.len()
    );
    for (seed, speed, f, _) in feasible {
        let model = f.model;
        assert!(
            f.collision_free,
            "seed {seed} v {speed} {model:?}: collision at t = {:?}",
            f.collision_at
        );
        assert!(
            f.reached_goal,
            "seed {seed} v {speed} {model:?}: {:?}",
            f.end
        );
        assert!(
            f.max_cross_track < 0.01,
            "seed {seed} v {speed} {model:?}: max e {}",
            f.max_cross_track
        );
    }
}

#[test]
fn certified_plans_on_paper_area_2_fly_collision_free_when_feasible_with_room() {
    let all = flights("maps/paper-area-2.json");
    let mut with_room = 0;
    for (seed, speed, f, room) in all.iter().filter(|(.., f, _)| f.timing.feasible) {
        let model = f.model;
        assert!(
            f.reached_goal,
            "seed {seed} v {speed} {model:?}: {:?}",
            f.end
        );
        if *room > f.max_cross_track + chord_sag(f) {
            with_room += 1;
            assert!(
                f.collision_free,
                "seed {seed} v {speed} {model:?}: collision at t = {:?}, clearance {room}",
                f.collision_at
            );
        }
    }
    assert!(
        with_room >= all.len() / 8,
        "only {with_room} of {} flights were on flyable curves with room",
        all.len()
    );
}

#[test]
fn infeasible_curves_are_reported_with_their_tight_sections() {
    // At 10 m/s no certified curve of area 1 is flyable: each names where it is too tight.
    for (seed, _, f, _) in flights("maps/paper-area-1.json")
        .iter()
        .filter(|(_, v, ..)| *v == 10.0)
    {
        assert!(
            !f.timing.feasible && !f.timing.tight_sections.is_empty(),
            "seed {seed}"
        );
        for sec in &f.timing.tight_sections {
            assert!(
                sec.s_start <= sec.s_end
                    && sec.s_end <= f.timing.length
                    && sec.max_curvature > f.timing.curvature_limit
            );
        }
    }
}
