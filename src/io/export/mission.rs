//! A mission an autopilot takes and flies, independent of the file it is written to: takeoff
//! to the flight altitude at the start, a speed command, the curve's waypoints with the
//! acceptance radius the vehicle needs, the end (land, return to launch or loiter) at the
//! goal, and a geofence the autopilot can store. [`super::qgc`] writes it as `.plan` and WPL,
//! so both files hold the same items in the same order; [`describe`] says in sentences what the
//! autopilot will do with it (the CLI prints them, the page shows them, the `.plan` carries them).

use super::ExportError;
use super::fence::{DEFAULT_FENCE_REACH, DEFAULT_FENCE_VERTICES, Fence, FenceOptions, fence};
use super::waypoints::{
    MIN_WAYPOINT_STEP, Waypoints, acceptance_radii, chord_error, corner_cut, deflections,
    waypoints_along,
};
use crate::curve::bspline::{BSpline, CurvePoint};
use crate::geometry::point::Point;
use crate::io::geo::LocalFrame;
use crate::names::parse_name;
use crate::planner::height::without;
use crate::vehicle::Vehicle;
use crate::world::collision::World;
use crate::world::map::{GeoOrigin, Map};
use serde::{Deserialize, Serialize};
use std::str::FromStr;

pub mod choices;
pub mod describe;
pub mod heights;
pub mod speeds;
pub use choices::MissionChoices;
pub use describe::describe;
pub use heights::{Climb, ClimbInput};
use speeds::{LegSpeeds, leg_speeds};

/// `MAV_CMD_NAV_WAYPOINT`.
pub const MAV_CMD_NAV_WAYPOINT: u16 = 16;
/// `MAV_CMD_NAV_LOITER_UNLIM`.
pub const MAV_CMD_NAV_LOITER_UNLIM: u16 = 17;
/// `MAV_CMD_NAV_RETURN_TO_LAUNCH`.
pub const MAV_CMD_NAV_RETURN_TO_LAUNCH: u16 = 20;
/// `MAV_CMD_NAV_LAND`.
pub const MAV_CMD_NAV_LAND: u16 = 21;
/// `MAV_CMD_NAV_TAKEOFF`.
pub const MAV_CMD_NAV_TAKEOFF: u16 = 22;
/// `MAV_CMD_DO_CHANGE_SPEED`.
pub const MAV_CMD_DO_CHANGE_SPEED: u16 = 178;
/// `MAV_FRAME_GLOBAL` (home row of a WPL file).
pub const MAV_FRAME_GLOBAL: u8 = 0;
/// `MAV_FRAME_MISSION`: items without a position.
pub const MAV_FRAME_MISSION: u8 = 2;
/// `MAV_FRAME_GLOBAL_RELATIVE_ALT`: altitude above home.
pub const MAV_FRAME_GLOBAL_RELATIVE_ALT: u8 = 3;
/// `MAV_AUTOPILOT_PX4`.
pub const MAV_AUTOPILOT_PX4: u32 = 12;
/// `SPEED_TYPE_AIRSPEED` (param 1 of `DO_CHANGE_SPEED`).
pub const SPEED_TYPE_AIRSPEED: f64 = 0.0;
/// `SPEED_TYPE_GROUNDSPEED`.
pub const SPEED_TYPE_GROUNDSPEED: f64 = 1.0;
/// Flight altitude when neither the options nor the map give one, metres above home.
pub const DEFAULT_MISSION_ALTITUDE: f64 = 30.0;
/// Highest flight altitude accepted, metres above home.
pub const MAX_MISSION_ALTITUDE: f64 = 10_000.0;
/// Lowest and highest home altitude accepted, metres above mean sea level.
pub const HOME_ALTITUDE_RANGE: (f64, f64) = (-500.0, 9_000.0);
/// Longest waypoint spacing or tolerance accepted, metres.
pub const MAX_WAYPOINT_STEP: f64 = 10_000.0;
/// Pitch a fixed wing climbs at on takeoff, degrees (`NAV_TAKEOFF` param 1).
pub const FIXED_WING_TAKEOFF_PITCH_DEG: f64 = 15.0;

/// The kind of vehicle, which decides where the speed is written and how it turns.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Airframe {
    /// A multirotor (`MAV_TYPE_QUADROTOR`): reads `hoverSpeed`, ground speed.
    #[default]
    Multirotor,
    /// A fixed wing (`MAV_TYPE_FIXED_WING`): reads `cruiseSpeed`, airspeed.
    FixedWing,
}

