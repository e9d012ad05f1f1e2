//! `bppt experiment paper`: the paper's §4 experiments over many seeds, in the paper's mode
//! and the default mode, on every core, written as `docs/paper-reproduction.md` with a figure
//! of a typical run per experiment and the positions-needed-vs-generated plot.
//!
//! Runs are spread over threads with rayon and gathered in seed order, so every number but
//! the plan times is the same with one thread or many.

use super::compare::{CompareOptions, experiment_compare};
use super::figures::{Series, run_svg, scatter_svg};
use super::load_map;
use super::options::{Threads, seeds_parser};
use bppt::{Map, Mode, PlanRequest, Readings, Status, plan};
use clap::{Args, Subcommand};
use rayon::prelude::*;
use serde_json::{Value, json};
use std::fmt::Write;
use std::path::Path;
use std::time::Instant;

/// One experiment of the paper's §4, with what the paper reports for its single run.
struct Figure {
    name: &'static str,
    area: u8,
    samples: usize,
    step: f64,
    subarea: usize,
    /// "The algorithm needed N positions" (None: the paper reports a failure).
    paper_needed: Option<usize>,
    /// Where the settings come from (the paper's sentence, or ours).
    source: &'static str,
}

/// The paper's §4, figure by figure (Fig. 10 is area 2, where the paper's runs failed below a
/// 10 m step; we run it at 5 m).
const FIGURES: [Figure; 11] = [
    fig("Fig. 4", 1, 200, 5.0, 0, Some(159), PAPER),
    fig("Fig. 5", 1, 100, 5.0, 0, Some(77), PAPER),
    fig("Fig. 6", 1, 70, 5.0, 0, Some(59), PAPER),
    fig("Fig. 7", 1, 1000, 5.0, 0, Some(840), PAPER),
    fig("Fig. 8", 1, 100, 0.5, 0, Some(79), PAPER),
    fig("Fig. 9", 1, 1000, 0.5, 0, Some(815), PAPER),
    fig("Fig. 10", 2, 200, 5.0, 0, None, OURS_FIG10),
    fig("Fig. 10 (0.5 m)", 2, 1000, 0.5, 0, None, OURS_FIG10),
    fig("Fig. 11", 2, 200, 10.0, 0, Some(165), PAPER),
    fig("Fig. 12", 2, 1000, 10.0, 0, Some(840), PAPER),
    fig("Fig. 13", 2, 200, 0.5, 200, Some(1250), PAPER),
];

/// The settings are the paper's (its caption and text).
const PAPER: &str = "the paper's (its caption and text)";

/// The paper says only that its first runs on area 2 failed below a 10 m step.
const OURS_FIG10: &str = "ours: the paper gives no settings for its failed runs on area 2, only \
     that they failed below a 10 m step";

/// The experiments run again with each of the project's readings of the paper (and all).
const READING_FIGURES: [&str; 4] = ["Fig. 4", "Fig. 7", "Fig. 11", "Fig. 12"];

const fn fig(
    name: &'static str,
    area: u8,
    samples: usize,
    step: f64,
    subarea: usize,
    paper_needed: Option<usize>,
    source: &'static str,
) -> Figure {
    Figure {
        name,
        area,
        samples,
        step,
        subarea,
        paper_needed,
        source,
    }
}

/// The paper's planning times, seconds, by positions generated (§4).
const PAPER_TIMES: [(usize, f64); 3] = [(100, 1.0), (1000, 2.0), (2000, 3.0)];

/// Positions generated in the sweep that answers the paper's correlation question.
const SWEEP_SAMPLES: [usize; 7] = [50, 100, 200, 400, 700, 1000, 2000];

/// The modes compared.
const MODES: [Mode; 2] = [Mode::Paper, Mode::Certified];

/// What one run gives.
#[derive(Clone, Copy, Debug)]
struct RunResult {
    seed: u64,
    /// Found by the paper's notion: clear at the check points.
    found: bool,
    /// Found and clear everywhere (the continuous check, to 1 mm).
    clear: bool,
    samples: usize,
    selected: usize,
    free: usize,
    used: usize,
    ms: f64,
}

