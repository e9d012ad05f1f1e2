//! Step 5 of the certified mode: instead of the paper's greedy chain, a shortest path over a
//! probabilistic roadmap of the free positions (paper §1.1, PRM, eq. (1)), searched lazily
//! with A*, then shortened by dropping positions while the polygon stays clear (Step 8's
//! "remove control points", done where it cannot create a collision).
//!
//! Every edge of the returned polygon has passed the exact segment test, which is what lets
//! the certified fit guarantee a collision-free curve.

use crate::geometry::point::Point;
use crate::planner::neighbours::PointGrid;
use crate::world::collision::World;
use std::cmp::Ordering;
use std::collections::BinaryHeap;

/// Neighbours each roadmap node is joined to (the `N_x` of eq. (1) as a k-nearest set).
pub const DEFAULT_NEIGHBOURS: usize = 12;

/// Shortcutting gives up on a position after this many blocked tries past the last clear one.
const SHORTCUT_MISSES: usize = 6;

/// What the roadmap search did, for the trace and the report.
#[derive(Clone, Debug, Default)]
pub struct RoadmapSearch {
    /// How many roadmap edges had their segment test run.
    pub tested: usize,
    /// Those edges as node index pairs (0 start, 1 goal, 2.. samples), when recorded.
    pub edges_tested: Vec<(u32, u32)>,
    /// The path in node indices, start to goal, before shortcutting (empty: no path).
    pub path: Vec<u32>,
}

#[derive(PartialEq)]
struct Open {
    f: f64,
    node: u32,
}

impl Eq for Open {}

impl Ord for Open {
    fn cmp(&self, other: &Self) -> Ordering {
        // Min-heap on f, ties by node index for determinism.
        other
            .f
            .total_cmp(&self.f)
            .then_with(|| other.node.cmp(&self.node))
    }
}

impl PartialOrd for Open {
    fn partial_cmp(&self, other: &Self) -> Option<Ordering> {
        Some(self.cmp(other))
    }
}

/// A* from node 0 (start) to node 1 (goal) over the roadmap on `grid`'s points, joining each
/// expanded node to its `k` nearest neighbours and trying the goal directly.
pub fn shortest_path(
    grid: &PointGrid,
    world: &World,
    k: usize,
    record_edges: bool,
) -> RoadmapSearch {
    let pts = grid.points();
    let n = pts.len();
    let goal = pts[1];
    let mut g = vec![f64::INFINITY; n];
    let mut parent = vec![u32::MAX; n];
    let mut closed = vec![false; n];
    let mut heap = BinaryHeap::new();
    let mut search = RoadmapSearch::default();
    let mut near = Vec::with_capacity(k + 1);
    g[0] = 0.0;
    heap.push(Open {
        f: pts[0].distance(goal),
        node: 0,
    });
    while let Some(Open { node, .. }) = heap.pop() {
        let u = node as usize;
        if closed[u] {
            continue;
        }
        closed[u] = true;
        if u == 1 {
            break;
        }
        grid.k_nearest(pts[u], k + 1, |v| v != u && !closed[v], &mut near);
        let direct = (u != 1 && !closed[1]).then_some((0.0, 1));
        for &(_, v) in near.iter().chain(direct.iter()) {
            let tentative = g[u] + pts[u].distance(pts[v]);
            if tentative >= g[v] {
                continue;
            }
            let clear = world.segment_free(pts[u], pts[v]);
            search.tested += 1;
            if record_edges {
                search.edges_tested.push((u as u32, v as u32));
            }
            if clear {
                g[v] = tentative;
                parent[v] = u as u32;
                heap.push(Open {
                    f: tentative + pts[v].distance(goal),
                    node: v as u32,
                });
            }
        }
    }
    if parent[1] != u32::MAX {
        let mut v = 1u32;
        search.path.push(v);
        while v != 0 {
            v = parent[v as usize];
            search.path.push(v);
        }
        search.path.reverse();
    }
    search
}

/// Drops positions from a clear polygon while every new edge stays clear (greedy, forward).
pub fn shortcut(polygon: &[Point], world: &World) -> Vec<Point> {
    let Some(&first) = polygon.first() else {
        return Vec::new();
    };
    let mut out = vec![first];
    let mut i = 0;
    while i + 1 < polygon.len() {
        let mut best = i + 1;
        let mut misses = 0;
        for j in i + 2..polygon.len() {
            if world.segment_free(polygon[i], polygon[j]) {
                best = j;
                misses = 0;
            } else {
                misses += 1;
                if misses > SHORTCUT_MISSES {
                    break;
                }
            }
        }
        out.push(polygon[best]);
        i = best;
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::geometry::rect::Rect;
    use crate::world::map::{Map, Obstacle};

    fn wall_world() -> (Map, World) {
        // A wall across the middle with a gap at the top.
        let mut m = Map::new(100.0, 100.0, Point::new(10.0, 10.0), Point::new(90.0, 10.0));
        m.obstacles.push(Obstacle::new(45.0, 0.0, 10.0, 80.0));
        let w = World::new(&m);
        (m, w)
    }

    fn lattice(m: &Map, spacing: f64) -> Vec<Point> {
        let mut pts = vec![m.start, m.goal];
        let mut y = spacing / 2.0;
        while y < m.height {
            let mut x = spacing / 2.0;
            while x < m.width {
                pts.push(Point::new(x, y));
                x += spacing;
            }
            y += spacing;
        }
        pts
    }

    #[test]
    fn finds_the_way_through_the_gap_and_every_edge_is_clear() {
        let (m, w) = wall_world();
        let pts: Vec<Point> = lattice(&m, 5.0)
            .into_iter()
            .filter(|&p| w.point_free(p))
            .collect();
        let grid = PointGrid::new(pts.clone(), m.area());
        let search = shortest_path(&grid, &w, DEFAULT_NEIGHBOURS, true);
        assert!(!search.path.is_empty());
        let poly: Vec<Point> = search.path.iter().map(|&i| pts[i as usize]).collect();
        assert!(poly.iter().any(|p| p.y > 80.0), "goes over the wall");
        assert!(poly.windows(2).all(|e| w.segment_free(e[0], e[1])));
        let short = shortcut(&poly, &w);
        assert!(short.len() <= poly.len());
        assert!(short.windows(2).all(|e| w.segment_free(e[0], e[1])));
        let len = |p: &[Point]| p.windows(2).map(|e| e[0].distance(e[1])).sum::<f64>();
        assert!(len(&short) <= len(&poly) + 1e-9);
        // The shortest way over the wall's top corners is about 2 * hypot(35, 70) + 10.
        let optimum = 2.0 * 35f64.hypot(70.0) + 10.0;
        assert!(len(&short) < optimum * 1.1, "{} vs {optimum}", len(&short));
    }

    #[test]
    fn no_path_when_the_wall_is_closed() {
        let mut m = Map::new(100.0, 100.0, Point::new(10.0, 10.0), Point::new(90.0, 10.0));
        m.obstacles.push(Obstacle::new(45.0, 0.0, 10.0, 100.0));
        let w = World::new(&m);
        let pts: Vec<Point> = lattice(&m, 5.0)
            .into_iter()
            .filter(|&p| w.point_free(p))
            .collect();
        let grid = PointGrid::new(pts, Rect::from_origin_size(0.0, 0.0, 100.0, 100.0));
        assert!(
            shortest_path(&grid, &w, DEFAULT_NEIGHBOURS, false)
                .path
                .is_empty()
        );
    }
}
