//! `bppt experiment paper` with a few seeds: the report parses, covers every figure of the
//! paper's §4 in both modes with its pictures, and every number but the times is the same on
//! one thread and on two.

use serde_json::Value;
use std::path::{Path, PathBuf};
use std::process::Command;

/// The figures of the paper's §4 the report must cover.
const FIGURES: [&str; 11] = [
    "Fig. 4",
    "Fig. 5",
    "Fig. 6",
    "Fig. 7",
    "Fig. 8",
    "Fig. 9",
    "Fig. 10",
    "Fig. 10 (0.5 m)",
    "Fig. 11",
    "Fig. 12",
    "Fig. 13",
];

const SEEDS: usize = 3;

fn run(dir: &Path, threads: usize) -> (String, Value) {
    let md = dir.join(format!("paper-{threads}.md"));
    let js = dir.join(format!("paper-{threads}.json"));
    bppt_ok(&[
        "experiment",
        "paper",
        "--seeds",
        &SEEDS.to_string(),
        "--threads",
        &threads.to_string(),
        "-o",
        md.to_str().unwrap(),
        "--json",
        js.to_str().unwrap(),
    ]);
    let json = serde_json::from_str(&std::fs::read_to_string(js).unwrap()).unwrap();
    (std::fs::read_to_string(md).unwrap(), json)
}

fn without_times(mut v: Value) -> Value {
    for f in v["figures"].as_array_mut().unwrap() {
        for m in f["modes"].as_array_mut().unwrap() {
            m["stats"].as_object_mut().unwrap().remove("plan_ms");
        }
    }
    for r in v["readings"].as_array_mut().unwrap() {
        r["stats"].as_object_mut().unwrap().remove("plan_ms");
    }
    v
}

/// Runs bppt with `args` in the project's folder and returns its output, which must be a
/// success.
fn bppt_ok(args: &[&str]) -> String {
    let out = Command::new(env!("CARGO_BIN_EXE_bppt"))
        .current_dir(env!("CARGO_MANIFEST_DIR"))
        .args(args)
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "{args:?}: {}",
        String::from_utf8_lossy(&out.stderr)
    );
    String::from_utf8(out.stdout).unwrap()
}

fn scratch(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("bppt-experiment-{name}-{}", std::process::id()));
    std::fs::create_dir_all(&d).unwrap();
    d
}

#[test]
fn the_paper_experiment_covers_every_figure_and_does_not_depend_on_threads() {
    let dir = scratch("paper");
    let (md, one) = run(&dir, 1);
    let (_, two) = run(&dir, 2);
    assert_eq!(
        without_times(one.clone()),
        without_times(two),
        "1 thread vs 2"
    );
    let figures = one["figures"].as_array().unwrap();
    assert_eq!(figures.len(), FIGURES.len());
    for (f, name) in figures.iter().zip(FIGURES) {
        assert_eq!(f["figure"], name);
        let modes: Vec<&str> = f["modes"]
            .as_array()
            .unwrap()
            .iter()
            .map(|m| m["mode"].as_str().unwrap())
            .collect();
        assert_eq!(modes, ["paper", "certified"], "{name}");
        for m in f["modes"].as_array().unwrap() {
            let s = &m["stats"];
            assert_eq!(s["runs"], SEEDS, "{name}");
            let found = s["found"].as_u64().unwrap() as usize;
            assert!(found <= SEEDS);
            // Clear everywhere is a subset of found at the check points.
            assert!(
                s["found_clear"].as_u64().unwrap() as usize <= found,
                "{name}"
            );
            // Quartiles are ordered; absent only when nothing was found.
            match s["positions_used"].as_array() {
                Some(q) => {
                    let q: Vec<f64> = q.iter().map(|v| v.as_f64().unwrap()).collect();
                    assert!(found > 0 && q[0] <= q[1] && q[1] <= q[2], "{name}: {q:?}");
                }
                None => assert_eq!(found, 0, "{name}"),
            }
        }
        // The report has the figure's section, a table row per mode and the paper's number.
        let section = md
            .split(&format!("## {name}:"))
            .nth(1)
            .unwrap_or_else(|| panic!("no section for {name}"));
        let section = section.split("\n## ").next().unwrap();
        for mode in ["paper", "certified"] {
            let row = section
                .lines()
                .find(|l| l.starts_with(&format!("| {mode} |")))
                .unwrap_or_else(|| panic!("{name}: no {mode} row"));
            let cells: Vec<&str> = row.split('|').map(str::trim).collect();
            assert_eq!(
                cells[2],
                format!(
                    "{}/{SEEDS}",
                    f["modes"][if mode == "paper" { 0 } else { 1 }]["stats"]["found"]
                ),
                "{name}"
            );
        }
        match f["paper_needed"].as_u64() {
            Some(n) => assert!(section.contains(&format!("needed {n} positions")), "{name}"),
            None => assert!(section.contains("The paper: failed ("), "{name}"),
        }
        // Every picture the report links exists and is an SVG document.
        for link in section.split("](").skip(1) {
            let file = link.split(')').next().unwrap();
            let svg = std::fs::read_to_string(dir.join(file)).unwrap();
            let doc = roxmltree::Document::parse(&svg).unwrap();
            assert_eq!(doc.root_element().tag_name().name(), "svg");
            assert!(
                doc.descendants().any(|n| n.has_tag_name("circle")),
                "{file}: no positions"
            );
        }
    }
    let r = &one["correlation"];
    assert!(r["runs"].as_u64().unwrap() > 0);
    let r_free = r["r_free_samples"].as_f64().unwrap();
    assert!((-1.0..=1.0).contains(&r_free));
    assert!(md.contains("correlation.svg") && dir.join("paper-1/correlation.svg").exists());
    assert!(md.contains("## Where our reading of the paper differs"));
    std::fs::remove_dir_all(dir).unwrap();
}