/// Runs `request` for seeds `1..=seeds` in parallel, gathered in seed order.
fn runs(map: &Map, request: &PlanRequest, seeds: u64) -> Result<Vec<RunResult>, String> {
    (1..=seeds)
        .into_par_iter()
        .map(|seed| {
            let req = PlanRequest {
                seed,
                ..request.clone()
            };
            let t = Instant::now();
            let p = plan(map, &req).map_err(|e| e.to_string())?;
            let ms = t.elapsed().as_secs_f64() * 1e3;
            Ok(RunResult {
                seed,
                found: p.status == Status::Found,
                clear: p.status == Status::Found && p.stats.continuous_clear,
                samples: p.stats.samples,
                selected: p.stats.selected,
                free: p.stats.free_samples,
                used: p.stats.positions_used,
                ms,
            })
        })
        .collect()
}

/// Median and quartiles (linear interpolation between order statistics).
fn quartiles(values: &[f64]) -> Option<[f64; 3]> {
    if values.is_empty() {
        return None;
    }
    let mut v = values.to_vec();
    v.sort_by(f64::total_cmp);
    let at = |q: f64| {
        let x = q * (v.len() - 1) as f64;
        let (i, f) = (x.floor() as usize, x.fract());
        v[i] + (v[(i + 1).min(v.len() - 1)] - v[i]) * f
    };
    Some([at(0.25), at(0.5), at(0.75)])
}

/// Pearson's correlation of the pairs (None when either side is constant).
pub fn pearson(pairs: &[(f64, f64)]) -> Option<f64> {
    let n = pairs.len() as f64;
    let (mx, my) = pairs
        .iter()
        .fold((0.0, 0.0), |a, p| (a.0 + p.0 / n, a.1 + p.1 / n));
    let (mut sxy, mut sxx, mut syy) = (0.0, 0.0, 0.0);
    for &(x, y) in pairs {
        sxy += (x - mx) * (y - my);
        sxx += (x - mx) * (x - mx);
        syy += (y - my) * (y - my);
    }
    (sxx > 0.0 && syy > 0.0).then(|| sxy / (sxx * syy).sqrt())
}

/// The statistics of one figure in one mode.
fn summary(results: &[RunResult]) -> Value {
    let found: Vec<&RunResult> = results.iter().filter(|r| r.found).collect();
    let q =
        |f: &dyn Fn(&RunResult) -> f64| quartiles(&found.iter().map(|r| f(r)).collect::<Vec<_>>());
    json!({
        "runs": results.len(),
        "found": found.len(),
        "found_clear": found.iter().filter(|r| r.clear).count(),
        "selected": q(&|r| r.selected as f64),
        "samples": quartiles(&results.iter().map(|r| r.samples as f64).collect::<Vec<_>>()),
        "free_share": quartiles(&results.iter().map(|r| r.free as f64 / r.samples.max(1) as f64).collect::<Vec<_>>()),
        "free_samples": q(&|r| r.free as f64),
        "positions_used": q(&|r| r.used as f64),
        "plan_ms": quartiles(&results.iter().map(|r| r.ms).collect::<Vec<_>>()),
    })
}

/// The found run whose `positions_used` is nearest the median (ties: the lower seed).
fn typical(results: &[RunResult]) -> Option<u64> {
    let found: Vec<&RunResult> = results.iter().filter(|r| r.found).collect();
    let med = quartiles(&found.iter().map(|r| r.used as f64).collect::<Vec<_>>())?[1];
    found
        .iter()
        .min_by(|a, b| {
            (a.used as f64 - med)
                .abs()
                .total_cmp(&(b.used as f64 - med).abs())
                .then(a.seed.cmp(&b.seed))
        })
        .map(|r| r.seed)
}

/// The run drawn for a figure.
struct Typical {
    seed: u64,
    file: String,
    used: usize,
    free: usize,
    /// Where its curve crosses a building (though clear at the check points).
    crossing: Option<bppt::Point>,
}

/// A figure's results in one mode.
type ModeResult = (Mode, Value, Option<Typical>);

/// `bppt experiment`'s options.
#[derive(Args, Debug)]
pub struct ExperimentArgs {
    #[command(subcommand)]
    which: Experiment,
}

/// The experiments.
#[derive(Subcommand, Debug)]
enum Experiment {
    /// The paper's §4 over many seeds in the paper's and the default mode
    Paper(Options),
    /// Every planner on the paper maps and the real maps of ../shared/data
    Compare(CompareOptions),
}

