//! Issue 10, one test per item: hostile and huge input to the `bppt` command gives one clear
//! line and a non-zero exit, in bounded memory, never a panic (exit 101) or an abort (134).
//! Every input is generated here and small; none is committed.
#![cfg(not(target_arch = "wasm32"))] // native only: the CLI, files and the `tiff` crate

use bppt::io::import::imagery::encode_gray_png;
use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};

mod common;

use common::cli::run_text as bppt;

fn temp_dir(name: &str) -> PathBuf {
    common::cli::temp_dir("hostile", name)
}

/// Exit 2 with one line on stderr that contains `needle`.
fn refused(args: &[&str], needle: &str) -> String {
    let (code, _, err) = bppt(args);
    assert_eq!(code, 2, "{args:?}: {err}");
    assert!(err.contains(needle), "{args:?}: {err}");
    assert_eq!(err.trim_end().lines().count(), 1, "{args:?}: {err}");
    err
}

fn s(p: &Path) -> &str {
    p.to_str().unwrap()
}

fn map_json(width: f64, height: f64, obstacles: &str) -> String {
    format!(
        r#"{{"version": 1, "width": {width}, "height": {height}, "start": [1, 1],
            "goal": [{}, {}], "obstacles": [{obstacles}]}}"#,
        width - 1.0,
        height - 1.0
    )
}

fn write(dir: &Path, name: &str, bytes: impl AsRef<[u8]>) -> PathBuf {
    let p = dir.join(name);
    std::fs::write(&p, bytes).unwrap();
    p
}

/// A PNG whose header declares `width x height` pixels of 1-bit grey, with a tiny body.
fn png_header_only(width: u32, height: u32) -> Vec<u8> {
    fn crc32(bytes: &[u8]) -> u32 {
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
    fn chunk(out: &mut Vec<u8>, kind: &[u8; 4], data: &[u8]) {
        out.extend_from_slice(&(data.len() as u32).to_be_bytes());
        let mut body = kind.to_vec();
        body.extend_from_slice(data);
        out.extend_from_slice(&body);
        out.extend_from_slice(&crc32(&body).to_be_bytes());
    }
    let mut out = b"\x89PNG\r\n\x1a\n".to_vec();
    let mut ihdr = width.to_be_bytes().to_vec();
    ihdr.extend_from_slice(&height.to_be_bytes());
    ihdr.extend_from_slice(&[1, 0, 0, 0, 0]); // 1-bit grey, deflate, no interlace
    chunk(&mut out, b"IHDR", &ihdr);
    chunk(
        &mut out,
        b"IDAT",
        &[0x78, 0x9c, 0x03, 0x00, 0x00, 0x00, 0x00, 0x01],
    );
    chunk(&mut out, b"IEND", &[]);
    out
}

/// Item 1: 30,000 obstacles over the whole area took 2 GB and 12 s to say `invalid_start`.
#[test]
fn item1_many_whole_area_obstacles_plan_quickly() {
    let dir = temp_dir("item1");
    let one = r#"{"x": 0, "y": 0, "w": 1000, "h": 1000}"#;
    let obstacles = vec![one; 30_000].join(",");
    let map = write(&dir, "m.json", map_json(1000.0, 1000.0, &obstacles));
    let (code, out, err) = bppt(&["plan", s(&map), "--json"]);
    assert_eq!(code, 0, "{err}");
    assert!(out.contains("\"invalid_start\""), "{out}");
}

/// Item 2: sizes that asked for gigabytes or terabytes are refused before allocating.
#[test]
fn item2_huge_work_is_refused_naming_the_limit() {
    let dir = temp_dir("item2");
    let wide = write(&dir, "wide.json", map_json(1e7, 1e7, ""));
    refused(
        &["plan", s(&wide)],
        "the map's width is 10000000 m, over the limit",
    );
    let big = write(&dir, "big.json", map_json(1e6, 1e6, ""));
    refused(
        &["plan", s(&big), "--step", "0.01"],
        "step 0.01 m is too fine for a 1000000 m area",
    );
    refused(&["bench", s(&big), "--steps", "0.01"], "too fine");
    let far = r#"{"type": "FeatureCollection", "crs": {"type": "name", "properties": {"name": "EPSG:3395"}},
        "features": [{"type": "Feature", "properties": {}, "geometry": {"type": "Polygon",
        "coordinates": [[[0, 0], [1e20, 0], [1e20, 1e20], [0, 0]]]}}]}"#;
    let far = write(&dir, "far.geojson", far);
    refused(&["import", s(&far)], "over the limit of 1000000 m");
    let ends = r#"{"type": "FeatureCollection", "features": [
        {"type": "Feature", "properties": {}, "geometry": {"type": "Polygon", "coordinates": [[[-170, -70], [-169.9, -70], [-169.9, -69.9], [-170, -70]]]}},
        {"type": "Feature", "properties": {}, "geometry": {"type": "Polygon", "coordinates": [[[170, 80], [170.1, 80], [170.1, 80.1], [170, 80]]]}}]}"#;
    let ends = write(&dir, "ends.geojson", ends);
    refused(&["import", s(&ends)], "over the limit of 1000000 m");
    let tall = write(
        &dir,
        "tall.map",
        format!(
            "type octile\nheight 1000000\nwidth 1000000\nmap\n{}",
            ".\n".repeat(1000)
        ),
    );
    refused(&["import", s(&tall)], "over the limit of 100000000 cells");
    // Rows are checked before the grid is allocated: 1,000,000 one-cell rows under a header
    // that claims 10,000 columns.
    let claim = write(
        &dir,
        "claim.map",
        format!(
            "type octile\nheight 100000\nwidth 1000\nmap\n{}",
            ".\n".repeat(100_000)
        ),
    );
    refused(
        &["import", s(&claim)],
        "row has 1 cells, but the header says width 1000",
    );
    let png = write(&dir, "huge.png", png_header_only(60_000, 60_000));
    refused(
        &["import", s(&png)],
        "the image size 60000 x 60000 is 3600000000 pixels, over the limit of 100000000 pixels",
    );
    let with_bg = write(
        &dir,
        "bg.json",
        r#"{"version": 1, "width": 100, "height": 100, "start": [1, 1], "goal": [99, 99],
            "background": {"image": "huge.png", "width": 100, "height": 100}}"#,
    );
    refused(
        &[
            "export",
            s(&with_bg),
            "--format",
            "png",
            "-o",
            s(&dir.join("o.png")),
        ],
        "the image size 60000 x 60000",
    );
}

