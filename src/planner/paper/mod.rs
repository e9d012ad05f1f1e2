//! Steps 5 to 9 as the paper states them (paper §2): a greedy chain, a fit, a point check at
//! spacing `Δ`, removal of the control points that carry a hit, and a refit; with any of the
//! project's [`Readings`] the request turns on.

pub mod selection;

use crate::curve::bspline::{BSpline, CurvePoint};
use crate::geometry::point::Point;
use crate::planner::ending::{Counts, Curve, Ending, Inputs};
use crate::planner::neighbours::PointGrid;
use crate::planner::paper::selection::select_chain;
use crate::planner::recorder::Recorder;
use crate::planner::request::Readings;
use crate::world::check::{check_at_spacing, piece_hits};
use crate::world::collision::World;
use std::collections::HashMap;

/// Steps 5 to 9 as the paper states them, on the free positions of Steps 3 and 4.
pub fn plan(inputs: Inputs, free: Vec<Point>, rec: &mut dyn Recorder) -> Ending {
    let (map, world, request) = (inputs.map, inputs.world, inputs.request);
    let mut counts = Counts::default();
    let (start, goal) = (map.start, map.goal);
    let k = request.degree;
    let grid = PointGrid::new(free, world.area());
    // Step 5: the chain; start and goal are its first and last control points.
    let chain = select_chain(
        &grid,
        start,
        goal,
        request.criterion,
        request.readings.progress,
    );
    counts.selected = chain.len();
    let mut polygon: Vec<Point> = std::iter::once(start)
        .chain(chain.iter().map(|&i| grid.points()[i]))
        .chain(std::iter::once(goal))
        .collect();
    rec.selected(&polygon);
    // Each polygon vertex keeps an id, so that a span's check result can be reused while
    // the k + 1 control points it depends on (and its place among the clamped end spans)
    // stay the same: a uniform B-spline's span is fixed by its control points alone.
    let mut ids: Vec<u32> = (0..polygon.len() as u32).collect();
    let mut cache: HashMap<SpanKey, Vec<(f64, Point)>> = HashMap::new();
    loop {
        // Step 6: the curve through the current control points.
        let spline =
            BSpline::clamped_uniform(polygon.clone(), k).expect("degree validated, points finite");
        counts.iterations += 1;
        rec.fitted(&spline, &polygon);
        // Step 7: check it at spacing Δ along the curve (the `dense_check` reading first
        // checks it span by span, more densely).
        let (checked, hits) = step7(
            &spline,
            &ids,
            &mut cache,
            world,
            request.step,
            request.readings,
        );
        if let Some(checked) = checked {
            counts.check_points = checked;
        }
        if hits.is_empty() {
            counts.positions_used = polygon.len();
            let curve = Curve {
                spline,
                proven_clear: None,
                points_checked: true,
            };
            return Ending::found(curve, counts);
        }
        rec.hits(&mut hits.iter().map(|h| h.point));
        // Step 8: remove the control points that carry a colliding point.
        let removed = removals(&spline, &polygon, &hits);
        rec.pruned(&removed);
        if removed.is_empty() {
            return Ending::no_path(
                "the curve still hits an obstacle after every removable control point was removed: \
                     try more positions (L), a smaller step, sub-area positions (M), or the certified mode",
                counts,
            );
        }
        if counts.iterations >= request.max_iterations {
            return Ending::no_path(
                "the iteration limit was reached before the curve was clear: raise max_iterations",
                counts,
            );
        }
        counts.removed += removed.len();
        polygon = without(polygon, &removed);
        ids = without(ids, &removed);
    }
}

/// Step 7: the points of `spline` at arc-length spacing `step` that collide, and how many were
/// checked. With the `dense_check` reading each span is first checked at points at most `step`
/// apart by its speed bound ([`piece_hits`]), and the check at spacing `step` runs only when
/// that finds nothing (`None` checked: it did not run).
fn step7(
    spline: &BSpline,
    ids: &[u32],
    cache: &mut HashMap<SpanKey, Vec<(f64, Point)>>,
    world: &World,
    step: f64,
    readings: Readings,
) -> (Option<usize>, Vec<CurvePoint>) {
    if readings.dense_check {
        let hits = span_checks(spline, ids, cache, world, step);
        if !hits.is_empty() {
            return (None, hits);
        }
    }
    let check = check_at_spacing(spline, world, step);
    (Some(check.checked), check.hits)
}

/// The `dense_check` reading of Step 7, span by span in `world` at spacing `step`, reusing the result of every span
/// whose control points did not change since an earlier fit. Hits are returned in curve
/// order.
fn span_checks(
    spline: &BSpline,
    ids: &[u32],
    cache: &mut HashMap<SpanKey, Vec<(f64, Point)>>,
    world: &World,
    step: f64,
) -> Vec<CurvePoint> {
    let k = spline.degree();
    let n = spline.control_points().len();
    let mut hits = Vec::new();
    for j in spline.spans() {
        // With padding (fewer positions than k + 1) the control points are not the ids'.
        let key = (n == ids.len()).then(|| SpanKey {
            ids: ids[j - k..=j].to_vec(),
            from_start: (j - k).min(k) as u8,
            from_end: (n - 1 - j).min(k) as u8,
        });
        let (a, b) = (spline.knots()[j], spline.knots()[j + 1]);
        // Cached hits are (local fraction, point): the span's shape is the same.
        match key.as_ref().and_then(|key| cache.get(key)) {
            Some(found) => hits.extend(found.iter().map(|&(f, point)| CurvePoint {
                t: a + f * (b - a),
                point,
            })),
            None => {
                let found = piece_hits(&spline.piece(j), world, step);
                if let Some(key) = key {
                    cache.insert(
                        key,
                        found
                            .iter()
                            .map(|h| ((h.t - a) / (b - a), h.point))
                            .collect(),
                    );
                }
                hits.extend(found);
            }
        }
    }
    hits
}

