//! A `Planner` keeps the obstacle index of the last map: its plans must be exactly those of a
//! fresh `plan`, whatever was planned before (another mode, vehicle, start, clearance or map).

mod common;

use bppt::{Mode, Obstacle, PlanRequest, Planner, Point, Status, plan};
use common::random_map;
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;

/// The requests planned one after the other on each map, in this order: the reach the
/// certified mode asks shrinks and grows between them (a faster vehicle needs wider turns).
fn requests() -> Vec<PlanRequest> {
    let d = PlanRequest::default();
    vec![
        PlanRequest {
            speed: 12.0,
            seed: 3,
            ..d.clone()
        },
        d.clone(),
        PlanRequest {
            mode: Mode::Paper,
            trace: true,
            ..d.clone()
        },
        PlanRequest {
            mode: Mode::Prm,
            ..d.clone()
        },
        PlanRequest {
            trace: true,
            margin: 0.5,
            ..d.clone()
        },
        d.clone(),
        PlanRequest { seed: 9, ..d },
    ]
}

#[test]
fn a_kept_index_plans_exactly_as_a_fresh_one() {
    let mut rng = ChaCha8Rng::seed_from_u64(41);
    let mut planner = Planner::default();
    for case in 0..10 {
        let mut map = random_map(&mut rng, 60.0..160.0, 5..30);
        for (i, req) in requests().iter().enumerate() {
            if i == 3 {
                map.clearance = 0.5; // the index must follow the clearance
            }
            if i == 5 {
                map.start = Point::new(4.0, 3.5); // only the start moved: the index is kept
            }
            let kept = planner.plan(&map, req).unwrap();
            let fresh = plan(&map, req).unwrap();
            assert_eq!(kept, fresh, "map {case}, request {i}");
        }
    }
}

#[test]
fn an_obstacle_added_on_the_path_is_not_missed() {
    let mut map = bppt::Map::new(100.0, 60.0, Point::new(5.0, 30.0), Point::new(95.0, 30.0));
    map.obstacles.push(Obstacle::new(20.0, 0.0, 4.0, 20.0));
    let req = PlanRequest::default();
    let mut planner = Planner::default();
    let before = planner.plan(&map, &req).unwrap();
    assert_eq!(before.status, Status::Found);
    assert!((before.stats.length - 90.0).abs() < 1e-9, "straight across");
    // A wall across the straight line, with a way round at the top.
    map.obstacles.push(Obstacle::new(48.0, 0.0, 4.0, 45.0));
    let after = planner.plan(&map, &req).unwrap();
    assert_eq!(after, plan(&map, &req).unwrap());
    assert_eq!(after.status, Status::Found);
    assert!(after.stats.continuous_clear && after.stats.flyable);
    assert!(
        after.stats.length > 95.0,
        "goes round the wall: {}",
        after.stats.length
    );
}