/// Item 3: `background.image` is a relative path inside the map's folder, to a regular file.
#[test]
fn item3_background_images_stay_in_the_maps_folder() {
    let dir = temp_dir("item3");
    let out = dir.join("out.png");
    let map_with = |name: &str, image: &str| {
        write(
            &dir,
            name,
            format!(
                r#"{{"version": 1, "width": 40, "height": 40, "start": [1, 1], "goal": [39, 39],
                    "background": {{"image": "{image}", "width": 40, "height": 40}}}}"#
            ),
        )
    };
    fn export<'a>(map: &'a Path, out: &'a Path) -> Vec<&'a str> {
        vec!["export", s(map), "--format", "png", "-o", s(out)]
    }
    let passwd = map_with("passwd.json", "../../../../etc/passwd");
    refused(&export(&passwd, &out), "a relative path without '..'");
    let zero = map_with("zero.json", "/dev/zero");
    refused(&export(&zero, &out), "a relative path without '..'");
    let status = Command::new("mkfifo").arg(dir.join("fifo.png")).status();
    if status.is_ok_and(|s| s.success()) {
        let fifo = map_with("fifo.json", "fifo.png");
        refused(&export(&fifo, &out), "is not a regular file");
    }
    #[cfg(unix)]
    {
        let _ = std::os::unix::fs::symlink("/etc/hostname", dir.join("link.png"));
        let link = map_with("link.json", "link.png");
        refused(&export(&link, &out), "leads out of the map's folder");
    }
    // An image in the folder is drawn; one elsewhere is drawn when passed on the command line.
    let png = encode_gray_png(4, 4, &[200; 16]).unwrap();
    write(&dir, "ok.png", &png);
    let ok = map_with("ok.json", "ok.png");
    let (code, _, err) = bppt(&export(&ok, &out));
    assert_eq!(code, 0, "{err}");
    let elsewhere = temp_dir("item3-elsewhere").join("bg.png");
    std::fs::write(&elsewhere, &png).unwrap();
    let mut args = export(&passwd, &out);
    args.extend(["--background", s(&elsewhere)]);
    let (code, _, err) = bppt(&args);
    assert_eq!(code, 0, "{err}");
}

/// Item 4: `import` to stdout panicked on a closed pipe and on a full disk.
#[test]
fn item4_import_to_a_closed_pipe_or_a_full_disk_exits_cleanly() {
    let dir = temp_dir("item4");
    let rows = format!("{}\n", ".".repeat(300)).repeat(300);
    let grid = write(
        &dir,
        "g.map",
        format!("type octile\nheight 300\nwidth 300\nmap\n{rows}"),
    );
    let mut child = Command::new(env!("CARGO_BIN_EXE_bppt"))
        .args(["import", s(&grid)])
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    drop(child.stdout.take()); // the reader goes away, as `| head -c1` does
    let out = child.wait_with_output().unwrap();
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(0), "{err}");
    assert!(!err.contains("panicked"), "{err}");
    if let Ok(full) = std::fs::File::create("/dev/full") {
        let out = Command::new(env!("CARGO_BIN_EXE_bppt"))
            .args(["import", s(&grid)])
            .stdout(full)
            .output()
            .unwrap();
        let err = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(2), "{err}");
        assert!(err.contains("cannot write the output"), "{err}");
    }
}

/// Item 5: a typo'd key, a key twice, a height as text with an exponent, an overflowing one.
#[test]
fn item5_silent_misreads_are_errors_or_read_right() {
    let dir = temp_dir("item5");
    let typo = write(
        &dir,
        "typo.json",
        map_json(100.0, 100.0, r#"{"x": 40, "y": 0, "w": 20, "h": 100}"#)
            .replace("\"obstacles\"", "\"obstacle\""),
    );
    refused(&["plan", s(&typo)], "obstacle is not a map field");
    let twice = write(
        &dir,
        "twice.json",
        map_json(100.0, 100.0, "").replace("\"width\": 100,", "\"width\": 100, \"width\": 50,"),
    );
    refused(&["plan", s(&twice)], "width is given twice");
    let feature = |height: &str| {
        format!(
            r#"{{"type": "Feature", "properties": {{"height": {height}}}, "geometry": {{"type": "Polygon",
            "coordinates": [[[24.9400, 60.1700], [24.9405, 60.1700], [24.9405, 60.1703], [24.9400, 60.1700]]]}}}}"#
        )
    };
    let two = format!(
        r#"{{"type": "FeatureCollection", "features": [{}, {}]}}"#,
        feature("\"1.2e1\""),
        feature("3")
    );
    let gj = write(&dir, "h.geojson", two);
    let (code, out, err) = bppt(&["import", s(&gj), "--origin", "60.1699,24.9399"]);
    assert_eq!(code, 0, "{err}");
    let m = bppt::Map::from_json_str(&out).unwrap();
    assert!(m.obstacles.iter().any(|o| o.height == Some(12.0)), "{out}");
    let inf = format!(
        r#"{{"type": "FeatureCollection", "features": [{}]}}"#,
        feature("\"1e400\"")
    );
    let gj = write(&dir, "inf.geojson", inf);
    refused(
        &["import", s(&gj)],
        "features[0]: properties.height is not a finite number",
    );
}

