//! What a run is asked to do: the planner, its parameters and their limits.

use crate::curve::bspline::MAX_DEGREE;
use crate::error::RequestError;
use crate::limits::{MAX_STEPS_PER_SIDE, Num};
use crate::names::parse_name;
use crate::vehicle::Vehicle;
use crate::world::map::Map;
use serde::{Deserialize, Serialize};
use std::fmt;
use std::str::FromStr;

/// Most positions a request may ask for in total (`L` plus `M` per obstacle).
pub const MAX_TOTAL_SAMPLES: usize = 2_000_000;

/// Most positions of a certified plan in total: its roadmap's edges and searches grow
/// with them (200,000 on a walled-off 1 km map: 5.4 s to say `no_path`; 2,000,000 took 63 s).
pub const MAX_CERTIFIED_SAMPLES: usize = 200_000;

/// Most positions of a PRM plan in total: every neighbour within its radius is joined, so
/// edges grow faster than positions (30,000 on a 1 km map: about 2 s; 100,000: 8 s;
/// 300,000 passed 8 GB).
pub const MAX_PRM_SAMPLES: usize = 30_000;

/// Most iterations of any mode (fit rounds, tree extensions): 1,000,000 RRT extensions take
/// about a second natively on a walled-off 1 km map; 10^8 ran past 20 s.
pub const MAX_ITERATIONS: usize = 1_000_000;

/// Most iterations of RRT-Connect, whose iteration grows two trees and joins them: 10^6
/// took 11.4 s on the same walled-off map, so a quarter of [`MAX_ITERATIONS`] (about 3 s).
pub const MAX_RRT_CONNECT_ITERATIONS: usize = MAX_ITERATIONS / 4;

/// The smallest turn rate accepted, rad/s (a turn radius of 10 km at 1 m/s).
pub use crate::vehicle::MIN_TURN_RATE;

/// The smallest discretization step accepted, metres.
pub const MIN_STEP: f64 = 1e-3;

/// The certified mode's default [`PlanRequest::margin`], metres.
pub const DEFAULT_MARGIN: f64 = 2.0;

/// Neighbours each node of the certified search's roadmap is joined to by default (the `N_x`
/// of eq. (1) as a k-nearest set).
pub const DEFAULT_NEIGHBOURS: usize = 12;

/// Which planner runs.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Mode {
    /// The paper's method, Steps 1 to 9, as printed (for teaching), with any of the
    /// project's [`Readings`] added on request.
    Paper,
    /// The default: a roadmap search and a curve certified clear everywhere and within the
    /// vehicle's curvature bound.
    #[default]
    Certified,
    /// Baseline: a probabilistic roadmap (paper §1.1, eq. (1)): the free positions joined to
    /// every neighbour within `maxdistance`, then a shortest path; the result is the polyline
    /// (a degree-1 spline).
    Prm,
    /// Baseline: a rapidly-exploring random tree (paper §1.2, eq. (2)) grown from the start
    /// toward random grid positions by steps of at most `Δ`; the result is the polyline.
    Rrt,
    /// Baseline: RRT-Connect (Kuffner & LaValle, 2000), two trees grown toward each other.
    RrtConnect,
}

impl Mode {
    /// The names accepted on the command line and in requests.
    pub const NAMES: [&'static str; 5] = [
        Mode::Paper.name(),
        Mode::Certified.name(),
        Mode::Prm.name(),
        Mode::Rrt.name(),
        Mode::RrtConnect.name(),
    ];

    /// The name used in requests.
    pub const fn name(self) -> &'static str {
        match self {
            Mode::Paper => "paper",
            Mode::Certified => "certified",
            Mode::Prm => "prm",
            Mode::Rrt => "rrt",
            Mode::RrtConnect => "rrt_connect",
        }
    }

    /// Whether this is one of the baselines (PRM, RRT, RRT-Connect), whose result is a
    /// polyline (a degree-1 spline) rather than a curve.
    pub const fn is_baseline(self) -> bool {
        matches!(self, Mode::Prm | Mode::Rrt | Mode::RrtConnect)
    }
}

impl FromStr for Mode {
    type Err = String;

    fn from_str(s: &str) -> Result<Self, String> {
        parse_name("mode", s, &Mode::NAMES)
    }
}

/// The selection criterion of Step 5 (paper mode, eq. 3 or 4: [`crate::planner::paper::selection`]).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Criterion {
    /// Eq. (3): the nearest unused position.
    #[default]
    #[serde(alias = "eq3")]
    Nearest,
    /// Eq. (4): of the two nearest unused positions, the one closer to the goal.
    #[serde(alias = "eq4")]
    CloserOfTwo,
}

impl Criterion {
    /// The names accepted on the command line and in requests.
    pub const NAMES: [&'static str; 2] = [Criterion::Nearest.name(), Criterion::CloserOfTwo.name()];

    /// The name used in requests.
    pub const fn name(self) -> &'static str {
        match self {
            Criterion::Nearest => "nearest",
            Criterion::CloserOfTwo => "closer_of_two",
        }
    }
}

