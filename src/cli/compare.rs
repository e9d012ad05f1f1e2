//! `bppt experiment compare`: B-PPT (paper), the default mode and the PRM, RRT and RRT-Connect
//! baselines on the paper maps and the real maps of `../shared/data`, with OMPL's planners
//! beside them when `scripts/bench-ompl.sh` has measured them on the same maps, written as
//! `docs/comparison.md`.
//!
//! `--export-cases FILE` writes the maps as rectangles (the same inflated obstacles the core
//! checks) for the OMPL harness in `bench/ompl/`; `--ompl FILE` reads its results back.

use super::options::{Threads, seeds_parser};
use bppt::io::import::{DroppedFileOptions, import_by_name, import_movingai, parse_scenarios};
use bppt::{Map, Mode, PlanRequest, Planner, Status, World};
use clap::Args;
use rayon::prelude::*;
use std::fmt::Write;
use std::path::PathBuf;
use std::time::Instant;

mod ompl;

/// The bppt methods compared.
const MODES: [Mode; 5] = [
    Mode::Paper,
    Mode::Certified,
    Mode::Prm,
    Mode::Rrt,
    Mode::RrtConnect,
];

/// Cell size of the Moving AI street grids, metres (the 2 m).
const STREET_CELL: f64 = 2.0;

/// Most images per family: the test images of the motion-planning datasets, 900 to 999.
const MAX_IMAGES: u64 = 100;

/// Pixel size of the motion-planning images, metres.
const IMAGE_CELL: f64 = 1.0;

/// The street cities and the image families of `../shared/data`.
const CITIES: [&str; 3] = ["Berlin_1_256", "Boston_2_256", "Paris_0_256"];
const FAMILIES: [&str; 4] = ["forest", "single_bugtrap", "alternating_gaps", "mazes"];

/// One map to plan on.
pub struct Case {
    /// The table group ("paper area 1", "Berlin_1_256", "forest", ...).
    pub group: String,
    /// The case id, unique (`group/name`).
    pub id: String,
    /// The map.
    pub map: Map,
    /// The best known length, metres: the `.scen` optimum for street maps.
    pub optimum: Option<f64>,
}

/// One run of one planner on one case.
#[derive(Clone, Debug)]
pub struct Outcome {
    case: usize,
    /// The round of an interleaved measurement ([`CompareOptions::rounds`]): the table's
    /// counts and lengths are round 0's, its times every round's.
    round: usize,
    planner: String,
    found: bool,
    /// Found and clear everywhere: the paper mode's "found" is clear at its check points only.
    clear: bool,
    length: f64,
    max_curvature: Option<f64>,
    certified: bool,
    ms: f64,
    used: usize,
}

/// `bppt experiment compare`'s options.
#[derive(Args, Debug)]
pub struct CompareOptions {
    /// Seeds per case and planner
    #[arg(long, value_name = "N", default_value_t = 5, value_parser = seeds_parser())]
    pub seeds: u64,
    /// Street scenarios per city
    #[arg(long, value_name = "K", default_value_t = 5)]
    pub scenarios: usize,
    /// Images per family (the datasets number them 900 to 999)
    #[arg(long, value_name = "K", default_value_t = 5, value_parser = clap::value_parser!(u64).range(0..=MAX_IMAGES))]
    pub images: u64,
    /// The folder of the real maps (Moving AI streets, motion-planning images)
    #[arg(long, value_name = "DIR", default_value = "../shared/data")]
    pub data: PathBuf,
    /// Write the cases for the OMPL harness here and stop
    #[arg(long = "export-cases", value_name = "FILE")]
    pub export: Option<String>,
    /// OMPL's results, JSON lines (from the harness of scripts/bench-ompl.sh)
    #[arg(long, value_name = "FILE.jsonl", conflicts_with = "harness")]
    pub ompl: Option<String>,
    /// Run OMPL's harness (bench/ompl, built by scripts/bench-ompl.sh) from here: its
    /// RRT-Connect runs and PRM's in rounds that alternate with bppt's, RRT* and BIT* once
    #[arg(long, value_name = "PATH")]
    pub harness: Option<PathBuf>,
    /// Rounds of the alternation with --harness (each: every OMPL first-solution planner, then
    /// every bppt method, on every case and seed)
    #[arg(long, value_name = "R", default_value_t = 1, value_parser = clap::value_parser!(u64).range(1..=100))]
    pub rounds: u64,
    /// Seconds per OMPL run at most, with --harness (up to 60)
    #[arg(long, value_name = "SECONDS", default_value_t = 1.0, value_parser = seconds)]
    pub time: f64,
    /// The report
    #[arg(
        short = 'o',
        value_name = "FILE.md",
        default_value = "docs/comparison.md"
    )]
    pub out: String,
    /// The threads.
    #[command(flatten)]
    pub threads: Threads,
}

