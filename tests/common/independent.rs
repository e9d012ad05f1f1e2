//! Checks written apart from the planner: a textbook Cox–de Boor evaluator and a brute-force
//! obstacle test straight from the map, so a bug in the planner's own check cannot hide.

use bppt::{BSpline, Map, Point};

/// `N_{i,k}(t)` by the Cox–de Boor recursion (right-closed at the domain's end, `t_end`).
pub fn basis(knots: &[f64], i: usize, k: usize, t: f64, t_end: f64) -> f64 {
    if k == 0 {
        let (a, b) = (knots[i], knots[i + 1]);
        return if (a <= t && t < b) || (t == t_end && a < b && b == t_end) {
            1.0
        } else {
            0.0
        };
    }
    let mut v = 0.0;
    let d1 = knots[i + k] - knots[i];
    if d1 > 0.0 {
        v += (t - knots[i]) / d1 * basis(knots, i, k - 1, t, t_end);
    }
    let d2 = knots[i + k + 1] - knots[i + 1];
    if d2 > 0.0 {
        v += (knots[i + k + 1] - t) / d2 * basis(knots, i + 1, k - 1, t, t_end);
    }
    v
}

/// The curve point at `t`, as a sum of basis functions times control points (eq. 6).
pub fn eval(s: &BSpline, t: f64) -> Point {
    let t_end = s.knots()[s.control_points().len()];
    let (mut x, mut y) = (0.0, 0.0);
    for (i, p) in s.control_points().iter().enumerate() {
        let b = basis(s.knots(), i, s.degree(), t, t_end);
        x += b * p.x;
        y += b * p.y;
    }
    Point::new(x, y)
}

/// A dense polyline of the curve: `n + 1` points evenly spaced in the parameter.
pub fn dense(s: &BSpline, n: usize) -> Vec<Point> {
    let (t0, t1) = (s.knots()[s.degree()], s.knots()[s.control_points().len()]);
    (0..=n)
        .map(|i| eval(s, t0 + (t1 - t0) * i as f64 / n as f64))
        .collect()
}

/// Points at arc-length spacing `step` along a dense polyline, both ends included.
pub fn at_spacing(poly: &[Point], step: f64) -> Vec<Point> {
    let mut out = vec![poly[0]];
    let mut carried = 0.0;
    for w in poly.windows(2) {
        let seg = w[0].distance(w[1]);
        let mut along = step - carried;
        while along <= seg {
            out.push(w[0].lerp(w[1], along / seg));
            along += step;
        }
        carried = seg - (along - step);
    }
    out.push(*poly.last().unwrap());
    out
}

/// How far a point may reach into an obstacle and still count as touching it (metres): two
/// evaluators of one curve differ in the last bits, so a curve that runs along a wall (grid
/// positions often lie on walls) would otherwise flicker in and out.
pub const TOUCH: f64 = 1e-6;

/// The point is inside the area and outside every obstacle that blocks the flight altitude,
/// inflated by the clearance (to [`TOUCH`]).
pub fn free(map: &Map, p: Point) -> bool {
    free_within(map, p, TOUCH)
}

/// [`free`], but a point may reach `touch` metres into an obstacle (or out of the area) and
/// still count as free: for check points placed by this file's own arc length, which lie a
/// few centimetres along the curve from the planner's.
pub fn free_within(map: &Map, p: Point, touch: f64) -> bool {
    if !(-touch..=map.width + touch).contains(&p.x) || !(-touch..=map.height + touch).contains(&p.y)
    {
        return false;
    }
    let alt = map.altitude.unwrap_or(0.0);
    map.obstacles
        .iter()
        .filter(|o| o.height.is_none_or(|h| h >= alt))
        .all(|o| {
            let dx = (o.x - p.x).max(p.x - (o.x + o.w)).max(0.0);
            let dy = (o.y - p.y).max(p.y - (o.y + o.h)).max(0.0);
            if map.clearance == 0.0 {
                // Depth inside the rectangle, when inside.
                let depth = (p.x - o.x)
                    .min(o.x + o.w - p.x)
                    .min(p.y - o.y)
                    .min(o.y + o.h - p.y);
                dx > 0.0 || dy > 0.0 || depth < touch
            } else {
                (dx * dx + dy * dy).sqrt() > map.clearance - touch
            }
        })
}

/// How many curve points at about `spacing` are not free (evaluated by the core's de Boor,
/// which the Cox–de Boor tests pin, for speed; the obstacle test is this file's own).
pub fn dense_hits(map: &Map, s: &BSpline, length: f64, spacing: f64) -> usize {
    let n = ((length / spacing) as usize).clamp(100, 200_000);
    s.polyline(n + 1)
        .into_iter()
        .filter(|&p| !free(map, p))
        .count()
}

/// The map a plan's curve goes round: `map` without the buildings a plan in 3D flies over
/// (its height over them is proven, and cross-checked by `tests/heights.rs`); `map` itself
/// for a flat plan.
pub fn around_map(map: &Map, p: &bppt::Plan) -> Map {
    match &p.height {
        Some(h) => bppt::planner::height::without(map, &h.overflown),
        None => map.clone(),
    }
}
