//! `bppt`: the command-line front end over the planning core (native only; `clap` derive).
//!
//! ```text
//! bppt plan MAP.json [plan options] [--trace] [--json] [--fly [--dt DT] [--model eq8|eq9|eq10]]
//! bppt bench [MAP.json ...] [--samples 100,1000,...] [--steps 0.5,5] [plan options] [--budget-ms T]
//! bppt bench --scenarios MAP.map --scen FILE.scen [--cell M] [--count N] [plan options]
//! bppt import FILE.geojson|FILE.map|FILE.png|FILE.tif [options] [-o MAP.json]
//! bppt export MAP.json --format geojson|plan|wpl|csv|svg|png [plan and mission options] [-o FILE]
//! bppt experiment paper [--seeds N] [--threads T] [-o FILE.md] [--json FILE.json]
//! bppt experiment compare [--seeds N] [--scenarios K] [--images K] [--ompl FILE] [-o FILE.md]
//! ```
//! Every command has `--help` and `--version`. Bad input exits with status 2 and one line on
//! stderr naming the problem: clap's usage errors, folded onto one line, and the core's
//! validation errors, as `bppt: ...`.

use bppt::uav::flight::vertical::{Boxes, HeightTrack};
use bppt::uav::flight::{fly_over, fly_profiled};
use bppt::{Flight, FlightModel, FlightRequest, Map, Plan, PlanRequest, World, plan};
use clap::error::ErrorKind;
use clap::{Args, Parser, Subcommand};

mod bench;
mod compare;
mod experiment;
mod figures;
mod files;
mod io_commands;
mod options;
mod scenarios;

use options::RequestOptions;
use serde_json::Value;
use std::process::ExitCode;
use std::time::Instant;

/// `println!` that ends the program quietly when stdout is closed (`bppt plan ... | head`).
macro_rules! out {
    ($($arg:tt)*) => { $crate::cli::emit(&format!($($arg)*)) };
}
use out;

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

/// B-PPT path planning for small UAVs (Babiarz & Jaskot): plan, fly, import and export.
#[derive(Parser, Debug)]
#[command(name = "bppt", version, propagate_version = true)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand, Debug)]
enum Command {
    /// Plan a path on a map (and fly it with --fly)
    Plan(PlanArgs),
    /// Plan times over L and Δ, or Moving AI scenarios planned and flown (--scenarios)
    Bench(bench::BenchArgs),
    /// A GeoJSON, Moving AI .map, occupancy PNG or GeoTIFF file into a map
    Import(io_commands::ImportArgs),
    /// Plan on a map, then write the path (or the view) in another format
    Export(io_commands::ExportArgs),
    /// The paper's §4 reproduced over many seeds, or every planner compared
    Experiment(experiment::ExperimentArgs),
}

/// `bppt plan`'s options.
#[derive(Args, Debug)]
struct PlanArgs {
    /// The map (the project's JSON format)
    #[arg(value_name = "MAP.json")]
    map: String,
    #[command(flatten)]
    request: RequestOptions,
    /// Record what the planner explored (`trace` in the JSON)
    #[arg(long, help_heading = "Output")]
    trace: bool,
    /// Print the result as one JSON object (the contract in README.md)
    #[arg(long, help_heading = "Output")]
    json: bool,
    #[command(flatten)]
    fly: FlyOptions,
}

/// `--fly` and its options.
#[derive(Args, Debug)]
#[command(next_help_heading = "Flight")]
struct FlyOptions {
    /// Fly the curve with the plan's vehicle (adds `flight` to the JSON)
    #[arg(long)]
    fly: bool,
    /// The simulation's time step, seconds
    #[arg(long, value_name = "DT", requires = "fly", allow_hyphen_values = true)]
    dt: Option<f64>,
    /// The UAV model: eq8, eq9 or eq10
    #[arg(long, value_name = "MODEL", requires = "fly")]
    model: Option<FlightModel>,
}

pub fn main() -> ExitCode {
    let cli = match Cli::try_parse() {
        Ok(cli) => cli,
        Err(e) => return usage_error(&e),
    };
    let result = match cli.command {
        Command::Plan(a) => cmd_plan(a),
        Command::Bench(a) => bench::cmd_bench(a),
        Command::Import(a) => io_commands::cmd_import(a),
        Command::Export(a) => io_commands::cmd_export(a),
        Command::Experiment(a) => experiment::cmd_experiment(a),
    };
    match result {
        Ok(()) => ExitCode::SUCCESS,
        Err(message) => {
            eprintln!("bppt: {}", printable(&message));
            ExitCode::from(2)
        }
    }
}