/// Most seconds of one OMPL run.
pub const MAX_RUN_SECONDS: f64 = 60.0;

/// A time budget in seconds: in `(0, MAX_RUN_SECONDS]`.
fn seconds(s: &str) -> Result<f64, String> {
    match s.parse::<f64>() {
        Ok(t) if t > 0.0 && t <= MAX_RUN_SECONDS => Ok(t),
        _ => Err(format!(
            "expected a number of seconds in (0, {MAX_RUN_SECONDS}], got '{}'",
            s.escape_debug()
        )),
    }
}

/// The paper maps, then what of `data` is present.
pub fn cases(opts: &CompareOptions) -> Result<Vec<Case>, String> {
    let mut out = Vec::new();
    for area in [1, 2] {
        out.push(Case {
            group: format!("paper area {area}"),
            id: format!("paper-area-{area}"),
            map: super::load_map(&format!("maps/paper-area-{area}.json"))?,
            optimum: None,
        });
    }
    for city in CITIES {
        let path = opts.data.join(format!("movingai-street/{city}.map"));
        let read = |p: &std::path::Path| super::files::read_text(&p.to_string_lossy());
        let (Ok(text), Ok(scen)) = (read(&path), read(&path.with_extension("map.scen"))) else {
            eprintln!("bppt: skipped {}: absent", path.display());
            continue;
        };
        let scen = parse_scenarios(&scen).map_err(|e| format!("{city}.map.scen: {e}"))?;
        let every = (scen.len() / opts.scenarios.max(1)).max(1);
        for s in scen
            .iter()
            .skip(every / 2)
            .step_by(every)
            .take(opts.scenarios)
            .filter(|s| s.start != s.goal)
        // nothing to plan
        {
            let map = import_movingai(&text, Some(s), STREET_CELL)
                .map_err(|e| format!("{city} line {}: {e}", s.line))?;
            out.push(Case {
                group: city.into(),
                id: format!("{city}/line-{}", s.line),
                map,
                // An optimum of 0 (start and goal in one cell) divides no length.
                optimum: (s.optimal > 0.0).then_some(s.optimal * STREET_CELL),
            });
        }
    }
    for family in FAMILIES {
        for i in 900..900 + opts.images {
            let path = opts
                .data
                .join(format!("motion-planning-datasets/{family}/{i}.png"));
            let Ok(bytes) = super::files::read_bytes(&path.to_string_lossy()) else {
                eprintln!("bppt: skipped {}: absent", path.display());
                continue;
            };
            let o = DroppedFileOptions {
                cell: Some(IMAGE_CELL),
                ..DroppedFileOptions::default()
            };
            let map = import_by_name("image.png", &bytes, &o)
                .map_err(|e| format!("{}: {e}", path.display()))?;
            out.push(Case {
                group: family.into(),
                id: format!("{family}/{i}"),
                map,
                optimum: None,
            });
        }
    }
    Ok(out)
}

