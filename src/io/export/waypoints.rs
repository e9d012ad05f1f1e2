//! Waypoints along a curve: as few as keep the polyline within a stated distance of the
//! curve (dense where it turns, sparse on straights), or at a fixed arc-length spacing; and
//! the acceptance radius a vehicle needs at each of them.
//!
//! The tolerance rule bisects each knot span until the chord between consecutive waypoints
//! stays within `tol` of the curve between them (the chord error) and, given a [`World`], until
//! every chord is clear of the inflated obstacles as the curve is. On an arc of curvature `κ`
//! a chord `c` strays `c² κ / 8`, so the waypoints come `sqrt(8 tol / κ)` apart in turns and
//! only at the knots on straights.

use crate::curve::bspline::{BSpline, CurvePoint};
use crate::geometry::point::Point;
use crate::world::collision::World;

/// Waypoint spacing of [`Waypoints::Spacing`] when none is given, metres.
pub const DEFAULT_WAYPOINT_SPACING: f64 = 10.0;

/// Chord error of [`Waypoints::Tolerance`] when none is given, metres: the default rule.
pub const DEFAULT_WAYPOINT_TOLERANCE: f64 = 0.5;

/// Smallest spacing or tolerance accepted, metres.
pub const MIN_WAYPOINT_STEP: f64 = 1e-3;

/// Deepest bisection of the tolerance rule (at most `2^depth` pieces per knot span).
const MAX_SUBDIVISION_DEPTH: u32 = 16;

/// Deepest bisection for a chord that is not clear (a curve that is not clear itself must
/// not explode into `2^16` waypoints per span).
const MAX_CLEARANCE_DEPTH: u32 = 8;

/// Test points per piece when checking the tolerance.
const TOLERANCE_PROBES: usize = 16;

/// The probes must show at most this share of the tolerance, so that the chord error between
/// probes stays within it (checked densely in the tests).
const PROBE_SAFETY: f64 = 0.9;

/// Smallest acceptance radius written, metres: a waypoint is never "reached" only at a point.
pub const MIN_ACCEPTANCE_RADIUS: f64 = 1.0;

/// How waypoints are taken along a curve.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Waypoints {
    /// Every this many metres of arc length, both ends included.
    Spacing(f64),
    /// As few as keep every chord within this many metres of the curve (the chord error).
    Tolerance(f64),
}

impl Default for Waypoints {
    fn default() -> Self {
        Waypoints::Tolerance(DEFAULT_WAYPOINT_TOLERANCE)
    }
}

/// The waypoints of a curve, from its start to its end.
pub fn waypoints(spline: &BSpline, rule: Waypoints) -> Vec<Point> {
    waypoints_along(spline, rule, None)
        .iter()
        .map(|c| c.point)
        .collect()
}

/// The waypoints of a curve with their parameters; with `world`, the tolerance rule also
/// bisects every chord that is not clear of the obstacles.
pub fn waypoints_along(
    spline: &BSpline,
    rule: Waypoints,
    world: Option<&World>,
) -> Vec<CurvePoint> {
    match rule {
        Waypoints::Spacing(step) => spline.points_at_spacing(step.max(MIN_WAYPOINT_STEP)),
        Waypoints::Tolerance(tol) => by_tolerance(spline, tol.max(MIN_WAYPOINT_STEP), world),
    }
}

fn by_tolerance(spline: &BSpline, tol: f64, world: Option<&World>) -> Vec<CurvePoint> {
    let (t0, t1) = spline.domain();
    let mut out = vec![CurvePoint {
        t: t0,
        point: spline.eval(t0),
    }];
    let spans: Vec<(f64, f64)> = spline
        .spans()
        .map(|j| (spline.knots()[j], spline.knots()[j + 1]))
        .collect();
    let spans = if spans.is_empty() {
        vec![(t0, t1)]
    } else {
        spans
    };
    let rule = Refine { spline, tol, world };
    for (a, b) in spans {
        rule.subdivide(a, b, 0, &mut out);
    }
    out
}

/// What a chord must satisfy.
struct Refine<'a> {
    spline: &'a BSpline,
    tol: f64,
    world: Option<&'a World>,
}

impl Refine<'_> {
    /// Pushes the end of `[a, b]`, after the ends of the halves if the chord strays too far.
    fn subdivide(&self, a: f64, b: f64, depth: u32, out: &mut Vec<CurvePoint>) {
        let (pa, pb) = (self.spline.eval(a), self.spline.eval(b));
        let strays = (1..TOLERANCE_PROBES).any(|i| {
            let t = a + (b - a) * i as f64 / TOLERANCE_PROBES as f64;
            self.spline.eval(t).distance_to_segment(pa, pb) > PROBE_SAFETY * self.tol
        });
        let blocked =
            depth < MAX_CLEARANCE_DEPTH && self.world.is_some_and(|w| !w.segment_free(pa, pb));
        if (strays || blocked) && depth < MAX_SUBDIVISION_DEPTH {
            let m = 0.5 * (a + b);
            self.subdivide(a, m, depth + 1, out);
            self.subdivide(m, b, depth + 1, out);
        } else {
            out.push(CurvePoint { t: b, point: pb });
        }
    }
}

