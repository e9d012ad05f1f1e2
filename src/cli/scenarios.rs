//! Moving AI scenario runs: each line of a `.scen` file planned on its `.map` grid (cells of
//! `cell` metres), and what a user of the plan depends on measured per scenario: found,
//! certified clear, largest curvature against the vehicle's bound, the eq. (10) flight's
//! cross-track error and collisions, length over the grid (octile) optimum, and plan time.
//!
//! The clock is passed in by the caller.

use bppt::io::import::{ImportError, Scenario, import_movingai};
use bppt::uav::flight::vertical::{Boxes, HeightTrack};
use bppt::uav::flight::{fly_over, fly_profiled};
use bppt::{FlightRequest, PlanError, PlanRequest, Planner, Status, World};

/// One scenario's numbers.
#[derive(Clone, Debug, PartialEq)]
pub struct ScenarioRun {
    /// The scenario's line in its file.
    pub line: usize,
    /// How the plan ended.
    pub status: Status,
    /// The curve is clear everywhere (the continuous check).
    pub certified: bool,
    /// The curve's largest curvature, 1/m (proven).
    pub max_curvature: f64,
    /// The tightest curvature the vehicle may fly, 1/m (slowing for it where it can).
    pub bound: f64,
    /// The speed profile's flight time, seconds (NaN when not found).
    pub flight_s: f64,
    /// The flight time over the octile optimum's length at cruise speed (NaN when not found):
    /// the octile optimum is at most 1.083 times the any-angle shortest path, so this is at
    /// least 1 / 1.083 of the time over the any-angle bound.
    pub time_ratio: f64,
    /// The eq. (10) flight's largest distance from the curve, metres (NaN without a flight).
    pub cross_track: f64,
    /// The flight touched nothing and reached the goal.
    pub flown: bool,
    /// Curve length over the scenario's octile optimum (NaN when not found, or when the
    /// optimum is 0: start and goal in one cell).
    pub length_ratio: f64,
    /// Plan time, milliseconds (the planning only: not the flight, not the obstacle index).
    pub plan_ms: f64,
    /// Time to build the obstacle index before the plan, milliseconds (`None` when the
    /// planner kept it from the previous line).
    pub index_ms: Option<f64>,
}

/// Why a scenario could not be run.
#[derive(Debug)]
pub enum ScenarioError {
    /// The map or the scenario line is malformed.
    Import(ImportError),
    /// The plan request was refused.
    Plan(PlanError),
}

impl std::fmt::Display for ScenarioError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            ScenarioError::Import(e) => e.fmt(f),
            ScenarioError::Plan(e) => e.fmt(f),
        }
    }
}

/// Plans scenario `s` on `map_text` at `cell` metres per cell with `request` by `planner`,
/// timing the plan with `clock` (milliseconds), and flies the result with eq. (10) at the
/// request's vehicle. The obstacle index is prepared before the clock starts (as the OMPL
/// harness indexes its obstacles once per map), with the certified search's corner indices
/// (each margin's clear obstacle corners, bucketed); [`Planner`] keeps them from line to line.
pub fn run_scenario(
    planner: &mut Planner,
    map_text: &str,
    s: &Scenario,
    cell: f64,
    request: &PlanRequest,
    clock: &dyn Fn() -> f64,
) -> Result<ScenarioRun, ScenarioError> {
    let map = import_movingai(map_text, Some(s), cell).map_err(ScenarioError::Import)?;
    let t0 = clock();
    let built = planner
        .prepare(&map, request)
        .map_err(ScenarioError::Plan)?;
    let index_ms = built.then(|| clock() - t0);
    let t0 = clock();
    let result = planner.plan(&map, request).map_err(ScenarioError::Plan)?;
    let plan_ms = clock() - t0;
    let bound = request.vehicle.top_curvature();
    let mut run = ScenarioRun {
        line: s.line,
        status: result.status,
        certified: false,
        max_curvature: f64::NAN,
        bound,
        flight_s: f64::NAN,
        time_ratio: f64::NAN,
        cross_track: f64::NAN,
        flown: false,
        length_ratio: f64::NAN,
        plan_ms,
        index_ms,
    };
    let Some(spline) = result
        .spline
        .as_ref()
        .filter(|_| result.status == Status::Found)
    else {
        return Ok(run);
    };
    run.certified = result.stats.continuous_clear;
    run.max_curvature = result.stats.max_curvature;
    // No ratio to an optimum of 0 (start and goal in one cell).
    if s.optimal > 0.0 {
        run.length_ratio = result.stats.length / (s.optimal * cell);
    }
    if let Some(t) = result.stats.flight_time_s {
        run.flight_s = t;
        if s.optimal > 0.0 {
            run.time_ratio = t * request.vehicle.speed / (s.optimal * cell);
        }
    }
    let fr = FlightRequest::of(request.vehicle);
    // A plan with a height profile flies it, checked in 3D against every box.
    let flight = match &result.height {
        Some(h) => fly_over(
            spline,
            &Boxes::new(&map),
            &fr,
            result.profile.as_ref(),
            HeightTrack::of(h),
        ),
        None => fly_profiled(spline, &World::new(&map), &fr, result.profile.as_ref()),
    };
    if let Ok(f) = flight {
        run.cross_track = f.max_cross_track;
        run.flown = f.collision_free && f.reached_goal;
    }
    Ok(run)
}

/// `count` scenario lines spread evenly over `all` (every line when `count >= all.len()`).
pub fn spread(all: &[Scenario], count: usize) -> Vec<&Scenario> {
    if count >= all.len() {
        return all.iter().collect();
    }
    (0..count)
        .map(|i| &all[(i * all.len() + all.len() / 2) / count])
        .collect()
}

