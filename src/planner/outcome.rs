//! How a run ended and what it reports: the status, the numbers, the plan, and the errors
//! that stop a run before it starts.

use crate::curve::bspline::BSpline;
use crate::error::RequestError;
use crate::geometry::point::Point;
use crate::planner::trace::Trace;
use crate::vehicle::profile::SpeedProfile;
use crate::world::map::MapError;
use serde::{Deserialize, Serialize};
use std::fmt;

/// Why [`plan`] could not run at all (a run that finds no path is not an error).
#[derive(Clone, Debug, PartialEq)]
pub enum PlanError {
    /// The map is invalid.
    Map(MapError),
    /// A parameter is out of range.
    Request(RequestError),
}

impl fmt::Display for PlanError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            PlanError::Map(e) => e.fmt(f),
            PlanError::Request(e) => e.fmt(f),
        }
    }
}

impl std::error::Error for PlanError {}

impl From<MapError> for PlanError {
    fn from(e: MapError) -> Self {
        PlanError::Map(e)
    }
}

impl From<RequestError> for PlanError {
    fn from(e: RequestError) -> Self {
        PlanError::Request(e)
    }
}

/// How a run ended (Steps 2 and 9).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Status {
    /// A curve was found.
    Found,
    /// No curve was found with these settings.
    NoPath,
    /// The start is inside an obstacle (Step 2).
    InvalidStart,
    /// The goal is inside an obstacle (Step 2).
    InvalidGoal,
    /// A clear path exists, but the vehicle cannot turn tightly enough to fly it at this
    /// speed (certified mode): `reason` says where and how tight, `stats.flyable_speed` how
    /// fast it can go, and `spline` is the curve it can fly at that speed.
    NotFlyable,
}

impl Status {
    /// The status name of the JSON contract.
    pub const fn name(self) -> &'static str {
        match self {
            Status::Found => "found",
            Status::NoPath => "no_path",
            Status::InvalidStart => "invalid_start",
            Status::InvalidGoal => "invalid_goal",
            Status::NotFlyable => "not_flyable",
        }
    }
}

/// The numbers of a run.
#[derive(Clone, Debug, Default, PartialEq, Serialize)]
pub struct Stats {
    /// Positions drawn (Step 3), sub-area ones included.
    pub samples: usize,
    /// Of those, the ones clear of obstacles (Step 4).
    pub free_samples: usize,
    /// Positions the selection took into the first chain (Step 5), start and goal excluded.
    pub selected: usize,
    /// Control points of the final curve that are sampled positions or start and goal.
    pub positions_used: usize,
    /// Fit-and-check rounds (Steps 6 to 8).
    pub iterations: usize,
    /// Control points removed over all rounds (Step 8).
    pub removed: usize,
    /// Points checked along the final curve at spacing `Δ` (Step 7).
    pub check_points: usize,
    /// Arc length of the final curve, metres (0 without one).
    pub length: f64,
    /// Largest curvature `|κ|` along the final curve, 1/m: a proven upper bound, rounding
    /// included, within 0.1 % (and 1e-6 1/m) of the curvature's maximum, or the vehicle's
    /// limit where the curve is proven within it (0 for a straight curve: bounds under
    /// 1e-12 1/m are its rounding).
    pub max_curvature: f64,
    /// The final curve is clear everywhere, to 1 mm, not only at the check points.
    pub continuous_clear: bool,
    /// Where the final curve first enters an obstacle between check points.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub corner_cut_at: Option<Point>,
    /// Roadmap edges whose segment test ran (certified mode).
    pub roadmap_edges: usize,
    /// Corners the certified fit had to make sharp.
    pub sharp_corners: usize,
    /// The margin the certified search asked of its roadmap (the request's, or less where
    /// the map is narrower): a setting of the search, not a distance the curve keeps (the
    /// fitted curve may pass closer; see [`Stats::clearance_kept`]). 0 in the other modes.
    pub margin_used: f64,
    /// The least distance from the final curve to an obstacle footprint that blocks the
    /// flight altitude, metres: proven by Bézier subdivision of the curve, never above the
    /// true distance and within 1 mm of it
    /// ([`crate::world::clearance::least_clearance`]). `None` without a curve or without
    /// such obstacles.
    pub clearance_kept: Option<f64>,
    /// The vehicle's curvature bound at cruise speed, `max_turn_rate / speed`, 1/m (a vehicle
    /// that may slow flies tighter corners slower, down to its least turn radius).
    pub curvature_bound: f64,
    /// The curve is clear everywhere, smooth, within the tightest curvature the vehicle can
    /// fly, and its speed profile keeps every limit (never below the least speed).
    pub flyable: bool,
    /// The flight time of the speed profile, seconds (`None` without a curve, or where no
    /// profile keeps the limits).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub flight_time_s: Option<f64>,
    /// The least speed of the profile, m/s.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub min_profile_speed: Option<f64>,
    /// When the plan is too tight for the speed: about the highest speed, m/s, at which it can
    /// be flown with the same turn rate, in tenths of a m/s (the returned curve is for it),
    /// found for the roadmap's polygon and for the heading search.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub flyable_speed: Option<f64>,
    /// When the plan is too tight for the speed: where.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub tight_at: Option<Point>,
    /// Positions in the certified roadmap (free samples, densification, obstacle corners; a
    /// corner is checked for clearance only when the search first meets it).
    pub roadmap_nodes: usize,
    /// Densification rounds the certified mode needed (0: the first roadmap had a path).
    pub densify_rounds: usize,
    /// Poses the heading search (Hybrid A*, [`crate::planner::certified::heading`]) expanded because the
    /// roadmap's polygon could not be flown, over all its tries, those that found no curve
    /// included (0 when it was not needed).
    pub heading_expansions: usize,
}