/// The cases as text for the OMPL harness: per case its id, area, start, goal, clearance and
/// the obstacle rectangles the core checks (blocking ones only).
pub fn export_cases(cases: &[Case]) -> String {
    let mut s = format!("cases {}\n", cases.len());
    for c in cases {
        let w = World::new(&c.map);
        let a = w.area();
        let rects = w.obstacles();
        let _ = writeln!(
            s,
            "case {}\narea {} {} {} {}\nstart {} {}\ngoal {} {}\nclearance {}\nrects {}",
            c.id,
            a.x0,
            a.y0,
            a.x1,
            a.y1,
            c.map.start.x,
            c.map.start.y,
            c.map.goal.x,
            c.map.goal.y,
            w.clearance(),
            rects.len()
        );
        for r in rects {
            let _ = writeln!(s, "{} {} {} {}", r.x0, r.y0, r.x1, r.y1);
        }
    }
    s
}

/// Runs every bppt method with seeds `1..=seeds` on every case, gathered in order.
fn run_all(cases: &[Case], seeds: u64, round: usize) -> Result<Vec<Outcome>, String> {
    let tasks: Vec<(usize, Mode, u64)> = (0..cases.len())
        .flat_map(|c| {
            MODES
                .into_iter()
                .flat_map(move |m| (1..=seeds).map(move |s| (c, m, s)))
        })
        .collect();
    tasks
        .par_iter()
        .map(|&(case, mode, seed)| {
            let req = PlanRequest {
                mode,
                seed,
                ..PlanRequest::default()
            };
            // The obstacle index (and the certified search's corner indices) is built before
            // the clock starts, as the OMPL harness builds its own once per map.
            let fail = |e: bppt::PlanError| format!("{}: {e}", cases[case].id);
            let mut planner = Planner::default();
            planner.prepare(&cases[case].map, &req).map_err(fail)?;
            let t = Instant::now();
            let p = planner.plan(&cases[case].map, &req).map_err(fail)?;
            let ms = t.elapsed().as_secs_f64() * 1e3;
            let found = p.status == Status::Found;
            Ok(Outcome {
                case,
                round,
                planner: mode.name().into(),
                found,
                clear: found && p.stats.continuous_clear,
                length: p.stats.length,
                max_curvature: (found && !mode.is_baseline()).then_some(p.stats.max_curvature),
                certified: found && p.stats.flyable,
                ms,
                used: p.stats.positions_used,
            })
        })
        .collect()
}

fn median(v: &mut [f64]) -> Option<f64> {
    if v.is_empty() {
        return None;
    }
    v.sort_by(f64::total_cmp);
    let n = v.len();
    Some(if n % 2 == 1 {
        v[n / 2]
    } else {
        0.5 * (v[n / 2 - 1] + v[n / 2])
    })
}

fn cell(v: Option<f64>, digits: usize) -> String {
    v.map_or("–".into(), |x| format!("{x:.digits$}"))
}

/// The cases' groups in the order they first appear.
fn groups(cases: &[Case]) -> Vec<&str> {
    let mut out: Vec<&str> = Vec::new();
    for c in cases {
        if !out.contains(&c.group.as_str()) {
            out.push(&c.group);
        }
    }
    out
}

