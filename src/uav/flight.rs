//! A simulated flight of the planned curve: the eq. (9) or eq. (10) UAV under the guidance of
//! [`crate::uav::guidance`], integrated by RK4 at a fixed `dt`, and what it shows (cross-track
//! error, turn rate used, collisions of the flown trajectory, reaching the goal).
//!
//! The flight stops when the UAV is within `goal_tolerance` of the goal, when it has passed
//! the end of the curve, or when the step budget `max_steps` is spent: never on the clock.
//!
//! ```
//! use bppt::{BSpline, FlightRequest, Map, Point, World, fly};
//! let map = Map::new(100.0, 60.0, Point::new(5.0, 30.0), Point::new(95.0, 30.0));
//! let line = BSpline::clamped_uniform(vec![map.start, map.goal], 3).unwrap();
//! let flight = fly(&line, &World::new(&map), &FlightRequest::default()).unwrap();
//! assert!(flight.reached_goal && flight.collision_free && flight.timing.feasible);
//! // 90 m at 5 m/s, ending at the goal.
//! assert!((flight.duration_s - 18.0).abs() < 0.01 && flight.final_distance_to_goal < 0.01);
//! ```

use crate::curve::bspline::BSpline;
use crate::geometry::point::{Point, Vec2};
use crate::names::parse_name;
use crate::uav::guidance::{
    DEFAULT_HEADING_GAIN, DEFAULT_LOOKAHEAD_TIME, FollowGains, Tracker, turn_rate_command,
};
use crate::uav::models::{
    AutopilotGains, CourseModel, DEFAULT_BANK_ANGLE_DEG, PathGenerator, Pose,
    bank_limited_turn_rate,
};
use crate::uav::timing::{ArcLengthTable, DEFAULT_TIMING_SPACING, PathTiming, timing_from_table};
use crate::world::collision::World;
use serde::{Deserialize, Serialize};
use std::fmt;
use std::str::FromStr;

/// Default speed `v^c`, m/s: the planner's, so a plan and its flight agree.
pub const DEFAULT_SPEED: f64 = crate::planner::request::DEFAULT_SPEED;

/// Default integration and guidance step, seconds.
pub const DEFAULT_DT: f64 = 0.05;

/// Default distance to the goal that counts as arrival, metres.
pub const DEFAULT_GOAL_TOLERANCE: f64 = 1.0;

/// Default step budget.
pub const DEFAULT_MAX_STEPS: usize = 100_000;

/// The largest step budget accepted (the trajectory keeps every step).
pub const MAX_STEPS: usize = 2_000_000;

/// The largest `dt` accepted, seconds.
pub const MAX_DT: f64 = 1.0;

/// Most arc-length table points a flight may need (`length / timing_spacing`).
pub const MAX_TABLE_POINTS: f64 = 2_000_000.0;

/// Fraction of the domain probed for the start heading where `s'(t0) = 0`.
const START_PROBE: f64 = 1e-6;

/// A last partial step shorter than this share of `dt` is not taken.
const FINAL_STEP_MIN: f64 = 1e-6;

/// The closest-point search reaches this many steps of travel (`v dt`) along the curve.
const TRACKER_REACH_STEPS: f64 = 3.0;

/// Which model flies.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum FlightModel {
    /// Eq. (9): the guidance sends a course command `ψ^c`.
    Eq9,
    /// Eq. (10): the guidance sets the turn rate `u`.
    #[default]
    Eq10,
}

