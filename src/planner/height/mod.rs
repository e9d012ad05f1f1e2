//! Over or around (issue 28): where the map has heights and the vehicle an altitude band,
//! the default mode also plans the horizontal curve with the buildings it could fly over left
//! out, lifts a height profile `h(s)` over them ([`lift`]), proves it clear of every box
//! `rect x [0, height]` and within the vertical limits, and keeps the quicker of that and the
//! plan round everything.

pub mod lift;
pub mod spline;

use crate::planner::Planner;
use crate::planner::outcome::{Plan, Status};
use crate::planner::request::{Mode, PlanRequest};
use crate::vehicle::profile::SpeedProfile;
use crate::world::map::Map;
use lift::{Roof, VerticalProof};
use serde::Serialize;
pub use spline::HeightSpline;

/// A plan's height profile and what it proves (`height` in the plan's JSON).
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct HeightPlan {
    /// `h(s)`, metres above the ground, along the arc length of the plan's curve.
    pub spline: HeightSpline,
    /// The altitude at both ends, metres (the map's, raised to the band's floor).
    pub cruise_altitude: f64,
    /// The highest control value: `h` never goes above it, metres.
    pub top_altitude: f64,
    /// The obstacles the flown volume passes over (indices into the map's).
    pub overflown: Vec<usize>,
    /// The least height above their roofs, proven, metres (at least the roof clearance).
    pub roof_margin: Option<f64>,
    /// The most climb rate, proven along the whole profile, m/s.
    pub max_climb_rate: f64,
    /// The most descent rate, proven, m/s.
    pub max_descent_rate: f64,
    /// The most vertical acceleration, proven, m/s².
    pub max_vertical_accel: f64,
    /// The flight time of the plan round every building (`None`: it found none), seconds.
    pub around_flight_time_s: Option<f64>,
}

/// The obstacles the vehicle could fly over on `map` (those that block the flat plan and
/// whose roof plus clearance is within the band), when the request plans in 3D at all: the
/// certified mode, a band of more than one altitude with room above the cruise altitude.
pub fn overflyable(map: &Map, request: &PlanRequest) -> Option<Vec<usize>> {
    let v = request.vehicle.vertical();
    let cruise = v.cruise_altitude(map.altitude);
    if request.mode != Mode::Certified || v.is_flat() || cruise >= v.max_altitude {
        return None;
    }
    let below = map.altitude.unwrap_or(0.0);
    let found: Vec<usize> = (0..map.obstacles.len())
        .filter(|&i| {
            map.obstacles[i]
                .height
                .is_some_and(|h| h >= below && v.may_overfly(h))
        })
        .collect();
    (!found.is_empty()).then_some(found)
}

/// The quicker of `around` (the plan round every building) and a plan over the buildings of
/// `over_these` (planned by `planner` on the map without them, then lifted): `around` itself
/// unless the plan over them is found, proven and quicker.
pub fn over_or_around(
    around: Plan,
    planner: &mut Planner,
    map: &Map,
    request: &PlanRequest,
    over_these: &[usize],
) -> Plan {
    let around_time = match around.status {
        Status::Found => around.stats.flight_time_s,
        _ => None,
    };
    let Some(mut over) = plan_over(planner, map, request, over_these) else {
        return around;
    };
    let (profile, mut height) = over.1;
    // A gain of rounding alone is none: the plan round everything stays.
    if around_time.is_some_and(|t| t * (1.0 - MIN_GAIN) <= profile.duration()) {
        return around;
    }
    height.around_flight_time_s = around_time;
    over.0.stats.flight_time_s = Some(profile.duration());
    over.0.stats.min_profile_speed = Some(profile.min_speed());
    over.0.profile = Some(profile);
    over.0.height = Some(height);
    over.0
}

/// The plan over the buildings `over_these`, its 3D speed profile and its height profile.
type Over = (Plan, (SpeedProfile, HeightPlan));

/// `map` without the obstacles `these` (indices into its own): the map a plan over them
/// goes round the rest of (its flight flies `h(s)` and is checked against every box).
pub fn without(map: &Map, these: &[usize]) -> Map {
    let mut skip = vec![false; map.obstacles.len()];
    for &i in these {
        skip[i] = true;
    }
    let mut lower = map.clone();
    let mut i = 0;
    lower.obstacles.retain(|_| {
        i += 1;
        !skip[i - 1]
    });
    lower
}

