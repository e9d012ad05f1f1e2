//! A geofence an autopilot can store: exclusion polygons around only the buildings near the
//! path, cells of one building merged into one outline, simplified outward (never inside a
//! footprint, never nearer the flown lines than the map's clearance), clockwise, within a
//! vertex budget (PX4 stores 64 fence vertices by default). What does not fit is left out,
//! farthest from the path first, and counted.

pub mod outline;
pub mod simplify;

use super::ExportError;
use crate::geometry::point::Point;
use crate::geometry::rect::Rect;
use crate::world::map::Map;
use outline::union_outline;
use simplify::{Limits, polygon_segment_distance, simplify};

/// Fence vertices allowed when none is given: PX4's default storage.
pub const DEFAULT_FENCE_VERTICES: usize = 64;
/// Most fence vertices accepted.
pub const MAX_FENCE_VERTICES: usize = 100_000;
/// Buildings within this many metres of the path are fenced when none is given.
pub const DEFAULT_FENCE_REACH: f64 = 15.0;
/// Largest reach accepted, metres.
pub const MAX_FENCE_REACH: f64 = 10_000.0;
/// Rectangles this close (metres) are one building: cells of an imported footprint touch.
const TOUCH: f64 = 0.01;
/// A building the flown lines come this close to (metres) cannot be fenced: the fence would
/// hold the path.
const MIN_GAP: f64 = 0.1;

/// How large a fence may be.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct FenceOptions {
    /// Most vertices in all polygons; 0 leaves the fence out.
    pub max_vertices: usize,
    /// Only buildings within this many metres of the path are fenced.
    pub reach: f64,
}

impl FenceOptions {
    /// Checks both limits.
    pub fn validate(&self) -> Result<(), ExportError> {
        if self.max_vertices > MAX_FENCE_VERTICES {
            return Err(ExportError::BadOption {
                option: "fence_vertices",
                message: format!(
                    "must be at most {MAX_FENCE_VERTICES}, got {}",
                    self.max_vertices
                ),
            });
        }
        if !(self.reach.is_finite() && self.reach >= 0.0 && self.reach <= MAX_FENCE_REACH) {
            return Err(ExportError::BadOption {
                option: "fence_reach",
                message: format!("must be in [0, {MAX_FENCE_REACH}] m, got {}", self.reach),
            });
        }
        Ok(())
    }
}

/// One exclusion polygon.
#[derive(Clone, Debug, PartialEq)]
pub struct FencePolygon {
    /// Vertices, clockwise, map metres.
    pub vertices: Vec<Point>,
    /// Map obstacles inside it.
    pub obstacles: usize,
    /// Its distance to the path, metres.
    pub distance: f64,
}

/// The fence and what was left out of it.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Fence {
    /// The polygons kept.
    pub polygons: Vec<FencePolygon>,
    /// Obstacles that block the altitude within reach of the path.
    pub near: usize,
    /// Of those, left out because the budget is spent (the farthest first).
    pub dropped_for_budget: usize,
    /// Of those, left out because a flown line touches them (the path, or the return to
    /// launch, which the autopilot flies straight over the buildings).
    pub dropped_on_line: usize,
    /// Vertices of the merged outlines before simplification.
    pub outline_vertices: usize,
}

impl Fence {
    /// Vertices in all polygons.
    pub fn vertices(&self) -> usize {
        self.polygons.iter().map(|p| p.vertices.len()).sum()
    }
}

