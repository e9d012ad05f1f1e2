//! `bppt import` and `bppt export`: the file side of the importers and exporters.
//!
//! Kept apart from `main.rs` so the command table there only gains two lines.
//!
//! The format is told by the extension. `--line N` is a line number of the `.scen` file as an
//! editor shows it (from 1; line 1 is `version 1`). A `.tif` is a GeoTIFF tile: it becomes
//! `MAP.png` next to `-o MAP.json` as the background, and `--labels` gives its footprints in
//! the tile's projected CRS. Without `-o`, the map goes to stdout.

use super::files::{self, background_bytes, read_bytes, read_text, write_file, write_stdout};
use super::{Args, load_map, request_from};
use bppt::io::export::{self, FenceOptions, MissionOptions, Waypoints};
use bppt::io::import::imagery::{
    STRETCH_HIGH_PERCENTILE, STRETCH_LOW_PERCENTILE, encode_gray_png, stretch_to_u8,
};
use bppt::io::import::{self, Cover, GeoJsonOptions, OccupancyOptions, ProjectedExtent};
use bppt::world::map::{Background, GeoOrigin};
use bppt::{Map, Point, plan};
use std::path::{Path, PathBuf};

/// `bppt import`'s usage lines.
pub const IMPORT_USAGE: &str =
    "  bppt import FILE.geojson|FILE.map|FILE.png|FILE.tif [--origin LAT,LON] [--cell M]
                     [--cover bbox|cells] [--scen FILE.scen --line N] [--start X,Y --goal X,Y]
                     [--labels FOOTPRINTS.geojson] [--extent WEST,SOUTH,WIDTH,HEIGHT]
                     [--threshold 0..255] [--name TEXT] [--attribution TEXT] [--altitude M]
                     [--clearance M] [-o MAP.json]";

/// `bppt export`'s usage lines.
pub const EXPORT_USAGE: &str =
    "  bppt export MAP.json --format geojson|plan|wpl|csv|svg|png [plan options]
                     [--tolerance M | --spacing M] [--speed M/S] [--max-turn-rate RAD/S]
                     [--vehicle multirotor|fixed_wing] [--end land|rtl|loiter]
                     [--yaw unchanged|heading] [--fence-vertices N] [--fence-reach M]
                     [--home-altitude M] [--scale PX/M] [--background IMAGE.png] [-o FILE]
                     [--allow-cut]   (export a curve that cuts an obstacle between check points)";

/// `bppt import`: any supported file into a map in the project's format.
pub fn cmd_import(mut args: Args) -> Result<(), String> {
    let out: Option<String> = args.value("-o", "an output MAP.json")?;
    let path = args.next_positional().ok_or("import needs a FILE")?;
    let opts = ImportArgs::read(&mut args)?;
    let ext = extension(&path);
    let mut map = match ext.as_str() {
        "geojson" | "json" => import::import_geojson(&read_text(&path)?, &opts.geojson())
            .map_err(|e| format!("{path}: {e}"))?,
        "map" => import_movingai_file(&path, &mut args, opts.cell.unwrap_or(import::DEFAULT_CELL))?,
        "png" => {
            let threshold = args.value(
                "--threshold",
                "a luminance 0..255 below which pixels are obstacles",
            )?;
            let o = OccupancyOptions {
                cell: opts.cell.unwrap_or(import::DEFAULT_CELL),
                threshold: threshold.unwrap_or(import::occupancy::DEFAULT_DARK_THRESHOLD),
            };
            import::import_occupancy_png(&read_bytes(&path)?, &o)
                .map_err(|e| format!("{path}: {e}"))?
        }
        "tif" | "tiff" => import_geotiff(&path, &opts, out.as_deref())?,
        _ => {
            return Err(format!(
                "{path}: cannot tell the format from the extension '.{ext}' (use .geojson, .map, .png or .tif)"
            ));
        }
    };
    args.finish()?;
    opts.apply(&mut map, &path)?;
    eprintln!(
        "bppt: {path}: {} obstacles over {} x {} m",
        map.obstacles.len(),
        map.width,
        map.height
    );
    let text = map.to_json_string() + "\n";
    match out {
        Some(o) => write_file(&o, text.as_bytes()),
        None => write_stdout(text.as_bytes()),
    }
}