/// Item 6: bad speeds and spacings reached the mission files.
#[test]
fn item6_export_refuses_bad_speeds_and_spacings() {
    let dir = temp_dir("item6");
    let map = write(
        &dir,
        "m.json",
        map_json(100.0, 100.0, "").replace(
            "\"version\": 1,",
            r#""version": 1, "origin": {"lat": 60.17, "lon": 24.94},"#,
        ),
    );
    for speed in ["0", "NaN", "1e308", "-3", "inf"] {
        refused(
            &["export", s(&map), "--format", "plan", "--speed", speed],
            "speed must be a speed in [0.01, 1000] m/s",
        );
    }
    for spacing in ["0", "-5", "NaN", "1e-300"] {
        refused(
            &["export", s(&map), "--format", "plan", "--spacing", spacing],
            "spacing must be a number of metres >= 0.001",
        );
    }
    refused(
        &[
            "export",
            s(&map),
            "--format",
            "geojson",
            "--spacing",
            "0.001",
        ],
        "over the limit of 100000 waypoints",
    );
    let (code, out, err) = bppt(&["export", s(&map), "--format", "plan", "--speed", "12"]);
    assert_eq!(code, 0, "{err}");
    assert!(out.contains("\"cruiseSpeed\": 12"), "{out}");
}

/// Item 7: importers that found "no free position" in maps with free cells.
#[test]
fn item7_thin_free_space_still_gets_a_start_and_a_goal() {
    let dir = temp_dir("item7");
    let strip = write(
        &dir,
        "strip.map",
        format!(
            "type octile\nheight 1\nwidth 150\nmap\n{}\n",
            ".".repeat(150)
        ),
    );
    let checker: String = (0..200)
        .map(|r| {
            (0..200)
                .map(|c| if (r + c) % 2 == 0 { '.' } else { '@' })
                .collect::<String>()
                + "\n"
        })
        .collect();
    let checker = write(
        &dir,
        "checker.map",
        format!("type octile\nheight 200\nwidth 200\nmap\n{checker}"),
    );
    let wide = write(
        &dir,
        "wide.png",
        encode_gray_png(200, 1, &[255; 200]).unwrap(),
    );
    let tall = write(
        &dir,
        "tall.png",
        encode_gray_png(1, 200, &[255; 200]).unwrap(),
    );
    let stripes: Vec<u8> = (0..800 * 800)
        .map(|i| if (i % 800) / 4 % 2 == 0 { 0 } else { 255 })
        .collect();
    let stripes = write(
        &dir,
        "stripes.png",
        encode_gray_png(800, 800, &stripes).unwrap(),
    );
    for file in [&strip, &checker, &wide, &tall, &stripes] {
        let (code, out, err) = bppt(&["import", s(file)]);
        assert_eq!(code, 0, "{}: {err}", file.display());
        let m = bppt::Map::from_json_str(&out).unwrap();
        let world = bppt::World::new(&m);
        assert!(
            world.point_free(m.start) && world.point_free(m.goal),
            "{}",
            file.display()
        );
    }
}

