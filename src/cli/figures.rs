//! The pictures of `bppt experiment`: one run drawn like the paper's figures (area,
//! obstacles, positions, control points, curve) and a scatter plot with its legend.

use bppt::io::export::map_svg;
use bppt::{Map, Plan, Point};
use std::fmt::Write;

/// Dot radius of a position, as a fraction of the map's longer side.
const DOT_FRACTION: f64 = 0.003;

/// Width of a run's picture, pixels (the map's metres are its user units).
const FIGURE_WIDTH: f64 = 800.0;

/// One run over the map: free positions (blue), rejected ones (red), the control polygon and
/// its points (teal), and the curve (orange), as the paper draws its figures. Where the curve
/// crosses a building (the paper's point check can pass such a curve) the part inside is drawn
/// red and the first place found is ringed in red.
pub fn run_svg(map: &Map, plan: &Plan) -> String {
    let curve = plan
        .trace
        .as_ref()
        .map(|t| t.curve.clone())
        .unwrap_or_default();
    let base = map_svg(map, Some(&curve));
    let flip = |y: f64| map.height - y;
    let r = DOT_FRACTION * map.width.max(map.height);
    let mut s = String::new();
    if let Some(t) = &plan.trace {
        for (p, &free) in t.samples.iter().zip(&t.free) {
            let c = if free { "#2b7de9" } else { "#e5484d" };
            let _ = writeln!(
                s,
                r#"<circle class="position" cx="{:.2}" cy="{:.2}" r="{r:.2}" fill="{c}"/>"#,
                p.x,
                flip(p.y)
            );
        }
    }
    if let Some(sp) = &plan.spline {
        let cps = sp.control_points();
        let _ = writeln!(
            s,
            r##"<polyline class="control-polygon" points="{}" fill="none" stroke="#0f9aa8" stroke-width="{:.2}" stroke-dasharray="{:.2}"/>"##,
            points(cps, map.height),
            r * 0.6,
            r * 3.0
        );
        for p in cps {
            let _ = writeln!(
                s,
                r##"<rect class="control-point" x="{:.2}" y="{:.2}" width="{:.2}" height="{:.2}" fill="#0f9aa8"/>"##,
                p.x - r * 1.2,
                flip(p.y) - r * 1.2,
                r * 2.4,
                r * 2.4
            );
        }
        let _ = writeln!(
            s,
            r##"<polyline class="curve" points="{}" fill="none" stroke="#ff7a00" stroke-width="{:.2}"/>"##,
            points(&curve, map.height),
            r * 1.2
        );
        crossing(&mut s, map, plan, &curve, r);
    }
    let sized = base.replacen(
        &format!(r#"width="{}" height="{}">"#, map.width, map.height),
        &format!(
            r#"width="{FIGURE_WIDTH}" height="{:.0}">"#,
            FIGURE_WIDTH * map.height / map.width
        ),
        1,
    );
    insert_before_end(&sized, &s)
}

/// The curve's parts inside buildings (red) and a ring at the first crossing found.
fn crossing(s: &mut String, map: &Map, plan: &Plan, curve: &[Point], r: f64) {
    let Some(at) = plan.stats.corner_cut_at else {
        return;
    };
    let world = bppt::world::collision::World::new(map);
    for w in curve.windows(2) {
        let mid = w[0].lerp(w[1], 0.5);
        if !world.point_free(w[0]) || !world.point_free(w[1]) || !world.point_free(mid) {
            let _ = writeln!(
                s,
                r##"<polyline class="crossing" points="{}" fill="none" stroke="#e5484d" stroke-width="{:.2}"/>"##,
                points(w, map.height),
                r * 2.0
            );
        }
    }
    let _ = writeln!(
        s,
        r##"<circle class="crossing-at" cx="{:.2}" cy="{:.2}" r="{:.2}" fill="none" stroke="#e5484d" stroke-width="{:.2}"/>"##,
        at.x,
        map.height - at.y,
        r * 8.0,
        r * 1.2
    );
}

fn points(p: &[Point], height: f64) -> String {
    p.iter()
        .map(|q| format!("{:.2},{:.2}", q.x, height - q.y))
        .collect::<Vec<_>>()
        .join(" ")
}

fn insert_before_end(svg: &str, extra: &str) -> String {
    match svg.rfind("</svg>") {
        Some(i) => format!("{}{extra}{}", &svg[..i], &svg[i..]),
        None => format!("{svg}{extra}"),
    }
}

/// One series of a scatter plot.
pub struct Series<'a> {
    /// The legend text.
    pub label: &'a str,
    /// The dot colour.
    pub colour: &'a str,
    /// The `(x, y)` pairs.
    pub points: &'a [(f64, f64)],
}

