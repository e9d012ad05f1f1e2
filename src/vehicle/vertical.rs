//! The vehicle's vertical limits (climb and descent rates, vertical acceleration), the
//! altitude band it may fly in and the clearance it keeps above roofs: what a plan in three
//! dimensions (over a building or round it) must keep.

use crate::error::RequestError;
use crate::limits::{MAX_SPEED, MIN_SPEED, Num};
use crate::vehicle::{MAX_ACCEL, Vehicle};

/// The highest altitude accepted for a band's ceiling, metres above the ground.
pub const MAX_ALTITUDE: f64 = 10_000.0;

/// The default ceiling, metres above the ground: the 120 m of the EU's open category and the
/// US Part 107 rule for small UAVs.
pub const DEFAULT_CEILING: f64 = 120.0;

/// The largest roof clearance accepted, metres.
pub const MAX_ROOF_CLEARANCE: f64 = 1_000.0;

/// What a height profile keeps: the vertical rates and acceleration, the band and the roof
/// clearance (a copy of the vehicle's fields, for the code that only needs these).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct VerticalLimits {
    /// Most climb rate `ḣ`, m/s.
    pub max_climb_rate: f64,
    /// Most descent rate `-ḣ`, m/s.
    pub max_descent_rate: f64,
    /// Most vertical acceleration `|ḧ|`, m/s².
    pub max_vertical_accel: f64,
    /// The band's floor, metres above the ground.
    pub min_altitude: f64,
    /// The band's ceiling, metres above the ground.
    pub max_altitude: f64,
    /// The height kept above a roof flown over, metres.
    pub roof_clearance: f64,
}

impl VerticalLimits {
    /// Whether the band is one altitude (floor = ceiling): such a vehicle never climbs, and
    /// plans exactly as a flat plan does.
    pub fn is_flat(&self) -> bool {
        self.max_altitude <= self.min_altitude
    }

    /// The altitude a plan flies at its ends on a map flown at `map_altitude` (`None`: not
    /// given): the map's, raised to the band's floor.
    pub fn cruise_altitude(&self, map_altitude: Option<f64>) -> f64 {
        map_altitude.unwrap_or(0.0).max(self.min_altitude)
    }

    /// Whether a building `height` metres tall may be flown over within the band.
    pub fn may_overfly(&self, height: f64) -> bool {
        height + self.roof_clearance <= self.max_altitude
    }
}

impl Vehicle {
    /// Its vertical limits and band.
    pub fn vertical(&self) -> VerticalLimits {
        VerticalLimits {
            max_climb_rate: self.max_climb_rate,
            max_descent_rate: self.max_descent_rate,
            max_vertical_accel: self.max_vertical_accel,
            min_altitude: self.min_altitude,
            max_altitude: self.max_altitude,
            roof_clearance: self.roof_clearance,
        }
    }
}

/// Checks the vertical fields: the rates in `[MIN_SPEED, MAX_SPEED]` m/s, the acceleration in
/// `(0, MAX_ACCEL]` m/s², the floor in `[0, MAX_ALTITUDE]`, the ceiling in
/// `[min_altitude, MAX_ALTITUDE]` m, the roof clearance in `[0, MAX_ROOF_CLEARANCE]` m.
pub fn check(v: &VerticalLimits) -> Result<(), RequestError> {
    for (field, rate) in [
        ("max_climb_rate", v.max_climb_rate),
        ("max_descent_rate", v.max_descent_rate),
    ] {
        if !(MIN_SPEED..=MAX_SPEED).contains(&rate) {
            return Err(RequestError {
                field,
                message: format!(
                    "must be a vertical speed in [{MIN_SPEED}, {MAX_SPEED}] m/s, got {}",
                    Num(rate)
                ),
            });
        }
    }
    let a = v.max_vertical_accel;
    if !(a.is_finite() && a > 0.0 && a <= MAX_ACCEL) {
        return Err(RequestError {
            field: "max_vertical_accel",
            message: format!(
                "must be an acceleration in (0, {MAX_ACCEL}] m/s², got {}",
                Num(a)
            ),
        });
    }
    in_range("min_altitude", v.min_altitude, 0.0, MAX_ALTITUDE, "")?;
    in_range(
        "max_altitude",
        v.max_altitude,
        v.min_altitude,
        MAX_ALTITUDE,
        " (at or above min_altitude)",
    )?;
    in_range(
        "roof_clearance",
        v.roof_clearance,
        0.0,
        MAX_ROOF_CLEARANCE,
        "",
    )
}

