//! A bounded fuzz harness on stable Rust (issue 10): every parser (map JSON, GeoJSON,
//! Moving AI `.map` and `.scen`, occupancy PNG, GeoTIFF) and the planner's requests get
//! random bytes and mutations of valid inputs (flipped bytes, cuts, repeats, and tokens such
//! as `NaN`, `1e400`, a second key, a byte-order mark). Each must answer `Ok` or a one-line
//! error, never panic; what parses must hold its invariants. Issue 30's classes of small
//! inputs that cause large work follow: checkerboard grids against the bounded cover,
//! a label repeated over many polygons, and huge counts in small files.
//!
//! `BPPT_FUZZ_CASES` sets the cases per target (default 200, a few seconds in all; CI runs
//! the default). `cargo test --test fuzz -- --nocapture` prints how many inputs ran.
#![cfg(not(target_arch = "wasm32"))] // native only: the CLI, files and the `tiff` crate

use bppt::io::import::imagery::encode_gray_png;
use bppt::io::import::{self, Cover, GeoJsonOptions};
use bppt::{Map, Mode, PlanRequest, Status, World, plan};
use proptest::prelude::*;
use proptest::test_runner::{Config, TestRunner};

/// Cases per target.
fn cases() -> u32 {
    std::env::var("BPPT_FUZZ_CASES")
        .ok()
        .and_then(|v| v.parse().ok())
        .unwrap_or(200)
}

/// Tokens that broke parsers before, spliced into valid inputs.
const TOKENS: &[&str] = &[
    "NaN",
    "Infinity",
    "-Infinity",
    "1e400",
    "-1e309",
    "1e308",
    "1e-320",
    "-0",
    "0",
    "-5",
    "99999999999999999999",
    "\"12\"",
    "\"1.2e1\"",
    "null",
    "true",
    "[]",
    "{}",
    "[",
    "]",
    "{",
    "}",
    ",",
    ":",
    "\"",
    "\"width\": 1,",
    "\"obstacle\": [],",
    "\"x\": 1,",
    "\u{feff}",
    "\u{0}",
    "\n",
    "\r\n",
    "@",
    ".",
    "height 1000000",
    "width 1000000",
    "\t",
    "version 1",
];

/// One edit of an input.
#[derive(Clone, Debug)]
enum Edit {
    Flip(usize, u8),
    Cut(usize, usize),
    Repeat(usize, usize),
    Token(usize, usize),
    Truncate(usize),
}

fn edits() -> impl Strategy<Value = Vec<Edit>> {
    let edit = prop_oneof![
        (any::<usize>(), any::<u8>()).prop_map(|(p, b)| Edit::Flip(p, b)),
        (any::<usize>(), 0usize..64).prop_map(|(p, n)| Edit::Cut(p, n)),
        (any::<usize>(), 1usize..64).prop_map(|(p, n)| Edit::Repeat(p, n)),
        (any::<usize>(), 0..TOKENS.len()).prop_map(|(p, t)| Edit::Token(p, t)),
        any::<usize>().prop_map(Edit::Truncate),
    ];
    proptest::collection::vec(edit, 1..6)
}

fn apply(seed: &[u8], edits: &[Edit]) -> Vec<u8> {
    let mut v = seed.to_vec();
    for e in edits {
        let at = |p: usize| if v.is_empty() { 0 } else { p % (v.len() + 1) };
        match *e {
            Edit::Flip(p, b) if !v.is_empty() => {
                let i = p % v.len();
                v[i] ^= b;
            }
            Edit::Cut(p, n) => {
                let i = at(p);
                let j = (i + n).min(v.len());
                v.drain(i..j);
            }
            Edit::Repeat(p, n) => {
                let i = at(p);
                let j = (i + n).min(v.len());
                let piece = v[i..j].to_vec();
                v.splice(i..i, piece);
            }
            Edit::Token(p, t) => {
                let i = at(p);
                v.splice(i..i, TOKENS[t].bytes());
            }
            Edit::Truncate(p) => {
                let i = at(p);
                v.truncate(i);
            }
            Edit::Flip(..) => {}
        }
    }
    v
}

