//! The connected parts of one margin's free area, so that a margin whose world walls the goal
//! off from the start is given up in microseconds, not after a roadmap search that closes
//! every position it reaches (5 to 25 ms on the Moving AI city lines whose streets are
//! narrower than the margin: issue 32's tail).
//!
//! The grid is that of [`crate::planner::certified::walled_off`] (its lines the blocked
//! rectangles' own edges, so each rectangle is a union of whole cells), over rectangles that
//! lie inside the margin world's blocked area: each obstacle grown by the clearance along `x`
//! and, separately, along `y` (the rounded corners left out). The blocked area so taken is
//! smaller than the world's, so two points joined in the world are joined on the grid: parts
//! apart on the grid are apart in the world.

use crate::geometry::point::Point;
use crate::geometry::rect::Rect;
use crate::world::collision::World;

/// Most cells of a grid (4 bytes each); a map with more distinct edges gets no parts.
const MAX_CELLS: usize = 1 << 21;

/// A cell inside a blocked rectangle.
const BLOCKED: u32 = 0;

/// The free cells of a margin's world, each labelled with its connected part (from 1).
#[derive(Debug)]
pub struct Parts {
    xs: Vec<f64>,
    ys: Vec<f64>,
    label: Vec<u32>,
    /// Cells inside a bare obstacle (the map's world blocks them whatever its clearance).
    bare: Vec<bool>,
}

impl Parts {
    /// The parts of `world`'s free area (its obstacles at its clearance); `None` where the grid
    /// would have more than [`MAX_CELLS`] cells.
    pub fn new(world: &World) -> Option<Parts> {
        let area = world.area();
        let blocked = inner_blocked(world);
        let bare_rects = inner_blocked(&world.grown(0.0));
        let xs = lines(blocked.iter().flat_map(|r| [r.x0, r.x1]), area.x0, area.x1);
        let ys = lines(blocked.iter().flat_map(|r| [r.y0, r.y1]), area.y0, area.y1);
        let (nx, ny) = (xs.len() - 1, ys.len() - 1);
        if nx == 0 || ny == 0 || nx.saturating_mul(ny) > MAX_CELLS {
            return None;
        }
        // Free cells hold `u32::MAX` until labelled.
        let mut label: Vec<u32> = covered(&xs, &ys, &blocked)
            .into_iter()
            .map(|c| if c { BLOCKED } else { u32::MAX })
            .collect();
        // The bare obstacles' edges are lines too (the rectangles grown along one axis keep
        // the other axis's edges).
        let bare = covered(&xs, &ys, &bare_rects);
        let mut next = 1;
        let mut stack = Vec::new();
        for first in 0..label.len() {
            if label[first] != u32::MAX {
                continue;
            }
            label[first] = next;
            stack.push(first);
            while let Some(c) = stack.pop() {
                let (i, j) = (c % nx, c / nx);
                let sides = [
                    (i > 0).then(|| c - 1),
                    (i + 1 < nx).then(|| c + 1),
                    (j > 0).then(|| c - nx),
                    (j + 1 < ny).then(|| c + nx),
                ];
                for n in sides.into_iter().flatten() {
                    if label[n] == u32::MAX {
                        label[n] = next;
                        stack.push(n);
                    }
                }
            }
            next += 1;
        }
        Some(Parts {
            xs,
            ys,
            label,
            bare,
        })
    }

    /// Whether no path through the free area joins a point that a straight move of at most
    /// `reach` from `start` reaches, clear of the bare obstacles, to such a point of `goal`:
    /// the parts of the free cells each end so reaches ([`Parts::reached`]) are disjoint.
    pub fn apart(&self, start: Point, goal: Point, reach: f64) -> bool {
        let from = self.reached(start, reach);
        !self.reached(goal, reach).iter().any(|l| from.contains(l))
    }

