//! The speed a mission commands on each leg: the plan's time-optimal speed profile read leg by
//! leg, so that an autopilot holding each commanded speed never goes faster than the plan
//! allows anywhere on the curve.
//!
//! The commanded speed of a leg is the profile's least speed over that leg, rounded down to a
//! step of [`SPEED_STEP`] (of [`FINE_SPEED_STEP`] below 1 m/s), so that a curve of many mild
//! turns is not a change of speed at every waypoint. Why that is enough: within a leg the vehicle holds at most its commanded
//! speed, which is at most the profile there; at the waypoint that starts a slower leg it is
//! at most the profile at that point, and braking from there at the vehicle's `a_max` it stays
//! below the profile, which cannot fall faster than braking at `a_max` allows. So an autopilot
//! that brakes at least as hard as the plan's vehicle, taking each `DO_CHANGE_SPEED` as it
//! passes the waypoint before, keeps below the planned speed everywhere.
//!
//! The profile read here has free ends (takeoff and landing are the autopilot's own) and no
//! stops at a polyline's vertices: those are counted, and the mission says the vehicle must
//! stop to turn there.

use crate::curve::bspline::{BSpline, CurvePoint};
use crate::curve::pieces::ARC_PIECES;
use crate::vehicle::Vehicle;
use crate::vehicle::profile::stretches::curvature_stretches;
use crate::vehicle::profile::{DEFAULT_CAP_ACCURACY, ProfileError, SpeedProfile};

/// Commanded speeds from 1 m/s up are written in steps of this, rounded down, m/s.
pub const SPEED_STEP: f64 = 0.5;

/// Commanded speeds below 1 m/s are written in steps of this, rounded down, m/s; the least
/// speed a mission commands.
pub const FINE_SPEED_STEP: f64 = 0.1;

/// How far past each leg's ends the profile is read, relative to the curve's length (the
/// waypoints' arc lengths and the profile's are two quadratures of the same integral).
const ARC_SLACK: f64 = 1e-4;

/// The speed commanded on each leg of a mission.
#[derive(Clone, Debug, PartialEq)]
pub struct LegSpeeds {
    /// `legs[i]`: the speed on the leg from waypoint `i` to waypoint `i + 1`, m/s.
    pub legs: Vec<f64>,
    /// The vehicle's cruise speed, m/s.
    pub cruise: f64,
    /// Legs on which the profile allows less than [`FINE_SPEED_STEP`] (commanded at that speed).
    pub below_step: Vec<usize>,
    /// The flight time along the curve at the profile's speed, free ends, seconds.
    pub duration: f64,
}

impl LegSpeeds {
    /// The legs commanded below cruise.
    pub fn slow_legs(&self) -> usize {
        self.legs.iter().filter(|&&v| v < self.cruise).count()
    }

    /// The least commanded speed, m/s.
    pub fn least(&self) -> f64 {
        self.legs.iter().copied().fold(self.cruise, f64::min)
    }
}

/// The speed commanded on each leg between the waypoints `wps` (in curve order) of `spline`
/// for `vehicle`; an error when the curve is too tight for the vehicle's least speed.
pub fn leg_speeds(
    spline: &BSpline,
    wps: &[CurvePoint],
    vehicle: &Vehicle,
) -> Result<LegSpeeds, ProfileError> {
    let limits = vehicle.speed_limits();
    let spans = spline.bezier_spans();
    let stretches = curvature_stretches(&spans, &limits, DEFAULT_CAP_ACCURACY);
    let profile = SpeedProfile::new(stretches, limits, None, None, &[])?;
    let arcs = arc_lengths_at(spline, wps);
    let slack = ARC_SLACK * profile.length();
    let mut below_step = Vec::new();
    let legs = arcs
        .windows(2)
        .enumerate()
        .map(|(i, w)| {
            let v = profile.least_speed_between(w[0] - slack, w[1] + slack);
            if v >= vehicle.speed {
                vehicle.speed
            } else if v < FINE_SPEED_STEP {
                below_step.push(i);
                FINE_SPEED_STEP
            } else {
                rounded_down(v)
            }
        })
        .collect();
    Ok(LegSpeeds {
        legs,
        cruise: vehicle.speed,
        below_step,
        duration: profile.duration(),
    })
}

/// `v` rounded down to its step: whole steps divided, so `4.5` is written `4.5`.
pub fn rounded_down(v: f64) -> f64 {
    let step = if v >= 1.0 {
        SPEED_STEP
    } else {
        FINE_SPEED_STEP
    };
    (v / step).floor() / step.recip()
}

