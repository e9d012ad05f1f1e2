//! Outward simplification of clockwise polygons: each step removes one vertex and only ever
//! adds area (a dent filled, or two convex corners cut by extending their neighbours' edges),
//! never where the added triangle would come within `keep_out` of a flown line. The cheapest
//! step (least area added) across all polygons goes first, until the vertex budget is met.

use crate::geometry::point::Point;
use std::cmp::Ordering;
use std::collections::BinaryHeap;

/// Where the simplified polygons must stay away from, and how far they may grow.
pub struct Limits<'a> {
    /// Segments the vehicle flies: no added area comes within `keep_out` of them.
    pub lines: &'a [(Point, Point)],
    /// Metres.
    pub keep_out: f64,
    /// Largest distance a new vertex may stand off the edge it replaces, metres.
    pub max_growth: f64,
}

/// One polygon as a ring of live vertices.
struct Ring {
    pts: Vec<Point>,
    prev: Vec<usize>,
    next: Vec<usize>,
    alive: Vec<bool>,
    version: Vec<u32>,
    count: usize,
}

/// A step: `Fill` removes vertex `v` (a dent); `Cut` replaces `v` and its successor by `x`.
#[derive(Clone, Copy)]
enum Step {
    Fill,
    Cut(Point),
}

struct Candidate {
    cost: f64,
    poly: usize,
    v: usize,
    version: u32,
    step: Step,
}

impl PartialEq for Candidate {
    fn eq(&self, o: &Self) -> bool {
        self.cmp(o) == Ordering::Equal
    }
}
impl Eq for Candidate {}
impl PartialOrd for Candidate {
    fn partial_cmp(&self, o: &Self) -> Option<Ordering> {
        Some(self.cmp(o))
    }
}
impl Ord for Candidate {
    fn cmp(&self, o: &Self) -> Ordering {
        // A max-heap popping the least cost, ties by polygon and vertex for determinism.
        o.cost
            .total_cmp(&self.cost)
            .then(o.poly.cmp(&self.poly))
            .then(o.v.cmp(&self.v))
    }
}

/// Simplifies `polys` (clockwise) until they hold at most `budget` vertices in all, or no
/// step is left; returns them, each still clockwise and holding its input.
pub fn simplify(polys: &[Vec<Point>], budget: usize, limits: &Limits) -> Vec<Vec<Point>> {
    let mut rings: Vec<Ring> = polys.iter().map(|p| Ring::new(p)).collect();
    let mut total: usize = rings.iter().map(|r| r.count).sum();
    let mut heap = BinaryHeap::new();
    for (pi, r) in rings.iter().enumerate() {
        for v in 0..r.pts.len() {
            heap.extend(r.candidate(pi, v, limits));
        }
    }
    while total > budget {
        let Some(c) = heap.pop() else { break };
        let r = &mut rings[c.poly];
        if !r.alive[c.v] || r.version[c.v] != c.version || r.count <= 3 || !r.valid(c.v, c.step) {
            continue;
        }
        let touched = r.apply(c.v, c.step);
        total -= 1;
        for v in touched {
            heap.extend(r.candidate(c.poly, v, limits));
        }
    }
    rings.iter().map(Ring::points).collect()
}

impl Ring {
    fn new(p: &[Point]) -> Ring {
        let n = p.len();
        Ring {
            pts: p.to_vec(),
            prev: (0..n).map(|i| (i + n - 1) % n).collect(),
            next: (0..n).map(|i| (i + 1) % n).collect(),
            alive: vec![true; n],
            version: vec![0; n],
            count: n,
        }
    }

    fn points(&self) -> Vec<Point> {
        let Some(start) = self.alive.iter().position(|&a| a) else {
            return Vec::new();
        };
        let mut out = vec![self.pts[start]];
        let mut v = self.next[start];
        while v != start {
            out.push(self.pts[v]);
            v = self.next[v];
        }
        out
    }

