//! `bppt`: the command-line front end over the planning core.
//!
//! ```text
//! bppt plan MAP.json [--samples L] [--step D] [--seed S] [--degree K] [--criterion NAME]
//!                    [--subarea-samples M] [--mode certified|paper|prm|rrt|rrt_connect]
//!                    [--neighbours N] [--max-iterations N] [--speed V] [--max-turn-rate U]
//!                    [--trace] [--json] [--fly [--dt DT] [--model eq8|eq9|eq10]]
//! bppt bench [MAP.json ...] [--samples 100,1000,...] [--steps 0.5,5] [--mode M] [--budget-ms T]
//! bppt bench --scenarios MAP.map --scen FILE.scen [--cell M] [--count N] [--speed V]
//!                    [--max-turn-rate U] [--mode M]
//! bppt experiment paper [--seeds N] [--threads T] [-o FILE.md] [--json FILE.json]
//! bppt experiment compare [--seeds N] [--scenarios K] [--images K] [--ompl FILE] [-o FILE.md]
//! ```
//! Bad input exits with status 2 and one line on stderr naming the problem.

use bppt::{Flight, FlightRequest, Map, Plan, PlanRequest, World, fly, plan};
// The experiments spread their runs over threads (rayon): native only.
#[cfg(not(target_arch = "wasm32"))]
mod compare;
#[cfg(not(target_arch = "wasm32"))]
mod experiment;
#[cfg(not(target_arch = "wasm32"))]
mod figures;
mod files;
mod io_commands;
mod scenarios;

use serde_json::{Value, json};
use std::process::ExitCode;
use std::str::FromStr;
use std::time::Instant;

/// `println!` that ends the program quietly when stdout is closed (`bppt plan ... | head`).
macro_rules! out {
    ($($arg:tt)*) => { emit(&format!($($arg)*)) };
}

fn emit(line: &str) {
    use std::io::Write;
    if let Err(e) = writeln!(std::io::stdout(), "{line}") {
        if e.kind() == std::io::ErrorKind::BrokenPipe {
            std::process::exit(0);
        }
        eprintln!("bppt: cannot write the output: {e}");
        std::process::exit(2);
    }
}

/// `bppt plan`'s usage lines.
const PLAN_USAGE: &str = "  bppt plan MAP.json [--samples L] [--step D] [--seed S] [--degree K]
                     [--criterion nearest|closer_of_two] [--subarea-samples M]
                     [--mode certified|paper|prm|rrt|rrt_connect] [--neighbours N] [--margin M]
                     [--max-iterations N] [--speed V] [--max-turn-rate U]   (the vehicle: shapes the plan)
                     [--trace] [--json] [--fly [--dt DT] [--model eq8|eq9|eq10]]";

/// `bppt bench`'s usage lines.
const BENCH_USAGE: &str =
    "  bppt bench [MAP.json ...] [--samples 100,1000,10000,100000] [--steps 0.5,5]
                     [--mode certified|paper|prm|rrt|rrt_connect] [--budget-ms T]
  bppt bench --scenarios MAP.map --scen FILE.scen [--cell M] [--count N] [plan options]";

/// Every command accepts `--help` (`-h`) and `--version` (`-V`).
const COMMON_USAGE: &str = "  bppt [COMMAND] --help | --version";

/// The usage of one command, or of all (each listed once).
fn usage(command: Option<&str>) -> String {
    let one = match command {
        Some("plan") => PLAN_USAGE,
        Some("bench") => BENCH_USAGE,
        Some("import") => io_commands::IMPORT_USAGE,
        Some("export") => io_commands::EXPORT_USAGE,
        Some("experiment") => return format!("usage:\n{}\n{COMMON_USAGE}", experiment_usage()),
        _ => {
            return format!(
                "usage:\n{PLAN_USAGE}\n{BENCH_USAGE}\n{}\n{}\n{}\n{COMMON_USAGE}",
                io_commands::IMPORT_USAGE,
                io_commands::EXPORT_USAGE,
                experiment_usage()
            );
        }
    };
    format!("usage:\n{one}\n{COMMON_USAGE}")
}

