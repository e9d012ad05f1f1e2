//! Exporters: a planned path (and the map under it) in the formats other tools read:
//! GeoJSON, QGroundControl `.plan` and `QGC WPL 110`, a trajectory CSV, SVG and PNG.
//!
//! Exporters return text or bytes; writing files is the caller's business.

pub mod csv;
pub mod fence;
pub mod geojson;
pub mod mission;
pub mod qgc;
pub mod raster;
pub mod svg;
pub mod waypoints;

pub use csv::trajectory_csv;
pub use fence::{DEFAULT_FENCE_REACH, DEFAULT_FENCE_VERTICES, Fence, FenceOptions};
pub use geojson::path_geojson;
pub use mission::{
    Airframe, Climb, ClimbInput, DEFAULT_MISSION_ALTITUDE, Mission, MissionChoices, MissionEnd,
    MissionItem, MissionOptions, Yaw, build_mission,
};
pub use qgc::{qgc_plan, qgc_wpl};
pub use raster::{DEFAULT_PNG_SCALE, MAX_PNG_SIDE, map_png};
pub use svg::map_svg;
pub use waypoints::{
    DEFAULT_WAYPOINT_SPACING, DEFAULT_WAYPOINT_TOLERANCE, Waypoints, waypoints, waypoints_along,
};

use crate::curve::bspline::BSpline;
use crate::io::geo::LocalFrame;
use crate::limits;
use crate::planner::height::{HeightPlan, lift};
use crate::uav::flight::vertical::{Boxes, HeightTrack};
use crate::uav::flight::{FlightRequest, fly_over, fly_profiled};
use crate::vehicle::profile::SpeedProfile;
use crate::world::collision::World;
use crate::world::map::Map;
use std::fmt;

/// Points per drawn curve in the SVG and PNG views.
pub const DRAW_SAMPLES: usize = 400;

/// The text formats of [`path_text`].
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum TextFormat {
    /// The waypoints as a GeoJSON `LineString` feature.
    GeoJson,
    /// A QGroundControl `.plan` mission.
    Plan,
    /// A `QGC WPL 110` waypoint file.
    Wpl,
    /// The map and the curve as SVG.
    Svg,
    /// The eq. (10) flight as a trajectory CSV.
    Csv,
}

/// What a plan adds to its curve, which the flown exports follow: its own speed profile (a 3D
/// plan's is capped by its climb and descent, so no profile of the curve alone is its; the
/// CSV flies it) and its height profile `h(s)` (the CSV and the missions fly it).
#[derive(Clone, Copy, Debug, Default)]
pub struct Planned<'a> {
    /// The plan's speed profile (`None`: the vehicle's along the curve, from its limits).
    pub profile: Option<&'a SpeedProfile>,
    /// The plan's height profile (`None`: one altitude).
    pub height: Option<&'a HeightPlan>,
    /// A height profile given without its plan (the page's or Python's `height`): the
    /// missions fly it when `height` is `None` (checked against the map: [`Climb::check`]).
    pub climb: Option<&'a Climb>,
}

impl TextFormat {
    /// Every format, by its name.
    pub const ALL: [(&'static str, TextFormat); 5] = [
        ("geojson", TextFormat::GeoJson),
        ("plan", TextFormat::Plan),
        ("wpl", TextFormat::Wpl),
        ("svg", TextFormat::Svg),
        ("csv", TextFormat::Csv),
    ];
}

impl std::str::FromStr for TextFormat {
    type Err = ExportError;

