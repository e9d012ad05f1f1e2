//! Importers on real data from `../shared/data` (skipped, with the reason printed, when it
//! is absent), and the maps shipped in `maps/` that were made from it.

use bppt::io::export::{self, MissionOptions, Waypoints};
use bppt::io::import::{self, Cover, GeoJsonOptions, Grid, OccupancyOptions, ProjectedExtent};
use bppt::{Map, Mode, PlanRequest, Status, World, plan};
use common::shipped_map;
use std::path::{Path, PathBuf};

mod common;

fn data_dir(sub: &str) -> Option<PathBuf> {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../shared/data")
        .join(sub);
    if dir.is_dir() {
        Some(dir)
    } else {
        eprintln!(
            "skipped: {} is absent (real test data lives outside the project)",
            dir.display()
        );
        None
    }
}

/// Every blocked cell is covered by exactly one obstacle and every free cell by none.
fn assert_exact_cover(grid: &Grid, map: &Map, cell: f64) {
    let mut count = vec![0u8; grid.cells.len()];
    for o in &map.obstacles {
        let (c0, r0) = ((o.x / cell).round() as usize, (o.y / cell).round() as usize);
        let (w, h) = ((o.w / cell).round() as usize, (o.h / cell).round() as usize);
        for r in r0..r0 + h {
            for c in c0..c0 + w {
                count[r * grid.width + c] += 1;
            }
        }
    }
    for (i, (&n, &blocked)) in count.iter().zip(&grid.cells).enumerate() {
        assert_eq!(
            n,
            u8::from(blocked),
            "cell ({}, {})",
            i % grid.width,
            i / grid.width
        );
    }
}

#[test]
fn helsinki_buildings_become_obstacles_inside_the_area() {
    let Some(dir) = data_dir("osm-helsinki") else {
        return;
    };
    let text = std::fs::read_to_string(dir.join("buildings.geojson")).unwrap();
    let bbox = import::import_geojson(&text, &GeoJsonOptions::default()).unwrap();
    assert_eq!(
        bbox.obstacles.len(),
        446,
        "one bounding rectangle per building"
    );
    // About 1.0 x 1.6 km of central Helsinki.
    assert!(
        (900.0..1100.0).contains(&bbox.width) && (1500.0..1750.0).contains(&bbox.height),
        "{} x {}",
        bbox.width,
        bbox.height
    );
    let with_height = bbox.obstacles.iter().filter(|o| o.height.is_some()).count();
    assert!(
        (149..=165).contains(&with_height),
        "{with_height} buildings have a height"
    );
    let cells = import::import_geojson(
        &text,
        &GeoJsonOptions {
            cover: Cover::Cells,
            cell: 2.0,
            ..GeoJsonOptions::default()
        },
    )
    .unwrap();
    let area = cells.area();
    for m in [&bbox, &cells] {
        for o in &m.obstacles {
            assert!(
                o.x >= 0.0
                    && o.y >= 0.0
                    && o.x + o.w <= area.x1 + 1e-9
                    && o.y + o.h <= area.y1 + 1e-9,
                "{o:?}"
            );
        }
        let world = World::new(m);
        assert!(world.point_free(m.start) && world.point_free(m.goal));
    }
    // The tight cover holds less ground than the bounding boxes, and every building.
    let ground = |m: &Map| m.obstacles.iter().map(|o| o.w * o.h).sum::<f64>();
    assert!(
        ground(&cells) < 0.8 * ground(&bbox),
        "{} vs {}",
        ground(&cells),
        ground(&bbox)
    );
    let labels: std::collections::HashSet<_> =
        cells.obstacles.iter().map(|o| o.label.clone()).collect();
    assert_eq!(labels.len(), 446);
    let o = bbox.origin.unwrap();
    assert!((o.lat - 60.1641551).abs() < 1e-9 && (o.lon - 24.9351846).abs() < 1e-9);
}

#[test]
fn atlanta_footprints_import_in_utm_with_the_tile_extent() {
    let Some(dir) = data_dir("satellite-atlanta") else {
        return;
    };
    let text = std::fs::read_to_string(dir.join("geotiff_labels.geojson")).unwrap();
    let extent = ProjectedExtent {
        west: 733_601.0,
        south: 3_725_139.0 - 450.0,
        width: 450.0,
        height: 450.0,
    };
    let map = import::import_geojson(
        &text,
        &GeoJsonOptions {
            extent: Some(extent),
            ..GeoJsonOptions::default()
        },
    )
    .unwrap();
    assert_eq!(map.obstacles.len(), 43);
    assert_eq!((map.width, map.height), (450.0, 450.0));
    let o = map.origin.unwrap();
    assert!(
        (o.lat - 33.636418).abs() < 1e-6 && (o.lon + 84.481419).abs() < 1e-6,
        "{o:?}"
    );
    assert_eq!(
        map.obstacles,
        shipped_map("atlanta.json").obstacles,
        "maps/atlanta.json is up to date"
    );
}