#[test]
fn an_unknown_experiment_is_a_one_line_error() {
    let out = Command::new(env!("CARGO_BIN_EXE_bppt"))
        .args(["experiment", "fig99"])
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(2));
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(err.lines().count(), 1, "{err}");
    assert!(err.contains("unrecognized subcommand 'fig99'"), "{err}");
}

#[test]
fn the_comparison_exports_the_maps_for_ompl_and_reads_its_results_back() {
    let dir = scratch("compare");
    let bppt = |args: &[&str]| {
        let common = ["experiment", "compare", "--seeds", "1", "--scenarios", "1"];
        // The paper maps only: the test must not need data.
        let data = ["--images", "1", "--data", "/nonexistent"];
        bppt_ok(&[&common[..], &data, args].concat());
    };
    let cases = dir.join("cases.txt");
    bppt(&["--export-cases", cases.to_str().unwrap()]);
    let text = std::fs::read_to_string(&cases).unwrap();
    assert!(
        text.starts_with("cases 2\ncase paper-area-1\narea 0 0 200 150\n"),
        "{text}"
    );
    // Rectangles as the map has them (no clearance on the paper maps).
    assert!(text.contains("rects 6\n24 25 58 52\n"), "{text}");
    // OMPL's lines (as the harness writes them) join the table beside bppt's planners.
    let ompl = dir.join("ompl.jsonl");
    std::fs::write(
        &ompl,
        "{\"case\":\"paper-area-1\",\"planner\":\"BITstar\",\"seed\":1,\"found\":true,\"length\":240.0,\"ms\":300.0,\"vertices\":20}\n\
         {\"case\":\"elsewhere/1\",\"planner\":\"PRM\",\"seed\":1,\"found\":true,\"length\":1.0,\"ms\":1.0,\"vertices\":2}\n",
    )
    .unwrap();
    let md = dir.join("comparison.md");
    bppt(&["--ompl", ompl.to_str().unwrap(), "-o", md.to_str().unwrap()]);
    let md = std::fs::read_to_string(md).unwrap();
    let rows: Vec<Vec<&str>> = md
        .lines()
        .filter(|l| l.starts_with("| paper area"))
        .map(|l| l.split('|').map(str::trim).collect())
        .collect();
    let planners: Vec<&str> = rows
        .iter()
        .filter(|r| r[1] == "paper area 1 (1)")
        .map(|r| r[2])
        .collect();
    assert_eq!(
        planners,
        [
            "paper",
            "certified",
            "prm",
            "rrt",
            "rrt_connect",
            "ompl BITstar"
        ]
    );
    for r in &rows {
        let (found, all) = r[3].split_once('/').unwrap();
        assert!(
            found.parse::<u32>().unwrap() <= all.parse::<u32>().unwrap(),
            "{r:?}"
        );
        // Clear everywhere is a part of found, of the same runs.
        let (clear, all_c) = r[4].split_once('/').unwrap();
        assert!(
            all_c == all && clear.parse::<u32>().unwrap() <= found.parse::<u32>().unwrap(),
            "{r:?}"
        );
        if found != "0" {
            // Length over the best found on the map: never below 1 without a known optimum.
            assert!(r[5].parse::<f64>().unwrap() >= 1.0 - 1e-9, "{r:?}");
        }
    }
    let bit = rows.iter().find(|r| r[2] == "ompl BITstar").unwrap();
    assert_eq!(bit[6], "corners", "a polyline has no curvature bound");
    assert_eq!(bit[7], "0/1", "a polyline is not certified");
    let certified = rows
        .iter()
        .find(|r| r[1] == "paper area 1 (1)" && r[2] == "certified")
        .unwrap();
    assert_eq!(certified[7], "1/1", "the default mode is certified");
    std::fs::remove_dir_all(dir).unwrap();
}