/// The options every importer shares.
struct ImportArgs {
    origin: Option<GeoOrigin>,
    cell: Option<f64>,
    cover: Cover,
    start: Option<Point>,
    goal: Option<Point>,
    labels: Option<String>,
    extent: Option<ProjectedExtent>,
    name: Option<String>,
    attribution: Option<String>,
    altitude: Option<f64>,
    clearance: Option<f64>,
}

impl ImportArgs {
    fn read(args: &mut Args) -> Result<Self, String> {
        let origin = args
            .list::<f64>("--origin", "LAT,LON in degrees")?
            .map(|v| pair(&v, "--origin"))
            .transpose()?;
        Ok(ImportArgs {
            origin: origin.map(|(lat, lon)| GeoOrigin::new(lat, lon)),
            cell: args.value("--cell", "a cell size in metres")?,
            cover: args.value("--cover", "bbox or cells")?.unwrap_or_default(),
            start: args
                .list::<f64>("--start", "X,Y in metres")?
                .map(|v| pair(&v, "--start").map(|(x, y)| Point::new(x, y)))
                .transpose()?,
            goal: args
                .list::<f64>("--goal", "X,Y in metres")?
                .map(|v| pair(&v, "--goal").map(|(x, y)| Point::new(x, y)))
                .transpose()?,
            labels: args.value("--labels", "a GeoJSON file of footprints")?,
            extent: args
                .list::<f64>(
                    "--extent",
                    "WEST,SOUTH,WIDTH,HEIGHT in the data's projected units",
                )?
                .map(|v| extent(&v))
                .transpose()?,
            name: args.value("--name", "a map name")?,
            attribution: args.value("--attribution", "a credit line")?,
            altitude: args.value("--altitude", "a flight altitude in metres")?,
            clearance: args.value("--clearance", "a clearance in metres")?,
        })
    }

    fn geojson(&self) -> GeoJsonOptions {
        GeoJsonOptions {
            origin: self.origin,
            cover: self.cover,
            cell: self.cell.unwrap_or(import::DEFAULT_CELL),
            extent: self.extent,
        }
    }

    /// Name, endpoints and flight settings given on the command line, then a final check.
    fn apply(&self, map: &mut Map, path: &str) -> Result<(), String> {
        map.name = self.name.clone().unwrap_or_else(|| file_stem(path));
        if self.attribution.is_some() {
            map.attribution.clone_from(&self.attribution);
        }
        if map.origin.is_none() {
            map.origin = self.origin; // grids and images: geo-referenced only when told
        }
        map.altitude = self.altitude.or(map.altitude);
        map.clearance = self.clearance.unwrap_or(map.clearance);
        match (self.start, self.goal) {
            (Some(s), Some(g)) => (map.start, map.goal) = (s, g),
            (None, None) => {}
            _ => return Err("give both --start and --goal, or neither".into()),
        }
        map.validate().map_err(|e| e.to_string())
    }
}

fn pair(v: &[f64], name: &str) -> Result<(f64, f64), String> {
    match v {
        [a, b] => Ok((*a, *b)),
        _ => Err(format!(
            "{name} expects two numbers separated by a comma, got {}",
            v.len()
        )),
    }
}

fn extent(v: &[f64]) -> Result<ProjectedExtent, String> {
    match *v {
        [west, south, width, height] => Ok(ProjectedExtent {
            west,
            south,
            width,
            height,
        }),
        _ => Err(format!(
            "--extent expects WEST,SOUTH,WIDTH,HEIGHT, got {} numbers",
            v.len()
        )),
    }
}

fn import_movingai_file(path: &str, args: &mut Args, cell: f64) -> Result<Map, String> {
    let text = read_text(path)?;
    let scen_path: Option<String> = args.value("--scen", "a .scen file")?;
    let line: Option<usize> = args.value("--line", "a line number of the .scen file (from 1)")?;
    let scenario = match (&scen_path, line) {
        (Some(sp), Some(n)) => {
            let all = import::parse_scenarios(&read_text(sp)?).map_err(|e| format!("{sp}: {e}"))?;
            let s = all.into_iter().find(|s| s.line == n);
            Some(s.ok_or_else(|| format!("{sp}: line {n} is not a scenario line"))?)
        }
        (None, None) => None,
        _ => return Err("give both --scen FILE and --line N, or neither".into()),
    };
    import::import_movingai(&text, scenario.as_ref(), cell).map_err(|e| format!("{path}: {e}"))
}

