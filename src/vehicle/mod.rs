//! The vehicle a plan is made for and a flight or a mission flies: its cruise speed, turn
//! rate, accelerations and least speed, ([`profile`]) the speed it flies along a curve, and
//! ([`vertical`]) its climb, descent and altitude band.

pub mod profile;
pub mod vertical;

use crate::error::RequestError;
use crate::limits::{MAX_SPEED, MIN_SPEED, Num};
use crate::vehicle::profile::SpeedLimits;
use serde::{Deserialize, Serialize};
use std::fmt;
use std::str::FromStr;

/// The largest turn-rate limit accepted, rad/s.
pub const MAX_TURN_RATE: f64 = 100.0;

/// The smallest turn-rate limit accepted, rad/s (a physical value, not rounding noise).
pub const MIN_TURN_RATE: f64 = 1e-4;

/// The largest acceleration limit accepted (longitudinal or lateral), m/s² (10 g).
pub const MAX_ACCEL: f64 = 100.0;

/// The least turn radius a vehicle that may slow to a hover is planned to fly, metres: tight
/// enough for a 2 m street's corner, wide enough that the fit's control points (one every 8°
/// of arc) keep the curve smooth and the speed there (`u_max r`) above a crawl.
pub const MIN_TURN_RADIUS: f64 = 1.0;

/// A vehicle of eq. (8): the autopilot holds a commanded speed `v^c`, which the plan's speed
/// profile sets along the path ([`profile`]) within these limits. Its JSON fields stand in
/// the requests that embed it (flattened); a field left out takes the default vehicle's.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default)]
pub struct Vehicle {
    /// The cruise speed `v_max`, m/s (eq. (10)'s constant `v^c` for a [`Vehicle::constant`]).
    pub speed: f64,
    /// The largest turn rate `u_max`, rad/s: `|κ| v <= u_max`.
    pub max_turn_rate: f64,
    /// The least speed `v_min`, m/s: 0 for a multirotor or helicopter (it may hover), the
    /// stall margin of a fixed wing, `speed` for the paper's constant speed.
    pub min_speed: f64,
    /// The longitudinal acceleration and braking limit `a_max`, m/s².
    pub max_accel: f64,
    /// The lateral acceleration limit `a_lat`, m/s²: `|κ| v² <= a_lat`.
    pub max_lateral_accel: f64,
    /// The largest climb rate, m/s.
    pub max_climb_rate: f64,
    /// The largest descent rate, m/s (positive).
    pub max_descent_rate: f64,
    /// The largest vertical acceleration, m/s².
    pub max_vertical_accel: f64,
    /// The altitude band's floor, metres above the ground.
    pub min_altitude: f64,
    /// The altitude band's ceiling, metres above the ground (120 by default, as the EU and US
    /// rules for small UAVs have it); a band of one altitude never climbs.
    pub max_altitude: f64,
    /// The height kept above a roof flown over, metres (beside the horizontal margin).
    pub roof_clearance: f64,
}

impl Default for Vehicle {
    /// A small multirotor in a city street ([`VehicleKind::Multirotor`]).
    fn default() -> Self {
        VehicleKind::Multirotor.vehicle()
    }
}

/// The multirotor's vertical limits and band (its other fields are placeholders, replaced
/// wherever this is used).
const MULTIROTOR_VERTICAL: Vehicle = Vehicle {
    speed: 0.0,
    max_turn_rate: 0.0,
    min_speed: 0.0,
    max_accel: 0.0,
    max_lateral_accel: 0.0,
    max_climb_rate: 3.0,
    max_descent_rate: 2.0,
    max_vertical_accel: 2.0,
    min_altitude: 10.0,
    max_altitude: vertical::DEFAULT_CEILING,
    roof_clearance: 5.0,
};

/// The vehicles offered by name.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum VehicleKind {
    /// A small multirotor or helicopter: 5 m/s cruise, 1 rad/s, 3 m/s² along the path, 4 m/s²
    /// across it, and it may slow to a hover; it climbs at 3 m/s, descends at 2 m/s, 2 m/s²
    /// vertically, in a band of 10 to 120 m, 5 m above roofs.
    #[default]
    Multirotor,
    /// A small fixed wing: 12 m/s cruise, a 9 m/s stall margin, 0.6 rad/s, 1.5 m/s² along the
    /// path, `g tan 30°` across it (a 30° bank); it climbs at 2.5 m/s, descends at 2 m/s,
    /// 1 m/s² vertically, in a band of 30 to 120 m, 10 m above roofs.
    FixedWing,
    /// The paper's eq. (10) as printed: one constant speed (5 m/s) and a turn-rate limit
    /// (1 rad/s), no other limit; vertically the multirotor's (the paper's helicopter).
    Constant,
}

