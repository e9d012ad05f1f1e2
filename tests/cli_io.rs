//! `bppt import` and `bppt export` end to end on a small grid written to a temporary folder.

mod common;

use std::path::PathBuf;

const GRID: &str = "type octile\nheight 8\nwidth 12\nmap\n............\n............\n...@@@@.....\n...@@@@.....\n...@@@@.....\n...@@@@.....\n............\n............\n";
const SCEN: &str = "version 1\n0\tg.map\t12\t8\t0\t7\t11\t0\t13.9\n";

fn temp_dir(name: &str) -> PathBuf {
    common::cli::temp_dir("cli-io", name)
}

/// (succeeded, stdout, stderr) of `bppt ARGS`.
fn bppt(args: &[&str]) -> (bool, String, String) {
    let (code, out, err) = common::cli::run_text(args);
    (code == 0, out, err)
}

#[test]
fn import_a_grid_then_export_every_format() {
    let dir = temp_dir("all");
    let (grid, scen, map) = (
        dir.join("g.map"),
        dir.join("g.map.scen"),
        dir.join("g.json"),
    );
    std::fs::write(&grid, GRID).unwrap();
    std::fs::write(&scen, SCEN).unwrap();
    let s = |p: &PathBuf| p.to_str().unwrap().to_string();
    let (ok, _, err) = bppt(&[
        "import",
        &s(&grid),
        "--scen",
        &s(&scen),
        "--line",
        "2",
        "--cell",
        "5",
        "--origin",
        "60.17,24.94",
        "-o",
        &s(&map),
    ]);
    assert!(ok, "{err}");
    let m = bppt::Map::from_json_str(&std::fs::read_to_string(&map).unwrap()).unwrap();
    assert_eq!((m.width, m.height, m.obstacles.len()), (60.0, 40.0, 1));
    assert_eq!(
        (m.start, m.goal),
        (bppt::Point::new(2.5, 2.5), bppt::Point::new(57.5, 37.5))
    );
    let plan_opts = [
        "--mode",
        "certified",
        "--samples",
        "400",
        "--step",
        "0.5",
        "--spacing",
        "5",
    ];
    for format in ["geojson", "plan", "wpl", "csv", "svg", "png"] {
        let out = dir.join(format!("out.{format}"));
        let mut args = vec![
            "export",
            map.to_str().unwrap(),
            "--format",
            format,
            "-o",
            out.to_str().unwrap(),
        ];
        args.extend(plan_opts);
        let (ok, _, err) = bppt(&args);
        assert!(ok, "{format}: {err}");
        let bytes = std::fs::read(&out).unwrap();
        match format {
            "geojson" | "plan" => {
                let v: serde_json::Value = serde_json::from_slice(&bytes).unwrap();
                assert!(
                    v["features"][0]["geometry"]["type"] == "LineString" || v["fileType"] == "Plan",
                    "{format}"
                );
            }
            "wpl" => assert!(
                String::from_utf8(bytes)
                    .unwrap()
                    .lines()
                    .skip(1)
                    .all(|l| l.split('\t').count() == 12)
            ),
            "csv" => assert!(
                String::from_utf8(bytes)
                    .unwrap()
                    .starts_with("t,x,y,psi,u,lat,lon\n")
            ),
            "svg" => {
                assert!(roxmltree::Document::parse(std::str::from_utf8(&bytes).unwrap()).is_ok())
            }
            _ => assert_eq!(&bytes[..8], b"\x89PNG\r\n\x1a\n"),
        }
    }
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn bad_files_fail_with_one_clear_line_and_write_nothing() {
    let dir = temp_dir("bad");
    let short = dir.join("short.map");
    std::fs::write(&short, "type octile\nheight 8\nwidth 12\nmap\n....\n").unwrap();
    let out = dir.join("never.json");
    let (ok, _, err) = bppt(&[
        "import",
        short.to_str().unwrap(),
        "-o",
        out.to_str().unwrap(),
    ]);
    assert!(
        !ok && err.contains("short.map: grid size mismatch: 1 rows, but the header says 8"),
        "{err}"
    );
    assert!(!out.exists());
    let gj = dir.join("x.geojson");
    std::fs::write(&gj, "{\"type\": \"FeatureCollection\"}").unwrap();
    let (ok, _, err) = bppt(&["import", gj.to_str().unwrap()]);
    assert!(
        !ok && err.contains("not GeoJSON: a FeatureCollection needs a \"features\" array"),
        "{err}"
    );
    let (ok, _, err) = bppt(&["import", "whatever.kml"]);
    assert!(!ok && err.contains("cannot tell the format"), "{err}");
    std::fs::remove_dir_all(&dir).ok();
}

/// Regression (issue 9): a 1 m wall across the whole map gives the paper's `found` (every check
/// point at Δ = 5 m is clear), and `export` wrote that mission without a word.
#[test]
fn export_refuses_a_paper_curve_that_cuts_a_wall_unless_asked() {
    let dir = temp_dir("cut");
    let map = dir.join("wall.json");
    std::fs::write(
        &map,
        r#"{"version": 1, "width": 100, "height": 60, "start": [5, 30], "goal": [95, 30],
            "origin": {"lat": 60.17, "lon": 24.94},
            "obstacles": [{"x": 52.2, "y": 0, "w": 1, "h": 60}]}"#,
    )
    .unwrap();
    let m = map.to_str().unwrap();
    let plan_args = ["--mode", "paper", "--samples", "0", "--format", "wpl"];
    let (ok, _, err) = bppt(&[&["export", m][..], &plan_args[..]].concat());
    assert!(!ok, "a cut curve was exported");
    assert!(
        err.contains("cuts an obstacle near") && err.contains("--allow-cut"),
        "{err}"
    );
    let (ok, out, err) = bppt(&[&["export", m][..], &plan_args[..], &["--allow-cut"][..]].concat());
    assert!(ok, "{err}");
    assert!(out.starts_with("QGC WPL 110"), "{out}");
    // The default mode finds no way through a closed wall, and says so.
    let (ok, _, err) = bppt(&["export", m, "--format", "wpl"]);
    assert!(!ok && err.contains("no path found (no_path)"), "{err}");
}

