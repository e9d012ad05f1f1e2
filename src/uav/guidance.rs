//! Path following: the closest point of the planned curve, tracked locally, and the turn-rate
//! law that makes the eq. (10) vehicle (or, through its course command, the eq. (9) one)
//! fly the curve at constant speed.
//!
//! In the Frenet frame of the closest point (cross-track error `e`, positive left of the
//! curve; heading error `ψ̃ = ψ - ψ_path`; curvature `κ`) the vehicle obeys
//!
//! ```text
//! e'  = v sin ψ̃
//! ψ̃' = u - κ v cos ψ̃ / (1 - κ e)
//! ```
//! The law is curvature feed-forward plus line-of-sight correction with lookahead `L`:
//!
//! ```text
//! ψ_los = -atan(e / L)
//! u     = κ v cos ψ̃ / (1 - κ e)  +  k (ψ_los - ψ̃),   clipped to |u| <= u_max
//! ```
//! Unclipped, `ψ̃ -> ψ_los` at rate `k`, and then `e' = -v e / sqrt(L² + e²)`: the
//! cross-track error goes to zero on any curve. On the curve (`e = 0`, `ψ̃ = 0`) the
//! feed-forward is `κ v`, the turn rate of the timing law.

use crate::curve::bspline::signed_curvature;
use crate::geometry::point::{Point, Vec2};
use crate::uav::flight_curve::FlightCurve;

/// Default lookahead time: `L = v T`, seconds.
pub const DEFAULT_LOOKAHEAD_TIME: f64 = 1.0;

/// Default heading-error gain `k`, 1/s.
pub const DEFAULT_HEADING_GAIN: f64 = 2.0;

/// The Frenet factor `1 - κ e` is kept at least this, so the feed-forward stays bounded when
/// the vehicle is near the centre of curvature.
const MIN_FRENET_FACTOR: f64 = 0.2;

/// Newton refinements of the closest point on the spline, from the table's guess.
const PROJECTION_NEWTON_STEPS: usize = 2;

/// Table segments searched on each side of the reach, beyond what the reach needs.
const SEARCH_MARGIN_SEGMENTS: usize = 2;

/// The closest point of the curve to the vehicle and the curve's geometry there.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ClosestPoint {
    /// The curve parameter.
    pub t: f64,
    /// Arc length from the start, metres.
    pub s: f64,
    /// The point of the curve.
    pub point: Point,
    /// The curve's heading there, radians.
    pub heading: f64,
    /// The signed curvature there, 1/m.
    pub curvature: f64,
    /// The signed cross-track error, metres, positive when the vehicle is left of the curve.
    pub cross_track: f64,
}

/// Tracks the closest point of a curve to a moving vehicle.
///
/// The search is local: each call looks only at the arc-length table segments within `reach`
/// metres of the previous closest point, so a flight costs `O(steps)`, not
/// `O(steps * length)`. A vehicle that strays far from the curve can lose the global
/// closest point; the guidance then still steers it back to the tracked part of the curve.
#[derive(Clone, Debug)]
pub struct Tracker<'a> {
    curve: &'a FlightCurve<'a>,
    segment: usize,
}

impl<'a> Tracker<'a> {
    /// A tracker at the start of the curve.
    pub fn new(curve: &'a FlightCurve<'a>) -> Self {
        Tracker { curve, segment: 0 }
    }

    /// The closest point to `p` within about `reach` metres of arc from the last one.
    pub fn project(&mut self, p: Point, reach: f64) -> ClosestPoint {
        let (segment, fraction) = self.nearest_segment(p, reach);
        self.segment = segment;
        let table = self.curve.table();
        let s = table.s_at(segment) + fraction * (table.s_at(segment + 1) - table.s_at(segment));
        let lo = table.points[segment.saturating_sub(1)].t;
        let hi = table.points[(segment + 2).min(table.points.len() - 1)].t;
        let t = self.refine(p, table.t_at(s), lo, hi);
        self.geometry(p, t, s, segment)
    }

    /// The table segment nearest `p` among those within reach, and the fraction along it.
    fn nearest_segment(&self, p: Point, reach: f64) -> (usize, f64) {
        let table = self.curve.table();
        let pts = &table.points;
        let w = (reach / table.spacing).ceil() as usize + SEARCH_MARGIN_SEGMENTS;
        let first = self.segment.saturating_sub(w);
        let last = (self.segment + w).min(pts.len() - 2);
        let mut best = (self.segment, 0.0, f64::INFINITY);
        for j in first..=last {
            let (a, b) = (pts[j].point, pts[j + 1].point);
            let f = segment_fraction(a, b, p);
            let d = p.distance_squared(a.lerp(b, f));
            if d < best.2 {
                best = (j, f, d);
            }
        }
        (best.0, best.1)
    }

    /// Newton steps on `g(t) = (s(t) - p)·s'(t) = 0`, kept in `[lo, hi]`.
    fn refine(&self, p: Point, mut t: f64, lo: f64, hi: f64) -> f64 {
        for _ in 0..PROJECTION_NEWTON_STEPS {
            let (point, d1, d2) = self.curve.jet(t);
            let c = point - p;
            let slope = d1.length_squared() + c.dot(d2);
            if slope <= 0.0 || !slope.is_finite() {
                break;
            }
            t = (t - c.dot(d1) / slope).clamp(lo, hi);
        }
        t
    }

