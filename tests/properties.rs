//! Property tests on random maps: what every `found` curve promises, determinism, and that
//! bad input gives errors, never panics.

mod common;

use bppt::{Map, Mode, Obstacle, PlanRequest, Point, Status, plan};
use common::independent::{at_spacing, dense, dense_hits, free};
use proptest::prelude::*;

fn arb_map() -> impl Strategy<Value = Map> {
    let rect = (0.0..90.0f64, 0.0..70.0f64, 2.0..25.0f64, 2.0..25.0f64);
    (
        prop::collection::vec(rect, 0..8),
        (0.0..100.0f64, 0.0..80.0f64),
        (0.0..100.0f64, 0.0..80.0f64),
        0.0..2.0f64,
    )
        .prop_map(|(rects, s, g, clearance)| {
            let mut m = Map::new(100.0, 80.0, Point::new(s.0, s.1), Point::new(g.0, g.1));
            m.clearance = if clearance < 1.0 { 0.0 } else { clearance };
            m.obstacles = rects
                .into_iter()
                .map(|(x, y, w, h)| Obstacle::new(x, y, w, h))
                .collect();
            m
        })
}

fn arb_request() -> impl Strategy<Value = PlanRequest> {
    (
        0usize..400,
        prop::sample::select(vec![0.5, 1.0, 2.0, 5.0]),
        any::<u64>(),
        1usize..=5,
        any::<bool>(),
        any::<bool>(),
        0usize..30,
    )
        .prop_map(
            |(samples, step, seed, degree, eq4, certified, m)| PlanRequest {
                samples,
                step,
                seed,
                degree,
                criterion: if eq4 {
                    bppt::Criterion::CloserOfTwo
                } else {
                    bppt::Criterion::Nearest
                },
                mode: if certified {
                    Mode::Certified
                } else {
                    Mode::Paper
                },
                subarea_samples: m,
                ..PlanRequest::default()
            },
        )
}