    /// The cheapest step at `v` that adds area only where the limits allow.
    fn candidate(&self, poly: usize, v: usize, limits: &Limits) -> Option<Candidate> {
        if !self.alive[v] || self.count <= 3 {
            return None;
        }
        let (p, n) = (self.prev[v], self.next[v]);
        let (a, b, c) = (self.pts[p], self.pts[v], self.pts[n]);
        let turn = (b - a).cross(c - b);
        let (tri, step) = if turn >= 0.0 {
            // A left turn on a clockwise ring is a dent: fill it.
            ([a, b, c], Step::Fill)
        } else {
            // Two right turns in a row: cut the corner pair (v, n) at x.
            let nn = self.next[n];
            let d = self.pts[nn];
            if (c - b).cross(d - c) >= 0.0 {
                return None;
            }
            let x = line_meet(a, b, d, c)?;
            if x.distance_to_segment(b, c) > limits.max_growth {
                return None;
            }
            ([b, x, c], Step::Cut(x))
        };
        if !clear_of(&tri, limits) {
            return None;
        }
        let cost = 0.5 * ((tri[1] - tri[0]).cross(tri[2] - tri[0])).abs();
        Some(Candidate {
            cost,
            poly,
            v,
            version: self.version[v],
            step,
        })
    }

    /// The step keeps the ring simple: no other vertex in the added triangle and, for a cut,
    /// no edge across its two new sides.
    fn valid(&self, v: usize, step: Step) -> bool {
        let (p, n) = (self.prev[v], self.next[v]);
        let (a, b, c) = (self.pts[p], self.pts[v], self.pts[n]);
        match step {
            Step::Fill => self.none_inside(&[a, b, c], &[p, v, n]),
            Step::Cut(x) => {
                let nn = self.next[n];
                self.none_inside(&[b, x, c], &[p, v, n, nn])
                    && self.no_edge_crosses(b, x, &[p, v])
                    && self.no_edge_crosses(x, c, &[n, nn])
            }
        }
    }

    fn live(&self) -> impl Iterator<Item = usize> + '_ {
        (0..self.pts.len()).filter(|&i| self.alive[i])
    }

    fn none_inside(&self, tri: &[Point; 3], skip: &[usize]) -> bool {
        self.live()
            .filter(|i| !skip.contains(i))
            .all(|i| !in_triangle(tri, self.pts[i]))
    }

    fn no_edge_crosses(&self, a: Point, b: Point, skip: &[usize]) -> bool {
        self.live()
            .filter(|i| !skip.contains(i) && !skip.contains(&self.next[*i]))
            .all(|i| !segments_touch(a, b, self.pts[i], self.pts[self.next[i]]))
    }

    /// Applies the step; returns the vertices whose candidates changed.
    fn apply(&mut self, v: usize, step: Step) -> Vec<usize> {
        let (p, n) = (self.prev[v], self.next[v]);
        let keep = match step {
            Step::Fill => {
                self.unlink(v);
                vec![p, n]
            }
            Step::Cut(x) => {
                self.pts[v] = x;
                self.unlink(n);
                vec![v]
            }
        };
        let mut touched = Vec::new();
        for k in keep {
            touched.extend([self.prev[self.prev[k]], self.prev[k], k, self.next[k]]);
        }
        touched.sort_unstable();
        touched.dedup();
        for &t in &touched {
            self.version[t] += 1;
        }
        touched
    }

    fn unlink(&mut self, v: usize) {
        let (p, n) = (self.prev[v], self.next[v]);
        self.next[p] = n;
        self.prev[n] = p;
        self.alive[v] = false;
        self.count -= 1;
    }
}

/// Where the line through `a`, `b` (beyond `b`) meets the line through `d`, `c` (beyond `c`).
fn line_meet(a: Point, b: Point, d: Point, c: Point) -> Option<Point> {
    let (u, w) = (b - a, c - d);
    let den = u.cross(w);
    if den.abs() <= 1e-12 * u.length() * w.length() {
        return None;
    }
    let s = (d - a).cross(w) / den;
    let t = (d - a).cross(u) / den;
    (s > 1.0 && t > 1.0).then(|| a + u * s)
}

/// The closed triangle holds `p` (a degenerate one: `p` is on its longest side).
fn in_triangle(t: &[Point; 3], p: Point) -> bool {
    if (t[1] - t[0]).cross(t[2] - t[0]) == 0.0 {
        let sides = [(t[0], t[1]), (t[1], t[2]), (t[2], t[0])];
        return sides
            .iter()
            .any(|&(a, b)| p.distance_to_segment(a, b) == 0.0);
    }
    let s = |a: Point, b: Point| (b - a).cross(p - a);
    let (d1, d2, d3) = (s(t[0], t[1]), s(t[1], t[2]), s(t[2], t[0]));
    let neg = d1 < 0.0 || d2 < 0.0 || d3 < 0.0;
    let pos = d1 > 0.0 || d2 > 0.0 || d3 > 0.0;
    !(neg && pos)
}

/// The closed segments meet.
fn segments_touch(a: Point, b: Point, c: Point, d: Point) -> bool {
    segment_distance(a, b, c, d) <= 1e-9
}

