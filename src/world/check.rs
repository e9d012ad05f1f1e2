//! Step 7 (paper §2): collision checks of a curve. The paper's check looks at points spaced
//! `Δ` along the curve; between them a curve can cut an obstacle's corner. The continuous
//! check closes that gap: it subdivides each Bézier piece until every piece's control hull is
//! provably clear (convex-hull property) or shorter than a tolerance.

use crate::curve::bezier::{BezierSpan, split};
use crate::curve::bspline::{BSpline, CurvePoint};
use crate::curve::pieces::Piece;
use crate::geometry::point::Point;
use crate::geometry::rect::Rect;
use crate::world::collision::World;

/// The continuous check resolves curve pieces down to this size (metres).
pub const CONTINUOUS_TOLERANCE: f64 = 1e-3;

/// Deepest Bézier subdivision of one span.
const MAX_SUBDIVISION_DEPTH: u32 = 40;

/// The result of the point check at spacing `Δ`.
#[derive(Clone, Debug, Default)]
pub struct PointCheck {
    /// How many points were checked.
    pub checked: usize,
    /// The ones in collision, in curve order.
    pub hits: Vec<CurvePoint>,
}

/// Step 7: checks the curve at arc-length spacing `step`.
pub fn check_at_spacing(curve: &BSpline, world: &World, step: f64) -> PointCheck {
    let points = curve.points_at_spacing(step);
    let hits = points
        .iter()
        .copied()
        .filter(|cp| !world.point_free(cp.point))
        .collect();
    PointCheck {
        checked: points.len(),
        hits,
    }
}

/// Step 7 on one polynomial piece: points no more than `step` apart along it, both ends
/// included, placed evenly in the parameter using a bound on the speed (the largest
/// coefficient sum of `|dp/du|`), so no arc-length table is needed. Returns the colliding ones.
///
/// This is at least as dense as the paper's check and lets the paper loop re-check only the
/// spans a removal changed.
pub fn piece_hits(piece: &Piece, world: &World, step: f64) -> Vec<CurvePoint> {
    let max_speed = piece.speed_bound();
    let n = ((max_speed / step).ceil() as usize).clamp(1, MAX_SPAN_CHECK_POINTS);
    (0..=n)
        .filter_map(|i| {
            let u = i as f64 / n as f64;
            let point = piece.point(u);
            (!world.point_free(point)).then_some(CurvePoint {
                t: piece.t(u),
                point,
            })
        })
        .collect()
}

/// Most points checked on one span by [`piece_hits`].
const MAX_SPAN_CHECK_POINTS: usize = 1 << 16;

/// The first place the curve comes within the clearance of an obstacle or leaves the area,
/// found by Bézier subdivision (`None`: the whole curve is clear, to `tolerance`).
pub fn first_continuous_hit(curve: &BSpline, world: &World, tolerance: f64) -> Option<Point> {
    curve
        .spans()
        .find_map(|j| bezier_hit(&curve.bezier_span(j), world, tolerance, 0))
}

/// [`first_continuous_hit`] on a curve's Bézier spans ([`BSpline::bezier_spans`]), for a
/// caller that has them already.
pub fn first_continuous_hit_in(
    spans: &[BezierSpan],
    world: &World,
    tolerance: f64,
) -> Option<Point> {
    spans
        .iter()
        .find_map(|b| bezier_hit(b, world, tolerance, 0))
}

fn bezier_hit(ctrl: &[Point], world: &World, tolerance: f64, depth: u32) -> Option<Point> {
    let bounds = Rect::bounding(ctrl).expect("a Bézier piece has control points");
    let inside_area = world.area().intersection(bounds) == Some(bounds);
    if inside_area && world.box_clear(bounds) {
        return None;
    }
    let first = ctrl[0];
    let last = *ctrl.last().expect("not empty");
    if !world.point_free(first) {
        return Some(first);
    }
    if !world.point_free(last) {
        return Some(last);
    }
    let size = bounds.width().max(bounds.height());
    if size <= tolerance || depth >= MAX_SUBDIVISION_DEPTH {
        // A piece this small is as good as its chord.
        return (!world.segment_free(first, last)).then(|| first.lerp(last, 0.5));
    }
    let (left, right) = split(ctrl, 0.5);
    bezier_hit(&left, world, tolerance, depth + 1)
        .or_else(|| bezier_hit(&right, world, tolerance, depth + 1))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::world::map::{Map, Obstacle};

    fn world_with_block() -> World {
        let mut m = Map::new(100.0, 100.0, Point::new(0.0, 0.0), Point::new(100.0, 100.0));
        m.obstacles.push(Obstacle::new(40.0, 40.0, 20.0, 20.0));
        World::new(&m)
    }

    #[test]
    fn a_corner_cut_between_check_points_is_found_only_by_the_continuous_check() {
        let w = world_with_block();
        // A straight line that clips the block's south-east corner over 0.4 m of its length.
        let a = Point::new(59.7 - 30.0, 40.0 - 30.0);
        let b = Point::new(59.7 + 30.0, 40.0 + 30.0);
        let line = BSpline::clamped_uniform(vec![a, b], 3).unwrap();
        let dense = check_at_spacing(&line, &w, 0.01);
        assert!(!dense.hits.is_empty(), "a dense check sees the cut");
        // At 10 m spacing the check points straddle the corner and see nothing.
        let coarse = check_at_spacing(&line, &w, 10.0);
        assert!(coarse.hits.is_empty());
        let hit = first_continuous_hit(&line, &w, CONTINUOUS_TOLERANCE)
            .expect("continuous check sees it");
        assert!(hit.distance(Point::new(59.85, 40.15)) < 0.5, "{hit:?}");
    }

    #[test]
    fn a_clear_curve_passes_both_checks() {
        let w = world_with_block();
        let c = BSpline::clamped_uniform(
            vec![
                Point::new(1.0, 1.0),
                Point::new(80.0, 5.0),
                Point::new(95.0, 95.0),
            ],
            2,
        )
        .unwrap();
        assert!(check_at_spacing(&c, &w, 0.5).hits.is_empty());
        assert_eq!(first_continuous_hit(&c, &w, CONTINUOUS_TOLERANCE), None);
    }

    #[test]
    fn leaving_the_area_is_a_hit() {
        let w = world_with_block();
        let c = BSpline::clamped_uniform(
            vec![
                Point::new(1.0, 1.0),
                Point::new(50.0, -30.0),
                Point::new(99.0, 1.0),
            ],
            2,
        )
        .unwrap();
        assert!(first_continuous_hit(&c, &w, CONTINUOUS_TOLERANCE).is_some());
    }
}
