//! The planner end to end on small maps with known answers.

use super::*;
use crate::curve::bspline::CurvePoint;
use crate::planner::paper::removals;
use crate::planner::sampling::SampleOrigin;
use crate::world::map::Obstacle;

fn map_with_block() -> Map {
    let mut m = Map::new(100.0, 60.0, Point::new(5.0, 30.0), Point::new(95.0, 30.0));
    m.obstacles.push(Obstacle::new(40.0, 10.0, 20.0, 40.0));
    m
}

#[test]
fn empty_map_gives_the_straight_segment() {
    let m = Map::new(100.0, 50.0, Point::new(10.0, 10.0), Point::new(90.0, 40.0));
    let p = plan(
        &m,
        &PlanRequest {
            samples: 0,
            ..PlanRequest::default()
        },
    )
    .unwrap();
    assert_eq!(p.status, Status::Found);
    let expected = Point::new(10.0, 10.0).distance(Point::new(90.0, 40.0));
    assert!(
        (p.stats.length - expected).abs() < 1e-9,
        "{}",
        p.stats.length
    );
    assert_eq!(p.stats.max_curvature, 0.0);
    assert_eq!(p.stats.positions_used, 2);
}

#[test]
fn start_or_goal_in_an_obstacle_is_reported_with_the_obstacle() {
    let mut m = map_with_block();
    m.start = Point::new(45.0, 20.0);
    let p = plan(&m, &PlanRequest::default()).unwrap();
    assert_eq!(p.status, Status::InvalidStart);
    assert!(p.reason.unwrap().contains("obstacles[0]"));
    let mut m = map_with_block();
    m.goal = Point::new(50.0, 50.0);
    assert_eq!(
        plan(&m, &PlanRequest::default()).unwrap().status,
        Status::InvalidGoal
    );
}

#[test]
fn paper_mode_goes_around_a_block_and_is_clear_at_every_check_point() {
    let m = map_with_block();
    let world = World::new(&m);
    let mut found = 0;
    for seed in 0..20 {
        let p = plan(
            &m,
            &PlanRequest {
                samples: 400,
                step: 1.0,
                seed,
                ..PlanRequest::default()
            },
        )
        .unwrap();
        if p.status == Status::Found {
            found += 1;
            let s = p.spline.unwrap();
            for cp in s.points_at_spacing(1.0) {
                assert!(world.point_free(cp.point));
            }
            assert!(p.stats.length > 90.0);
        }
    }
    // The greedy chain often cannot pass a wide block (the paper's own limit); it must
    // still succeed sometimes, and every success must be clear at the check points.
    assert!(found >= 1, "found {found} of 20");
}

#[test]
fn certified_mode_is_clear_everywhere() {
    let m = map_with_block();
    for seed in 0..10 {
        let p = plan(
            &m,
            &PlanRequest {
                samples: 300,
                seed,
                mode: Mode::Certified,
                ..PlanRequest::default()
            },
        )
        .unwrap();
        assert_eq!(p.status, Status::Found, "seed {seed}");
        assert!(
            p.stats.continuous_clear,
            "seed {seed}: cut at {:?}",
            p.stats.corner_cut_at
        );
    }
}

#[test]
fn same_seed_same_plan_and_trace_does_not_change_the_result() {
    let m = map_with_block();
    let req = PlanRequest {
        samples: 500,
        step: 0.5,
        seed: 42,
        ..PlanRequest::default()
    };
    let a = plan(&m, &req).unwrap();
    let b = plan(
        &m,
        &PlanRequest {
            trace: true,
            ..req.clone()
        },
    )
    .unwrap();
    assert_eq!(a.spline, b.spline);
    assert_eq!(a.stats, b.stats);
    let t = b.trace.unwrap();
    assert_eq!(t.samples.len(), 500);
    assert_eq!(t.free.iter().filter(|f| **f).count(), b.stats.free_samples);
    assert_eq!(t.fits.len(), b.stats.iterations);
    assert_eq!(t.chain.len(), b.stats.selected + 2);
}