/// Inputs: a mutation of one of `seeds`, or plain random bytes.
fn inputs(seeds: Vec<Vec<u8>>) -> impl Strategy<Value = Vec<u8>> {
    let n = seeds.len();
    prop_oneof![
        4 => (0..n, edits()).prop_map(move |(i, e)| apply(&seeds[i], &e)),
        1 => proptest::collection::vec(any::<u8>(), 0..256),
    ]
}

/// A runner of `cases()` inputs from a fixed seed (the same inputs on every run).
fn runner() -> TestRunner {
    let config = Config {
        cases: cases(),
        failure_persistence: None,
        ..Config::default()
    };
    TestRunner::new_with_rng(
        config,
        proptest::test_runner::TestRng::deterministic_rng(
            proptest::test_runner::RngAlgorithm::ChaCha,
        ),
    )
}

/// Runs `check` on `cases()` inputs and prints how many ran.
fn fuzz(name: &str, strategy: impl Strategy<Value = Vec<u8>>, check: impl Fn(&[u8])) {
    let mut runner = runner();
    let count = std::cell::Cell::new(0u64);
    let result = runner.run(&strategy, |bytes| {
        count.set(count.get() + 1);
        check(&bytes);
        Ok(())
    });
    eprintln!("fuzz {name}: {} inputs", count.get());
    if let Err(e) = result {
        panic!("fuzz {name}: {e}");
    }
}

/// An error message is one non-empty line.
fn one_line(e: &impl std::fmt::Display) {
    let m = e.to_string();
    assert!(
        !m.trim().is_empty() && !m.contains('\n'),
        "bad message: {m:?}"
    );
}

fn text(bytes: &[u8]) -> String {
    String::from_utf8_lossy(bytes).into_owned()
}

const MAP: &str = r#"{"version": 1, "name": "x", "width": 100, "height": 60, "start": [5, 30],
  "goal": [95, 30], "altitude": 10, "clearance": 1,
  "obstacles": [{"x": 40, "y": 10, "w": 20, "h": 40, "height": 12, "label": "a"},
                {"x": 70, "y": 0, "w": 5, "h": 5}],
  "background": {"image": "a.png", "x": 0, "y": 0, "width": 100, "height": 60},
  "origin": {"lat": 60.17, "lon": 24.94, "rotation": 1.5}, "attribution": "me"}"#;

#[test]
fn fuzz_map_json() {
    fuzz(
        "map JSON",
        inputs(vec![MAP.into()]),
        |b| match Map::from_json_str(&text(b)) {
            Ok(m) => {
                m.validate().expect("a loaded map is valid");
                let again = Map::from_json_str(&m.to_json_string()).expect("round trip");
                assert_eq!(again, m);
                let _ = World::new(&m);
            }
            Err(e) => one_line(&e),
        },
    );
}

const GEOJSON: &str = r#"{"type": "FeatureCollection", "features": [
  {"type": "Feature", "properties": {"height": "12.5 m", "name": "A", "osm_id": 7},
   "geometry": {"type": "Polygon", "coordinates": [[[24.9400, 60.1700], [24.9405, 60.1700], [24.9405, 60.1703], [24.9400, 60.1700]]]}},
  {"type": "Feature", "properties": {"levels": 3},
   "geometry": {"type": "MultiPolygon", "coordinates": [[[[24.9410, 60.1710], [24.9412, 60.1710], [24.9412, 60.1712], [24.9410, 60.1710]]]]}}]}"#;

const GEOJSON_PROJECTED: &str = r#"{"type": "FeatureCollection", "crs": {"type": "name", "properties": {"name": "EPSG:32616"}},
  "features": [{"type": "Feature", "properties": {}, "geometry": {"type": "Polygon",
  "coordinates": [[[500010, 3999960], [500020, 3999960], [500020, 3999970], [500010, 3999960]]]}}]}"#;

#[test]
fn fuzz_geojson() {
    let seeds = vec![GEOJSON.into(), GEOJSON_PROJECTED.into()];
    fuzz("GeoJSON", inputs(seeds), |b| {
        for cover in [Cover::BoundingBox, Cover::Cells] {
            let o = GeoJsonOptions {
                cover,
                cell: 1.0,
                ..GeoJsonOptions::default()
            };
            match import::import_geojson(&text(b), &o) {
                Ok(m) => m.validate().expect("an imported map is valid"),
                Err(e) => one_line(&e),
            }
        }
    });
}

