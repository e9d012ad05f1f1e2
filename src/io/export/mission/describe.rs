//! What the autopilot will do with a mission, in plain sentences: the CLI prints them, the
//! page shows them and the `.plan` carries them, so all three say the same.

use super::speeds::{self, LegSpeeds};
use super::{Airframe, Mission, MissionEnd, Yaw, heights, roof_reach};
use crate::geometry::point::Vec2;
use crate::vehicle::Vehicle;
use crate::world::collision::World;
use crate::world::map::Map;

/// Points on the loiter circle checked against the obstacles.
const LOITER_PROBES: usize = 72;

/// The sentences, in flight order, then the fence, then warnings.
pub fn describe(m: &Mission, map: &Map, world: &World) -> Vec<String> {
    let o = &m.options;
    let mut out = vec![format!(
        "Takes off at the start and climbs to {} m above it (NAV_TAKEOFF).",
        m.altitude
    )];
    out.push(match o.airframe {
        Airframe::Multirotor => format!(
            "Flies at up to {} m/s ground speed (DO_CHANGE_SPEED; hoverSpeed {} m/s for a multirotor).",
            o.vehicle.speed, o.vehicle.speed
        ),
        Airframe::FixedWing => format!(
            "Flies at up to {} m/s airspeed (DO_CHANGE_SPEED; cruiseSpeed {} m/s for a fixed wing).",
            o.vehicle.speed, o.vehicle.speed
        ),
    });
    out.push(speed_sentence(&m.speeds, &o.vehicle));
    if !m.overflown.is_empty() {
        out.push(climb_sentence(m, map));
    }
    let (lo, hi) = m
        .acceptance
        .iter()
        .fold((f64::INFINITY, 0.0f64), |(a, b), &r| (a.min(r), b.max(r)));
    out.push(format!(
        "Follows the curve through {} waypoints (start and goal included) within {:.2} m of it (chord error), accepting each within {lo:.1} to {hi:.1} m; turning at its {:.1} m turn radius it stays within {:.2} m of the curve.",
        m.path.len(),
        m.chord_error,
        o.turn_radius(),
        m.deviation_bound
    ));
    out.push(match o.yaw {
        Yaw::Unchanged => {
            "Keeps the autopilot's own yaw behaviour (yaw NaN: PX4 faces the next waypoint).".into()
        }
        Yaw::Heading => "Faces along the curve (yaw is the curve's heading at each item).".into(),
    });
    out.push(end_sentence(m, world));
    out.push(fence_sentence(m));
    out.push(format!(
        "Planned home: the start at {} m above mean sea level (maps carry no ground elevation; the vehicle sets its own home when it arms, and all altitudes are relative to it).",
        m.home_altitude
    ));
    if o.airframe == Airframe::FixedWing {
        out.push("Warning: a fixed wing climbs out along its launch heading before the first waypoint; launch it facing along the path.".into());
        if o.end == MissionEnd::Land {
            out.push("Warning: a fixed wing lands along the last leg; it needs a long clear approach the city may not give (consider --end loiter).".into());
        }
    }
    if map.altitude.is_none() && o.altitude.is_none() {
        out.push(format!(
            "Note: the map gives no flight altitude; {} m is assumed.",
            m.altitude
        ));
    }
    out
}

/// How a mission over buildings climbs, and the ceiling the autopilot must keep.
fn climb_sentence(m: &Mission, map: &Map) -> String {
    let v = m.options.vehicle.vertical();
    let (lo, hi) = m
        .altitudes
        .iter()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), &h| {
            (a.min(h), b.max(h))
        });
    format!(
        "Climbs over {} building(s) along the plan's height profile: waypoint altitudes {lo:.1} to {hi:.1} m above home, every straight leg at least {} m above each roof it passes within {:.2} m of (the map's clearance, the turn's stray and a {} m edge margin), legs that climb or descend commanded slow enough for {} m/s up and {} m/s down. Set the autopilot's ceiling (PX4 GF_MAX_VER_DIST) to the band's {} m: the mission never goes above {hi:.1} m.",
        m.overflown.len(),
        v.roof_clearance,
        roof_reach(map, m.deviation_bound - m.chord_error),
        heights::ROOF_EDGE_MARGIN,
        v.max_climb_rate,
        v.max_descent_rate,
        m.ceiling
    )
}