/// `bppt experiment`'s usage lines (none where it is not built).
fn experiment_usage() -> String {
    #[cfg(not(target_arch = "wasm32"))]
    return experiment::usage();
    #[cfg(target_arch = "wasm32")]
    return String::new();
}

pub fn main() -> ExitCode {
    let args: Vec<String> = std::env::args().skip(1).collect();
    match run(args) {
        Ok(()) => ExitCode::SUCCESS,
        Err(message) => {
            eprintln!("bppt: {message}");
            ExitCode::from(2)
        }
    }
}

fn run(args: Vec<String>) -> Result<(), String> {
    let mut args = Args::new(args);
    if args.flag("--version") || args.flag("-V") {
        out!("bppt {}", env!("CARGO_PKG_VERSION"));
        return Ok(());
    }
    let help = args.flag("--help") || args.flag("-h");
    let command = args.next_positional();
    if help {
        out!("{}", usage(command.as_deref()));
        return Ok(());
    }
    match command.as_deref() {
        Some("plan") => cmd_plan(args),
        Some("bench") => cmd_bench(args),
        Some("import") => io_commands::cmd_import(args),
        Some("export") => io_commands::cmd_export(args),
        #[cfg(not(target_arch = "wasm32"))]
        Some("experiment") => experiment::cmd_experiment(args),
        Some("help") => {
            out!("{}", usage(args.next_positional().as_deref()));
            Ok(())
        }
        Some(other) => Err(format!("unknown command '{other}' (see bppt --help)")),
        None => Err("no command given (see bppt --help)".into()),
    }
}

/// A small option parser: `--name value` and `--flag`, positionals in order.
struct Args {
    items: Vec<String>,
}

impl Args {
    fn new(items: Vec<String>) -> Self {
        Args { items }
    }

    fn next_positional(&mut self) -> Option<String> {
        let i = self.items.iter().position(|a| !a.starts_with("--"))?;
        Some(self.items.remove(i))
    }

    fn flag(&mut self, name: &str) -> bool {
        match self.items.iter().position(|a| a == name) {
            Some(i) => {
                self.items.remove(i);
                true
            }
            None => false,
        }
    }

    fn value<T: FromStr>(&mut self, name: &str, what: &str) -> Result<Option<T>, String>
    where
        T::Err: std::fmt::Display,
    {
        let Some(i) = self.items.iter().position(|a| a == name) else {
            return Ok(None);
        };
        if i + 1 >= self.items.len() {
            return Err(format!("{name} needs a value ({what})"));
        }
        let raw = self.items.remove(i + 1);
        self.items.remove(i);
        raw.parse::<T>()
            .map(Some)
            .map_err(|e| format!("{name} expects {what}, got '{raw}': {e}"))
    }

    fn list<T: FromStr>(&mut self, name: &str, what: &str) -> Result<Option<Vec<T>>, String>
    where
        T::Err: std::fmt::Display,
    {
        let Some(raw) = self.value::<String>(name, what)? else {
            return Ok(None);
        };
        raw.split(',')
            .map(|s| {
                s.trim()
                    .parse::<T>()
                    .map_err(|e| format!("{name} expects {what}, got '{s}': {e}"))
            })
            .collect::<Result<_, _>>()
            .map(Some)
    }

    fn finish(self) -> Result<(), String> {
        match self.items.first() {
            Some(a) => Err(format!("unexpected argument '{a}' (see bppt --help)")),
            None => Ok(()),
        }
    }
}

fn load_map(path: &str) -> Result<Map, String> {
    let text = files::read_text(path)?;
    Map::from_json_str(&text).map_err(|e| format!("{path}: {e}"))
}