/// The result of a run.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Plan {
    /// How it ended.
    pub status: Status,
    /// Why it did not find a path, and what to try, in words.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub reason: Option<String>,
    /// The final curve (`None` unless found or not flyable at the requested speed).
    pub spline: Option<BSpline>,
    /// The time-optimal speed along the curve for the request's vehicle (`None` without a
    /// curve, or where no profile keeps the vehicle's limits: `reason` says why).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub profile: Option<SpeedProfile>,
    /// The height profile along the curve, where the plan flies over buildings (`None`: it
    /// flies at the map's altitude throughout, round every building that blocks it).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub height: Option<crate::planner::height::HeightPlan>,
    /// The numbers.
    pub stats: Stats,
    /// The trace, when asked for.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub trace: Option<Trace>,
}

/// A plan as the front ends report it (`bppt plan --json`, the page's `plan`): the status, the
/// reason, the curve, and the numbers with the plan time `plan_ms` among them. Each front end
/// adds its own rest (the command line the request and the trace; the page the trace as typed
/// arrays).
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct PlanReport<'a> {
    /// How it ended.
    pub status: Status,
    /// Why, in words, when the plan says.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub reason: Option<&'a str>,
    /// The final curve.
    pub spline: Option<&'a BSpline>,
    /// The speed along it.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub profile: Option<&'a SpeedProfile>,
    /// The height profile, where it flies over buildings.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub height: Option<&'a crate::planner::height::HeightPlan>,
    /// The numbers and the plan time.
    pub stats: TimedStats<'a>,
}

/// A run's numbers and how long it took.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct TimedStats<'a> {
    /// The numbers.
    #[serde(flatten)]
    pub stats: &'a Stats,
    /// The plan time, milliseconds (measured by the front end: the core reads no clock).
    pub plan_ms: f64,
}

impl Plan {
    /// The report of this plan, planned in `plan_ms` milliseconds.
    pub fn report(&self, plan_ms: f64) -> PlanReport<'_> {
        PlanReport {
            status: self.status,
            reason: self.reason.as_deref(),
            spline: self.spline.as_ref(),
            profile: self.profile.as_ref(),
            height: self.height.as_ref(),
            stats: TimedStats {
                stats: &self.stats,
                plan_ms,
            },
        }
    }
}
