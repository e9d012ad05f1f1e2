//! The roadmaps the certified search keeps between plans on the same obstacles: a margin's
//! free positions and obstacle corners, bucketed, with what is known of the corners'
//! clearance. Only the start and the goal change while the page's user drags them, and they
//! are the roadmap's two loose points ([`PointGrid::set_loose`]); the positions are those of
//! the same seed, so a kept roadmap gives exactly the plan a new one would.

use crate::geometry::point::Point;
use crate::planner::neighbours::PointGrid;
use crate::world::collision::World;
use std::ops::Range;
use std::sync::Mutex;
use std::sync::atomic::{AtomicUsize, Ordering};

/// Most roadmaps kept: one per margin the search tries, and a few more for other vehicles.
const KEPT: usize = 8;

/// Most roadmap nodes kept in all (about 40 bytes each): a request for millions of positions
/// plans as always, but its roadmaps are not kept.
const KEPT_NODES: usize = 1_000_000;

/// One margin's roadmap, start and goal loose.
#[derive(Debug)]
pub struct Roadmap {
    /// The world of the margin it was built in (its obstacle lists kept alive with it, so that
    /// no other world can be taken for it).
    world: World,
    /// The request's free positions it was built from.
    free: Vec<Point>,
    /// Start, goal, the free positions clear in `world`, then the corner candidates.
    pub grid: PointGrid,
    /// The corner candidates among its nodes.
    pub corners: Corners,
}

/// Where a roadmap's corner candidates are, and what is known of their clearance.
#[derive(Debug)]
pub struct Corners {
    at: Range<usize>,
    /// Per corner candidate: 0 not asked yet, 1 clear, 2 not.
    clear: Vec<u8>,
}

impl Roadmap {
    /// Builds the roadmap of `world` on the request's `free` positions and the `corners`.
    pub fn new(world: &World, free: &[Point], corners: Vec<Point>) -> Roadmap {
        let area = world.area();
        let mut nodes = vec![area.center(), area.center()];
        nodes.extend(free.iter().copied().filter(|&p| world.point_free(p)));
        let at = nodes.len()..nodes.len() + corners.len();
        nodes.extend(corners);
        Roadmap {
            world: world.clone(),
            free: free.to_vec(),
            grid: PointGrid::with_loose(nodes, area, 2),
            corners: Corners {
                clear: vec![0; at.len()],
                at,
            },
        }
    }
}

impl Corners {
    /// Whether node `v`, at `p`, may join a search in `world` (the roadmap's): a corner
    /// candidate only when it is clear (asked of the world once over all the plans that keep
    /// the roadmap), every other node always.
    pub fn usable(&mut self, v: usize, p: Point, world: &World) -> bool {
        if !self.at.contains(&v) {
            return true;
        }
        let known = &mut self.clear[v - self.at.start];
        if *known == 0 {
            *known = if world.point_free(p) { 1 } else { 2 };
        }
        *known == 1
    }
}

/// The kept roadmaps of a [`crate::Planner`].
#[derive(Debug, Default)]
pub struct Roadmaps {
    kept: Mutex<Vec<Roadmap>>,
    /// Plans that found their roadmap kept.
    hits: AtomicUsize,
}

impl Roadmaps {
    /// The kept roadmap of `world` (same obstacles, area and clearance) on `free`, taken out
    /// until [`Roadmaps::put`] gives it back, or one built by `build`.
    pub fn take(&self, world: &World, free: &[Point], build: impl FnOnce() -> Roadmap) -> Roadmap {
        let found = {
            let mut kept = self.kept();
            kept.iter()
                .position(|r| r.world.same_as(world) && r.free == free)
                .map(|i| kept.remove(i))
        };
        match found {
            Some(r) => {
                self.hits.fetch_add(1, Ordering::Relaxed);
                r
            }
            None => build(),
        }
    }

    /// Keeps `roadmap` (the most recent first), dropping the oldest past [`KEPT`] roadmaps
    /// or [`KEPT_NODES`] nodes.
    pub fn put(&self, roadmap: Roadmap) {
        let mut kept = self.kept();
        kept.insert(0, roadmap);
        let mut nodes = 0;
        let keep = kept
            .iter()
            .take(KEPT)
            .take_while(|r| {
                nodes += r.grid.points().len();
                nodes <= KEPT_NODES
            })
            .count();
        kept.truncate(keep);
    }

    /// Forgets every roadmap (the obstacles changed).
    pub fn clear(&self) {
        self.kept().clear();
    }

    /// How many plans found their roadmap kept, so far.
    pub fn hits(&self) -> usize {
        self.hits.load(Ordering::Relaxed)
    }

    /// The list (a plan that panicked while holding it left it as it was: still usable).
    fn kept(&self) -> std::sync::MutexGuard<'_, Vec<Roadmap>> {
        self.kept.lock().unwrap_or_else(|e| e.into_inner())
    }
}
