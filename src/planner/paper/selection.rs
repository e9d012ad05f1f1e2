//! Step 5 (paper §2.1): the selection criterion that picks, among the free positions, the
//! chain of positions that become the curve's control points.
//!
//! The paper states the criterion in two forms and leaves the rest implicit. As printed we
//! read them so:
//!
//! * Eq. (3), [`Criterion::Nearest`]: from the current position `c` (first the start), the
//!   next one is the nearest free position `c~` (`D(c, c~) = mindist`).
//! * Eq. (4), [`Criterion::CloserOfTwo`]: from `c`, take the two nearest free positions
//!   `{c~1, c~2}` and keep the one closer to the goal `c_k` (`D(c_k, c~1) < D(c_k, c~2)`).
//!
//! `N_c` is "a set of selected points", so a position is selected once (unused positions
//! only: otherwise eq. (3) steps back and forth between two mutually nearest positions; a
//! grid point drawn twice is one position, and the start is used from the outset), and
//! the walk ends with the goal once the goal is at least as near to `c` as the nearest
//! candidate, or no candidate is left (the paper names no end; the goal is the curve's last
//! control point). The paper mode's `progress` reading (not in the paper) also asks that a
//! candidate be strictly closer to the goal than `c`. `docs/paper-reading.md` discusses these
//! choices.

use crate::geometry::point::Point;
use crate::planner::neighbours::PointGrid;
pub use crate::planner::request::Criterion;
use std::collections::HashMap;