    /// The parts of the free cells that hold a point of a move of at most `reach` from `p`
    /// clear of the bare obstacles, each once: a flood from the cells round `p` through the
    /// cells within `reach` of it and not inside a bare obstacle (a move passes through such
    /// cells, one to the next across a side, and ends in a free one).
    fn reached(&self, p: Point, reach: f64) -> Vec<u32> {
        let (nx, ny) = (self.xs.len() - 1, self.ys.len() - 1);
        // Cell `i` spans `[xs[i], xs[i + 1]]`: it meets `[lo, hi]` when `xs[i] <= hi` and
        // `xs[i + 1] >= lo`.
        let span = |v: &[f64], n: usize, lo: f64, hi: f64| {
            let first = v.partition_point(|&l| l < lo).saturating_sub(1).min(n - 1);
            let last = v.partition_point(|&l| l <= hi).saturating_sub(1).min(n - 1);
            (first, last.max(first))
        };
        let (i0, i1) = span(&self.xs, nx, p.x - reach, p.x + reach);
        let (j0, j1) = span(&self.ys, ny, p.y - reach, p.y + reach);
        let w = i1 - i0 + 1;
        // The nearest point of a cell within `reach` of `p` (a hair of slack for rounding:
        // taking a cell too many only joins more).
        let near = |i: usize, j: usize| {
            let dx = (self.xs[i] - p.x).max(p.x - self.xs[i + 1]).max(0.0);
            let dy = (self.ys[j] - p.y).max(p.y - self.ys[j + 1]).max(0.0);
            dx * dx + dy * dy <= reach * reach * (1.0 + 1e-9) + 1e-12
        };
        let mut seen = vec![false; w * (j1 - j0 + 1)];
        let (si0, si1) = span(&self.xs, nx, p.x, p.x);
        let (sj0, sj1) = span(&self.ys, ny, p.y, p.y);
        let mut stack = Vec::new();
        for j in sj0..=sj1 {
            for i in si0..=si1 {
                if !self.bare[j * nx + i] {
                    seen[(j - j0) * w + i - i0] = true;
                    stack.push((i, j));
                }
            }
        }
        let mut out = Vec::new();
        while let Some((i, j)) = stack.pop() {
            let l = self.label[j * nx + i];
            if l != BLOCKED && !out.contains(&l) {
                out.push(l);
            }
            let sides = [
                (i > i0).then(|| (i - 1, j)),
                (i < i1).then(|| (i + 1, j)),
                (j > j0).then(|| (i, j - 1)),
                (j < j1).then(|| (i, j + 1)),
            ];
            for (a, b) in sides.into_iter().flatten() {
                let k = (b - j0) * w + a - i0;
                if !seen[k] && !self.bare[b * nx + a] && near(a, b) {
                    seen[k] = true;
                    stack.push((a, b));
                }
            }
        }
        out
    }
}

/// Rectangles inside `world`'s blocked area, clamped to the area: each obstacle bare, or
/// grown by the clearance `c` along `x` and along `y` (every point of them within `c` of the
/// The cells of the grid on lines `xs` and `ys` that lie inside one of `rects` (each a union
/// of whole cells), in row order. By a difference table summed once, so that the work is the
/// rectangles' count plus the cells', however much they overlap: a map of many stacked or
/// near-duplicate obstacles filled their cells once per obstacle (a million copies of one
/// building, 20 s).
fn covered(xs: &[f64], ys: &[f64], rects: &[Rect]) -> Vec<bool> {
    let (nx, ny) = (xs.len() - 1, ys.len() - 1);
    let at = |v: &[f64], e: f64| v.partition_point(|&l| l < e);
    // `diff` has one more column and row than the grid: a rectangle's +1 at its first cell,
    // -1 past its last column and row, +1 past both.
    let w = nx + 1;
    let mut diff = vec![0i32; w * (ny + 1)];
    for r in rects {
        let (i0, i1) = (at(xs, r.x0), at(xs, r.x1));
        let (j0, j1) = (at(ys, r.y0), at(ys, r.y1));
        if i1 <= i0 || j1 <= j0 {
            continue;
        }
        diff[j0 * w + i0] += 1;
        diff[j0 * w + i1] -= 1;
        diff[j1 * w + i0] -= 1;
        diff[j1 * w + i1] += 1;
    }
    // Prefix sums along rows, then down columns: each cell's count of covering rectangles.
    for j in 0..=ny {
        for i in 1..=nx {
            diff[j * w + i] += diff[j * w + i - 1];
        }
    }
    for j in 1..=ny {
        for i in 0..=nx {
            diff[j * w + i] += diff[(j - 1) * w + i];
        }
    }
    (0..ny)
        .flat_map(|j| (0..nx).map(move |i| (j, i)))
        .map(|(j, i)| diff[j * w + i] > 0)
        .collect()
}

