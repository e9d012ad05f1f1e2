//! The outline of a union of touching rectangles: one clockwise polygon with its holes filled,
//! never inside the rectangles (building cells become one building footprint).

use crate::geometry::point::Point;
use crate::geometry::rect::Rect;
use std::collections::{HashMap, VecDeque};

/// The clockwise outline (interior on the right, `+y` north) of the union of `rects`, each
/// grown by `grow` so that rectangles that touch join; holes are filled. `rects` must form
/// one connected group once grown, else the outline is that of the group of the first one.
pub fn union_outline(rects: &[Rect], grow: f64) -> Vec<Point> {
    let grown: Vec<Rect> = rects.iter().map(|r| r.inflate(grow)).collect();
    let xs = edges(grown.iter().flat_map(|r| [r.x0, r.x1]));
    let ys = edges(grown.iter().flat_map(|r| [r.y0, r.y1]));
    let grid = Cells::covered(&grown, &xs, &ys).filled();
    let loop_ = grid.trace();
    let points: Vec<Point> = loop_
        .iter()
        .map(|&(i, j)| Point::new(xs[i], ys[j]))
        .collect();
    without_collinear(points)
}

fn edges(values: impl Iterator<Item = f64>) -> Vec<f64> {
    let mut v: Vec<f64> = values.collect();
    v.sort_by(f64::total_cmp);
    v.dedup();
    v
}

/// Which cells of the compressed grid `xs x ys` are covered.
struct Cells {
    nx: usize,
    ny: usize,
    on: Vec<bool>,
}

impl Cells {
    fn covered(rects: &[Rect], xs: &[f64], ys: &[f64]) -> Cells {
        let (nx, ny) = (xs.len() - 1, ys.len() - 1);
        let mut on = vec![false; nx * ny];
        let index = |v: &[f64], x: f64| v.partition_point(|&e| e < x);
        for r in rects {
            for j in index(ys, r.y0)..index(ys, r.y1) {
                for i in index(xs, r.x0)..index(xs, r.x1) {
                    on[j * nx + i] = true;
                }
            }
        }
        Cells { nx, ny, on }
    }

    fn get(&self, i: isize, j: isize) -> bool {
        i >= 0
            && j >= 0
            && (i as usize) < self.nx
            && (j as usize) < self.ny
            && self.on[j as usize * self.nx + i as usize]
    }

    /// Covers every uncovered cell that a 4-connected walk cannot reach from outside.
    fn filled(mut self) -> Cells {
        let (w, h) = (self.nx + 2, self.ny + 2); // a ring of outside cells around the grid
        let mut outside = vec![false; w * h];
        let mut queue = VecDeque::from([(0usize, 0usize)]);
        outside[0] = true;
        while let Some((i, j)) = queue.pop_front() {
            for (di, dj) in [(1isize, 0isize), (-1, 0), (0, 1), (0, -1)] {
                let (a, b) = (i as isize + di, j as isize + dj);
                if a < 0 || b < 0 || a >= w as isize || b >= h as isize {
                    continue;
                }
                let (a, b) = (a as usize, b as usize);
                if !outside[b * w + a] && !self.get(a as isize - 1, b as isize - 1) {
                    outside[b * w + a] = true;
                    queue.push_back((a, b));
                }
            }
        }
        for j in 0..self.ny {
            for i in 0..self.nx {
                if !outside[(j + 1) * w + i + 1] {
                    self.on[j * self.nx + i] = true;
                }
            }
        }
        self
    }

    /// The boundary as grid vertices `(i, j)`, clockwise, starting at the lowest-left one.
    fn trace(&self) -> Vec<(usize, usize)> {
        let mut next: HashMap<(usize, usize), (usize, usize)> = HashMap::new();
        for j in 0..self.ny {
            for i in 0..self.nx {
                if !self.get(i as isize, j as isize) {
                    continue;
                }
                let (ii, jj) = (i as isize, j as isize);
                // Interior on the right: bottom edges run west, top east, left north, right south.
                if !self.get(ii, jj - 1) {
                    next.insert((i + 1, j), (i, j));
                }
                if !self.get(ii, jj + 1) {
                    next.insert((i, j + 1), (i + 1, j + 1));
                }
                if !self.get(ii - 1, jj) {
                    next.insert((i, j), (i, j + 1));
                }
                if !self.get(ii + 1, jj) {
                    next.insert((i + 1, j + 1), (i + 1, j));
                }
            }
        }
        let Some(&start) = next.keys().min_by_key(|&&(i, j)| (j, i)) else {
            return Vec::new();
        };
        let mut out = vec![start];
        let mut at = next[&start];
        while at != start && out.len() <= next.len() {
            out.push(at);
            at = next[&at];
        }
        out
    }
}

/// Drops vertices where the outline runs straight on.
fn without_collinear(points: Vec<Point>) -> Vec<Point> {
    let n = points.len();
    (0..n)
        .filter(|&i| {
            let (p, q, r) = (points[(i + n - 1) % n], points[i], points[(i + 1) % n]);
            (q - p).cross(r - q) != 0.0
        })
        .map(|i| points[i])
        .collect()
}

/// Twice the signed area: negative for clockwise polygons (`+y` north).
pub fn signed_area2(poly: &[Point]) -> f64 {
    let n = poly.len();
    (0..n)
        .map(|i| {
            let (a, b) = (poly[i], poly[(i + 1) % n]);
            a.x * b.y - b.x * a.y
        })
        .sum()
}

/// The point lies inside or on the polygon (crossing number, boundary counted as inside).
pub fn contains(poly: &[Point], p: Point) -> bool {
    let n = poly.len();
    let mut inside = false;
    for i in 0..n {
        let (a, b) = (poly[i], poly[(i + 1) % n]);
        if p.distance_to_segment(a, b) <= 1e-9 {
            return true;
        }
        if (a.y > p.y) != (b.y > p.y) && p.x < a.x + (p.y - a.y) / (b.y - a.y) * (b.x - a.x) {
            inside = !inside;
        }
    }
    inside
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn touching_cells_become_one_clockwise_l_with_its_courtyard_filled() {
        // A ring of eight 10 m cells around an empty one, and one more to the east.
        let mut cells = Vec::new();
        for (i, j) in [
            (0, 0),
            (1, 0),
            (2, 0),
            (0, 1),
            (2, 1),
            (0, 2),
            (1, 2),
            (2, 2),
            (3, 0),
        ] {
            cells.push(Rect::from_origin_size(
                10.0 * f64::from(i),
                10.0 * f64::from(j),
                10.0,
                10.0,
            ));
        }
        let o = union_outline(&cells, 0.0);
        assert_eq!(o.len(), 6, "{o:?}");
        assert!(signed_area2(&o) < 0.0);
        assert!((signed_area2(&o).abs() / 2.0 - 1000.0).abs() < 1e-9);
        assert!(
            contains(&o, Point::new(15.0, 15.0)),
            "the courtyard is filled"
        );
        for c in &cells {
            assert!(c.corners().iter().all(|&p| contains(&o, p)));
        }
    }

    #[test]
    fn the_grown_outline_holds_every_rectangle() {
        let cells = [
            Rect::from_origin_size(0.0, 0.0, 10.0, 5.0),
            Rect::from_origin_size(10.0, 2.0, 4.0, 9.0),
        ];
        let o = union_outline(&cells, 0.005);
        assert_eq!(o.len(), 8);
        assert!(signed_area2(&o) < 0.0);
        for c in &cells {
            assert!(c.inflate(0.004).corners().iter().all(|&p| contains(&o, p)));
        }
        assert!(!contains(&o, Point::new(12.0, 0.0)));
    }
}