/// Where the mission slows, and what the autopilot must do for it to hold.
fn speed_sentence(sp: &LegSpeeds, v: &Vehicle) -> String {
    let slow = sp.slow_legs();
    let mut s = if slow == 0 {
        format!(
            "Holds {} m/s on every leg: no corner of the curve needs less (the plan's speed profile, {:.1} s along the curve).",
            sp.cruise, sp.duration
        )
    } else {
        format!(
            "Slows where the plan does: {slow} of {} legs are commanded below cruise, down to {} m/s, by a DO_CHANGE_SPEED at the waypoint before each (each leg's speed is the plan's least on it, rounded down to a step of {} m/s; {:.1} s along the curve at the plan's speed). An autopilot that brakes at {} m/s² or harder then never takes a corner faster than planned.",
            sp.legs.len(),
            sp.least(),
            speeds::SPEED_STEP,
            sp.duration,
            v.max_accel
        )
    };
    if !sp.below_step.is_empty() {
        s += &format!(
            " Warning: on {} legs the curve allows less than {} m/s, the least speed a mission commands; the vehicle must slow further there by itself.",
            sp.below_step.len(),
            speeds::FINE_SPEED_STEP
        );
    }
    s
}

fn end_sentence(m: &Mission, world: &World) -> String {
    let o = &m.options;
    match o.end {
        MissionEnd::Land => "Lands at the goal (NAV_LAND).".into(),
        MissionEnd::Rtl => "Returns to launch after the goal (NAV_RETURN_TO_LAUNCH): straight back to the start at the autopilot's return altitude (PX4 RTL_RETURN_ALT, 60 m by default), not along the path; make sure that altitude clears every building.".into(),
        MissionEnd::Loiter => {
            let goal = m.path[m.path.len() - 1];
            let end_altitude = m.altitudes[m.altitudes.len() - 1];
            let r = o.turn_radius();
            if o.airframe == Airframe::Multirotor {
                return format!("Holds over the goal at {} m until told otherwise (NAV_LOITER_UNLIM).", end_altitude);
            }
            let clear = (0..LOITER_PROBES).all(|k| {
                let a = std::f64::consts::TAU * k as f64 / LOITER_PROBES as f64;
                world.point_free(goal + Vec2::new(r * a.cos(), r * a.sin()))
            });
            let warn = if clear { "" } else { " Warning: that circle crosses a building or leaves the map." };
            format!(
                "Circles the goal at {} m, radius {r:.1} m, until told otherwise (NAV_LOITER_UNLIM).{warn}",
                end_altitude
            )
        }
    }
}

fn fence_sentence(m: &Mission) -> String {
    let f = &m.fence;
    let budget = m.options.fence.max_vertices;
    if budget == 0 {
        return "No geofence (fence vertex budget 0).".into();
    }
    let kept: usize = f.polygons.iter().map(|p| p.obstacles).sum();
    let mut s = if f.polygons.is_empty() {
        format!(
            "No geofence: no building within {} m of the path could be fenced.",
            m.options.fence.reach
        )
    } else {
        format!(
            "Geofence: {} exclusion polygons around {kept} of the {} map obstacles within {} m of the path, {} of {budget} vertices (merged from {} outline vertices, never inside a footprint).",
            f.polygons.len(),
            f.near,
            m.options.fence.reach,
            f.vertices(),
            f.outline_vertices
        )
    };
    if f.dropped_for_budget > 0 {
        s += &format!(
            " Left out for the vertex budget: {} obstacles, the farthest from the path.",
            f.dropped_for_budget
        );
    }
    if f.dropped_on_line > 0 {
        s += &format!(
            " Left out because a flown line touches them: {} obstacles.",
            f.dropped_on_line
        );
    }
    s
}