/// A 16-bit GeoTIFF tile as a stretched 8-bit PNG background, with `--labels` footprints
/// (in the tile's projected CRS) as obstacles. The PNG is written next to the map.
fn import_geotiff(path: &str, opts: &ImportArgs, out: Option<&str>) -> Result<Map, String> {
    let labels = opts
        .labels
        .as_deref()
        .ok_or("a .tif import needs --labels FOOTPRINTS.geojson for the obstacles")?;
    let tile = read_geotiff(path)?;
    let image_path = match out {
        Some(o) => Path::new(o).with_extension("png"),
        None => PathBuf::from(format!("{}.png", file_stem(path))),
    };
    let pixels = stretch_to_u8(
        &tile.samples,
        STRETCH_LOW_PERCENTILE,
        STRETCH_HIGH_PERCENTILE,
    );
    let png = encode_gray_png(tile.width, tile.height, &pixels).map_err(|e| e.to_string())?;
    files::write_file(&image_path.to_string_lossy(), &png)?;
    eprintln!("bppt: wrote {} ({} bytes)", image_path.display(), png.len());
    let (w, h) = (
        f64::from(tile.width) * tile.pixel.0,
        f64::from(tile.height) * tile.pixel.1,
    );
    let extent = ProjectedExtent {
        west: tile.corner.0,
        south: tile.corner.1 - h,
        width: w,
        height: h,
    };
    let options = GeoJsonOptions {
        extent: Some(opts.extent.unwrap_or(extent)),
        ..opts.geojson()
    };
    let mut map = import::import_geojson(&read_text(labels)?, &options)
        .map_err(|e| format!("{labels}: {e}"))?;
    let image = image_path
        .file_name()
        .map_or(String::new(), |n| n.to_string_lossy().into_owned());
    map.background = Some(Background {
        image,
        x: 0.0,
        y: 0.0,
        width: w,
        height: h,
    });
    Ok(map)
}

/// The CLI is native; `wasm-pack test` still compiles it for wasm32, where the `tiff` crate
/// (a native-only dependency) is absent.
#[cfg(target_arch = "wasm32")]
fn read_geotiff(path: &str) -> Result<import::GeoTiff, String> {
    Err(format!("{path}: GeoTIFF import needs the native bppt"))
}

#[cfg(not(target_arch = "wasm32"))]
fn read_geotiff(path: &str) -> Result<import::GeoTiff, String> {
    let tile = import::read_geotiff(&read_bytes(path)?).map_err(|e| format!("{path}: {e}"))?;
    if let Some(code) = tile.epsg {
        eprintln!(
            "bppt: {path}: EPSG:{code}, {} x {} px at {} x {} units",
            tile.width, tile.height, tile.pixel.0, tile.pixel.1
        );
    }
    Ok(tile)
}

