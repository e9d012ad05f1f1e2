//! `bppt import` with no `--start`/`--goal` gives a map that plans: the ends go in the largest
//! piece of free space, far apart, away from walls. On the shared OpenStreetMap buildings of
//! central Helsinki (skipped, with the reason printed, when `../shared/data` is absent), then
//! on maps made here whose free space is split.

mod common;

use bppt::{Map, World};

use std::path::{Path, PathBuf};

fn temp_dir(name: &str) -> PathBuf {
    common::cli::temp_dir("import-plannable", name)
}

fn s(p: &Path) -> String {
    p.to_str().unwrap().to_string()
}

/// `bppt ARGS`, asserting that it succeeded; its stdout.
fn ok(args: &[&str]) -> String {
    let (code, out, err) = common::cli::run_text(args);
    assert_eq!(code, 0, "bppt {args:?}: {err}");
    out
}

#[test]
fn helsinki_imports_plans_and_exports_every_format_with_no_option() {
    let data = Path::new(env!("CARGO_MANIFEST_DIR")).join("../shared/data/osm-helsinki");
    if !data.is_dir() {
        eprintln!(
            "skipped: {} is absent (real test data lives outside the project)",
            data.display()
        );
        return;
    }
    let dir = temp_dir("helsinki");
    let map_path = dir.join("helsinki.json");
    let (code, _, err) = common::cli::run_text(&[
        "import",
        &s(&data.join("buildings.geojson")),
        "-o",
        &s(&map_path),
    ]);
    assert_eq!(code, 0, "{err}");
    let map = Map::from_json_str(&std::fs::read_to_string(&map_path).unwrap()).unwrap();
    // Buildings without a height say how they are treated (issue 28).
    let heights = map.obstacles.iter().filter(|o| o.height.is_some()).count();
    assert!(heights > 0 && heights < map.obstacles.len());
    let said = format!(
        "{heights} of them have a height (GeoJSON `height`, else `levels` or `building:levels` x 3 m); \
         the other {} are taken as taller than any flight",
        map.obstacles.len() - heights
    );
    assert!(err.contains(&said), "{err}");
    // Far apart: more than half the area's diagonal (1.0 x 1.6 km), each with room to turn.
    let diagonal = map.width.hypot(map.height);
    assert!(
        map.start.distance(map.goal) > diagonal / 2.0,
        "{:?} {:?}",
        map.start,
        map.goal
    );
    let world = World::new(&map);
    for p in [map.start, map.goal] {
        assert!(world.point_free(p));
        let edges = [p.x, p.y, map.width - p.x, map.height - p.y];
        let walls = map.obstacles.iter().map(|o| o.rect().distance_to_point(p));
        let room = edges.into_iter().chain(walls).fold(f64::INFINITY, f64::min);
        assert!(room > 9.0, "{p:?} is {room} m from a wall");
    }
    let plan: serde_json::Value =
        serde_json::from_str(&ok(&["plan", &s(&map_path), "--json"])).unwrap();
    assert_eq!(plan["status"], "found", "{plan}");
    assert_eq!(plan["stats"]["flyable"], true, "{}", plan["stats"]);
    // The default plan climbs over buildings (issue 28): the CSV's flight carries its height
    // profile, from the cruise altitude up over the roofs and back, touching nothing in 3D.
    if let Some(top) = plan["height"]["top_altitude"].as_f64() {
        let cruise = plan["height"]["cruise_altitude"].as_f64().unwrap();
        let (code, csv, err) = common::cli::run_text(&["export", "--format", "csv", &s(&map_path)]);
        assert!(
            code == 0 && err.contains("touching no building in 3D"),
            "{err}"
        );
        let mut lines = csv.lines();
        assert_eq!(lines.next(), Some("t,x,y,psi,u,h,lat,lon"));
        let h: Vec<f64> = lines
            .map(|l| l.split(',').nth(5).unwrap().parse().unwrap())
            .collect();
        let (lo, hi) = h.iter().fold((f64::INFINITY, 0.0f64), |(lo, hi), &v| {
            (lo.min(v), hi.max(v))
        });
        assert!((h[0] - cruise).abs() < 1e-3 && (h[h.len() - 1] - cruise).abs() < 0.05);
        assert!(
            lo >= cruise - 0.05 && hi > cruise + 5.0 && hi <= top + 1.0,
            "{lo} to {hi} m"
        );
    }
    for format in ["plan", "wpl", "geojson", "csv", "svg", "png"] {
        let out = dir.join(format!("helsinki.{format}"));
        ok(&["export", "--format", format, &s(&map_path), "-o", &s(&out)]);
        assert!(std::fs::metadata(&out).unwrap().len() > 100, "{format}");
    }
    // A real mission: take-off, the waypoints along the curve, landing; over the buildings
    // the plan climbs over, its waypoints climb too.
    let mission: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(dir.join("helsinki.plan")).unwrap()).unwrap();
    let items = mission["mission"]["items"].as_array().unwrap();
    assert!(items.len() > 10, "{} items", items.len());
    if let Some(top) = plan["height"]["top_altitude"].as_f64() {
        let alts: Vec<f64> = items
            .iter()
            .filter(|i| i["command"] == 16)
            .map(|i| i["params"][6].as_f64().unwrap())
            .collect();
        let highest = alts.iter().copied().fold(0.0, f64::max);
        assert!(
            highest > plan["height"]["cruise_altitude"].as_f64().unwrap() + 5.0
                && highest <= top + 1e-6,
            "waypoints up to {highest} m, the plan up to {top} m"
        );
    }
}