/// How a mission ends at the goal.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum MissionEnd {
    /// `NAV_LAND` at the goal.
    #[default]
    Land,
    /// `NAV_RETURN_TO_LAUNCH` after the goal: the autopilot's own way home.
    Rtl,
    /// `NAV_LOITER_UNLIM` over the goal at the flight altitude.
    Loiter,
}

/// What the vehicle's nose does along the path.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Yaw {
    /// Yaw (param 4) is NaN at every item: "unchanged", the autopilot's own yaw behaviour
    /// (PX4: towards the next waypoint). JSON `null` in `.plan`, `nan` in WPL.
    #[default]
    Unchanged,
    /// Yaw is the curve's heading at each item, degrees clockwise from true north.
    Heading,
}

macro_rules! named {
    ($t:ty, $what:literal, [$($v:path => $n:literal),*]) => {
        impl $t {
            /// The names accepted on the command line and in requests.
            pub const NAMES: &'static [&'static str] = &[$($n),*];

            /// The name used in options.
            pub const fn name(self) -> &'static str {
                match self { $($v => $n),* }
            }
        }

        impl FromStr for $t {
            type Err = String;

            fn from_str(s: &str) -> Result<Self, String> {
                parse_name($what, s, <$t>::NAMES)
            }
        }
    };
}

named!(Airframe, "vehicle", [Airframe::Multirotor => "multirotor", Airframe::FixedWing => "fixed_wing"]);
named!(MissionEnd, "end", [MissionEnd::Land => "land", MissionEnd::Rtl => "rtl", MissionEnd::Loiter => "loiter"]);
named!(Yaw, "yaw", [Yaw::Unchanged => "unchanged", Yaw::Heading => "heading"]);

impl Airframe {
    /// Its MAVLink `MAV_TYPE`.
    pub const fn mav_type(self) -> u32 {
        match self {
            Airframe::Multirotor => 2,
            Airframe::FixedWing => 1,
        }
    }
}

/// Everything a mission export can be asked; [`MissionOptions::validate`] checks it all.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct MissionOptions {
    /// Altitude above home, metres (default: the map's `altitude`, else [`DEFAULT_MISSION_ALTITUDE`]).
    pub altitude: Option<f64>,
    /// The vehicle that flies it (the default [`Vehicle`] unless given): its speed, and with
    /// its turn rate its turn radius `speed / rate`.
    pub vehicle: Vehicle,
    /// The kind of vehicle (its JSON and command-line name is `vehicle`).
    pub airframe: Airframe,
    /// How the mission ends.
    pub end: MissionEnd,
    /// Yaw at each item.
    pub yaw: Yaw,
    /// How waypoints are taken along the curve.
    pub waypoints: Waypoints,
    /// The geofence: vertex budget and reach.
    pub fence: FenceOptions,
    /// Altitude of the ground at the start above mean sea level, metres: the planned home's
    /// altitude. Maps carry no ground elevation, so it is 0 unless given; it only places the
    /// planned home before a vehicle connects (the vehicle sets its own home when it arms,
    /// and every mission altitude is relative to that home).
    pub home_altitude: f64,
}

impl Default for MissionOptions {
    fn default() -> Self {
        MissionOptions {
            altitude: None,
            vehicle: Vehicle::default(),
            airframe: Airframe::default(),
            end: MissionEnd::default(),
            yaw: Yaw::default(),
            waypoints: Waypoints::default(),
            fence: FenceOptions {
                max_vertices: DEFAULT_FENCE_VERTICES,
                reach: DEFAULT_FENCE_REACH,
            },
            home_altitude: 0.0,
        }
    }
}

fn bad(option: &'static str, message: String) -> Result<(), ExportError> {
    Err(ExportError::BadOption { option, message })
}

fn in_range(option: &'static str, v: f64, lo: f64, hi: f64, unit: &str) -> Result<(), ExportError> {
    if v.is_finite() && v >= lo && v <= hi {
        Ok(())
    } else {
        bad(option, format!("must be in [{lo}, {hi}] {unit}, got {v}"))
    }
}