/// The finite values, in increasing order.
fn finite_sorted(values: impl Iterator<Item = f64>) -> Vec<f64> {
    let mut v: Vec<f64> = values.filter(|x| x.is_finite()).collect();
    v.sort_by(f64::total_cmp);
    v
}

/// The median of the finite values (NaN when none).
pub fn median(values: impl Iterator<Item = f64>) -> f64 {
    let v = finite_sorted(values);
    if v.is_empty() {
        return f64::NAN;
    }
    let n = v.len();
    if n % 2 == 1 {
        v[n / 2]
    } else {
        0.5 * (v[n / 2 - 1] + v[n / 2])
    }
}

/// The value at rank `⌈q n⌉` of the `n` finite values in increasing order (nearest rank:
/// `q = 0.95` gives the 95th percentile, `q = 1` the largest; NaN when none).
pub fn percentile(values: impl Iterator<Item = f64>, q: f64) -> f64 {
    let v = finite_sorted(values);
    if v.is_empty() {
        return f64::NAN;
    }
    let rank = ((q * v.len() as f64).ceil() as usize).clamp(1, v.len());
    v[rank - 1]
}

/// The table of [`run_scenario`] results: one row per scenario, then the median, the 95th
/// percentile and the worst of each measured column (larger is worse in each: the page's
/// user meets the slow plans, not the median one).
pub fn table(runs: &[ScenarioRun]) -> String {
    let mut out = String::from(
        "| line | status | certified | max κ / bound | cross-track m | flown | length / octile | flight s | time / (octile / v) | plan ms |\n|---|---|---|---|---|---|---|---|---|---|\n",
    );
    for r in runs {
        out.push_str(&format!(
            "| {} | {} | {} | {:.3} | {:.3} | {} | {:.3} | {:.2} | {:.3} | {:.2} |\n",
            r.line,
            r.status.name(),
            yes(r.certified),
            r.max_curvature / r.bound,
            r.cross_track,
            yes(r.flown),
            r.length_ratio,
            r.flight_s,
            r.time_ratio,
            r.plan_ms
        ));
    }
    let found = runs.iter().filter(|r| r.status == Status::Found).count();
    let within = runs
        .iter()
        .filter(|r| r.max_curvature <= r.bound * (1.0 + 1e-9))
        .count();
    out.push_str(&format!(
        "| median ({found}/{} found, {} certified, {within} within bound, {} flown) | | | {:.3} | {:.3} | | {:.3} | {:.2} | {:.3} | {:.2} |\n",
        runs.len(),
        runs.iter().filter(|r| r.certified).count(),
        runs.iter().filter(|r| r.flown).count(),
        median(runs.iter().map(|r| r.max_curvature / r.bound)),
        median(runs.iter().map(|r| r.cross_track)),
        median(runs.iter().map(|r| r.length_ratio)),
        median(runs.iter().map(|r| r.flight_s)),
        median(runs.iter().map(|r| r.time_ratio)),
        median(runs.iter().map(|r| r.plan_ms)),
    ));
    for (label, q) in [("95th percentile", 0.95), ("worst", 1.0)] {
        out.push_str(&format!(
            "| {label} | | | {:.3} | {:.3} | | {:.3} | {:.2} | {:.3} | {:.2} |\n",
            percentile(runs.iter().map(|r| r.max_curvature / r.bound), q),
            percentile(runs.iter().map(|r| r.cross_track), q),
            percentile(runs.iter().map(|r| r.length_ratio), q),
            percentile(runs.iter().map(|r| r.flight_s), q),
            percentile(runs.iter().map(|r| r.time_ratio), q),
            percentile(runs.iter().map(|r| r.plan_ms), q),
        ));
    }
    out
}

fn yes(b: bool) -> &'static str {
    if b { "yes" } else { "no" }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn run(line: usize, plan_ms: f64) -> ScenarioRun {
        ScenarioRun {
            line,
            status: Status::Found,
            certified: true,
            max_curvature: 0.1,
            bound: 0.2,
            flight_s: 10.0,
            time_ratio: 1.0,
            cross_track: line as f64 / 100.0,
            flown: true,
            length_ratio: 1.0,
            plan_ms,
            index_ms: None,
        }
    }

    #[test]
    fn percentiles_are_nearest_ranks_of_the_finite_values() {
        let v = || (1..=20).map(f64::from).chain([f64::NAN]);
        assert_eq!(percentile(v(), 0.95), 19.0);
        assert_eq!(percentile(v(), 1.0), 20.0);
        assert_eq!(percentile(v(), 0.5), 10.0);
        assert_eq!(percentile([7.0].into_iter(), 0.95), 7.0);
        assert!(percentile([f64::NAN].into_iter(), 0.95).is_nan());
    }

    /// Below the median row, the 95th percentile and the worst of every column: plan times
    /// 1 to 20 ms give 19 and 20, cross-tracks 0.01 to 0.20 m give 0.19 and 0.20.
    #[test]
    fn the_table_ends_with_the_median_the_95th_percentile_and_the_worst() {
        let runs: Vec<ScenarioRun> = (1..=20).map(|i| run(i, i as f64)).collect();
        let t = table(&runs);
        let rows: Vec<&str> = t.lines().collect();
        assert_eq!(rows.len(), 2 + 20 + 3, "{t}");
        assert!(rows[22].starts_with("| median (20/20 found"), "{t}");
        assert_eq!(
            rows[23],
            "| 95th percentile | | | 0.500 | 0.190 | | 1.000 | 10.00 | 1.000 | 19.00 |"
        );
        assert_eq!(
            rows[24],
            "| worst | | | 0.500 | 0.200 | | 1.000 | 10.00 | 1.000 | 20.00 |"
        );
    }
}
