//! # bppt: B-PPT path planning for small UAVs
//!
//! The method of Babiarz & Jaskot, "The Concept of Collision-Free Path Planning of UAV
//! Objects": random positions in a city area, a chain chosen by a selection criterion, a
//! B-spline through it, control points removed where the curve hits a building, and a refit
//! (paper §2, Steps 1 to 9), plus a certified mode whose curves are clear everywhere.
//! [`fly`] then flies a curve with the paper's UAV models (§3, eqs. 8 to 10) and reports the
//! tracking error, the turn rate used, collisions of the flown trajectory, and where the curve
//! is too tight for the UAV ([`timing_law`]).
//!
//! The crate is pure: no clock, no OS entropy, no browser code outside `wasm` (compiled only
//! for `wasm32`). Same map, parameters and seed give the same plan on every target.
//!
//! ```
//! use bppt::{Map, Mode, PlanRequest, Status, plan};
//! let map = Map::from_json_str(r#"{"version": 1, "width": 100, "height": 60,
//!     "start": [5, 30], "goal": [95, 30], "obstacles": [{"x": 40, "y": 10, "w": 20, "h": 40}]}"#).unwrap();
//! let result = plan(&map, &PlanRequest { samples: 400, step: 1.0, seed: 7, mode: Mode::Certified, ..PlanRequest::default() }).unwrap();
//! assert_eq!(result.status, Status::Found);
//! assert!(result.stats.continuous_clear);
//! ```
//!
//! The folders, each standing on the ones listed before it (see `docs/architecture.md`):
//! * [`error`], [`names`], [`limits`]: the request-field error, the enum names and the
//!   resource limits, shared by all.
//! * [`geometry`]: points, vectors, rectangles.
//! * [`curve`]: clamped B-splines and their polynomial pieces.
//! * [`world`]: the map, the collision world built from it, collision checks of a curve.
//! * [`planner`]: the request, the paper's planner and the certified one, and what they report.
//! * [`uav`]: the UAV models, timing law, guidance and the simulated flight of a curve.
//! * [`io`]: geographic frames, importers into a map, exporters of a plan.
//! * `wasm` (only on `wasm32`): the bindings for the page.
#![forbid(unsafe_code)]

pub mod curve;
pub mod error;
pub mod geometry;
pub mod io;
pub mod limits;
pub mod names;
pub mod planner;
pub mod strict_json;
pub mod uav;
pub mod vehicle;
pub mod world;

#[cfg(target_arch = "wasm32")]
pub mod wasm;

pub use curve::BSpline;
pub use geometry::{Point, Rect, Vec2};
pub use io::{Cover, ImportError};
pub use planner::request::{Criterion, Readings};
pub use planner::trace::{FitTrace, Trace};
pub use planner::{Mode, Plan, PlanError, PlanRequest, Planner, RequestError, Stats, Status, plan};
pub use uav::{
    AutopilotGains, CourseModel, Flight, FlightEnd, FlightError, FlightModel, FlightRequest,
    FlightRequestError, PathGenerator, PathTiming, Pose, SixStateModel, TightSection, TimingSample,
    TrajectorySample, fly, fly_from, timing_law,
};
pub use vehicle::{Vehicle, VehicleKind};
pub use world::{Map, MapError, Obstacle, World};