/// `bppt experiment paper`'s options.
#[derive(Args, Debug)]
struct Options {
    /// Seeds per configuration and mode
    #[arg(long, value_name = "N", default_value_t = 100, value_parser = seeds_parser())]
    seeds: u64,
    /// The report
    #[arg(
        short = 'o',
        value_name = "FILE.md",
        default_value = "docs/paper-reproduction.md"
    )]
    out: String,
    /// Also write the numbers as JSON here
    #[arg(long, value_name = "FILE.json")]
    json: Option<String>,
    #[command(flatten)]
    threads: Threads,
}

/// `bppt experiment ...`.
pub fn cmd_experiment(args: ExperimentArgs) -> Result<(), String> {
    match args.which {
        Experiment::Paper(opts) => opts.threads.install(|| experiment_paper(&opts))?,
        Experiment::Compare(opts) => opts.threads.install(|| experiment_compare(&opts))?,
    }
}

fn paper_map(area: u8) -> Result<Map, String> {
    load_map(&format!("maps/paper-area-{area}.json"))
}

fn experiment_paper(opts: &Options) -> Result<(), String> {
    for o in std::iter::once(&opts.out).chain(&opts.json) {
        super::files::output_file(o)?;
    }
    let maps = [paper_map(1)?, paper_map(2)?];
    let out = Path::new(&opts.out);
    let fig_dir = out.with_extension("");
    std::fs::create_dir_all(&fig_dir)
        .map_err(|e| format!("cannot create {}: {e}", fig_dir.display()))?;
    let rel = fig_dir
        .file_name()
        .map_or(String::new(), |n| n.to_string_lossy().into_owned());
    let mut md = header(opts.seeds);
    let mut records = Vec::new();
    for f in &FIGURES {
        let map = &maps[f.area as usize - 1];
        let mut per_mode: Vec<ModeResult> = Vec::new();
        for mode in MODES {
            let req = request(f, mode);
            let results = runs(map, &req, opts.seeds)?;
            let seed = typical(&results);
            if let (Some(seed), Mode::Paper) = (seed, mode) {
                let traced = plan(
                    map,
                    &PlanRequest {
                        seed,
                        trace: true,
                        ..req.clone()
                    },
                )
                .map_err(|e| e.to_string())?;
                let file = format!("{}.svg", slug(f.name));
                write_file(&fig_dir.join(&file), &run_svg(map, &traced))?;
                let shown = Typical {
                    seed,
                    file,
                    used: traced.stats.positions_used,
                    free: traced.stats.free_samples,
                    crossing: traced.stats.corner_cut_at,
                };
                per_mode.push((mode, summary(&results), Some(shown)));
            } else {
                per_mode.push((mode, summary(&results), None));
            }
        }
        write_figure(&mut md, f, &per_mode, &rel);
        records.push(json!({
            "figure": f.name, "area": f.area, "samples": f.samples, "step": f.step,
            "subarea_samples": f.subarea, "paper_needed": f.paper_needed,
            "modes": per_mode.iter().map(|(m, s, _)| json!({"mode": m.name(), "stats": s})).collect::<Vec<_>>(),
        }));
    }
    let readings = readings_section(&maps, opts.seeds, &mut md)?;
    let sweep = correlation(&maps[0], opts.seeds, &fig_dir, &rel, &mut md)?;
    md.push_str(READING);
    write_file(out, &md)?;
    if let Some(path) = &opts.json {
        let doc = json!({ "seeds": opts.seeds, "figures": records, "readings": readings, "correlation": sweep });
        write_file(
            Path::new(path),
            &serde_json::to_string_pretty(&doc).expect("json"),
        )?;
    }
    eprintln!(
        "bppt: wrote {} and its figures in {}",
        out.display(),
        fig_dir.display()
    );
    Ok(())
}

fn request(f: &Figure, mode: Mode) -> PlanRequest {
    PlanRequest {
        samples: f.samples,
        step: f.step,
        subarea_samples: f.subarea,
        mode,
        ..PlanRequest::default()
    }
}

fn slug(name: &str) -> String {
    let s: String = name
        .to_lowercase()
        .chars()
        .map(|c| if c.is_ascii_alphanumeric() { c } else { '-' })
        .collect();
    s.split('-')
        .filter(|p| !p.is_empty())
        .collect::<Vec<_>>()
        .join("-")
}