impl MissionOptions {
    /// The altitude the waypoints are flown at.
    pub fn altitude_for(&self, map: &Map) -> f64 {
        self.altitude
            .or(map.altitude)
            .unwrap_or(DEFAULT_MISSION_ALTITUDE)
    }

    /// The vehicle's smallest turn radius, metres.
    pub fn turn_radius(&self) -> f64 {
        self.vehicle.speed / self.vehicle.max_turn_rate
    }

    /// Checks every option: the one place export values are validated.
    pub fn validate(&self) -> Result<(), ExportError> {
        self.vehicle
            .validate()
            .map_err(|e| ExportError::BadOption {
                option: "mission:",
                message: e.to_string(),
            })?;
        if let Some(a) = self.altitude {
            in_range("altitude", a, MIN_WAYPOINT_STEP, MAX_MISSION_ALTITUDE, "m")?;
        }
        let (field, step) = match self.waypoints {
            Waypoints::Spacing(s) => ("spacing", s),
            Waypoints::Tolerance(t) => ("tolerance", t),
        };
        crate::limits::check_waypoint_step(field, step, 0.0).map_err(|message| {
            ExportError::BadOption {
                option: "waypoints:",
                message,
            }
        })?;
        in_range(field, step, MIN_WAYPOINT_STEP, MAX_WAYPOINT_STEP, "m")?;
        self.fence.validate()?;
        let (lo, hi) = HOME_ALTITUDE_RANGE;
        in_range("home_altitude", self.home_altitude, lo, hi, "m AMSL")
    }
}

/// One mission item, as MAVLink's `MISSION_ITEM_INT` has it.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct MissionItem {
    /// `MAV_CMD`.
    pub command: u16,
    /// `MAV_FRAME`.
    pub frame: u8,
    /// Params 1 to 4; NaN means "unchanged".
    pub params: [f64; 4],
    /// Latitude, longitude (degrees) and altitude above home (metres); `None` for items
    /// without a position (written as zeros).
    pub position: Option<(GeoOrigin, f64)>,
}

/// A mission: items in flight order, the fence, and what the export says about them.
#[derive(Clone, Debug, PartialEq)]
pub struct Mission {
    /// The planned home: the start, at `home_altitude` metres AMSL.
    pub home: GeoOrigin,
    /// The planned home's altitude, metres AMSL.
    pub home_altitude: f64,
    /// The altitude above home at the start (the takeoff's), metres.
    pub altitude: f64,
    /// The altitude above home of each entry of `path`, metres: all `altitude` for a plan at
    /// one altitude, the plan's height profile for one over buildings.
    pub altitudes: Vec<f64>,
    /// The buildings the mission flies over (indices into the map's obstacles; empty at one
    /// altitude).
    pub overflown: Vec<usize>,
    /// The band's ceiling the mission keeps below, metres above home (the vehicle's).
    pub ceiling: f64,
    /// The options it was made with.
    pub options: MissionOptions,
    /// Items in flight order.
    pub items: Vec<MissionItem>,
    /// The waypoints along the curve (start and goal included), map metres.
    pub path: Vec<Point>,
    /// The acceptance radius at each entry of `path`, metres.
    pub acceptance: Vec<f64>,
    /// The largest distance from the curve to the waypoint polyline, metres.
    pub chord_error: f64,
    /// A bound on the distance from the curve to a vehicle that turns at its turn radius
    /// through each waypoint, or heads for the next once within the acceptance radius: the
    /// chord error plus the largest corner cut, metres.
    pub deviation_bound: f64,
    /// The geofence.
    pub fence: Fence,
    /// The speed commanded on each leg: the plan's speed profile, read leg by leg.
    pub speeds: LegSpeeds,
    /// What the autopilot will do, in plain sentences, then any warnings.
    pub notes: Vec<String>,
}

/// Probes per waypoint interval when measuring the chord error of an export.
const CHORD_ERROR_PROBES: usize = 32;