impl FlightModel {
    /// The names accepted on the command line and in requests.
    pub const NAMES: [&'static str; 2] = [FlightModel::Eq9.name(), FlightModel::Eq10.name()];

    /// The name used in requests.
    pub const fn name(self) -> &'static str {
        match self {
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
    /// The constant speed `v^c`, m/s.
    pub speed: f64,
    /// The turn-rate limit `u_max`, rad/s; `None` for a 30° bank at `speed`.
    pub max_turn_rate: Option<f64>,
    /// The integration and guidance step, seconds.
    pub dt: f64,
    /// Which model flies.
    pub model: FlightModel,
    /// The constants `α_*` (eq. 9 uses `α_ψ`).
    pub gains: AutopilotGains,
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
            speed: DEFAULT_SPEED,
            max_turn_rate: None,
            dt: DEFAULT_DT,
            model: FlightModel::default(),
            gains: AutopilotGains::DEFAULT,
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
}

impl fmt::Display for FlightError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            FlightError::Request(e) => e.fmt(f),
            FlightError::Curve(m) => write!(f, "curve {m}"),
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
    /// The turn-rate limit in force: `max_turn_rate`, or `g tan(30°) / v`.
    pub fn turn_rate_limit(&self) -> f64 {
        self.max_turn_rate.unwrap_or_else(|| {
            bank_limited_turn_rate(self.speed, DEFAULT_BANK_ANGLE_DEG.to_radians())
        })
    }

    /// Checks every parameter.
    pub fn validate(&self) -> Result<(), FlightRequestError> {
        positive("speed", self.speed, "m/s")?;
        if let Some(u) = self.max_turn_rate {
            positive("max_turn_rate", u, "rad/s")?;
        }
        positive("dt", self.dt, "s")?;
        if self.dt > MAX_DT {
            return Err(FlightRequestError {
                field: "dt",
                message: format!("must be at most {MAX_DT} s, got {}", self.dt),
            });
        }
        let g = &self.gains;
        positive("gains.alpha_psi", g.alpha_psi, "1/s")?;
        positive("gains.alpha_v", g.alpha_v, "1/s")?;
        positive("gains.alpha_h", g.alpha_h, "1/s²")?;
        positive("gains.alpha_h_dot", g.alpha_h_dot, "1/s")?;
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

/// How a flight ended.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum FlightEnd {
    /// Within `goal_tolerance` of the goal.
    ReachedGoal,
    /// Past the end of the curve without coming within `goal_tolerance` of the goal.
    PassedGoal,
    /// The step budget ran out.
    StepBudget,
}

/// One step of a flown trajectory. Serializes as `[t, x, y, psi, u]`, the JSON contract.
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
}

impl Serialize for TrajectorySample {
    fn serialize<S: serde::Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        self.to_array().serialize(s)
    }
}

/// A flown trajectory and what it shows.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Flight {
    /// The model that flew.
    pub model: FlightModel,
    /// The speed, m/s.
    pub speed: f64,
    /// The turn-rate limit `u_max` in force, rad/s.
    pub turn_rate_limit: f64,
    /// The step, seconds.
    pub dt: f64,
    /// Every step, serialized as `[t, x, y, ψ, u]` rows.
    pub trajectory: Vec<TrajectorySample>,
    /// Flight time, seconds.
    pub duration_s: f64,
    /// Largest `|e|`, the distance to the tracked closest point, metres.
    pub max_cross_track: f64,
    /// Root mean square of `e` over the trajectory samples, metres.
    pub rms_cross_track: f64,
    /// Largest `|u|` used, rad/s.
    pub max_turn_rate: f64,
    /// Every segment between consecutive trajectory points is clear of obstacles.
    pub collision_free: bool,
    /// The time of the first segment that is not, seconds.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub collision_at: Option<f64>,
    /// The flight ended within `goal_tolerance` of the goal.
    pub reached_goal: bool,
    /// How it ended.
    pub end: FlightEnd,
    /// Distance from the last position to the goal, metres.
    pub final_distance_to_goal: f64,
    /// The curve's constant-speed timing law and the feasibility check `|κ| <= u_max / v`.
    pub timing: PathTiming,
}

/// Flies `spline` from its start, heading along its tangent, through `world`.
pub fn fly(
    spline: &BSpline,
    world: &World,
    request: &FlightRequest,
) -> Result<Flight, FlightError> {
    request.validate()?;
    validate_curve(spline, request.timing_spacing)?;
    let (t0, t1) = spline.domain();
    let start = spline.eval(t0);
    let tangent = spline.derivative().eval(t0);
    // A curve that starts at rest (repeated first control points) heads towards its next point.
    let dir = if tangent.length() > 0.0 {
        tangent
    } else {
        spline.eval(t0 + START_PROBE * (t1 - t0)) - start
    };
    Ok(fly_checked(
        spline,
        world,
        request,
        Pose::new(start.x, start.y, dir.y.atan2(dir.x)),
    ))
}

