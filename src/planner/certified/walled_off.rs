//! A proof that no path exists: before the certified search densifies its roadmap with tens of
//! thousands of positions (hundreds of milliseconds on a city whose courtyard is walled off),
//! a flood fill of the free area says whether the start and the goal are apart.
//!
//! The fill runs on the grid whose lines are the obstacles' own edges (every distinct `x` and
//! `y` of a side, and the area's): each rectangle is then a union of whole cells, so a cell's
//! interior is either all inside an obstacle (its centre is) or all free. Two free cells that
//! share a side are joined through it (an obstacle touching that side would cover one of
//! them), and a free corner point has four free cells round it, so the free area is connected
//! exactly as the free cells are by shared sides. The obstacles are taken bare (a clearance only
//! shrinks the free area), so cells apart here are apart in the world.

use crate::geometry::point::Point;
use crate::world::collision::World;

/// Most cells of the grid; a map with more distinct edges is not checked (the search goes on).
const MAX_CELLS: usize = 1 << 22;

/// Whether no path in `world` joins `start` and `goal` (both free), by the flood fill above;
/// `false` also when the grid would be too large to fill.
pub fn certainly_apart(world: &World, start: Point, goal: Point) -> bool {
    let area = world.area();
    let rects = world.obstacles();
    let xs = lines(rects.iter().flat_map(|r| [r.x0, r.x1]), area.x0, area.x1);
    let ys = lines(rects.iter().flat_map(|r| [r.y0, r.y1]), area.y0, area.y1);
    let (nx, ny) = (xs.len() - 1, ys.len() - 1);
    if nx == 0 || ny == 0 || nx.saturating_mul(ny) > MAX_CELLS {
        return false;
    }
    // The cell index of a line (exact: every clamped edge is one of the lines).
    let at = |v: &[f64], e: f64| v.partition_point(|&l| l < e);
    let mut free = vec![true; nx * ny];
    for r in rects {
        let (i0, i1) = (at(&xs, r.x0.max(area.x0)), at(&xs, r.x1.min(area.x1)));
        let (j0, j1) = (at(&ys, r.y0.max(area.y0)), at(&ys, r.y1.min(area.y1)));
        for j in j0..j1 {
            free[j * nx + i0..j * nx + i1.max(i0)].fill(false);
        }
    }
    // A free point's cell: the one whose span holds it (on a line, either side is free).
    let cell = |p: Point| {
        let i = at(&xs, p.x).saturating_sub(1).min(nx - 1);
        let j = at(&ys, p.y).saturating_sub(1).min(ny - 1);
        j * nx + i
    };
    let (from, to) = (cell(start), cell(goal));
    if !free[from] || !free[to] {
        return false; // not a free point after all: conclude nothing
    }
    // The fill marks a cell it reaches as no longer free, so that it is pushed once.
    let mut stack = vec![from];
    free[from] = false;
    while let Some(c) = stack.pop() {
        if c == to {
            return false;
        }
        let (i, j) = (c % nx, c / nx);
        let sides = [
            (i > 0).then(|| c - 1),
            (i + 1 < nx).then(|| c + 1),
            (j > 0).then(|| c - nx),
            (j + 1 < ny).then(|| c + nx),
        ];
        for n in sides.into_iter().flatten() {
            if free[n] {
                free[n] = false;
                stack.push(n);
            }
        }
    }
    true
}

/// The grid's lines along one axis: the edges clamped to `[lo, hi]`, and `lo` and `hi`,
/// sorted, each once.
fn lines(edges: impl Iterator<Item = f64>, lo: f64, hi: f64) -> Vec<f64> {
    let mut v: Vec<f64> = edges.map(|e| e.clamp(lo, hi)).chain([lo, hi]).collect();
    v.sort_by(f64::total_cmp);
    v.dedup();
    v
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::world::map::{Map, Obstacle};

    #[test]
    fn a_walled_courtyard_is_apart_and_a_gap_of_a_hair_is_not() {
        // A courtyard walled on four sides (walls 2 m thick), the goal inside it.
        let mut m = Map::new(100.0, 100.0, Point::new(5.0, 5.0), Point::new(50.0, 50.0));
        m.obstacles.push(Obstacle::new(30.0, 30.0, 40.0, 2.0));
        m.obstacles.push(Obstacle::new(30.0, 68.0, 40.0, 2.0));
        m.obstacles.push(Obstacle::new(30.0, 32.0, 2.0, 36.0));
        m.obstacles.push(Obstacle::new(68.0, 32.0, 2.0, 36.0));
        assert!(certainly_apart(&World::new(&m), m.start, m.goal));
        // The east wall ends 1 mm short of the north one: a gap far narrower than a cell,
        // which the fill must not close.
        m.obstacles[3] = Obstacle::new(68.0, 32.0, 2.0, 35.999);
        assert!(!certainly_apart(&World::new(&m), m.start, m.goal));
    }

    #[test]
    fn the_fill_never_claims_apart_where_a_path_exists() {
        // Random rectangles: whenever the fill says apart, an independent witness (free points
        // every 0.1 m, joined by free segments) finds no path either.
        use rand::{RngExt, SeedableRng};
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(5);
        let mut apart = 0;
        for _ in 0..200 {
            let mut m = Map::new(60.0, 60.0, Point::new(1.0, 1.0), Point::new(59.0, 59.0));
            for _ in 0..rng.random_range(5..40) {
                let (x, y) = (rng.random_range(0.0..55.0), rng.random_range(0.0..55.0));
                let (w, h) = (rng.random_range(0.5..20.0), rng.random_range(0.5..20.0));
                m.obstacles.push(Obstacle::new(x, y, w, h));
            }
            let w = World::new(&m);
            if !w.point_free(m.start) || !w.point_free(m.goal) {
                continue;
            }
            if certainly_apart(&w, m.start, m.goal) {
                apart += 1;
                assert!(!joined_by_points(&w, m.start, m.goal), "{:?}", m.obstacles);
            }
        }
        assert!(apart > 5, "{apart}");
    }

    /// An independent witness of a path: free points every 0.1 m, joined to their eight
    /// neighbours when the segment between them is free.
    fn joined_by_points(w: &World, start: Point, goal: Point) -> bool {
        let n = 600;
        let at = |k: usize| Point::new((k % n) as f64 * 0.1 + 0.05, (k / n) as f64 * 0.1 + 0.05);
        let of = |p: Point| ((p.y / 0.1) as usize) * n + (p.x / 0.1) as usize;
        let (from, to) = (of(start), of(goal));
        if !w.segment_free(start, at(from)) || !w.segment_free(goal, at(to)) {
            return false;
        }
        crate::planner::certified::lattice::flood(
            n,
            vec![from],
            |c, k| w.segment_free(at(c), at(k)),
            |c| c == to,
        )
    }
}