#[test]
fn a_split_map_gets_both_ends_in_its_larger_piece() {
    // Two blocks of GeoJSON footprints wall a strip 60 m wide off the west of the area; the
    // old rule (start near the south-west corner, goal near the north-east) put the ends on
    // the two sides of the wall.
    let dir = temp_dir("split");
    let lon = |x: f64| 24.94 + x / 55_800.0; // about 55.8 km per degree of longitude at 60° N
    let lat = |y: f64| 60.17 + y / 111_320.0;
    let rect = |x0: f64, y0: f64, x1: f64, y1: f64| {
        format!(
            r#"{{"type":"Feature","properties":{{}},"geometry":{{"type":"Polygon","coordinates":[[[{a},{b}],[{c},{b}],[{c},{d}],[{a},{d}],[{a},{b}]]]}}}}"#,
            a = lon(x0),
            b = lat(y0),
            c = lon(x1),
            d = lat(y1)
        )
    };
    // A wall from the south edge to the north edge (the area is the data's bounds), and a
    // block in the east so the east is the larger piece but not empty.
    let features = [
        rect(0.0, 0.0, 1.0, 1.0),
        rect(60.0, 0.0, 64.0, 400.0),
        rect(150.0, 100.0, 200.0, 200.0),
        rect(299.0, 399.0, 300.0, 400.0),
    ];
    let text = format!(
        r#"{{"type":"FeatureCollection","features":[{}]}}"#,
        features.join(",")
    );
    let file = dir.join("split.geojson");
    std::fs::write(&file, text).unwrap();
    let map_path = dir.join("split.json");
    ok(&["import", &s(&file), "-o", &s(&map_path)]);
    let map = Map::from_json_str(&std::fs::read_to_string(&map_path).unwrap()).unwrap();
    let wall = map
        .obstacles
        .iter()
        .find(|o| o.h > 300.0)
        .expect("the wall")
        .x;
    assert!(
        map.start.x > wall && map.goal.x > wall,
        "{:?} {:?} wall at {wall}",
        map.start,
        map.goal
    );
    let plan: serde_json::Value =
        serde_json::from_str(&ok(&["plan", &s(&map_path), "--json"])).unwrap();
    assert_eq!(plan["status"], "found", "{plan}");
}

#[test]
fn a_map_with_no_room_says_so() {
    let dir = temp_dir("full");
    let file = dir.join("full.map");
    std::fs::write(&file, "type octile\nheight 2\nwidth 3\nmap\n@@@\n@@@\n").unwrap();
    let (code, _, err) = common::cli::run_text(&["import", &s(&file)]);
    assert_ne!(code, 0);
    assert!(err.contains("no free position for the start"), "{err}");
}
