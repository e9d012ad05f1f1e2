//! The certified mode's search (Steps 3 to 9 past the paper): a roadmap over the free
//! positions and the obstacles' corners, searched with lazy A* while keeping a margin from the
//! buildings, densified on its own when it finds no path, then the flyable fit
//! ([`crate::planner::certified::fit`]) under the vehicle's curvature bound.
//!
//! * **Corners as positions.** With rectangle obstacles, a shortest path bends only at
//!   obstacle corners; the corner of every margin-inflated obstacle (pushed a hair outward)
//!   joins the random positions, so a gap narrower than the grid step `Δ` is never hidden by
//!   the grid and the path is close to the shortest one without tuning `L`.
//! * **Margins that give way.** The path first keeps [`crate::PlanRequest::margin`] from every
//!   obstacle (room for the arcs of the turns), then a margin that fits the vehicle's turn,
//!   then half, then none; the start and the goal join the roadmap whatever their own
//!   clearance. The first margin whose path can be flown wins and is reported.
//! * **Densification.** While no path is found, more positions are drawn (each round doubles
//!   them, from a stream derived from the seed) within a budget of positions, so the same seed
//!   gives the same result on every target.

use crate::geometry::point::Point;
use crate::planner::certified::corners::{CornerIndex, CornerIndices};
use crate::planner::certified::edges::{EdgeTests, end_reach, shortcut_ends};
use crate::planner::certified::fit::{FlyableFit, RADIUS_SAFETY, TooTight, fit_flyable};
use crate::planner::certified::heading::{
    CHORD_TURN, EXPANSION_BUDGET, FIRST_TRY_BUDGET, Guide, PROBE_BUDGET, RESCUE_BUDGET, Unreached,
    guide_for, heading_search,
};
use crate::planner::certified::reach::{CORNER_OFFSET, HEADING_SKIN, turn_margin};
use crate::planner::certified::roadmap::shortest_path;
use crate::planner::certified::slower;
use crate::planner::certified::walled_off::certainly_apart;
use crate::planner::neighbours::PointGrid;
use crate::planner::sampling::grid_positions;
use crate::world::collision::World;
use crate::world::map::Map;
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;
use std::sync::Arc;

/// Most positions the densification may draw in all (on top of the request's `L`).
pub const DENSIFY_BUDGET: usize = 64_000;

/// A roadmap search that has tested this many edges without reaching the goal asks whether
/// the margin's world parts the start from the goal ([`crate::planner::certified::parts`]);
/// on the 2,750 city lines of Berlin, Boston and Paris, 99 % of the searches that find a path
/// test fewer than 2,200 edges, and the median of those that find none tests 9,400.
const PARTS_AFTER: usize = 1024;

/// Most edges the roadmap search of a margin above none tests before that margin is given
/// up: the searches that find no path in a margin's world that the parts do not prove apart
/// (a goal whose own neighbourhood is narrower than the margin, joined by no roadmap edge)
/// test 9,500 edges on Paris's lines and take 15 to 60 ms; every search that finds its path
/// tests fewer than 3,400 on the 2,750 city lines of Berlin, Boston and Paris.
const MARGIN_SEARCH_BUDGET: usize = 4096;

/// The stream index of densification round `r` (kept apart from the request's own stream).
const DENSIFY_STREAM: u64 = 0x9e37_79b9_7f4a_7c15;

