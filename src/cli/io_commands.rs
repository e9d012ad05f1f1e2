//! `bppt import` and `bppt export`: the file side of the importers and exporters.
//!
//! Kept apart from `main.rs` so the command table there only gains two lines.
//!
//! The format is told by the extension. `--line N` is a line number of the `.scen` file as an
//! editor shows it (from 1; line 1 is `version 1`). A `.tif` is a GeoTIFF tile: it becomes
//! `MAP.png` next to `-o MAP.json` as the background, and `--labels` gives its footprints in
//! the tile's projected CRS. Without `-o`, the map goes to stdout.

use super::files::{self, background_bytes, read_bytes, read_text, write_file, write_stdout};
use super::load_map;
use super::options::{self, RequestOptions, VehicleOptions};
use bppt::VehicleKind;
use bppt::io::export::{self, MissionOptions};
use bppt::io::export::{Airframe, MissionChoices, MissionEnd, Yaw};
use bppt::io::import::imagery::{
    STRETCH_HIGH_PERCENTILE, STRETCH_LOW_PERCENTILE, encode_gray_png, stretch_to_u8,
};
use bppt::io::import::{self, Cover, GeoJsonOptions, OccupancyOptions, ProjectedExtent};
use bppt::world::map::{Background, GeoOrigin};
use bppt::{Map, Point, plan};
use clap::{Args, ValueEnum};
use std::path::{Path, PathBuf};

/// `bppt import`'s options.
#[derive(Args, Debug)]
pub struct ImportArgs {
    /// The file: .geojson (footprints), .map (Moving AI grid), .png (occupancy) or .tif (GeoTIFF)
    #[arg(value_name = "FILE")]
    file: String,
    /// Write the map here (default: stdout)
    #[arg(short = 'o', value_name = "MAP.json")]
    out: Option<String>,
    /// The geographic origin of the map's (0, 0), degrees
    #[arg(long, value_name = "LAT,LON", value_parser = options::origin, allow_hyphen_values = true)]
    origin: Option<GeoOrigin>,
    /// Cell size, metres (grids, images, --cover cells)
    #[arg(long, value_name = "M", default_value_t = import::DEFAULT_CELL, allow_hyphen_values = true)]
    cell: f64,
    /// How a footprint becomes rectangles: bbox or cells
    #[arg(long, value_name = "COVER", default_value = "bbox")]
    cover: Cover,
    /// The start, metres (with --goal)
    #[arg(long, value_name = "X,Y", value_parser = options::point, requires = "goal", allow_hyphen_values = true)]
    start: Option<Point>,
    /// The goal, metres (with --start)
    #[arg(long, value_name = "X,Y", value_parser = options::point, requires = "start", allow_hyphen_values = true)]
    goal: Option<Point>,
    /// A .tif's footprints, GeoJSON in the tile's projected CRS
    #[arg(long, value_name = "FOOTPRINTS.geojson")]
    labels: Option<String>,
    /// The map area in the data's projected units
    #[arg(long, value_name = "WEST,SOUTH,WIDTH,HEIGHT", value_parser = options::extent, allow_hyphen_values = true)]
    extent: Option<ProjectedExtent>,
    /// A .map's scenario file (with --line)
    #[arg(long, value_name = "FILE.scen", requires = "line")]
    scen: Option<String>,
    /// The line of --scen as an editor shows it (from 1; line 1 is `version 1`)
    #[arg(long, value_name = "N", requires = "scen")]
    line: Option<usize>,
    /// A .png's luminance below which pixels are obstacles, 0..255
    #[arg(long, value_name = "0..255")]
    threshold: Option<u8>,
    /// The map's name (default: the file's stem)
    #[arg(long, value_name = "TEXT")]
    name: Option<String>,
    /// A credit line for the data
    #[arg(long, value_name = "TEXT")]
    attribution: Option<String>,
    /// The flight altitude, metres
    #[arg(long, value_name = "M", allow_hyphen_values = true)]
    altitude: Option<f64>,
    /// The clearance kept from obstacles, metres
    #[arg(long, value_name = "M", allow_hyphen_values = true)]
    clearance: Option<f64>,
}