/// A height in `[lo, hi]` metres, or the error naming `field`.
fn in_range(field: &'static str, x: f64, lo: f64, hi: f64, why: &str) -> Result<(), RequestError> {
    if x.is_finite() && (lo..=hi).contains(&x) {
        Ok(())
    } else {
        Err(RequestError {
            field,
            message: format!(
                "must be a height in [{}, {}] m{why}, got {}",
                Num(lo),
                Num(hi),
                Num(x)
            ),
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::vehicle::VehicleKind;

    #[test]
    fn each_preset_has_a_band_up_to_the_rules_ceiling_and_may_climb() {
        for kind in [
            VehicleKind::Multirotor,
            VehicleKind::FixedWing,
            VehicleKind::Constant,
        ] {
            let v = kind.vehicle().vertical();
            assert_eq!(check(&v), Ok(()), "{kind}");
            assert_eq!(v.max_altitude, DEFAULT_CEILING);
            assert!(!v.is_flat());
        }
    }

    #[test]
    fn the_band_decides_what_may_be_flown_over_and_the_ends_altitude() {
        let v = VehicleKind::Multirotor.vehicle().vertical();
        // 120 m ceiling, 5 m above roofs: a 115 m block is the tallest flown over.
        assert!(v.may_overfly(115.0));
        assert!(!v.may_overfly(115.5));
        assert_eq!(v.cruise_altitude(Some(25.0)), 25.0);
        assert_eq!(v.cruise_altitude(Some(2.0)), v.min_altitude);
        assert_eq!(v.cruise_altitude(None), v.min_altitude);
        let one = VerticalLimits {
            min_altitude: 30.0,
            max_altitude: 30.0,
            ..v
        };
        assert!(one.is_flat());
    }

    #[test]
    fn vertical_limits_out_of_range_are_refused_naming_the_field() {
        let ok = VehicleKind::Multirotor.vehicle().vertical();
        let cases: [(VerticalLimits, &str); 9] = [
            (
                VerticalLimits {
                    max_climb_rate: 0.0,
                    ..ok
                },
                "max_climb_rate",
            ),
            (
                VerticalLimits {
                    max_descent_rate: f64::NAN,
                    ..ok
                },
                "max_descent_rate",
            ),
            (
                VerticalLimits {
                    max_descent_rate: 2e3,
                    ..ok
                },
                "max_descent_rate",
            ),
            (
                VerticalLimits {
                    max_vertical_accel: 0.0,
                    ..ok
                },
                "max_vertical_accel",
            ),
            (
                VerticalLimits {
                    max_vertical_accel: 101.0,
                    ..ok
                },
                "max_vertical_accel",
            ),
            (
                VerticalLimits {
                    min_altitude: -1.0,
                    ..ok
                },
                "min_altitude",
            ),
            (
                VerticalLimits {
                    max_altitude: ok.min_altitude - 1.0,
                    ..ok
                },
                "max_altitude",
            ),
            (
                VerticalLimits {
                    max_altitude: 2e4,
                    ..ok
                },
                "max_altitude",
            ),
            (
                VerticalLimits {
                    roof_clearance: -0.5,
                    ..ok
                },
                "roof_clearance",
            ),
        ];
        for (v, field) in cases {
            assert_eq!(check(&v).unwrap_err().field, field);
        }
        let low = VerticalLimits {
            min_altitude: 50.0,
            max_altitude: 40.0,
            ..ok
        };
        assert_eq!(
            check(&low).unwrap_err().to_string(),
            "max_altitude must be a height in [50, 10000] m (at or above min_altitude), got 40"
        );
    }
}
