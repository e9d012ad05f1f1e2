//! `bppt bench`: the median plan time over `L` and `Δ` on maps, and `bppt bench --scenarios`:
//! Moving AI scenario lines planned and flown, one row each (see [`super::scenarios`]).

use super::options::{PlanOptions, VehicleOptions};
use super::{files, load_map, out, scenarios};
use bppt::{Map, PlanRequest, plan};
use clap::Args;
use std::time::Instant;

/// `L` of the plain bench when `--samples` is not given.
const DEFAULT_SAMPLES: [usize; 4] = [100, 1000, 10_000, 100_000];

/// `Δ` of the plain bench when `--steps` is not given, metres.
const DEFAULT_STEPS: [f64; 2] = [0.5, 5.0];

/// `bppt bench`'s options.
#[derive(Args, Debug)]
pub struct BenchArgs {
    /// The maps (default: the paper's two areas)
    #[arg(value_name = "MAP.json", conflicts_with = "scenarios")]
    maps: Vec<String>,
    /// L: comma-separated counts of positions (one with --scenarios) [default: 100,1000,10000,100000]
    #[arg(long, value_name = "L,...", value_delimiter = ',')]
    samples: Vec<usize>,
    /// Δ: comma-separated steps in metres (one with --scenarios) [default: 0.5,5]
    #[arg(
        long,
        visible_alias = "step",
        value_name = "D,...",
        value_delimiter = ','
    )]
    steps: Vec<f64>,
    /// Milliseconds per case: runs go on (seeds 1, 2, ...) until it is spent (3 to 200 runs)
    #[arg(
        long,
        value_name = "T",
        default_value_t = 300.0,
        conflicts_with = "scenarios"
    )]
    budget_ms: f64,
    /// A Moving AI .map grid: plan and fly the lines of --scen on it
    #[arg(long, value_name = "MAP.map", requires = "scen")]
    scenarios: Option<String>,
    /// The Moving AI .scen file of --scenarios
    #[arg(long, value_name = "FILE.scen", requires = "scenarios")]
    scen: Option<String>,
    /// The grid's cell size, metres
    #[arg(long, value_name = "M", default_value_t = 2.0, requires = "scenarios")]
    cell: f64,
    /// Scenario lines, spread evenly over the file
    #[arg(long, value_name = "N", default_value_t = 20, requires = "scenarios")]
    count: usize,
    /// A new planner for every scenario line: the obstacle index and the certified search's
    /// corner indices are built again for each line (by default they are kept from line to
    /// line, as while the page's start and goal are dragged), before the clock either way
    #[arg(long, requires = "scenarios")]
    cold: bool,
    #[command(flatten)]
    plan: PlanOptions,
    #[command(flatten)]
    vehicle: VehicleOptions,
}

/// `bppt bench` and `bppt bench --scenarios`.
pub fn cmd_bench(args: BenchArgs) -> Result<(), String> {
    if let (Some(map), Some(scen)) = (&args.scenarios, &args.scen) {
        return cmd_bench_scenarios(&args, map, scen);
    }
    let samples = or_default(&args.samples, &DEFAULT_SAMPLES);
    let steps = or_default(&args.steps, &DEFAULT_STEPS);
    let mut maps = args.maps.clone();
    if maps.is_empty() {
        maps = vec![
            "maps/paper-area-1.json".into(),
            "maps/paper-area-2.json".into(),
        ];
    }
    let mode = args.plan.mode;
    out!(
        "# bppt bench: median plan time over repeated runs (seeds 1, 2, ...), {} mode",
        mode.name()
    );
    out!(
        "# ratio: median / median of the smallest L on the same map and step; L log L ratio for reference"
    );
    out!(
        "{:<28} {:>6} {:>8} {:>6} {:>11} {:>9} {:>9} {:>7} {:>7} {:>8}",
        "map",
        "step",
        "L",
        "runs",
        "median_ms",
        "ratio",
        "LlogL",
        "found",
        "clear",
        "flyable"
    );
    for path in &maps {
        let map = load_map(path)?;
        let name = std::path::Path::new(path)
            .file_name()
            .map_or(path.clone(), |n| n.to_string_lossy().into_owned());
        for &step in &steps {
            let mut base: Option<(usize, f64)> = None;
            for &l in &samples {
                let request = args.plan.request(l, step, &args.vehicle);
                let Case {
                    median,
                    runs,
                    found,
                    clear,
                    flyable,
                } = bench_case(&map, request, args.budget_ms)?;
                let (l0, m0) = *base.get_or_insert((l, median));
                let nlogn = |n: usize| (n.max(2) as f64) * (n.max(2) as f64).ln();
                out!(
                    "{name:<28} {step:>6} {l:>8} {runs:>6} {median:>11.4} {:>9.2} {:>9.2} {:>6.0}% {:>6.0}% {:>7.0}%",
                    median / m0,
                    nlogn(l) / nlogn(l0),
                    100.0 * found as f64 / runs as f64,
                    100.0 * clear as f64 / runs as f64,
                    100.0 * flyable as f64 / runs as f64
                );
            }
        }
    }
    Ok(())
}