#[test]
fn a_plan_that_climbs_over_a_building_exports_missions_and_a_flight_that_climb_over_it() {
    // A 40 m block across a 260 m line at 20 m: the default multirotor climbs over it (issue
    // 28): the missions carry each waypoint's altitude and the CSV's flight flies the plan's
    // height profile.
    let dir = temp_dir("over");
    let map = dir.join("over.json");
    std::fs::write(
        &map,
        r#"{"version": 1, "width": 300, "height": 300, "start": [20, 150], "goal": [280, 150],
            "altitude": 20, "origin": [60.17, 24.94],
            "obstacles": [{"x": 120, "y": 20, "w": 60, "h": 260, "height": 40}]}"#,
    )
    .unwrap();
    let m = map.to_str().unwrap();
    // The CSV climbs from 20 m to at least the roof (40 m) plus the roof clearance (5 m) over
    // the block (x in [120, 180]) and back down to 20 m, touching nothing.
    let (ok, csv, err) = bppt(&["export", m, "--format", "csv"]);
    assert!(ok && err.contains("touching no building in 3D"), "{err}");
    let mut lines = csv.lines();
    assert_eq!(lines.next(), Some("t,x,y,psi,u,h,lat,lon"));
    let rows: Vec<Vec<f64>> = lines
        .map(|l| l.split(',').map(|f| f.parse().unwrap()).collect())
        .collect();
    let (first, last) = (&rows[0], rows.last().unwrap());
    assert!((first[5] - 20.0).abs() < 1e-3 && (last[5] - 20.0).abs() < 1e-2);
    let over: Vec<f64> = rows
        .iter()
        .filter(|r| (120.0..=180.0).contains(&r[1]))
        .map(|r| r[5])
        .collect();
    assert!(
        !over.is_empty() && over.iter().all(|&h| h >= 45.0 - 1e-3),
        "{over:?}"
    );
    // WPL rows: index, current, frame, command, params 1-4, lat, lon, alt, autocontinue.
    let (ok, out, err) = bppt(&["export", m, "--format", "wpl"]);
    assert!(ok, "{err}");
    assert!(err.contains("Climbs over 1 building(s)"), "{err}");
    let rows: Vec<Vec<f64>> = out
        .lines()
        .skip(2)
        .map(|l| {
            l.split('\t')
                .map(|f| f.parse().unwrap_or(f64::NAN))
                .collect()
        })
        .collect();
    let alt = |command: f64| rows.iter().filter(move |r| r[3] == command).map(|r| r[10]);
    assert_eq!(
        alt(22.0).collect::<Vec<_>>(),
        vec![20.0],
        "takeoff to the map's altitude"
    );
    let top = alt(16.0).fold(0.0, f64::max);
    assert!(
        (45.0..=120.0).contains(&top),
        "over the 40 m roof + 5 m: {top}"
    );
    let (ok, out, err) = bppt(&["export", m, "--format", "plan"]);
    assert!(ok, "{err}");
    let plan: serde_json::Value = serde_json::from_str(&out).unwrap();
    assert_eq!(
        plan["bppt"]["altitude"]["overflown"],
        serde_json::json!([0])
    );
    assert_eq!(plan["bppt"]["altitude"]["ceiling_m"], 120.0);
    assert!(bppt(&["export", m, "--format", "geojson"]).0);
    // Round the block at one altitude, with a band of one altitude.
    let (ok, out, err) = bppt(&[
        "export",
        m,
        "--format",
        "wpl",
        "--min-altitude",
        "20",
        "--max-altitude",
        "20",
    ]);
    assert!(ok && out.starts_with("QGC WPL"), "{err}");
    assert!(!err.contains("Climbs over"), "{err}");
}
