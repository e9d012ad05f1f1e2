//! The map, its obstacles and a path as an SVG picture (metres as user units, north up).

use crate::geometry::point::Point;
use crate::world::map::Map;
use std::fmt::Write;

/// An SVG document of the map: background image, obstacles (darker when they block the
/// flight altitude), start, goal, the path, and the attribution line.
pub fn map_svg(map: &Map, path: Option<&[Point]>) -> String {
    let (w, h) = (map.width, map.height);
    let flip = |y: f64| h - y;
    let mut s = String::new();
    let _ = writeln!(
        s,
        r#"<svg xmlns="http://www.w3.org/2000/svg" viewBox="0 0 {w} {h}" width="{w}" height="{h}">"#
    );
    let _ = writeln!(
        s,
        r##"<rect class="area" x="0" y="0" width="{w}" height="{h}" fill="#f4f4f0"/>"##
    );
    if let Some(b) = &map.background {
        let _ = writeln!(
            s,
            r#"<image class="background" href="{}" x="{}" y="{}" width="{}" height="{}" preserveAspectRatio="none"/>"#,
            escape(&b.image),
            b.x,
            flip(b.y + b.height),
            b.width,
            b.height
        );
    }
    let altitude = map.altitude.unwrap_or(0.0);
    for o in &map.obstacles {
        let blocks = o.height.is_none_or(|hh| hh >= altitude);
        let (fill, opacity) = if blocks {
            ("#c0392b", 0.55)
        } else {
            ("#e8a33d", 0.35)
        };
        let _ = write!(
            s,
            r##"<rect class="obstacle" x="{}" y="{}" width="{}" height="{}" fill="{fill}" fill-opacity="{opacity}" stroke="#7b1d12" stroke-width="0.3">"##,
            o.x,
            flip(o.y + o.h),
            o.w,
            o.h
        );
        if let Some(l) = &o.label {
            let _ = write!(s, "<title>{}</title>", escape(l));
        }
        s.push_str("</rect>\n");
    }
    if let Some(p) = path {
        let pts: Vec<String> = p
            .iter()
            .map(|q| format!("{:.3},{:.3}", q.x, flip(q.y)))
            .collect();
        let _ = writeln!(
            s,
            r##"<polyline class="path" points="{}" fill="none" stroke="#1f5fd1" stroke-width="1"/>"##,
            pts.join(" ")
        );
    }
    let r = 0.01 * w.max(h);
    for (class, p, colour) in [
        ("start", map.start, "#1e9e4a"),
        ("goal", map.goal, "#b0166e"),
    ] {
        let _ = writeln!(
            s,
            r#"<circle class="{class}" cx="{}" cy="{}" r="{r}" fill="{colour}"/>"#,
            p.x,
            flip(p.y)
        );
    }
    if let Some(a) = &map.attribution {
        let _ = writeln!(
            s,
            r#"<text class="attribution" x="{}" y="{}" font-size="{}" fill="white" stroke="black" stroke-width="0.3" paint-order="stroke">{}</text>"#,
            r,
            h - r,
            2.0 * r,
            escape(a)
        );
    }
    s.push_str("</svg>\n");
    s
}

fn escape(text: &str) -> String {
    // XML 1.0 allows no control characters but tab, line feed and carriage return.
    text.replace(
        |c: char| c.is_control() && !matches!(c, '\t' | '\n' | '\r'),
        "\u{fffd}",
    )
    .replace('&', "&amp;")
    .replace('<', "&lt;")
    .replace('>', "&gt;")
    .replace('"', "&quot;")
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::world::map::Obstacle;

    #[test]
    fn svg_parses_back_with_the_obstacles_and_path_in_place() {
        let mut map = Map::new(100.0, 50.0, Point::new(5.0, 5.0), Point::new(95.0, 45.0));
        map.obstacles.push(Obstacle {
            label: Some("A & B".into()),
            ..Obstacle::new(10.0, 20.0, 30.0, 10.0)
        });
        map.attribution = Some("© OpenStreetMap contributors".into());
        let path = [
            Point::new(5.0, 5.0),
            Point::new(50.0, 40.0),
            Point::new(95.0, 45.0),
        ];
        let text = map_svg(&map, Some(&path));
        let doc = roxmltree::Document::parse(&text).expect("well-formed XML");
        let root = doc.root_element();
        assert_eq!(root.attribute("viewBox"), Some("0 0 100 50"));
        let rect = root
            .descendants()
            .find(|n| n.attribute("class") == Some("obstacle"))
            .unwrap();
        // North up: the obstacle's top edge y = 30 is at 50 - 30 = 20 from the top.
        assert_eq!(
            (
                rect.attribute("x"),
                rect.attribute("y"),
                rect.attribute("width")
            ),
            (Some("10"), Some("20"), Some("30"))
        );
        assert_eq!(
            rect.first_element_child().and_then(|t| t.text()),
            Some("A & B")
        );
        let line = root
            .descendants()
            .find(|n| n.attribute("class") == Some("path"))
            .unwrap();
        let pts: Vec<(f64, f64)> = line
            .attribute("points")
            .unwrap()
            .split(' ')
            .map(|p| {
                let (x, y) = p.split_once(',').unwrap();
                (x.parse().unwrap(), y.parse().unwrap())
            })
            .collect();
        assert_eq!(pts, vec![(5.0, 45.0), (50.0, 10.0), (95.0, 5.0)]);
        let credit = root
            .descendants()
            .find(|n| n.attribute("class") == Some("attribution"))
            .unwrap();
        assert_eq!(credit.text(), Some("© OpenStreetMap contributors"));
    }
}
