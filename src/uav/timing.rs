//! The timing law of a planned curve: arc-length reparametrisation, the speed and
//! acceleration it asks of the UAV, and where the curve is too tight to fly; at constant
//! speed ([`timing_of`]) or along a speed profile ([`timing_along`]).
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
//!
//! Along a speed profile `v(s)` with acceleration `a(s)`, `dt/dτ = v / |s'|` still, and
//! `d²t/dτ² = a / |s'| - v² (s'·s'') / |s'|⁴`; feasible where `|κ(s)| v(s) <= u_max`.

use crate::curve::bspline::{BSpline, signed_curvature};
use crate::geometry::point::Point;
use crate::uav::flight_curve::{FlightCurve, MIN_PARAMETRIC_SPEED};
use crate::vehicle::profile::SpeedProfile;
use serde::Serialize;

/// Relative slack of the turn-rate check along a profile: the profile's arc length and the
/// table's are two quadratures of the same integral, and its caps are proven from bounds.
const PROFILE_TURN_SLACK: f64 = 1e-6;

/// Default arc-length spacing of the timing table and of the feasibility check, metres.
pub const DEFAULT_TIMING_SPACING: f64 = 0.5;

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

/// An arc-length interval where `|κ(s)| > u_max / v(s)`.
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

/// The timing law of a curve and its feasibility for the UAV.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct PathTiming {
    /// The constant speed `v`, m/s (along a profile: its cruise speed).
    pub speed: f64,
    /// The turn-rate limit `u_max`, rad/s.
    pub max_turn_rate: f64,
    /// Arc length, metres.
    pub length: f64,
    /// Flight time at `v`: `length / v`, seconds (along a profile: its duration).
    pub duration_s: f64,
    /// The tightest curvature the UAV can fly at `v`, `u_max / v`, 1/m (along a profile
    /// tighter curvatures are flown slower: the check is `|κ| v(s) <= u_max`).
    pub curvature_limit: f64,
    /// The largest `|κ|` at the table points, 1/m.
    pub max_curvature: f64,
    /// `|κ| v <= u_max` at every table point.
    pub feasible: bool,
    /// Where the curve is too tight, in order.
    pub tight_sections: Vec<TightSection>,
    /// The timing law at every table point (spacing `timing_spacing`, see
    /// [`crate::uav::flight_curve::ArcLengthTable`]).
    pub profile: Vec<TimingSample>,
}

/// The timing law of `spline` flown at `speed` with turn rate limit `max_turn_rate`, sampled
/// every `spacing` metres of arc length.
pub fn timing_law(spline: &BSpline, speed: f64, max_turn_rate: f64, spacing: f64) -> PathTiming {
    timing_of(&FlightCurve::new(spline, spacing), speed, max_turn_rate)
}

/// [`timing_law`] of a curve already prepared, at its table points.
pub fn timing_of(curve: &FlightCurve, speed: f64, max_turn_rate: f64) -> PathTiming {
    let table = curve.table();
    let profile: Vec<TimingSample> = (0..table.points.len())
        .map(|i| {
            let s = table.s_at(i);
            sample(
                curve,
                i,
                Pace {
                    v: speed,
                    a: 0.0,
                    time: s / speed,
                },
            )
        })
        .collect();
    let limit = max_turn_rate / speed;
    let tight = |p: &TimingSample| p.curvature.abs() > limit;
    timing_from(
        curve,
        profile,
        speed,
        max_turn_rate,
        table.length / speed,
        tight,
    )
}

/// The timing law of a curve prepared once, flown along `speed` (a profile of this curve) with
/// turn rate limit `max_turn_rate`: each table point at the profile's speed, acceleration and
/// time there, too tight where `|κ| v(s) > u_max`.
pub fn timing_along(curve: &FlightCurve, speed: &SpeedProfile, max_turn_rate: f64) -> PathTiming {
    let table = curve.table();
    let scale = speed.length() / table.length;
    let profile: Vec<TimingSample> = (0..table.points.len())
        .map(|i| {
            let s = table.s_at(i) * scale;
            let pace = Pace {
                v: speed.speed_at(s),
                a: speed.accel_at(s),
                time: speed.time_at(s),
            };
            sample(curve, i, pace)
        })
        .collect();
    let tight = |p: &TimingSample| p.turn_rate.abs() > max_turn_rate * (1.0 + PROFILE_TURN_SLACK);
    let cruise = speed.limits().max_speed;
    timing_from(
        curve,
        profile,
        cruise,
        max_turn_rate,
        speed.duration(),
        tight,
    )
}