/// obstacle as [`Rect::within`] computes it, so within its blocked area).
fn inner_blocked(world: &World) -> Vec<Rect> {
    let c = world.clearance();
    let area = world.area();
    let clamp = |r: Rect| {
        let r = Rect {
            x0: r.x0.max(area.x0),
            y0: r.y0.max(area.y0),
            x1: r.x1.min(area.x1),
            y1: r.y1.min(area.y1),
        };
        (r.x0 < r.x1 && r.y0 < r.y1).then_some(r)
    };
    let mut out = Vec::with_capacity(world.obstacles().len() * 2);
    for &r in world.obstacles() {
        if c <= 0.0 {
            out.extend(clamp(r));
            continue;
        }
        let (x0, x1) = (grown_below(r.x0, c), grown_above(r.x1, c));
        let (y0, y1) = (grown_below(r.y0, c), grown_above(r.y1, c));
        out.extend(clamp(Rect { x0, x1, ..r }));
        out.extend(clamp(Rect { y0, y1, ..r }));
    }
    out
}

/// The least `v` with `edge - v <= c` as computed (at most `c` below `edge`).
fn grown_below(edge: f64, c: f64) -> f64 {
    let mut v = edge - c;
    while edge - v > c {
        v = v.next_up();
    }
    v
}

/// The largest `v` with `v - edge <= c` as computed (at most `c` above `edge`).
fn grown_above(edge: f64, c: f64) -> f64 {
    let mut v = edge + c;
    while v - edge > c {
        v = v.next_down();
    }
    v
}