/// What fixes the shape of one span of a clamped uniform spline: its control points and how
/// near it is to either clamped end.
#[derive(Clone, PartialEq, Eq, Hash)]
struct SpanKey {
    ids: Vec<u32>,
    from_start: u8,
    from_end: u8,
}

/// `items` without the entries at the ascending indices `drop`.
fn without<T>(items: Vec<T>, drop: &[usize]) -> Vec<T> {
    let mut drop = drop.iter().peekable();
    items
        .into_iter()
        .enumerate()
        .filter(|(i, _)| {
            let gone = drop.peek() == Some(&i);
            if gone {
                drop.next();
            }
            !gone
        })
        .map(|(_, x)| x)
        .collect()
}

/// Step 8: for each colliding check point, the interior control point of its span with the
/// largest basis weight there (the one that pulls the curve into the obstacle most).
/// Returns polygon indices, ascending and distinct; start and goal are never removed.
///
/// When the fit had to add midpoints (fewer positions than `degree + 1`), the interior
/// position nearest the hit is removed instead.
pub fn removals(spline: &BSpline, polygon: &[Point], hits: &[CurvePoint]) -> Vec<usize> {
    let n = polygon.len();
    if n <= 2 {
        return Vec::new();
    }
    let padded = spline.control_points().len() != n;
    let mut out: Vec<usize> = hits
        .iter()
        .map(|h| {
            if padded {
                (1..n - 1)
                    .min_by(|&a, &b| {
                        polygon[a]
                            .distance_squared(h.point)
                            .total_cmp(&polygon[b].distance_squared(h.point))
                    })
                    .expect("n > 2")
            } else {
                let j = spline.span(h.t);
                let k = spline.degree();
                let w = spline.basis_array(j, h.t);
                (0..=k)
                    .map(|r| (j - k + r, w[r]))
                    .filter(|&(i, _)| i > 0 && i < n - 1)
                    .max_by(|a, b| a.1.total_cmp(&b.1).then(b.0.cmp(&a.0)))
                    .map(|(i, _)| i)
                    .unwrap_or_else(|| nearest_interior(polygon, h.point))
            }
        })
        .collect();
    out.sort_unstable();
    out.dedup();
    out
}

fn nearest_interior(polygon: &[Point], p: Point) -> usize {
    (1..polygon.len() - 1)
        .min_by(|&a, &b| {
            polygon[a]
                .distance_squared(p)
                .total_cmp(&polygon[b].distance_squared(p))
        })
        .expect("interior exists")
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::world::map::{Map, Obstacle};

    fn world(obstacle: Obstacle) -> World {
        let mut m = Map::new(20.0, 20.0, Point::new(0.0, 10.0), Point::new(10.0, 10.0));
        m.clearance = 0.0;
        m.obstacles.push(obstacle);
        World::new(&m)
    }

    /// Step 7 as printed, worked by hand: the straight curve from (0, 10) to (10, 10) at
    /// Δ = 5 m is checked at (0, 10), (5, 10) and (10, 10), its arc length 0, Δ, 2Δ.
    /// A building over x in [6, 8] lies between two check points: the check passes a curve
    /// that crosses it. A building over x in [4, 6] holds the check point (5, 10).
    #[test]
    fn step7_as_printed_checks_only_the_points_spaced_delta() {
        let line = BSpline::clamped_uniform(
            vec![
                Point::new(0.0, 10.0),
                Point::new(5.0, 10.0),
                Point::new(10.0, 10.0),
            ],
            1,
        )
        .unwrap();
        let ids = [0, 1, 2];
        let mut cache = HashMap::new();
        let between = world(Obstacle::new(6.0, 9.0, 2.0, 2.0));
        let (checked, hits) = step7(&line, &ids, &mut cache, &between, 5.0, Readings::default());
        assert_eq!(checked, Some(3));
        assert!(hits.is_empty(), "{hits:?}");
        assert!(!between.segment_free(Point::new(0.0, 10.0), Point::new(10.0, 10.0)));
        let on = world(Obstacle::new(4.0, 9.0, 2.0, 2.0));
        let (checked, hits) = step7(&line, &ids, &mut cache, &on, 5.0, Readings::default());
        assert_eq!(checked, Some(3));
        assert_eq!(hits.len(), 1);
        assert!(hits[0].point.distance(Point::new(5.0, 10.0)) < 1e-9);
    }

    /// The `dense_check` reading checks each span at its speed bound first; on a clear curve
    /// it falls through to the check at spacing Δ, whose count is reported.
    #[test]
    fn dense_check_runs_span_checks_first_and_then_the_printed_check() {
        let cubic = BSpline::clamped_uniform(
            vec![
                Point::new(0.0, 10.0),
                Point::new(3.0, 16.0),
                Point::new(7.0, 4.0),
                Point::new(10.0, 10.0),
            ],
            3,
        )
        .unwrap();
        let ids = [0, 1, 2, 3];
        let far = world(Obstacle::new(18.0, 18.0, 1.0, 1.0));
        let dense = Readings {
            dense_check: true,
            ..Readings::default()
        };
        let printed = step7(
            &cubic,
            &ids,
            &mut HashMap::new(),
            &far,
            5.0,
            Readings::default(),
        );
        let with = step7(&cubic, &ids, &mut HashMap::new(), &far, 5.0, dense);
        assert!(printed.1.is_empty() && with.1.is_empty());
        assert_eq!(
            printed.0, with.0,
            "a clear curve reports the printed check's count"
        );
    }
}
