//! Axis-aligned rectangles: the paper's obstacles ("objects approximated as cuboids", §4).

use crate::geometry::point::Point;
use serde::Serialize;

/// A closed axis-aligned rectangle `[x0, x1] x [y0, y1]`.
///
/// Invariant: `x0 <= x1` and `y0 <= y1` (constructors keep it).
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct Rect {
    /// West edge.
    pub x0: f64,
    /// South edge.
    pub y0: f64,
    /// East edge.
    pub x1: f64,
    /// North edge.
    pub y1: f64,
}

impl Rect {
    /// The rectangle with corner `(x, y)`, width `w` and height `h` (both `>= 0`).
    pub fn from_origin_size(x: f64, y: f64, w: f64, h: f64) -> Self {
        Rect {
            x0: x,
            y0: y,
            x1: x + w.max(0.0),
            y1: y + h.max(0.0),
        }
    }

    /// The smallest rectangle holding both points.
    pub fn from_points(a: Point, b: Point) -> Self {
        Rect {
            x0: a.x.min(b.x),
            y0: a.y.min(b.y),
            x1: a.x.max(b.x),
            y1: a.y.max(b.y),
        }
    }

    /// The smallest rectangle holding all the points (`None` for no points).
    pub fn bounding(points: &[Point]) -> Option<Self> {
        let first = *points.first()?;
        Some(
            points
                .iter()
                .fold(Rect::from_points(first, first), |r, &p| r.union_point(p)),
        )
    }

    /// This rectangle grown to hold `p`.
    pub fn union_point(self, p: Point) -> Self {
        Rect {
            x0: self.x0.min(p.x),
            y0: self.y0.min(p.y),
            x1: self.x1.max(p.x),
            y1: self.y1.max(p.y),
        }
    }

    /// This rectangle grown by `d` on every side.
    pub fn inflate(self, d: f64) -> Self {
        Rect {
            x0: self.x0 - d,
            y0: self.y0 - d,
            x1: self.x1 + d,
            y1: self.y1 + d,
        }
    }

    /// The part of this rectangle inside `other` (`None` when they do not overlap).
    pub fn intersection(self, other: Rect) -> Option<Self> {
        let r = Rect {
            x0: self.x0.max(other.x0),
            y0: self.y0.max(other.y0),
            x1: self.x1.min(other.x1),
            y1: self.y1.min(other.y1),
        };
        (r.x0 <= r.x1 && r.y0 <= r.y1).then_some(r)
    }

    /// Width.
    pub fn width(self) -> f64 {
        self.x1 - self.x0
    }

    /// Height.
    pub fn height(self) -> f64 {
        self.y1 - self.y0
    }

    /// Area.
    pub fn area(self) -> f64 {
        self.width() * self.height()
    }

    /// The closed rectangle holds `p` (edges and corners included).
    pub fn contains(self, p: Point) -> bool {
        p.x >= self.x0 && p.x <= self.x1 && p.y >= self.y0 && p.y <= self.y1
    }

    /// `p` lies within distance `c >= 0` of the closed rectangle (inside it when `c` is 0).
    pub fn within(self, p: Point, c: f64) -> bool {
        if c == 0.0 {
            return self.contains(p);
        }
        // `distance_to_point(p) <= c`, squared (no root on the most frequent query).
        let dx = (self.x0 - p.x).max(p.x - self.x1).max(0.0);
        let dy = (self.y0 - p.y).max(p.y - self.y1).max(0.0);
        dx <= c && dy <= c && dx * dx + dy * dy <= c * c
    }

    /// Distance from `p` to the rectangle (0 inside).
    pub fn distance_to_point(self, p: Point) -> f64 {
        let dx = (self.x0 - p.x).max(p.x - self.x1).max(0.0);
        let dy = (self.y0 - p.y).max(p.y - self.y1).max(0.0);
        (dx * dx + dy * dy).sqrt()
    }