fn or_default<T: Copy>(given: &[T], default: &[T]) -> Vec<T> {
    if given.is_empty() { default } else { given }.to_vec()
}

/// The one value of a list option in `bench --scenarios` (the planner's default when absent).
fn single<T: Copy>(values: &[T], option: &str, default: T) -> Result<T, String> {
    match values {
        [] => Ok(default),
        [v] => Ok(*v),
        _ => Err(format!(
            "--scenarios plans with one {option}, got {}",
            values.len()
        )),
    }
}

/// `bppt bench --scenarios`: Moving AI scenario lines planned and flown, one row each.
fn cmd_bench_scenarios(args: &BenchArgs, map_path: &str, scen_path: &str) -> Result<(), String> {
    let d = PlanRequest::default();
    let samples = single(&args.samples, "--samples", d.samples)?;
    let step = single(&args.steps, "--step", d.step)?;
    // Every plan option applies (the seed, L, the vehicle, the mode...).
    let request = args.plan.request(samples, step, &args.vehicle);
    let read = files::read_text;
    let map_text = read(map_path)?;
    let all = bppt::io::import::parse_scenarios(&read(scen_path)?)
        .map_err(|e| format!("{scen_path}: {e}"))?;
    let started = Instant::now();
    let clock = move || started.elapsed().as_secs_f64() * 1e3;
    let mut runs = Vec::new();
    let mut planner = bppt::Planner::default();
    for s in scenarios::spread(&all, args.count) {
        // A line whose start is its goal has no path to plan (the planner refuses it).
        if s.start == s.goal {
            eprintln!(
                "bppt: {scen_path} line {}: skipped, its start is its goal",
                s.line
            );
            continue;
        }
        if args.cold {
            planner = bppt::Planner::default();
        }
        runs.push(
            scenarios::run_scenario(&mut planner, &map_text, s, args.cell, &request, &clock)
                .map_err(|e| format!("{scen_path} line {}: {e}", s.line))?,
        );
    }
    out!(
        "# bppt bench --scenarios {map_path}: {} of {} scenario lines, {} m cells, {} mode, {} m/s, {} rad/s (curvature bound {:.3} 1/m)",
        runs.len(),
        all.len(),
        args.cell,
        request.mode.name(),
        request.vehicle.speed,
        request.vehicle.max_turn_rate,
        request.vehicle.curvature_bound()
    );
    let builds: Vec<f64> = runs.iter().filter_map(|r| r.index_ms).collect();
    out!(
        "# obstacle index (with the corner indices): built {} time(s), {:.2} ms the first, before the plans it serves (not in plan ms)",
        builds.len(),
        builds.first().copied().unwrap_or(0.0)
    );
    out!(
        "# obstacle index and corner indices: {}",
        if args.cold {
            "built for every line (--cold)"
        } else {
            "kept from line to line"
        }
    );
    out!("{}", scenarios::table(&runs));
    Ok(())
}

/// One case of the bench: its median plan time and counts over its runs.
struct Case {
    median: f64,
    runs: usize,
    /// Found a path (the paper mode's notion: clear at its check points).
    found: usize,
    /// Found and clear everywhere, between the check points too.
    clear: usize,
    /// Found, clear everywhere and within the vehicle's curvature bound.
    flyable: usize,
}

/// Runs one case with seeds 1, 2, ... until the time budget is spent (3 to 200 runs).
fn bench_case(map: &Map, request: PlanRequest, budget_ms: f64) -> Result<Case, String> {
    let mut times = Vec::new();
    let (mut found, mut clear, mut flyable) = (0, 0, 0);
    let all = Instant::now();
    while times.len() < 3 || (times.len() < 200 && all.elapsed().as_secs_f64() * 1e3 < budget_ms) {
        let req = PlanRequest {
            seed: times.len() as u64 + 1,
            ..request.clone()
        };
        let t = Instant::now();
        let p = plan(map, &req).map_err(|e| e.to_string())?;
        times.push(t.elapsed().as_secs_f64() * 1e3);
        found += usize::from(p.status == bppt::Status::Found);
        let ok = p.status == bppt::Status::Found;
        clear += usize::from(ok && p.stats.continuous_clear);
        flyable += usize::from(ok && p.stats.flyable);
    }
    times.sort_by(f64::total_cmp);
    let n = times.len();
    let median = if n % 2 == 1 {
        times[n / 2]
    } else {
        0.5 * (times[n / 2 - 1] + times[n / 2])
    };
    Ok(Case {
        median,
        runs: n,
        found,
        clear,
        flyable,
    })
}