fn request_from(args: &mut Args) -> Result<PlanRequest, String> {
    let d = PlanRequest::default();
    Ok(PlanRequest {
        samples: args
            .value("--samples", "a whole number of positions")?
            .unwrap_or(d.samples),
        step: args.value("--step", "a step in metres")?.unwrap_or(d.step),
        seed: args.value("--seed", "a whole number")?.unwrap_or(d.seed),
        degree: args
            .value("--degree", "a degree 1..=7")?
            .unwrap_or(d.degree),
        criterion: args
            .value("--criterion", "a criterion name")?
            .unwrap_or(d.criterion),
        subarea_samples: args
            .value("--subarea-samples", "a whole number of positions")?
            .unwrap_or(d.subarea_samples),
        mode: args.value("--mode", "a mode name")?.unwrap_or(d.mode),
        max_iterations: args
            .value("--max-iterations", "a whole number")?
            .unwrap_or(d.max_iterations),
        neighbours: args
            .value("--neighbours", "a whole number")?
            .unwrap_or(d.neighbours),
        margin: args
            .value("--margin", "a distance in metres")?
            .unwrap_or(d.margin),
        speed: args.value("--speed", "a speed in m/s")?.unwrap_or(d.speed),
        max_turn_rate: args
            .value("--max-turn-rate", "a turn rate in rad/s")?
            .unwrap_or(d.max_turn_rate),
        trace: args.flag("--trace"),
    })
}

fn cmd_plan(mut args: Args) -> Result<(), String> {
    let path = args.next_positional().ok_or("plan needs a MAP.json")?;
    let request = request_from(&mut args)?;
    let flight_request = flight_request_from(&mut args, &request)?;
    let as_json = args.flag("--json");
    args.finish()?;
    let map = load_map(&path)?;
    let started = Instant::now();
    let result = plan(&map, &request).map_err(|e| e.to_string())?;
    let plan_ms = started.elapsed().as_secs_f64() * 1e3;
    let flight = flight_request
        .map(|fr| fly_plan(&map, &result, &fr))
        .transpose()?;
    if as_json {
        let mut out = plan_json(&result, &request, plan_ms);
        if let Some(f) = &flight {
            out["flight"] = serde_json::to_value(f).expect("flight serialises");
        }
        out!("{out}");
    } else {
        print_summary(&path, &result, &request, plan_ms);
        if let Some(f) = &flight {
            print_flight(f.as_ref());
        }
    }
    Ok(())
}

/// The JSON contract of `bppt plan --json`.
fn plan_json(result: &Plan, request: &PlanRequest, plan_ms: f64) -> Value {
    let mut stats = serde_json::to_value(&result.stats).expect("stats serialise");
    stats["plan_ms"] = json!(plan_ms);
    let mut out = json!({
        "status": result.status.name(),
        "spline": result.spline,
        "stats": stats,
        "request": request,
    });
    if let Some(reason) = &result.reason {
        out["reason"] = json!(reason);
    }
    if let Some(trace) = &result.trace {
        out["trace"] = serde_json::to_value(trace).expect("trace serialises");
    }
    out
}

fn print_summary(path: &str, result: &Plan, request: &PlanRequest, plan_ms: f64) {
    let s = &result.stats;
    out!(
        "{path}: {} ({} mode, seed {})",
        result.status.name(),
        request.mode.name(),
        request.seed
    );
    if let Some(reason) = &result.reason {
        out!("  {reason}");
    }
    out!(
        "  positions: {} drawn, {} free, {} selected, {} used by the final curve",
        s.samples,
        s.free_samples,
        s.selected,
        s.positions_used
    );
    out!(
        "  iterations: {}, control points removed: {}",
        s.iterations,
        s.removed
    );
    if result.spline.is_some() {
        out!(
            "  length {:.2} m, max curvature {:.4} 1/m, {} check points at {} m",
            s.length,
            s.max_curvature,
            s.check_points,
            request.step
        );
        match s.corner_cut_at {
            None => out!("  clear everywhere (continuous check to 1 mm)"),
            Some(p) => out!(
                "  WARNING: clear at every check point, but the curve cuts an obstacle between them near [{:.2}, {:.2}]: do not fly it",
                p.x,
                p.y
            ),
        }
        let verdict = if s.flyable { "flyable" } else { "NOT flyable" };
        out!(
            "  {verdict} at {} m/s with a turn rate of {} rad/s: curvature bound {:.4} 1/m (turn radius {:.2} m)",
            request.speed,
            request.max_turn_rate,
            s.curvature_bound,
            1.0 / s.curvature_bound
        );
    }
    if request.mode == bppt::Mode::Certified && s.roadmap_nodes > 0 {
        out!(
            "  roadmap: {} positions (with obstacle corners), {} edges tested, {} densification round(s), margin kept {} m",
            s.roadmap_nodes,
            s.roadmap_edges,
            s.densify_rounds,
            s.margin_used
        );
    }
    out!("  plan time {plan_ms:.3} ms");
}