/// The inputs of one search.
#[derive(Clone, Copy)]
pub struct Search<'a> {
    /// The validated map.
    pub map: &'a Map,
    /// Its world (clearance only).
    pub world: &'a World,
    /// The world the flyable curve is proven in (`world`, or stricter).
    pub proof_world: &'a World,
    /// Free positions of Steps 3 and 4.
    pub free: &'a [Point],
    /// The margins' clear obstacle corners kept from earlier plans on the same obstacles.
    pub corner_indices: &'a CornerIndices,
    /// Spline degree.
    pub degree: usize,
    /// Roadmap neighbours per node.
    pub neighbours: usize,
    /// The margin asked for, metres.
    pub margin: f64,
    /// The curvature bound, 1/m (`u_max / v`): the curvature flown at cruise speed.
    pub kappa_max: f64,
    /// The tightest curvature the vehicle may fly by slowing down, 1/m (at least
    /// `kappa_max`; equal to it for a vehicle held at one speed): where the polygon cannot be
    /// filleted at `1 / kappa_max`, smaller radii down to `1 / kappa_top` are tried
    /// ([`crate::planner::certified::slower`]) before the heading search.
    pub kappa_top: f64,
    /// `Δ`: the grid of the densification positions.
    pub step: f64,
    /// The request's seed.
    pub seed: u64,
    /// Record the edges tested.
    pub record: bool,
}

/// Why the search found no path.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Unjoined {
    /// None exists: the goal is walled off from the start ([`certainly_apart`]).
    Apart,
    /// None was found through every obstacle corner and [`DENSIFY_BUDGET`] more positions.
    Exhausted,
}

/// What the search found.
pub struct Found {
    /// The roadmap path (before shortcutting) of the winning attempt.
    pub path: Vec<Point>,
    /// The shortcut polygon.
    pub short: Vec<Point>,
    /// The flyable fit, or why the best polygon could not be flown.
    pub fit: Result<FlyableFit, TooTight>,
    /// The margin the winning path keeps.
    pub margin: f64,
    /// Roadmap edges tested over every attempt.
    pub edges_tested: usize,
    /// The edges of the winning attempt, when recorded.
    pub edges: Vec<[Point; 2]>,
    /// Positions the roadmap held (free samples, densification and corner candidates).
    pub nodes: usize,
    /// Densification rounds run.
    pub densify_rounds: usize,
    /// Poses the heading search expanded over all its tries (0: the roadmap's path was flown).
    pub heading_expansions: usize,
}

