//! The least distance a curve keeps from the obstacles, proven by Bézier subdivision.
//!
//! A Bézier piece lies in the convex hull of its control points, so every point of it is
//! in their bounding box and within `δ` (the farthest control point from the chord) of its
//! chord: the larger of the box's and the chord's distances (less `δ`) to a footprint is a
//! lower bound of the piece's. Points evaluated on the curve give upper bounds; pieces
//! whose lower bound is within the tolerance of the best upper bound are not cut further.

use crate::curve::bezier::{BezierSpan, de_casteljau, split};
use crate::geometry::point::Point;
use crate::geometry::rect::Rect;
use crate::world::collision::World;

/// How far above the true least distance the proven one may be found, metres (it is never
/// above it: the answer is a lower bound, tight to this).
pub const CLEARANCE_TOLERANCE: f64 = 1e-3;

/// Deepest halving of one span (a piece of 2^-40 of a span is far below the tolerance).
const MAX_DEPTH: u32 = 40;

/// Most obstacle visits of the search before it cuts no piece further (a fraction of a
/// second): past it the answer is still a lower bound, only no longer within the tolerance.
/// Only obstacles stacked on one spot (a million copies of one building) reach it.
const MAX_VISITS: u64 = 20_000_000;

/// The least distance from the curve whose Bézier spans are `spans` to the footprints of
/// the obstacles that block the flight altitude (the footprints themselves, not grown by the
/// map's clearance): a proven lower bound within `tolerance` of it (looser only on maps that
/// take the search past [`MAX_VISITS`]). `None` without spans or without such obstacles.
pub fn least_clearance(spans: &[BezierSpan], world: &World, tolerance: f64) -> Option<f64> {
    if world.obstacles().is_empty() {
        return None;
    }
    let first = *spans.first()?.first()?;
    let mut search = Search {
        world,
        tolerance,
        upper: nearest(world, first),
        lower: f64::INFINITY,
        visits: 0,
    };
    for b in spans {
        search.descend(b, 0);
    }
    // Distances are computed from coordinates as large as the area's side, rounded a few
    // times each: the answer is lowered by many such roundings to stay a lower bound.
    let area = world.area();
    let side = area.width().max(area.height());
    let d = search.lower.min(search.upper);
    Some((d - 64.0 * f64::EPSILON * (side + d)).max(0.0))
}

/// The least distance from `p` to a footprint: searched in squares that double from a grid
/// cell's size until one holds a footprint.
fn nearest(world: &World, p: Point) -> f64 {
    let area = world.area();
    let side = area.width().max(area.height());
    let at = Rect::from_points(p, p);
    let mut r = side / 256.0;
    loop {
        let d = world.least_distance_near(at, r, |o, _| o.distance_to_point(p));
        if d < r || r > 4.0 * side {
            return if d < r {
                d
            } else {
                world.least_distance_near(at, f64::INFINITY, |o, _| o.distance_to_point(p))
            };
        }
        r *= 2.0;
    }
}

struct Search<'a> {
    world: &'a World,
    tolerance: f64,
    /// The least distance measured at a point of the curve so far.
    upper: f64,
    /// The least lower bound of the pieces left so far.
    lower: f64,
    /// Obstacles visited so far.
    visits: u64,
}