fn cmd_bench(mut args: Args) -> Result<(), String> {
    if let Some(map_path) = args.value::<String>("--scenarios", "a Moving AI .map file")? {
        return cmd_bench_scenarios(args, &map_path);
    }
    let samples: Vec<usize> = args
        .list("--samples", "a comma-separated list of counts")?
        .unwrap_or(vec![100, 1000, 10_000, 100_000]);
    let steps: Vec<f64> = args
        .list("--steps", "a comma-separated list of steps in metres")?
        .unwrap_or(vec![0.5, 5.0]);
    let mode: bppt::Mode = args.value("--mode", "a mode name")?.unwrap_or_default();
    let budget_ms: f64 = args
        .value("--budget-ms", "milliseconds per case")?
        .unwrap_or(300.0);
    let mut maps = Vec::new();
    while let Some(p) = args.next_positional() {
        maps.push(p);
    }
    args.finish()?;
    if maps.is_empty() {
        maps = vec![
            "maps/paper-area-1.json".into(),
            "maps/paper-area-2.json".into(),
        ];
    }
    out!(
        "# bppt bench: median plan time over repeated runs (seeds 1, 2, ...), {} mode",
        mode.name()
    );
    out!(
        "# ratio: median / median of the smallest L on the same map and step; L log L ratio for reference"
    );
    out!(
        "{:<28} {:>6} {:>8} {:>6} {:>11} {:>9} {:>9} {:>7} {:>8}",
        "map",
        "step",
        "L",
        "runs",
        "median_ms",
        "ratio",
        "LlogL",
        "found",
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
                let (median, runs, found, flyable) = bench_case(
                    &map,
                    PlanRequest {
                        samples: l,
                        step,
                        mode,
                        ..PlanRequest::default()
                    },
                    budget_ms,
                )?;
                let (l0, m0) = *base.get_or_insert((l, median));
                let nlogn = |n: usize| (n.max(2) as f64) * (n.max(2) as f64).ln();
                out!(
                    "{name:<28} {step:>6} {l:>8} {runs:>6} {median:>11.4} {:>9.2} {:>9.2} {:>6.0}% {:>7.0}%",
                    median / m0,
                    nlogn(l) / nlogn(l0),
                    100.0 * found as f64 / runs as f64,
                    100.0 * flyable as f64 / runs as f64
                );
            }
        }
    }
    Ok(())
}

/// `bppt bench --scenarios`: Moving AI scenario lines planned and flown, one row each.
fn cmd_bench_scenarios(mut args: Args, map_path: &str) -> Result<(), String> {
    let scen_path: String = args
        .value("--scen", "a Moving AI .scen file")?
        .ok_or("--scenarios needs --scen FILE.scen")?;
    let cell: f64 = args
        .value("--cell", "a cell size in metres")?
        .unwrap_or(2.0);
    let count: usize = args
        .value("--count", "a number of scenarios")?
        .unwrap_or(20);
    // Every plan option applies (the seed, L, the vehicle, the mode...).
    let request = request_from(&mut args)?;
    args.finish()?;
    let read = files::read_text;
    let map_text = read(map_path)?;
    let all = bppt::io::import::parse_scenarios(&read(&scen_path)?)
        .map_err(|e| format!("{scen_path}: {e}"))?;
    let started = Instant::now();
    let clock = move || started.elapsed().as_secs_f64() * 1e3;
    let mut runs = Vec::new();
    for s in scenarios::spread(&all, count) {
        runs.push(
            scenarios::run_scenario(&map_text, s, cell, &request, &clock)
                .map_err(|e| format!("{scen_path} line {}: {e}", s.line))?,
        );
    }
    out!(
        "# bppt bench --scenarios {map_path}: {} of {} scenario lines, {cell} m cells, {} mode, {} m/s, {} rad/s (curvature bound {:.3} 1/m)",
        runs.len(),
        all.len(),
        request.mode.name(),
        request.speed,
        request.max_turn_rate,
        request.max_turn_rate / request.speed
    );
    out!("{}", scenarios::table(&runs));
    Ok(())
}