impl Search<'_> {
    /// Runs every attempt until one gives a flyable curve; an error when no attempt found a
    /// path, saying whether none can exist.
    pub fn run(&self) -> Result<Found, Unjoined> {
        let mut edges_tested = 0;
        // Every margin's found path whose polygon did not fit, widest margin first.
        let mut unfit: Vec<Found> = Vec::new();
        for margin in self.margins() {
            let Some(mut found) = self.attempt(margin, false, &mut edges_tested) else {
                continue;
            };
            found.edges_tested = edges_tested;
            if found.fit.is_ok() {
                return Ok(found);
            }
            unfit.push(found);
        }
        if unfit.is_empty() {
            // No margin gave a path. Where a flood fill of the free area proves none exists (a
            // walled-off courtyard), say so; else densify where the roadmap is least
            // constrained.
            if certainly_apart(self.world, self.map.start, self.map.goal) {
                return Err(Unjoined::Apart);
            }
            unfit.extend(self.attempt(0.0, true, &mut edges_tested));
        }
        // A vehicle that may slow flies a polygon at a smaller radius (every margin tried at
        // the cruise radius first, so a plan that flies at cruise costs what it did).
        let slowed = unfit.iter().enumerate().find_map(|(i, found)| {
            slower::tighter_fit(self, &found.short, self.proof_world).map(|fit| (i, fit))
        });
        if let Some((i, fit)) = slowed {
            let mut found = unfit.swap_remove(i);
            found.fit = Ok(fit);
            found.edges_tested = edges_tested;
            return Ok(found);
        }
        let best = unfit.into_iter().next();
        if let Some(b) = best.as_ref().filter(|b| b.fit.is_err())
            && let Some(mut found) = self.turning().or_else(|| slower::tightest_turning(self))
        {
            // A path exists but its polygon cannot be filleted: search over the heading.
            found.edges_tested = edges_tested;
            found.nodes = b.nodes;
            found.densify_rounds = b.densify_rounds;
            return Ok(found);
        }
        best.map(|mut b| {
            b.edges_tested = edges_tested;
            b
        })
        .ok_or(Unjoined::Exhausted)
    }

    /// The path that keeps no margin (the shortest), flown at the cruise radius or a smaller
    /// one ([`slower`]): for a vehicle that may slow, where the path of a wider margin went a
    /// long way round. `None` when there is none, or the vehicle may not slow.
    pub(super) fn shortest_slowed(&self) -> Option<Found> {
        if self.kappa_top <= self.kappa_max || self.kappa_top.is_nan() || self.degree < 2 {
            return None;
        }
        let mut tested = 0;
        let mut found = self.attempt(0.0, false, &mut tested)?;
        found.edges_tested = tested;
        if found.fit.is_err() {
            found.fit = Ok(slower::tighter_fit(self, &found.short, self.proof_world)?);
        }
        Some(found)
    }

    /// The margins tried, widest first, ending with none.
    fn margins(&self) -> Vec<f64> {
        margins(self.margin, self.kappa_max)
    }

    /// The world of each margin the search tries, and its clear obstacle corners
    /// ([`CornerIndex`]), built now and kept (as [`crate::Planner::prepare`] builds the obstacle
    /// index), for about `positions` free positions.
    pub fn prepare(
        world: &World,
        corner_indices: &CornerIndices,
        margin: f64,
        kappa_max: f64,
        positions: usize,
    ) {
        for m in margins(margin, kappa_max) {
            let wide = margin_world(world, m);
            let path_world = wide.as_ref().unwrap_or(world);
            corner_indices.index(path_world, || {
                CornerIndex::new(path_world, corner_candidates(path_world), positions)
            });
        }
    }

    /// One margin: roadmap (densified while it has no path, when `densify`), shortcut,
    /// flyable fit.
    fn attempt(&self, margin: f64, densify: bool, edges_tested: &mut usize) -> Option<Found> {
        let wide = margin_world(self.world, margin);
        let path_world = wide.as_ref().unwrap_or(self.world);
        let (start, goal) = (self.map.start, self.map.goal);
        // The straight move is the shortest path whenever it is clear: the search's first
        // entry is that edge (no other has a lower cost), so the roadmap need not be built.
        let mut tests = EdgeTests::new(margin, path_world, self.world);
        *edges_tested += 1;
        if tests.clear(start, goal, true, false) {
            let edges = if self.record {
                vec![[start, goal]]
            } else {
                Vec::new()
            };
            return Some(self.shortcut_and_fit(vec![start, goal], edges, 2, path_world, margin, 0));
        }
        // The roadmap of this margin: start, goal (two loose points) and the free positions
        // clear in it, joined to the margin's clear obstacle corners, bucketed once for the
        // obstacles and kept ([`CornerIndices`]).
        let corners = self.corner_index(path_world);
        // Where the margin's world parts the goal from the start, no roadmap path exists
        // (what densifying needs to know is proven otherwise, by `certainly_apart`): asked
        // at once where an earlier search built the parts, else after `PARTS_AFTER` edges.
        let reach = end_reach(margin);
        let apart = |parts: Option<&crate::planner::certified::parts::Parts>| {
            !densify && parts.is_some_and(|p| p.apart(start, goal, reach))
        };
        if apart(corners.parts_built()) {
            return None;
        }
        let mut front = vec![start, goal];
        front.extend(
            self.free
                .iter()
                .copied()
                .filter(|&p| path_world.point_free(p)),
        );
        let roadmap = corners.roadmap(front);
        let mut drawn = self.free.len().max(64);
        let mut rounds = 0;
        let mut dense: Option<PointGrid> = None;
        let (mut asked, mut parted) = (0, false);
        loop {
            let grid = dense.as_ref().unwrap_or(&roadmap);
            // Nodes 0 and 1 are the start and the goal.
            let clear = |u: usize, v: usize| {
                asked += 1;
                if asked == PARTS_AFTER {
                    parted = apart(corners.parts());
                }
                // A margin is a preference: its search's work is bounded (the last margin's,
                // none, is not: densifying needs to know that it found nothing).
                parted |= margin > 0.0 && asked > MARGIN_SEARCH_BUDGET;
                let pts = grid.points();
                !parted && tests.clear(pts[u], pts[v], u < 2, v < 2)
            };
            let search = shortest_path(grid, self.neighbours, self.record, clear);
            // The straight edge, tested above, is the search's first too.
            *edges_tested += search.tested.saturating_sub(1);
            if !search.path.is_empty() {
                let pts = grid.points();
                let path = search.path.iter().map(|&v| pts[v as usize]).collect();
                let edges = search
                    .edges_tested
                    .iter()
                    .map(|&(a, b)| [pts[a as usize], pts[b as usize]])
                    .collect();
                break Some(self.shortcut_and_fit(
                    path,
                    edges,
                    pts.len(),
                    path_world,
                    margin,
                    rounds,
                ));
            }
            if !densify || drawn > DENSIFY_BUDGET {
                break None;
            }
            // Densify: as many positions again as the roadmap has, from a derived stream.
            let mut nodes = grid.points().to_vec();
            let mut rng = ChaCha8Rng::seed_from_u64(
                self.seed ^ DENSIFY_STREAM.wrapping_mul(rounds as u64 + 1),
            );
            let mut fresh = Vec::new();
            grid_positions(
                &mut rng,
                path_world.area(),
                self.step.min(densify_step(path_world)),
                drawn,
                &mut fresh,
            );
            nodes.extend(fresh.into_iter().filter(|&p| path_world.point_free(p)));
            dense = Some(PointGrid::new(nodes, path_world.area()));
            drawn *= 2;
            rounds += 1;
        }
    }

    /// The clear obstacle corners of `path_world` (a margin's world), kept or built.
    fn corner_index(&self, path_world: &World) -> Arc<CornerIndex> {
        self.corner_indices.index(path_world, || {
            CornerIndex::new(path_world, corner_candidates(path_world), self.free.len())
        })
    }

    /// The heading search ([`crate::planner::certified::heading`]) with arcs of the fit's radius, in the
    /// proof world grown by the search's chords' sagitta and a skin, then the flyable fit of
    /// its polygon (whose fillets are the search's arcs).
    pub(super) fn turning(&self) -> Option<Found> {
        self.turning_within(FIRST_TRY_BUDGET, PROBE_BUDGET)
    }

    /// [`Search::turning`] without its first round of small budgets, for the speeds a report
    /// of a plan not flyable tries: most of them fly nowhere, and where the first try seals the
    /// start in, the first round's searches from the goal and their guide are work for nothing.
    pub(super) fn turning_unprobed(&self) -> Option<Found> {
        self.turning_within(FIRST_TRY_BUDGET, FIRST_TRY_BUDGET)
    }

    /// [`Search::turning`] with a first try of at most `first_try` expansions, every try first
    /// run with at most `probe` (no such round when `probe` is at least `first_try`).
    fn turning_within(&self, first_try: usize, probe: usize) -> Option<Found> {
        let radius = RADIUS_SAFETY / self.kappa_max;
        let sagitta = radius * CHORD_TURN.powi(2) / 8.0;
        let grown = self
            .world
            .grown(self.proof_world.clearance() + HEADING_SKIN + sagitta);
        let world = if grown.point_free(self.map.start) && grown.point_free(self.map.goal) {
            &grown
        } else {
            self.proof_world
        };
        let mut expansions = 0;
        // A path from the heading search's pose lattice fitted, or why there is none.
        let (start, goal) = (self.map.start, self.map.goal);
        let mut fitted = |world: &World, turn_at_start, from_goal, budget, guide: &Guide| {
            let (a, b) = if from_goal {
                (goal, start)
            } else {
                (start, goal)
            };
            let found =
                heading_search(world, a, b, radius, turn_at_start, budget, guide).map_err(|e| {
                    expansions += e.expanded;
                    match e.why {
                        Unreached::Sealed => Miss::Sealed,
                        Unreached::OutOfBudget => Miss::OutOfBudget,
                    }
                })?;
            expansions += found.expansions;
            let mut polygon = found.polygon;
            if from_goal {
                polygon.reverse();
            }
            let fit = fit_flyable(
                &polygon,
                self.degree,
                self.kappa_max,
                self.proof_world,
                self.world,
            );
            if fit.is_ok() {
                Ok((polygon, fit))
            } else {
                Err(Miss::Unfit)
            }
        };
        // Leaving the start along a straight first. Where that finds no curve, a cubic (which
        // can follow an arc from its clamped end) may leave the start on a turn, or reach the
        // goal on one (searched from the goal, then reversed), in a world grown less (a start in
        // a pocket has centimetres to spare): by the chords' sagitta, then by nothing, the fit
        // proving the curve as always. Where every pose the start reaches was expanded (the
        // start is sealed in on the lattice), the search from the goal is not tried: it would
        // spend its whole budget in the open.
        //
        // The tries run in rounds of growing budgets: first each with `probe` (a search that
        // finds its curve within it finds the same one with more), then the first try with
        // `first_try` and the rescues with [`RESCUE_BUDGET`], then the first try with the whole
        // budget. A start or goal in a pocket is so rescued in milliseconds, where the first try
        // would spend its whole part of the budget before the rescues had their turn. The curve
        // differs from that of the rounds without the probe only where the first try or an
        // earlier rescue needs more than the probe and a later rescue less (on none of the
        // 2,750 city lines of Berlin, Boston and Paris).
        let guide = guide_for(world, start, goal, radius);
        // The world the rescues search first, the first search's guide serving it too unless it
        // walled the start off; the search from the goal has its own; each is made when first
        // needed.
        let mut thin = None;
        let mut own = None;
        let mut backward = None;
        let probe = probe.min(first_try);
        let rounds: &[(usize, usize)] = if probe < first_try {
            &[(probe, probe), (first_try, RESCUE_BUDGET)]
        } else {
            &[(first_try, RESCUE_BUDGET)]
        };
        let mut result = None;
        // Why the first try found nothing, so far.
        let mut first_miss = Miss::OutOfBudget;
        for (round, &(first_budget, rescue_budget)) in rounds.iter().enumerate() {
            if round == 0 || first_miss == Miss::OutOfBudget {
                match fitted(world, false, false, first_budget, &guide) {
                    Ok(found) => {
                        result = Some(found);
                        break;
                    }
                    Err(miss) => first_miss = miss,
                }
            }
            if self.degree != 3 {
                continue;
            }
            let thin = &*thin
                .get_or_insert_with(|| self.world.grown(self.proof_world.clearance() + sagitta));
            let forward = if guide.walled_off(start) {
                &*own.get_or_insert_with(|| guide_for(thin, start, goal, radius))
            } else {
                &guide
            };
            result = [thin, self.proof_world].into_iter().find_map(|w| {
                match fitted(w, true, false, rescue_budget, forward) {
                    Ok(r) => Some(r),
                    Err(Miss::Sealed) => None,
                    Err(_) => {
                        let g =
                            backward.get_or_insert_with(|| guide_for(thin, goal, start, radius));
                        fitted(w, true, true, rescue_budget, g).ok()
                    }
                }
            });
            if result.is_some() {
                break;
            }
        }
        if result.is_none() && first_miss == Miss::OutOfBudget {
            result = fitted(world, false, false, EXPANSION_BUDGET, &guide).ok();
        }
        let (polygon, fit) = result?;
        Some(Found {
            path: polygon.clone(),
            short: polygon,
            fit,
            margin: 0.0,
            edges_tested: 0,
            edges: Vec::new(),
            nodes: 0,
            densify_rounds: 0,
            heading_expansions: expansions,
        })
    }

    /// The roadmap's `path` shortcut and fitted; `edges` tested, of a roadmap of `nodes`.
    fn shortcut_and_fit(
        &self,
        path: Vec<Point>,
        edges: Vec<[Point; 2]>,
        nodes: usize,
        path_world: &World,
        margin: f64,
        rounds: usize,
    ) -> Found {
        let short = shortcut_ends(&path, EdgeTests::new(margin, path_world, self.world));
        let fit = fit_flyable(
            &short,
            self.degree,
            self.kappa_max,
            self.proof_world,
            path_world,
        );
        Found {
            path,
            short,
            fit,
            margin,
            edges_tested: 0,
            edges,
            nodes,
            densify_rounds: rounds,
            heading_expansions: 0,
        }
    }
}