/// Plot size and margin, pixels.
const PLOT_W: f64 = 640.0;
const PLOT_H: f64 = 420.0;
const MARGIN: f64 = 56.0;

/// A scatter plot from zero to the largest value on both axes, with ticks and a legend.
pub fn scatter_svg(title: &str, x_label: &str, y_label: &str, series: &[Series]) -> String {
    let all = series.iter().flat_map(|s| s.points.iter());
    let (xmax, ymax) = all.fold((1.0f64, 1.0f64), |a, p| (a.0.max(p.0), a.1.max(p.1)));
    let (xmax, ymax) = (nice(xmax), nice(ymax));
    let px = |x: f64| MARGIN + x / xmax * (PLOT_W - 2.0 * MARGIN);
    let py = |y: f64| PLOT_H - MARGIN - y / ymax * (PLOT_H - 2.0 * MARGIN);
    let mut s = format!(
        r##"<svg xmlns="http://www.w3.org/2000/svg" viewBox="0 0 {PLOT_W} {PLOT_H}" width="{PLOT_W}" height="{PLOT_H}" font-family="sans-serif" font-size="12">
<rect width="{PLOT_W}" height="{PLOT_H}" fill="#ffffff"/>
<text x="{}" y="20" text-anchor="middle" font-size="14">{}</text>
"##,
        PLOT_W / 2.0,
        escape(title)
    );
    for i in 0..=5 {
        let (x, y) = (xmax * i as f64 / 5.0, ymax * i as f64 / 5.0);
        let _ = writeln!(
            s,
            r##"<line x1="{0:.1}" y1="{1:.1}" x2="{0:.1}" y2="{2:.1}" stroke="#e2e8f0"/><text x="{0:.1}" y="{3:.1}" text-anchor="middle">{x}</text>"##,
            px(x),
            py(0.0),
            py(ymax),
            py(0.0) + 16.0
        );
        let _ = writeln!(
            s,
            r##"<line x1="{0:.1}" y1="{1:.1}" x2="{2:.1}" y2="{1:.1}" stroke="#e2e8f0"/><text x="{3:.1}" y="{4:.1}" text-anchor="end">{y}</text>"##,
            px(0.0),
            py(y),
            px(xmax),
            px(0.0) - 6.0,
            py(y) + 4.0
        );
    }
    let _ = writeln!(
        s,
        r#"<text x="{}" y="{}" text-anchor="middle">{}</text><text transform="translate(16 {}) rotate(-90)" text-anchor="middle">{}</text>"#,
        PLOT_W / 2.0,
        PLOT_H - 14.0,
        escape(x_label),
        PLOT_H / 2.0,
        escape(y_label)
    );
    for (k, ser) in series.iter().enumerate() {
        for &(x, y) in ser.points {
            let _ = writeln!(
                s,
                r#"<circle cx="{:.1}" cy="{:.1}" r="2.5" fill="{}" fill-opacity="0.45"/>"#,
                px(x),
                py(y),
                ser.colour
            );
        }
        let ly = 40.0 + 18.0 * k as f64;
        let _ = writeln!(
            s,
            r#"<circle cx="{}" cy="{ly}" r="5" fill="{}"/><text x="{}" y="{}">{}</text>"#,
            MARGIN + 12.0,
            ser.colour,
            MARGIN + 22.0,
            ly + 4.0,
            escape(ser.label)
        );
    }
    s.push_str("</svg>\n");
    s
}

/// The next "round" number at or above `v` (1, 2 or 5 times a power of ten).
fn nice(v: f64) -> f64 {
    let p = 10f64.powf(v.log10().floor());
    [1.0, 2.0, 5.0, 10.0]
        .iter()
        .map(|m| m * p)
        .find(|&c| c >= v)
        .unwrap_or(10.0 * p)
}

fn escape(t: &str) -> String {
    t.replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
}