/// The report's table: one row per group and planner.
fn table(cases: &[Case], runs: &[Outcome]) -> String {
    // Best known per case: the .scen optimum, else the shortest found by any planner here.
    let best: Vec<f64> = (0..cases.len())
        .map(|c| {
            cases[c].optimum.unwrap_or_else(|| {
                runs.iter()
                    .filter(|r| r.case == c && r.found && r.round == 0)
                    .map(|r| r.length)
                    .fold(f64::INFINITY, f64::min)
            })
        })
        .collect();
    let mut planners: Vec<String> = Vec::new();
    for r in runs {
        if !planners.contains(&r.planner) {
            planners.push(r.planner.clone());
        }
    }
    let groups = groups(cases);
    let mut s = String::from(
        "| maps | planner | found | clear everywhere | length / best | max curvature 1/m | certified | plan ms | positions used |\n|---|---|---|---|---|---|---|---|---|\n",
    );
    for g in groups {
        let n_cases = cases.iter().filter(|c| c.group == g).count();
        for p in &planners {
            let all: Vec<&Outcome> = runs
                .iter()
                .filter(|r| cases[r.case].group == g && &r.planner == p)
                .collect();
            // Counts and lengths of the first round (bppt's later rounds plan the same; OMPL's
            // may differ where a time budget or a thread decides), times of every round.
            let rs: Vec<&Outcome> = all.iter().copied().filter(|r| r.round == 0).collect();
            if rs.is_empty() {
                continue;
            }
            let found: Vec<&&Outcome> = rs.iter().filter(|r| r.found).collect();
            let mut ratio: Vec<f64> = found.iter().map(|r| r.length / best[r.case]).collect();
            let mut kappa: Vec<f64> = found.iter().filter_map(|r| r.max_curvature).collect();
            // A run without a time (the harness's crashed runs) counts as not found, untimed.
            let mut ms: Vec<f64> = all.iter().map(|r| r.ms).filter(|t| t.is_finite()).collect();
            let mut used: Vec<f64> = found.iter().map(|r| r.used as f64).collect();
            let certified = rs.iter().filter(|r| r.certified).count();
            let clear = rs.iter().filter(|r| r.clear).count();
            let _ = writeln!(
                s,
                "| {g} ({n_cases}) | {p} | {}/{} | {clear}/{} | {} | {} | {}/{} | {} | {} |",
                found.len(),
                rs.len(),
                rs.len(),
                cell(median(&mut ratio), 3),
                if found.is_empty() || !kappa.is_empty() {
                    cell(median(&mut kappa), 3)
                } else {
                    "corners".into()
                },
                certified,
                rs.len(),
                cell(median(&mut ms), 2),
                cell(median(&mut used), 0),
            );
        }
    }
    s
}

/// The OMPL planners whose time the certified mode's is set against ([`ratios`]).
const PEERS: [&str; 4] = [
    "ompl RRTConnect",
    "ompl RRTConnect+simplify",
    "ompl RRTConnect+simplify@0.5m",
    "ompl DubinsRRTConnect+simplify",
];

/// Per group of maps, the median over its cases of bppt certified's median plan time on the
/// case over each OMPL peer's on the same case (same run); empty without OMPL rows.
fn ratios(cases: &[Case], runs: &[Outcome]) -> String {
    let case_ms = |c: usize, p: &str| {
        let mut ms: Vec<f64> = runs
            .iter()
            .filter(|r| r.case == c && r.planner == p)
            .map(|r| r.ms)
            .filter(|t| t.is_finite())
            .collect();
        median(&mut ms)
    };
    let peers: Vec<&str> = PEERS
        .into_iter()
        .filter(|p| runs.iter().any(|r| r.planner == *p))
        .collect();
    if peers.is_empty() {
        return String::new();
    }
    let mut s = format!(
        "\n## Plan time against OMPL, scenario by scenario\n\n\
         For each scenario, bppt certified's median plan time over each OMPL planner's median \
         on the same scenario in the same run; the median of those ratios per group of maps \
         (below 1: bppt is faster). Only RRT-Connect in the Dubins space returns a curve of \
         bounded curvature, as bppt does; the others return polylines.\n\n| maps | {} |\n|---|{}\n",
        peers.join(" | "),
        "---|".repeat(peers.len())
    );
    let ratio = |c: usize, p: &str| Some(case_ms(c, "certified")? / case_ms(c, p)?);
    // One row: the median ratio over the cases `keep` lets through, per peer.
    let row = |label: &str, keep: &dyn Fn(&Case) -> bool| {
        let mut row = format!("| {label} |");
        for p in &peers {
            let mut r: Vec<f64> = (0..cases.len())
                .filter(|&c| keep(&cases[c]))
                .filter_map(|c| ratio(c, p))
                .collect();
            let _ = write!(row, " {} |", cell(median(&mut r), 2));
        }
        row + "\n"
    };
    for g in groups(cases) {
        s.push_str(&row(g, &|c| c.group == g));
    }
    // The street grids are the issue's own kind of scenario (a known optimum marks them).
    if cases.iter().any(|c| c.optimum.is_some()) {
        s.push_str(&row("street scenarios", &|c| c.optimum.is_some()));
    }
    s.push_str(&row("all scenarios", &|_| true));
    s.push_str(&street_table(cases, &peers, &case_ms));
    s
}

