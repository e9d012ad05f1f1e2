//! The corner indices the certified search keeps between plans on the same obstacles: for one
//! margin's world, the obstacle corner candidates that are clear in it, bucketed. They depend
//! on the obstacles alone (not on the seed, the positions, the start or the goal), so each
//! plan's roadmap joins its own start, goal and free positions to a kept index
//! ([`PointGrid::joined`]) instead of bucketing every corner again, and the plan is exactly the
//! one a new index would give. [`crate::Planner::prepare`] builds them with the obstacle index.

use crate::geometry::point::Point;
use crate::planner::certified::parts::Parts;
use crate::planner::certified::reach::CORNER_OFFSET;
use crate::planner::neighbours::PointGrid;
use crate::world::collision::World;
use std::sync::atomic::{AtomicUsize, Ordering};
use std::sync::{Arc, Mutex, OnceLock};

/// Most corner indices kept: one per margin the search tries, and a few more for other
/// vehicles.
const KEPT: usize = 8;

/// Most corners kept in all (about 20 bytes each): a map of millions of obstacles plans as
/// always, but its indices are not kept.
const KEPT_CORNERS: usize = 1_000_000;

/// One margin's corner candidates that are clear in its world, bucketed.
#[derive(Debug)]
pub struct CornerIndex {
    /// The world of the margin it was built in (its obstacle lists kept alive with it, so that
    /// no other world can be taken for it).
    world: World,
    /// The clear corners, in the order of [`crate::planner::certified::search::corner_candidates`], in
    /// buckets sized for `sized_for` points.
    pub grid: PointGrid,
    /// How many points (corners and a plan's positions) its buckets were sized for.
    sized_for: usize,
    /// The connected parts of the margin's free area, built when a search first needs them.
    parts: OnceLock<Option<Parts>>,
}

impl CornerIndex {
    /// The index of `corners` (those clear in `world`), its buckets sized for them and about
    /// `positions` more points.
    pub fn new(world: &World, corners: Vec<Point>, positions: usize) -> CornerIndex {
        // Made distinct first: each corner's check scans the obstacles near it, which for
        // stacked obstacles are all of them.
        let clear: Vec<Point> = distinct(corners)
            .into_iter()
            .filter(|&p| world.point_free(p))
            .collect();
        let sized_for = clear.len() + positions + 2;
        CornerIndex {
            world: world.clone(),
            grid: PointGrid::sized_for(clear, world.area(), 0, sized_for),
            sized_for,
            parts: OnceLock::new(),
        }
    }

    /// The connected parts of the margin's free area ([`Parts`]), built on the first call
    /// (`None`: the map's grid of edges is too large for them).
    pub fn parts(&self) -> Option<&Parts> {
        self.parts.get_or_init(|| Parts::new(&self.world)).as_ref()
    }

    /// [`CornerIndex::parts`] if an earlier search built them, without building them.
    pub fn parts_built(&self) -> Option<&Parts> {
        self.parts.get().and_then(Option::as_ref)
    }

    /// The roadmap of a plan: `front` (the plan's start, goal and free positions, the first
    /// two loose) then the corners, each point keeping its index whichever way it is built.
    /// Joined to the kept buckets when they suit that many points (a few per bucket), else
    /// bucketed anew.
    pub fn roadmap(&self, front: Vec<Point>) -> PointGrid {
        let total = front.len() + self.grid.points().len();
        if total <= 2 * self.sized_for {
            PointGrid::joined(front, 2, &self.grid)
        } else {
            let mut nodes = front;
            nodes.extend_from_slice(self.grid.points());
            PointGrid::with_loose(nodes, self.world.area(), 2)
        }
    }
}

/// Corners in one square of this side (metres) are one roadmap position: obstacles stacked
/// on one spot (30,000 copies of one building, a 780 kB map, took 22 s to plan) give one
/// corner there, not thousands in one bucket, each searched against all the others.
const CORNER_CELL: f64 = CORNER_OFFSET / 2.0;

/// `points` less those in a [`CORNER_CELL`] square that an earlier point holds, in order.
fn distinct(points: Vec<Point>) -> Vec<Point> {
    let cell = |v: f64| (v / CORNER_CELL).floor() as i64;
    let mut keyed: Vec<(i64, i64, usize)> = points
        .iter()
        .enumerate()
        .map(|(i, p)| (cell(p.x), cell(p.y), i))
        .collect();
    // Sorted by square, then by position in `points`: the first of each square is kept.
    keyed.sort_unstable();
    let mut keep = vec![false; points.len()];
    for (j, k) in keyed.iter().enumerate() {
        if j == 0 || (keyed[j - 1].0, keyed[j - 1].1) != (k.0, k.1) {
            keep[k.2] = true;
        }
    }
    points
        .into_iter()
        .zip(keep)
        .filter_map(|(p, k)| k.then_some(p))
        .collect()
}

/// The kept corner indices of a [`crate::Planner`].
#[derive(Debug, Default)]
pub struct CornerIndices {
    kept: Mutex<Vec<Arc<CornerIndex>>>,
    /// Plans that found their corner index kept.
    hits: AtomicUsize,
}

impl CornerIndices {
    /// The kept corner index of `world` (same obstacles, area and clearance), or the one
    /// `build` gives, then kept.
    pub fn index(&self, world: &World, build: impl FnOnce() -> CornerIndex) -> Arc<CornerIndex> {
        if let Some(found) = self.kept().iter().find(|r| r.world.same_as(world)) {
            self.hits.fetch_add(1, Ordering::Relaxed);
            return Arc::clone(found);
        }
        let built = Arc::new(build());
        self.put(Arc::clone(&built));
        built
    }

    /// Keeps `index` (the most recent first), dropping the oldest past [`KEPT`] indices or
    /// [`KEPT_CORNERS`] corners.
    fn put(&self, index: Arc<CornerIndex>) {
        let mut kept = self.kept();
        kept.insert(0, index);
        let mut corners = 0;
        let keep = kept
            .iter()
            .take(KEPT)
            .take_while(|r| {
                corners += r.grid.points().len();
                corners <= KEPT_CORNERS
            })
            .count();
        kept.truncate(keep);
    }

    /// Forgets every index (the obstacles changed).
    pub fn clear(&self) {
        self.kept().clear();
    }

    /// How many plans found their corner index kept, so far.
    pub fn hits(&self) -> usize {
        self.hits.load(Ordering::Relaxed)
    }

    /// The list (a plan that panicked while holding it left it as it was: still usable).
    fn kept(&self) -> std::sync::MutexGuard<'_, Vec<Arc<CornerIndex>>> {
        self.kept.lock().unwrap_or_else(|e| e.into_inner())
    }
}
