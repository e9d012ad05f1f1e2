//! What a flight shows: how it ended, its trajectory, the cross-track error, the turn rate
//! used, whether it touched anything (in 3D with a height profile) and the speed flown.

use super::vertical::VerticalFlight;
use super::{Obstacles, Simulation, TrajectorySample};
use crate::geometry::point::Point;
use crate::uav::flight::FlightModel;
use crate::uav::timing::PathTiming;
use crate::vehicle::profile::SpeedProfile;
use serde::Serialize;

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
    /// Eq. (8): the commanded height `h^c`, m (`None` where it follows a height profile).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub altitude: Option<f64>,
    /// Every step, serialized as `[t, x, y, ψ, u]` rows (`[t, x, y, ψ, u, v, h]` for eq. 8).
    pub trajectory: Vec<TrajectorySample>,
    /// Flight time, seconds.
    pub duration_s: f64,
    /// Largest `|e|`, the distance to the tracked closest point, metres.
    pub max_cross_track: f64,
    /// Root mean square of `e` over the trajectory samples, metres.
    pub rms_cross_track: f64,
    /// Largest `|u|` used, rad/s.
    pub max_turn_rate: f64,
    /// Every segment between consecutive trajectory points is clear of obstacles (of every
    /// box `rect x [0, height]` in 3D, for a flight with a height profile).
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
    /// The flight time of the speed profile flown, seconds (`None`: flown at constant speed).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub profile_duration_s: Option<f64>,
    /// The largest speed flown, m/s.
    pub max_speed_flown: f64,
    /// A flight with a height profile: how closely it flew `h(s)`, and over the roofs.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub vertical: Option<VerticalFlight>,
}

impl Simulation<'_> {
    /// The flight, once it ended.
    pub(super) fn finish(
        self,
        world: Obstacles<'_>,
        goal: Point,
        end: FlightEnd,
        timing: PathTiming,
    ) -> Flight {
        let n = self.cross_track.len() as f64;
        let h = |s: &TrajectorySample| s.speed_height.map_or(self.altitude, |sh| sh.h);
        let hits = |a: &TrajectorySample, b: &TrajectorySample| match world {
            Obstacles::Flat(w) => !w.segment_free(a.position(), b.position()),
            Obstacles::Boxes(boxes, _) => boxes
                .segment_hit(a.position(), h(a), b.position(), h(b))
                .is_some(),
        };
        let collision_at = self
            .trajectory
            .windows(2)
            .find(|w| hits(&w[0], &w[1]))
            .map(|w| w[0].t);
        let collision_at = collision_at.or_else(|| {
            let only = self
                .trajectory
                .first()
                .filter(|_| self.trajectory.len() == 1)?;
            let hit = match world {
                Obstacles::Flat(w) => !w.point_free(only.position()),
                Obstacles::Boxes(..) => hits(only, only),
            };
            hit.then_some(0.0)
        });
        let vertical = match world {
            Obstacles::Boxes(boxes, _) => {
                let samples: Vec<(f64, Point, f64)> = self
                    .trajectory
                    .iter()
                    .map(|s| (s.t, s.position(), h(s)))
                    .collect();
                Some(VerticalFlight::of(&samples, &self.height_ref, boxes))
            }
            Obstacles::Flat(_) => None,
        };
        Flight {
            model: self.request.model,
            speed: self.request.speed,
            altitude: (self.request.model == FlightModel::Eq8 && self.height.is_none())
                .then_some(self.altitude),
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
            final_distance_to_goal: self.state.pose().position().distance(goal),
            max_speed_flown: self
                .trajectory
                .iter()
                .map(|r| r.speed_height.map_or(self.request.speed, |sh| sh.v))
                .fold(0.0, f64::max),
            trajectory: self.trajectory,
            timing,
            profile_duration_s: self.profile.map(SpeedProfile::duration),
            vertical,
        }
    }
}
