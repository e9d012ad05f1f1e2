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

pub use csv::{DEFAULT_TRAJECTORY_DT, spline_trajectory, trajectory_csv};
pub use geojson::path_geojson;
pub use qgc::{DEFAULT_MISSION_ALTITUDE, MissionOptions, qgc_plan, qgc_wpl};
pub use raster::{DEFAULT_PNG_SCALE, map_png};
pub use svg::map_svg;
pub use waypoints::{DEFAULT_WAYPOINT_SPACING, Waypoints, waypoints};

use std::fmt;

/// Points per drawn curve in the SVG and PNG views.
pub const DRAW_SAMPLES: usize = 400;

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
}

impl fmt::Display for ExportError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            ExportError::NotGeoReferenced(format) => {
                write!(f, "a {format} needs latitude and longitude, but the map has no \"origin\"")
            }
            ExportError::NoWaypoints => write!(f, "there are no waypoints to export"),
            ExportError::BadOption { option, message } => write!(f, "{option} {message}"),
            ExportError::Image(m) => write!(f, "image: {m}"),
        }
    }
}

impl std::error::Error for ExportError {}
