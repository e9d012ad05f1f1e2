//! The constant-speed timing law of a planned curve: arc-length reparametrisation, the
//! speed and acceleration it asks of the UAV, and where the curve is too tight to fly.
//!
//! Paper §3, assumption 4: the path is a cubic B-spline "which allows you to calculate air
//! speed along the path". Flown at constant speed `v` the arc length is `s = v τ` (`τ` is
//! time), so with `s'(t)` and `s''(t)` from the spline's exact derivatives:
//!
//! ```text
//! dt/dτ   = v / |s'(t)|                              parameter rate
//! d²t/dτ² = -v² (s'·s'') / |s'|⁴                     parameter acceleration
//! velocity = v T,   acceleration = κ v² N            (tangential 0, normal κ v²)
//! turn rate ψ' = κ v,   feasible where |κ(s)| <= u_max / v
//! ```

use crate::curve::bspline::{BSpline, CurvePoint, Derivatives, signed_curvature};
use crate::curve::derivative::DerivativeCurve;
use crate::geometry::point::Point;
use serde::Serialize;

/// Default arc-length spacing of the timing table and of the feasibility check, metres.
pub const DEFAULT_TIMING_SPACING: f64 = 0.5;

/// Parametric speeds `|s'(t)|` below this are treated as a stop of the parametrisation (a
/// sharp corner), where the parameter rate is not finite.
const MIN_PARAMETRIC_SPEED: f64 = 1e-12;

/// Points of a curve at equal arc length, the table behind `t(s)`.
///
/// Invariant: `points[i]` lies at arc length `i * spacing` (the last one at `length`), at
/// least two points.
#[derive(Clone, Debug)]
pub struct ArcLengthTable {
    /// The spacing, metres.
    pub spacing: f64,
    /// The arc length of the curve, metres.
    pub length: f64,
    /// The table points.
    pub points: Vec<CurvePoint>,
    /// `|s'(t)|` at each table point.
    pub parametric_speeds: Vec<f64>,
}

impl ArcLengthTable {
    /// The table of `spline` at `spacing` metres (`d1` is its derivative).
    pub fn new(spline: &BSpline, d1: &DerivativeCurve, spacing: f64) -> Self {
        // Both ends are always in: `points_at_spacing` returns at least two points.
        let points = spline.points_at_spacing(spacing);
        let length = spline.length();
        let parametric_speeds = points.iter().map(|p| d1.eval(p.t).length()).collect();
        ArcLengthTable {
            spacing,
            length,
            points,
            parametric_speeds,
        }
    }

    /// The arc length at table point `i`.
    pub fn s_at(&self, i: usize) -> f64 {
        if i + 1 >= self.points.len() {
            self.length
        } else {
            self.spacing * i as f64
        }
    }

    /// The table segment `[i, i + 1]` holding arc length `s` (clamped to the curve).
    pub fn segment_of(&self, s: f64) -> usize {
        let last = self.points.len() - 2;
        if s <= 0.0 {
            0
        } else {
            ((s / self.spacing) as usize).min(last)
        }
    }

    /// The parameter `t(s)` at arc length `s`: cubic Hermite in the table, with the exact
    /// slopes `dt/ds = 1 / |s'(t)|` at the ends of each segment.
    pub fn t_at(&self, s: f64) -> f64 {
        let i = self.segment_of(s);
        let (s0, s1) = (self.s_at(i), self.s_at(i + 1));
        let (t0, t1) = (self.points[i].t, self.points[i + 1].t);
        let h = s1 - s0;
        if h <= 0.0 {
            return t0;
        }
        let secant = (t1 - t0) / h;
        let slope = |speed: f64| {
            if speed > MIN_PARAMETRIC_SPEED && 1.0 / speed < HERMITE_SLOPE_LIMIT * secant {
                1.0 / speed
            } else {
                secant
            }
        };
        let (m0, m1) = (
            slope(self.parametric_speeds[i]),
            slope(self.parametric_speeds[i + 1]),
        );
        let u = ((s - s0) / h).clamp(0.0, 1.0);
        let (u2, u3) = (u * u, u * u * u);
        (2.0 * u3 - 3.0 * u2 + 1.0) * t0
            + (u3 - 2.0 * u2 + u) * h * m0
            + (-2.0 * u3 + 3.0 * u2) * t1
            + (u3 - u2) * h * m1
    }
}

/// Hermite end slopes larger than this multiple of the secant slope (near a stop of the
/// parametrisation) fall back to the secant, which keeps `t(s)` monotone there.
const HERMITE_SLOPE_LIMIT: f64 = 3.0;