const GRID: &str = "type octile\nheight 4\nwidth 6\nmap\n......\n.@@...\n.@@.T.\n......\n";
const SCEN: &str = "version 1\n0\tg.map\t6\t4\t0\t0\t5\t3\t6.5\n";

#[test]
fn fuzz_movingai_map() {
    fuzz(
        "Moving AI .map",
        inputs(vec![GRID.into()]),
        |b| match import::import_movingai(&text(b), None, 1.0) {
            Ok(m) => m.validate().expect("an imported map is valid"),
            Err(e) => one_line(&e),
        },
    );
}

#[test]
fn fuzz_movingai_scen() {
    let grid = import::parse_movingai_map(GRID).unwrap();
    let _ = grid;
    fuzz(
        "Moving AI .scen",
        inputs(vec![SCEN.into()]),
        |b| match import::parse_scenarios(&text(b)) {
            Ok(all) => {
                for s in all.iter().take(4) {
                    match import::import_movingai(GRID, Some(s), 1.0) {
                        Ok(m) => m.validate().expect("valid"),
                        Err(e) => one_line(&e),
                    }
                }
            }
            Err(e) => one_line(&e),
        },
    );
}

#[test]
fn fuzz_occupancy_png() {
    let px: Vec<u8> = (0..64).map(|i| if i % 5 == 0 { 0 } else { 255 }).collect();
    let seeds = vec![
        encode_gray_png(8, 8, &px).unwrap(),
        bppt::io::import::imagery::encode_rgba_png(
            2,
            2,
            &[0, 0, 0, 255, 9, 9, 9, 0, 255, 255, 255, 255, 1, 2, 3, 4],
        )
        .unwrap(),
    ];
    fuzz(
        "PNG",
        inputs(seeds),
        |b| match import::import_occupancy_png(b, &import::OccupancyOptions::default()) {
            Ok(m) => m.validate().expect("valid"),
            Err(e) => one_line(&e),
        },
    );
}

#[test]
fn fuzz_geotiff() {
    use tiff::encoder::{Compression, TiffEncoder, colortype::Gray16};
    use tiff::tags::Tag;
    let tile = |c: Compression| {
        let mut out = std::io::Cursor::new(Vec::new());
        let mut enc = TiffEncoder::new(&mut out).unwrap().with_compression(c);
        let mut image = enc.new_image::<Gray16>(6, 4).unwrap();
        let e = image.encoder();
        e.write_tag(Tag::Unknown(33550), &[1.0, 1.0, 0.0][..])
            .unwrap();
        e.write_tag(Tag::Unknown(33922), &[0.0, 0.0, 0.0, 5e5, 4e6, 0.0][..])
            .unwrap();
        image.write_data(&[7u16; 24]).unwrap();
        out.into_inner()
    };
    let seeds = vec![tile(Compression::Uncompressed), tile(Compression::Lzw)];
    fuzz("GeoTIFF", inputs(seeds), |b| {
        match import::read_geotiff(b) {
            Ok(t) => {
                assert_eq!(t.samples.len(), (t.width * t.height) as usize);
                assert!(t.pixel.0 > 0.0 && t.pixel.1 > 0.0);
            }
            Err(e) => one_line(&e),
        }
    });
}

/// Field values for requests: in range, at the edges and far out.
const REQUEST_VALUES: &[&str] = &[
    "0",
    "1",
    "2",
    "3",
    "7",
    "8",
    "64",
    "65",
    "200",
    "-1",
    "0.001",
    "0.5",
    "5",
    "1e9",
    "1e308",
    "-1e308",
    "1e-300",
    "\"x\"",
    "null",
    "true",
    "[]",
    "\"paper\"",
    "\"certified\"",
    "\"nearest\"",
    "\"closer_of_two\"",
    "18446744073709551615",
    "2000001",
    "\"prm\"",
    "\"rrt\"",
    "\"rrt_connect\"",
];

const REQUEST_FIELDS: &[&str] = &[
    "samples",
    "step",
    "seed",
    "degree",
    "criterion",
    "subarea_samples",
    "mode",
    "max_iterations",
    "neighbours",
    "margin",
    "trace",
    "speed",
    "max_turn_rate",
    "other",
];