/// Item 8: errors that printed 300 digits, blamed the wrong thing or wrote broken XML.
#[test]
fn item8_errors_name_the_problem_shortly() {
    let dir = temp_dir("item8");
    let grid = write(
        &dir,
        "g.map",
        "type octile\nheight 2\nwidth 2\nmap\n..\n..\n",
    );
    let err = refused(&["import", s(&grid), "--cell", "1e300"], "got 1e300");
    assert!(err.len() < 200, "{err}");
    let nan = write(
        &dir,
        "nan.json",
        map_json(100.0, 100.0, r#"{"x": NaN, "y": 0, "w": 1, "h": 1}"#),
    );
    refused(&["plan", s(&nan)], "obstacles[0].x must be a finite number");
    let gj = write(
        &dir,
        "o.geojson",
        r#"{"type": "Polygon", "coordinates": [[[24.94, 60.17], [24.95, 60.17], [24.95, 60.18], [24.94, 60.17]]]}"#,
    );
    refused(
        &["import", s(&gj), "--origin", "100,500"],
        "origin.lat must be a latitude in [-90, 90]",
    );
    let labelled = write(
        &dir,
        "l.json",
        map_json(
            100.0,
            100.0,
            r#"{"x": 40, "y": 40, "w": 10, "h": 10, "label": "a\u0000b"}"#,
        ),
    );
    let (code, svg, err) = bppt(&["export", s(&labelled), "--format", "svg"]);
    assert_eq!(code, 0, "{err}");
    roxmltree::Document::parse(&svg).expect("well-formed SVG");
}

/// Item 9: `--help` and `--version` on every command.
#[test]
fn item9_help_and_version_work_everywhere() {
    let commands: [&[&str]; 7] = [
        &[],
        &["plan"],
        &["bench"],
        &["import"],
        &["export"],
        &["experiment", "paper"],
        &["experiment", "compare"],
    ];
    for cmd in commands {
        for flag in ["--help", "-h", "--version"] {
            let mut args = cmd.to_vec();
            args.push(flag);
            let (code, out, err) = bppt(&args);
            assert_eq!(code, 0, "{args:?}: {err}");
            if flag == "--version" {
                assert_eq!(
                    out,
                    format!("bppt {}\n", env!("CARGO_PKG_VERSION")),
                    "{args:?}"
                );
            } else {
                let usage = format!("Usage: bppt {}", cmd.join(" "));
                assert!(out.contains(usage.trim_end()), "{args:?}: {out}");
            }
        }
    }
}

/// A 16-bit GeoTIFF of `w x h` pixels at `scale` units per pixel, north-west corner at
/// (500000, 4000000), written with `compression`.
fn geotiff(path: &Path, w: u32, h: u32, scale: f64, compression: tiff::encoder::Compression) {
    use tiff::encoder::{TiffEncoder, colortype::Gray16};
    use tiff::tags::Tag;
    let file = std::fs::File::create(path).unwrap();
    let mut enc = TiffEncoder::new(file)
        .unwrap()
        .with_compression(compression);
    let mut image = enc.new_image::<Gray16>(w, h).unwrap();
    let e = image.encoder();
    e.write_tag(Tag::Unknown(33550), &[scale, scale, 0.0][..])
        .unwrap();
    e.write_tag(
        Tag::Unknown(33922),
        &[0.0, 0.0, 0.0, 500_000.0, 4_000_000.0, 0.0][..],
    )
    .unwrap();
    let samples: Vec<u16> = (0..w * h).map(|i| (i * 37 % 65536) as u16).collect();
    image.write_data(&samples).unwrap();
}

/// Item 8: LZW and Deflate GeoTIFFs (the common encodings) were refused; a pixel scale of
/// NaN or 0 was blamed on the labels file after the PNG had been written.
#[test]
fn item8_geotiffs_lzw_deflate_and_bad_scales() {
    use tiff::encoder::{Compression, DeflateLevel};
    let dir = temp_dir("item8-tiff");
    let labels = write(
        &dir,
        "labels.geojson",
        r#"{"type": "FeatureCollection", "crs": {"type": "name", "properties": {"name": "EPSG:32616"}},
            "features": [{"type": "Feature", "properties": {}, "geometry": {"type": "Polygon",
            "coordinates": [[[500010, 3999960], [500020, 3999960], [500020, 3999970], [500010, 3999960]]]}}]}"#,
    );
    for (name, c) in [
        ("lzw.tif", Compression::Lzw),
        ("deflate.tif", Compression::Deflate(DeflateLevel::Balanced)),
    ] {
        let tif = dir.join(name);
        geotiff(&tif, 40, 40, 1.0, c);
        let out = dir.join(format!("{name}.json"));
        let (code, _, err) = bppt(&["import", s(&tif), "--labels", s(&labels), "-o", s(&out)]);
        assert_eq!(code, 0, "{name}: {err}");
        let m = bppt::Map::from_json_str(&std::fs::read_to_string(&out).unwrap()).unwrap();
        assert_eq!((m.width, m.height), (40.0, 40.0));
        assert!(out.with_extension("png").exists());
    }
    for scale in [0.0, f64::NAN] {
        let tif = dir.join("bad.tif");
        geotiff(&tif, 8, 8, scale, Compression::Uncompressed);
        let out = dir.join("bad.json");
        let err = refused(
            &["import", s(&tif), "--labels", s(&labels), "-o", s(&out)],
            "the GeoTIFF pixel scale must be finite and > 0",
        );
        assert!(err.contains("bad.tif"), "{err}");
        assert!(
            !out.with_extension("png").exists(),
            "no PNG is written for a bad tile"
        );
    }
}

/// `bppt ARGS`, killed (and the test failed) if it runs longer than `secs`: a command that
/// blocks must fail the test, not hang it.
fn bppt_within(args: &[&str], secs: u64) -> (i32, String, String) {
    let mut child = Command::new(env!("CARGO_BIN_EXE_bppt"))
        .args(args)
        .current_dir(env!("CARGO_MANIFEST_DIR"))
        .stdin(Stdio::null())
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    // Drained while it runs: a child whose output outgrows the pipe's buffer would block on
    // it and never exit.
    let drain = |r: Option<Box<dyn std::io::Read + Send>>| {
        std::thread::spawn(move || {
            let mut buf = Vec::new();
            if let Some(mut r) = r {
                let _ = r.read_to_end(&mut buf);
            }
            buf
        })
    };
    let stdout = drain(
        child
            .stdout
            .take()
            .map(|s| Box::new(s) as Box<dyn std::io::Read + Send>),
    );
    let stderr = drain(
        child
            .stderr
            .take()
            .map(|s| Box::new(s) as Box<dyn std::io::Read + Send>),
    );
    let started = std::time::Instant::now();
    let status = loop {
        if let Some(status) = child.try_wait().unwrap() {
            break status;
        }
        if started.elapsed().as_secs() >= secs {
            child.kill().unwrap();
            let _ = child.wait();
            panic!("{args:?} still ran after {secs} s");
        }
        std::thread::sleep(std::time::Duration::from_millis(20));
    };
    (
        status.code().unwrap_or(-1),
        String::from_utf8_lossy(&stdout.join().unwrap()).into_owned(),
        String::from_utf8_lossy(&stderr.join().unwrap()).into_owned(),
    )
}

fn refused_within(args: &[&str], secs: u64, needle: &str) -> String {
    let (code, _, err) = bppt_within(args, secs);
    assert_eq!(code, 2, "{args:?}: {err}");
    assert!(err.contains(needle), "{args:?}: {err}");
    assert_eq!(err.trim_end().lines().count(), 1, "{args:?}: {err}");
    err
}

/// A `side x side` checkerboard as `.map` rows, north first.
fn checker_rows(side: usize) -> String {
    (0..side)
        .map(|r| {
            (0..side)
                .map(|c| if (r + c) % 2 == 0 { '.' } else { '@' })
                .collect::<String>()
                + "\n"
        })
        .collect()
}

