//! Unit tests of the flyable fit, against closed forms (fillet distance, curvature bound).

use super::*;
use crate::world::map::{Map, Obstacle};

fn open_world() -> World {
    World::new(&Map::new(
        200.0,
        200.0,
        Point::new(0.0, 0.0),
        Point::new(200.0, 200.0),
    ))
}

#[test]
fn a_right_angle_is_flown_on_an_arc_within_the_bound() {
    let w = open_world();
    let poly = [
        Point::new(10.0, 10.0),
        Point::new(100.0, 10.0),
        Point::new(100.0, 100.0),
    ];
    for degree in 2..=5 {
        let fit = fit_flyable(&poly, degree, 0.2, &w, &w).unwrap();
        assert!(curvature_violation(&fit.spline, 0.2).is_none());
        let k = crate::planner::max_curvature(&fit.spline);
        // The arc radius is 5.25 m: the curve reaches close to, never above, 0.2.
        assert!(k > 0.17 && k <= 0.2, "degree {degree}: {k}");
        // It starts and ends where the polygon does.
        assert!(fit.spline.eval(0.0).distance(poly[0]) < 1e-12);
        assert!(fit.spline.eval(1.0).distance(poly[2]) < 1e-12);
        // It passes the corner at the fillet's distance, R (sqrt 2 - 1), within 2 %.
        let closest = fit
            .spline
            .polyline(4000)
            .iter()
            .map(|p| p.distance(poly[1]))
            .fold(f64::INFINITY, f64::min);
        let expect = RADIUS_SAFETY / 0.2 * (2f64.sqrt() - 1.0);
        assert!(
            (closest - expect).abs() < 0.02 * expect,
            "{closest} vs {expect}"
        );
    }
}

#[test]
fn close_turns_the_same_way_are_merged() {
    let w = open_world();
    // Two 45-degree left turns 2 m apart: their fillets at R = 10 m need 8.3 m.
    let poly = [
        Point::new(10.0, 10.0),
        Point::new(100.0, 10.0),
        Point::new(100.0 + 2f64.sqrt(), 10.0 + 2f64.sqrt()),
        Point::new(100.0 + 2f64.sqrt(), 150.0),
    ];
    let fit = fit_flyable(&poly, 3, 0.1, &w, &w).unwrap();
    assert_eq!(fit.polygon.len(), 3, "{:?}", fit.polygon);
    assert!(curvature_violation(&fit.spline, 0.1).is_none());
}

#[test]
fn an_arc_that_cuts_a_building_pushes_its_corner_out() {
    // The corner of the polygon sits 0.5 m from a block's corner, inside the turn.
    let mut m = Map::new(
        200.0,
        200.0,
        Point::new(10.0, 10.0),
        Point::new(100.0, 150.0),
    );
    m.obstacles.push(Obstacle::new(0.0, 10.5, 99.5, 100.0));
    let w = World::new(&m);
    let poly = [
        Point::new(10.0, 10.0),
        Point::new(100.0, 10.0),
        Point::new(100.0, 150.0),
    ];
    assert!(poly.windows(2).all(|e| w.segment_free(e[0], e[1])));
    let fit = fit_flyable(&poly, 3, 0.2, &w, &w).unwrap();
    assert!(fit.repairs > 0);
    assert_eq!(
        first_continuous_hit(&fit.spline, &w, CONTINUOUS_TOLERANCE),
        None
    );
    assert!(curvature_violation(&fit.spline, 0.2).is_none());
}

#[test]
fn a_turn_right_after_the_start_is_too_tight_and_says_where() {
    let w = open_world();
    // 2 m from the start, a right angle that needs 10.5 m of straight at R = 10.5 m.
    let poly = [
        Point::new(10.0, 10.0),
        Point::new(12.0, 10.0),
        Point::new(12.0, 100.0),
    ];
    let mut m = Map::new(
        200.0,
        200.0,
        Point::new(10.0, 10.0),
        Point::new(12.0, 100.0),
    );
    // A wall keeps the corner from being dropped.
    m.obstacles.push(Obstacle::new(11.0, 11.0, 0.5, 50.0));
    let walled = World::new(&m);
    assert!(walled.segment_free(poly[0], poly[1]) && walled.segment_free(poly[1], poly[2]));
    let e = fit_flyable(&poly, 3, 0.1, &walled, &walled).unwrap_err();
    assert_eq!(e.what, Tightness::TurnsTooClose);
    assert!(e.at.distance(Point::new(11.0, 10.0)) < 1e-9);
    assert!(
        fit_flyable(&poly, 3, 0.1, &w, &w).is_ok(),
        "without the wall the corner is dropped"
    );
}