    fn geometry(&self, p: Point, t: f64, s: f64, segment: usize) -> ClosestPoint {
        let (point, d1, d2) = self.curve.jet(t);
        // Where the parametrisation stops (a sharp corner) the table chord gives the direction.
        let pts = &self.curve.table().points;
        let chord = pts[segment + 1].point - pts[segment].point;
        let dir = if d1.length() > 1e-9 { d1 } else { chord };
        let tangent = if dir.length() > 0.0 {
            dir * (1.0 / dir.length())
        } else {
            Vec2::new(1.0, 0.0)
        };
        let normal = Vec2::new(-tangent.y, tangent.x);
        ClosestPoint {
            t,
            s,
            point,
            heading: tangent.y.atan2(tangent.x),
            curvature: signed_curvature(d1, d2),
            cross_track: (p - point).dot(normal),
        }
    }
}

/// The fraction along `a -> b` of the point nearest `p`, in `[0, 1]`.
fn segment_fraction(a: Point, b: Point, p: Point) -> f64 {
    let ab = b - a;
    let len2 = ab.length_squared();
    if len2 == 0.0 {
        0.0
    } else {
        ((p - a).dot(ab) / len2).clamp(0.0, 1.0)
    }
}

/// The gains of the following law.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct FollowGains {
    /// The lookahead distance `L`, metres.
    pub lookahead: f64,
    /// The heading-error gain `k`, 1/s.
    pub heading_gain: f64,
    /// The turn-rate limit `u_max`, rad/s.
    pub max_turn_rate: f64,
}

/// The turn-rate command `u` for a vehicle at heading `psi` and speed `v` (module docs).
pub fn turn_rate_command(cp: &ClosestPoint, psi: f64, v: f64, gains: &FollowGains) -> f64 {
    let heading_error = wrap_angle(psi - cp.heading);
    let los = -(cp.cross_track / gains.lookahead).atan();
    let frenet = (1.0 - cp.curvature * cp.cross_track).max(MIN_FRENET_FACTOR);
    let feed_forward = cp.curvature * v * heading_error.cos() / frenet;
    let u = feed_forward + gains.heading_gain * wrap_angle(los - heading_error);
    u.clamp(-gains.max_turn_rate, gains.max_turn_rate)
}

/// The angle `a` brought into `(-π, π]`.
pub fn wrap_angle(a: f64) -> f64 {
    use std::f64::consts::{PI, TAU};
    let r = a.rem_euclid(TAU);
    if r > PI { r - TAU } else { r }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::curve::bspline::BSpline;
    use std::f64::consts::PI;

    #[test]
    fn wrap_angle_lands_in_the_half_open_turn() {
        for (a, w) in [
            (0.0, 0.0),
            (PI, PI),
            (-PI, PI),
            (3.0 * PI, PI),
            (1.5 * PI, -0.5 * PI),
            (-7.0, -7.0 + 2.0 * PI),
        ] {
            assert!((wrap_angle(a) - w).abs() < 1e-12, "{a}: {}", wrap_angle(a));
        }
    }

    #[test]
    fn projection_onto_a_straight_curve_is_the_foot_of_the_perpendicular() {
        let spline =
            BSpline::clamped_uniform(vec![Point::new(0.0, 0.0), Point::new(100.0, 0.0)], 3)
                .unwrap();
        let curve = FlightCurve::new(&spline, 0.5);
        let mut tr = Tracker::new(&curve);
        for i in 0..100 {
            let p = Point::new(i as f64 + 0.3, -2.0);
            let cp = tr.project(p, 2.0);
            assert!(
                cp.point.distance(Point::new(i as f64 + 0.3, 0.0)) < 1e-9,
                "{cp:?}"
            );
            assert!((cp.cross_track + 2.0).abs() < 1e-9 && (cp.s - p.x).abs() < 1e-9);
        }
    }

    #[test]
    fn projection_onto_an_arc_is_radial() {
        let r = 30.0;
        let pts = (0..20).map(|i| {
            let a = PI * i as f64 / 19.0;
            Point::new(r * a.cos(), r * a.sin())
        });
        let spline = BSpline::clamped_uniform(pts.collect(), 3).unwrap();
        let curve = FlightCurve::new(&spline, 0.5);
        let mut tr = Tracker::new(&curve);
        for i in 0..=60 {
            let a = 0.2 + 2.7 * i as f64 / 60.0;
            let p = Point::new(0.8 * r * a.cos(), 0.8 * r * a.sin());
            let cp = tr.project(p, 5.0);
            // The residual (p - c) is normal to the curve, and the vehicle is left of it.
            let tangent = curve.d1(cp.t);
            assert!(
                (p - cp.point).dot(tangent).abs() < 1e-8 * tangent.length(),
                "a={a}"
            );
            assert!(cp.cross_track > 0.0 && cp.curvature > 0.0);
        }
    }

    #[test]
    fn command_is_feed_forward_on_the_curve_and_clipped_off_it() {
        let cp = ClosestPoint {
            t: 0.0,
            s: 0.0,
            point: Point::ORIGIN,
            heading: 0.5,
            curvature: 0.02,
            cross_track: 0.0,
        };
        let gains = FollowGains {
            lookahead: 10.0,
            heading_gain: 2.0,
            max_turn_rate: 0.5,
        };
        assert!((turn_rate_command(&cp, 0.5, 10.0, &gains) - 0.2).abs() < 1e-12);
        let far = ClosestPoint {
            cross_track: 50.0,
            ..cp
        };
        assert_eq!(turn_rate_command(&far, 0.5, 10.0, &gains), -0.5);
        assert_eq!(turn_rate_command(&cp, 0.5 - 3.0, 10.0, &gains), 0.5);
    }
}
