//! The options several commands share, each declared once: what the planner is asked
//! (`plan`, `bench`, `bench --scenarios`, `export`), the vehicle, and the parsers of the
//! comma-separated values (`X,Y`, `LAT,LON`, `WEST,SOUTH,WIDTH,HEIGHT`).
//!
//! Defaults come from the core (`PlanRequest::default()`, `Vehicle::default()`), so the help shows the numbers the
//! planner uses and no default is written twice.

use bppt::io::import::ProjectedExtent;
use bppt::world::map::GeoOrigin;
use bppt::{Criterion, Mode, PlanRequest, Point, Readings, Vehicle, VehicleKind};
use clap::Args;

/// The planner's defaults, for the help and the unset options.
fn d() -> PlanRequest {
    PlanRequest::default()
}

/// `L` and `Δ` of one plan (`bench` takes lists of them instead).
#[derive(Args, Clone, Debug)]
#[command(next_help_heading = "Plan options")]
pub struct Sampling {
    /// L: random positions drawn over the whole area (Step 3)
    #[arg(long, value_name = "L", default_value_t = d().samples)]
    pub samples: usize,
    /// Δ, metres: the grid the positions are drawn on and the check spacing
    #[arg(long, value_name = "D", default_value_t = d().step, allow_hyphen_values = true)]
    pub step: f64,
}

/// What the planner is asked beyond `L`, `Δ` and the vehicle.
#[derive(Args, Clone, Debug)]
#[command(next_help_heading = "Plan options")]
pub struct PlanOptions {
    /// The seed of every random draw
    #[arg(long, value_name = "S", default_value_t = d().seed)]
    pub seed: u64,
    /// k: the spline degree, 1 to 7
    #[arg(long, value_name = "K", default_value_t = d().degree)]
    pub degree: usize,
    /// Step 5's criterion: nearest (eq. 3) or closer_of_two (eq. 4)
    #[arg(long, value_name = "NAME", default_value = d().criterion.name())]
    pub criterion: Criterion,
    /// The project's readings the paper mode adds to the method as printed: none, all, or
    /// any of progress, dense_check, distinct (docs/paper-reading.md)
    #[arg(long, value_name = "LIST", default_value_t = d().readings)]
    pub readings: Readings,
    /// M: extra positions around each obstacle (the paper's §4 sub-areas)
    #[arg(long, value_name = "M", default_value_t = d().subarea_samples)]
    pub subarea_samples: usize,
    /// The planner: certified, paper, prm, rrt or rrt_connect
    #[arg(long, value_name = "MODE", default_value = d().mode.name())]
    pub mode: Mode,
    /// Roadmap neighbours per position (certified mode)
    #[arg(long, value_name = "N", default_value_t = d().neighbours)]
    pub neighbours: usize,
    /// Distance first kept from buildings, metres (certified mode; gives way where narrower)
    #[arg(long, value_name = "M", default_value_t = d().margin, allow_hyphen_values = true)]
    pub margin: f64,
    /// Most fit/check/prune rounds (paper mode), most tree extensions (RRT, RRT-Connect)
    #[arg(long, value_name = "N", default_value_t = d().max_iterations)]
    pub max_iterations: usize,
}