/// A small random map and a request whose fields come from [`REQUEST_VALUES`].
fn plan_case() -> impl Strategy<Value = (Map, String)> {
    let obstacle = (0.0..90.0f64, 0.0..50.0f64, 0.5..30.0f64, 0.5..30.0f64)
        .prop_map(|(x, y, w, h)| bppt::Obstacle::new(x, y, w, h));
    let map = (proptest::collection::vec(obstacle, 0..8), 0.0..3.0f64).prop_map(|(obs, c)| {
        let mut m = Map::new(
            100.0,
            60.0,
            bppt::Point::new(2.0, 2.0),
            bppt::Point::new(98.0, 58.0),
        );
        m.obstacles = obs;
        m.clearance = c;
        m
    });
    let fields =
        proptest::collection::vec((0..REQUEST_FIELDS.len(), 0..REQUEST_VALUES.len()), 0..6)
            .prop_map(|kv| {
                let body: Vec<String> = kv
                    .iter()
                    .map(|&(k, v)| format!("\"{}\": {}", REQUEST_FIELDS[k], REQUEST_VALUES[v]))
                    .collect();
                format!("{{{}}}", body.join(", "))
            });
    (map, fields)
}

#[test]
fn fuzz_plan_requests() {
    let mut runner = runner();
    let (count, planned) = (std::cell::Cell::new(0u64), std::cell::Cell::new(0u64));
    let result = runner.run(&plan_case(), |(map, json)| {
        count.set(count.get() + 1);
        let Ok(mut request) = serde_json::from_str::<PlanRequest>(&json) else {
            return Ok(());
        };
        // Keep each case quick: the budget, not the values, is what is bounded here.
        request.samples = request.samples.min(300);
        request.subarea_samples = request.subarea_samples.min(20);
        request.max_iterations = request.max_iterations.min(50);
        match plan(&map, &request) {
            Ok(p) => {
                planned.set(planned.get() + 1);
                if p.status == Status::Found && request.mode == Mode::Certified {
                    assert!(p.stats.continuous_clear, "{json}");
                }
            }
            Err(e) => one_line(&e),
        }
        Ok(())
    });
    eprintln!(
        "fuzz plan requests: {} inputs, {} planned",
        count.get(),
        planned.get()
    );
    if let Err(e) = result {
        panic!("fuzz plan requests: {e}");
    }
}

/// A grid of random cells with checkerboard patches (the cover's worst case: one
/// rectangle per cell) and a limit: the bounded merge gives the full merge's rectangles
/// when they fit the limit, else nothing (issue 30).
fn grid_case() -> impl Strategy<Value = (usize, usize, Vec<u8>, usize)> {
    (1usize..40, 1usize..40).prop_flat_map(|(w, h)| {
        (
            Just(w),
            Just(h),
            proptest::collection::vec(0u8..4, w * h),
            0usize..400,
        )
    })
}

#[test]
fn fuzz_grid_covers_within_a_limit() {
    let mut runner = runner();
    let count = std::cell::Cell::new(0u64);
    let result = runner.run(&grid_case(), |(w, h, kinds, limit)| {
        count.set(count.get() + 1);
        let mut g = import::Grid::new(w, h);
        for (i, k) in kinds.iter().enumerate() {
            let (c, r) = (i % w, i / w);
            // 0: free, 1: blocked, 2 and 3: a checkerboard cell.
            g.cells[i] = match k {
                0 => false,
                1 => true,
                _ => (c + r) % 2 == 0,
            };
        }
        let full = g.merge_rectangles();
        let bounded = g.merge_rectangles_within(limit);
        prop_assert_eq!(bounded, (full.len() <= limit).then_some(full));
        Ok(())
    });
    eprintln!("fuzz grid covers: {} inputs", count.get());
    if let Err(e) = result {
        panic!("fuzz grid covers: {e}");
    }
}

/// A feature whose label (of 1 byte to 1 MB) names a MultiPolygon of many squares.
fn labelled_case() -> impl Strategy<Value = (usize, usize, bool)> {
    (
        prop_oneof![Just(1usize), Just(40), Just(4_000), Just(1_000_000)],
        1usize..80,
        any::<bool>(),
    )
}

