//! The heading search's guide: the obstacle-aware distance to the goal over a grid of the
//! free area (8-connected Dijkstra), its heuristic. A grid of up to 512 x 512 cells is built
//! for every heading search, so both halves are built for speed: the free cells by
//! rasterising the obstacles (each marks the cells whose centres it blocks, the same test as
//! [`World::point_free`]), the distances by a bucket queue (Dial's algorithm: buckets one cell
//! wide, no move shorter than a cell, so a bucket's cells are final when it is reached).

use crate::geometry::point::Point;
use crate::world::collision::World;

/// The guiding distance from every cell of a grid over the area to the goal. The grid has a
/// border of blocked cells all round (cell `(i, j)` of the area is at `(j + 1) * stride + i +
/// 1`), so that no neighbour lookup needs a bounds check.
pub struct Guide {
    origin: Point,
    cell: f64,
    nx: usize,
    ny: usize,
    /// `nx + 2`.
    stride: usize,
    dist: Vec<f64>,
    /// Where the Dijkstra stopped (metres): every cell it did not reach is at least this far
    /// from the goal (0 when it went on until no cell was left).
    reached: f64,
}

/// The guide's Dijkstra stops once it is this many times the start's distance from the goal
/// (plus [`GUIDE_SLACK_CELLS`]): a search that wanders farther is guided by the straight
/// distance, bounded below by where the Dijkstra stopped.
const GUIDE_REACH: f64 = 2.0;

/// Cells of slack past [`GUIDE_REACH`] times the start's distance.
const GUIDE_SLACK_CELLS: f64 = 16.0;

/// A blocked cell's distance while the Dijkstra runs (below any distance).
const BLOCKED: f64 = -1.0;

impl Guide {
    /// The distances to `goal` over cells of side `cell`, through cells whose centres are free
    /// in `world`, out to about twice `start`'s.
    pub(super) fn new(world: &World, start: Point, goal: Point, cell: f64) -> Guide {
        let area = world.area();
        let nx = (area.width() / cell).ceil().max(1.0) as usize;
        let ny = (area.height() / cell).ceil().max(1.0) as usize;
        let origin = Point::new(area.x0, area.y0);
        let mut guide = Guide {
            origin,
            cell,
            nx,
            ny,
            stride: nx + 2,
            dist: vec![f64::INFINITY; (nx + 2) * (ny + 2)],
            reached: 0.0,
        };
        let free = guide.free_cells(world);
        guide.distances(&free, start, goal);
        guide
    }

    fn centre(&self, i: usize, j: usize) -> Point {
        Point::new(
            self.origin.x + (i as f64 + 0.5) * self.cell,
            self.origin.y + (j as f64 + 0.5) * self.cell,
        )
    }

    /// Whether each cell's centre is free in `world` (bordered: the border is blocked): inside
    /// the area and blocked by no obstacle, each obstacle testing only the cells near it.
    fn free_cells(&self, world: &World) -> Vec<bool> {
        let (nx, ny, stride) = (self.nx, self.ny, self.stride);
        let area = world.area();
        let mut free = vec![false; stride * (ny + 2)];
        for j in 0..ny {
            for i in 0..nx {
                free[(j + 1) * stride + i + 1] = area.contains(self.centre(i, j));
            }
        }
        let c = world.clearance();
        // The cells whose centres may lie in `[lo, hi]` along one axis (one more each side:
        // the exact test below decides).
        let range = |lo: f64, hi: f64, o: f64, n: usize| {
            let first = ((lo - o) / self.cell - 0.5).floor() - 1.0;
            let last = ((hi - o) / self.cell - 0.5).ceil() + 1.0;
            let clamp = |v: f64| v.clamp(0.0, n as f64 - 1.0) as usize;
            clamp(first)..=clamp(last)
        };
        for r in world.obstacles() {
            for j in range(r.y0 - c, r.y1 + c, self.origin.y, ny) {
                for i in range(r.x0 - c, r.x1 + c, self.origin.x, nx) {
                    let k = (j + 1) * stride + i + 1;
                    if free[k] && r.within(self.centre(i, j), c) {
                        free[k] = false;
                    }
                }
            }
        }
        free
    }