/// Issue 30, amplification: a checkerboard of a few kilobytes of PNG (and one as `.map`,
/// through `import` and `bench --scenarios`) built tens of millions of rectangles before
/// the obstacle limit was checked. 1500 x 1500 cells need 1,125,000.
#[test]
fn issue30_checkerboards_are_refused_while_merging() {
    let dir = temp_dir("i30-checker");
    let side = 1500;
    let px: Vec<u8> = (0..side * side)
        .map(|i| {
            if (i % side + i / side) % 2 == 0 {
                0
            } else {
                255
            }
        })
        .collect();
    let png = write(
        &dir,
        "checker.png",
        encode_gray_png(side as u32, side as u32, &px).unwrap(),
    );
    assert!(std::fs::metadata(&png).unwrap().len() < 100_000);
    let needle = "need more than 1000000 rectangles, the limit of obstacles in a map";
    refused_within(&["import", s(&png)], 20, needle);
    let map = write(
        &dir,
        "checker.map",
        format!(
            "type octile\nheight {side}\nwidth {side}\nmap\n{}",
            checker_rows(side)
        ),
    );
    refused_within(&["import", s(&map)], 20, needle);
    let scen = write(
        &dir,
        "checker.map.scen",
        format!("version 1\n0\tchecker.map\t{side}\t{side}\t0\t0\t2\t0\t2\n"),
    );
    refused_within(
        &["bench", "--scenarios", s(&map), "--scen", s(&scen)],
        20,
        needle,
    );
}

/// Issue 30, amplification: a long name over a MultiPolygon of many squares was copied onto
/// every polygon and every rectangle of the cover (aborting in 2 s); labels are shared now,
/// and the bytes the written map would repeat are counted.
#[test]
fn issue30_a_long_label_over_many_polygons_is_refused() {
    let dir = temp_dir("i30-label");
    let squares: Vec<String> = (0..400)
        .map(|i| {
            let (x, y) = (
                24.94 + f64::from(i % 20) * 1e-4,
                60.17 + f64::from(i / 20) * 1e-4,
            );
            format!(
                "[[[{x}, {y}], [{}, {y}], [{}, {}], [{x}, {}], [{x}, {y}]]]",
                x + 5e-5,
                x + 5e-5,
                y + 5e-5,
                y + 5e-5
            )
        })
        .collect();
    let text = format!(
        r#"{{"type": "Feature", "properties": {{"name": "{}"}}, "geometry": {{"type": "MultiPolygon", "coordinates": [{}]}}}}"#,
        "x".repeat(200_000),
        squares.join(", ")
    );
    let gj = write(&dir, "label.geojson", text);
    for cover in ["bbox", "cells"] {
        refused_within(
            &["import", s(&gj), "--cover", cover],
            20,
            "features[0]: the labels' bytes, each repeated on every rectangle of its building,",
        );
    }
    // A short name over the same squares is kept, once in memory for all of them.
    let short = write(
        &dir,
        "short.geojson",
        std::fs::read_to_string(&gj)
            .unwrap()
            .replace(&"x".repeat(200_000), "Hall"),
    );
    let m = bppt::io::import::import_geojson(
        &std::fs::read_to_string(&short).unwrap(),
        &bppt::io::import::GeoJsonOptions::default(),
    )
    .unwrap();
    assert_eq!(m.obstacles.len(), 400);
    let first = m.obstacles[0].label.clone().unwrap();
    assert!(m.obstacles.iter().all(|o| {
        o.label
            .as_ref()
            .is_some_and(|l| std::sync::Arc::ptr_eq(l, &first))
    }));
}

/// Issue 30, counts checked late: a map of more obstacles than the limit was parsed whole,
/// twice (4.4 GB for 5 M obstacles), before its count was checked.
#[test]
fn issue30_obstacle_counts_are_checked_while_reading() {
    let dir = temp_dir("i30-count");
    let one = r#"{"x":5,"y":5,"w":1,"h":1}"#;
    let n = bppt::limits::MAX_OBSTACLES + 1;
    let mut text = String::with_capacity(n * (one.len() + 1) + 200);
    text.push_str(
        r#"{"version":1,"width":1000,"height":1000,"start":[1,1],"goal":[999,999],"obstacles":["#,
    );
    for i in 0..n {
        if i > 0 {
            text.push(',');
        }
        text.push_str(one);
    }
    text.push_str("]}");
    let map = write(&dir, "many.json", &text);
    refused_within(
        &["plan", s(&map)],
        20,
        "obstacles holds more than 1000000 obstacles, over the limit of 1000000",
    );
    // The same with a key the format does not have after them: the count is still found
    // first, before any tree of them is built.
    let typo = write(&dir, "typo.json", text.replace("]}", "], \"z\": 1}"));
    refused_within(&["plan", s(&typo)], 20, "over the limit of 1000000");
}