/// The street scenarios one by one (the kind, where its target is a quarter of
/// RRT-Connect's time): bppt certified's median plan time, and each peer's with the ratio.
fn street_table(
    cases: &[Case],
    peers: &[&str],
    case_ms: &dyn Fn(usize, &str) -> Option<f64>,
) -> String {
    let streets: Vec<usize> = (0..cases.len())
        .filter(|&c| cases[c].optimum.is_some())
        .collect();
    if streets.is_empty() {
        return String::new();
    }
    let mut s = format!(
        "\n### The street scenarios one by one\n\n\
         Median plan time (ms) of bppt certified and of each OMPL planner on each street \
         scenario, and their ratio (bppt's over OMPL's) in brackets: the rows the medians \
         above are taken over.\n\n| scenario | certified ms | {} |\n|---|---|{}\n",
        peers.join(" | "),
        "---|".repeat(peers.len())
    );
    for c in streets {
        let ours = case_ms(c, "certified");
        let _ = write!(s, "| {} | {} |", cases[c].id, cell(ours, 3));
        for p in peers {
            let theirs = case_ms(c, p);
            let ratio = ours.zip(theirs).map(|(a, b)| a / b);
            let _ = write!(s, " {} ({}) |", cell(theirs, 3), cell(ratio, 2));
        }
        s.push('\n');
    }
    s
}

/// `bppt experiment compare`.
pub fn experiment_compare(opts: &CompareOptions) -> Result<(), String> {
    for o in std::iter::once(&opts.out).chain(&opts.export) {
        super::files::output_file(o)?;
    }
    let cases = cases(opts)?;
    if let Some(path) = &opts.export {
        super::files::write_file(path, export_cases(&cases).as_bytes())?;
        eprintln!("bppt: wrote {} cases to {path}", cases.len());
        return Ok(());
    }
    let runs = match &opts.harness {
        Some(harness) => ompl::alternate(opts, harness, &cases)?,
        None => {
            let mut runs = run_all(&cases, opts.seeds, 0)?;
            if let Some(path) = &opts.ompl {
                runs.extend(ompl::read(path, &cases)?);
            }
            runs
        }
    };
    let md = report(opts, &cases, &runs);
    super::files::write_file(&opts.out, md.as_bytes())?;
    eprintln!("bppt: wrote {}", opts.out);
    Ok(())
}