/// Help and version on stdout (exit 0); a usage error as one line on stderr (exit 2).
fn usage_error(e: &clap::Error) -> ExitCode {
    match e.kind() {
        ErrorKind::DisplayHelp => {
            // A closed reader (`| head`) is not an error; a full disk is.
            match files::write_stdout(e.render().to_string().as_bytes()) {
                Ok(()) => ExitCode::SUCCESS,
                Err(message) => {
                    eprintln!("bppt: {message}");
                    ExitCode::from(2)
                }
            }
        }
        // Every command's version is the program's.
        ErrorKind::DisplayVersion => {
            out!("bppt {}", env!("CARGO_PKG_VERSION"));
            ExitCode::SUCCESS
        }
        ErrorKind::DisplayHelpOnMissingArgumentOrSubcommand => {
            let _ = e.print(); // the help, on stderr
            ExitCode::from(2)
        }
        _ => {
            let command = command_named(std::env::args().skip(1));
            eprintln!(
                "bppt: {} (see {command} --help)",
                printable(&one_line(&e.render().to_string()))
            );
            ExitCode::from(2)
        }
    }
}

/// The (sub)command the arguments name, as `bppt experiment paper`.
fn command_named(args: impl Iterator<Item = String>) -> String {
    use clap::CommandFactory;
    let mut command = Cli::command();
    let mut names = vec!["bppt".to_string()];
    for arg in args {
        let Some(sub) = command.find_subcommand(&arg).cloned() else {
            break;
        };
        names.push(sub.get_name().to_string());
        command = sub;
    }
    names.join(" ")
}

/// `text` with its control characters escaped (`\n`, `\u{1b}`): a message stays one line,
/// and text from a file (a key, a label) cannot move the cursor or recolour the terminal.
pub fn printable(text: &str) -> String {
    text.chars()
        .map(|c| {
            if c.is_control() {
                c.escape_default().to_string()
            } else {
                c.to_string()
            }
        })
        .collect()
}

/// Text from elsewhere (another program's stderr) as one printable line: its lines joined
/// with `; `.
pub fn one_line_text(text: &str) -> String {
    let lines: Vec<&str> = text
        .lines()
        .map(str::trim)
        .filter(|l| !l.is_empty())
        .collect();
    printable(&lines.join("; "))
}

/// clap's error text on one line: the message and its tips, without the usage.
fn one_line(text: &str) -> String {
    let mut message = String::new();
    for line in text.lines().map(str::trim).filter(|l| !l.is_empty()) {
        if line.starts_with("Usage:") || line.starts_with("For more information") {
            break;
        }
        let line = line.strip_prefix("error: ").unwrap_or(line);
        if !message.is_empty() {
            message.push_str(if message.ends_with(':') { " " } else { "; " });
        }
        message.push_str(line);
    }
    message
}

fn load_map(path: &str) -> Result<Map, String> {
    let text = files::read_text(path)?;
    Map::from_json_str(&text).map_err(|e| format!("{path}: {e}"))
}

fn cmd_plan(args: PlanArgs) -> Result<(), String> {
    let request = PlanRequest {
        trace: args.trace,
        ..args.request.request()
    };
    let flight_request = flight_request_from(&args.fly, &request)?;
    let path = args.map;
    let map = load_map(&path)?;
    let started = Instant::now();
    let result = plan(&map, &request).map_err(|e| e.to_string())?;
    let plan_ms = started.elapsed().as_secs_f64() * 1e3;
    let flight = flight_request
        .map(|fr| fly_plan(&map, &result, &fr))
        .transpose()?;
    if args.json {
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

/// The JSON contract of `bppt plan --json`: the core's report, the request and the trace.
fn plan_json(result: &Plan, request: &PlanRequest, plan_ms: f64) -> Value {
    let mut out = serde_json::to_value(result.report(plan_ms)).expect("plan serialises");
    out["request"] = serde_json::to_value(request).expect("request serialises");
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
            None => match s.clearance_kept {
                Some(d) => out!(
                    "  clear everywhere (continuous check to 1 mm), {d:.3} m from the nearest obstacle at least (proven)"
                ),
                None => out!("  clear everywhere (continuous check to 1 mm)"),
            },
            Some(p) => out!(
                "  WARNING: clear at every check point, but the curve cuts an obstacle between them near [{:.2}, {:.2}]: do not fly it",
                p.x,
                p.y
            ),
        }
        let v = &request.vehicle;
        let verdict = if s.flyable { "flyable" } else { "NOT flyable" };
        if v.min_speed >= v.speed {
            out!(
                "  {verdict} at {} m/s with a turn rate of {} rad/s: curvature bound {:.4} 1/m (turn radius {:.2} m)",
                v.speed,
                v.max_turn_rate,
                s.curvature_bound,
                1.0 / s.curvature_bound
            );
        } else {
            out!(
                "  {verdict} at up to {} m/s with a turn rate of {} rad/s, {} m/s² along the path and {} m/s² across it, at least {} m/s",
                v.speed,
                v.max_turn_rate,
                v.max_accel,
                v.max_lateral_accel,
                v.min_speed
            );
        }
        if let Some(p) = &result.profile {
            let slow = p.slow_sections();
            let least = slow.iter().map(|x| x.speed).fold(v.speed, f64::min);
            let places = if slow.is_empty() {
                "at full speed between the ends".to_string()
            } else {
                format!(
                    "slows to {least:.2} m/s at the tightest of {} corner(s)",
                    slow.len()
                )
            };
            out!(
                "  speed profile: flight time {:.2} s ({:.2} m at up to {} m/s), {places}",
                p.duration(),
                p.length(),
                v.speed
            );
        }
    }
    if let Some(h) = &result.height {
        let around = h
            .around_flight_time_s
            .map_or("no plan".to_string(), |t| format!("{t:.2} s"));
        out!(
            "  over {} building(s): from {} m up to {:.1} m, at least {:.2} m above their roofs (proven); round them: {around}",
            h.overflown.len(),
            h.cruise_altitude,
            h.top_altitude,
            h.roof_margin.unwrap_or(f64::NAN)
        );
    }
    if request.mode == bppt::Mode::Certified && s.roadmap_nodes > 0 {
        out!(
            "  roadmap: {} positions (with obstacle corners), {} edges tested, {} densification round(s), search margin {} m",
            s.roadmap_nodes,
            s.roadmap_edges,
            s.densify_rounds,
            s.margin_used
        );
    }
    out!("  plan time {plan_ms:.3} ms");
}