fn write_file(path: &Path, text: &str) -> Result<(), String> {
    super::files::write_file(&path.to_string_lossy(), text.as_bytes())
}

fn header(seeds: u64) -> String {
    format!(
        "# The paper's experiments, reproduced\n\n\
         Generated by `bppt experiment paper --seeds {seeds}` (do not edit by hand): each \
         experiment of the paper's §4 on the reconstructed areas (`maps/paper-area-1.json`, \
         `maps/paper-area-2.json`), seeds 1 to {seeds}, in the paper's mode (`paper`) and the \
         default mode (`certified`). The paper reports one run per figure; we report how \
         often a run finds a path and, over the runs that do, the median and quartiles \
         `median [q1, q3]` of the two counts that can be meant by \"the positions the \
         algorithm needed\" (see the last section): `free_samples`, the free positions of \
         Step 4, and `positions_used`, the control points of the final curve. Plan times are \
         wall-clock medians of one run ({} build, {} threads, each run on one of them, the \
         machine shared with other work); every other number is the same on any number of \
         threads.\n\n\
         The paper's times: about {} s for 100 positions, {} s for 1000, {} s for 2000.\n\n",
        if cfg!(debug_assertions) {
            "debug"
        } else {
            "release"
        },
        rayon::current_num_threads(),
        PAPER_TIMES[0].1,
        PAPER_TIMES[1].1,
        PAPER_TIMES[2].1
    )
}

fn fmt_q(v: &Value) -> String {
    match v.as_array() {
        Some(a) if a.len() == 3 => format!(
            "{:.0} [{:.0}, {:.0}]",
            a[1].as_f64().unwrap_or(f64::NAN),
            a[0].as_f64().unwrap_or(f64::NAN),
            a[2].as_f64().unwrap_or(f64::NAN)
        ),
        _ => "–".into(),
    }
}

fn write_figure(md: &mut String, f: &Figure, per_mode: &[ModeResult], rel: &str) {
    let generated = per_mode[0].1["samples"][1]
        .as_f64()
        .unwrap_or(f.samples as f64);
    let share = per_mode[0].1["free_share"][1].as_f64().unwrap_or(f64::NAN);
    // Under "The paper:" only the paper's numbers (and arithmetic on them); ours below.
    let paper = match f.paper_needed {
        Some(n) if f.subarea == 0 => format!(
            "found, needed {n} positions ({:.0} % of the {} generated)",
            100.0 * n as f64 / f.samples as f64,
            f.samples
        ),
        Some(n) => format!(
            "found, needed {n} positions (the total generated, L + M per obstacle, is not given)"
        ),
        None => {
            "failed (\"attempts have failed. Only for 10 [m] discretization step gives a goal\")"
                .into()
        }
    };
    let ours_total = match f.paper_needed {
        Some(n) if f.subarea > 0 => format!(
            " {generated:.0} positions generated (L + M for each obstacle of our area), so the \
             paper's {n} would be {:.0} % of ours.",
            100.0 * n as f64 / generated
        ),
        _ => String::new(),
    };
    let m = if f.subarea > 0 {
        format!(", M = {} per obstacle", f.subarea)
    } else {
        String::new()
    };
    let _ = writeln!(
        md,
        "## {}: area {}, L = {}, Δ = {} m{m}\n\nThe paper: {paper}.\n\nSettings: {}. Ours: \
         {:.0} % of the positions drawn are free (median over all runs).{ours_total}\n",
        f.name,
        f.area,
        f.samples,
        f.step,
        f.source,
        100.0 * share
    );
    md.push_str(
        "| mode (ours) | found at the check points | found and clear everywhere | selected (Step 5) | free_samples | positions_used | plan ms |\n\
         |---|---|---|---|---|---|---|\n",
    );
    for (mode, s, _) in per_mode {
        let ms = s["plan_ms"]
            .as_array()
            .and_then(|a| a[1].as_f64())
            .unwrap_or(f64::NAN);
        let _ = writeln!(
            md,
            "| {} | {}/{} | {}/{} | {} | {} | {} | {ms:.2} |",
            mode.name(),
            s["found"],
            s["runs"],
            s["found_clear"],
            s["runs"],
            fmt_q(&s["selected"]),
            fmt_q(&s["free_samples"]),
            fmt_q(&s["positions_used"]),
        );
    }
    md.push('\n');
    for (mode, _, shown) in per_mode {
        if let Some(t) = shown {
            let crossing = match t.crossing {
                Some(p) => format!(
                    " **Its curve crosses a building** (near ({:.1}, {:.1}), ringed in red, the \
                     part inside drawn red), though every check point is clear: found by the \
                     paper's check, not clear everywhere.",
                    p.x, p.y
                ),
                None => " Its curve is clear everywhere.".into(),
            };
            let _ = writeln!(
                md,
                "![{} in {} mode, seed {}: a typical run]({rel}/{})\n\n*{} in {} mode, seed {} \
                 (the run whose `positions_used` is nearest the median): {} free positions \
                 (blue; red: in a building), {} control points (teal), the curve (orange).*{crossing}\n",
                f.name,
                mode.name(),
                t.seed,
                t.file,
                f.name,
                mode.name(),
                t.seed,
                t.free,
                t.used
            );
        }
    }
}

