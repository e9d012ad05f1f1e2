//! The certified search's edge tests in one margin's world: an edge between two positions
//! keeps the margin (clear in the margin's world), an edge that leaves the start or reaches
//! the goal keeps it past its first metres ([`EdgeTests::clear`]); the roadmap search and the
//! shortcut after it test their edges this way, each edge first against the buildings that
//! blocked the latest ones ([`Blockers`]).

use crate::geometry::point::Point;
use crate::planner::certified::roadmap::shortcut;
use crate::world::collision::World;

/// How many of the buildings that blocked a search's latest edges [`Blockers`] keeps.
const BLOCKERS_KEPT: usize = 4;

/// The edge tests of one search (or shortcut) in one margin, with the buildings that blocked
/// its latest edges in each of its two worlds.
pub(super) struct EdgeTests<'w> {
    margin: f64,
    /// The margin's world: the map's obstacles kept `margin` farther.
    wide: &'w World,
    /// The map's world.
    world: &'w World,
    blocked_wide: Blockers,
    blocked_near: Blockers,
}

impl<'w> EdgeTests<'w> {
    /// The tests of `margin`, whose world is `wide`, on the map's `world`.
    pub(super) fn new(margin: f64, wide: &'w World, world: &'w World) -> Self {
        EdgeTests {
            margin,
            wide,
            world,
            blocked_wide: Blockers::default(),
            blocked_near: Blockers::default(),
        }
    }

    /// The edge `a b` can be taken; `a_end` and `b_end` say whether `a` and `b` are the start
    /// or the goal. Between two positions: clear in the margin's world. From or to an end
    /// (`a` first when both are): as [`EdgeTests::end_edge_free`].
    pub(super) fn clear(&mut self, a: Point, b: Point, a_end: bool, b_end: bool) -> bool {
        match (a_end, b_end) {
            (true, _) => self.end_edge_free(a, b),
            (false, true) => self.end_edge_free(b, a),
            (false, false) => self.blocked_wide.segment_free(self.wide, a, b),
        }
    }

    /// An edge from the start or to the goal (`end`): clear in the map's world, and keeping
    /// the margin (clear in the margin's world) past the first `2 × margin` metres from the
    /// end, where the end's own neighbourhood may be narrower than the margin. Tried first
    /// against the buildings that blocked the latest such edges in the map's world (blocked
    /// there, it is blocked in the margin's world, which keeps more).
    fn end_edge_free(&mut self, end: Point, other: Point) -> bool {
        if self.blocked_near.blocks(self.world, end, other) {
            return false;
        }
        if self.wide.segment_free(end, other) {
            return true;
        }
        if !self.blocked_near.segment_free(self.world, end, other) {
            return false;
        }
        let len = end.distance(other);
        let reach = end_reach(self.margin);
        len <= reach || self.wide.segment_free(end.lerp(other, reach / len), other)
    }
}

/// How far from the start or the goal an edge of a search keeping `margin` may come nearer
/// the buildings than the margin ([`EdgeTests::end_edge_free`]), metres.
pub(super) fn end_reach(margin: f64) -> f64 {
    2.0 * margin
}

/// [`shortcut`] of a path from the start to the goal, every new edge tested by `tests`.
pub(super) fn shortcut_ends(polygon: &[Point], mut tests: EdgeTests) -> Vec<Point> {
    let n = polygon.len();
    shortcut(polygon, |i, j| {
        tests.clear(polygon[i], polygon[j], i == 0, j + 1 == n)
    })
}

/// The obstacles that blocked a search's latest edges in one world, the most recent first.
/// The edges a search tests one after another often meet the same building (the edges
/// toward the goal from one neighbourhood, a corner's edges across its own block): an edge
/// is tried against these before its walk through the grid. Exact: an edge within the
/// clearance of any obstacle is blocked.
#[derive(Default)]
struct Blockers {
    recent: [usize; BLOCKERS_KEPT],
    len: usize,
}

impl Blockers {
    /// One of the kept obstacles blocks `a b` in `world`.
    fn blocks(&self, world: &World, a: Point, b: Point) -> bool {
        self.recent[..self.len]
            .iter()
            .any(|&i| world.rect_hits_segment(i, a, b))
    }

    /// [`World::segment_free`], the kept obstacles tried first, the one found blocking kept.
    fn segment_free(&mut self, world: &World, a: Point, b: Point) -> bool {
        if self.blocks(world, a, b) {
            return false;
        }
        match world.segment_hit(a, b) {
            None => true,
            Some(None) => false,
            Some(Some(i)) => {
                self.recent.copy_within(..BLOCKERS_KEPT - 1, 1);
                self.recent[0] = i;
                self.len = (self.len + 1).min(BLOCKERS_KEPT);
                false
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::world::map::{Map, Obstacle};
    use rand::{RngExt, SeedableRng};
    use rand_chacha::ChaCha8Rng;

    /// The kept blockers change no answer: every edge of a walk over a city of blocks, near
    /// and far, answers as the world's own test, and the kept ones do block some.
    #[test]
    fn kept_blockers_answer_as_the_world() {
        let mut m = Map::new(200.0, 150.0, Point::new(2.0, 2.0), Point::new(198.0, 148.0));
        m.clearance = 0.5;
        for i in 0..8 {
            for j in 0..6 {
                let o = Obstacle::new(8.0 + 24.0 * i as f64, 6.0 + 24.0 * j as f64, 14.0, 12.0);
                m.obstacles.push(o);
            }
        }
        let world = World::new(&m);
        let wide = world.grown(1.5);
        let mut rng = ChaCha8Rng::seed_from_u64(3);
        let mut next = || rng.random_range(0.0..1.0);
        let (mut kept, mut hits, mut blocked) = (Blockers::default(), 0, 0);
        let mut a = Point::new(2.0, 2.0);
        for step in 0..4000 {
            // A walk that stays in one neighbourhood for a while, as a search does.
            if step % 50 == 0 {
                a = Point::new(next() * 200.0, next() * 150.0);
            }
            let reach = if step % 3 == 0 { 150.0 } else { 25.0 };
            let b = Point::new(
                (a.x + (next() - 0.5) * reach).clamp(-1.0, 201.0),
                (a.y + (next() - 0.5) * reach).clamp(-1.0, 151.0),
            );
            let w = if step % 2 == 0 { &world } else { &wide };
            hits += usize::from(kept.blocks(w, a, b));
            let free = w.segment_free(a, b);
            blocked += usize::from(!free);
            assert_eq!(kept.segment_free(w, a, b), free, "{a:?} {b:?}");
        }
        assert!(
            blocked > 1000 && hits > 300,
            "{blocked} blocked, {hits} by a kept one"
        );
    }
}
