//! A simulated flight of the planned curve: the eq. (8), (9) or (10) UAV under the guidance of
//! [`crate::uav::guidance`], integrated by RK4 at a fixed `dt`, and what it shows (cross-track
//! error, turn rate used, collisions of the flown trajectory, reaching the goal); a plan with
//! a height profile is flown at `h(s)` and checked in 3D ([`fly_over`], [`vertical`]).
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
//! // 90 m at the default 5 m/s (the planner's), ending at the goal (a last, partial step).
//! assert!((flight.duration_s - 18.0).abs() < 0.01 && flight.final_distance_to_goal < 0.01);
//! ```

use crate::curve::bspline::BSpline;
use crate::geometry::point::{Point, Vec2};
use crate::uav::flight_curve::FlightCurve;
use crate::uav::guidance::{FollowGains, Tracker, turn_rate_command};
use crate::uav::models::{
    AutopilotCommand, CourseModel, PathGenerator, Pose, SixState, SixStateModel,
};
use crate::uav::timing::{timing_along, timing_of};
use crate::vehicle::profile::SpeedProfile;
use crate::world::collision::World;
use vertical::{Boxes, HeightTrack};

mod report;
mod request;
mod sample;
pub mod vertical;
pub use report::{Flight, FlightEnd};
pub use request::*;
pub use sample::{SpeedHeight, TrajectorySample};

/// Fraction of the domain probed for the start heading where `s'(t0) = 0`.
const START_PROBE: f64 = 1e-6;

/// A last partial step shorter than this share of `dt` is not taken.
const FINAL_STEP_MIN: f64 = 1e-6;

/// The closest-point search reaches this many steps of travel (`v dt`) along the curve.
const TRACKER_REACH_STEPS: f64 = 3.0;

/// Gain of the along-track correction of a profiled flight, 1/s: the commanded speed is the
/// profile's at the step's middle plus this times how far the UAV lags the profile's
/// position, so the flight keeps the profile's schedule without a drift.
pub const ALONG_TRACK_GAIN: f64 = 1.0;

/// Flies `spline` from its start, heading along its tangent, through `world`, at the
/// request's constant speed.
pub fn fly(
    spline: &BSpline,
    world: &World,
    request: &FlightRequest,
) -> Result<Flight, FlightError> {
    fly_profiled(spline, world, request, None)
}

/// How far, relative to the curve's length, the length a speed profile was built over may be
/// from the flight's: both are Gauss–Legendre sums of the same curve, but the profile's over
/// its stretches, which split the spans where the curve turns, and the flight's over whole
/// spans. Near a cusp (the paper's method as printed can double back) `|s'|` has a kink the
/// whole-span rule integrates to about 3e-6 only (1.4 mm in 483 m, seen on paper area 1);
/// another curve differs by far more.
pub const PROFILE_LENGTH_TOLERANCE: f64 = 1e-4;

/// [`fly`] with the speed commanded along the curve by `profile` (eq. (8)'s `v^c`, and the
/// speed of eqs. (9) and (10), varying in time): the profile's speed at each step's middle
/// plus [`ALONG_TRACK_GAIN`] times the UAV's lag behind the profile's position. The profile
/// must be of this curve: its length within [`PROFILE_LENGTH_TOLERANCE`] of the curve's.
pub fn fly_profiled(
    spline: &BSpline,
    world: &World,
    request: &FlightRequest,
    profile: Option<&SpeedProfile>,
) -> Result<Flight, FlightError> {
    fly_along(spline, Obstacles::Flat(world), request, profile)
}