/// The timing law at one table point.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct TimingSample {
    /// Arc length from the start, metres.
    pub s: f64,
    /// Time of arrival `s / v`, seconds.
    pub time: f64,
    /// The curve parameter `t(s)`.
    pub t: f64,
    /// `dt/dτ = v / |s'(t)|`, 1/s (`None` where `s'` vanishes).
    pub param_rate: Option<f64>,
    /// `d²t/dτ² = -v² (s'·s'') / |s'|⁴`, 1/s² (`None` where `s'` vanishes).
    pub param_acceleration: Option<f64>,
    /// Signed curvature `κ(s)`, 1/m (positive turning left).
    pub curvature: f64,
    /// The turn rate `κ v` the UAV needs there, rad/s.
    pub turn_rate: f64,
    /// The normal (centripetal) acceleration `κ v²`, m/s²; the tangential one is 0.
    pub normal_acceleration: f64,
}

/// An arc-length interval where `|κ(s)| > u_max / v`.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct TightSection {
    /// Arc length where it starts, metres (the first table point over the limit).
    pub s_start: f64,
    /// Arc length where it ends, metres (the last table point over the limit).
    pub s_end: f64,
    /// The largest `|κ|` in it, 1/m.
    pub max_curvature: f64,
    /// Where that largest curvature is.
    pub at: Point,
}

/// The constant-speed timing law of a curve and its feasibility for the UAV.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct PathTiming {
    /// The constant speed `v`, m/s.
    pub speed: f64,
    /// The turn-rate limit `u_max`, rad/s.
    pub max_turn_rate: f64,
    /// Arc length, metres.
    pub length: f64,
    /// Flight time at `v`: `length / v`, seconds.
    pub duration_s: f64,
    /// The tightest curvature the UAV can fly, `u_max / v`, 1/m.
    pub curvature_limit: f64,
    /// The largest `|κ|` at the table points, 1/m.
    pub max_curvature: f64,
    /// `|κ| <= u_max / v` at every table point.
    pub feasible: bool,
    /// Where the curve is too tight, in order.
    pub tight_sections: Vec<TightSection>,
    /// The timing law at every table point (spacing [`ArcLengthTable::spacing`]).
    pub profile: Vec<TimingSample>,
}

/// The timing law of `spline` flown at `speed` with turn rate limit `max_turn_rate`, sampled
/// every `spacing` metres of arc length.
pub fn timing_law(spline: &BSpline, speed: f64, max_turn_rate: f64, spacing: f64) -> PathTiming {
    let d = spline.derivatives();
    let table = ArcLengthTable::new(spline, &d.d1, spacing);
    timing_from_table(spline, &d, &table, speed, max_turn_rate)
}

/// [`timing_law`] on a table already built.
pub fn timing_from_table(
    spline: &BSpline,
    d: &Derivatives,
    table: &ArcLengthTable,
    speed: f64,
    max_turn_rate: f64,
) -> PathTiming {
    let profile: Vec<TimingSample> = (0..table.points.len())
        .map(|i| sample(d, table, i, speed))
        .collect();
    let curvature_limit = max_turn_rate / speed;
    let tight_sections = tight_sections(spline, &profile, curvature_limit);
    PathTiming {
        speed,
        max_turn_rate,
        length: table.length,
        duration_s: table.length / speed,
        curvature_limit,
        max_curvature: profile
            .iter()
            .map(|p| p.curvature.abs())
            .fold(0.0, f64::max),
        feasible: tight_sections.is_empty(),
        tight_sections,
        profile,
    }
}

fn sample(d: &Derivatives, table: &ArcLengthTable, i: usize, v: f64) -> TimingSample {
    let t = table.points[i].t;
    let (d1, d2) = (d.d1.eval(t), d.d2.eval(t));
    let speed = d1.length();
    let moving = speed > MIN_PARAMETRIC_SPEED;
    let curvature = signed_curvature(d1, d2);
    let s = table.s_at(i);
    TimingSample {
        s,
        time: s / v,
        t,
        param_rate: moving.then(|| v / speed),
        param_acceleration: moving.then(|| -v * v * d1.dot(d2) / speed.powi(4)),
        curvature,
        turn_rate: curvature * v,
        normal_acceleration: curvature * v * v,
    }
}