/// Issue 30, work without a bound: `--cover cells` had a budget per footprint and none in
/// total (2000 large footprints took 200 s); the whole cover is counted before any is made.
#[test]
fn issue30_cover_cells_is_budgeted_in_total() {
    let dir = temp_dir("i30-cover");
    let features: Vec<String> = (0..100)
        .map(|i| {
            let (x, y) = (
                24.0 + f64::from(i % 10) * 0.03,
                60.0 + f64::from(i / 10) * 0.015,
            );
            format!(
                r#"{{"type": "Feature", "properties": {{}}, "geometry": {{"type": "Polygon", "coordinates": [[[{x}, {y}], [{}, {y}], [{}, {}], [{x}, {}], [{x}, {y}]]]}}}}"#,
                x + 0.026,
                x + 0.026,
                y + 0.013,
                y + 0.013
            )
        })
        .collect();
    let gj = write(
        &dir,
        "big.geojson",
        format!(
            r#"{{"type": "FeatureCollection", "features": [{}]}}"#,
            features.join(", ")
        ),
    );
    refused_within(
        &["import", s(&gj), "--cover", "cells"],
        10,
        "over the limit of 200000000: use a larger cell or the bbox cover",
    );
    let (code, _, err) = bppt_within(&["import", s(&gj), "--cover", "cells", "--cell", "20"], 20);
    assert_eq!(code, 0, "{err}");
}

/// Issue 30, files that block: a FIFO named on the command line blocked forever in
/// `open()`, and `/dev/zero` was read to the input limit. Only regular files are opened.
#[test]
fn issue30_special_files_are_refused_on_every_path() {
    let dir = temp_dir("i30-fifo");
    let fifo = dir.join("fifo.json");
    let made = Command::new("mkfifo").arg(&fifo).status();
    if !made.is_ok_and(|st| st.success()) {
        eprintln!("skipped: mkfifo is not available");
        return;
    }
    let f = s(&fifo);
    let map = write(&dir, "m.json", map_json(100.0, 100.0, ""));
    let grid = write(
        &dir,
        "g.map",
        "type octile\nheight 2\nwidth 2\nmap\n..\n..\n",
    );
    let tif = dir.join("t.tif");
    geotiff(&tif, 8, 8, 1.0, tiff::encoder::Compression::Uncompressed);
    let png = dir.join("o.png");
    let cases: Vec<Vec<&str>> = vec![
        vec!["plan", f],
        vec!["plan", "/dev/zero"],
        vec!["bench", f],
        vec!["import", f],
        vec!["export", f, "--format", "svg"],
        vec![
            "export",
            s(&map),
            "--format",
            "png",
            "--background",
            f,
            "-o",
            s(&png),
        ],
        vec!["import", s(&grid), "--scen", f, "--line", "2"],
        vec!["bench", "--scenarios", s(&grid), "--scen", f],
        vec!["import", s(&tif), "--labels", f],
    ];
    for args in &cases {
        refused_within(args, 10, "not a regular file");
    }
    refused_within(&["plan", s(&dir)], 10, "it is a directory");
}

/// Issue 30, files that block: `-o FILE` naming a FIFO blocked in `open()` until someone
/// read it, and one naming a device wrote into it. Every output path must be new or a
/// regular file, checked before any work.
#[test]
fn issue30_outputs_that_are_special_files_are_refused() {
    let dir = temp_dir("i30-out");
    let fifo = dir.join("out.fifo");
    let made = Command::new("mkfifo").arg(&fifo).status();
    if !made.is_ok_and(|st| st.success()) {
        eprintln!("skipped: mkfifo is not available");
        return;
    }
    let f = s(&fifo);
    let map = write(&dir, "m.json", map_json(100.0, 100.0, ""));
    let m = s(&map);
    let grid = write(
        &dir,
        "g.map",
        "type octile\nheight 2\nwidth 2\nmap\n..\n..\n",
    );
    let tif = dir.join("t.tif");
    geotiff(&tif, 8, 8, 1.0, tiff::encoder::Compression::Uncompressed);
    let labels = write(
        &dir,
        "l.geojson",
        r#"{"type": "FeatureCollection", "features": []}"#,
    );
    // A .tif import writes its PNG beside the map: a FIFO there is refused too, and the map
    // is not written without it.
    let beside = dir.join("tile.png");
    assert!(
        Command::new("mkfifo")
            .arg(&beside)
            .status()
            .unwrap()
            .success()
    );
    let tile = dir.join("tile.json");
    let cases: Vec<(Vec<&str>, &str)> = vec![
        (vec!["import", s(&grid), "-o", f], f),
        (vec!["import", s(&grid), "-o", "/dev/null"], "/dev/null"),
        (vec!["export", m, "--format", "svg", "-o", f], f),
        (
            vec!["export", m, "--format", "png", "-o", "/dev/null"],
            "/dev/null",
        ),
        (
            vec!["export", m, "--format", "geojson", "-o", s(&dir)],
            s(&dir),
        ),
        (
            vec!["import", s(&tif), "--labels", s(&labels), "-o", s(&tile)],
            s(&beside),
        ),
        (vec!["experiment", "compare", "-o", f], f),
        (vec!["experiment", "compare", "--export-cases", f], f),
        (vec!["experiment", "paper", "-o", f], f),
        (vec!["experiment", "paper", "--json", f], f),
    ];
    for (args, path) in &cases {
        let (code, _, err) = bppt_within(args, 10);
        assert_eq!(code, 2, "{args:?}: {err}");
        // Where the shared data is absent, its "skipped" notes may come first.
        let last = err.trim_end().lines().last().unwrap_or_default();
        assert!(
            last.starts_with(&format!("bppt: cannot write {path}: it is ")),
            "{args:?}: {err}"
        );
        assert!(
            last.contains("(name a new or a regular file)"),
            "{args:?}: {err}"
        );
    }
    assert!(!tile.exists());
    // A regular file is overwritten, and a new one created.
    let old = write(&dir, "old.svg", "old");
    let (code, _, err) = bppt_within(&["export", m, "--format", "svg", "-o", s(&old)], 30);
    assert_eq!(code, 0, "{err}");
    assert!(std::fs::read_to_string(&old).unwrap().contains("<svg"));
}