impl Search<'_> {
    fn descend(&mut self, piece: &[Point], depth: u32) {
        let Some(bounds) = Rect::bounding(piece) else {
            return;
        };
        let (a, b) = (piece[0], piece[piece.len() - 1]);
        let bulge = piece
            .iter()
            .map(|p| p.distance_to_segment(a, b))
            .fold(0.0, f64::max);
        let mut visits = 0;
        let piece_lower = self
            .world
            .least_distance_near(bounds, self.upper, |o, least| {
                visits += 1;
                // The box's distance is cheap; the chord's only matters when it could be less.
                let boxed = o.distance_to_rect(bounds);
                if boxed >= least {
                    boxed
                } else {
                    boxed.max(o.distance_to_segment(a, b) - bulge)
                }
            });
        self.visits += visits;
        let small = bounds.width().max(bounds.height()) <= 0.5 * self.tolerance;
        let spent = self.visits >= MAX_VISITS;
        if piece_lower >= self.upper - self.tolerance || small || spent || depth >= MAX_DEPTH {
            self.lower = self.lower.min(piece_lower);
            return;
        }
        let mid = de_casteljau(piece, 0.5);
        let at = Rect::from_points(mid, mid);
        self.upper = self
            .world
            .least_distance_near(at, self.upper, |o, _| o.distance_to_point(mid));
        let (left, right) = split(piece, 0.5);
        self.descend(&left, depth + 1);
        self.descend(&right, depth + 1);
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::curve::bspline::BSpline;
    use crate::world::map::{Map, Obstacle};

    fn world(obstacles: &[(f64, f64, f64, f64)]) -> World {
        let mut m = Map::new(100.0, 100.0, Point::new(1.0, 1.0), Point::new(99.0, 99.0));
        for &(x, y, w, h) in obstacles {
            m.obstacles.push(Obstacle::new(x, y, w, h));
        }
        World::new(&m)
    }

    #[test]
    fn a_line_past_a_block_keeps_its_closed_form_distance() {
        // A diagonal past the block's corner (60, 40): distance |60 - 40 - 5| / sqrt 2.
        let w = world(&[(60.0, 20.0, 20.0, 20.0)]);
        let line = BSpline::clamped_uniform(vec![Point::new(10.0, 5.0), Point::new(90.0, 85.0)], 3)
            .unwrap();
        let d = least_clearance(&line.bezier_spans(), &w, CLEARANCE_TOLERANCE).unwrap();
        let exact = 15.0 / 2f64.sqrt();
        assert!(
            d <= exact && d > exact - CLEARANCE_TOLERANCE,
            "{d} vs {exact}"
        );
    }

    #[test]
    fn an_arc_round_a_block_keeps_the_least_of_its_closed_forms() {
        // A quarter circle of radius 30 about (50, 50), a block's corner at its centre and
        // another block 2 m outside its middle: the least distance is 2 m (the arc's middle
        // to the second block's corner), within the cubic's 0.03 % radius error.
        let c = 0.552_284_749_8 * 30.0;
        let (cx, cy) = (50.0, 50.0);
        let arc = BSpline::clamped_uniform(
            vec![
                Point::new(cx + 30.0, cy),
                Point::new(cx + 30.0, cy + c),
                Point::new(cx + c, cy + 30.0),
                Point::new(cx, cy + 30.0),
            ],
            3,
        )
        .unwrap();
        let m = 30.0 / 2f64.sqrt() + 2.0 / 2f64.sqrt();
        let w = world(&[(40.0, 40.0, 10.0, 10.0), (cx + m, cy + m, 5.0, 5.0)]);
        let d = least_clearance(&arc.bezier_spans(), &w, CLEARANCE_TOLERANCE).unwrap();
        assert!((d - 2.0).abs() < 0.02, "{d}");
        // Dense sampling never finds it closer than the proven distance.
        let sampled = arc
            .polyline(20_000)
            .iter()
            .map(|&p| {
                w.obstacles()
                    .iter()
                    .map(|o| o.distance_to_point(p))
                    .fold(f64::INFINITY, f64::min)
            })
            .fold(f64::INFINITY, f64::min);
        assert!(
            d <= sampled && sampled - d < CLEARANCE_TOLERANCE,
            "{d} vs {sampled}"
        );
    }

    #[test]
    fn no_obstacles_no_clearance() {
        let w = world(&[]);
        let line =
            BSpline::clamped_uniform(vec![Point::new(1.0, 1.0), Point::new(9.0, 9.0)], 2).unwrap();
        assert_eq!(least_clearance(&line.bezier_spans(), &w, 1e-3), None);
    }
}