    /// Distance between two rectangles (0 when they touch or overlap).
    pub fn distance_to_rect(self, o: Rect) -> f64 {
        let dx = (self.x0 - o.x1).max(o.x0 - self.x1).max(0.0);
        let dy = (self.y0 - o.y1).max(o.y0 - self.y1).max(0.0);
        (dx * dx + dy * dy).sqrt()
    }

    /// The closed segment `a b` meets the closed rectangle (Liang–Barsky clipping).
    pub fn intersects_segment(self, a: Point, b: Point) -> bool {
        self.clip_segment(a, b).is_some()
    }

    /// The parameters `[t0, t1]` (within `[0, 1]`) of the part of the segment `a + t (b - a)`
    /// inside the closed rectangle, or `None` when they do not meet (Liang–Barsky clipping).
    pub fn clip_segment(self, a: Point, b: Point) -> Option<(f64, f64)> {
        let d = b - a;
        let mut t0 = 0.0_f64;
        let mut t1 = 1.0_f64;
        for (p, q) in [
            (-d.x, a.x - self.x0),
            (d.x, self.x1 - a.x),
            (-d.y, a.y - self.y0),
            (d.y, self.y1 - a.y),
        ] {
            if p == 0.0 {
                if q < 0.0 {
                    return None;
                }
            } else {
                let r = q / p;
                if p < 0.0 {
                    t0 = t0.max(r);
                } else {
                    t1 = t1.min(r);
                }
                if t0 > t1 {
                    return None;
                }
            }
        }
        Some((t0, t1))
    }

    /// Distance from the segment `a b` to the rectangle (0 when they meet).
    pub fn distance_to_segment(self, a: Point, b: Point) -> f64 {
        if self.intersects_segment(a, b) {
            return 0.0;
        }
        // Disjoint convex sets: the closest pair has a segment end or a rectangle corner in it.
        let ends = self.distance_to_point(a).min(self.distance_to_point(b));
        self.corners()
            .iter()
            .fold(ends, |m, &c| m.min(c.distance_to_segment(a, b)))
    }

    /// The closed segment `a b` comes within `c >= 0` of the rectangle
    /// (`distance_to_segment(a, b) <= c`, without a root): it meets the rectangle grown by `c`
    /// along one axis or the other, or passes within `c` of a corner (the rounded corners of
    /// the rectangle grown by `c` in every direction).
    pub fn segment_within(self, a: Point, b: Point, c: f64) -> bool {
        if !self.inflate(c).intersects_segment(a, b) {
            return false;
        }
        let wide = Rect {
            x0: self.x0 - c,
            x1: self.x1 + c,
            ..self
        };
        let tall = Rect {
            y0: self.y0 - c,
            y1: self.y1 + c,
            ..self
        };
        if wide.intersects_segment(a, b) || tall.intersects_segment(a, b) {
            return true;
        }
        let c2 = c * c;
        self.corners()
            .iter()
            .any(|&p| p.distance_squared_to_segment(a, b) <= c2)
    }

    /// The four corners, counter-clockwise from south-west.
    pub fn corners(self) -> [Point; 4] {
        [
            Point::new(self.x0, self.y0),
            Point::new(self.x1, self.y0),
            Point::new(self.x1, self.y1),
            Point::new(self.x0, self.y1),
        ]
    }