    fn from_str(s: &str) -> Result<Self, ExportError> {
        let names: Vec<&str> = TextFormat::ALL.iter().map(|(n, _)| *n).collect();
        TextFormat::ALL
            .iter()
            .find(|(n, _)| *n == s)
            .map(|(_, f)| *f)
            .ok_or_else(|| ExportError::BadOption {
                option: "format",
                message: format!("must be one of {}, got '{s}'", names.join(", ")),
            })
    }
}

/// An export: the file's text and what it means, in sentences (for a mission: what the
/// autopilot will do, and what the fence left out).
#[derive(Clone, Debug, PartialEq)]
pub struct PathExport {
    /// The file.
    pub text: String,
    /// What it says, for the person who exports it.
    pub notes: Vec<String>,
}

/// A planned curve on `map` in a [`TextFormat`]: the mission (`.plan`, WPL), the mission's
/// waypoints as GeoJSON, the map and curve as SVG, or the eq. (10) flight of the same vehicle
/// (its limits in `options`, along the plan's speed profile, and at its height profile
/// `h(s)` when `planned` has one) as CSV; the missions fly the plan's height profile too
/// ([`mission::heights`]). The CLI, the wasm bindings and Python all write through here.
pub fn path_export(
    map: &Map,
    spline: &BSpline,
    format: TextFormat,
    options: &MissionOptions,
    planned: Planned<'_>,
) -> Result<PathExport, ExportError> {
    check_options(spline, options)?;
    let climb = planned
        .climb
        .cloned()
        .or_else(|| planned.height.map(Climb::from));
    let climb = climb.as_ref();
    let frame = map.origin.map(LocalFrame::new);
    match (format, frame) {
        (TextFormat::Plan, Some(f)) => {
            let m = build_mission(map, spline, climb, options, "QGroundControl plan")?;
            Ok(PathExport {
                text: qgc_plan(&m, &f),
                notes: m.notes,
            })
        }
        (TextFormat::Wpl, Some(_)) => {
            let m = build_mission(map, spline, climb, options, "QGC WPL file")?;
            let mut notes = m.notes.clone();
            notes.push("The WPL format holds no geofence: export the .plan for one.".into());
            Ok(PathExport {
                text: qgc_wpl(&m),
                notes,
            })
        }
        (TextFormat::Plan, None) => Err(ExportError::NotGeoReferenced("QGroundControl plan")),
        (TextFormat::Wpl, None) => Err(ExportError::NotGeoReferenced("QGC WPL file")),
        (TextFormat::GeoJson, _) => {
            // The buildings flown over are not walls for the waypoints' chords.
            let overflown = climb.map_or(&[][..], |c| &c.overflown);
            let world = World::new(&crate::planner::height::without(map, overflown));
            let wps = waypoints_along(spline, options.waypoints, Some(&world));
            let points: Vec<_> = wps.iter().map(|c| c.point).collect();
            let err = waypoints::chord_error(spline, &wps, 32);
            Ok(PathExport {
                text: path_geojson(map, &points),
                notes: vec![format!(
                    "{} waypoints within {err:.2} m of the planned curve.",
                    points.len()
                )],
            })
        }
        (TextFormat::Svg, _) => Ok(PathExport {
            text: map_svg(map, Some(&spline.polyline(DRAW_SAMPLES))),
            notes: Vec::new(),
        }),
        (TextFormat::Csv, _) => csv_export(map, spline, options, planned),
    }
}

/// The CSV of [`path_export`]: the eq. (10) flight of the plan, along its speed profile (the
/// vehicle's along the curve when the plan gives none), at its height profile when it has
/// one or one is given without its plan (then along the 3D speed profile of that height,
/// checked in 3D against every box, and refused where it touches one).
fn csv_export(
    map: &Map,
    spline: &BSpline,
    options: &MissionOptions,
    planned: Planned<'_>,
) -> Result<PathExport, ExportError> {
    let v = &options.vehicle;
    // The height flown: the plan's, or one given without its plan, checked as the missions
    // check it.
    let given = planned.climb.filter(|_| planned.height.is_none());
    if let Some(c) = given {
        c.check(map, spline, &v.vertical())?;
    }
    let height = planned
        .height
        .map(|h| &h.spline)
        .or(given.map(|c| &c.profile));
    // The plan's own profile, when it is of this vehicle's speed.
    let own = planned.profile.filter(|p| p.limits().max_speed == v.speed);
    if let (Some(p), None) = (planned.profile.filter(|_| planned.height.is_some()), own) {
        return Err(ExportError::Speed(format!(
            "the plan climbs over buildings at up to {} m/s: its trajectory is flown at that speed, not {} m/s",
            p.limits().max_speed,
            v.speed
        )));
    }
    // Else flown as planned: the vehicle's speed profile along the curve, from rest to rest
    // for a vehicle that hovers (a constant-speed vehicle's profile is one speed), capped by
    // the climb and descent of the height flown.
    let made;
    let (start, end) = v.profile_ends(None, None);
    let profile = match (own, height) {
        (Some(p), _) if planned.height.is_some() || height.is_none() => p,
        (_, Some(h)) => {
            let spans = spline.bezier_spans();
            made = lift::profile_3d(&spans, h, v.speed_limits(), &v.vertical(), (start, end))
                .ok_or_else(|| {
                    ExportError::Speed(
                        "the vehicle cannot fly the height profile within its climb, descent \
                         and vertical acceleration"
                            .into(),
                    )
                })?
                .0;
            &made
        }
        (_, None) => {
            made = SpeedProfile::of_pieces(&spline.bezier_spans(), v.speed_limits(), start, end)
                .map_err(|e| ExportError::Speed(e.to_string()))?;
            &made
        }
    };
    let request = FlightRequest::of(*v);
    let flight = match height {
        Some(h) => fly_over(
            spline,
            &Boxes::new(map),
            &request,
            Some(profile),
            HeightTrack { spline: h },
        ),
        None => fly_profiled(spline, &World::new(map), &request, Some(profile)),
    }
    .map_err(|e| ExportError::Flight(e.to_string()))?;
    if let (Some(_), Some(t)) = (height, flight.collision_at) {
        return Err(ExportError::Flight(format!(
            "flown at its height profile, the trajectory touches a building at t = {t:.2} s: \
             nothing exported"
        )));
    }
    let mut notes = vec![format!(
        "The eq. (10) flight at up to {} m/s (the plan's speed profile), turn rate up to {} rad/s: {:.1} s, ends {:.3} m from the goal.",
        v.speed, v.max_turn_rate, flight.duration_s, flight.final_distance_to_goal
    )];
    if let Some(vf) = &flight.vertical {
        notes.push(format!(
            "Its height (column h, metres above the ground) follows the height profile h(s) from {:.1} to {:.1} m, touching no building in 3D.",
            vf.height_range[0], vf.height_range[1]
        ));
    }
    Ok(PathExport {
        text: trajectory_csv(&flight.trajectory, map.origin, height.is_some()),
        notes,
    })
}

/// The text of [`path_export`] of a curve alone (no plan's profiles).
pub fn path_text(
    map: &Map,
    spline: &BSpline,
    format: TextFormat,
    options: &MissionOptions,
) -> Result<String, ExportError> {
    path_export(map, spline, format, options, Planned::default()).map(|e| e.text)
}

/// The options of an export within the shared [`crate::limits`] and their own ranges
/// ([`MissionOptions::validate`]), and the waypoints a spacing gives on this curve.
pub fn check_options(spline: &BSpline, options: &MissionOptions) -> Result<(), ExportError> {
    options.validate()?;
    if let Waypoints::Spacing(v) = options.waypoints {
        limits::check_waypoint_step("spacing", v, spline.length()).map_err(|message| {
            ExportError::BadOption {
                option: "waypoints:",
                message,
            }
        })?;
    }
    Ok(())
}

/// Why an export could not be made.
#[derive(Clone, Debug, PartialEq)]
pub enum ExportError {
    /// The format needs latitude and longitude, and the map has no `origin`.
    NotGeoReferenced(&'static str),
    /// No waypoints to write.
    NoWaypoints,
    /// An option is out of range.
    BadOption {
        /// The option.
        option: &'static str,
        /// What is wrong.
        message: String,
    },
    /// An image could not be made or read.
    Image(String),
    /// The trajectory for the CSV could not be flown.
    Flight(String),
    /// The vehicle cannot fly the curve at any speed it may hold (a fixed wing's stall).
    Speed(String),
}

impl fmt::Display for ExportError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            ExportError::NotGeoReferenced(format) => {
                write!(
                    f,
                    "a {format} needs latitude and longitude, but the map has no \"origin\""
                )
            }
            ExportError::NoWaypoints => write!(f, "there are no waypoints to export"),
            ExportError::BadOption { option, message } => write!(f, "{option} {message}"),
            ExportError::Image(m) => write!(f, "image: {m}"),
            ExportError::Flight(m) => write!(f, "flight: {m}"),
            ExportError::Speed(m) => write!(f, "speed: {m}"),
        }
    }
}

impl std::error::Error for ExportError {}
