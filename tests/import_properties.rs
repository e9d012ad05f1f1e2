//! Property tests: importers never panic on arbitrary input, and what they build is valid.

use bppt::io::import::{self, Cover, GeoJsonOptions, OccupancyOptions};
use proptest::prelude::*;

fn config() -> ProptestConfig {
    ProptestConfig {
        cases: 64,
        ..ProptestConfig::default()
    }
}

/// A random polygon near Helsinki as a GeoJSON ring of `[lon, lat]` positions.
fn ring() -> impl Strategy<Value = Vec<(f64, f64)>> {
    (
        24.9f64..25.0,
        60.1f64..60.2,
        prop::collection::vec((0.0f64..3e-4, 0.0f64..2e-4), 3..9),
    )
        .prop_map(|(lon, lat, offs)| {
            offs.into_iter()
                .map(|(dx, dy)| (lon + dx, lat + dy))
                .collect()
        })
}

proptest! {
    #![proptest_config(config())]

    #[test]
    fn geojson_import_never_panics_on_text(text in ".{0,200}") {
        let _ = import::import_geojson(&text, &GeoJsonOptions::default());
    }

    #[test]
    fn random_footprints_give_valid_maps_with_obstacles_inside(rings in prop::collection::vec(ring(), 1..6), cells in any::<bool>()) {
        let features: Vec<serde_json::Value> = rings.iter().map(|r| {
            let mut pos: Vec<[f64; 2]> = r.iter().map(|&(x, y)| [x, y]).collect();
            pos.push(pos[0]);
            serde_json::json!({"type": "Feature", "properties": {"levels": 2}, "geometry": {"type": "Polygon", "coordinates": [pos]}})
        }).collect();
        let text = serde_json::json!({"type": "FeatureCollection", "features": features}).to_string();
        let cover = if cells { Cover::Cells } else { Cover::BoundingBox };
        match import::import_geojson(&text, &GeoJsonOptions { cover, cell: 2.0, ..GeoJsonOptions::default() }) {
            Ok(map) => {
                map.validate().unwrap();
                for o in &map.obstacles {
                    prop_assert!(o.x >= 0.0 && o.y >= 0.0 && o.x + o.w <= map.width + 1e-9 && o.y + o.h <= map.height + 1e-9);
                    prop_assert_eq!(o.height, Some(6.0));
                }
            }
            // Footprints may fill the area so that no start fits; that must be said, not panicked.
            Err(e) => prop_assert!(e.to_string().contains("no free position"), "{}", e),
        }
    }

    #[test]
    fn movingai_parsers_never_panic(text in "(type octile\n)?(height [0-9]{1,2}\n)?(width [0-9]{1,2}\n)?(map\n)?[.@T\r\n]{0,300}") {
        let _ = import::import_movingai(&text, None, 1.0);
        let _ = import::parse_scenarios(&text);
    }

    #[test]
    fn random_grids_round_trip_through_movingai_text(w in 1usize..20, h in 1usize..20, seed in any::<u64>()) {
        let mut state = seed | 1;
        let mut text = format!("type octile\nheight {h}\nwidth {w}\nmap\n");
        for _ in 0..h {
            for _ in 0..w {
                state ^= state << 13; state ^= state >> 7; state ^= state << 17;
                text.push(if state % 3 == 0 { '@' } else { '.' });
            }
            text.push_str("\r\n");
        }
        let grid = import::parse_movingai_map(&text).unwrap();
        let rects = grid.merge_rectangles();
        let covered: usize = rects.iter().map(|r| r.w * r.h).sum();
        prop_assert_eq!(covered, grid.blocked_count());
        for r in &rects {
            for row in r.y..r.y + r.h {
                for col in r.x..r.x + r.w {
                    prop_assert!(grid.blocked(col, row));
                }
            }
        }
    }

    #[test]
    fn occupancy_import_never_panics_on_bytes(tail in prop::collection::vec(any::<u8>(), 0..200)) {
        let mut bytes = b"\x89PNG\r\n\x1a\n".to_vec();
        bytes.extend(tail);
        let _ = import::import_occupancy_png(&bytes, &OccupancyOptions::default());
    }
}
