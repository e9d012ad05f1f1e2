//! A flown trajectory as CSV: rows `t, x, y, psi, u`, then `h` for a flight of a plan with a
//! height profile, then `lat, lon` when geo-referenced.
//!
//! The exporter takes the samples [`crate::fly`] writes (time s, position m, heading rad from
//! east counter-clockwise, turn rate rad/s); `h` is the height flown, metres above the ground
//! (the map's, as the plan's `h(s)` and the buildings' heights are).

use crate::geometry::point::Point;
use crate::io::geo::LocalFrame;
use crate::uav::flight::TrajectorySample;
use crate::world::map::GeoOrigin;
use std::fmt::Write;

/// The CSV text: a header, then one line per row; `heights`: with the `h` column (a row
/// without a height writes it empty).
pub fn trajectory_csv(
    rows: &[TrajectorySample],
    origin: Option<GeoOrigin>,
    heights: bool,
) -> String {
    let frame = origin.map(LocalFrame::new);
    let mut out = String::from("t,x,y,psi,u");
    if heights {
        out.push_str(",h");
    }
    out.push_str(if frame.is_some() { ",lat,lon\n" } else { "\n" });
    for &TrajectorySample {
        t,
        x,
        y,
        psi,
        u,
        speed_height,
    } in rows
    {
        let _ = write!(out, "{t:.3},{x:.3},{y:.3},{psi:.6},{u:.6}");
        if heights {
            out.push(',');
            if let Some(sh) = speed_height {
                let _ = write!(out, "{:.3}", sh.h);
            }
        }
        if let Some(f) = &frame {
            let g = f.to_geo(Point::new(x, y));
            let _ = write!(out, ",{:.8},{:.8}", g.lat, g.lon);
        }
        out.push('\n');
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    fn parse(text: &str) -> (Vec<String>, Vec<Vec<f64>>) {
        let mut lines = text.lines();
        let header = lines.next().unwrap().split(',').map(String::from).collect();
        (
            header,
            lines
                .map(|l| l.split(',').map(|f| f.parse().unwrap()).collect())
                .collect(),
        )
    }

    #[test]
    fn csv_parses_back_with_and_without_geo_columns() {
        let row = |t, x, y, psi, u| TrajectorySample {
            t,
            x,
            y,
            psi,
            u,
            speed_height: None,
        };
        let rows = [row(0.0, 1.0, 2.0, 0.5, -0.1), row(0.5, 3.0, 4.0, 0.6, 0.0)];
        let (h, r) = parse(&trajectory_csv(&rows, None, false));
        assert_eq!(h, ["t", "x", "y", "psi", "u"]);
        assert_eq!(
            r,
            vec![rows[0].to_array().to_vec(), rows[1].to_array().to_vec()]
        );
        let (h, r) = parse(&trajectory_csv(
            &rows,
            Some(GeoOrigin::new(60.0, 25.0)),
            false,
        ));
        assert_eq!(h, ["t", "x", "y", "psi", "u", "lat", "lon"]);
        assert!(r.iter().all(|row| row.len() == 7));
        assert!(
            (r[0][5] - 60.0).abs() < 1e-4 && (r[0][6] - 25.0).abs() < 1e-4 && r[1][5] > r[0][5]
        );
    }

    #[test]
    fn the_height_column_carries_each_row_height_before_the_geo_columns() {
        let row = |t: f64, h: f64| TrajectorySample {
            t,
            x: 2.0 * t,
            speed_height: Some(crate::uav::flight::SpeedHeight { v: 2.0, h }),
            ..TrajectorySample::default()
        };
        let rows = [row(0.0, 10.0), row(1.0, 12.25)];
        let (h, r) = parse(&trajectory_csv(&rows, None, true));
        assert_eq!(h, ["t", "x", "y", "psi", "u", "h"]);
        assert_eq!((r[0][5], r[1][5]), (10.0, 12.25));
        let (h, r) = parse(&trajectory_csv(
            &rows,
            Some(GeoOrigin::new(60.0, 25.0)),
            true,
        ));
        assert_eq!(h, ["t", "x", "y", "psi", "u", "h", "lat", "lon"]);
        assert_eq!(r[1][5], 12.25);
        assert!((r[1][6] - 60.0).abs() < 1e-3);
    }
}