/// The largest distance from the curve to the chord of its waypoint interval, each interval
/// probed at `probes` points: the chord error the tolerance rule bounds.
pub fn chord_error(spline: &BSpline, wps: &[CurvePoint], probes: usize) -> f64 {
    wps.windows(2)
        .map(|w| {
            (1..probes)
                .map(|i| {
                    let t = w[0].t + (w[1].t - w[0].t) * i as f64 / probes as f64;
                    spline.eval(t).distance_to_segment(w[0].point, w[1].point)
                })
                .fold(0.0, f64::max)
        })
        .fold(0.0, f64::max)
}

/// The turn of the polyline at each waypoint, radians in `[0, π]` (0 at both ends).
pub fn deflections(points: &[Point]) -> Vec<f64> {
    let n = points.len();
    (0..n)
        .map(|i| {
            if i == 0 || i + 1 == n {
                return 0.0;
            }
            let (u, v) = (points[i] - points[i - 1], points[i + 1] - points[i]);
            if u.length() == 0.0 || v.length() == 0.0 {
                return 0.0;
            }
            u.cross(v).atan2(u.dot(v)).abs()
        })
        .collect()
}

/// The acceptance radius at each waypoint for a vehicle of turn radius `radius`.
///
/// ```text
/// r_i = clamp(R tan(θ_i / 2), MIN_ACCEPTANCE_RADIUS, min(leg_in, leg_out) / 2)
/// ```
/// A vehicle that turns at radius `R` onto the next leg starts the turn `R tan(θ/2)` before a
/// waypoint where the polyline turns by `θ`, and passes `R (sec(θ/2) - 1)` inside it
/// ([`corner_cut`]); the cap at half the shorter leg keeps consecutive acceptance circles apart,
/// so no waypoint is skipped.
pub fn acceptance_radii(points: &[Point], radius: f64) -> Vec<f64> {
    let theta = deflections(points);
    let n = points.len();
    (0..n)
        .map(|i| {
            let leg = |j: usize| points[j].distance(points[j + 1]);
            let half_leg = match (i > 0, i + 1 < n) {
                (true, true) => leg(i - 1).min(leg(i)),
                (true, false) => leg(i - 1),
                (false, true) => leg(i),
                (false, false) => 0.0,
            } / 2.0;
            let turn = radius * (theta[i] / 2.0).tan();
            turn.min(half_leg).max(MIN_ACCEPTANCE_RADIUS)
        })
        .collect()
}

/// How far inside a waypoint a turn of radius `radius` through a deflection `theta` passes.
pub fn corner_cut(radius: f64, theta: f64) -> f64 {
    radius * (1.0 / (theta / 2.0).cos() - 1.0)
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

    #[test]
    fn the_chord_error_holds_between_the_probes_dense_in_turns_sparse_on_straights() {
        // A straight run, a quarter turn of radius about 10 m, a straight run.
        let cps = [
            (0.0, 0.0),
            (100.0, 0.0),
            (110.0, 0.0),
            (110.0, 10.0),
            (110.0, 110.0),
        ]
        .map(|(x, y)| Point::new(x, y));
        let s = BSpline::clamped_uniform(cps.to_vec(), 3).unwrap();
        for tol in [0.05, 0.2, 0.5] {
            let w = waypoints_along(&s, Waypoints::Tolerance(tol), None);
            let err = chord_error(&s, &w, 400);
            assert!(err <= tol, "tolerance {tol}: chord error {err}");
            let legs: Vec<f64> = w
                .windows(2)
                .map(|p| p[0].point.distance(p[1].point))
                .collect();
            let longest = legs.iter().copied().fold(0.0, f64::max);
            let shortest = legs.iter().copied().fold(f64::INFINITY, f64::min);
            assert!(longest > 4.0 * shortest, "tolerance {tol}: legs {legs:?}");
        }
    }

    #[test]
    fn acceptance_radius_starts_the_turn_of_the_vehicle_and_keeps_circles_apart() {
        // A right angle at (10, 0) with 10 m legs, turned at R = 4: R tan(45°) = 4.
        let p = [
            Point::new(0.0, 0.0),
            Point::new(10.0, 0.0),
            Point::new(10.0, 10.0),
        ];
        let r = acceptance_radii(&p, 4.0);
        assert!((r[1] - 4.0).abs() < 1e-12, "{r:?}");
        assert_eq!((r[0], r[2]), (MIN_ACCEPTANCE_RADIUS, MIN_ACCEPTANCE_RADIUS));
        // A 20 m turn radius would need 20 m: capped at half the leg.
        assert_eq!(acceptance_radii(&p, 20.0)[1], 5.0);
        // Straight through: the floor.
        let line = [
            Point::new(0.0, 0.0),
            Point::new(10.0, 0.0),
            Point::new(20.0, 0.0),
        ];
        assert_eq!(acceptance_radii(&line, 4.0)[1], MIN_ACCEPTANCE_RADIUS);
        // R (sec 45° - 1) for the right angle.
        assert!(
            (corner_cut(4.0, std::f64::consts::FRAC_PI_2) - 4.0 * (2f64.sqrt() - 1.0)).abs()
                < 1e-12
        );
    }
}