/// Flies `spline` from the pose `start` (which need not be on the curve).
pub fn fly_from(
    spline: &BSpline,
    world: &World,
    request: &FlightRequest,
    start: Pose,
) -> Result<Flight, FlightError> {
    request.validate()?;
    validate_curve(spline, request.timing_spacing)?;
    if !(start.x.is_finite() && start.y.is_finite() && start.psi.is_finite()) {
        return Err(FlightError::Curve(format!(
            "start pose must be finite, got {start:?}"
        )));
    }
    Ok(fly_checked(spline, world, request, start))
}

/// The flight, request and curve already validated.
fn fly_checked(spline: &BSpline, world: &World, request: &FlightRequest, start: Pose) -> Flight {
    let d = spline.derivatives();
    let table = ArcLengthTable::new(spline, &d.d1, request.timing_spacing);
    let timing = timing_from_table(spline, &d, &table, request.speed, request.turn_rate_limit());
    let mut tracker = Tracker::new(spline, &d, &table);
    let mut sim = Simulation::new(request, start);
    let goal = spline.eval(spline.domain().1);
    let end = sim.run(&mut tracker, goal, table.length);
    sim.finish(world, goal, end, timing)
}

/// Rejects curves too short or too long to time and fly.
fn validate_curve(spline: &BSpline, spacing: f64) -> Result<(), FlightError> {
    // Degree, knots and control points are the spline's own invariants (`BSpline::new`).
    let bad = |m: String| Err(FlightError::Curve(m));
    let (t0, t1) = spline.domain();
    let length = if t1 > t0 { spline.length() } else { 0.0 };
    if length.is_nan() || length <= 0.0 {
        return bad(format!("must have a positive length, got {length} m"));
    }
    if length / spacing > MAX_TABLE_POINTS {
        return bad(format!(
            "of {length} m needs more than {MAX_TABLE_POINTS} table points at timing_spacing {spacing} m"
        ));
    }
    Ok(())
}

/// The state of a flight in progress.
struct Simulation<'r> {
    request: &'r FlightRequest,
    gains: FollowGains,
    pose: Pose,
    time: f64,
    trajectory: Vec<TrajectorySample>,
    cross_track: Vec<f64>,
}

impl<'r> Simulation<'r> {
    fn new(request: &'r FlightRequest, start: Pose) -> Self {
        let gains = FollowGains {
            lookahead: request.lookahead_time * request.speed,
            heading_gain: request.heading_gain,
            max_turn_rate: request.turn_rate_limit(),
        };
        Simulation {
            request,
            gains,
            pose: start,
            time: 0.0,
            trajectory: Vec::new(),
            cross_track: Vec::new(),
        }
    }

    /// Steps until the goal, the end of the curve, or the budget.
    fn run(&mut self, tracker: &mut Tracker, goal: Point, length: f64) -> FlightEnd {
        let req = self.request;
        let travel = req.speed * req.dt;
        let reach = travel * TRACKER_REACH_STEPS;
        let mut steps = 0;
        loop {
            let mut cp = tracker.project(self.pose.position(), reach);
            if req.feed_forward_ahead {
                // The held command acts over the whole step: feed forward the curvature at its
                // middle, not at its start.
                cp.curvature = tracker.curvature_at(cp.s + 0.5 * travel);
            }
            let u = turn_rate_command(&cp, self.pose.psi, req.speed, &self.gains);
            let (rate, next) = self.advance(u);
            self.trajectory.push(TrajectorySample {
                t: self.time,
                x: self.pose.x,
                y: self.pose.y,
                psi: self.pose.psi,
                u: rate,
            });
            self.cross_track.push(cp.cross_track);
            let to_goal = self.pose.position().distance(goal);
            let near_end = length - cp.s <= req.goal_tolerance + travel;
            if near_end
                && to_goal <= req.goal_tolerance + travel
                && past_end(next, goal, cp.heading)
            {
                // The goal lies within this step: fly the part of it that ends abreast of the
                // goal, so the trajectory ends there and not up to a step short.
                let ahead = (goal - self.pose.position())
                    .dot(Vec2::new(cp.heading.cos(), cp.heading.sin()));
                let tau = (ahead / req.speed).clamp(0.0, req.dt);
                if tau > FINAL_STEP_MIN * req.dt {
                    self.pose = self.advance_by(u, tau);
                    self.time += tau;
                    self.trajectory.push(TrajectorySample {
                        t: self.time,
                        x: self.pose.x,
                        y: self.pose.y,
                        psi: self.pose.psi,
                        u: rate,
                    });
                    self.cross_track
                        .push(tracker.project(self.pose.position(), reach).cross_track);
                }
                let to_goal = self.pose.position().distance(goal);
                return if to_goal <= req.goal_tolerance {
                    FlightEnd::ReachedGoal
                } else {
                    FlightEnd::PassedGoal
                };
            }
            if near_end && to_goal <= req.goal_tolerance && cp.s >= length {
                return FlightEnd::ReachedGoal;
            }
            if cp.s >= length
                && to_goal > req.goal_tolerance
                && past_end(self.pose, goal, cp.heading)
            {
                return FlightEnd::PassedGoal;
            }
            if steps == req.max_steps {
                return FlightEnd::StepBudget;
            }
            self.pose = next;
            steps += 1;
            // From the step count, not summed: no drift over long flights.
            self.time = steps as f64 * req.dt;
        }
    }