/// `--harness` runs OMPL's harness from the comparison itself, in rounds alternating with
/// bppt's runs: here a stand-in harness that logs how it was called and reports one run per
/// call, its time the call's number, so the table's median shows every round was counted.
/// (A shell script stands in: Unix only.)
#[cfg(unix)]
#[test]
fn the_comparison_alternates_rounds_with_the_harness_and_runs_the_anytime_planners_once() {
    let dir = scratch("harness");
    let log = dir.join("calls.log");
    let exe = dir.join("harness");
    std::fs::write(
        &exe,
        format!(
            "#!/bin/sh\n\
             echo \"$@\" >> {log}\n\
             n=$(wc -l < {log})\n\
             case \"$9\" in\n\
             RRTstar*) echo '{{\"case\":\"paper-area-1\",\"planner\":\"RRTstar\",\"seed\":'$3',\"found\":true,\"length\":240.0,\"ms\":1000.0,\"vertices\":20}}' ;;\n\
             *) echo '{{\"case\":\"paper-area-1\",\"planner\":\"RRTConnect\",\"seed\":'$3',\"found\":true,\"length\":250.0,\"ms\":'$n',\"vertices\":9}}'\n\
                echo '{{\"case\":\"paper-area-1\",\"planner\":\"DubinsRRTConnect+simplify\",\"seed\":'$3',\"found\":false,\"length\":0,\"ms\":null,\"vertices\":0,\"crashed\":true}}' ;;\n\
             esac\n",
            log = log.display()
        ),
    )
    .unwrap();
    let md = dir.join("comparison.md");
    let run = |extra: &[&str]| {
        Command::new(env!("CARGO_BIN_EXE_bppt"))
            .current_dir(env!("CARGO_MANIFEST_DIR"))
            .args([
                "experiment",
                "compare",
                "--seeds",
                "1",
                "--data",
                "/nonexistent",
            ])
            .args(["-o", md.to_str().unwrap()])
            .args(extra)
            .output()
            .unwrap()
    };
    use std::os::unix::fs::PermissionsExt;
    std::fs::set_permissions(&exe, std::fs::Permissions::from_mode(0o755)).unwrap();
    let out = run(&[
        "--harness",
        exe.to_str().unwrap(),
        "--rounds",
        "3",
        "--time",
        "0.5",
    ]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let calls = std::fs::read_to_string(&log).unwrap();
    let calls: Vec<&str> = calls.lines().collect();
    assert_eq!(
        calls.len(),
        4,
        "three rounds, then the anytime planners: {calls:?}"
    );
    for c in &calls[..3] {
        assert!(
            c.ends_with("--seed 1 --time 0.5 --radius 5 --planners RRTConnect,RRTConnect+simplify,RRTConnect+simplify@0.5m,DubinsRRTConnect+simplify,PRM"),
            "{c}"
        );
    }
    assert!(
        calls[3].ends_with("--planners RRTstar,BITstar"),
        "{}",
        calls[3]
    );
    let md = std::fs::read_to_string(&md).unwrap();
    let row = |planner: &str| -> Vec<String> {
        md.lines()
            .find(|l| {
                l.starts_with("| paper area 1 (1) |") && l.contains(&format!("| {planner} |"))
            })
            .unwrap_or_else(|| panic!("no {planner} row: {md}"))
            .split('|')
            .map(|c| c.trim().to_string())
            .collect()
    };
    let rrtc = row("ompl RRTConnect");
    assert_eq!(
        rrtc[3], "1/1",
        "counted once, from the first round: {rrtc:?}"
    );
    assert_eq!(
        rrtc[8], "2.00",
        "the median time over the rounds' 1, 2 and 3 ms: {rrtc:?}"
    );
    assert_eq!(row("ompl RRTstar")[3], "1/1");
    // A run the harness reports as crashed: not found, and no time.
    let crashed = row("ompl DubinsRRTConnect+simplify");
    assert_eq!(
        (crashed[3].as_str(), crashed[8].as_str()),
        ("0/1", "–"),
        "{crashed:?}"
    );
    assert_eq!(row("certified")[3], "1/1", "bppt's runs counted once too");
    assert!(md.contains("in 3 rounds that alternate"), "{md}");
    // A harness that fails, and a budget that is not a time, are refused by name.
    std::fs::write(&exe, "#!/bin/sh\necho 'no such case file' >&2\nexit 3\n").unwrap();
    let out = run(&["--harness", exe.to_str().unwrap()]);
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(
        !out.status.success() && err.contains("no such case file"),
        "{err}"
    );
    let out = run(&["--harness", exe.to_str().unwrap(), "--time=-1"]);
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(
        !out.status.success() && err.contains("expected a number of seconds in (0, 60]"),
        "{err}"
    );
    std::fs::remove_dir_all(dir).unwrap();
}

/// `bppt bench --scenarios` keeps the planner (its obstacle index and roadmaps) from line to
/// line; `--cold` starts a new one for every line. The plans are the same either way: only
/// the times may differ.
#[test]
fn the_scenario_bench_plans_the_same_lines_warm_and_cold() {
    let dir = scratch("scen");
    // A 40 x 30 cell street grid: two blocks and a wall with a gap, 2 m cells.
    let mut rows = vec![vec![b'.'; 40]; 30];
    for (x0, y0, x1, y1) in [(5, 5, 14, 12), (20, 16, 30, 25), (33, 0, 34, 21)] {
        for row in rows.iter_mut().take(y1 + 1).skip(y0) {
            for c in row.iter_mut().take(x1 + 1).skip(x0) {
                *c = b'@';
            }
        }
    }
    let grid: Vec<String> = rows
        .iter()
        .map(|r| String::from_utf8(r.clone()).unwrap())
        .collect();
    let map = dir.join("t.map");
    std::fs::write(
        &map,
        format!(
            "type octile\nheight 30\nwidth 40\nmap\n{}\n",
            grid.join("\n")
        ),
    )
    .unwrap();
    let scen = dir.join("t.map.scen");
    std::fs::write(
        &scen,
        "version 1\n\
         0\tt.map\t40\t30\t1\t1\t38\t28\t48.5\n\
         0\tt.map\t40\t30\t2\t27\t38\t2\t46.5\n\
         0\tt.map\t40\t30\t17\t2\t18\t27\t30.0\n",
    )
    .unwrap();
    let (map, scen) = (map.to_str().unwrap(), scen.to_str().unwrap());
    let bench = |extra: &[&str]| {
        let args = ["bench", "--scenarios", map, "--scen", scen, "--count", "3"];
        bppt_ok(&[&args[..], extra].concat())
    };
    let (warm, cold) = (bench(&[]), bench(&["--cold"]));
    assert!(
        warm.contains("# obstacle index and corner indices: kept from line to line"),
        "{warm}"
    );
    assert!(
        warm.contains("# obstacle index (with the corner indices): built 1 time(s)"),
        "{warm}"
    );
    assert!(
        cold.contains("# obstacle index and corner indices: built for every line (--cold)"),
        "{cold}"
    );
    assert!(
        cold.contains("# obstacle index (with the corner indices): built 3 time(s)"),
        "{cold}"
    );
    // Every column but the plan time, line by line (the rows of scenario lines: a line
    // number first, not the header, the median, the 95th percentile or the worst).
    let plans = |text: &str| -> Vec<String> {
        text.lines()
            .filter(|l| {
                l.strip_prefix("| ")
                    .and_then(|r| r.split(' ').next())
                    .is_some_and(|first| first.parse::<usize>().is_ok())
            })
            .map(|l| l.rsplitn(3, '|').nth(2).unwrap().to_string())
            .collect()
    };
    let (w, c) = (plans(&warm), plans(&cold));
    assert_eq!(w.len(), 3, "{w:?} {warm}");
    assert!(w.iter().all(|l| l.contains("| found | yes |")), "{warm}");
    assert!(
        warm.contains("| 95th percentile |") && warm.contains("| worst |"),
        "{warm}"
    );
    assert_eq!(w, c);
    std::fs::remove_dir_all(dir).unwrap();
}

#[test]
fn the_bench_counts_the_paper_modes_found_beside_found_and_clear_everywhere() {
    // Paper area 1 as printed at L = 200, Δ = 5 m: seeds 1 to 3 are found at their check
    // points; seed 1's curve cuts a building between two of them (docs/paper-reproduction.md).
    let map = Path::new(env!("CARGO_MANIFEST_DIR")).join("maps/paper-area-1.json");
    let out = bppt_ok(&[
        "bench",
        map.to_str().unwrap(),
        "--mode",
        "paper",
        "--samples",
        "200",
        "--steps",
        "5",
        "--budget-ms",
        "0",
    ]);
    let header = out.lines().find(|l| l.starts_with("map ")).unwrap();
    assert!(header.ends_with("found   clear  flyable"), "{header}");
    let row: Vec<&str> = out.lines().last().unwrap().split_whitespace().collect();
    let pct = |s: &str| s.trim_end_matches('%').parse::<f64>().unwrap();
    let (runs, found, clear) = (row[3], pct(row[7]), pct(row[8]));
    assert_eq!(runs, "3", "{out}");
    assert!(found == 100.0 && clear < found, "{out}");
}