impl VehicleKind {
    /// The names accepted on the command line and in requests.
    pub const NAMES: [&'static str; 3] = ["multirotor", "fixed-wing", "constant"];

    /// The vehicle of this kind.
    pub fn vehicle(self) -> Vehicle {
        match self {
            VehicleKind::Multirotor => Vehicle {
                speed: 5.0,
                max_turn_rate: 1.0,
                min_speed: 0.0,
                max_accel: 3.0,
                max_lateral_accel: 4.0,
                ..MULTIROTOR_VERTICAL
            },
            VehicleKind::FixedWing => Vehicle {
                speed: 12.0,
                max_turn_rate: 0.6,
                min_speed: 9.0,
                max_accel: 1.5,
                max_lateral_accel: 9.806_65 * std::f64::consts::FRAC_PI_6.tan(),
                max_climb_rate: 2.5,
                max_descent_rate: 2.0,
                max_vertical_accel: 1.0,
                min_altitude: 30.0,
                max_altitude: vertical::DEFAULT_CEILING,
                roof_clearance: 10.0,
            },
            VehicleKind::Constant => Vehicle::constant(5.0, 1.0),
        }
    }
}

impl fmt::Display for VehicleKind {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let i = *self as usize;
        f.write_str(VehicleKind::NAMES[i])
    }
}

impl FromStr for VehicleKind {
    type Err = String;

    fn from_str(s: &str) -> Result<Self, String> {
        match s {
            "multirotor" | "helicopter" => Ok(VehicleKind::Multirotor),
            "fixed-wing" | "fixed_wing" => Ok(VehicleKind::FixedWing),
            "constant" => Ok(VehicleKind::Constant),
            _ => Err(format!(
                "unknown vehicle {:?}: expected one of {}",
                s.escape_debug().to_string(),
                VehicleKind::NAMES.join(", ")
            )),
        }
    }
}

impl Vehicle {
    /// The default vehicle with a cruise `speed` (m/s) and `max_turn_rate` (rad/s), checked as
    /// by [`Vehicle::validate`].
    pub fn new(speed: f64, max_turn_rate: f64) -> Result<Vehicle, RequestError> {
        let v = Vehicle {
            speed,
            max_turn_rate,
            ..Vehicle::default()
        };
        v.validate().map(|()| v)
    }

    /// Eq. (10) as printed: flown at `speed` throughout, turning at up to `max_turn_rate`
    /// (the lateral acceleration `u_max v` it then reaches is its limit, so only the turn rate
    /// binds).
    pub fn constant(speed: f64, max_turn_rate: f64) -> Vehicle {
        Vehicle {
            speed,
            max_turn_rate,
            min_speed: speed,
            max_accel: MAX_ACCEL,
            max_lateral_accel: (max_turn_rate * speed).min(MAX_ACCEL),
            ..MULTIROTOR_VERTICAL
        }
    }

    /// Checks every field: `speed` in `(0, MAX_SPEED]` m/s, `max_turn_rate` in
    /// `(0, MAX_TURN_RATE]` rad/s, `min_speed` in `[0, speed]`, the accelerations in
    /// `(0, MAX_ACCEL]` m/s², and the vertical ones ([`vertical::check`]).
    pub fn validate(&self) -> Result<(), RequestError> {
        check_speed(self.speed)?;
        check_turn_rate(self.max_turn_rate)?;
        if !(self.min_speed.is_finite() && self.min_speed >= 0.0 && self.min_speed <= self.speed) {
            return Err(RequestError {
                field: "min_speed",
                message: format!(
                    "must be a speed in [0, speed = {}] m/s, got {}",
                    Num(self.speed),
                    Num(self.min_speed)
                ),
            });
        }
        check_accel("max_accel", self.max_accel)?;
        check_accel("max_lateral_accel", self.max_lateral_accel)?;
        vertical::check(&self.vertical())
    }

    /// The largest curvature flown at cruise speed, `max_turn_rate / speed`, 1/m: the bound
    /// the certified fit tries first.
    pub fn curvature_bound(&self) -> f64 {
        self.max_turn_rate / self.speed
    }

    /// The tightest curvature the vehicle may be planned to fly, slowing for it, 1/m: the
    /// curvature it can hold at its least speed (`min(u_max / v_min, a_lat / v_min²)`), and
    /// at most `1 / MIN_TURN_RADIUS`; never below [`Vehicle::curvature_bound`].
    pub fn top_curvature(&self) -> f64 {
        let v = self.min_speed;
        let hard = if v > 0.0 {
            (self.max_turn_rate / v).min(self.max_lateral_accel / (v * v))
        } else {
            f64::INFINITY
        };
        hard.min(1.0 / MIN_TURN_RADIUS).max(self.curvature_bound())
    }

    /// The limits its speed profile keeps.
    pub fn speed_limits(&self) -> SpeedLimits {
        SpeedLimits {
            max_speed: self.speed,
            min_speed: self.min_speed,
            max_accel: self.max_accel,
            max_lateral_accel: self.max_lateral_accel,
            max_turn_rate: self.max_turn_rate,
        }
    }

    /// Whether it may hover (a least speed of 0): its profile starts and ends at rest.
    pub fn hovers(&self) -> bool {
        self.min_speed == 0.0
    }

    /// The speeds a profile along a curve starts and ends at: `start` and `end` where given,
    /// else at rest for a vehicle that hovers, and free (`None`: any speed its limits allow)
    /// for one that cannot.
    pub fn profile_ends(&self, start: Option<f64>, end: Option<f64>) -> (Option<f64>, Option<f64>) {
        let rest = self.hovers().then_some(0.0);
        (start.or(rest), end.or(rest))
    }
}