/// Why a heading search gave no flyable curve.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum Miss {
    /// It expanded every pose the start reaches.
    Sealed,
    /// It spent its budget.
    OutOfBudget,
    /// It found a path the fit could not fly.
    Unfit,
}

/// The margins a search keeping `margin` for a vehicle of curvature bound `kappa_max` tries,
/// widest first, ending with none.
fn margins(margin: f64, kappa_max: f64) -> Vec<f64> {
    let turn = turn_margin(kappa_max);
    let mut out = vec![margin];
    if turn > margin {
        out.push(turn);
    }
    out.extend([margin / 2.0, 0.0]);
    let mut seen: Vec<f64> = Vec::new();
    out.retain(|&m| {
        let fresh = m.is_finite() && m >= 0.0 && !seen.iter().any(|&s| (s - m).abs() < 1e-9);
        seen.push(m);
        fresh
    });
    out
}

/// The world that keeps `margin` more than `world` (`None`: `world` itself, no margin).
fn margin_world(world: &World, margin: f64) -> Option<World> {
    (margin > 0.0).then(|| world.grown(world.clearance() + margin))
}

/// The grid of densification positions: fine enough for narrow passages (an eighth of the
/// area's shorter side over 64, at least a centimetre).
fn densify_step(world: &World) -> f64 {
    let a = world.area();
    (a.width().min(a.height()) / 512.0).max(1e-2)
}