/// The mission of a curve on a geo-referenced map; with a `climb`, over the buildings it
/// names along its height profile ([`heights`]).
pub fn build_mission(
    map: &Map,
    spline: &BSpline,
    climb: Option<&Climb>,
    options: &MissionOptions,
    format: &'static str,
) -> Result<Mission, ExportError> {
    options.validate()?;
    let origin = map.origin.ok_or(ExportError::NotGeoReferenced(format))?;
    let frame = LocalFrame::new(origin);
    let vertical = options.vehicle.vertical();
    if let Some(c) = climb {
        c.check(map, spline, &vertical)?;
        if let Some(a) = options.altitude {
            return Err(ExportError::BadOption {
                option: "altitude",
                message: format!(
                    "{a} m cannot be held by a plan that climbs over {} building(s): it flies its \
                     own height profile ({} m at its ends); leave the altitude out",
                    c.overflown.len(),
                    c.profile.eval(0.0)
                ),
            });
        }
    }
    // The buildings flown over are not walls: the waypoints' chords are kept clear of the rest.
    let overflown: &[usize] = climb.map_or(&[], |c| &c.overflown);
    let world = World::new(&without(map, overflown));
    let mut wps = waypoints_along(spline, options.waypoints, Some(&world));
    if wps.len() < 2 {
        return Err(ExportError::NoWaypoints);
    }
    if let Some(c) = climb {
        wps = heights::refine(spline, &wps, &c.profile);
    }
    let path: Vec<Point> = wps.iter().map(|c| c.point).collect();
    let acceptance = acceptance_radii(&path, options.turn_radius());
    let chord = chord_error(spline, &wps, CHORD_ERROR_PROBES);
    // A vehicle turning at its radius cuts R (sec(θ/2) - 1) inside a waypoint; one that
    // accepts it early, at r, and heads straight for the next strays at most r sin θ.
    let cut = deflections(&path)
        .iter()
        .zip(&acceptance)
        .map(|(&th, &r)| corner_cut(options.turn_radius(), th).max(r * th.sin()))
        .fold(0.0, f64::max);
    let mut speeds = leg_speeds(spline, &wps, &options.vehicle)
        .map_err(|e| ExportError::Speed(e.to_string()))?;
    let altitudes = match climb {
        None => vec![options.altitude_for(map); path.len()],
        Some(c) => {
            let arcs = speeds::arc_lengths_at(spline, &wps);
            let alt = heights::altitudes(map, &path, &arcs, c, roof_reach(map, cut), &vertical)?;
            heights::cap_for_climb(&mut speeds, &path, &alt, &vertical);
            alt
        }
    };
    let altitude = altitudes[0];
    let returns = (options.end == MissionEnd::Rtl).then(|| (path[path.len() - 1], path[0]));
    let fence = fence(map, altitude, overflown, &path, returns, &options.fence);
    let items = Items {
        spline,
        frame,
        heading_rotation: origin.rotation,
        options,
        altitudes: &altitudes,
    }
    .build(&wps, &acceptance, &speeds.legs);
    let mut mission = Mission {
        home: frame.to_geo(path[0]),
        home_altitude: options.home_altitude,
        altitude,
        altitudes,
        overflown: overflown.to_vec(),
        ceiling: vertical.max_altitude,
        options: *options,
        items,
        path,
        acceptance,
        chord_error: chord,
        deviation_bound: chord + cut,
        fence,
        speeds,
        notes: Vec::new(),
    };
    mission.notes = describe(&mission, map, &world);
    // The waypoints were refined until each leg is as clear as the curve: a leg still through
    // a building is a curve through it (a cut allowed, or a plan over it given without its
    // height profile).
    let blocked = mission
        .path
        .windows(2)
        .filter(|w| !world.segment_free(w[0], w[1]))
        .count();
    if blocked > 0 {
        mission.notes.push(format!(
            "Warning: {blocked} of {} legs pass through a building at the mission's altitude; if the plan climbs over buildings, export it with its height profile.",
            mission.path.len() - 1
        ));
    }
    Ok(mission)
}

/// How far past a roof's edge a mission over it keeps the roof clearance, with a turn that
/// strays `cut` metres from the straight legs: the map's clearance, the stray and
/// [`heights::ROOF_EDGE_MARGIN`].
fn roof_reach(map: &Map, cut: f64) -> f64 {
    map.clearance + cut + heights::ROOF_EDGE_MARGIN
}

/// Builds the items.
struct Items<'a> {
    spline: &'a BSpline,
    frame: LocalFrame,
    heading_rotation: f64,
    options: &'a MissionOptions,
    /// The altitude at each waypoint, metres above home.
    altitudes: &'a [f64],
}