    /// The pose `tau` seconds later under the command `u` (the last, partial step).
    fn advance_by(&self, u: f64, tau: f64) -> Pose {
        let partial = FlightRequest {
            dt: tau,
            ..self.request.clone()
        };
        Simulation {
            request: &partial,
            gains: self.gains,
            pose: self.pose,
            time: self.time,
            trajectory: Vec::new(),
            cross_track: Vec::new(),
        }
        .advance(u)
        .1
    }

    /// The turn rate applied now and the pose one step later, for the chosen model.
    fn advance(&self, u: f64) -> (f64, Pose) {
        let req = self.request;
        match req.model {
            FlightModel::Eq10 => (
                u,
                PathGenerator { speed: req.speed }.step(self.pose, u, req.dt),
            ),
            FlightModel::Eq9 => {
                // Eq. (9): the course command that turns the heading by u dt over the step,
                // ψ^c = ψ + u dt / (1 - e^(-α_ψ dt)). The rate α_ψ (ψ^c - ψ) is largest at the
                // start of the step and decays, so clipping it there to u_max bounds |ψ'|.
                let m = CourseModel {
                    speed: req.speed,
                    alpha_psi: req.gains.alpha_psi,
                };
                let lead = u * req.dt / -(-m.alpha_psi * req.dt).exp_m1();
                let limit = self.gains.max_turn_rate / m.alpha_psi;
                let course = self.pose.psi + lead.clamp(-limit, limit);
                (
                    m.turn_rate(self.pose.psi, course),
                    m.step(self.pose, course, req.dt),
                )
            }
        }
    }

    fn finish(self, world: &World, goal: Point, end: FlightEnd, timing: PathTiming) -> Flight {
        let n = self.cross_track.len() as f64;
        let collision_at = self
            .trajectory
            .windows(2)
            .find(|w| !world.segment_free(w[0].position(), w[1].position()))
            .map(|w| w[0].t);
        let collision_at = collision_at.or_else(|| {
            (self.trajectory.len() == 1 && !world.point_free(self.trajectory[0].position()))
                .then_some(0.0)
        });
        Flight {
            model: self.request.model,
            speed: self.request.speed,
            turn_rate_limit: self.gains.max_turn_rate,
            dt: self.request.dt,
            duration_s: self.time,
            max_cross_track: self.cross_track.iter().map(|e| e.abs()).fold(0.0, f64::max),
            rms_cross_track: (self.cross_track.iter().map(|e| e * e).sum::<f64>() / n).sqrt(),
            max_turn_rate: self
                .trajectory
                .iter()
                .map(|s| s.u.abs())
                .fold(0.0, f64::max),
            collision_free: collision_at.is_none(),
            collision_at,
            reached_goal: end == FlightEnd::ReachedGoal,
            end,
            final_distance_to_goal: self.pose.position().distance(goal),
            trajectory: self.trajectory,
            timing,
        }
    }
}

/// The vehicle is beyond the goal along the curve's final heading.
fn past_end(pose: Pose, goal: Point, heading: f64) -> bool {
    let d = pose.position() - goal;
    d.x * heading.cos() + d.y * heading.sin() > 0.0
}

#[cfg(test)]
mod tests;