proptest! {
    // A fixed seed: CI explores the same cases every run (change it to explore others).
    #![proptest_config(ProptestConfig {
        cases: 128,
        failure_persistence: None,
        rng_seed: proptest::test_runner::RngSeed::Fixed(20261213),
        ..ProptestConfig::default()
    })]

    /// Every found curve starts at the start, ends at the goal, stays in the area and is free
    /// at every point of spacing Δ (the paper's promise); certified curves are free at 1 cm.
    #[test]
    fn found_curves_keep_the_promise(map in arb_map(), req in arb_request()) {
        let p = plan(&map, &req).unwrap();
        if !free(&map, map.start) {
            prop_assert_eq!(p.status, Status::InvalidStart);
            return Ok(());
        }
        if p.status != Status::Found {
            return Ok(());
        }
        let s = p.spline.unwrap();
        let poly = dense(&s, 3000);
        prop_assert!(poly[0].distance(map.start) < 1e-9);
        prop_assert!(poly.last().unwrap().distance(map.goal) < 1e-9);
        for q in &poly {
            let t = common::independent::TOUCH;
            prop_assert!((-t..=100.0 + t).contains(&q.x) && (-t..=80.0 + t).contains(&q.y), "{:?} leaves the area", q);
        }
        for q in at_spacing(&poly, req.step) {
            prop_assert!(free(&map, q), "check point {:?} in collision", q);
        }
        let cut = dense_hits(&map, &s, p.stats.length, 0.01) > 0;
        if req.mode == Mode::Certified {
            prop_assert!(!cut, "a certified curve enters an obstacle");
            prop_assert!(p.stats.continuous_clear);
        } else {
            if cut {
                prop_assert!(!p.stats.continuous_clear, "the planner missed a corner cut");
            }
        }
    }

    /// Same map, parameters and seed: the same plan, bit for bit.
    #[test]
    fn same_seed_same_plan(map in arb_map(), req in arb_request()) {
        let a = plan(&map, &req).unwrap();
        let b = plan(&map, &req).unwrap();
        prop_assert_eq!(a, b);
    }

    /// Random text and random edits of a good map: an error or a valid map, never a panic.
    #[test]
    fn bad_maps_give_errors(edit in 0usize..9, value in prop::sample::select(vec!["-2", "0", "null", "\"x\"", "[1]", "1e308", "[]", "{}", "[500, 1]"]), junk in ".{0,40}") {
        let good = r#"{"version": 1, "width": 100, "height": 80, "start": [1, 1], "goal": [99, 79], "obstacles": [{"x": 10, "y": 10, "w": 5, "h": 5}]}"#;
        let mut v: serde_json::Value = serde_json::from_str(good).unwrap();
        let keys = ["version", "width", "height", "start", "goal", "obstacles", "clearance", "altitude", "background"];
        v[keys[edit]] = serde_json::from_str(value).unwrap();
        let text = v.to_string();
        if let Ok(m) = Map::from_json_str(&text) {
            prop_assert!(m.validate().is_ok());
            let _ = plan(&m, &PlanRequest::default()).unwrap();
        }
        let _ = Map::from_json_str(&junk);
    }

    /// Out-of-range parameters are refused with an error naming them, never a panic.
    #[test]
    fn bad_parameters_give_errors(step in prop::num::f64::ANY, degree in 0usize..20, samples in 0usize..3_000_000) {
        let map = Map::new(100.0, 80.0, Point::new(1.0, 1.0), Point::new(99.0, 79.0));
        let req = PlanRequest { step, degree, samples: samples.min(2_500_000), mode: Mode::Paper,
        ..PlanRequest::default() };
        match plan(&map, &PlanRequest { samples: if req.samples > 2_000_000 { req.samples } else { req.samples % 500 }, ..req }) {
            Ok(_) => prop_assert!(step.is_finite() && (1..=7).contains(&degree)),
            Err(e) => {
                let text = e.to_string();
                prop_assert!(["step", "degree", "samples"].iter().any(|f| text.starts_with(f)), "{}", text);
            }
        }
    }
}

/// How often the paper's point check lets a curve cut a corner between check points, on the
/// same 300 random maps for both modes: the paper's method does (its known limit), the
/// certified mode never does.
#[test]
fn corner_cuts_paper_against_certified() {
    use rand::{RngExt, SeedableRng};
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(2026);
    let mut counts = [(0usize, 0usize); 2];
    for case in 0..300u64 {
        let mut m = Map::new(100.0, 80.0, Point::new(2.0, 2.0), Point::new(98.0, 78.0));
        for _ in 0..rng.random_range(1..7) {
            m.obstacles.push(Obstacle::new(
                rng.random_range(10.0..80.0),
                rng.random_range(5.0..60.0),
                rng.random_range(3.0..20.0),
                rng.random_range(3.0..20.0),
            ));
        }
        for (i, mode) in [Mode::Paper, Mode::Certified].into_iter().enumerate() {
            let p = plan(
                &m,
                &PlanRequest {
                    samples: 150,
                    step: 5.0,
                    seed: case,
                    mode,
                    ..PlanRequest::default()
                },
            )
            .unwrap();
            if let Some(s) = &p.spline {
                counts[i].0 += 1;
                counts[i].1 += usize::from(dense_hits(&m, s, p.stats.length, 0.01) > 0);
            }
        }
    }
    eprintln!(
        "paper mode: {} found, {} cut a corner at 1 cm; certified: {} found, {} cut",
        counts[0].0, counts[0].1, counts[1].0, counts[1].1
    );
    assert!(
        counts[0].1 > 0,
        "the paper's point check at 5 m should miss some corner cuts"
    );
    assert_eq!(counts[1].1, 0);
    assert!(
        counts[1].0 >= counts[0].0,
        "the certified mode finds at least as many paths"
    );
}