/// The vehicle a plan is shaped for and flown by: a kind, and any of its limits changed.
#[derive(Args, Clone, Debug)]
#[command(next_help_heading = "Vehicle")]
pub struct VehicleOptions {
    /// The vehicle: multirotor (slows for tight corners, hovers at the ends), fixed-wing (a
    /// stall margin), constant (eq. 10 as printed: one speed throughout)
    #[arg(long, value_name = "KIND", default_value_t = VehicleKind::default())]
    pub vehicle: VehicleKind,
    /// The cruise speed v_max, m/s [default: the vehicle's, 5 for a multirotor]
    #[arg(
        long,
        visible_alias = "max-speed",
        value_name = "V",
        allow_hyphen_values = true
    )]
    pub speed: Option<f64>,
    /// The largest turn rate u_max, rad/s (the curvature at cruise is at most u_max / v) [default: 1]
    #[arg(long, value_name = "U", allow_hyphen_values = true)]
    pub max_turn_rate: Option<f64>,
    /// The least speed v_min, m/s [default: 0 for a multirotor, the stall margin of a fixed wing]
    #[arg(long, value_name = "V", allow_hyphen_values = true)]
    pub min_speed: Option<f64>,
    /// The acceleration and braking limit along the path a_max, m/s² [default: 3]
    #[arg(long, value_name = "A", allow_hyphen_values = true)]
    pub max_accel: Option<f64>,
    /// The lateral acceleration limit a_lat (|κ| v² <= a_lat), m/s² [default: 4]
    #[arg(long, value_name = "A", allow_hyphen_values = true)]
    pub max_lateral_accel: Option<f64>,
    /// The largest climb rate, m/s [default: 3 for a multirotor, 2.5 for a fixed wing]
    #[arg(long, value_name = "V", allow_hyphen_values = true)]
    pub max_climb_rate: Option<f64>,
    /// The largest descent rate, m/s [default: 2]
    #[arg(long, value_name = "V", allow_hyphen_values = true)]
    pub max_descent_rate: Option<f64>,
    /// The largest vertical acceleration, m/s² [default: 2 for a multirotor, 1 for a fixed wing]
    #[arg(long, value_name = "A", allow_hyphen_values = true)]
    pub max_vertical_accel: Option<f64>,
    /// The altitude band's floor, metres above the ground [default: 10 for a multirotor, 30 for a fixed wing]
    #[arg(long, value_name = "M", allow_hyphen_values = true)]
    pub min_altitude: Option<f64>,
    /// The altitude band's ceiling, metres above the ground (equal to the floor: never climb) [default: 120]
    #[arg(long, value_name = "M", allow_hyphen_values = true)]
    pub max_altitude: Option<f64>,
    /// The height kept above a roof flown over, metres [default: 5 for a multirotor, 10 for a fixed wing]
    #[arg(long, value_name = "M", allow_hyphen_values = true)]
    pub roof_clearance: Option<f64>,
    /// The speed at the start, m/s [default: at rest for a vehicle that hovers, else free]
    #[arg(long, value_name = "V", allow_hyphen_values = true)]
    pub start_speed: Option<f64>,
    /// The speed at the goal, m/s [default: at rest (hover) for a vehicle that hovers, else free]
    #[arg(long, value_name = "V", allow_hyphen_values = true)]
    pub end_speed: Option<f64>,
}

impl VehicleOptions {
    /// The vehicle, as given (checked with the request it goes into): the kind's, with the
    /// limits given in its place (a constant-speed vehicle's least speed follows its speed).
    pub fn vehicle(&self) -> Vehicle {
        let base = self.vehicle.vehicle();
        let speed = self.speed.unwrap_or(base.speed);
        let turn = self.max_turn_rate.unwrap_or(base.max_turn_rate);
        let base = match self.vehicle {
            VehicleKind::Constant => Vehicle::constant(speed, turn),
            _ => Vehicle {
                speed,
                max_turn_rate: turn,
                ..base
            },
        };
        Vehicle {
            min_speed: self.min_speed.unwrap_or(base.min_speed),
            max_accel: self.max_accel.unwrap_or(base.max_accel),
            max_lateral_accel: self.max_lateral_accel.unwrap_or(base.max_lateral_accel),
            max_climb_rate: self.max_climb_rate.unwrap_or(base.max_climb_rate),
            max_descent_rate: self.max_descent_rate.unwrap_or(base.max_descent_rate),
            max_vertical_accel: self.max_vertical_accel.unwrap_or(base.max_vertical_accel),
            min_altitude: self.min_altitude.unwrap_or(base.min_altitude),
            max_altitude: self.max_altitude.unwrap_or(base.max_altitude),
            roof_clearance: self.roof_clearance.unwrap_or(base.roof_clearance),
            ..base
        }
    }
}