#[test]
fn fuzz_repeated_labels() {
    let mut runner = runner();
    let count = std::cell::Cell::new(0u64);
    let config = Config {
        cases: cases() / 4,
        ..runner.config().clone()
    };
    runner = TestRunner::new_with_rng(config, runner.new_rng());
    let result = runner.run(&labelled_case(), |(len, parts, cells)| {
        count.set(count.get() + 1);
        let squares: Vec<String> = (0..parts)
            .map(|i| {
                let (x, y) = (24.94 + (i % 9) as f64 * 1e-4, 60.17 + (i / 9) as f64 * 1e-4);
                let (x1, y1) = (x + 6e-5, y + 6e-5);
                format!("[[[{x}, {y}], [{x1}, {y}], [{x1}, {y1}], [{x}, {y1}], [{x}, {y}]]]")
            })
            .collect();
        let text = format!(
            r#"{{"type": "Feature", "properties": {{"name": "{}"}}, "geometry": {{"type": "MultiPolygon", "coordinates": [{}]}}}}"#,
            "n".repeat(len),
            squares.join(", ")
        );
        let o = GeoJsonOptions {
            cover: if cells { Cover::Cells } else { Cover::BoundingBox },
            ..GeoJsonOptions::default()
        };
        match import::import_geojson(&text, &o) {
            Ok(m) => {
                let bytes: usize = m.obstacles.iter().map(|o| o.label.as_ref().map_or(0, |l| l.len())).sum();
                prop_assert!(bytes as u64 <= bppt::limits::MAX_LABEL_BYTES);
                let first = m.obstacles[0].label.clone().unwrap();
                // One label in memory, however many rectangles carry it.
                prop_assert!(m.obstacles.iter().all(|o| o.label.as_ref().is_some_and(|l| std::sync::Arc::ptr_eq(l, &first))));
            }
            Err(e) => {
                one_line(&e);
                // One square fills the area: no room for a start; else only the labels.
                if e.to_string().contains("labels' bytes") {
                    prop_assert!(len * parts > 1_000_000, "{}", e);
                }
            }
        }
        Ok(())
    });
    eprintln!("fuzz repeated labels: {} inputs", count.get());
    if let Err(e) = result {
        panic!("fuzz repeated labels: {e}");
    }
}

/// Small files that claim or cause huge counts: `.map` headers far larger than their rows,
/// checkerboard `.map` grids past the obstacle limit, PNG headers of huge images, map and
/// GeoJSON texts of deeply repeated values. Each is answered with one line, fast.
fn huge_count_case() -> impl Strategy<Value = Vec<u8>> {
    let header = (1u64..2_000_000_000, 1u64..2_000_000_000, 0usize..50).prop_map(|(w, h, rows)| {
        format!(
            "type octile\nheight {h}\nwidth {w}\nmap\n{}",
            "..\n".repeat(rows)
        )
        .into_bytes()
    });
    let checker = (1415usize..1500).prop_map(|side| {
        let rows: String = (0..side)
            .map(|r| {
                (0..side)
                    .map(|c| if (r + c) % 2 == 0 { '.' } else { '@' })
                    .collect::<String>()
                    + "\n"
            })
            .collect();
        format!("type octile\nheight {side}\nwidth {side}\nmap\n{rows}").into_bytes()
    });
    let nested = (1usize..200_000).prop_map(|n| {
        format!(
            r#"{{"type": "FeatureCollection", "features": [{}]}}"#,
            vec!["{}"; n].join(",")
        )
        .into_bytes()
    });
    prop_oneof![4 => header, 1 => checker, 2 => nested]
}

#[test]
fn fuzz_huge_counts_in_small_files() {
    let mut runner = runner();
    let config = Config {
        cases: (cases() / 10).max(4),
        ..runner.config().clone()
    };
    runner = TestRunner::new_with_rng(config, runner.new_rng());
    let count = std::cell::Cell::new(0u64);
    let result = runner.run(&huge_count_case(), |bytes| {
        count.set(count.get() + 1);
        let t = text(&bytes);
        let started = std::time::Instant::now();
        let outcome = if t.starts_with("type octile") {
            import::import_movingai(&t, None, 1.0).map(|_| ())
        } else {
            import::import_geojson(&t, &GeoJsonOptions::default()).map(|_| ())
        };
        match outcome {
            Ok(()) => {}
            Err(e) => one_line(&e),
        }
        prop_assert!(started.elapsed().as_secs() < 20);
        Ok(())
    });
    eprintln!("fuzz huge counts: {} inputs", count.get());
    if let Err(e) = result {
        panic!("fuzz huge counts: {e}");
    }
}