/// Issue 30, found by `tests/fuzz.rs`: obstacles stacked on one spot (30,000 copies of one
/// building, a 780 kB map) took the certified mode 22 s in the release build, each of their
/// 120,000 corners checked against all of the others; stacked corners are one position now.
#[test]
fn issue30_stacked_obstacles_plan_quickly() {
    let dir = temp_dir("i30-stacked");
    let one = r#"{"x": 5, "y": 5, "w": 1, "h": 1}"#;
    let map = write(
        &dir,
        "m.json",
        map_json(1000.0, 1000.0, &vec![one; 30_000].join(",")),
    );
    let (code, out, err) = bppt_within(&["plan", s(&map), "--samples", "10", "--json"], 20);
    assert_eq!(code, 0, "{err}");
    let v: serde_json::Value = serde_json::from_str(&out).unwrap();
    assert_eq!(v["status"], "found", "{out}");
    // The curve keeps its distance from the stack, proven and measured the same.
    let kept = v["stats"]["clearance_kept"].as_f64().unwrap();
    assert!(kept > 0.0 && kept < 1000.0, "{kept}");
}

/// Issue 30, work without a bound: options that asked for a billion images, a million
/// threads or an OMPL run of 10^9 seconds were taken.
#[test]
fn issue30_experiment_options_are_bounded() {
    fn compare<'a>(extra: &[&'a str]) -> Vec<&'a str> {
        let mut args = vec!["experiment", "compare"];
        args.extend_from_slice(extra);
        args
    }
    refused(&compare(&["--images", "1000000000"]), "--images");
    refused(&compare(&["--threads", "1000000"]), "--threads");
    refused(
        &["experiment", "paper", "--threads", "1000000"],
        "--threads",
    );
    refused(
        &compare(&["--time", "1e9"]),
        "expected a number of seconds in (0, 60]",
    );
    // Where the shared data is absent, the data's "skipped" notes come first: the refusal is
    // the last line, and one line.
    let (code, _, err) = bppt(&compare(&["--ompl", "/dev/zero"]));
    assert_eq!(code, 2, "{err}");
    let last = err.trim_end().lines().last().unwrap_or_default();
    assert!(last.contains("not a regular file"), "{err}");
}

/// Issue 30, work without a bound: a harness whose output never ends is stopped once it
/// passes the input limit, with one line.
#[test]
fn issue30_a_harness_that_never_stops_writing_is_stopped() {
    let dir = temp_dir("i30-harness");
    let harness = dir.join("harness.sh");
    std::fs::write(&harness, "#!/bin/sh\nexec yes '{\"case\": 1}'\n").unwrap();
    #[cfg(unix)]
    {
        use std::os::unix::fs::PermissionsExt;
        std::fs::set_permissions(&harness, std::fs::Permissions::from_mode(0o755)).unwrap();
    }
    let out = dir.join("c.md");
    let args = [
        "experiment",
        "compare",
        "--harness",
        s(&harness),
        "--data",
        s(&dir),
        "--seeds",
        "1",
        "--scenarios",
        "0",
        "--images",
        "0",
        "-o",
        s(&out),
    ];
    // Above the last line, the data folder's maps are reported absent.
    let (code, _, err) = bppt_within(&args, 30);
    assert_eq!(code, 2, "{err}");
    let last = err.trim_end().lines().last().unwrap_or_default();
    assert!(
        last.ends_with("wrote more than 134217728 bytes of results: stopped"),
        "{err}"
    );
}

/// Issue 30, messages: an unknown key was echoed raw (escape sequences and newlines reached
/// the terminal); `--help > /dev/full` exited 0.
#[test]
fn issue30_messages_are_one_escaped_line_and_output_errors_fail() {
    let dir = temp_dir("i30-messages");
    let map = write(
        &dir,
        "m.json",
        map_json(100.0, 100.0, "")
            .replace("\"version\"", "\"\\u001b[31mred\\nline\": 1, \"version\""),
    );
    let err = refused(&["plan", s(&map)], "is not a map field");
    assert!(!err.contains('\u{1b}'), "{err:?}");
    assert!(err.contains("\\u{1b}[31mred\\nline"), "{err:?}");
    if let Ok(full) = std::fs::File::create("/dev/full") {
        for args in [&["--help"][..], &["plan", "--help"], &["--version"]] {
            let out = Command::new(env!("CARGO_BIN_EXE_bppt"))
                .args(args)
                .stdout(full.try_clone().unwrap())
                .output()
                .unwrap();
            let err = String::from_utf8_lossy(&out.stderr);
            assert_eq!(out.status.code(), Some(2), "{args:?}: {err}");
            assert!(err.contains("cannot write the output"), "{args:?}: {err}");
        }
    }
}