/// The speed, acceleration and time at one table point.
struct Pace {
    v: f64,
    a: f64,
    time: f64,
}

/// The [`PathTiming`] of the samples `profile`, too tight where `tight(sample)`.
fn timing_from(
    curve: &FlightCurve,
    profile: Vec<TimingSample>,
    speed: f64,
    max_turn_rate: f64,
    duration_s: f64,
    tight: impl Fn(&TimingSample) -> bool,
) -> PathTiming {
    let curvature_limit = max_turn_rate / speed;
    let tight_sections = tight_sections(curve, &profile, tight);
    PathTiming {
        speed,
        max_turn_rate,
        length: curve.table().length,
        duration_s,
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

fn sample(curve: &FlightCurve, i: usize, Pace { v, a, time }: Pace) -> TimingSample {
    let table = curve.table();
    let t = table.points[i].t;
    let (_, d1, d2) = curve.jet(t);
    let speed = d1.length();
    let moving = speed > MIN_PARAMETRIC_SPEED;
    let curvature = signed_curvature(d1, d2);
    let s = table.s_at(i);
    TimingSample {
        s,
        time,
        t,
        param_rate: moving.then(|| v / speed),
        param_acceleration: moving.then(|| a / speed - v * v * d1.dot(d2) / speed.powi(4)),
        curvature,
        turn_rate: curvature * v,
        normal_acceleration: curvature * v * v,
    }
}

/// The runs of consecutive samples that are `tight`, merged into sections.
fn tight_sections(
    curve: &FlightCurve,
    profile: &[TimingSample],
    tight: impl Fn(&TimingSample) -> bool,
) -> Vec<TightSection> {
    let mut out: Vec<TightSection> = Vec::new();
    let mut open = false;
    for p in profile {
        let k = p.curvature.abs();
        if !tight(p) {
            open = false;
            continue;
        }
        match out.last_mut() {
            Some(sec) if open => {
                sec.s_end = p.s;
                if k > sec.max_curvature {
                    sec.max_curvature = k;
                    sec.at = curve.point(p.t);
                }
            }
            _ => out.push(TightSection {
                s_start: p.s,
                s_end: p.s,
                max_curvature: k,
                at: curve.point(p.t),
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

    #[test]
    fn along_a_profile_an_arc_too_tight_at_cruise_is_flown_slower_and_feasible() {
        use crate::vehicle::VehicleKind;
        // A 4 m arc: at 5 m/s it needs 1.25 rad/s; the multirotor's profile slows to 4 m/s.
        let spline = arc(4.0, 2.0, 40);
        let curve = FlightCurve::new(&spline, 0.1);
        let v = VehicleKind::Multirotor.vehicle();
        assert!(!timing_of(&curve, v.speed, v.max_turn_rate).feasible);
        let p = SpeedProfile::of_pieces(
            &spline.bezier_spans(),
            v.speed_limits(),
            Some(0.0),
            Some(0.0),
        )
        .unwrap();
        let tl = timing_along(&curve, &p, v.max_turn_rate);
        assert!(tl.feasible, "{:?}", tl.tight_sections.first());
        assert!((tl.duration_s - p.duration()).abs() < 1e-12 && tl.speed == v.speed);
        let peak = tl
            .profile
            .iter()
            .map(|q| q.turn_rate.abs())
            .fold(0.0, f64::max);
        assert!(
            peak <= v.max_turn_rate * (1.0 + 1e-6) && peak > 0.9 * v.max_turn_rate,
            "{peak}"
        );
        // Times are the profile's, and dt/dτ integrates to them: its central difference over
        // time is the parameter acceleration (the profile's a included).
        let scale = p.length() / curve.table().length;
        let mut checked = 0;
        for w in tl.profile.windows(3).step_by(3) {
            assert!(w[2].time > w[0].time);
            // Not across a change of acceleration, where d²t/dτ² jumps, nor within a metre of
            // either end, where the speed leaves or reaches rest as sqrt(s): a difference there
            // is coarse.
            let near_rest = w[0].s < 1.0 || w[2].s > tl.length - 1.0;
            if near_rest || p.accel_at(w[0].s * scale) != p.accel_at(w[2].s * scale) {
                continue;
            }
            checked += 1;
            let fd =
                (w[2].param_rate.unwrap() - w[0].param_rate.unwrap()) / (w[2].time - w[0].time);
            let exact = w[1].param_acceleration.unwrap();
            assert!(
                (fd - exact).abs() < 2e-2 * (1.0 + exact.abs()),
                "{fd} against {exact} at s {}",
                w[1].s
            );
        }
        assert!(checked > 10, "{checked}");
    }
}