impl fmt::Display for Criterion {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}

impl FromStr for Criterion {
    type Err = String;

    fn from_str(s: &str) -> Result<Self, String> {
        parse_name("criterion", s, &Criterion::NAMES)
    }
}

/// The project's readings of the paper that the paper mode adds to the method as printed,
/// each off by default (`docs/paper-reading.md` quotes the sentence each reads and measures
/// its effect). Other modes ignore them.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct Readings {
    /// Step 5: a candidate must also be strictly closer to the goal than the current
    /// position (the chain always progresses).
    pub progress: bool,
    /// Step 7: each span is first checked at points at most `Δ` apart by a bound on its
    /// speed (denser than `Δ` along the arc), before the check at spacing `Δ`.
    pub dense_check: bool,
    /// Step 3: the `L` positions are distinct grid points (drawn without replacement; fewer
    /// when the grid has fewer points), and so are each sub-area's `M`.
    pub distinct: bool,
}

impl Readings {
    /// The names accepted on the command line (`--readings progress,dense_check`).
    pub const NAMES: [&'static str; 3] = ["progress", "dense_check", "distinct"];

    /// Every reading on.
    pub const ALL: Readings = Readings {
        progress: true,
        dense_check: true,
        distinct: true,
    };

    /// Whether none is on (the method as printed).
    pub fn is_none(&self) -> bool {
        *self == Readings::default()
    }
}

impl fmt::Display for Readings {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let on = [self.progress, self.dense_check, self.distinct];
        let names: Vec<&str> = Readings::NAMES
            .iter()
            .zip(on)
            .filter(|(_, on)| *on)
            .map(|(n, _)| *n)
            .collect();
        if names.is_empty() {
            f.write_str("none")
        } else {
            f.write_str(&names.join(","))
        }
    }
}

impl FromStr for Readings {
    type Err = String;

    /// A comma-separated list of [`Readings::NAMES`], `none` or `all`.
    fn from_str(s: &str) -> Result<Self, String> {
        let mut r = Readings::default();
        for name in s.split(',').map(str::trim) {
            match name {
                "none" | "" => {}
                "all" => r = Readings::ALL,
                "progress" => r.progress = true,
                "dense_check" => r.dense_check = true,
                "distinct" => r.distinct = true,
                other => {
                    return Err(format!(
                        "readings must be a comma-separated list of {}, none or all, got '{other}'",
                        Readings::NAMES.join(", ")
                    ));
                }
            }
        }
        Ok(r)
    }
}

/// The parameters of one run.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct PlanRequest {
    /// `L`: random positions over the whole area (Step 3).
    pub samples: usize,
    /// `Δ`: the discretization step, metres: the grid positions lie on and the check spacing.
    pub step: f64,
    /// The seed of every random draw.
    pub seed: u64,
    /// `k`: the spline degree, `1..=7`.
    pub degree: usize,
    /// The selection criterion of Step 5 (paper mode).
    pub criterion: Criterion,
    /// The project's readings the paper mode adds to the method as printed (none by default).
    pub readings: Readings,
    /// `M`: extra positions in the sub-area around each obstacle (§4, Fig. 13).
    pub subarea_samples: usize,
    /// Which planner runs.
    pub mode: Mode,
    /// Most fit/check/prune rounds (paper mode); most tree extensions (RRT, RRT-Connect).
    pub max_iterations: usize,
    /// Roadmap neighbours per node (certified mode).
    pub neighbours: usize,
    /// Extra distance, metres, the certified mode first keeps its path from obstacles, so
    /// that corners can be rounded widely; where the map is narrower it gives way (a margin
    /// for the turn radius, half, none) and the plan reports the margin its search used
    /// (`stats.margin_used`; the distance the curve keeps is `stats.clearance_kept`).
    pub margin: f64,
    /// Record a [`Trace`] for animation.
    pub trace: bool,
    /// The vehicle (eq. (10)): its JSON fields `speed` and `max_turn_rate` stand in the
    /// request's own object. The certified mode keeps the curvature at or below its
    /// [`Vehicle::curvature_bound`] everywhere.
    #[serde(flatten)]
    pub vehicle: Vehicle,
    /// The speed at the start, m/s (`None`: at rest for a vehicle that hovers, else as fast
    /// as the curve allows there).
    pub start_speed: Option<f64>,
    /// The speed at the goal, m/s (`None`: at rest, hovering, for a vehicle that hovers, else
    /// as fast as the curve allows there).
    pub end_speed: Option<f64>,
}

impl Default for PlanRequest {
    fn default() -> Self {
        PlanRequest {
            samples: 200,
            step: 5.0,
            seed: 1,
            degree: 3,
            criterion: Criterion::Nearest,
            readings: Readings::default(),
            subarea_samples: 0,
            mode: Mode::Certified,
            max_iterations: 10_000,
            neighbours: DEFAULT_NEIGHBOURS,
            margin: DEFAULT_MARGIN,
            trace: false,
            vehicle: Vehicle::default(),
            start_speed: None,
            end_speed: None,
        }
    }
}