/// `bppt import`: any supported file into a map in the project's format.
pub fn cmd_import(args: ImportArgs) -> Result<(), String> {
    let path = &args.file;
    let ext = extension(path);
    args.only_for(&ext)?;
    if let Some(o) = &args.out {
        files::output_file(o)?;
    }
    let cell = args.cell;
    // A .tif's background image, written only once the map is known to be good.
    let mut image = None;
    let mut map = match ext.as_str() {
        "geojson" | "json" => import::import_geojson(&read_text(path)?, &args.geojson())
            .map_err(|e| format!("{path}: {e}"))?,
        "map" => import_movingai_file(path, &args, cell)?,
        "png" => {
            let o = OccupancyOptions {
                cell,
                threshold: args
                    .threshold
                    .unwrap_or(import::occupancy::DEFAULT_DARK_THRESHOLD),
            };
            import::import_occupancy_png(&read_bytes(path)?, &o)
                .map_err(|e| format!("{path}: {e}"))?
        }
        "tif" | "tiff" => {
            let (map, png) = import_geotiff(path, &args)?;
            image = Some(png);
            map
        }
        _ => {
            return Err(format!(
                "{path}: cannot tell the format from the extension '.{ext}' (use .geojson, .map, .png or .tif)"
            ));
        }
    };
    args.apply(&mut map)?;
    eprintln!(
        "bppt: {path}: {} obstacles over {} x {} m",
        map.obstacles.len(),
        map.width,
        map.height
    );
    let heights = map.obstacles.iter().filter(|o| o.height.is_some()).count();
    if heights < map.obstacles.len() {
        // Issue 28: what a 3D plan may climb over, and what it must go round.
        eprintln!(
            "bppt: {heights} of them have a height (GeoJSON `height`, else `levels` or \
             `building:levels` x {} m); the other {} are taken as taller than any flight and \
             are never flown over",
            import::geojson::LEVEL_HEIGHT,
            map.obstacles.len() - heights
        );
    }
    let text = map.to_json_string() + "\n";
    if let Some((image_path, png)) = &image {
        files::write_file(&image_path.to_string_lossy(), png)?;
        eprintln!("bppt: wrote {} ({} bytes)", image_path.display(), png.len());
    }
    let written = match &args.out {
        Some(o) => write_file(o, text.as_bytes()),
        None => write_stdout(text.as_bytes()),
    };
    if written.is_err()
        && let Some((image_path, _)) = &image
    {
        let _ = std::fs::remove_file(image_path); // no background left without its map
    }
    written
}

impl ImportArgs {
    /// Refuses the options of one format given for a file of another.
    fn only_for(&self, ext: &str) -> Result<(), String> {
        let given = |o: bool, name: &str, exts: &[&str], what: &str| {
            if o && !exts.contains(&ext) {
                Err(format!(
                    "{name} applies to {what} only, not to '{}'",
                    self.file
                ))
            } else {
                Ok(())
            }
        };
        given(
            self.threshold.is_some(),
            "--threshold",
            &["png"],
            "a .png image",
        )?;
        given(self.scen.is_some(), "--scen", &["map"], "a .map grid")
    }

    fn geojson(&self) -> GeoJsonOptions {
        GeoJsonOptions {
            origin: self.origin,
            cover: self.cover,
            cell: self.cell,
            extent: self.extent,
        }
    }

    /// Name, endpoints and flight settings given on the command line, then a final check.
    fn apply(&self, map: &mut Map) -> Result<(), String> {
        map.name = self.name.clone().unwrap_or_else(|| file_stem(&self.file));
        if self.attribution.is_some() {
            map.attribution.clone_from(&self.attribution);
        }
        if map.origin.is_none() {
            map.origin = self.origin; // grids and images: geo-referenced only when told
        }
        map.altitude = self.altitude.or(map.altitude);
        map.clearance = self.clearance.unwrap_or(map.clearance);
        if let (Some(s), Some(g)) = (self.start, self.goal) {
            (map.start, map.goal) = (s, g);
        } else if self.scen.is_none() && (self.clearance.is_some() || self.altitude.is_some()) {
            // The importer chose the ends for the bare map: choose again in the free space
            // left by this clearance and altitude (a thin grid's own choice stays if none).
            let _ = import::place_start_goal(map);
        }
        map.validate().map_err(|e| e.to_string())
    }
}

