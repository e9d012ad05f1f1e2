//! Waypoints along a curve: at a fixed arc-length spacing, or as few as keep the polyline
//! within a distance tolerance of the curve.

use crate::curve::bspline::BSpline;
use crate::geometry::point::Point;

/// Waypoint spacing used when none is given, metres.
pub const DEFAULT_WAYPOINT_SPACING: f64 = 10.0;

/// Smallest spacing or tolerance accepted, metres.
pub const MIN_WAYPOINT_STEP: f64 = 1e-3;

/// Deepest bisection of the tolerance rule (at most `2^depth` pieces per knot span).
const MAX_SUBDIVISION_DEPTH: u32 = 16;

/// Test points per piece when checking the tolerance.
const TOLERANCE_PROBES: usize = 8;

/// How waypoints are taken along a curve.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Waypoints {
    /// Every this many metres of arc length, both ends included.
    Spacing(f64),
    /// Bisect each knot span until the curve stays within this many metres of the chord.
    Tolerance(f64),
}

/// The waypoints of a curve, from its start to its end.
pub fn waypoints(spline: &BSpline, rule: Waypoints) -> Vec<Point> {
    match rule {
        Waypoints::Spacing(step) => spline
            .points_at_spacing(step.max(MIN_WAYPOINT_STEP))
            .iter()
            .map(|c| c.point)
            .collect(),
        Waypoints::Tolerance(tol) => by_tolerance(spline, tol.max(MIN_WAYPOINT_STEP)),
    }
}

fn by_tolerance(spline: &BSpline, tol: f64) -> Vec<Point> {
    let (t0, t1) = spline.domain();
    let mut out = vec![spline.eval(t0)];
    let spans: Vec<usize> = spline.spans().collect();
    let knots: Vec<(f64, f64)> = if spans.is_empty() {
        vec![(t0, t1)]
    } else {
        spans
            .iter()
            .map(|&j| (spline.knots()[j], spline.knots()[j + 1]))
            .collect()
    };
    for (a, b) in knots {
        subdivide(spline, a, b, tol, 0, &mut out);
    }
    out
}

/// Pushes the end of `[a, b]`, after the ends of the halves if the chord strays too far.
fn subdivide(spline: &BSpline, a: f64, b: f64, tol: f64, depth: u32, out: &mut Vec<Point>) {
    let (pa, pb) = (spline.eval(a), spline.eval(b));
    let strays = (1..TOLERANCE_PROBES).any(|i| {
        let t = a + (b - a) * i as f64 / TOLERANCE_PROBES as f64;
        spline.eval(t).distance_to_segment(pa, pb) > tol
    });
    if strays && depth < MAX_SUBDIVISION_DEPTH {
        let m = 0.5 * (a + b);
        subdivide(spline, a, m, tol, depth + 1, out);
        subdivide(spline, m, b, tol, depth + 1, out);
    } else {
        out.push(pb);
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn arc() -> BSpline {
        let cps =
            [(0.0, 0.0), (50.0, 0.0), (100.0, 50.0), (100.0, 100.0)].map(|(x, y)| Point::new(x, y));
        BSpline::clamped_uniform(cps.to_vec(), 3).unwrap()
    }

    #[test]
    fn spacing_puts_points_that_far_apart_along_the_curve() {
        let s = arc();
        let w = waypoints(&s, Waypoints::Spacing(10.0));
        assert_eq!(w.first(), Some(&Point::new(0.0, 0.0)));
        assert_eq!(w.last(), Some(&Point::new(100.0, 100.0)));
        assert_eq!(w.len(), (s.length() / 10.0).ceil() as usize + 1);
        for pair in w.windows(2).take(w.len() - 2) {
            let d = pair[0].distance(pair[1]);
            assert!(d > 9.9 && d <= 10.0 + 1e-9, "{d}");
        }
    }

    #[test]
    fn tolerance_keeps_the_polyline_close_and_short() {
        let s = arc();
        let coarse = waypoints(&s, Waypoints::Tolerance(1.0));
        let fine = waypoints(&s, Waypoints::Tolerance(0.05));
        assert!(
            coarse.len() < fine.len() && coarse.len() < 12,
            "{} {}",
            coarse.len(),
            fine.len()
        );
        for p in s.polyline(500) {
            let d = fine
                .windows(2)
                .map(|w| p.distance_to_segment(w[0], w[1]))
                .fold(f64::INFINITY, f64::min);
            assert!(d <= 0.05 + 1e-9, "{d}");
        }
    }
}