impl PlanRequest {
    /// The mode's own budget of positions (`total`: `L` plus `M` per obstacle), sized so
    /// that any accepted request answers within seconds natively.
    fn check_mode_budget(&self, total: usize) -> Result<(), RequestError> {
        let (limit, why) = match self.mode {
            Mode::Certified => (MAX_CERTIFIED_SAMPLES, "its roadmap and searches"),
            Mode::Prm => (
                MAX_PRM_SAMPLES,
                "its roadmap joins every neighbour in reach",
            ),
            _ => return Ok(()),
        };
        if total <= limit {
            return Ok(());
        }
        let field = if self.samples > limit {
            "samples"
        } else {
            "subarea_samples"
        };
        Err(RequestError {
            field,
            message: format!(
                "gives {total} positions, over the {} mode's budget of {limit} ({why} grow faster than the positions)",
                self.mode.name()
            ),
        })
    }

    /// The speeds the profile starts and ends at (`None`: as fast as the curve allows): the
    /// request's, or rest for a vehicle that hovers.
    pub fn profile_ends(&self) -> (Option<f64>, Option<f64>) {
        self.vehicle.profile_ends(self.start_speed, self.end_speed)
    }

    /// Checks every parameter against `map` (the total sample count depends on its obstacles).
    pub fn validate(&self, map: &Map) -> Result<(), RequestError> {
        let err = |field, message: String| Err(RequestError { field, message });
        for (field, v) in [
            ("start_speed", self.start_speed),
            ("end_speed", self.end_speed),
        ] {
            let (lo, hi) = (self.vehicle.min_speed, self.vehicle.speed);
            if let Some(v) = v
                && !(v.is_finite() && v >= lo && v <= hi)
            {
                return err(
                    field,
                    format!(
                        "must be a speed in [min_speed = {}, speed = {}] m/s, got {}",
                        Num(lo),
                        Num(hi),
                        Num(v)
                    ),
                );
            }
        }
        if !self.step.is_finite() || self.step < MIN_STEP {
            return err(
                "step",
                format!("must be a number >= {MIN_STEP} m, got {}", Num(self.step)),
            );
        }
        if self.step > map.width.min(map.height) {
            return err(
                "step",
                format!(
                    "must not exceed the area's shorter side ({} m), got {}",
                    Num(map.width.min(map.height)),
                    Num(self.step)
                ),
            );
        }
        let side = map.width.max(map.height);
        if side / self.step > MAX_STEPS_PER_SIDE {
            return err(
                "step",
                format!(
                    "{} m is too fine for a {} m area: {} steps along its longer side, over the limit of {}",
                    Num(self.step),
                    Num(side),
                    Num((side / self.step).ceil()),
                    Num(MAX_STEPS_PER_SIDE)
                ),
            );
        }
        if !(1..=MAX_DEGREE).contains(&self.degree) {
            return err(
                "degree",
                format!("must be in 1..={MAX_DEGREE}, got {}", self.degree),
            );
        }
        let most = if self.mode == Mode::RrtConnect {
            MAX_RRT_CONNECT_ITERATIONS
        } else {
            MAX_ITERATIONS
        };
        if !(1..=most).contains(&self.max_iterations) {
            return err(
                "max_iterations",
                format!(
                    "must be in 1..={most} (the work budget of a plan), got {}",
                    self.max_iterations
                ),
            );
        }
        if !self.margin.is_finite() || self.margin < 0.0 || self.margin > map.width.max(map.height)
        {
            return err(
                "margin",
                format!(
                    "must be a number of metres in [0, {}], got {}",
                    Num(map.width.max(map.height)),
                    Num(self.margin)
                ),
            );
        }
        self.vehicle.validate()?;
        // Every mode answers this one way (they gave a 33 m loop, a 10 m tree path or
        // nothing): there is no path to plan from a point to itself.
        if map.start == map.goal {
            return err(
                "goal",
                format!(
                    "is the start [{}, {}]: there is no path to plan from a point to itself",
                    Num(map.goal.x),
                    Num(map.goal.y)
                ),
            );
        }
        if !(1..=64).contains(&self.neighbours) {
            return err(
                "neighbours",
                format!("must be in 1..=64, got {}", self.neighbours),
            );
        }
        let total = self
            .samples
            .checked_add(self.subarea_samples.saturating_mul(map.obstacles.len()));
        match total {
            Some(t) if self.samples <= MAX_TOTAL_SAMPLES && t <= MAX_TOTAL_SAMPLES => {
                self.check_mode_budget(t)
            }
            _ if self.samples > MAX_TOTAL_SAMPLES => err(
                "samples",
                format!("must be at most {MAX_TOTAL_SAMPLES}, got {}", self.samples),
            ),
            _ => err(
                "subarea_samples",
                format!(
                    "gives {} + {} x {} obstacles positions, more than the {MAX_TOTAL_SAMPLES} allowed",
                    self.samples,
                    self.subarea_samples,
                    map.obstacles.len()
                ),
            ),
        }
    }
}
