//! The parameters of a flight: which model flies (eq. 8, 9 or 10), the speed, the turn-rate
//! limit, the step and the guidance gains, and their checks.

use crate::names::parse_name;
use crate::uav::guidance::{DEFAULT_HEADING_GAIN, DEFAULT_LOOKAHEAD_TIME};
use crate::uav::models::{AutopilotGains, DEFAULT_BANK_ANGLE_DEG, bank_limited_turn_rate};
use crate::uav::timing::DEFAULT_TIMING_SPACING;
use crate::vehicle::{Vehicle, check_speed, check_turn_rate};
use serde::{Deserialize, Serialize};
use std::fmt;
use std::str::FromStr;

/// Default integration and guidance step, seconds.
pub const DEFAULT_DT: f64 = 0.05;

/// Default distance to the goal that counts as arrival, metres.
pub const DEFAULT_GOAL_TOLERANCE: f64 = 1.0;

/// Default step budget.
pub const DEFAULT_MAX_STEPS: usize = 100_000;

/// The largest step budget accepted (the trajectory keeps every step).
pub const MAX_STEPS: usize = 2_000_000;

/// The smallest `dt` accepted, seconds (a 1e-12 s step spent its budget in 1e-7 s).
pub const MIN_DT: f64 = 1e-4;

/// The largest `dt` accepted, seconds.
pub const MAX_DT: f64 = 1.0;

/// Most arc-length table points a flight may need (`length / timing_spacing`).
pub const MAX_TABLE_POINTS: f64 = 2_000_000.0;

/// The commanded height `h^c` of an eq. (8) flight over a map without a flight altitude, m.
pub const DEFAULT_ALTITUDE: f64 = 30.0;

/// An eq. (8) flight starts at this fraction of `v^c` unless told (so the speed transient shows).
pub const DEFAULT_INITIAL_SPEED_FRACTION: f64 = 0.8;

/// An eq. (8) flight starts this far below `h^c` unless told (so the climb shows), m.
pub const DEFAULT_INITIAL_ALTITUDE_BELOW: f64 = 5.0;

/// Which model flies.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum FlightModel {
    /// Eq. (8): the guidance sends a course command `ψ^c`; the autopilot also holds the speed
    /// `v^c` and the height `h^c`, from the initial speed and height of the request.
    Eq8,
    /// Eq. (9): the guidance sends a course command `ψ^c`.
    Eq9,
    /// Eq. (10): the guidance sets the turn rate `u`.
    #[default]
    Eq10,
}

impl FlightModel {
    /// The names accepted on the command line and in requests.
    pub const NAMES: [&'static str; 3] = [
        FlightModel::Eq8.name(),
        FlightModel::Eq9.name(),
        FlightModel::Eq10.name(),
    ];

    /// The name used in requests.
    pub const fn name(self) -> &'static str {
        match self {
            FlightModel::Eq8 => "eq8",
            FlightModel::Eq9 => "eq9",
            FlightModel::Eq10 => "eq10",
        }
    }
}

impl FromStr for FlightModel {
    type Err = String;

    fn from_str(s: &str) -> Result<Self, String> {
        parse_name("model", s, &FlightModel::NAMES)
    }
}

/// The parameters of one flight.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct FlightRequest {
    /// The constant speed `v^c`, m/s (the default [`Vehicle`]'s unless given).
    pub speed: f64,
    /// The turn-rate limit `u_max`, rad/s; `None` for a 30° bank at `speed`. With `speed`, the
    /// [`Vehicle`] that flies ([`FlightRequest::vehicle`]).
    pub max_turn_rate: Option<f64>,
    /// The integration and guidance step, seconds.
    pub dt: f64,
    /// Which model flies.
    pub model: FlightModel,
    /// The constants `α_*` (eq. 9 uses `α_ψ`).
    pub gains: AutopilotGains,
    /// Eq. (8): the commanded height `h^c`, m; `None` for the map's flight altitude, or
    /// [`DEFAULT_ALTITUDE`] where the map has none (not used by a flight of a height profile,
    /// which commands `h(s)`: [`crate::uav::flight::fly_over`]).
    pub altitude: Option<f64>,
    /// Eq. (8): the speed at the start, m/s; `None` for
    /// [`DEFAULT_INITIAL_SPEED_FRACTION`] of `speed`.
    pub initial_speed: Option<f64>,
    /// Eq. (8): the height at the start, m; `None` for [`DEFAULT_INITIAL_ALTITUDE_BELOW`]
    /// below `h^c` (not below 0).
    pub initial_altitude: Option<f64>,
    /// The lookahead time `T` of the line-of-sight correction (`L = v T`), seconds.
    pub lookahead_time: f64,
    /// The heading-error gain `k`, 1/s.
    pub heading_gain: f64,
    /// Distance to the goal that counts as arrival, metres.
    pub goal_tolerance: f64,
    /// The step budget.
    pub max_steps: usize,
    /// Arc-length spacing of the closest-point table and the feasibility check, metres.
    pub timing_spacing: f64,
    /// Feed forward the curvature half a step ahead of the closest point.
    pub feed_forward_ahead: bool,
}

impl Default for FlightRequest {
    fn default() -> Self {
        FlightRequest {
            speed: Vehicle::default().speed,
            max_turn_rate: None,
            dt: DEFAULT_DT,
            model: FlightModel::default(),
            gains: AutopilotGains::DEFAULT,
            altitude: None,
            initial_speed: None,
            initial_altitude: None,
            lookahead_time: DEFAULT_LOOKAHEAD_TIME,
            heading_gain: DEFAULT_HEADING_GAIN,
            goal_tolerance: DEFAULT_GOAL_TOLERANCE,
            max_steps: DEFAULT_MAX_STEPS,
            timing_spacing: DEFAULT_TIMING_SPACING,
            feed_forward_ahead: true,
        }
    }
}