fn import_movingai_file(path: &str, args: &ImportArgs, cell: f64) -> Result<Map, String> {
    let text = read_text(path)?;
    let scenario = match (&args.scen, args.line) {
        (Some(sp), Some(n)) => {
            let all = import::parse_scenarios(&read_text(sp)?).map_err(|e| format!("{sp}: {e}"))?;
            let s = all.into_iter().find(|s| s.line == n);
            Some(s.ok_or_else(|| format!("{sp}: line {n} is not a scenario line"))?)
        }
        _ => None, // clap asks for both or neither
    };
    import::import_movingai(&text, scenario.as_ref(), cell).map_err(|e| format!("{path}: {e}"))
}

/// A 16-bit GeoTIFF tile as a stretched 8-bit PNG background, with `--labels` footprints
/// (in the tile's projected CRS) as obstacles: the map, and the PNG to write next to it
/// (its path and bytes).
fn import_geotiff(path: &str, opts: &ImportArgs) -> Result<(Map, (PathBuf, Vec<u8>)), String> {
    let labels = opts
        .labels
        .as_deref()
        .ok_or("a .tif import needs --labels FOOTPRINTS.geojson for the obstacles")?;
    let tile = read_geotiff(path)?;
    let image_path = match &opts.out {
        Some(o) => Path::new(o).with_extension("png"),
        None => PathBuf::from(format!("{}.png", file_stem(path))),
    };
    files::output_file(&image_path.to_string_lossy())?;
    let pixels = stretch_to_u8(
        &tile.samples,
        STRETCH_LOW_PERCENTILE,
        STRETCH_HIGH_PERCENTILE,
    );
    let png = encode_gray_png(tile.width, tile.height, &pixels).map_err(|e| e.to_string())?;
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
    Ok((map, (image_path, png)))
}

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

/// What `bppt export` writes.
#[derive(Clone, Copy, Debug, PartialEq, Eq, ValueEnum)]
enum Format {
    Geojson,
    Plan,
    Wpl,
    Csv,
    Svg,
    Png,
}

/// `bppt export`'s options.
#[derive(Args, Debug)]
pub struct ExportArgs {
    /// The map (the project's JSON format)
    #[arg(value_name = "MAP.json")]
    map: String,
    /// The path as a GeoJSON LineString, a QGroundControl mission (plan, wpl), the flown
    /// trajectory (csv), or the map with the path (svg, png)
    #[arg(long, value_enum, value_name = "FORMAT")]
    format: Format,
    /// Write here (default: stdout)
    #[arg(short = 'o', value_name = "FILE")]
    out: Option<String>,
    /// Export a curve that cuts an obstacle between check points (the paper mode can give one)
    #[arg(long)]
    allow_cut: bool,
    /// With --format png: pixels per metre (default 4), reduced so that the image's longer
    /// side is at most 4096 px
    #[arg(long, value_name = "PX/M", allow_hyphen_values = true)]
    scale: Option<f64>,
    /// With --format png: an image file drawn under the map instead of the map's own
    /// background, stretched over the whole area
    #[arg(long, value_name = "IMAGE.png")]
    background: Option<String>,
    #[command(flatten)]
    mission: MissionArgs,
    /// The request; its vehicle is the one the mission flies.
    #[command(flatten)]
    request: RequestOptions,
}

/// The mission options of `bppt export` (defaults: [`MissionOptions::default`]).
#[derive(Args, Debug)]
#[command(next_help_heading = "Mission")]
struct MissionArgs {
    /// Waypoints every M metres of arc length
    #[arg(
        long,
        value_name = "M",
        conflicts_with = "tolerance",
        allow_hyphen_values = true
    )]
    spacing: Option<f64>,
    /// Waypoints as few as keep every chord within M metres of the curve (the default)
    #[arg(long, value_name = "M", allow_hyphen_values = true)]
    tolerance: Option<f64>,
    /// How the mission ends: land, rtl or loiter
    #[arg(long, value_name = "END", default_value = MissionOptions::default().end.name())]
    end: MissionEnd,
    /// unchanged or heading
    #[arg(long, value_name = "YAW", default_value = MissionOptions::default().yaw.name())]
    yaw: Yaw,
    /// Most vertices of the geofence (0: no fence)
    #[arg(long, value_name = "N", default_value_t = MissionOptions::default().fence.max_vertices)]
    fence_vertices: usize,
    /// How far the fence reaches past the path, metres
    #[arg(long, value_name = "M", default_value_t = MissionOptions::default().fence.reach, allow_hyphen_values = true)]
    fence_reach: f64,
    /// The home position's altitude, metres above mean sea level
    #[arg(long, value_name = "M", default_value_t = MissionOptions::default().home_altitude, allow_hyphen_values = true)]
    home_altitude: f64,
}

