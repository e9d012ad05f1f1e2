//! The paper's two areas, planned with 100 seeds each, checked the way OMPL's 2D map tests
//! are: a success rate, and every returned path verified against the map independently.

mod common;

use bppt::{Map, Mode, PlanRequest, Status, plan};
use common::independent::{at_spacing, dense, dense_hits, free};
use common::{FixedRun, PAPER_AREA_1};

const PAPER_AREA_2: &str = include_str!("../maps/paper-area-2.json");
const SEEDS: u64 = 100;

struct Outcome {
    found: usize,
    corner_cuts: usize,
    longest_ratio: f64,
}

/// Plans with seeds `0..SEEDS` and verifies every found curve: it starts at the start, ends
/// at the goal, stays in the area, is free at every point of spacing `Δ`, and is no shorter
/// than the straight line.
fn run(map: &Map, request: PlanRequest) -> Outcome {
    let straight = map.start.distance(map.goal);
    let mut out = Outcome {
        found: 0,
        corner_cuts: 0,
        longest_ratio: 0.0,
    };
    for seed in 0..SEEDS {
        let p = plan(
            map,
            &PlanRequest {
                seed,
                ..request.clone()
            },
        )
        .unwrap();
        if p.status != Status::Found {
            assert_eq!(p.status, Status::NoPath);
            assert!(p.reason.is_some());
            continue;
        }
        out.found += 1;
        let s = p.spline.unwrap();
        let poly = dense(&s, 4000);
        assert!(poly[0].distance(map.start) < 1e-9, "seed {seed}");
        assert!(
            poly.last().unwrap().distance(map.goal) < 1e-9,
            "seed {seed}"
        );
        for q in at_spacing(&poly, request.step) {
            assert!(free(map, q), "seed {seed}: check point {q:?} in collision");
        }
        let poly_len: f64 = poly.windows(2).map(|w| w[0].distance(w[1])).sum();
        assert!(
            (poly_len - p.stats.length).abs() < 1e-3 * poly_len,
            "seed {seed}: length {} vs {poly_len}",
            p.stats.length
        );
        assert!(p.stats.length >= straight - 1e-9);
        out.longest_ratio = out.longest_ratio.max(p.stats.length / straight);
        if dense_hits(map, &s, p.stats.length, 0.01) > 0 {
            out.corner_cuts += 1;
            assert!(
                !p.stats.continuous_clear,
                "seed {seed}: the planner missed its own corner cut"
            );
        }
    }
    out
}

fn area(text: &str) -> Map {
    Map::from_json_str(text).unwrap()
}

#[test]
fn fixed_seed_run_gives_the_numbers_the_wasm_test_also_asserts() {
    let req = PlanRequest {
        samples: FixedRun::SAMPLES,
        step: FixedRun::STEP,
        seed: FixedRun::SEED,
        mode: Mode::Paper,
        ..PlanRequest::default()
    };
    let p = plan(&area(PAPER_AREA_1), &req).unwrap();
    assert_eq!(p.status, Status::Found);
    assert_eq!(p.stats.free_samples, FixedRun::FREE_SAMPLES);
    assert_eq!(p.stats.selected, FixedRun::SELECTED);
    assert_eq!(p.stats.positions_used, FixedRun::POSITIONS_USED);
    assert_eq!(p.stats.iterations, FixedRun::ITERATIONS);
    assert_eq!(p.stats.length, FixedRun::LENGTH);
}

#[test]
fn paper_mode_on_area_1_as_in_fig_4() {
    let o = run(
        &area(PAPER_AREA_1),
        PlanRequest {
            samples: 200,
            step: 5.0,
            mode: Mode::Paper,
            ..PlanRequest::default()
        },
    );
    eprintln!(
        "paper area 1, L=200, step 5: {} found, {} cut a corner between check points",
        o.found, o.corner_cuts
    );
    assert!(o.found >= 35, "found {} of {SEEDS}", o.found);
    assert!(o.longest_ratio < 2.0);
}

#[test]
fn paper_mode_on_area_2_fails_often_as_the_paper_reports() {
    let o = run(
        &area(PAPER_AREA_2),
        PlanRequest {
            samples: 1000,
            step: 10.0,
            mode: Mode::Paper,
            ..PlanRequest::default()
        },
    );
    eprintln!(
        "paper area 2, L=1000, step 10: {} found, {} corner cuts",
        o.found, o.corner_cuts
    );
    assert!(o.found >= 70, "found {} of {SEEDS}", o.found);
    let fine = run(
        &area(PAPER_AREA_2),
        PlanRequest {
            samples: 200,
            step: 5.0,
            mode: Mode::Paper,
            ..PlanRequest::default()
        },
    );
    eprintln!("paper area 2, L=200, step 5: {} found", fine.found);
    assert!(
        fine.found <= 30,
        "the paper's method should struggle here, found {}",
        fine.found
    );
}

#[test]
fn certified_mode_finds_every_time_and_never_cuts_a_corner() {
    for (name, text, samples) in [
        ("area 1", PAPER_AREA_1, 200),
        ("area 2", PAPER_AREA_2, 1000),
    ] {
        let o = run(
            &area(text),
            PlanRequest {
                samples,
                step: 5.0,
                mode: Mode::Certified,
                ..PlanRequest::default()
            },
        );
        eprintln!(
            "certified {name}, L={samples}: {} found, {} corner cuts, worst length ratio {:.2}",
            o.found, o.corner_cuts, o.longest_ratio
        );
        assert_eq!(o.found as u64, SEEDS, "{name}");
        assert_eq!(o.corner_cuts, 0, "{name}");
        assert!(o.longest_ratio < 1.8, "{name}: {}", o.longest_ratio);
    }
}

#[test]
fn sub_areas_help_the_paper_method_in_the_dense_area() {
    let map = area(PAPER_AREA_2);
    let plain = run(
        &map,
        PlanRequest {
            samples: 200,
            step: 0.5,
            mode: Mode::Paper,
            ..PlanRequest::default()
        },
    );
    let sub = run(
        &map,
        PlanRequest {
            samples: 200,
            step: 0.5,
            subarea_samples: 200,
            mode: Mode::Paper,
            ..PlanRequest::default()
        },
    );
    eprintln!(
        "paper area 2, step 0.5: {} found plain, {} with M=200 sub-area positions (Fig. 13)",
        plain.found, sub.found
    );
    assert!(sub.found > plain.found);
}