/// Runs one case with seeds 1, 2, ... until the time budget is spent (3 to 200 runs):
/// the median time, the runs, how many found a path and how many of those are flyable (clear
/// everywhere and within the vehicle's curvature bound).
fn bench_case(
    map: &Map,
    request: PlanRequest,
    budget_ms: f64,
) -> Result<(f64, usize, usize, usize), String> {
    let mut times = Vec::new();
    let (mut found, mut flyable) = (0, 0);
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
        flyable += usize::from(p.status == bppt::Status::Found && p.stats.flyable);
    }
    times.sort_by(f64::total_cmp);
    let n = times.len();
    let median = if n % 2 == 1 {
        times[n / 2]
    } else {
        0.5 * (times[n / 2 - 1] + times[n / 2])
    };
    Ok((median, n, found, flyable))
}

/// `--fly` and its options, validated; `None` without `--fly`. The vehicle (speed and turn
/// rate) is the plan's, so the curve is flown by the vehicle it was planned for.
fn flight_request_from(
    args: &mut Args,
    plan: &PlanRequest,
) -> Result<Option<FlightRequest>, String> {
    let d = FlightRequest {
        speed: plan.speed,
        max_turn_rate: Some(plan.max_turn_rate),
        ..FlightRequest::default()
    };
    let dt = args.value("--dt", "a time step in seconds")?;
    let model = args.value("--model", "a model name")?;
    if !args.flag("--fly") {
        return if dt.is_none() && model.is_none() {
            Ok(None)
        } else {
            Err("--dt and --model need --fly".into())
        };
    }
    let r = FlightRequest {
        dt: dt.unwrap_or(d.dt),
        model: model.unwrap_or(d.model),
        ..d
    };
    // The vehicle is checked with the plan request, which names it as the user gave it.
    plan.validate_vehicle().map_err(|e| e.to_string())?;
    r.validate().map_err(|e| e.to_string())?;
    Ok(Some(r))
}

/// The flight of the plan's curve (`None` when no curve was found).
fn fly_plan(map: &Map, result: &Plan, request: &FlightRequest) -> Result<Option<Flight>, String> {
    result
        .spline
        .as_ref()
        .map(|s| fly(s, &World::new(map), request))
        .transpose()
        .map_err(|e| e.to_string())
}

fn print_flight(flight: Option<&Flight>) {
    let Some(f) = flight else {
        out!("  flight: no curve to fly");
        return;
    };
    let how = if f.reached_goal {
        "reached the goal"
    } else {
        "did not reach the goal"
    };
    let clear = if f.collision_free {
        "collision-free".to_string()
    } else {
        format!(
            "hits an obstacle at t = {:.2} s",
            f.collision_at.unwrap_or(0.0)
        )
    };
    out!(
        "  flight ({}, {} m/s, u_max {:.3} rad/s): {how} in {:.2} s, cross-track max {:.3} m rms {:.3} m, |u| max {:.3} rad/s, {clear}",
        f.model.name(),
        f.speed,
        f.turn_rate_limit,
        f.duration_s,
        f.max_cross_track,
        f.rms_cross_track,
        f.max_turn_rate
    );
    if let (Some(h_c), Some(last)) = (f.altitude, f.trajectory.last()) {
        let sh = last.speed_height.unwrap_or_default();
        out!(
            "  autopilot (eq8): speed {:.2} m/s and height {:.2} m at the end (commanded {} m/s, {h_c} m)",
            sh.v,
            sh.h,
            f.speed
        );
    }
    let t = &f.timing;
    if !t.feasible {
        out!(
            "  curve too tight in {} section(s): max curvature {:.4} > u_max / v = {:.4} 1/m",
            t.tight_sections.len(),
            t.max_curvature,
            t.curvature_limit
        );
    }
}