/// The runs of consecutive samples over `limit`, merged into sections.
fn tight_sections(spline: &BSpline, profile: &[TimingSample], limit: f64) -> Vec<TightSection> {
    let mut out: Vec<TightSection> = Vec::new();
    let mut open = false;
    for p in profile {
        let k = p.curvature.abs();
        if k <= limit {
            open = false;
            continue;
        }
        match out.last_mut() {
            Some(sec) if open => {
                sec.s_end = p.s;
                if k > sec.max_curvature {
                    sec.max_curvature = k;
                    sec.at = spline.eval(p.t);
                }
            }
            _ => out.push(TightSection {
                s_start: p.s,
                s_end: p.s,
                max_curvature: k,
                at: spline.eval(p.t),
            }),
        }
        open = true;
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::f64::consts::PI;

    fn arc(radius: f64, sweep: f64, n: usize) -> BSpline {
        let pts = (0..n).map(|i| {
            let a = sweep * i as f64 / (n - 1) as f64;
            Point::new(radius * a.sin(), radius * (1.0 - a.cos()))
        });
        BSpline::clamped_uniform(pts.collect(), 3).unwrap()
    }

    #[test]
    fn straight_line_reparametrised_by_arc_length() {
        // Unevenly spaced collinear control points: the parametrisation is far from uniform,
        // yet s(t(s)) must be the point at distance s along the line.
        let pts = [0.0, 0.1, 0.9, 1.0].map(|f| Point::new(60.0 * f, 80.0 * f));
        let spline = BSpline::clamped_uniform(pts.to_vec(), 3).unwrap();
        let d = spline.derivatives();
        // Near t = 0 the inverse t(s) has a singularity about 1 m away, so the table must be
        // finer than that: 0.25 m gives about 1e-5 m.
        let table = ArcLengthTable::new(&spline, &d.d1, 0.25);
        assert!((table.length - 100.0).abs() < 1e-9);
        for i in 0..=137 {
            let s = 100.0 * i as f64 / 137.0;
            let p = spline.eval(table.t_at(s));
            assert!(
                p.distance(Point::new(0.6 * s, 0.8 * s)) < 2e-5,
                "s={s}: {p:?}"
            );
        }
    }

    #[test]
    fn straight_line_timing_is_length_over_speed_and_feasible() {
        let spline =
            BSpline::clamped_uniform(vec![Point::new(0.0, 0.0), Point::new(30.0, 40.0)], 3)
                .unwrap();
        let tl = timing_law(&spline, 10.0, 0.5, DEFAULT_TIMING_SPACING);
        assert!((tl.duration_s - 5.0).abs() < 1e-9 && tl.feasible && tl.max_curvature < 1e-12);
        assert_eq!(tl.profile.len(), 101);
        for p in &tl.profile {
            assert!((p.time - p.s / 10.0).abs() < 1e-12 && p.normal_acceleration.abs() < 1e-10);
        }
    }

    #[test]
    fn param_rate_times_parametric_speed_is_v_and_its_derivative_matches() {
        let spline = arc(40.0, 2.0, 9);
        let d = spline.derivatives();
        let tl = timing_law(&spline, 8.0, 1.0, 0.25);
        for w in tl.profile.windows(3).step_by(7) {
            let rate = w[1].param_rate.unwrap();
            assert!((rate * d.d1.eval(w[1].t).length() - 8.0).abs() < 1e-9);
            // The central difference of dt/dτ over time is d²t/dτ².
            let fd =
                (w[2].param_rate.unwrap() - w[0].param_rate.unwrap()) / (w[2].time - w[0].time);
            let exact = w[1].param_acceleration.unwrap();
            assert!(
                (fd - exact).abs() < 1e-3 * (1.0 + exact.abs()),
                "{fd} vs {exact}"
            );
        }
    }

    #[test]
    fn circular_arc_is_tight_exactly_when_v_over_r_exceeds_u_max() {
        // κ = 1/50 inside the arc (the clamped ends differ a little): u_max / v = 0.025 flies
        // it, 0.015 does not, over one section from near the start to near the end.
        let spline = arc(50.0, PI / 2.0, 25);
        let ok = timing_law(&spline, 10.0, 0.25, 0.5);
        assert!(ok.feasible, "max κ {}", ok.max_curvature);
        assert!((ok.length - 50.0 * PI / 2.0).abs() < 0.5, "{}", ok.length);
        let tight = timing_law(&spline, 10.0, 0.15, 0.5);
        assert!(!tight.feasible);
        assert_eq!(tight.tight_sections.len(), 1, "{:?}", tight.tight_sections);
        let sec = tight.tight_sections[0];
        assert!(
            sec.s_start < 5.0 && sec.s_end > tight.length - 5.0,
            "{sec:?}"
        );
        assert!(
            sec.max_curvature > 0.02 && sec.max_curvature < 0.025,
            "{sec:?}"
        );
        let mid = &tight.profile[tight.profile.len() / 2];
        assert!(
            (mid.curvature - 0.02).abs() < 1e-4 && (mid.turn_rate - 0.2).abs() < 1e-3,
            "{mid:?}"
        );
        assert!(
            tight.profile.iter().all(|p| p.turn_rate > 0.0),
            "turns left"
        );
    }
}