/// The chain of Step 5: indices into `grid.points()` in flight order, start and goal excluded.
/// `progress`: only positions strictly closer to the goal than the current one are candidates.
pub fn select_chain(
    grid: &PointGrid,
    start: Point,
    goal: Point,
    criterion: Criterion,
    progress: bool,
) -> Vec<usize> {
    let points = grid.points();
    // `N_c` is a set of points: a grid point drawn twice (Step 3 draws with replacement) is
    // one point, so once selected (or when it is the start) its repeats are used too.
    // `same[i]` is the first index of point i's place.
    let mut first: HashMap<(u64, u64), usize> = HashMap::with_capacity(points.len());
    let same: Vec<usize> = points
        .iter()
        .enumerate()
        .map(|(i, p)| *first.entry((p.x.to_bits(), p.y.to_bits())).or_insert(i))
        .collect();
    let mut used = vec![false; points.len()];
    if let Some(&i) = first.get(&(start.x.to_bits(), start.y.to_bits())) {
        used[i] = true;
    }
    let mut chain = Vec::new();
    let mut current = start;
    let mut near = Vec::with_capacity(2);
    let wanted = match criterion {
        Criterion::Nearest => 1,
        Criterion::CloserOfTwo => 2,
    };
    loop {
        let to_goal = current.distance_squared(goal);
        let candidate =
            |i: usize| !used[same[i]] && (!progress || points[i].distance_squared(goal) < to_goal);
        grid.k_nearest(current, wanted, candidate, &mut near);
        let Some(&(nearest_d2, _)) = near.first() else {
            break;
        };
        if to_goal <= nearest_d2 {
            break;
        }
        let pick = near
            .iter()
            .min_by(|a, b| {
                points[a.1]
                    .distance_squared(goal)
                    .total_cmp(&points[b.1].distance_squared(goal))
                    .then(a.1.cmp(&b.1))
            })
            .map(|e| e.1)
            .expect("near is not empty");
        used[same[pick]] = true;
        chain.push(pick);
        current = points[pick];
    }
    chain
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::geometry::rect::Rect;

    fn grid(points: &[(f64, f64)]) -> PointGrid {
        PointGrid::new(
            points.iter().map(|&(x, y)| Point::new(x, y)).collect(),
            Rect::from_origin_size(-5.0, -5.0, 20.0, 20.0),
        )
    }

    #[test]
    fn nearest_walks_to_the_nearest_forward_position_each_time() {
        let g = grid(&[(2.0, 0.0), (1.0, 0.5), (5.0, 0.0), (0.5, 3.0), (8.0, 1.0)]);
        let chain = select_chain(
            &g,
            Point::new(0.0, 0.0),
            Point::new(10.0, 0.0),
            Criterion::Nearest,
            true,
        );
        // (0.5, 3) is forward from the start (9.96 m from the goal against 10 m) but not the
        // nearest; after (1, 0.5) it is behind and never taken.
        assert_eq!(chain, vec![1, 0, 2, 4]);
    }

    /// Eq. (3) as printed, worked by hand. Start (0, 0), goal (10, 0), positions
    /// a (2, 0), b (1, 0.5), c (5, 0), d (0.5, 3), e (8, 1), f (-1, 0).
    /// From the start: b at 1.118 m (f 1, so f: 1.0 < 1.118) -> f (-1, 0), behind the start;
    /// from f: b at 2.062, a 3, d 3.354 -> b; from b: a at 1.118 -> a; from a: d 3.354,
    /// c 3 -> c; from c: e at 3.162, the goal 5, d 5.41 -> e; from e: the goal at 2.236 is nearer than
    /// d (7.28) -> the goal. Chain f, b, a, c, e; d is never taken.
    #[test]
    fn eq3_as_printed_is_the_nearest_unused_walk_even_backwards() {
        let g = grid(&[
            (2.0, 0.0),
            (1.0, 0.5),
            (5.0, 0.0),
            (0.5, 3.0),
            (8.0, 1.0),
            (-1.0, 0.0),
        ]);
        let (start, goal) = (Point::new(0.0, 0.0), Point::new(10.0, 0.0));
        let chain = select_chain(&g, start, goal, Criterion::Nearest, false);
        assert_eq!(chain, vec![5, 1, 0, 2, 4]);
        // The progress rule refuses f (11 m from the goal against the start's 10 m).
        let forward = select_chain(&g, start, goal, Criterion::Nearest, true);
        assert_eq!(forward, vec![1, 0, 2, 4]);
    }

    /// Eq. (4) as printed, worked by hand. Start (0, 0), goal (10, 0), positions
    /// a (-0.5, 0), b (0, 1), c (3, 1), d (6, 0).
    /// From the start the two nearest are a (0.5) and b (1): b is closer to the goal
    /// (10.05 m against 10.5) -> b. From b: a (1.118) and c (3) -> c (7.07 against 10.55).
    /// From c: d (3.16) and a (3.64) -> d. From d the goal (4) is nearer than a (6.5): end.
    #[test]
    fn eq4_as_printed_keeps_the_nearer_to_the_goal_of_the_two_nearest_unused() {
        let g = grid(&[(-0.5, 0.0), (0.0, 1.0), (3.0, 1.0), (6.0, 0.0)]);
        let chain = select_chain(
            &g,
            Point::new(0.0, 0.0),
            Point::new(10.0, 0.0),
            Criterion::CloserOfTwo,
            false,
        );
        assert_eq!(chain, vec![1, 2, 3]);
    }

    /// Step 3 draws with replacement, so a grid point can be drawn twice; `N_c` is a set of
    /// points, so the walk takes it once. Start (0, 0), goal (10, 0), positions a (2, 0),
    /// a again, b (4, 0), and one on the start: from the start a at 2 m (its repeat is the
    /// same point) -> a; from a: b at 2 m -> b; from b no candidate is left (the rest are
    /// repeats of used points) -> end. Chain a, b: no control point twice.
    #[test]
    fn a_point_drawn_twice_is_selected_once() {
        let g = grid(&[(2.0, 0.0), (2.0, 0.0), (4.0, 0.0), (0.0, 0.0)]);
        let chain = select_chain(
            &g,
            Point::new(0.0, 0.0),
            Point::new(10.0, 0.0),
            Criterion::Nearest,
            false,
        );
        assert_eq!(chain, vec![0, 2]);
    }

    #[test]
    fn closer_of_two_prefers_progress() {
        // From the start the two nearest are (1, 1) and (1.2, 0): the second is closer to the goal.
        let g = grid(&[(1.0, 1.0), (1.2, 0.0), (6.0, 0.0)]);
        let chain = select_chain(
            &g,
            Point::new(0.0, 0.0),
            Point::new(10.0, 0.0),
            Criterion::CloserOfTwo,
            true,
        );
        assert_eq!(chain[0], 1);
        assert_eq!(*chain.last().unwrap(), 2);
    }

    #[test]
    fn chain_ends_when_the_goal_is_nearest_and_never_moves_backwards() {
        let g = grid(&[(9.0, 9.0), (1.0, 1.0), (0.5, 0.5)]);
        let chain = select_chain(
            &g,
            Point::new(0.0, 0.0),
            Point::new(2.0, 2.0),
            Criterion::Nearest,
            true,
        );
        assert_eq!(chain, vec![2, 1]);
        let empty = select_chain(
            &grid(&[]),
            Point::new(0.0, 0.0),
            Point::new(2.0, 2.0),
            Criterion::Nearest,
            false,
        );
        assert!(empty.is_empty());
    }

    #[test]
    fn names_parse_and_bad_names_are_refused() {
        assert_eq!("eq4".parse::<Criterion>().unwrap(), Criterion::CloserOfTwo);
        assert_eq!(
            "best".parse::<Criterion>().unwrap_err(),
            "criterion must be one of nearest, closer_of_two, got 'best'"
        );
    }
}