/// [`fly_profiled`] of a plan with a height profile `h(s)` (issue 28): eq. (8)'s height loop
/// is commanded by `h(s)` at the vehicle's progress along the curve, with the feed-forward
/// that makes `h(s)` a solution of the loop ([`HeightTrack::command`]); eqs. (9) and (10),
/// which hold no height of their own, carry a kinematic vertical channel at `h(s)`. The
/// flight starts at `h(0)` (eq. (8): unless `initial_altitude` is given; `altitude` is not
/// used) and its trajectory is checked in 3D against every box of `boxes`.
pub fn fly_over(
    spline: &BSpline,
    boxes: &Boxes,
    request: &FlightRequest,
    profile: Option<&SpeedProfile>,
    height: HeightTrack<'_>,
) -> Result<Flight, FlightError> {
    fly_along(spline, Obstacles::Boxes(boxes, height), request, profile)
}

/// What a flight is checked against: the obstacles at the flight altitude, or every box in
/// 3D with the height profile flown.
#[derive(Clone, Copy)]
enum Obstacles<'a> {
    Flat(&'a World),
    Boxes(&'a Boxes, HeightTrack<'a>),
}

impl Obstacles<'_> {
    fn track(&self) -> Option<HeightTrack<'_>> {
        match self {
            Obstacles::Flat(_) => None,
            Obstacles::Boxes(_, t) => Some(*t),
        }
    }
}

fn fly_along(
    spline: &BSpline,
    world: Obstacles<'_>,
    request: &FlightRequest,
    profile: Option<&SpeedProfile>,
) -> Result<Flight, FlightError> {
    // A profile held at one speed (eq. (10) as printed) is the constant-speed flight.
    let profile = profile.filter(|p| p.limits().min_speed < p.limits().max_speed);
    request.validate()?;
    validate_curve(spline, request.timing_spacing)?;
    let curve = FlightCurve::new(spline, request.timing_spacing);
    if let Some(p) = profile
        && (p.length() - curve.length()).abs() > PROFILE_LENGTH_TOLERANCE * curve.length().max(1.0)
    {
        return Err(FlightError::Curve(format!(
            "of {} m is not the {} m curve of the speed profile",
            curve.length(),
            p.length()
        )));
    }
    let (t0, t1) = spline.domain();
    let start = spline.eval(t0);
    let tangent = curve.d1(t0);
    // A curve that starts at rest (repeated first control points) heads towards its next point.
    let dir = if tangent.length() > 0.0 {
        tangent
    } else {
        spline.eval(t0 + START_PROBE * (t1 - t0)) - start
    };
    within_budget(
        fly_checked(
            &curve,
            world,
            request,
            Pose::new(start.x, start.y, dir.y.atan2(dir.x)),
            profile,
        ),
        request,
    )
}

/// The flight, or the error of one that stopped on its step budget.
fn within_budget(flight: Flight, request: &FlightRequest) -> Result<Flight, FlightError> {
    if flight.end == FlightEnd::StepBudget {
        Err(FlightError::Budget {
            steps: request.max_steps,
            dt: request.dt,
        })
    } else {
        Ok(flight)
    }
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
    let curve = FlightCurve::new(spline, request.timing_spacing);
    within_budget(
        fly_checked(&curve, Obstacles::Flat(world), request, start, None),
        request,
    )
}

/// The flight of a curve prepared once (request and curve already validated).
fn fly_checked(
    curve: &FlightCurve,
    world: Obstacles<'_>,
    request: &FlightRequest,
    start: Pose,
    profile: Option<&SpeedProfile>,
) -> Flight {
    let timing = match profile {
        Some(p) => timing_along(curve, p, request.turn_rate_limit()),
        None => timing_of(curve, request.speed, request.turn_rate_limit()),
    };
    let mut tracker = Tracker::new(curve);
    let altitude = match world {
        Obstacles::Flat(w) => w.altitude(),
        Obstacles::Boxes(..) => None,
    };
    let mut sim = Simulation::new(request, start, altitude, profile, world.track());
    let goal = curve.point(curve.spline().domain().1);
    let end = sim.run(curve, &mut tracker, goal);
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
    /// The speed law, when the speed is not the request's constant one.
    profile: Option<&'r SpeedProfile>,
    /// The speed commanded over the current step, m/s, and its feed-forward acceleration.
    command: (f64, f64),
    gains: FollowGains,
    /// The full state; eqs. (9) and (10) keep `v = v^c` and `h = h^c` in it.
    state: SixState,
    /// The commanded height `h^c` (over the current step, when it follows `height`).
    altitude: f64,
    /// The height profile flown, when there is one.
    height: Option<HeightTrack<'r>>,
    time: f64,
    trajectory: Vec<TrajectorySample>,
    cross_track: Vec<f64>,
    /// With a height profile: `h(s)` at each trajectory sample's closest point.
    height_ref: Vec<f64>,
}

