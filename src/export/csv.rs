//! A flown trajectory as CSV: rows `t, x, y, psi, u`, plus `lat, lon` when geo-referenced.
//!
//! The exporter takes any `[t, x, y, psi, u]` rows (time s, position m, heading rad from
//! east counter-clockwise, turn rate rad/s), so it serves a simulated flight as well as
//! [`spline_trajectory`], the ideal constant-speed flight along a planned curve.

use crate::bspline::BSpline;
use crate::geo::LocalFrame;
use crate::map::GeoOrigin;
use crate::point::Point;
use std::fmt::Write;

/// Time step of [`spline_trajectory`] used by the CLI, seconds.
pub const DEFAULT_TRAJECTORY_DT: f64 = 0.5;

/// Smallest time step and speed accepted by [`spline_trajectory`].
const MIN_POSITIVE: f64 = 1e-6;

/// The CSV text: a header, then one line per row.
pub fn trajectory_csv(rows: &[[f64; 5]], origin: Option<GeoOrigin>) -> String {
    let frame = origin.map(LocalFrame::new);
    let mut out = String::from(if frame.is_some() { "t,x,y,psi,u,lat,lon\n" } else { "t,x,y,psi,u\n" });
    for &[t, x, y, psi, u] in rows {
        let _ = write!(out, "{t:.3},{x:.3},{y:.3},{psi:.6},{u:.6}");
        if let Some(f) = &frame {
            let g = f.to_geo(Point::new(x, y));
            let _ = write!(out, ",{:.8},{:.8}", g.lat, g.lon);
        }
        out.push('\n');
    }
    out
}

/// Flying the curve at constant `speed`: a row every `dt` seconds and one at the end, with
/// heading along the tangent and turn rate `u = speed * κ` (signed curvature).
pub fn spline_trajectory(spline: &BSpline, speed: f64, dt: f64) -> Vec<[f64; 5]> {
    let (speed, dt) = (speed.max(MIN_POSITIVE), dt.max(MIN_POSITIVE));
    let d = spline.derivatives();
    let points = spline.points_at_spacing(speed * dt);
    let mut s = 0.0;
    let mut prev = points.first().map(|c| c.point);
    points
        .iter()
        .enumerate()
        .map(|(i, c)| {
            // Arc length: exact multiples of the step, except the shorter last piece.
            s = if i + 1 < points.len() { i as f64 * speed * dt } else { s + prev.map_or(0.0, |p| p.distance(c.point)) };
            prev = Some(c.point);
            let v = d.d1.eval(c.t).to_vec2();
            [s / speed, c.point.x, c.point.y, v.y.atan2(v.x), speed * d.curvature(c.t)]
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    fn parse(text: &str) -> (Vec<String>, Vec<Vec<f64>>) {
        let mut lines = text.lines();
        let header = lines.next().unwrap().split(',').map(String::from).collect();
        (header, lines.map(|l| l.split(',').map(|f| f.parse().unwrap()).collect()).collect())
    }

    #[test]
    fn csv_parses_back_with_and_without_geo_columns() {
        let rows = [[0.0, 1.0, 2.0, 0.5, -0.1], [0.5, 3.0, 4.0, 0.6, 0.0]];
        let (h, r) = parse(&trajectory_csv(&rows, None));
        assert_eq!(h, ["t", "x", "y", "psi", "u"]);
        assert_eq!(r, vec![rows[0].to_vec(), rows[1].to_vec()]);
        let (h, r) = parse(&trajectory_csv(&rows, Some(GeoOrigin::new(60.0, 25.0))));
        assert_eq!(h, ["t", "x", "y", "psi", "u", "lat", "lon"]);
        assert!(r.iter().all(|row| row.len() == 7));
        assert!((r[0][5] - 60.0).abs() < 1e-4 && (r[0][6] - 25.0).abs() < 1e-4 && r[1][5] > r[0][5]);
    }

    #[test]
    fn a_straight_curve_is_flown_at_constant_heading_and_no_turn() {
        let cps = vec![Point::new(0.0, 0.0), Point::new(30.0, 30.0), Point::new(60.0, 60.0), Point::new(90.0, 90.0)];
        let s = BSpline::clamped_uniform(cps, 3).unwrap();
        let rows = spline_trajectory(&s, 10.0, 0.5);
        let length = 90.0 * 2f64.sqrt();
        assert!((rows.last().unwrap()[0] - length / 10.0).abs() < 1e-6);
        for r in &rows {
            assert!((r[3] - std::f64::consts::FRAC_PI_4).abs() < 1e-9 && r[4].abs() < 1e-9);
        }
    }
}