/// The fence of a path flown at `altitude` on `map`, over the obstacles `overflown` (indices,
/// not fenced: the mission climbs over them); `returns` is a straight return to launch.
pub fn fence(
    map: &Map,
    altitude: f64,
    overflown: &[usize],
    path: &[Point],
    returns: Option<(Point, Point)>,
    options: &FenceOptions,
) -> Fence {
    let mut lines: Vec<(Point, Point)> = path.windows(2).map(|w| (w[0], w[1])).collect();
    if path.len() == 1 {
        lines.push((path[0], path[0]));
    }
    let near: Vec<(Rect, f64)> = map
        .obstacles
        .iter()
        .enumerate()
        .filter(|(i, o)| !overflown.contains(i) && o.height.is_none_or(|h| h >= altitude))
        .map(|(_, o)| o)
        .map(|o| o.rect())
        .filter_map(|r| {
            let d = lines
                .iter()
                .map(|&(a, b)| r.distance_to_segment(a, b))
                .fold(f64::INFINITY, f64::min);
            (d <= options.reach).then_some((r, d))
        })
        .collect();
    lines.extend(returns);
    let mut out = Fence {
        near: near.len(),
        ..Fence::default()
    };
    let groups = groups(&near);
    let (mut outlines, mut counts, mut dists) = (Vec::new(), Vec::new(), Vec::new());
    for g in groups {
        let rects: Vec<Rect> = g.iter().map(|&i| near[i].0).collect();
        let o = union_outline(&rects, TOUCH / 2.0);
        let d = lines
            .iter()
            .map(|&(a, b)| polygon_segment_distance(&o, a, b))
            .fold(f64::INFINITY, f64::min);
        if d < MIN_GAP {
            out.dropped_on_line += g.len();
            continue;
        }
        out.outline_vertices += o.len();
        outlines.push(o);
        counts.push(g.len());
        dists.push(g.iter().map(|&i| near[i].1).fold(f64::INFINITY, f64::min));
    }
    let limits = Limits {
        lines: &lines,
        keep_out: map.clearance.max(MIN_GAP),
        max_growth: options.reach.max(map.clearance),
    };
    let budget = options.max_vertices;
    let mut polys = simplify(&outlines, budget, &limits);
    let mut keep: Vec<usize> = (0..polys.len()).collect();
    if polys.iter().map(Vec::len).sum::<usize>() > budget {
        // Each is as small as it can be: keep the nearest that fit, and simplify them anew
        // (less is then added to each).
        keep.sort_by(|&a, &b| dists[a].total_cmp(&dists[b]));
        let mut used = 0;
        keep.retain(|&i| {
            let fits = used + polys[i].len() <= budget;
            used += if fits { polys[i].len() } else { 0 };
            fits
        });
        keep.sort_unstable();
        let chosen: Vec<Vec<Point>> = keep.iter().map(|&i| outlines[i].clone()).collect();
        polys = simplify(&chosen, budget, &limits);
    }
    let kept: usize = keep.iter().map(|&i| counts[i]).sum();
    out.dropped_for_budget = counts.iter().sum::<usize>() - kept;
    out.polygons = keep
        .iter()
        .zip(polys)
        .map(|(&i, vertices)| FencePolygon {
            vertices,
            obstacles: counts[i],
            distance: dists[i],
        })
        .collect();
    out
}

/// Groups of rectangles that touch (within [`TOUCH`]), each in index order.
fn groups(rects: &[(Rect, f64)]) -> Vec<Vec<usize>> {
    let n = rects.len();
    let mut parent: Vec<usize> = (0..n).collect();
    fn root(p: &mut [usize], mut i: usize) -> usize {
        while p[i] != i {
            p[i] = p[p[i]];
            i = p[i];
        }
        i
    }
    let mut order: Vec<usize> = (0..n).collect();
    order.sort_by(|&a, &b| rects[a].0.x0.total_cmp(&rects[b].0.x0));
    for (k, &i) in order.iter().enumerate() {
        for &j in &order[k + 1..] {
            if rects[j].0.x0 > rects[i].0.x1 + TOUCH {
                break;
            }
            if rects[i].0.distance_to_rect(rects[j].0) <= TOUCH {
                let (a, b) = (root(&mut parent, i), root(&mut parent, j));
                parent[a.max(b)] = a.min(b);
            }
        }
    }
    let mut out: Vec<Vec<usize>> = Vec::new();
    let mut slot = vec![usize::MAX; n];
    for i in 0..n {
        let r = root(&mut parent, i);
        if slot[r] == usize::MAX {
            slot[r] = out.len();
            out.push(Vec::new());
        }
        out[slot[r]].push(i);
    }
    out
}