impl<'r> Simulation<'r> {
    fn new(
        request: &'r FlightRequest,
        start: Pose,
        map_altitude: Option<f64>,
        profile: Option<&'r SpeedProfile>,
        height: Option<HeightTrack<'r>>,
    ) -> Self {
        let gains = FollowGains {
            lookahead: request.lookahead_time * request.speed,
            heading_gain: request.heading_gain,
            max_turn_rate: request.turn_rate_limit(),
        };
        // A flight of a height profile starts on it, at h(0).
        let altitude = height.map_or(request.commanded_altitude(map_altitude), |t| {
            t.spline.eval(0.0)
        });
        let (mut v, mut h) = match request.model {
            FlightModel::Eq8 => request.initial_speed_height(altitude),
            FlightModel::Eq9 | FlightModel::Eq10 => (request.speed, altitude),
        };
        if height.is_some() && request.initial_altitude.is_none() {
            h = altitude;
        }
        if let Some(p) = profile {
            // A profiled flight starts at the profile's speed unless told otherwise.
            v = match request.model {
                FlightModel::Eq8 => request.initial_speed.unwrap_or(p.speed_at(0.0)),
                _ => p.speed_at(0.0),
            };
        }
        let state = SixState {
            x: start.x,
            y: start.y,
            psi: start.psi,
            v,
            h,
            h_dot: 0.0,
        };
        Simulation {
            request,
            profile,
            command: (v, 0.0),
            gains,
            state,
            altitude,
            height,
            time: 0.0,
            trajectory: Vec::new(),
            cross_track: Vec::new(),
            height_ref: Vec::new(),
        }
    }

    /// Steps until the goal, the end of the curve, or the budget.
    fn run(&mut self, curve: &FlightCurve, tracker: &mut Tracker, goal: Point) -> FlightEnd {
        let req = self.request;
        let length = curve.length();
        let cruise = self.profile.map_or(req.speed, |p| p.limits().max_speed);
        let travel = cruise * req.dt;
        // An eq. (8) flight may start faster than v^c: the search reaches the faster step.
        let reach = travel.max(self.state.v * req.dt) * TRACKER_REACH_STEPS;
        let mut steps = 0;
        loop {
            let pose = self.state.pose();
            let mut cp = tracker.project(pose.position(), reach);
            if req.feed_forward_ahead {
                // The held command acts over the whole step: feed forward the curvature at its
                // middle, not at its start.
                cp.curvature = curve.curvature_at_arc(cp.s + 0.5 * travel);
            }
            self.command = self.speed_command(cp.s);
            // Eqs. (9) and (10) fly at v = v^c; eq. (8) feeds forward its own speed.
            let v_now = match req.model {
                FlightModel::Eq8 => self.state.v,
                _ => self.command.0,
            };
            let u = turn_rate_command(&cp, pose.psi, v_now, &self.gains);
            self.follow_height(cp.s, v_now);
            let (rate, next) = self.advance(u);
            self.trajectory.push(TrajectorySample {
                t: self.time,
                x: pose.x,
                y: pose.y,
                psi: pose.psi,
                u: rate,
                speed_height: self.speed_height(v_now),
            });
            self.cross_track.push(cp.cross_track);
            let to_goal = pose.position().distance(goal);
            let near_end = length - cp.s <= req.goal_tolerance + travel;
            if near_end
                && to_goal <= req.goal_tolerance + travel
                && past_end(next.pose(), goal, cp.heading)
            {
                // The goal lies within this step: fly the part of it that ends abreast of the
                // goal, so the trajectory ends there and not up to a step short.
                let ahead =
                    (goal - pose.position()).dot(Vec2::new(cp.heading.cos(), cp.heading.sin()));
                let tau = (ahead / v_now.max(f64::MIN_POSITIVE)).clamp(0.0, req.dt);
                if tau > FINAL_STEP_MIN * req.dt {
                    self.state = self.advance_by(u, tau);
                    self.time += tau;
                    let p = self.state.pose();
                    let end = tracker.project(p.position(), reach);
                    self.carry_height(end.s);
                    self.trajectory.push(TrajectorySample {
                        t: self.time,
                        x: p.x,
                        y: p.y,
                        psi: p.psi,
                        u: rate,
                        speed_height: self.speed_height(v_now),
                    });
                    self.cross_track.push(end.cross_track);
                }
                let to_goal = self.state.pose().position().distance(goal);
                return if to_goal <= req.goal_tolerance {
                    FlightEnd::ReachedGoal
                } else {
                    FlightEnd::PassedGoal
                };
            }
            if near_end && to_goal <= req.goal_tolerance && cp.s >= length {
                return FlightEnd::ReachedGoal;
            }
            if cp.s >= length && to_goal > req.goal_tolerance && past_end(pose, goal, cp.heading) {
                return FlightEnd::PassedGoal;
            }
            if steps == req.max_steps {
                return FlightEnd::StepBudget;
            }
            self.state = next;
            steps += 1;
            // From the step count, not summed: no drift over long flights.
            self.time = steps as f64 * req.dt;
        }
    }