/// The least share of the flight time a plan over buildings must save to be kept.
pub const MIN_GAIN: f64 = 1e-9;

/// Rounds of [`plan_over`]: each puts back the buildings too near an end to climb over.
const MAX_ROUNDS: usize = 4;

/// The plan over as many of the buildings `over_these` as can be climbed to: planned on the
/// map without them and lifted; the buildings whose ramps would reach the start or the goal
/// are put back, to go round, and the map planned again.
fn plan_over(
    planner: &mut Planner,
    map: &Map,
    request: &PlanRequest,
    over_these: &[usize],
) -> Option<Over> {
    let mut over: Vec<usize> = over_these.to_vec();
    for _ in 0..MAX_ROUNDS {
        match lift_over(planner, map, request, &over)? {
            Ok(found) => return Some(found),
            Err(blamed) => over.retain(|i| !blamed.contains(i)),
        }
        if over.is_empty() {
            return None;
        }
    }
    None
}

/// The plan on `map` without the buildings `over`, lifted over them: `None` where the plan
/// fails, the buildings too near an end where no layout reaches them in time.
fn lift_over(
    planner: &mut Planner,
    map: &Map,
    request: &PlanRequest,
    over: &[usize],
) -> Option<Result<Over, Vec<usize>>> {
    let plan = planner.plan(&without(map, over), request).ok()?;
    if plan.status != Status::Found || !plan.stats.flyable {
        return None;
    }
    let spans = plan.spline.as_ref()?.bezier_spans();
    let v = request.vehicle.vertical();
    let grow = map.clearance + request.margin;
    let roofs: Vec<Roof> = over
        .iter()
        .map(|&i| {
            let o = &map.obstacles[i];
            let height = o
                .height
                .expect("only obstacles with a height are flown over");
            Roof {
                rect: o.rect().inflate(grow),
                height,
                level: height + v.roof_clearance,
                index: i,
            }
        })
        .collect();
    let (leaves, length) = lift::leaves(&spans);
    let needs = lift::needs(&leaves, &roofs);
    let cruise = v.cruise_altitude(map.altitude);
    let limits = request.vehicle.speed_limits();
    let mut best: Option<(SpeedProfile, HeightPlan)> = None;
    let mut least_blamed: Option<Vec<usize>> = None;
    for layout in lift::layouts(&v, &limits, length) {
        let h = match lift::design(length, cruise, &needs, &roofs, layout) {
            Ok(h) => h,
            Err(blamed) => {
                let blamed: Vec<usize> = blamed.iter().map(|&r| roofs[r].index).collect();
                if least_blamed.as_ref().is_none_or(|b| blamed.len() < b.len()) {
                    least_blamed = Some(blamed);
                }
                continue;
            }
        };
        let Ok(margin) = lift::certify(&h, &needs, &roofs) else {
            continue;
        };
        let Some((p, proof)) = lift::profile_3d(&spans, &h, limits, &v, request.profile_ends())
        else {
            continue;
        };
        if best
            .as_ref()
            .is_some_and(|b| b.0.duration() <= p.duration())
        {
            continue;
        }
        best = Some((p, height_plan(h, cruise, &needs, &roofs, margin, proof)));
    }
    match (best, least_blamed) {
        (Some(b), _) => Some(Ok((plan, b))),
        (None, Some(blamed)) => Some(Err(blamed)),
        (None, None) => None,
    }
}

fn height_plan(
    spline: HeightSpline,
    cruise: f64,
    needs: &[lift::Need],
    roofs: &[Roof],
    roof_margin: Option<f64>,
    proof: VerticalProof,
) -> HeightPlan {
    let mut overflown: Vec<usize> = needs.iter().map(|n| roofs[n.roof].index).collect();
    overflown.sort_unstable();
    overflown.dedup();
    let top = spline
        .control_values()
        .iter()
        .copied()
        .fold(cruise, f64::max);
    HeightPlan {
        spline,
        cruise_altitude: cruise,
        top_altitude: top,
        overflown,
        roof_margin,
        max_climb_rate: proof.climb,
        max_descent_rate: proof.descent,
        max_vertical_accel: proof.accel,
        around_flight_time_s: None,
    }
}

#[cfg(test)]
mod tests;