fn segment_distance(a: Point, b: Point, c: Point, d: Point) -> f64 {
    let side = |p: Point, q: Point, r: Point| (q - p).cross(r - p);
    let (d1, d2) = (side(a, b, c), side(a, b, d));
    let (d3, d4) = (side(c, d, a), side(c, d, b));
    if ((d1 > 0.0 && d2 < 0.0) || (d1 < 0.0 && d2 > 0.0))
        && ((d3 > 0.0 && d4 < 0.0) || (d3 < 0.0 && d4 > 0.0))
    {
        return 0.0;
    }
    a.distance_to_segment(c, d)
        .min(b.distance_to_segment(c, d))
        .min(c.distance_to_segment(a, b))
        .min(d.distance_to_segment(a, b))
}

/// The closed triangle stays more than `keep_out` from every line.
fn clear_of(tri: &[Point; 3], limits: &Limits) -> bool {
    let k = limits.keep_out;
    let (lo_x, hi_x) = (
        tri.iter().map(|p| p.x).fold(f64::INFINITY, f64::min) - k,
        tri.iter().map(|p| p.x).fold(f64::NEG_INFINITY, f64::max) + k,
    );
    let (lo_y, hi_y) = (
        tri.iter().map(|p| p.y).fold(f64::INFINITY, f64::min) - k,
        tri.iter().map(|p| p.y).fold(f64::NEG_INFINITY, f64::max) + k,
    );
    limits.lines.iter().all(|&(a, b)| {
        if a.x.max(b.x) < lo_x || a.x.min(b.x) > hi_x || a.y.max(b.y) < lo_y || a.y.min(b.y) > hi_y
        {
            return true;
        }
        if in_triangle(tri, a) || in_triangle(tri, b) {
            return false;
        }
        (0..3).all(|i| segment_distance(tri[i], tri[(i + 1) % 3], a, b) > k)
    })
}

/// The distance from a polygon (its boundary and inside) to a segment.
pub fn polygon_segment_distance(poly: &[Point], a: Point, b: Point) -> f64 {
    if super::outline::contains(poly, a) || super::outline::contains(poly, b) {
        return 0.0;
    }
    let n = poly.len();
    (0..n)
        .map(|i| segment_distance(poly[i], poly[(i + 1) % n], a, b))
        .fold(f64::INFINITY, f64::min)
}

#[cfg(test)]
mod tests {
    use super::super::outline::{contains, signed_area2};
    use super::*;

    /// A clockwise staircase of `steps` 1 m steps from (0, 0) up to (steps, steps).
    fn staircase(steps: usize) -> Vec<Point> {
        let mut p = vec![Point::new(0.0, 0.0), Point::new(0.0, steps as f64)];
        for k in (0..steps).rev() {
            let (x, y) = ((steps - k) as f64, k as f64 + 1.0);
            p.push(Point::new(x, y));
            p.push(Point::new(x, y - 1.0));
        }
        p.pop();
        p.push(Point::new(steps as f64, 0.0));
        p
    }

    #[test]
    fn a_staircase_shrinks_to_its_hull_and_never_inward() {
        let stairs = staircase(6);
        assert!(signed_area2(&stairs) < 0.0);
        let none: [(Point, Point); 0] = [];
        let limits = Limits {
            lines: &none,
            keep_out: 1.0,
            max_growth: 100.0,
        };
        let out = &simplify(std::slice::from_ref(&stairs), 3, &limits)[0];
        assert_eq!(out.len(), 3, "{out:?}");
        assert!(signed_area2(out) < 0.0);
        for &p in &stairs {
            assert!(contains(out, p), "{p:?} left outside {out:?}");
        }
    }

    #[test]
    fn no_area_is_added_within_keep_out_of_a_flown_line() {
        let stairs = staircase(6);
        // A line 1.6 m east of the staircase: the corner cut to (7, 0) would come 0.6 m near.
        let line = [(Point::new(7.6, -5.0), Point::new(7.6, 12.0))];
        let limits = Limits {
            lines: &line,
            keep_out: 1.0,
            max_growth: 100.0,
        };
        let out = &simplify(std::slice::from_ref(&stairs), 3, &limits)[0];
        assert_eq!(out.len(), 4, "{out:?}");
        assert!(
            polygon_segment_distance(out, line[0].0, line[0].1) >= 1.0,
            "{out:?}"
        );
        for &p in &stairs {
            assert!(contains(out, p));
        }
    }
}
