//! Exporters: a planned path (and the map under it) in the formats other tools read:
//! GeoJSON, QGroundControl `.plan` and `QGC WPL 110`, a trajectory CSV, SVG and PNG.
//!
//! Exporters return text or bytes; writing files is the caller's business.

pub mod csv;
pub mod geojson;
pub mod qgc;
pub mod raster;
pub mod svg;
pub mod waypoints;

pub use csv::trajectory_csv;
pub use geojson::path_geojson;
pub use qgc::{DEFAULT_MISSION_ALTITUDE, MissionOptions, qgc_plan, qgc_wpl};
pub use raster::{DEFAULT_PNG_SCALE, map_png};
pub use svg::map_svg;
pub use waypoints::{DEFAULT_WAYPOINT_SPACING, Waypoints, waypoints};

use crate::curve::bspline::BSpline;
use crate::limits;
use crate::uav::flight::{FlightRequest, fly};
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

/// A planned curve on `map` as text in a [`TextFormat`]: the waypoints by `rule` as
/// GeoJSON, a QGroundControl mission or WPL file, the map and curve as SVG, or the eq. (10)
/// flight at the mission's cruise speed as CSV. The CLI and the wasm bindings both write
/// through here.
pub fn path_text(
    map: &Map,
    spline: &BSpline,
    format: TextFormat,
    rule: Waypoints,
    mission: &MissionOptions,
) -> Result<String, ExportError> {
    check_options(spline, rule, mission)?;
    match format {
        TextFormat::GeoJson => Ok(path_geojson(map, &waypoints(spline, rule))),
        TextFormat::Plan => qgc_plan(map, &waypoints(spline, rule), mission),
        TextFormat::Wpl => qgc_wpl(map, &waypoints(spline, rule), mission),
        TextFormat::Svg => Ok(map_svg(map, Some(&spline.polyline(DRAW_SAMPLES)))),
        TextFormat::Csv => {
            let request = FlightRequest {
                speed: mission.cruise_speed,
                ..Default::default()
            };
            let flight = fly(spline, &World::new(map), &request)
                .map_err(|e| ExportError::Flight(e.to_string()))?;
            Ok(trajectory_csv(&flight.trajectory, map.origin))
        }
    }
}

/// The waypoint rule and the cruise speed within the shared [`crate::limits`].
pub fn check_options(
    spline: &BSpline,
    rule: Waypoints,
    mission: &MissionOptions,
) -> Result<(), ExportError> {
    let bad = |option, message| ExportError::BadOption { option, message };
    let length = spline.length();
    match rule {
        Waypoints::Spacing(v) => limits::check_waypoint_step("spacing", v, length),
        Waypoints::Tolerance(v) => limits::check_waypoint_step("tolerance", v, 0.0),
    }
    .map_err(|m| bad("waypoints:", m))?;
    limits::check_speed("cruise speed", mission.cruise_speed).map_err(|m| bad("mission:", m))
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
        }
    }
}

impl std::error::Error for ExportError {}