    /// The centre.
    pub fn center(self) -> Point {
        Point::new(0.5 * (self.x0 + self.x1), 0.5 * (self.y0 + self.y1))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::geometry::point::Vec2;
    use rand::{RngExt, SeedableRng};
    use rand_chacha::ChaCha8Rng;

    fn unit() -> Rect {
        Rect::from_origin_size(0.0, 0.0, 1.0, 1.0)
    }

    #[test]
    fn closed_rectangle_holds_its_edges_and_corners() {
        let r = unit();
        assert!(r.contains(Point::new(1.0, 1.0)));
        assert!(r.contains(Point::new(0.0, 0.5)));
        assert!(!r.contains(Point::new(1.0 + 1e-12, 0.5)));
    }

    #[test]
    fn point_distance_to_a_corner_is_diagonal() {
        assert!((unit().distance_to_point(Point::new(4.0, 5.0)) - 5.0).abs() < 1e-12);
        assert_eq!(unit().distance_to_point(Point::new(0.5, 0.5)), 0.0);
    }

    #[test]
    fn segment_through_a_corner_touches() {
        let r = unit();
        assert!(r.intersects_segment(Point::new(2.0, 0.0), Point::new(0.0, 2.0)));
        assert!(!r.intersects_segment(Point::new(2.1, 0.0), Point::new(0.0, 2.1)));
        // Grazing the top edge exactly counts, one ulp above does not.
        assert!(r.intersects_segment(Point::new(-1.0, 1.0), Point::new(3.0, 1.0)));
        assert!(!r.intersects_segment(Point::new(-1.0, 1.0 + 1e-12), Point::new(3.0, 1.0 + 1e-12)));
    }

    #[test]
    fn segment_inside_counts_and_degenerate_segment_is_a_point() {
        let r = unit();
        assert!(r.intersects_segment(Point::new(0.2, 0.2), Point::new(0.3, 0.4)));
        assert!(r.intersects_segment(Point::new(0.5, 0.5), Point::new(0.5, 0.5)));
        assert!(!r.intersects_segment(Point::new(1.5, 0.5), Point::new(1.5, 0.5)));
    }

    #[test]
    fn segment_distance_past_a_corner() {
        // The segment x + y = 3 passes sqrt(2)/2 from the corner (1, 1).
        let d = unit().distance_to_segment(Point::new(3.0, 0.0), Point::new(0.0, 3.0));
        assert!((d - 0.5_f64.sqrt()).abs() < 1e-12, "{d}");
    }

    #[test]
    fn segment_within_a_clearance_agrees_with_the_distance() {
        // Segments all round a rectangle, many grazing its rounded corners.
        let r = Rect::from_origin_size(2.0, 1.0, 3.0, 1.5);
        let mut rng = ChaCha8Rng::seed_from_u64(5);
        let mut next = || rng.random_range(0.0..1.0);
        let (mut near, mut far) = (0, 0);
        for _ in 0..20_000 {
            let a = Point::new(next() * 9.0 - 1.0, next() * 6.0 - 2.0);
            let b = Point::new(next() * 9.0 - 1.0, next() * 6.0 - 2.0);
            let c = next() * 1.5;
            let d = r.distance_to_segment(a, b);
            if (d - c).abs() < 1e-9 {
                continue;
            }
            assert_eq!(r.segment_within(a, b, c), d <= c, "{a:?} {b:?} {c}: {d}");
            if d <= c { near += 1 } else { far += 1 }
        }
        assert!(near > 5_000 && far > 2_000, "{near} {far}");
        // A segment that passes a corner diagonally, just outside and just inside.
        let corner = Point::new(5.0, 2.5);
        let (a, b) = (
            corner + Vec2::new(-1.0, 1.0 + 0.72),
            corner + Vec2::new(1.0 + 0.72, -1.0),
        );
        // Its distance to the corner is 0.72 / sqrt(2) = 0.5091...
        assert!(r.segment_within(a, b, 0.51));
        assert!(!r.segment_within(a, b, 0.509));
    }

    #[test]
    fn rect_distance_and_intersection() {
        let a = unit();
        let b = Rect::from_origin_size(4.0, 5.0, 1.0, 1.0);
        assert!((a.distance_to_rect(b) - 5.0).abs() < 1e-12);
        assert!(a.intersection(b).is_none());
        let c = Rect::from_origin_size(0.5, 0.5, 2.0, 2.0);
        assert_eq!(
            a.intersection(c),
            Some(Rect {
                x0: 0.5,
                y0: 0.5,
                x1: 1.0,
                y1: 1.0
            })
        );
    }
}