/// The four corners of every inflated obstacle of `world`, pushed [`CORNER_OFFSET`] outward
/// along the diagonal, inside the area; whether each is free is left to its index
/// ([`CornerIndex::new`]).
pub fn corner_candidates(world: &World) -> Vec<Point> {
    let d = world.clearance() + CORNER_OFFSET;
    let area = world.area();
    let mut out = Vec::with_capacity(world.obstacles().len() * 4);
    for r in world.obstacles() {
        for (x, sx) in [(r.x0, -1.0), (r.x1, 1.0)] {
            for (y, sy) in [(r.y0, -1.0), (r.y1, 1.0)] {
                let p = Point::new(x + sx * d, y + sy * d);
                if area.contains(p) {
                    out.push(p);
                }
            }
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::planner::certified::fit::curvature_violation;
    use crate::world::check::{CONTINUOUS_TOLERANCE, first_continuous_hit};
    use crate::world::map::Obstacle;

    fn search<'a>(map: &'a Map, world: &'a World, free: &'a [Point], kappa_max: f64) -> Search<'a> {
        Search {
            map,
            world,
            proof_world: world,
            free,
            // A test's few searches keep their corners for the test's whole run.
            corner_indices: Box::leak(Box::default()),
            degree: 3,
            neighbours: 12,
            margin: 2.0,
            kappa_max,
            // Held at one speed, as these tests' vehicles are.
            kappa_top: kappa_max,
            step: 5.0,
            seed: 1,
            record: false,
        }
    }

    #[test]
    fn a_gap_narrower_than_the_step_is_found_without_any_position() {
        // A wall across the map with a 2 m gap; no random positions at all.
        let mut m = Map::new(100.0, 100.0, Point::new(10.0, 50.0), Point::new(90.0, 50.0));
        m.obstacles.push(Obstacle::new(49.0, 0.0, 2.0, 49.0));
        m.obstacles.push(Obstacle::new(49.0, 51.0, 2.0, 49.0));
        let w = World::new(&m);
        let found = search(&m, &w, &[], 0.2)
            .run()
            .expect("a path through the gap");
        let fit = found.fit.expect("flyable: the gap is on the straight line");
        assert_eq!(found.margin, 0.0, "a 2 m gap leaves no margin");
        assert_eq!(
            first_continuous_hit(&fit.spline, &w, CONTINUOUS_TOLERANCE),
            None
        );
        assert!(curvature_violation(&fit.spline, 0.2).is_none());
    }

    #[test]
    fn around_a_block_the_path_is_near_the_shortest_and_keeps_the_margin() {
        let mut m = Map::new(100.0, 60.0, Point::new(5.0, 30.0), Point::new(95.0, 30.0));
        m.obstacles.push(Obstacle::new(40.0, 10.0, 20.0, 40.0));
        let w = World::new(&m);
        let found = search(&m, &w, &[], 0.2).run().unwrap();
        assert_eq!(found.margin, 2.0);
        let fit = found.fit.unwrap();
        // The shortest way round at 2 m: over the corners (38, 52) and (62, 52).
        let optimum = 2.0 * (33f64.hypot(22.0)) + 24.0;
        let len = fit.spline.length();
        assert!(
            len > optimum * 0.98 && len < optimum * 1.03,
            "{len} vs {optimum}"
        );
    }

    #[test]
    fn a_first_try_out_of_budget_runs_again_with_the_whole_budget() {
        // A goal tucked beside a corner (as in tests/flyable.rs): only the heading search
        // reaches it. A first try of one expansion runs out; without the cubic's rescues
        // (degree 2) the search runs again with the whole budget and finds the same curve.
        let mut m = Map::new(80.0, 60.0, Point::new(5.0, 58.0), Point::new(49.0, 54.5));
        m.obstacles.push(Obstacle::new(0.0, 0.0, 48.0, 56.0));
        m.obstacles.push(Obstacle::new(48.0, 0.0, 12.5, 35.0));
        m.obstacles.push(Obstacle::new(60.5, 0.0, 19.5, 56.0));
        let w = World::new(&m);
        for degree in [2, 3] {
            let s = Search {
                degree,
                ..search(&m, &w, &[], 0.2)
            };
            let whole = s
                .turning_within(EXPANSION_BUDGET, PROBE_BUDGET)
                .expect("the heading search flies");
            let staged = s
                .turning_within(1, PROBE_BUDGET)
                .expect("flown after the first try ran out");
            assert!(staged.fit.is_ok() && whole.fit.is_ok(), "degree {degree}");
            let spline = &staged.fit.as_ref().unwrap().spline;
            assert_eq!(first_continuous_hit(spline, &w, CONTINUOUS_TOLERANCE), None);
            assert!(
                curvature_violation(spline, 0.2).is_none(),
                "degree {degree}"
            );
            if degree == 2 {
                assert_eq!(staged.short, whole.short, "no rescue in between");
            }
        }
    }

    #[test]
    fn a_closed_wall_has_no_path_and_says_none_exists() {
        let mut m = Map::new(100.0, 100.0, Point::new(10.0, 10.0), Point::new(90.0, 10.0));
        m.obstacles.push(Obstacle::new(45.0, 0.0, 10.0, 100.0));
        let w = World::new(&m);
        assert_eq!(search(&m, &w, &[], 0.2).run().err(), Some(Unjoined::Apart));
        // Two walls that only touch at a corner: closed obstacles leave no way through.
        m.obstacles = vec![
            Obstacle::new(45.0, 0.0, 10.0, 50.0),
            Obstacle::new(55.0, 50.0, 10.0, 50.0),
        ];
        let w = World::new(&m);
        assert_eq!(search(&m, &w, &[], 0.2).run().err(), Some(Unjoined::Apart));
        // A millimetre between them: joined, and the search finds the gap.
        m.obstacles[1] = Obstacle::new(55.001, 50.0, 10.0, 50.0);
        let w = World::new(&m);
        assert!(search(&m, &w, &[], 0.2).run().is_ok());
    }
}
