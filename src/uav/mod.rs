//! The vehicle: the UAV models of paper §3, their RK4 integrator, the constant-speed timing
//! law of a curve, path-following guidance and the simulated flight.

pub mod flight;
pub mod flight_curve;
pub mod guidance;
pub mod models;
pub mod rk4;
pub mod timing;

pub use flight::{
    Flight, FlightEnd, FlightError, FlightModel, FlightRequest, FlightRequestError, SpeedHeight,
    TrajectorySample, fly, fly_from, fly_over,
};
pub use models::{AutopilotGains, CourseModel, PathGenerator, Pose, SixStateModel};
pub use timing::{PathTiming, TightSection, TimingSample, timing_law};