/// Each of the project's readings alone, then all, against the method as printed, on the
/// figures of [`READING_FIGURES`] (paper mode), as a table.
fn readings_section(maps: &[Map; 2], seeds: u64, md: &mut String) -> Result<Value, String> {
    let variants: [(&str, Readings); 5] = [
        ("as printed", Readings::default()),
        (
            "progress",
            Readings {
                progress: true,
                ..Readings::default()
            },
        ),
        (
            "dense_check",
            Readings {
                dense_check: true,
                ..Readings::default()
            },
        ),
        (
            "distinct",
            Readings {
                distinct: true,
                ..Readings::default()
            },
        ),
        ("all", Readings::ALL),
    ];
    let _ = writeln!(
        md,
        "## The project's readings, each against the method as printed\n\n\
         Ours, paper mode, seeds 1 to {seeds}: each reading (`--readings NAME`, \
         docs/paper-reading.md) alone and all together. Found: at the check points / and clear \
         everywhere; selected: the Step 5 chain, median [q1, q3] over the found runs.\n\n\
         | figure | readings | found at the check points | found and clear everywhere | selected (Step 5) | positions_used |\n\
         |---|---|---|---|---|---|"
    );
    let mut out = Vec::new();
    for name in READING_FIGURES {
        let f = FIGURES
            .iter()
            .find(|f| f.name == name)
            .expect("a listed figure");
        let map = &maps[f.area as usize - 1];
        for (label, readings) in variants {
            let req = PlanRequest {
                readings,
                ..request(f, Mode::Paper)
            };
            let s = summary(&runs(map, &req, seeds)?);
            let _ = writeln!(
                md,
                "| {} | {label} | {}/{} | {}/{} | {} | {} |",
                f.name,
                s["found"],
                s["runs"],
                s["found_clear"],
                s["runs"],
                fmt_q(&s["selected"]),
                fmt_q(&s["positions_used"])
            );
            out.push(json!({"figure": f.name, "readings": label, "stats": s}));
        }
    }
    md.push('\n');
    Ok(Value::Array(out))
}