#[test]
fn certified_stats_do_not_depend_on_the_trace() {
    let m = map_with_block();
    let req = PlanRequest {
        samples: 300,
        seed: 5,
        mode: Mode::Certified,
        ..PlanRequest::default()
    };
    let a = plan(&m, &req).unwrap();
    let b = plan(&m, &PlanRequest { trace: true, ..req }).unwrap();
    assert_eq!(a.stats, b.stats);
    assert_eq!(a.spline, b.spline);
    assert!(a.stats.roadmap_edges >= b.trace.unwrap().roadmap_edges.len());
}

#[test]
fn removals_pick_the_span_point_with_most_weight_and_never_the_ends() {
    let polygon: Vec<Point> = (0..6)
        .map(|i| Point::new(i as f64, if i == 3 { 5.0 } else { 0.0 }))
        .collect();
    let s = BSpline::clamped_uniform(polygon.clone(), 3).unwrap();
    // The curve's peak is pulled by control point 3.
    let t = 0.5;
    let hit = CurvePoint {
        t,
        point: s.eval(t),
    };
    assert_eq!(removals(&s, &polygon, &[hit]), vec![3]);
    let two = vec![Point::new(0.0, 0.0), Point::new(1.0, 0.0)];
    let s2 = BSpline::clamped_uniform(two.clone(), 3).unwrap();
    assert!(removals(&s2, &two, &[hit]).is_empty());
}

#[test]
fn bad_parameters_name_themselves() {
    let m = map_with_block();
    let e = plan(
        &m,
        &PlanRequest {
            step: 0.0,
            ..PlanRequest::default()
        },
    )
    .unwrap_err();
    assert_eq!(e.to_string(), "step must be a number >= 0.001 m, got 0");
    let e = plan(
        &m,
        &PlanRequest {
            degree: 9,
            ..PlanRequest::default()
        },
    )
    .unwrap_err();
    assert_eq!(e.to_string(), "degree must be in 1..=7, got 9");
    let e = plan(
        &m,
        &PlanRequest {
            step: 80.0,
            ..PlanRequest::default()
        },
    )
    .unwrap_err();
    assert_eq!(
        e.to_string(),
        "step must not exceed the area's shorter side (60 m), got 80"
    );
    let e = plan(
        &m,
        &PlanRequest {
            samples: 3_000_000,
            ..PlanRequest::default()
        },
    )
    .unwrap_err();
    assert!(e.to_string().starts_with("samples must be at most"));
    let e = plan(
        &m,
        &PlanRequest {
            samples: 10,
            subarea_samples: usize::MAX,
            ..PlanRequest::default()
        },
    )
    .unwrap_err();
    assert!(e.to_string().starts_with("subarea_samples gives"), "{e}");
}

#[test]
fn subarea_positions_lie_around_obstacles() {
    let m = map_with_block();
    let p = plan(
        &m,
        &PlanRequest {
            samples: 10,
            subarea_samples: 50,
            trace: true,
            ..PlanRequest::default()
        },
    )
    .unwrap();
    assert_eq!(p.stats.samples, 60);
    let t = p.trace.unwrap();
    assert_eq!(t.subareas.len(), 1);
    let sub = t.subareas[0];
    for (i, s) in t.samples.iter().enumerate().skip(10) {
        assert!(sub.contains(*s));
        assert_eq!(t.sample_origin[i], SampleOrigin::SubArea(0));
    }
    assert!(
        t.sample_origin[..10]
            .iter()
            .all(|&o| o == SampleOrigin::Area)
    );
}

#[test]
fn no_mode_depends_on_whether_a_trace_is_recorded() {
    let m = map_with_block();
    for mode in [
        Mode::Paper,
        Mode::Certified,
        Mode::Prm,
        Mode::Rrt,
        Mode::RrtConnect,
    ] {
        let req = PlanRequest {
            samples: 300,
            seed: 3,
            subarea_samples: 20,
            mode,
            ..PlanRequest::default()
        };
        let a = plan(&m, &req).unwrap();
        let b = plan(&m, &PlanRequest { trace: true, ..req }).unwrap();
        assert!(a.trace.is_none(), "{mode:?}");
        assert_eq!(
            (a.status, &a.spline, &a.stats, &a.reason),
            (b.status, &b.spline, &b.stats, &b.reason),
            "{mode:?}"
        );
        let t = b.trace.unwrap();
        assert_eq!(t.samples.len(), t.free.len(), "{mode:?}");
        assert_eq!(t.curve.is_empty(), b.spline.is_none(), "{mode:?}");
    }
}
