//! A flown trajectory as CSV: rows `t, x, y, psi, u`, plus `lat, lon` when geo-referenced.
//!
//! The exporter takes the samples [`crate::fly`] writes (time s, position m, heading rad from
//! east counter-clockwise, turn rate rad/s).

use crate::geometry::point::Point;
use crate::io::geo::LocalFrame;
use crate::uav::flight::TrajectorySample;
use crate::world::map::GeoOrigin;
use std::fmt::Write;

/// The CSV text: a header, then one line per row.
pub fn trajectory_csv(rows: &[TrajectorySample], origin: Option<GeoOrigin>) -> String {
    let frame = origin.map(LocalFrame::new);
    let mut out = String::from(if frame.is_some() {
        "t,x,y,psi,u,lat,lon\n"
    } else {
        "t,x,y,psi,u\n"
    });
    for &TrajectorySample {
        t, x, y, psi, u, ..
    } in rows
    {
        let _ = write!(out, "{t:.3},{x:.3},{y:.3},{psi:.6},{u:.6}");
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
        let (h, r) = parse(&trajectory_csv(&rows, None));
        assert_eq!(h, ["t", "x", "y", "psi", "u"]);
        assert_eq!(
            r,
            vec![rows[0].to_array().to_vec(), rows[1].to_array().to_vec()]
        );
        let (h, r) = parse(&trajectory_csv(&rows, Some(GeoOrigin::new(60.0, 25.0))));
        assert_eq!(h, ["t", "x", "y", "psi", "u", "lat", "lon"]);
        assert!(r.iter().all(|row| row.len() == 7));
        assert!(
            (r[0][5] - 60.0).abs() < 1e-4 && (r[0][6] - 25.0).abs() < 1e-4 && r[1][5] > r[0][5]
        );
    }
}