/// An acceleration limit: finite, in `(0, MAX_ACCEL]` m/s².
fn check_accel(field: &'static str, a: f64) -> Result<(), RequestError> {
    if a.is_finite() && a > 0.0 && a <= MAX_ACCEL {
        Ok(())
    } else {
        Err(RequestError {
            field,
            message: format!(
                "must be an acceleration in (0, {MAX_ACCEL}] m/s², got {}",
                Num(a)
            ),
        })
    }
}

/// A vehicle's speed: finite, in `(0, MAX_SPEED]` m/s (the `speed` field's check).
pub fn check_speed(speed: f64) -> Result<(), RequestError> {
    // A physical speed: `1e-300` m/s is no speed.
    if (MIN_SPEED..=MAX_SPEED).contains(&speed) {
        Ok(())
    } else {
        Err(RequestError {
            field: "speed",
            message: format!(
                "must be a speed in [{MIN_SPEED}, {MAX_SPEED}] m/s, got {}",
                Num(speed)
            ),
        })
    }
}

/// A vehicle's turn-rate limit: finite, in `(0, MAX_TURN_RATE]` rad/s (the `max_turn_rate`
/// field's check).
pub fn check_turn_rate(rate: f64) -> Result<(), RequestError> {
    if (MIN_TURN_RATE..=MAX_TURN_RATE).contains(&rate) {
        Ok(())
    } else {
        Err(RequestError {
            field: "max_turn_rate",
            message: format!(
                "must be a turn rate in [{MIN_TURN_RATE}, {MAX_TURN_RATE}] rad/s, got {}",
                Num(rate)
            ),
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_default_vehicle_turns_on_a_five_metre_radius() {
        let v = Vehicle::default();
        assert_eq!((v.speed, v.max_turn_rate, v.min_speed), (5.0, 1.0, 0.0));
        assert_eq!(1.0 / v.curvature_bound(), 5.0);
        assert_eq!(Vehicle::new(5.0, 1.0), Ok(v));
    }

    #[test]
    fn a_vehicle_out_of_range_is_refused_naming_its_field() {
        for (speed, rate, field) in [
            (0.0, 1.0, "speed"),
            (-1.0, 1.0, "speed"),
            (MAX_SPEED * 1.5, 1.0, "speed"),
            (f64::NAN, 1.0, "speed"),
            (5.0, 0.0, "max_turn_rate"),
            (5.0, MAX_TURN_RATE * 1.01, "max_turn_rate"),
            (5.0, f64::INFINITY, "max_turn_rate"),
        ] {
            assert_eq!(Vehicle::new(speed, rate).unwrap_err().field, field);
        }
        assert!(Vehicle::new(MAX_SPEED, MAX_TURN_RATE).is_ok());
        assert_eq!(
            Vehicle::new(0.0, 1.0).unwrap_err().to_string(),
            "speed must be a speed in [0.01, 1000] m/s, got 0"
        );
    }

    #[test]
    fn its_json_is_its_fields_and_a_missing_one_is_the_default() {
        let v = Vehicle::new(7.5, 0.5).unwrap();
        assert_eq!(
            serde_json::to_string(&v).unwrap(),
            concat!(
                r#"{"speed":7.5,"max_turn_rate":0.5,"min_speed":0.0,"max_accel":3.0,"max_lateral_accel":4.0,"#,
                r#""max_climb_rate":3.0,"max_descent_rate":2.0,"max_vertical_accel":2.0,"#,
                r#""min_altitude":10.0,"max_altitude":120.0,"roof_clearance":5.0}"#
            )
        );
        let half: Vehicle = serde_json::from_str(r#"{"speed":2}"#).unwrap();
        assert_eq!(half, Vehicle::new(2.0, 1.0).unwrap());
    }

    #[test]
    fn each_kind_is_valid_and_only_a_vehicle_that_slows_may_turn_tighter() {
        for kind in [
            VehicleKind::Multirotor,
            VehicleKind::FixedWing,
            VehicleKind::Constant,
        ] {
            let v = kind.vehicle();
            assert_eq!(v.validate(), Ok(()), "{kind}");
            assert_eq!(kind.to_string().parse::<VehicleKind>(), Ok(kind));
        }
        let m = VehicleKind::Multirotor.vehicle();
        assert_eq!(m.top_curvature(), 1.0 / MIN_TURN_RADIUS);
        let f = VehicleKind::FixedWing.vehicle();
        // 0.6 / 9 = 0.0667 against 5.66 / 81 = 0.0699: the turn rate binds at the stall margin.
        assert!((f.top_curvature() - 0.6 / 9.0).abs() < 1e-15);
        let c = VehicleKind::Constant.vehicle();
        assert_eq!(c.top_curvature(), c.curvature_bound());
        assert_eq!(c.speed_limits().cap(c.curvature_bound()).0, 5.0);
        assert!(
            "glider"
                .parse::<VehicleKind>()
                .unwrap_err()
                .contains("multirotor")
        );
    }
}