impl MissionArgs {
    /// The mission flown by `vehicle` (the core's one mapping of the options given).
    fn options(&self, vehicle: &VehicleOptions) -> Result<MissionOptions, String> {
        let v = vehicle.vehicle();
        MissionChoices {
            spacing: self.spacing,
            tolerance: self.tolerance,
            speed: Some(v.speed),
            max_turn_rate: Some(v.max_turn_rate),
            min_speed: Some(v.min_speed),
            max_accel: Some(v.max_accel),
            max_lateral_accel: Some(v.max_lateral_accel),
            max_climb_rate: Some(v.max_climb_rate),
            max_descent_rate: Some(v.max_descent_rate),
            max_vertical_accel: Some(v.max_vertical_accel),
            min_altitude: Some(v.min_altitude),
            max_altitude: Some(v.max_altitude),
            roof_clearance: Some(v.roof_clearance),
            // The airframe the autopilot is told of follows the vehicle planned for.
            vehicle: Some(match vehicle.vehicle {
                VehicleKind::FixedWing => Airframe::FixedWing,
                _ => Airframe::Multirotor,
            }),
            end: Some(self.end),
            yaw: Some(self.yaw),
            fence_vertices: Some(self.fence_vertices),
            fence_reach: Some(self.fence_reach),
            home_altitude: Some(self.home_altitude),
        }
        .options()
        .map_err(|e| e.to_string())
    }
}

/// `bppt export`: plan on a map, then write the path (or the view) in another format.
pub fn cmd_export(args: ExportArgs) -> Result<(), String> {
    if let Some(o) = &args.out {
        files::output_file(o)?;
    }
    if args.format != Format::Png {
        for (given, name) in [
            (args.scale.is_some(), "--scale"),
            (args.background.is_some(), "--background"),
        ] {
            if given {
                return Err(format!(
                    "{name} applies to --format png only, not to {:?}",
                    args.format
                )
                .to_lowercase());
            }
        }
    }
    let scale = args.scale.unwrap_or(export::DEFAULT_PNG_SCALE);
    if !(scale.is_finite() && scale > 0.0) {
        return Err(format!(
            "--scale must be a number of pixels per metre > 0, got {}",
            bppt::limits::Num(scale)
        ));
    }
    // A background file is checked before the plan, so a wrong path fails at once.
    if let Some(b) = &args.background {
        files::regular_file(b)?;
    }
    let mission = args.mission.options(&args.request.vehicle)?;
    mission.validate().map_err(|e| e.to_string())?;
    // The curve is planned for the vehicle that will fly it.
    let request = args.request.request();
    let path = &args.map;
    let map = load_map(path)?;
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
            Some(p) if !args.allow_cut => Err(format!(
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
    let drawn = || spline.map(|s| s.polyline(export::DRAW_SAMPLES));
    let text_format = match args.format {
        Format::Geojson => Some(export::TextFormat::GeoJson),
        Format::Plan => Some(export::TextFormat::Plan),
        Format::Wpl => Some(export::TextFormat::Wpl),
        Format::Csv => Some(export::TextFormat::Csv),
        Format::Svg | Format::Png => None,
    };
    let bytes: Vec<u8> = match (text_format, args.format) {
        (Some(f), _) => {
            // The flown exports follow the plan's own speed and height profiles.
            let planned = export::Planned {
                profile: result.profile.as_ref(),
                height: result.height.as_ref(),
                climb: None,
            };
            let e = export::path_export(&map, need()?, f, &mission, planned)
                .map_err(|e| e.to_string())?;
            for note in &e.notes {
                eprintln!("bppt: {note}");
            }
            e.text.into_bytes()
        }
        (None, Format::Svg) => export::map_svg(&map, drawn().as_deref()).into_bytes(),
        (None, _) => render_png(
            &map,
            path,
            drawn().as_deref(),
            scale,
            args.background.as_deref(),
        )?,
    };
    match &args.out {
        Some(o) => write_file(o, &bytes),
        None => write_stdout(&bytes),
    }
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
    let fits = export::MAX_PNG_SIDE / map.width.max(map.height);
    if scale > fits {
        eprintln!(
            "bppt: --scale {} px/m reduced to {} px/m: the image's longer side is at most {} px",
            bppt::limits::Num(scale),
            bppt::limits::Num(fits),
            export::MAX_PNG_SIDE
        );
    }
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
