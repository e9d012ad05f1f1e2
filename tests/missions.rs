//! Missions from the shipped city maps: the waypoint polyline within its stated tolerance of
//! the curve (checked densely), every chord clear, the fence within budget, clockwise and
//! holding each kept footprint, and the exported flight ending at the goal.

mod common;

use bppt::io::export::fence::outline::{contains, signed_area2};
use bppt::io::export::waypoints::{chord_error, waypoints_along};
use bppt::io::export::{MissionOptions, Waypoints, build_mission};
use bppt::{FlightRequest, PlanRequest, Status, World, fly, plan};

#[test]
fn city_missions_keep_their_tolerance_their_clearance_and_their_fence_budget() {
    for name in ["atlanta.json", "helsinki.json"] {
        let map = common::shipped_map(name);
        let p = plan(&map, &PlanRequest::default()).unwrap();
        assert_eq!(p.status, Status::Found, "{name}");
        let spline = p.spline.unwrap();
        let world = World::new(&map);
        for tol in [0.1, 0.5, 2.0] {
            let o = MissionOptions {
                waypoints: Waypoints::Tolerance(tol),
                ..MissionOptions::default()
            };
            let wps = waypoints_along(&spline, o.waypoints, Some(&world));
            let dense = chord_error(&spline, &wps, 400);
            assert!(dense <= tol, "{name} tolerance {tol}: chord error {dense}");
            for w in wps.windows(2) {
                assert!(
                    world.segment_free(w[0].point, w[1].point),
                    "{name}: a chord is not clear"
                );
            }
            let m = build_mission(&map, &spline, None, &o, "test").unwrap();
            assert!(
                (m.chord_error - dense).abs() <= 0.05 * tol + 1e-9,
                "{name}: reported {}",
                m.chord_error
            );
            assert!(
                m.fence.vertices() <= 64,
                "{name}: {} fence vertices",
                m.fence.vertices()
            );
            for poly in &m.fence.polygons {
                assert!(
                    signed_area2(&poly.vertices) < 0.0,
                    "{name}: fence not clockwise"
                );
            }
            let kept: usize = m.fence.polygons.iter().map(|p| p.obstacles).sum();
            assert_eq!(
                kept + m.fence.dropped_for_budget + m.fence.dropped_on_line,
                m.fence.near
            );
            let held = map
                .obstacles
                .iter()
                .filter(|o| {
                    m.fence
                        .polygons
                        .iter()
                        .any(|p| o.rect().corners().iter().all(|&c| contains(&p.vertices, c)))
                })
                .count();
            assert!(
                held >= kept,
                "{name}: {held} footprints held, {kept} claimed"
            );
        }
        let f = fly(&spline, &world, &FlightRequest::default()).unwrap();
        assert!(
            f.reached_goal && f.final_distance_to_goal < 0.05,
            "{name}: ends {} m from the goal",
            f.final_distance_to_goal
        );
    }
}