/// The sweep over positions generated (area 1, Δ = 5 m, paper mode) and its plot.
fn correlation(
    map: &Map,
    seeds: u64,
    dir: &Path,
    rel: &str,
    md: &mut String,
) -> Result<Value, String> {
    let mut free = Vec::new();
    let mut used = Vec::new();
    for &l in &SWEEP_SAMPLES {
        let req = PlanRequest {
            samples: l,
            step: 5.0,
            mode: Mode::Paper,
            ..PlanRequest::default()
        };
        for r in runs(map, &req, seeds)?.iter().filter(|r| r.found) {
            free.push((r.samples as f64, r.free as f64));
            used.push((r.samples as f64, r.used as f64));
        }
    }
    let (r_free, r_used) = (pearson(&free), pearson(&used));
    let svg = scatter_svg(
        "Positions needed against positions generated (area 1, Δ = 5 m, paper mode)",
        "positions generated L",
        "positions needed",
        &[
            Series {
                label: "free_samples (Step 4)",
                colour: "#2b7de9",
                points: &free,
            },
            Series {
                label: "positions_used (control points)",
                colour: "#ff7a00",
                points: &used,
            },
        ],
    );
    write_file(&dir.join("correlation.svg"), &svg)?;
    let alone = scatter_svg(
        "Control points of the final curve against positions generated (area 1, Δ = 5 m)",
        "positions generated L",
        "positions_used",
        &[Series {
            label: "positions_used (control points)",
            colour: "#ff7a00",
            points: &used,
        }],
    );
    write_file(&dir.join("correlation-used.svg"), &alone)?;
    let r = |v: Option<f64>| v.map_or("undefined".into(), |r| format!("{r:.3}"));
    // The paper's own pairs (L, needed), sub-areas aside (their total is not given).
    let paper_pairs: Vec<(f64, f64)> = FIGURES
        .iter()
        .filter(|f| f.subarea == 0)
        .filter_map(|f| f.paper_needed.map(|n| (f.samples as f64, n as f64)))
        .collect();
    let r_paper = pearson(&paper_pairs);
    let _ = writeln!(
        md,
        "## The paper's own counts and its correlation claim\n\n\
         The paper concludes that \"it is difficult to find any correlation between the number \
         of preset positions, and the number of selected locations\". Its own {} counts \
         (L, needed) from Figs. 4 to 9, 11 and 12 give Pearson's r = {} (the paper's numbers, \
         our arithmetic): under any reading of \"needed\", the count it reports grows with L \
         almost exactly in proportion (77 % to 84 % of L).\n",
        paper_pairs.len(),
        r(r_paper)
    );
    let _ = writeln!(
        md,
        "## Positions needed against positions generated\n\n\
         The paper finds no easy correlation between the positions generated and the positions \
         the algorithm needed. Over L = {:?} on area 1 at Δ = 5 m, seeds 1 to {seeds}, paper \
         mode, {} found runs: Pearson's r between L and `free_samples` is {}, between L and \
         `positions_used` is {}.\n\n![positions needed against positions generated]({rel}/correlation.svg)\n\n\
         ![control points of the final curve against positions generated]({rel}/correlation-used.svg)\n",
        SWEEP_SAMPLES,
        free.len(),
        r(r_free),
        r(r_used)
    );
    Ok(
        json!({ "runs": free.len(), "r_free_samples": r_free, "r_positions_used": r_used, "r_paper_counts": r_paper }),
    )
}

const READING: &str = "## Where our reading of the paper differs, and why the numbers differ

- **The maps are rebuilt from the paper's text.** The paper gives no coordinates;
  `maps/paper-area-1.json` and `paper-area-2.json` (`scripts/make-maps.sh --paper`, the basis
  of every dimension in `scripts/paper-areas.sh`) are about 80 % free, as its needed-to-generated
  ratios imply, and follow what its text says of Figs. 3 and 10; the rest of the layout is ours.
- **\"The algorithm needed N positions\".** The paper's counts are 77 % to 84 % of the
  positions generated in every experiment but Fig. 13, on both areas: they match the free
  positions of Step 4 (`free_samples`) far better than the control points of the final curve
  (`positions_used`); we report both (docs/paper-reading.md). The free share of our areas is
  the line under each figure's heading. The total generated for Fig. 13 (200 in the area and
  200 around each of our 9 blocks) is ours: the paper gives its 1250 but not the total.
- **The method as printed.** The paper mode runs Steps 1 to 9 as printed, the silences read in
  the plainest way (docs/paper-reading.md): Step 5 walks to the nearest unused position, even
  backwards, and ends once the goal is nearest; Step 7 checks the points spaced Δ along the
  curve only; Step 3 draws with replacement. Step 8's removal is our reading of \"remove the
  checkpoints\". The section above measures the project's readings (progress, dense_check,
  distinct) against it.
- **Found is the paper's notion.** A run counts as found when every check point is clear, as
  in the paper; its curve can still cross a building between two check points. Every table
  shows found at the check points and found and clear everywhere (the continuous check, to
  1 mm) side by side; a typical-run picture whose curve crosses a building says so and draws
  the crossing.
- **One run against many.** The paper reports a single run per figure and says results are not
  repeatable; the quartiles above show how far one run can be from the median.
- **Plan times.** The paper's 1 to 3 s are for its own implementation and machine; ours are
  milliseconds and grow with the positions drawn, as the paper's do.
";