#[test]
fn movingai_street_maps_merge_into_few_rectangles_covering_exactly() {
    let Some(dir) = data_dir("movingai-street") else {
        return;
    };
    for name in ["Berlin_1_256", "Boston_2_256", "Paris_0_256"] {
        let text = std::fs::read_to_string(dir.join(format!("{name}.map"))).unwrap();
        let grid = import::parse_movingai_map(&text).unwrap();
        let map = import::import_movingai(&text, None, 1.0).unwrap();
        let blocked = grid.blocked_count();
        assert!(
            map.obstacles.len() * 5 < blocked,
            "{name}: {} rectangles for {blocked} cells",
            map.obstacles.len()
        );
        assert_exact_cover(&grid, &map, 1.0);
        eprintln!(
            "{name}: {blocked} blocked cells -> {} rectangles",
            map.obstacles.len()
        );
        let scen = import::parse_scenarios(
            &std::fs::read_to_string(dir.join(format!("{name}.map.scen"))).unwrap(),
        )
        .unwrap();
        let world = World::new(&map);
        for s in scen.iter().step_by(97) {
            let m = import::import_movingai(&text, Some(s), 2.5).unwrap();
            assert_eq!((m.width, m.height), (640.0, 640.0));
            assert!(
                World::new(&m).point_free(m.start) && World::new(&m).point_free(m.goal),
                "{name} line {}",
                s.line
            );
        }
        assert!(world.point_free(map.start) && world.point_free(map.goal));
    }
}

#[test]
fn a_movingai_scenario_is_planned_no_shorter_than_the_straight_line() {
    let Some(dir) = data_dir("movingai-street") else {
        return;
    };
    let text = std::fs::read_to_string(dir.join("Berlin_1_256.map")).unwrap();
    let scen = import::parse_scenarios(
        &std::fs::read_to_string(dir.join("Berlin_1_256.map.scen")).unwrap(),
    )
    .unwrap();
    let s = scen.iter().find(|s| s.bucket == 20).unwrap();
    let map = import::import_movingai(&text, Some(s), 1.0).unwrap();
    let request = PlanRequest {
        samples: 4000,
        step: 0.5,
        mode: Mode::Certified,
        ..PlanRequest::default()
    };
    let result = plan(&map, &request).unwrap();
    assert_eq!(result.status, Status::Found);
    assert!(result.stats.continuous_clear);
    let straight = map.start.distance(map.goal);
    assert!(
        result.stats.length >= straight - 1e-9,
        "{} < {straight}",
        result.stats.length
    );
}

#[test]
fn occupancy_images_cover_exactly_their_dark_pixels() {
    let Some(dir) = data_dir("motion-planning-datasets") else {
        return;
    };
    for family in ["forest", "single_bugtrap", "alternating_gaps", "mazes"] {
        for n in 900..905 {
            let bytes = std::fs::read(dir.join(family).join(format!("{n}.png"))).unwrap();
            let grid = import::occupancy::occupancy_grid_from_png(
                &bytes,
                import::occupancy::DEFAULT_DARK_THRESHOLD,
            )
            .unwrap();
            assert_eq!((grid.width, grid.height), (201, 201));
            let map = import::import_occupancy_png(&bytes, &OccupancyOptions::default()).unwrap();
            let blocked = grid.blocked_count();
            assert!(
                blocked > 0 && map.obstacles.len() * 3 < blocked,
                "{family}/{n}: {} rects, {blocked} cells",
                map.obstacles.len()
            );
            assert_exact_cover(&grid, &map, 1.0);
        }
    }
}

#[test]
fn shipped_real_maps_load_with_attribution_and_images() {
    let atlanta = shipped_map("atlanta.json");
    assert!(
        atlanta
            .attribution
            .as_deref()
            .unwrap()
            .contains("SpaceNet / Maxar")
    );
    assert!(
        atlanta
            .attribution
            .as_deref()
            .unwrap()
            .contains("OpenStreetMap")
    );
    let bg = atlanta.background.as_ref().unwrap();
    assert_eq!((bg.width, bg.height), (450.0, 450.0));
    let image = Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("maps")
        .join(&bg.image);
    let size = std::fs::metadata(&image).unwrap().len();
    assert!(size < 1_000_000, "{} is {size} bytes", image.display());
    let decoder = png::Decoder::new(std::io::BufReader::new(
        std::fs::File::open(&image).unwrap(),
    ));
    let info = decoder.read_info().unwrap();
    assert_eq!((info.info().width, info.info().height), (900, 900));
    let helsinki = shipped_map("helsinki.json");
    assert!(
        helsinki
            .attribution
            .as_deref()
            .unwrap()
            .contains("© OpenStreetMap contributors")
    );
    assert!(helsinki.origin.is_some() && atlanta.origin.is_some());
}

#[test]
fn the_atlanta_map_exports_a_mission_ending_at_the_goal() {
    let map = shipped_map("atlanta.json");
    let result = plan(
        &map,
        &PlanRequest {
            samples: 1000,
            mode: Mode::Certified,
            ..PlanRequest::default()
        },
    )
    .unwrap();
    assert_eq!(result.status, Status::Found);
    let spline = result.spline.as_ref().unwrap();
    let text = export::path_text(
        &map,
        spline,
        export::TextFormat::Plan,
        &MissionOptions::default(),
    )
    .unwrap();
    let v: serde_json::Value = serde_json::from_str(&text).unwrap();
    let items = v["mission"]["items"].as_array().unwrap();
    let last = items.last().unwrap();
    assert_eq!(last["command"], 21, "lands at the goal");
    let p = last["params"].as_array().unwrap();
    let frame = bppt::io::geo::LocalFrame::new(map.origin.unwrap());
    let goal = frame.to_local(p[4].as_f64().unwrap(), p[5].as_f64().unwrap());
    assert!(goal.distance(map.goal) < 1e-6);
    let fence = &v["bppt"]["fence"];
    assert!(fence["vertices"].as_u64().unwrap() <= 64, "{fence}");
    assert!(!v["geoFence"]["polygons"].as_array().unwrap().is_empty());
    let _ = Waypoints::default();
}