/// A flight parameter out of range, naming the parameter and the value: the planner's
/// request error, so both read the same.
pub type FlightRequestError = crate::error::RequestError;

/// Why [`fly`] could not run.
#[derive(Clone, Debug, PartialEq)]
pub enum FlightError {
    /// A parameter is out of range.
    Request(FlightRequestError),
    /// The curve cannot be flown (malformed, or of zero length), in words.
    Curve(String),
    /// The flight spent its step budget before the end of the curve: not a result (its
    /// `reached_goal: false` next to `collision_free: true` read as a safe flight).
    Budget {
        /// The budget, steps.
        steps: usize,
        /// The time step, seconds.
        dt: f64,
    },
}

impl fmt::Display for FlightError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            FlightError::Request(e) => e.fmt(f),
            FlightError::Curve(m) => write!(f, "curve {m}"),
            FlightError::Budget { steps, dt } => write!(
                f,
                "the flight spent its budget of {steps} steps of {} s ({} s of flight) before the end of the curve: use a larger dt or max_steps",
                crate::limits::Num(*dt),
                crate::limits::Num(*steps as f64 * dt)
            ),
        }
    }
}

impl std::error::Error for FlightError {}

impl From<FlightRequestError> for FlightError {
    fn from(e: FlightRequestError) -> Self {
        FlightError::Request(e)
    }
}

impl FlightRequest {
    /// The default flight of `vehicle`: its speed and its turn rate.
    pub fn of(vehicle: Vehicle) -> FlightRequest {
        FlightRequest {
            speed: vehicle.speed,
            max_turn_rate: Some(vehicle.max_turn_rate),
            ..FlightRequest::default()
        }
    }

    /// The vehicle that flies: the speed and the turn-rate limit in force.
    pub fn vehicle(&self) -> Vehicle {
        Vehicle {
            speed: self.speed,
            max_turn_rate: self.turn_rate_limit(),
            ..Vehicle::default()
        }
    }

    /// The turn-rate limit in force: `max_turn_rate`, or `g tan(30°) / v`.
    pub fn turn_rate_limit(&self) -> f64 {
        self.max_turn_rate.unwrap_or_else(|| {
            bank_limited_turn_rate(self.speed, DEFAULT_BANK_ANGLE_DEG.to_radians())
        })
    }

    /// Eq. (8): the commanded height `h^c` over a world whose flight altitude is `map_altitude`.
    pub fn commanded_altitude(&self, map_altitude: Option<f64>) -> f64 {
        self.altitude.or(map_altitude).unwrap_or(DEFAULT_ALTITUDE)
    }

    /// Eq. (8): the speed and height at the start, for the commanded height `h^c`.
    pub fn initial_speed_height(&self, altitude: f64) -> (f64, f64) {
        let v = self
            .initial_speed
            .unwrap_or(DEFAULT_INITIAL_SPEED_FRACTION * self.speed);
        let h = self
            .initial_altitude
            .unwrap_or((altitude - DEFAULT_INITIAL_ALTITUDE_BELOW).max(0.0));
        (v, h)
    }

    /// Checks every parameter.
    pub fn validate(&self) -> Result<(), FlightRequestError> {
        // The vehicle's own checks; a turn rate left out is the bank's at `speed` (physics,
        // not a figure given, so not checked against the vehicle's range).
        check_speed(self.speed)?;
        if let Some(u) = self.max_turn_rate {
            check_turn_rate(u)?;
        }
        positive("dt", self.dt, "s")?;
        if !(MIN_DT..=MAX_DT).contains(&self.dt) {
            return Err(FlightRequestError {
                field: "dt",
                message: format!(
                    "must be in [{MIN_DT}, {MAX_DT}] s, got {}",
                    crate::limits::Num(self.dt)
                ),
            });
        }
        let g = &self.gains;
        positive("gains.alpha_psi", g.alpha_psi, "1/s")?;
        positive("gains.alpha_v", g.alpha_v, "1/s")?;
        positive("gains.alpha_h", g.alpha_h, "1/s²")?;
        positive("gains.alpha_h_dot", g.alpha_h_dot, "1/s")?;
        if let Some(h) = self.altitude {
            non_negative("altitude", h)?;
        }
        if let Some(v) = self.initial_speed {
            positive("initial_speed", v, "m/s")?;
        }
        if let Some(h) = self.initial_altitude {
            non_negative("initial_altitude", h)?;
        }
        positive("lookahead_time", self.lookahead_time, "s")?;
        positive("heading_gain", self.heading_gain, "1/s")?;
        positive("goal_tolerance", self.goal_tolerance, "m")?;
        positive("timing_spacing", self.timing_spacing, "m")?;
        if !(1..=MAX_STEPS).contains(&self.max_steps) {
            return Err(FlightRequestError {
                field: "max_steps",
                message: format!("must be in 1..={MAX_STEPS}, got {}", self.max_steps),
            });
        }
        Ok(())
    }
}

fn positive(field: &'static str, value: f64, unit: &str) -> Result<(), FlightRequestError> {
    if value.is_finite() && value > 0.0 {
        Ok(())
    } else {
        Err(FlightRequestError {
            field,
            message: format!("must be > 0 {unit}, got {value}"),
        })
    }
}

fn non_negative(field: &'static str, value: f64) -> Result<(), FlightRequestError> {
    if value.is_finite() && value >= 0.0 {
        Ok(())
    } else {
        Err(FlightRequestError {
            field,
            message: format!("must be a finite height >= 0 m, got {value}"),
        })
    }
}