fn report(opts: &CompareOptions, cases: &[Case], runs: &[Outcome]) -> String {
    let interleaved = if opts.harness.is_some() {
        format!(
            " The two sides were measured in {} rounds that alternate: in each, OMPL's \
             first-solution planners (RRT-Connect in its four set-ups, PRM) ran on every case \
             and seed, then every bppt method; the table's counts and lengths are the first \
             round's (bppt's later rounds plan the same), its plan times the medians over \
             every round. RRT* and BIT* ran once.",
            opts.rounds
        )
    } else {
        String::new()
    };
    let ompl = if opts.ompl.is_some() || opts.harness.is_some() {
        "OMPL's rows were measured in the same session on this machine by `scripts/bench-ompl.sh` \
         (its C++ harness `bench/ompl/` plans on the same rectangles, with the same exact \
         segment test, under a time budget per run; it reports plan time including the \
         budget its anytime planners spend improving the path; `RRTConnect+simplify` is \
         RRT-Connect's first path then OMPL's `simplifySolution()`, timed together; \
         `RRTConnect+simplify@0.5m` is the same as OMPL is usually set up, with a state \
         validity checker only, so that OMPL's discrete motion validator checks a state every \
         0.5 m of each motion (its default, 1 % of the area, would step over a 2 m wall), its \
         polyline then checked exactly, untimed, and counted only if clear; \
         `DubinsRRTConnect+simplify` is OMPL's answer to bppt's own problem, a curve of \
         bounded curvature: RRT-Connect in OMPL's Dubins state space with the default \
         vehicle's 5 m turning radius, eight start and goal headings (bppt leaves both free), \
         OMPL's Dubins motion validator checking a state every 0.5 m, then the simplification; \
         its curve then checked every 5 cm, untimed, and counted only if clear; a run that \
         OMPL 1.5.2 aborts on one of its Dubins space's own assertions runs in a child process \
         and counts as not found, untimed)."
            .to_string()
            + &interleaved
    } else {
        "No OMPL rows: run `scripts/bench-ompl.sh` to measure OMPL's planners on the same maps."
            .to_string()
    };
    format!(
        "# B-PPT beside its peers\n\n\
         Generated by `bppt experiment compare --seeds {} --scenarios {} --images {}{}` (do \
         not edit by hand), {} build, on {} threads. Every bppt method runs with the \
         default request (L = 200 positions, Δ = 5 m, degree 3, the default vehicle: 5 m/s, \
         1 rad/s) on each map, seeds 1 to {}. {ompl}\n\n\
         - **found**: runs that found a path, of all runs (the paper mode's notion: its curve \
           is clear at its check points).\n\
         - **clear everywhere**: runs that found a path clear of every obstacle along its \
           whole length (OMPL's polylines are checked exactly, and counted only if clear).\n\
         - **length / best**: median path length over the best known: the Moving AI `.scen` \
           optimum (8-connected grid, no corner cutting, times the 2 m cell) for the street \
           maps, which an any-angle path can beat (ratios below 1); elsewhere the shortest path \
           any planner in this table found on that map.\n\
         - **max curvature**: median of the largest curvature of the found curves; the \
           baselines return polylines (degree-1 splines), whose corners have no curvature \
           bound: \"corners\".\n\
         - **certified**: runs whose result is proven clear everywhere and within the \
           vehicle's curvature bound (`stats.flyable`).\n\
         - **plan ms**: median wall-clock time of one run ({} run at a time; OMPL's one at a \
           time), the obstacle index built before the clock starts for bppt as for OMPL \
           (bppt's with its corner indices: each margin's clear obstacle corners, bucketed; \
           `Planner::prepare`).\n\
         - **positions used**: median control points (bppt) or path vertices (OMPL).\n\n\
         The maps: `maps/paper-area-1.json`, `paper-area-2.json`; Moving AI street grids \
         (`movingai-street`, 2 m cells, {} scenarios per city spread over the difficulty \
         buckets); the motion-planning-datasets images (1 m per pixel, {} per family, corner \
         to corner). The numbers in brackets count the maps.\n\n{}{}",
        opts.seeds,
        opts.scenarios,
        opts.images,
        match (&opts.ompl, &opts.harness) {
            (Some(p), _) => format!(" --ompl {p}"),
            (None, Some(h)) => format!(
                " --harness {} --rounds {} --time {}",
                h.display(),
                opts.rounds,
                opts.time
            ),
            (None, None) => String::new(),
        },
        if cfg!(debug_assertions) {
            "debug"
        } else {
            "release"
        },
        rayon::current_num_threads(),
        opts.seeds,
        rayon::current_num_threads(),
        opts.scenarios,
        opts.images,
        table(cases, runs),
        ratios(cases, runs)
    )
}

#[cfg(test)]
mod tests;