    /// The state `tau` seconds later under the command `u` (the last, partial step).
    fn advance_by(&self, u: f64, tau: f64) -> SixState {
        let partial = FlightRequest {
            dt: tau,
            ..self.request.clone()
        };
        Simulation {
            request: &partial,
            profile: self.profile,
            command: self.command,
            gains: self.gains,
            state: self.state,
            altitude: self.altitude,
            height: self.height,
            time: self.time,
            trajectory: Vec::new(),
            cross_track: Vec::new(),
            height_ref: Vec::new(),
        }
        .advance(u)
        .1
    }

    /// The turn rate applied now and the state one step later, for the chosen model.
    fn advance(&self, u: f64) -> (f64, SixState) {
        let req = self.request;
        let pose = self.state.pose();
        let with_pose = |p: Pose| SixState {
            x: p.x,
            y: p.y,
            psi: p.psi,
            ..self.state
        };
        match req.model {
            FlightModel::Eq10 => (
                u,
                with_pose(
                    PathGenerator {
                        speed: self.command.0,
                    }
                    .step(pose, u, req.dt),
                ),
            ),
            FlightModel::Eq9 => {
                let m = CourseModel {
                    speed: self.command.0,
                    alpha_psi: req.gains.alpha_psi,
                };
                let course = self.course_command(u);
                (
                    m.turn_rate(pose.psi, course),
                    with_pose(m.step(pose, course, req.dt)),
                )
            }
            FlightModel::Eq8 => {
                // Eq. (8): the same course command; the autopilot holds v^c and h^c.
                let command = AutopilotCommand {
                    course: self.course_command(u),
                    speed: self.eq8_speed(),
                    height: self.altitude,
                };
                let m = SixStateModel { gains: req.gains };
                (
                    req.gains.alpha_psi * (command.course - pose.psi),
                    m.step(self.state, command, req.dt),
                )
            }
        }
    }

    /// Eq. (8)'s `v^c` over the step: the speed loop lags by `1 / α_v`, so the command leads
    /// by the profile's acceleration; held within `[0, v_max]`, the first-order loop never
    /// overshoots the cruise speed.
    fn eq8_speed(&self) -> f64 {
        let (v, a) = self.command;
        match self.profile {
            Some(p) => (v + a / self.request.gains.alpha_v).clamp(0.0, p.limits().max_speed),
            None => v,
        }
    }