/// `bppt export`: plan on a map, then write the path (or the view) in another format.
pub fn cmd_export(mut args: Args) -> Result<(), String> {
    let out: Option<String> = args.value("-o", "an output file")?;
    let path = args.next_positional().ok_or("export needs a MAP.json")?;
    let format: String = args
        .value("--format", "geojson, plan, wpl, csv, svg or png")?
        .ok_or("export needs --format")?;
    let mission = mission_options(&mut args)?;
    let scale: f64 = args
        .value("--scale", "pixels per metre")?
        .unwrap_or(export::DEFAULT_PNG_SCALE);
    if !(scale.is_finite() && scale > 0.0) {
        return Err(format!(
            "--scale must be a number of pixels per metre > 0, got {scale}"
        ));
    }
    let background: Option<String> =
        args.value("--background", "an image file to draw under the map")?;
    let allow_cut = args.flag("--allow-cut");
    let mut request = request_from(&mut args)?;
    args.finish()?;
    mission.validate().map_err(|e| e.to_string())?;
    // The curve is planned for the vehicle that will fly it.
    (request.speed, request.max_turn_rate) = (mission.speed, mission.max_turn_rate);
    let map = load_map(&path)?;
    let result = plan(&map, &request).map_err(|e| e.to_string())?;
    let spline = result.spline.as_ref();
    let need = || {
        if result.status == bppt::Status::NotFlyable {
            return Err(format!(
                "{path}: {}; nothing exported (plan at the speed it names, with --speed)",
                result.reason.as_deref().unwrap_or("not flyable")
            ));
        }
        let s = spline.ok_or_else(|| {
            format!(
                "{path}: no path found ({}); nothing to export",
                result.status.name()
            )
        })?;
        match result.stats.corner_cut_at {
            Some(p) if !allow_cut => Err(format!(
                "{path}: the curve cuts an obstacle near [{:.2}, {:.2}] between its check points \
                 ({} mode): refusing to export a path that hits a building; use --mode certified, \
                 or --allow-cut to export it anyway",
                p.x,
                p.y,
                request.mode.name()
            )),
            _ => Ok(s),
        }
    };
    let bytes: Vec<u8> = match format.as_str() {
        "geojson" | "plan" | "wpl" | "csv" => {
            let text_format: export::TextFormat = format
                .parse()
                .map_err(|e: export::ExportError| e.to_string())?;
            let e = export::path_export(&map, need()?, text_format, &mission)
                .map_err(|e| e.to_string())?;
            for note in &e.notes {
                eprintln!("bppt: {note}");
            }
            e.text.into_bytes()
        }
        "svg" => export::map_svg(
            &map,
            spline.map(|s| s.polyline(export::DRAW_SAMPLES)).as_deref(),
        )
        .into_bytes(),
        "png" => render_png(
            &map,
            &path,
            spline.map(|s| s.polyline(export::DRAW_SAMPLES)).as_deref(),
            scale,
            background.as_deref(),
        )?,
        other => {
            return Err(format!(
                "--format must be geojson, plan, wpl, csv, svg or png, got '{other}'"
            ));
        }
    };
    match out {
        Some(o) => write_file(&o, &bytes),
        None => write_stdout(&bytes),
    }
}

/// The vehicle and mission options of `bppt export` (defaults: the planner's vehicle).
fn mission_options(args: &mut Args) -> Result<MissionOptions, String> {
    let d = MissionOptions::default();
    let spacing: Option<f64> = args.value("--spacing", "a waypoint spacing in metres")?;
    let tolerance: Option<f64> = args.value("--tolerance", "a chord error in metres")?;
    let waypoints = match (spacing, tolerance) {
        (Some(_), Some(_)) => return Err("give --spacing or --tolerance, not both".into()),
        (Some(s), None) => Waypoints::Spacing(s),
        (None, Some(t)) => Waypoints::Tolerance(t),
        (None, None) => d.waypoints,
    };
    Ok(MissionOptions {
        speed: args.value("--speed", "a speed in m/s")?.unwrap_or(d.speed),
        max_turn_rate: args
            .value("--max-turn-rate", "a turn rate in rad/s")?
            .unwrap_or(d.max_turn_rate),
        vehicle: args
            .value("--vehicle", "multirotor or fixed_wing")?
            .unwrap_or(d.vehicle),
        end: args.value("--end", "land, rtl or loiter")?.unwrap_or(d.end),
        yaw: args
            .value("--yaw", "unchanged or heading")?
            .unwrap_or(d.yaw),
        waypoints,
        fence: FenceOptions {
            max_vertices: args
                .value(
                    "--fence-vertices",
                    "a whole number of vertices (0: no fence)",
                )?
                .unwrap_or(d.fence.max_vertices),
            reach: args
                .value("--fence-reach", "a distance in metres")?
                .unwrap_or(d.fence.reach),
        },
        home_altitude: args
            .value("--home-altitude", "metres above mean sea level")?
            .unwrap_or(d.home_altitude),
        ..d
    })
}

/// The view as PNG, with the background image (see [`background_bytes`]).
fn render_png(
    map: &Map,
    map_path: &str,
    path: Option<&[Point]>,
    scale: f64,
    given_background: Option<&str>,
) -> Result<Vec<u8>, String> {
    let background = background_bytes(map, map_path, given_background)?;
    export::map_png(map, path, background.as_deref(), scale).map_err(|e| e.to_string())
}

fn extension(path: &str) -> String {
    Path::new(path)
        .extension()
        .map_or(String::new(), |e| e.to_string_lossy().to_ascii_lowercase())
}

fn file_stem(path: &str) -> String {
    Path::new(path)
        .file_stem()
        .map_or(String::new(), |s| s.to_string_lossy().into_owned())
}