/// A file of one of issue 30's classes, written into a scratch folder at test time, and the
/// `bppt` command that reads it (`FILE` stands for its path).
#[derive(Clone, Debug)]
struct HostileFile {
    name: &'static str,
    bytes: Vec<u8>,
    args: Vec<&'static str>,
}

/// The CRC of PNG chunks (ISO 3309), for a header rewritten to claim another size.
fn png_crc(bytes: &[u8]) -> u32 {
    let mut c = !0u32;
    for &b in bytes {
        c ^= u32::from(b);
        for _ in 0..8 {
            c = if c & 1 == 1 {
                0xEDB8_8320 ^ (c >> 1)
            } else {
                c >> 1
            };
        }
    }
    !c
}

/// A cell of a `side x side` grid is blocked: a checkerboard, isolated dots (every other
/// row and column), or a checkerboard in patches of random blocks.
fn blocked(pattern: u8, seed: u64, side: usize, i: usize) -> bool {
    let (r, c) = (i / side, i % side);
    match pattern {
        0 => (r + c) % 2 == 1,
        1 => r % 2 == 1 && c % 2 == 1,
        _ => {
            let block = ((r / 64) * 97 + (c / 64) * 31) as u64 ^ seed;
            block.is_multiple_of(3) && (r + c) % 2 == 1
        }
    }
}