/// `--fly` and its options, validated; `None` without `--fly`. The vehicle (speed and turn
/// rate) is the plan's, so the curve is flown by the vehicle it was planned for.
fn flight_request_from(
    args: &FlyOptions,
    plan: &PlanRequest,
) -> Result<Option<FlightRequest>, String> {
    if !args.fly {
        return Ok(None);
    }
    let d = FlightRequest::of(plan.vehicle);
    let r = FlightRequest {
        dt: args.dt.unwrap_or(d.dt),
        model: args.model.unwrap_or(d.model),
        ..d
    };
    // The vehicle is checked with the plan request, which names it as the user gave it.
    plan.vehicle.validate().map_err(|e| e.to_string())?;
    r.validate().map_err(|e| e.to_string())?;
    Ok(Some(r))
}

/// The flight of the plan's curve (`None` when no curve was found).
fn fly_plan(map: &Map, result: &Plan, request: &FlightRequest) -> Result<Option<Flight>, String> {
    result
        .spline
        .as_ref()
        .map(|s| {
            // A plan with a height profile flies it, checked against every box in 3D.
            match &result.height {
                Some(h) => fly_over(
                    s,
                    &Boxes::new(map),
                    request,
                    result.profile.as_ref(),
                    HeightTrack::of(h),
                ),
                None => fly_profiled(s, &World::new(map), request, result.profile.as_ref()),
            }
        })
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
    if let Some(pd) = f.profile_duration_s {
        out!(
            "  flown by the speed profile: {:.2} s flown against {pd:.2} s planned, up to {:.2} m/s",
            f.duration_s,
            f.max_speed_flown
        );
    }
    if let (Some(h_c), Some(last)) = (f.altitude, f.trajectory.last()) {
        let sh = last.speed_height.unwrap_or_default();
        out!(
            "  autopilot (eq8): speed {:.2} m/s and height {:.2} m at the end (commanded {} m/s, {h_c} m)",
            sh.v,
            sh.h,
            f.speed
        );
    }
    if let Some(v) = &f.vertical {
        let roofs = v
            .least_height_above_roofs
            .map_or("over no roof".to_string(), |h| {
                format!("at least {h:.2} m above the roofs passed over")
            });
        out!(
            "  height profile flown: within {:.3} m of h(s), {:.1} to {:.1} m, {roofs}, climb up to {:.2} m/s, descent up to {:.2} m/s (checked in 3D against every box, clearance {} m)",
            v.max_height_error,
            v.height_range[0],
            v.height_range[1],
            v.max_climb_rate,
            v.max_descent_rate,
            v.clearance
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

#[cfg(test)]
mod tests {
    use super::*;
    use clap::CommandFactory;

    #[test]
    fn the_command_table_is_consistent() {
        Cli::command().debug_assert();
    }

    #[test]
    fn a_usage_error_folds_onto_one_line_naming_the_option_and_the_value() {
        let e = Cli::try_parse_from(["bppt", "plan", "m.json", "--samples", "many"]).unwrap_err();
        assert_eq!(
            one_line(&e.render().to_string()),
            "invalid value 'many' for '--samples <L>': invalid digit found in string"
        );
        let args = ["experiment", "paper", "--seeds", "0"].map(String::from);
        assert_eq!(command_named(args.into_iter()), "bppt experiment paper");
    }
}