/// The arc length from the curve's start to each of `points` (in curve order), by the same
/// Gauss–Legendre rule as the curve's pieces.
pub fn arc_lengths_at(spline: &BSpline, points: &[CurvePoint]) -> Vec<f64> {
    let pieces = spline.pieces();
    let mut out = Vec::with_capacity(points.len());
    let (mut i, mut before) = (0, 0.0);
    for c in points {
        while i + 1 < pieces.len() && c.t > pieces[i].b {
            before += pieces[i].length();
            i += 1;
        }
        let Some(p) = pieces.get(i) else {
            out.push(0.0);
            continue;
        };
        let u = if p.b > p.a {
            ((c.t - p.a) / (p.b - p.a)).clamp(0.0, 1.0)
        } else {
            0.0
        };
        let n = ARC_PIECES as f64;
        let within: f64 = (0..ARC_PIECES)
            .map(|k| p.arc(u * k as f64 / n, u * (k + 1) as f64 / n))
            .sum();
        out.push(before + within);
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::geometry::point::Point;
    use crate::vehicle::VehicleKind;

    /// A straight 40 m, a quarter circle of radius `r` (as a fine cubic spline through it),
    /// a straight 40 m.
    fn corner(r: f64) -> BSpline {
        // Control points every ~0.5 m, so the uniform knots follow arc length.
        let mut pts = vec![Point::new(0.0, 0.0)];
        for k in 1..=80 {
            pts.push(Point::new(0.0, 40.0 * k as f64 / 80.0));
        }
        let n = (std::f64::consts::FRAC_PI_2 * r / 0.5).ceil() as usize;
        for k in 1..=n {
            let a = std::f64::consts::FRAC_PI_2 * k as f64 / n as f64;
            pts.push(Point::new(r - r * a.cos(), 40.0 + r * a.sin()));
        }
        for k in 1..=80 {
            pts.push(Point::new(r + 40.0 * k as f64 / 80.0, 40.0 + r));
        }
        BSpline::clamped_uniform(pts, 3).unwrap()
    }

    #[test]
    fn a_tight_corner_is_commanded_slow_and_the_straights_at_cruise() {
        let s = corner(2.0);
        let wps = s.points_at_spacing(5.0);
        let v = VehicleKind::Multirotor.vehicle();
        let legs = leg_speeds(&s, &wps, &v).unwrap();
        assert_eq!(legs.legs.len(), wps.len() - 1);
        assert_eq!((legs.legs[0], *legs.legs.last().unwrap()), (5.0, 5.0));
        // A 2 m radius at 1 rad/s: about 2 m/s (the spline's corner is a little tighter).
        let least = legs.least();
        assert!((1.5..=2.0).contains(&least), "{least}");
        // Every commanded speed is on the grid and no faster than the profile on its leg,
        // read independently at fine spacing.
        let fine = s.points_at_spacing(0.05);
        let p = SpeedProfile::of_pieces(&s.bezier_spans(), v.speed_limits(), None, None).unwrap();
        let arcs = arc_lengths_at(&s, &wps);
        for (i, &c) in legs.legs.iter().enumerate() {
            assert!(c == 5.0 || c == rounded_down(c), "{c} is not on the grid");
            let along = (0..fine.len()).map(|k| 0.05 * k as f64);
            for sk in along.filter(|&x| x >= arcs[i] && x <= arcs[i + 1]) {
                assert!(c <= p.speed_at(sk) + 1e-9, "leg {i} at {sk}: {c}");
            }
        }
    }

    #[test]
    fn the_paper_constant_speed_is_one_speed_and_a_wide_turn_is_not_slowed() {
        let s = corner(30.0);
        let wps = s.points_at_spacing(4.0);
        let fast = leg_speeds(&s, &wps, &VehicleKind::Multirotor.vehicle()).unwrap();
        assert_eq!(fast.slow_legs(), 0);
        let c = leg_speeds(&s, &wps, &Vehicle::constant(5.0, 1.0)).unwrap();
        assert!(c.legs.iter().all(|&v| v == 5.0));
    }

    #[test]
    fn a_corner_tighter_than_the_stall_speed_allows_is_an_error() {
        let s = corner(2.0);
        let wps = s.points_at_spacing(5.0);
        let e = leg_speeds(&s, &wps, &VehicleKind::FixedWing.vehicle()).unwrap_err();
        assert!(e.to_string().contains("least speed of 9"), "{e}");
    }

    #[test]
    fn speeds_are_rounded_down_to_their_step_and_print_as_written() {
        assert_eq!(rounded_down(4.99), 4.5);
        assert_eq!(rounded_down(4.5), 4.5);
        assert_eq!(rounded_down(1.0), 1.0);
        assert_eq!(rounded_down(0.97), 0.9);
        assert_eq!(format!("{}", rounded_down(4.8)), "4.5");
        assert_eq!(format!("{}", rounded_down(0.73)), "0.7");
    }

    #[test]
    fn arc_lengths_at_waypoints_match_their_spacing() {
        let s = corner(5.0);
        let wps = s.points_at_spacing(3.0);
        let arcs = arc_lengths_at(&s, &wps);
        for (k, a) in arcs.iter().enumerate().take(wps.len() - 1) {
            assert!((a - 3.0 * k as f64).abs() < 1e-3, "{k}: {a}");
        }
        assert!((arcs.last().unwrap() - s.length()).abs() < 1e-9);
    }
}