    /// Dijkstra from the goal's cell over the `free` cells, moves of one cell (straight) or
    /// `√2` cells (diagonal). The queue is three buckets one cell wide, used in a ring: a cell
    /// at distance `d` goes to bucket `⌊d / cell⌋`, and no move is shorter than a cell, so
    /// nothing taken from the current bucket can improve a cell still in it.
    fn distances(&mut self, free: &[bool], start: Point, goal: Point) {
        // A blocked cell (the border too) holds a negative distance while the walk runs, so
        // that one comparison (`d < dist`) turns both it and a cell already as near away; it
        // reads infinity again at the end (a pass over the filled array: faster here than
        // building it from `free`).
        for (d, &f) in self.dist.iter_mut().zip(free) {
            if !f {
                *d = BLOCKED;
            }
        }
        let cell = self.cell;
        let diagonal = cell * std::f64::consts::SQRT_2;
        let w = self.stride as isize;
        // The eight neighbours' offsets and move lengths (the border stops every walk).
        let moves = [
            (1, cell),
            (-1, cell),
            (w, cell),
            (-w, cell),
            (w + 1, diagonal),
            (w - 1, diagonal),
            (-w + 1, diagonal),
            (-w - 1, diagonal),
        ];
        let g = self.index(goal);
        let s = self.index(start);
        self.dist[g] = 0.0;
        // The last bucket to take, once the start's distance is known.
        let mut last = usize::MAX;
        // Entries `(cell, distance when queued)`.
        let mut ring: [Vec<(u32, f64)>; 3] = [vec![(g as u32, 0.0)], Vec::new(), Vec::new()];
        let bucket = |d: f64| (d / cell) as usize;
        let mut current = 0;
        let mut left = 1;
        while left > 0 {
            if current > last {
                self.reached = current as f64 * cell;
                break;
            }
            let start_reached = self.dist[s].is_finite() && self.dist[s] >= 0.0;
            if last == usize::MAX && start_reached && bucket(self.dist[s]) < current {
                // The start is settled: go on to about twice its distance.
                last = bucket(GUIDE_REACH * self.dist[s] + GUIDE_SLACK_CELLS * cell);
            }
            let mut here = std::mem::take(&mut ring[current % 3]);
            left -= here.len();
            for &(node, f) in &here {
                let k = node as usize;
                if self.dist[k] < f {
                    continue; // improved since, and queued again
                }
                for (offset, length) in moves {
                    let n = k.wrapping_add_signed(offset);
                    let d = f + length;
                    if d < self.dist[n] {
                        self.dist[n] = d;
                        // One or two buckets on (a move is at least one cell, under two).
                        let b = bucket(d).clamp(current + 1, current + 2);
                        ring[b % 3].push((n as u32, d));
                        left += 1;
                    }
                }
            }
            here.clear();
            if ring[current % 3].is_empty() {
                ring[current % 3] = here; // keep the allocation
            }
            current += 1;
        }
        // Blocked cells are never reached.
        for d in &mut self.dist {
            if *d < 0.0 {
                *d = f64::INFINITY;
            }
        }
    }

    /// The (bordered) index of the cell holding `p`, clamped to the area's cells.
    fn index(&self, p: Point) -> usize {
        let i = (((p.x - self.origin.x) / self.cell).floor().max(0.0) as usize).min(self.nx - 1);
        let j = (((p.y - self.origin.y) / self.cell).floor().max(0.0) as usize).min(self.ny - 1);
        (j + 1) * self.stride + i + 1
    }

    /// The guiding distance from `p` (the straight distance where the grid has none: a cell
    /// whose centre is blocked although `p` is free).
    pub(super) fn at(&self, p: Point, goal: Point) -> f64 {
        let d = self.dist[self.index(p)];
        if d.is_finite() {
            d.max(p.distance(goal))
        } else {
            // Not reached: blocked, walled off, or past where the Dijkstra stopped.
            p.distance(goal).max(self.reached)
        }
    }