/// Issue 30, silent nonsense: a `.tif` import whose footprints fail left its PNG behind.
#[test]
fn issue30_a_failed_tif_import_writes_no_png() {
    let dir = temp_dir("i30-tif");
    let tif = dir.join("tile.tif");
    geotiff(&tif, 16, 16, 1.0, tiff::encoder::Compression::Uncompressed);
    let labels = write(&dir, "labels.geojson", r#"{"type": "FeatureCollection"}"#);
    let out = dir.join("tile.json");
    refused(
        &["import", s(&tif), "--labels", s(&labels), "-o", s(&out)],
        "needs a \"features\" array",
    );
    assert!(!out.with_extension("png").exists());
    assert!(!out.exists());
}

/// Issue 30, silent nonsense: `--scale 1e9` was clamped and `--background FILE` ignored
/// without a word.
#[test]
fn issue30_scale_and_background_say_what_they_do() {
    let dir = temp_dir("i30-scale");
    let map = write(&dir, "m.json", map_json(100.0, 100.0, ""));
    let out = dir.join("o.png");
    let (code, _, err) = bppt(&[
        "export",
        s(&map),
        "--format",
        "png",
        "--scale",
        "1e9",
        "-o",
        s(&out),
    ]);
    assert_eq!(code, 0, "{err}");
    assert!(
        err.contains(
            "--scale 1000000000 px/m reduced to 40.96 px/m: the image's longer side is at most 4096 px"
        ),
        "{err}"
    );
    let png = write(&dir, "bg.png", encode_gray_png(4, 4, &[200; 16]).unwrap());
    refused(
        &[
            "export",
            s(&map),
            "--format",
            "svg",
            "--background",
            s(&png),
        ],
        "--background applies to --format png only, not to svg",
    );
    refused(
        &["export", s(&map), "--format", "geojson", "--scale", "2"],
        "--scale applies to --format png only",
    );
}

/// Issue 30, silent nonsense: `.scen` optimal lengths of NaN, inf, 0 or negative were used
/// (NaN and negative length ratios); `import --cell 1e-300` wrote a 4e-300 m map.
#[test]
fn issue30_scenario_optima_and_cells_are_physical() {
    let dir = temp_dir("i30-scen");
    let grid = write(
        &dir,
        "g.map",
        "type octile\nheight 4\nwidth 4\nmap\n....\n....\n....\n....\n",
    );
    for bad in ["NaN", "inf", "0", "-1", "1e-300"] {
        let scen = write(
            &dir,
            "g.map.scen",
            format!("version 1\n0\tg.map\t4\t4\t0\t0\t3\t3\t{bad}\n"),
        );
        let needle = "scenario line 2: optimal length must be a number of cells >= the straight line 4.24264069";
        refused(
            &["import", s(&grid), "--scen", s(&scen), "--line", "2"],
            needle,
        );
        refused(
            &["bench", "--scenarios", s(&grid), "--scen", s(&scen)],
            needle,
        );
    }
    for cell in ["1e-300", "0", "1e300", "NaN"] {
        refused(
            &["import", s(&grid), "--cell", cell],
            "cell must be a size > 0 in metres, from 0.001 to 1000000",
        );
    }
}

/// Issue 30, work without a bound: `--mode prm --samples 300000` passed 8 GB,
/// `--max-iterations` took 10^12 (RRT ran past 20 s at 10^8), and `--samples 2000000` on a
/// walled-off map took 63 s to say `no_path`. Each mode has a budget, named when refused.
#[test]
fn issue30_every_mode_has_a_work_budget() {
    let dir = temp_dir("i30-budget");
    let map = write(&dir, "m.json", map_json(1000.0, 1000.0, ""));
    let m = s(&map);
    refused(
        &["plan", m, "--mode", "prm", "--samples", "300000"],
        "samples gives 300000 positions, over the prm mode's budget of 30000",
    );
    refused(
        &["plan", m, "--samples", "2000000"],
        "samples gives 2000000 positions, over the certified mode's budget of 200000",
    );
    refused(
        &[
            "plan",
            m,
            "--mode",
            "rrt",
            "--max-iterations",
            "1000000000000",
        ],
        "max_iterations must be in 1..=1000000 (the work budget of a plan), got 1000000000000",
    );
    refused(
        &[
            "plan",
            m,
            "--mode",
            "rrt_connect",
            "--max-iterations",
            "1000000",
        ],
        "max_iterations must be in 1..=250000",
    );
    // An accepted request answers (RRT at a hundredth of its budget in this unoptimised test
    // build; the release build answers the whole budget in 0.78 s).
    let (code, out, err) = bppt_within(
        &[
            "plan",
            m,
            "--mode",
            "rrt",
            "--max-iterations",
            "10000",
            "--json",
        ],
        60,
    );
    assert_eq!(code, 0, "{err}");
    assert!(out.contains("\"status\""), "{out}");
}

/// Issue 30, silent nonsense: start equal to goal gave a 33 m loop (certified), 10 m (RRT)
/// or 0 (paper, PRM); now every mode gives the same refusal.
#[test]
fn issue30_start_equal_to_goal_is_one_refusal_in_every_mode() {
    let dir = temp_dir("i30-same");
    let map = write(
        &dir,
        "m.json",
        map_json(100.0, 100.0, "").replace("\"goal\": [99, 99]", "\"goal\": [1, 1]"),
    );
    for mode in ["certified", "paper", "prm", "rrt", "rrt_connect"] {
        refused(
            &["plan", s(&map), "--mode", mode],
            "goal is the start [1, 1]: there is no path to plan from a point to itself",
        );
    }
}

/// Issue 30, silent nonsense: `--speed 1e-300` was planned, printed as 300 digits and
/// exported as `DO_CHANGE_SPEED 1e-300`; `--fly --dt 1e-12` ended on its step budget after
/// 1e-7 s with `reached_goal: false`, `collision_free: true` and exit 0.
#[test]
fn issue30_vehicle_and_flight_values_are_physical() {
    let m = "maps/paper-area-1.json";
    let err = refused(
        &["plan", m, "--speed", "1e-300"],
        "speed must be a speed in [0.01, 1000] m/s, got 1e-300",
    );
    assert!(err.len() < 120, "{err}");
    refused(
        &["plan", m, "--max-turn-rate", "1e-9"],
        "max_turn_rate must be a turn rate in [0.0001, 100] rad/s, got 1e-9",
    );
    refused(
        &["plan", m, "--fly", "--dt", "1e-12"],
        "dt must be in [0.0001, 1] s, got 1e-12",
    );
    refused(
        &["export", m, "--format", "plan", "--speed", "1e-300"],
        "speed must be a speed in [0.01, 1000] m/s",
    );
}
