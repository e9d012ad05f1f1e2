//! One step of a flown trajectory: time, position, heading, turn rate, and for eq. (8) or a
//! flight with a speed or height profile the speed and height.

use crate::geometry::point::Point;
use serde::Serialize;

/// The speed and height of an eq. (8) flight at one step (eqs. 9 and 10 hold them constant).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct SpeedHeight {
    /// Speed `v`, m/s.
    pub v: f64,
    /// Height `h`, metres.
    pub h: f64,
}

/// One step of a flown trajectory. Serializes as `[t, x, y, psi, u]`, the JSON contract, and
/// for eq. (8), a profiled flight or a flight of a height profile as `[t, x, y, psi, u, v, h]`.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct TrajectorySample {
    /// Time, seconds.
    pub t: f64,
    /// East, metres.
    pub x: f64,
    /// North, metres.
    pub y: f64,
    /// Heading, rad from east counter-clockwise, unwrapped.
    pub psi: f64,
    /// The turn rate commanded from here, rad/s (for eq. 9, `α_ψ (ψ^c - ψ)`).
    pub u: f64,
    /// Speed and height: eq. (8)'s state, or a profiled flight's (or height profile's) speed at
    /// the height flown.
    pub speed_height: Option<SpeedHeight>,
}

impl TrajectorySample {
    /// The position.
    pub fn position(&self) -> Point {
        Point::new(self.x, self.y)
    }

    /// `[t, x, y, psi, u]`.
    pub fn to_array(self) -> [f64; 5] {
        [self.t, self.x, self.y, self.psi, self.u]
    }

    /// The row as serialized: `[t, x, y, psi, u]`, then `v, h` for eq. (8).
    pub fn row(self) -> Vec<f64> {
        let mut row = self.to_array().to_vec();
        if let Some(SpeedHeight { v, h }) = self.speed_height {
            row.extend([v, h]);
        }
        row
    }
}

impl Serialize for TrajectorySample {
    fn serialize<S: serde::Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        self.row().serialize(s)
    }
}