    /// The speed `v^c` commanded over the step from now, when the UAV is `s` metres along the
    /// curve, and the acceleration fed forward: the request's constant speed, or the profile's
    /// at the step's middle corrected by the lag behind the profile's position.
    fn speed_command(&self, s: f64) -> (f64, f64) {
        let Some(p) = self.profile else {
            return (self.request.speed, 0.0);
        };
        let (s_ref, v_ref, a_ref) = p.state_at_time(self.time + 0.5 * self.request.dt);
        let mut v = (v_ref + ALONG_TRACK_GAIN * (s_ref - s)).clamp(0.0, p.limits().max_speed);
        if self.height.is_some() {
            // Catching up the schedule no faster than the profile where the UAV is (at the
            // step's end): there the profile's speed is capped by the proven climb and
            // descent, so h'(s) v keeps within them; never below the schedule's own speed.
            let there = (s + v_ref * self.request.dt).clamp(0.0, p.length());
            v = v.min(p.speed_at(there).max(v_ref));
        }
        (v, a_ref)
    }

    /// With a height profile, the UAV `s` metres along the curve at `v` m/s: eq. (8)'s `h^c`
    /// over the next step (the reference at the step's middle, with its feed-forward), or the
    /// kinematic channel's height `h(s)` now.
    fn follow_height(&mut self, s: f64, v: f64) {
        let Some(track) = self.height else {
            return;
        };
        if self.request.model == FlightModel::Eq8 {
            // The reference at the step's middle, as the vehicle moves: its own acceleration
            // (the speed loop's), not the profile's, which it may differ from while it lags.
            let (g, dt) = (&self.request.gains, self.request.dt);
            let a = g.alpha_v * (self.eq8_speed() - v);
            let mid = s + 0.5 * v * dt + 0.125 * a * dt * dt;
            self.altitude = track.command(g, mid, v + 0.5 * a * dt, a);
        }
        self.carry_height(s);
    }

    /// The reference `h(s)` of the sample about to be written, which the kinematic channel of
    /// eqs. (9) and (10) flies.
    fn carry_height(&mut self, s: f64) {
        let Some(track) = self.height else {
            return;
        };
        let h = track.spline.eval(s);
        if self.request.model != FlightModel::Eq8 {
            self.state.h = h;
        }
        self.height_ref.push(h);
    }

    /// The speed and height a trajectory row carries: eq. (8)'s state, or a profiled flight's
    /// (or a height profile's) speed `v` at the height flown.
    fn speed_height(&self, v: f64) -> Option<SpeedHeight> {
        match (
            self.request.model,
            self.profile.is_some() || self.height.is_some(),
        ) {
            (FlightModel::Eq8, _) => Some(SpeedHeight {
                v: self.state.v,
                h: self.state.h,
            }),
            (_, true) => Some(SpeedHeight { v, h: self.state.h }),
            _ => None,
        }
    }

    /// Eqs. (8) and (9): the course command that turns the heading by `u dt` over the step,
    /// `ψ^c = ψ + u dt / (1 - e^(-α_ψ dt))`. The rate `α_ψ (ψ^c - ψ)` is largest at the start
    /// of the step and decays, so clipping it there to `u_max` bounds `|ψ'|`.
    fn course_command(&self, u: f64) -> f64 {
        let (alpha, dt) = (self.request.gains.alpha_psi, self.request.dt);
        let lead = u * dt / -(-alpha * dt).exp_m1();
        let limit = self.gains.max_turn_rate / alpha;
        self.state.psi + lead.clamp(-limit, limit)
    }
}

/// The vehicle is beyond the goal along the curve's final heading.
fn past_end(pose: Pose, goal: Point, heading: f64) -> bool {
    let d = pose.position() - goal;
    d.x * heading.cos() + d.y * heading.sin() > 0.0
}

#[cfg(test)]
mod tests;