/// Every option of one plan request: `L`, `Δ`, the planner's and the vehicle's.
#[derive(Args, Clone, Debug)]
pub struct RequestOptions {
    #[command(flatten)]
    pub sampling: Sampling,
    #[command(flatten)]
    pub plan: PlanOptions,
    #[command(flatten)]
    pub vehicle: VehicleOptions,
}

impl RequestOptions {
    /// The request (no trace).
    pub fn request(&self) -> PlanRequest {
        let s = &self.sampling;
        self.plan.request(s.samples, s.step, &self.vehicle)
    }
}

impl PlanOptions {
    /// The request of `L` positions at step `Δ` for `vehicle` (no trace).
    pub fn request(&self, samples: usize, step: f64, vehicle: &VehicleOptions) -> PlanRequest {
        PlanRequest {
            samples,
            step,
            seed: self.seed,
            degree: self.degree,
            criterion: self.criterion,
            readings: self.readings,
            subarea_samples: self.subarea_samples,
            mode: self.mode,
            max_iterations: self.max_iterations,
            neighbours: self.neighbours,
            margin: self.margin,
            vehicle: vehicle.vehicle(),
            start_speed: vehicle.start_speed,
            end_speed: vehicle.end_speed,
            trace: false,
        }
    }
}

/// `N` numbers separated by commas (`what` names them in the error).
fn numbers<const N: usize>(s: &str, what: &str) -> Result<[f64; N], String> {
    let parts: Vec<&str> = s.split(',').map(str::trim).collect();
    let wrong = || format!("expects {what}, got '{s}'");
    if parts.len() != N {
        return Err(wrong());
    }
    let mut out = [0.0; N];
    for (o, p) in out.iter_mut().zip(parts) {
        *o = p.parse().map_err(|_| wrong())?;
    }
    Ok(out)
}

/// `X,Y` in metres.
pub fn point(s: &str) -> Result<Point, String> {
    numbers(s, "X,Y in metres").map(|[x, y]| Point::new(x, y))
}

/// `LAT,LON` in degrees.
pub fn origin(s: &str) -> Result<GeoOrigin, String> {
    numbers(s, "LAT,LON in degrees").map(|[lat, lon]| GeoOrigin::new(lat, lon))
}

/// `WEST,SOUTH,WIDTH,HEIGHT` in the data's projected units.
pub fn extent(s: &str) -> Result<ProjectedExtent, String> {
    numbers(s, "WEST,SOUTH,WIDTH,HEIGHT").map(|[west, south, width, height]| ProjectedExtent {
        west,
        south,
        width,
        height,
    })
}

/// Most seeds an experiment accepts.
const MAX_SEEDS: u64 = 100_000;

/// Most threads of an experiment (each has its own stack: a million would exhaust memory).
const MAX_THREADS: u64 = 256;

/// How many threads run an experiment.
#[derive(Args, Clone, Copy, Debug)]
pub struct Threads {
    /// Threads to spread the runs over (0: one per core; at most 256)
    #[arg(long, value_name = "T", default_value_t = 0, value_parser = clap::value_parser!(u64).range(0..=MAX_THREADS))]
    threads: u64,
}

impl Threads {
    /// Runs `f` on that many threads.
    pub fn install<T: Send>(self, f: impl FnOnce() -> T + Send) -> Result<T, String> {
        let pool = rayon::ThreadPoolBuilder::new()
            .num_threads(self.threads as usize)
            .build()
            .map_err(|e| format!("cannot start the threads: {e}"))?;
        Ok(pool.install(f))
    }
}

/// The seeds of an experiment, `1..=seeds`.
pub fn seeds_parser() -> clap::builder::RangedU64ValueParser<u64> {
    clap::value_parser!(u64).range(1..=MAX_SEEDS)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn comma_separated_values_need_their_count_of_numbers() {
        assert_eq!(point("1.5, -2"), Ok(Point::new(1.5, -2.0)));
        assert_eq!(
            point("1,2,3"),
            Err("expects X,Y in metres, got '1,2,3'".into())
        );
        assert!(origin("60.1,x").unwrap_err().contains("LAT,LON"));
        assert_eq!(extent("0,1,2,3").map(|e| e.height), Ok(3.0));
    }
}
