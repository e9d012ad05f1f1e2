//! OMPL's side of `bppt experiment compare`: the harness's JSON lines read back, or the harness
//! run from here in rounds that alternate with bppt's, so that both sides' times are taken
//! seconds apart, not minutes (the machine's load changes in between; OMPL's fastest plans
//! take a tenth of a millisecond, and their times move with it).

use super::{Case, CompareOptions, Outcome, export_cases, run_all};
use bppt::PlanRequest;
use serde_json::Value;
use std::io::Write;
use std::path::Path;
use std::process::Command;

/// The harness's planners that stop at their first solution: run in every round.
const FIRST_SOLUTION: &str =
    "RRTConnect,RRTConnect+simplify,RRTConnect+simplify@0.5m,DubinsRRTConnect+simplify,PRM";

/// Its anytime planners, which spend the whole budget: run once.
const ANYTIME: &str = "RRTstar,BITstar";

/// OMPL's runs from the harness's JSON lines in the file at `path`.
pub fn read(path: &str, cases: &[Case]) -> Result<Vec<Outcome>, String> {
    let text = std::fs::read_to_string(path).map_err(|e| format!("cannot read {path}: {e}"))?;
    parse(&text, path, cases, 0)
}

/// The harness's JSON lines (`{"case", "planner", "seed", "found", "length", "ms",
/// "vertices"}`, from `origin`), matched to the cases by id, as runs of `round`.
fn parse(text: &str, origin: &str, cases: &[Case], round: usize) -> Result<Vec<Outcome>, String> {
    let mut out = Vec::new();
    for (i, line) in text
        .lines()
        .enumerate()
        .filter(|(_, l)| !l.trim().is_empty())
    {
        let at = format!("{origin}:{}", i + 1);
        let v: Value = serde_json::from_str(line).map_err(|e| format!("{at}: {e}"))?;
        let field = |k: &str| v.get(k).ok_or(format!("{at}: no '{k}'"));
        let id = field("case")?.as_str().unwrap_or_default();
        let Some(case) = cases.iter().position(|c| c.id == id) else {
            continue; // a case of another run (other --scenarios): not in this table
        };
        out.push(Outcome {
            case,
            round,
            planner: format!("ompl {}", field("planner")?.as_str().unwrap_or("?")),
            found: field("found")?.as_bool().unwrap_or(false),
            length: field("length")?.as_f64().unwrap_or(0.0),
            // Given by the planners whose curves have a bound (Dubins: 1 / radius).
            max_curvature: v.get("max_curvature").and_then(Value::as_f64),
            certified: false,
            ms: field("ms")?.as_f64().unwrap_or(f64::NAN),
            used: field("vertices")?.as_u64().unwrap_or(0) as usize,
        });
    }
    Ok(out)
}

/// Every run of both sides: `opts.rounds` rounds of OMPL's first-solution planners (every seed)
/// then bppt's methods, then OMPL's anytime planners once.
pub fn alternate(
    opts: &CompareOptions,
    harness: &Path,
    cases: &[Case],
) -> Result<Vec<Outcome>, String> {
    // A new file of this process's (not one that was there, nor a link someone left there).
    let file = std::env::temp_dir().join(format!("bppt-compare-{}.txt", std::process::id()));
    std::fs::OpenOptions::new()
        .write(true)
        .create_new(true)
        .open(&file)
        .and_then(|mut f| f.write_all(export_cases(cases).as_bytes()))
        .map_err(|e| format!("cannot write {}: {e}", file.display()))?;
    let ompl = |planners: &str, round: usize| -> Result<Vec<Outcome>, String> {
        let mut out = Vec::new();
        for seed in 1..=opts.seeds {
            out.extend(run_harness(
                harness, &file, seed, opts.time, planners, cases, round,
            )?);
        }
        Ok(out)
    };
    let result = (|| {
        // Each round runs OMPL's planners, then bppt's; the rows list bppt's first.
        let (mut ours, mut theirs) = (Vec::new(), Vec::new());
        for round in 0..opts.rounds as usize {
            eprintln!("bppt: round {} of {}", round + 1, opts.rounds);
            theirs.extend(ompl(FIRST_SOLUTION, round)?);
            ours.extend(run_all(cases, opts.seeds, round)?);
        }
        eprintln!(
            "bppt: OMPL's anytime planners ({ANYTIME}), {} s a run",
            opts.time
        );
        theirs.extend(ompl(ANYTIME, 0)?);
        ours.append(&mut theirs);
        Ok(ours)
    })();
    let _ = std::fs::remove_file(&file);
    result
}

/// One run of the harness on the cases in `file`.
fn run_harness(
    harness: &Path,
    file: &Path,
    seed: u64,
    time: f64,
    planners: &str,
    cases: &[Case],
    round: usize,
) -> Result<Vec<Outcome>, String> {
    // The turning radius of bppt's default vehicle, for OMPL's Dubins space.
    let d = PlanRequest::default();
    let radius = d.speed / d.max_turn_rate;
    let output = Command::new(harness)
        .arg(file)
        .args(["--seed", &seed.to_string(), "--time", &time.to_string()])
        .args(["--radius", &radius.to_string(), "--planners", planners])
        .output()
        .map_err(|e| format!("cannot run {}: {e}", harness.display()))?;
    if !output.status.success() {
        return Err(format!(
            "{} failed ({}): {}",
            harness.display(),
            output.status,
            String::from_utf8_lossy(&output.stderr).trim()
        ));
    }
    let text = String::from_utf8(output.stdout)
        .map_err(|e| format!("{}: output is not UTF-8: {e}", harness.display()))?;
    parse(&text, &harness.display().to_string(), cases, round)
}
