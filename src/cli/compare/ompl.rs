//! OMPL's side of `bppt experiment compare`: the harness's JSON lines read back, or the harness
//! run from here in rounds that alternate with bppt's, so that both sides' times are taken
//! seconds apart, not minutes (the machine's load changes in between; OMPL's fastest plans
//! take a tenth of a millisecond, and their times move with it).

use super::{Case, CompareOptions, Outcome, export_cases, run_all};
use serde_json::Value;
use std::io::{Read, Write};
use std::path::Path;
use std::process::{Command, Stdio};
use std::sync::mpsc;
use std::time::{Duration, Instant};

/// The harness's planners that stop at their first solution: run in every round.
const FIRST_SOLUTION: &str =
    "RRTConnect,RRTConnect+simplify,RRTConnect+simplify@0.5m,DubinsRRTConnect+simplify,PRM";

/// Its anytime planners, which spend the whole budget: run once.
const ANYTIME: &str = "RRTstar,BITstar";

/// OMPL's runs from the harness's JSON lines in the file at `path`.
pub fn read(path: &str, cases: &[Case]) -> Result<Vec<Outcome>, String> {
    let text = crate::cli::files::read_text(path)?;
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
            // The harness checks every polyline exactly and reports only clear ones found.
            clear: field("found")?.as_bool().unwrap_or(false),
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
    let d = bppt::Vehicle::default();
    let radius = d.speed / d.max_turn_rate;
    let runs = cases.len() as f64 * planners.split(',').count() as f64;
    let deadline = Duration::from_secs_f64(HARNESS_GRACE_S + 2.0 * runs * time);
    let mut child = Command::new(harness)
        .arg(file)
        .args(["--seed", &seed.to_string(), "--time", &time.to_string()])
        .args(["--radius", &radius.to_string(), "--planners", planners])
        .stdin(Stdio::null())
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .map_err(|e| format!("cannot run {}: {e}", harness.display()))?;
    let name = harness.display().to_string();
    let (status, stdout, stderr) = wait_bounded(&mut child, deadline, &name)?;
    if !status.success() {
        return Err(format!(
            "{name} failed ({status}): {}",
            crate::cli::one_line_text(&String::from_utf8_lossy(&stderr))
        ));
    }
    let text =
        String::from_utf8(stdout).map_err(|e| format!("{name}: output is not UTF-8: {e}"))?;
    parse(&text, &harness.display().to_string(), cases, round)
}

/// Seconds a harness run may take beyond twice its planners' budgets.
const HARNESS_GRACE_S: f64 = 30.0;

/// Most bytes of a harness's stderr kept for its error message.
const HARNESS_STDERR_BYTES: u64 = 64 * 1024;

/// The child's exit status, stdout (at most [`bppt::limits::MAX_INPUT_BYTES`]) and the
/// start of its stderr; killed and refused when it outlives `deadline` or writes more.
fn wait_bounded(
    child: &mut std::process::Child,
    deadline: Duration,
    name: &str,
) -> Result<(std::process::ExitStatus, Vec<u8>, Vec<u8>), String> {
    /// Sends the first `limit + 1` bytes (or all, at the end), then drops the rest, so
    /// that the child never blocks on a full pipe.
    fn drain(r: impl Read + Send + 'static, limit: u64) -> mpsc::Receiver<Vec<u8>> {
        let (tx, rx) = mpsc::channel();
        std::thread::spawn(move || {
            let mut bytes = Vec::new();
            let mut r = r.take(limit + 1);
            let _ = r.read_to_end(&mut bytes);
            let _ = tx.send(bytes);
            let _ = std::io::copy(&mut r.into_inner(), &mut std::io::sink());
        });
        rx
    }
    let limit = bppt::limits::MAX_INPUT_BYTES;
    let out = drain(child.stdout.take().expect("piped"), limit);
    let err = drain(child.stderr.take().expect("piped"), HARNESS_STDERR_BYTES);
    let started = Instant::now();
    let stop = |child: &mut std::process::Child, why: String| {
        let _ = child.kill();
        let _ = child.wait();
        Err(format!("{name} {why}: stopped"))
    };
    let mut stdout = None;
    loop {
        if stdout.is_none() {
            stdout = out.try_recv().ok();
        }
        if stdout.as_ref().is_some_and(|b| b.len() as u64 > limit) {
            return stop(child, format!("wrote more than {limit} bytes of results"));
        }
        let status = child.try_wait().map_err(|e| format!("{name}: {e}"))?;
        let left = deadline.saturating_sub(started.elapsed());
        if left.is_zero() {
            return stop(
                child,
                format!("did not finish within {} s", deadline.as_secs()),
            );
        }
        if let Some(status) = status {
            // Its output ends with it (unless a child of its own holds the pipe open).
            let stdout = match stdout {
                Some(b) => b,
                None => out.recv_timeout(left).map_err(|_| {
                    format!("{name} exited but its output did not end within the time")
                })?,
            };
            if stdout.len() as u64 > limit {
                return Err(format!("{name} wrote more than {limit} bytes of results"));
            }
            let mut stderr = err.recv_timeout(Duration::from_secs(1)).unwrap_or_default();
            stderr.truncate(HARNESS_STDERR_BYTES as usize);
            return Ok((status, stdout, stderr));
        }
        std::thread::sleep(Duration::from_millis(20));
    }
}