fn hostile_file() -> impl Strategy<Value = HostileFile> {
    let png = (200usize..1600, 0u8..3, any::<u64>()).prop_map(|(side, pattern, seed)| {
        let px: Vec<u8> = (0..side * side)
            .map(|i| {
                if blocked(pattern, seed, side, i) {
                    0
                } else {
                    255
                }
            })
            .collect();
        HostileFile {
            name: "grid.png",
            bytes: encode_gray_png(side as u32, side as u32, &px).unwrap(),
            args: vec!["import", "FILE", "-o", "OUT"],
        }
    });
    let grid =
        (200usize..1600, 0u8..3, any::<u64>(), -2i64..3).prop_map(|(side, pattern, seed, lie)| {
            let rows: String = (0..side)
                .map(|r| {
                    (0..side)
                        .map(|c| {
                            if blocked(pattern, seed, side, r * side + c) {
                                '@'
                            } else {
                                '.'
                            }
                        })
                        .collect::<String>()
                        + "\n"
                })
                .collect();
            // The header may claim a row or two more or fewer than there are.
            let height = (side as i64 + lie).max(1);
            HostileFile {
                name: "grid.map",
                bytes: format!("type octile\nheight {height}\nwidth {side}\nmap\n{rows}")
                    .into_bytes(),
                args: vec!["import", "FILE", "-o", "OUT"],
            }
        });
    let labels = (
        prop_oneof![Just(1usize), Just(1_000), Just(100_000), Just(1_000_000)],
        1usize..400,
        any::<bool>(),
    )
        .prop_map(|(len, parts, cells)| {
            let squares: Vec<String> = (0..parts)
                .map(|i| {
                    let (x, y) = (
                        24.94 + (i % 20) as f64 * 1e-4,
                        60.17 + (i / 20) as f64 * 1e-4,
                    );
                    let (x1, y1) = (x + 5e-5, y + 5e-5);
                    format!("[[[{x}, {y}], [{x1}, {y}], [{x1}, {y1}], [{x}, {y1}], [{x}, {y}]]]")
                })
                .collect();
            HostileFile {
                name: "labels.geojson",
                bytes: format!(
                    r#"{{"type": "Feature", "properties": {{"name": "{}"}}, "geometry": {{"type": "MultiPolygon", "coordinates": [{}]}}}}"#,
                    "n".repeat(len),
                    squares.join(", ")
                )
                .into_bytes(),
                args: if cells {
                    vec!["import", "FILE", "--cover", "cells", "-o", "OUT"]
                } else {
                    vec!["import", "FILE", "-o", "OUT"]
                },
            }
        });
    let claims = (1u32..2_000_000_000, 1u32..2_000_000_000).prop_map(|(w, h)| {
        // A real 8 x 8 PNG whose header is rewritten to claim w x h pixels.
        let mut bytes = encode_gray_png(8, 8, &[255; 64]).unwrap();
        bytes[16..20].copy_from_slice(&w.to_be_bytes());
        bytes[20..24].copy_from_slice(&h.to_be_bytes());
        let crc = png_crc(&bytes[12..29]);
        bytes[29..33].copy_from_slice(&crc.to_be_bytes());
        HostileFile {
            name: "claims.png",
            bytes,
            args: vec!["import", "FILE", "-o", "OUT"],
        }
    });
    let count = (0usize..3).prop_map(|extra| {
        // Just over (or at) the obstacle limit, in a map file of about 26 MB.
        let n = bppt::limits::MAX_OBSTACLES - 1 + extra;
        let mut text = String::from(
            r#"{"version":1,"width":1000,"height":1000,"start":[1,1],"goal":[999,999],"obstacles":["#,
        );
        text.push_str(&vec![r#"{"x":5,"y":5,"w":1,"h":1}"#; n].join(","));
        text.push_str("]}");
        HostileFile {
            name: "count.json",
            bytes: text.into_bytes(),
            args: vec!["plan", "FILE", "--samples", "10"],
        }
    });
    prop_oneof![3 => png, 3 => grid, 3 => labels, 2 => claims, 1 => count]
}

/// Issue 30's classes as files, through the `bppt` command: each answers (exit 0) or refuses
/// with one line (exit 2) within 20 s, never panics (101) or aborts (134).
#[test]
fn fuzz_hostile_files_through_the_cli() {
    let mut runner = runner();
    let config = Config {
        cases: (cases() / 20).max(6),
        ..runner.config().clone()
    };
    runner = TestRunner::new_with_rng(config, runner.new_rng());
    let dir = std::env::temp_dir().join(format!("bppt-fuzz-hostile-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let count = std::cell::Cell::new(0u64);
    let result = runner.run(&hostile_file(), |f| {
        count.set(count.get() + 1);
        let path = dir.join(f.name);
        let out = dir.join("out.json");
        std::fs::write(&path, &f.bytes).unwrap();
        let args: Vec<&str> = f
            .args
            .iter()
            .map(|&a| match a {
                "FILE" => path.to_str().unwrap(),
                "OUT" => out.to_str().unwrap(),
                a => a,
            })
            .collect();
        let started = std::time::Instant::now();
        let mut child = std::process::Command::new(env!("CARGO_BIN_EXE_bppt"))
            .args(&args)
            .stdin(std::process::Stdio::null())
            .stdout(std::process::Stdio::null())
            .stderr(std::process::Stdio::piped())
            .spawn()
            .unwrap();
        let mut stderr = child.stderr.take().unwrap();
        let reader = std::thread::spawn(move || {
            let mut s = String::new();
            let _ = std::io::Read::read_to_string(&mut stderr, &mut s);
            s
        });
        let status = loop {
            if let Some(st) = child.try_wait().unwrap() {
                break st;
            }
            if started.elapsed().as_secs() >= 20 {
                let _ = child.kill();
                let _ = child.wait();
                panic!("{args:?} ({} bytes) ran past 20 s", f.bytes.len());
            }
            std::thread::sleep(std::time::Duration::from_millis(10));
        };
        let err = reader.join().unwrap();
        let code = status.code().unwrap_or(-1);

        prop_assert!(code == 0 || code == 2, "{:?}: exit {}: {}", args, code, err);
        if code == 2 {
            prop_assert_eq!(err.trim_end().lines().count(), 1, "{:?}: {}", args, err);
        }
        Ok(())
    });
    eprintln!("fuzz hostile files through the CLI: {} files", count.get());
    let _ = std::fs::remove_dir_all(&dir);
    if let Err(e) = result {
        panic!("fuzz hostile files through the CLI: {e}");
    }
}
