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
#![forbid(unsafe_code)]

pub mod bspline;
pub mod certify;
pub mod check;
pub mod flight;
pub mod guidance;
pub mod export;
pub mod geo;
pub mod import;
pub mod map;
pub mod neighbors;
pub mod pieces;
pub mod planner;
pub mod point;
pub mod rect;
pub mod rk4;
pub mod roadmap;
pub mod sampling;
pub mod selection;
pub mod timing;
pub mod trace;
pub mod uav;
pub mod world;

#[cfg(target_arch = "wasm32")]
pub mod wasm;

pub use bspline::BSpline;
pub use flight::{Flight, FlightEnd, FlightError, FlightModel, FlightRequest, FlightRequestError, fly, fly_from};
pub use import::{Cover, ImportError};
pub use map::{Map, MapError, Obstacle};
pub use planner::{Mode, Plan, PlanError, PlanRequest, RequestError, Stats, Status, plan};
pub use point::{Point, Vec2};
pub use rect::Rect;
pub use selection::Criterion;
pub use timing::{PathTiming, TightSection, TimingSample, timing_law};
pub use trace::{FitTrace, Trace};
pub use uav::{AutopilotGains, CourseModel, PathGenerator, Pose, SixStateModel};
pub use world::World;
