//! The paper's two areas, planned with 100 seeds each, checked the way OMPL's 2D map tests
//! are: a success rate, and every returned path verified against the map independently.

mod common;

use bppt::{Map, Mode, PlanRequest, Readings, Status, plan};
use common::independent::{at_spacing, dense, dense_hits, free_within};
use common::{FixedRun, PAPER_AREA_1};

const PAPER_AREA_2: &str = include_str!("../maps/paper-area-2.json");
const SEEDS: u64 = 100;

/// How far (metres) an independently placed check point may lie inside a building.
const CHECK_POINT_SLACK: f64 = 0.05;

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
        let around = common::independent::around_map(map, &p);
        let s = p.spline.unwrap();
        // The chains as printed have hundreds of control points: enough points per span.
        let poly = dense(&s, (64 * s.control_points().len()).max(4000));
        assert!(poly[0].distance(map.start) < 1e-9, "seed {seed}");
        assert!(
            poly.last().unwrap().distance(map.goal) < 1e-9,
            "seed {seed}"
        );
        // The method as printed checks only these points, and its chains run along walls:
        // this file's arc length places them up to a few centimetres from the planner's.
        for q in at_spacing(&poly, request.step) {
            assert!(
                free_within(&around, q, CHECK_POINT_SLACK),
                "seed {seed}: check point {q:?} in collision"
            );
        }
        let poly_len: f64 = poly.windows(2).map(|w| w[0].distance(w[1])).sum();
        assert!(
            (poly_len - p.stats.length).abs() < 1e-3 * poly_len,
            "seed {seed}: length {} vs {poly_len}",
            p.stats.length
        );
        assert!(p.stats.length >= straight - 1e-9);
        out.longest_ratio = out.longest_ratio.max(p.stats.length / straight);
        if dense_hits(&around, &s, p.stats.length, 0.01) > 0 {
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
    // The walk as printed may step backwards, so its curve has no length bound; with the
    // progress reading every step nears the goal.
    let forward = run(
        &area(PAPER_AREA_1),
        PlanRequest {
            samples: 200,
            step: 5.0,
            mode: Mode::Paper,
            readings: Readings {
                progress: true,
                ..Readings::default()
            },
            ..PlanRequest::default()
        },
    );
    eprintln!(
        "with the progress reading: {} found, longest {:.2} times the straight line",
        forward.found, forward.longest_ratio
    );
    assert!(forward.found >= 35, "found {} of {SEEDS}", forward.found);
    assert!(forward.longest_ratio < 2.0);
}

/// Figs. 11 and 12: on area 2 the paper's runs "gave a goal" at Δ = 10 m. (Its failures at
/// finer steps do not reproduce on the rebuilt area: docs/paper-reproduction.md measures them.)
#[test]
fn paper_mode_on_area_2_finds_at_the_10_m_step_as_in_figs_11_and_12() {
    for (fig, samples, least) in [("Fig. 11", 200, 60), ("Fig. 12", 1000, 70)] {
        let o = run(
            &area(PAPER_AREA_2),
            PlanRequest {
                samples,
                step: 10.0,
                mode: Mode::Paper,
                ..PlanRequest::default()
            },
        );
        eprintln!(
            "{fig}: paper area 2, L={samples}, step 10: {} found, {} corner cuts",
            o.found, o.corner_cuts
        );
        assert!(o.found >= least, "{fig}: found {} of {SEEDS}", o.found);
    }
}

/// The rebuilt areas are as free as the paper's counts say: its "needed" positions are 77 %
/// to 84 % of those generated in every figure (scripts/paper-areas.sh). The free share is
/// counted here on a 0.25 m raster of cell centres, and on the 10 m grid the paper's area 2
/// runs used (its corridors hold grid points).
#[test]
fn the_paper_areas_are_about_80_percent_free_as_the_papers_counts_imply() {
    for (name, text) in [("area 1", PAPER_AREA_1), ("area 2", PAPER_AREA_2)] {
        let map = area(text);
        let share = |cell: f64, centred: bool| {
            let off = if centred { cell / 2.0 } else { 0.0 };
            let (nx, ny) = (
                ((map.width - off) / cell) as usize + 1,
                ((map.height - off) / cell) as usize + 1,
            );
            let free = (0..nx)
                .flat_map(|i| (0..ny).map(move |j| (i, j)))
                .filter(|&(i, j)| {
                    free_within(
                        &map,
                        bppt::Point::new(off + i as f64 * cell, off + j as f64 * cell),
                        0.0,
                    )
                })
                .count();
            free as f64 / (nx * ny) as f64
        };
        let (fine, grid10) = (share(0.25, true), share(10.0, false));
        eprintln!("{name}: {fine:.3} free (0.25 m raster), {grid10:.3} of the 10 m grid");
        assert!((0.77..=0.84).contains(&fine), "{name}: {fine}");
        assert!((0.77..=0.84).contains(&grid10), "{name}: {grid10}");
    }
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