/// The grid's lines along one axis: the edges and `lo` and `hi`, sorted, each once.
fn lines(edges: impl Iterator<Item = f64>, lo: f64, hi: f64) -> Vec<f64> {
    let mut v: Vec<f64> = edges.chain([lo, hi]).collect();
    v.sort_by(f64::total_cmp);
    v.dedup();
    v
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::world::map::{Map, Obstacle};
    use rand::{RngExt, SeedableRng};

    #[test]
    fn the_difference_table_covers_the_cells_a_fill_of_each_rectangle_covers() {
        // Overlapping, nested, stacked and empty rectangles on their own grid lines, against
        // the fill it replaced (each rectangle's cells set one by one).
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(30);
        for _ in 0..50 {
            let mut rects: Vec<Rect> = (0..rng.random_range(0..40))
                .map(|_| {
                    let (x, y) = (
                        rng.random_range(0..20) as f64,
                        rng.random_range(0..20) as f64,
                    );
                    let (w, h) = (rng.random_range(0..8) as f64, rng.random_range(0..8) as f64);
                    Rect::from_origin_size(x, y, w, h)
                })
                .collect();
            if let Some(&r) = rects.first() {
                rects.extend([r; 5]);
            }
            let xs = lines(rects.iter().flat_map(|r| [r.x0, r.x1]), 0.0, 30.0);
            let ys = lines(rects.iter().flat_map(|r| [r.y0, r.y1]), 0.0, 30.0);
            let (nx, ny) = (xs.len() - 1, ys.len() - 1);
            let mut fill = vec![false; nx * ny];
            for j in 0..ny {
                for i in 0..nx {
                    let c = Point::new(0.5 * (xs[i] + xs[i + 1]), 0.5 * (ys[j] + ys[j + 1]));
                    fill[j * nx + i] = rects
                        .iter()
                        .any(|r| r.x0 < c.x && c.x < r.x1 && r.y0 < c.y && c.y < r.y1);
                }
            }
            assert_eq!(covered(&xs, &ys, &rects), fill);
        }
    }

    #[test]
    fn a_street_narrower_than_twice_the_clearance_parts_the_two_sides() {
        // Two blocks across the map 2 m apart, the street between them the only way: a world
        // keeping 1 m closes it, one keeping 0.9 m does not.
        let mut m = Map::new(60.0, 40.0, Point::new(5.0, 20.0), Point::new(55.0, 20.0));
        m.obstacles.push(Obstacle::new(20.0, 0.0, 20.0, 19.0));
        m.obstacles.push(Obstacle::new(20.0, 21.0, 20.0, 19.0));
        let world = World::new(&m);
        let parts = |c: f64| Parts::new(&world.grown(c)).unwrap();
        assert!(parts(1.0).apart(m.start, m.goal, 0.0));
        assert!(!parts(0.9).apart(m.start, m.goal, 0.0));
        // A point in the closed street whose square reaches both sides joins them; one whose
        // square meets no free cell is joined to nothing.
        let mid = Point::new(30.0, 20.0);
        assert!(!parts(1.0).apart(mid, m.goal, 11.0));
        assert!(!parts(1.0).apart(m.start, mid, 11.0));
        assert!(parts(1.0).apart(mid, mid, 5.0));
        assert!(parts(1.0).apart(m.start, m.goal, 5.0));
    }

    #[test]
    fn a_move_from_an_end_does_not_pass_through_a_wall() {
        // A wall 0.5 m thick across the map, the start 1 m before it: a move of 3 m from the
        // start reaches past the wall's far side only through it.
        let mut m = Map::new(40.0, 20.0, Point::new(9.0, 10.0), Point::new(30.0, 10.0));
        m.obstacles.push(Obstacle::new(10.0, 0.0, 0.5, 20.0));
        let world = World::new(&m);
        for c in [0.0, 0.2] {
            let parts = Parts::new(&world.grown(c)).unwrap();
            assert!(parts.apart(m.start, m.goal, 3.0), "{c}");
            assert!(parts.apart(m.start, Point::new(11.0, 10.0), 3.0), "{c}");
        }
    }

    #[test]
    fn parts_apart_have_no_free_segment_chain_between_them() {
        // Random blocks at random clearances: whenever the parts say apart, a witness (free
        // points every 0.25 m joined by free segments, from every free point a short move from
        // the start reaches) reaches no point that such a move from the goal reaches.
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(11);
        let mut apart = 0;
        for _ in 0..120 {
            let mut m = Map::new(40.0, 40.0, Point::new(2.0, 2.0), Point::new(38.0, 38.0));
            for _ in 0..rng.random_range(5..30) {
                let (x, y) = (rng.random_range(0.0..36.0), rng.random_range(0.0..36.0));
                let (w, h) = (rng.random_range(0.5..12.0), rng.random_range(0.5..12.0));
                m.obstacles.push(Obstacle::new(x, y, w, h));
            }
            let c = rng.random_range(0.0..1.5);
            let world = World::new(&m).grown(c);
            let reach = rng.random_range(0.0..2.0);
            if Parts::new(&world).unwrap().apart(m.start, m.goal, reach) {
                apart += 1;
                let bare = World::new(&m);
                assert!(
                    !witness(&world, &bare, m.start, m.goal, reach),
                    "{c} {reach}"
                );
            }
        }
        assert!(apart > 10, "{apart}");
    }

    /// Free lattice points that a move of at most `reach` from `a` clear in `bare` reaches,
    /// grown through free segments to their eight neighbours: whether one is so reached from
    /// `b`.
    fn witness(w: &World, bare: &World, a: Point, b: Point, reach: f64) -> bool {
        let (step, n) = (0.25, 160);
        let at =
            |k: usize| Point::new((k % n) as f64 * step + 0.125, (k / n) as f64 * step + 0.125);
        let near = |p: Point, q: Point| p.distance(q) <= reach && bare.segment_free(q, p);
        let seeds: Vec<usize> = (0..n * n)
            .filter(|&k| near(at(k), a) && w.point_free(at(k)))
            .collect();
        crate::planner::certified::lattice::flood(
            n,
            seeds,
            |c, k| w.segment_free(at(c), at(k)),
            |c| near(at(c), b),
        )
    }
}