impl Items<'_> {
    /// The items flying through `wps`, accepting each within `acceptance`, at `legs[i]` m/s
    /// from waypoint `i` to `i + 1` (a `DO_CHANGE_SPEED` after takeoff and wherever it changes).
    fn build(&self, wps: &[CurvePoint], acceptance: &[f64], legs: &[f64]) -> Vec<MissionItem> {
        let o = self.options;
        let (first, last) = (wps[0], wps[wps.len() - 1]);
        let pitch = match o.airframe {
            Airframe::Multirotor => 0.0,
            Airframe::FixedWing => FIXED_WING_TAKEOFF_PITCH_DEG,
        };
        let mut items = vec![self.at(
            MAV_CMD_NAV_TAKEOFF,
            [pitch, 0.0, 0.0, self.yaw(first.t)],
            first.point,
            self.altitudes[0],
        )];
        let speed_type = match o.airframe {
            Airframe::Multirotor => SPEED_TYPE_GROUNDSPEED,
            Airframe::FixedWing => SPEED_TYPE_AIRSPEED,
        };
        let change = |v: f64| MissionItem {
            command: MAV_CMD_DO_CHANGE_SPEED,
            frame: MAV_FRAME_MISSION,
            params: [speed_type, v, -1.0, 0.0],
            position: None,
        };
        items.push(change(legs[0]));
        // The goal is a waypoint only when the end item does not fly to it itself.
        let through = if o.end == MissionEnd::Rtl {
            wps.len()
        } else {
            wps.len() - 1
        };
        for i in 1..through {
            let params = [0.0, acceptance[i], 0.0, self.yaw(wps[i].t)];
            items.push(self.at(
                MAV_CMD_NAV_WAYPOINT,
                params,
                wps[i].point,
                self.altitudes[i],
            ));
            // The leg after waypoint i, when its speed differs from the leg before.
            if i < legs.len() && legs[i] != legs[i - 1] {
                items.push(change(legs[i]));
            }
        }
        let yaw = self.yaw(last.t);
        items.push(match o.end {
            MissionEnd::Land => self.at(MAV_CMD_NAV_LAND, [0.0, 0.0, 0.0, yaw], last.point, 0.0),
            MissionEnd::Loiter => {
                // Param 3: radius, positive clockwise (a multirotor holds the point).
                let radius = match o.airframe {
                    Airframe::Multirotor => 0.0,
                    Airframe::FixedWing => o.turn_radius(),
                };
                self.at(
                    MAV_CMD_NAV_LOITER_UNLIM,
                    [0.0, 0.0, radius, yaw],
                    last.point,
                    self.altitudes[wps.len() - 1],
                )
            }
            MissionEnd::Rtl => MissionItem {
                command: MAV_CMD_NAV_RETURN_TO_LAUNCH,
                frame: MAV_FRAME_MISSION,
                params: [0.0; 4],
                position: None,
            },
        });
        items
    }

    fn at(&self, command: u16, params: [f64; 4], p: Point, alt: f64) -> MissionItem {
        MissionItem {
            command,
            frame: MAV_FRAME_GLOBAL_RELATIVE_ALT,
            params,
            position: Some((self.frame.to_geo(p), alt)),
        }
    }

    /// Param 4: NaN ("unchanged"), or the curve's compass heading at `t`.
    fn yaw(&self, t: f64) -> f64 {
        match self.options.yaw {
            Yaw::Unchanged => f64::NAN,
            Yaw::Heading => compass_heading(self.spline, t, self.heading_rotation),
        }
    }
}

/// The curve's heading at `t`, degrees clockwise from true north in `[0, 360)`, on a map
/// whose `+y` axis points `rotation` degrees east of north.
pub fn compass_heading(spline: &BSpline, t: f64, rotation: f64) -> f64 {
    let (t0, t1) = spline.domain();
    let mut d = spline.derivative().eval(t);
    if d.length() == 0.0 {
        // At rest at an end (repeated control points): the chord to a nearby point.
        let probe = 1e-6 * (t1 - t0);
        let (a, b) = if t + probe <= t1 {
            (t, t + probe)
        } else {
            (t - probe, t)
        };
        d = spline.eval(b) - spline.eval(a);
    }
    let (s, c) = rotation.to_radians().sin_cos();
    let east = d.x * c + d.y * s;
    let north = d.y * c - d.x * s;
    east.atan2(north).to_degrees().rem_euclid(360.0)
}