    /// Whether the goal cannot be reached from `p` on the grid although its neighbourhood
    /// is known (used for the start, which the Dijkstra always settles when it can reach it).
    pub fn walled_off(&self, p: Point) -> bool {
        // The cell and its eight neighbours (border cells are never reached).
        let k = self.index(p);
        let w = self.stride;
        ![
            k - w - 1,
            k - w,
            k - w + 1,
            k - 1,
            k,
            k + 1,
            k + w - 1,
            k + w,
            k + w + 1,
        ]
        .iter()
        .any(|&n| self.dist[n].is_finite())
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::planner::heap::Entry;
    use crate::world::map::{Map, Obstacle};
    use rand::{RngExt, SeedableRng};
    use rand_chacha::ChaCha8Rng;
    use std::collections::BinaryHeap;

    /// The guide as first written: a point test per cell centre, Dijkstra with a binary heap.
    fn reference(world: &World, goal: Point, cell: f64) -> (Vec<bool>, Vec<f64>) {
        let g = Guide {
            dist: Vec::new(),
            ..Guide::new(world, goal, goal, cell)
        };
        let (nx, ny) = (g.nx, g.ny);
        let free: Vec<bool> = (0..nx * ny)
            .map(|k| world.point_free(g.centre(k % nx, k / nx)))
            .collect();
        let mut dist = vec![f64::INFINITY; nx * ny];
        let bordered = g.index(goal);
        let start = (bordered / g.stride - 1) * nx + bordered % g.stride - 1;
        dist[start] = 0.0;
        let mut heap = BinaryHeap::from([Entry {
            key: 0.0,
            node: start as u32,
        }]);
        while let Some(Entry { key, node }) = heap.pop() {
            let k = node as usize;
            if key > dist[k] {
                continue;
            }
            let (i, j) = ((k % nx) as i64, (k / nx) as i64);
            for di in -1..=1i64 {
                for dj in -1..=1i64 {
                    let (a, b) = (i + di, j + dj);
                    if (di, dj) == (0, 0) || a < 0 || b < 0 || a >= nx as i64 || b >= ny as i64 {
                        continue;
                    }
                    let n = b as usize * nx + a as usize;
                    let step = if di != 0 && dj != 0 {
                        cell * 2f64.sqrt()
                    } else {
                        cell
                    };
                    if free[n] && key + step < dist[n] {
                        dist[n] = key + step;
                        heap.push(Entry {
                            key: dist[n],
                            node: n as u32,
                        });
                    }
                }
            }
        }
        (free, dist)
    }

    #[test]
    fn rasterised_cells_and_bucketed_distances_are_the_point_test_and_the_heap_dijkstra() {
        let mut stopped = 0;
        let mut rng = ChaCha8Rng::seed_from_u64(5);
        for case in 0..12 {
            let (w, h) = (rng.random_range(40.0..300.0), rng.random_range(40.0..300.0));
            // Start and goal at opposite corners, or (odd cases) the start near the goal, where
            // the Dijkstra stops before the far cells.
            let start = if case % 2 == 0 {
                Point::new(1.0, 1.0)
            } else {
                Point::new(w - 12.0, h - 6.0)
            };
            let mut m = Map::new(w, h, start, Point::new(w - 1.0, h - 1.0));
            m.clearance = [0.0, 0.5, 2.0][case % 3];
            for _ in 0..rng.random_range(0..40) {
                let (x, y) = (rng.random_range(0.0..w), rng.random_range(0.0..h));
                let o = Obstacle::new(
                    x,
                    y,
                    rng.random_range(0.3..30.0),
                    rng.random_range(0.3..30.0),
                );
                m.obstacles.push(o);
            }
            let world = World::new(&m);
            let cell = rng.random_range(0.4..3.0);
            let guide = Guide::new(&world, m.start, m.goal, cell);
            let (free, dist) = reference(&world, m.goal, cell);
            // The bordered grid's interior, row by row.
            let interior = |v: &[f64]| -> Vec<f64> {
                (0..guide.ny)
                    .flat_map(|j| {
                        let row = (j + 1) * guide.stride + 1;
                        v[row..row + guide.nx].to_vec()
                    })
                    .collect()
            };
            let mask: Vec<f64> = guide
                .free_cells(&world)
                .iter()
                .map(|&f| f64::from(u8::from(f)))
                .collect();
            let want: Vec<f64> = free.iter().map(|&f| f64::from(u8::from(f))).collect();
            assert_eq!(interior(&mask), want, "case {case}");
            assert_eq!(
                mask.iter().sum::<f64>(),
                want.iter().sum::<f64>(),
                "case {case}: the border is not blocked"
            );
            // Each cell reached is at its distance; each cell not reached is at least as far
            // as where the Dijkstra stopped (or unreachable); the start is always reached.
            for (k, (a, b)) in interior(&guide.dist).iter().zip(&dist).enumerate() {
                assert!(
                    a == b
                        || (a - b).abs() <= 1e-9 * b
                        || (a.is_infinite() && *b >= guide.reached - 1e-9),
                    "case {case} cell {k}: {a} vs {b} (reached {})",
                    guide.reached
                );
            }
            let s = guide.index(m.start);
            let (si, sj) = (s % guide.stride - 1, s / guide.stride - 1);
            assert_eq!(
                guide.dist[s].is_finite(),
                dist[sj * guide.nx + si].is_finite(),
                "case {case}"
            );
            stopped += usize::from(guide.reached > 0.0);
        }
        assert!(stopped > 0, "no case stopped early");
    }
}