#[cfg(test)]
mod tests {
    use super::outline::{contains, signed_area2};
    use super::*;
    use crate::world::map::Obstacle;

    /// A street along y = 50 between two rows of 10 m building cells, three per building.
    fn street() -> Map {
        let mut m = Map::new(400.0, 100.0, Point::new(5.0, 50.0), Point::new(395.0, 50.0));
        m.clearance = 2.0;
        for b in 0..12 {
            for c in 0..3 {
                let x = 10.0 + 30.0 * f64::from(b) + 10.0 * f64::from(c) / 1.5;
                m.obstacles.push(Obstacle::new(x, 56.0, 10.0 / 1.5, 10.0));
                m.obstacles.push(Obstacle::new(x, 34.0, 10.0 / 1.5, 10.0));
            }
        }
        m.obstacles.push(Obstacle::new(100.0, 90.0, 5.0, 5.0)); // far from the street
        m
    }

    fn street_path() -> Vec<Point> {
        vec![
            Point::new(5.0, 50.0),
            Point::new(200.0, 50.0),
            Point::new(395.0, 50.0),
        ]
    }

    #[test]
    fn cells_merge_per_building_and_every_footprint_stays_inside() {
        let m = street();
        let opts = FenceOptions {
            max_vertices: 1000,
            reach: 15.0,
        };
        let f = fence(&m, 30.0, &[], &street_path(), None, &opts);
        assert_eq!(f.near, 72, "the far building is not near");
        assert_eq!(f.polygons.len(), 24);
        assert_eq!((f.dropped_for_budget, f.dropped_on_line), (0, 0));
        for p in &f.polygons {
            assert_eq!(p.obstacles, 3);
            assert!(signed_area2(&p.vertices) < 0.0, "clockwise");
        }
        for o in m.obstacles.iter().take(72) {
            let inside = f
                .polygons
                .iter()
                .any(|p| o.rect().corners().iter().all(|&c| contains(&p.vertices, c)));
            assert!(inside, "{o:?} is not fenced whole");
        }
    }

    #[test]
    fn the_budget_keeps_the_nearest_and_counts_the_rest() {
        let m = street();
        let path = vec![Point::new(5.0, 50.0), Point::new(60.0, 50.0)];
        let opts = FenceOptions {
            max_vertices: 12,
            reach: 40.0,
        };
        let f = fence(&m, 30.0, &[], &path, None, &opts);
        assert!(f.vertices() <= 12);
        assert_eq!(f.polygons.len(), 3);
        let kept: usize = f.polygons.iter().map(|p| p.obstacles).sum();
        assert_eq!(kept + f.dropped_for_budget, f.near);
        let farthest_kept = f.polygons.iter().map(|p| p.distance).fold(0.0, f64::max);
        assert!(farthest_kept <= 6.0 + 1e-9, "{farthest_kept}");
        assert!(
            fence(
                &m,
                30.0,
                &[],
                &path,
                None,
                &FenceOptions {
                    max_vertices: 0,
                    reach: 40.0
                }
            )
            .polygons
            .is_empty()
        );
    }

    #[test]
    fn a_return_over_the_roofs_leaves_those_buildings_out() {
        let m = street();
        let opts = FenceOptions {
            max_vertices: 1000,
            reach: 15.0,
        };
        // Straight home from (395, 50) to (5, 62): across the northern row.
        let back = (Point::new(395.0, 50.0), Point::new(5.0, 62.0));
        let f = fence(&m, 30.0, &[], &street_path(), Some(back), &opts);
        assert!(f.dropped_on_line > 0);
        for p in &f.polygons {
            assert!(polygon_segment_distance(&p.vertices, back.0, back.1) >= MIN_GAP);
        }
    }
}
