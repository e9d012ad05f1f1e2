//! Steps 6 to 8 of the certified mode: a B-spline through a clear polygon that is
//! collision-free everywhere, not only at check points.
//!
//! Each interior polygon vertex `V` gets `degree - 1` extra control points on each of its two
//! edges, at distances `r, 2r, ...` from `V`. Then every window of `degree + 1` consecutive
//! control points either lies on one polygon edge (a segment already tested clear) or inside
//! the corner triangle `(V - (k-1) r u_in, V, V + (k-1) r u_out)`. By the convex-hull property
//! the curve lies in the union of those sets, so the curve is clear once every corner
//! triangle is. So the radii are chosen before the one fit: a corner whose triangle is not
//! clear has its `r` bisected down to the largest clear radius (Step 8, refine), and below
//! [`MIN_CORNER_RADIUS`] it becomes sharp (`r = 0`: the curve passes through `V`).

use crate::curve::bspline::BSpline;
use crate::geometry::point::{Point, Vec2};
use crate::world::collision::World;

/// Below this corner radius (metres) a corner is made sharp.
pub const MIN_CORNER_RADIUS: f64 = 1e-3;

/// Bisection steps for a blocked corner's radius (to 1/4096 of its first radius).
const BISECTION_STEPS: usize = 12;

/// A certified fit: the curve, and what the corners gave up to be clear.
#[derive(Clone, Debug)]
pub struct CertifiedFit {
    /// The curve.
    pub spline: BSpline,
    /// Corners whose triangle was blocked at the first radius, so it was bisected.
    pub shrunk_corners: usize,
    /// Corners that are sharp (`r = 0`: every corner at degree 1, else where even
    /// [`MIN_CORNER_RADIUS`] was blocked).
    pub sharp_corners: usize,
}

/// Fits the certified curve of `degree` to a polygon whose every edge is clear in `world`:
/// one fit, its corner radii chosen first (Step 6, and Step 8's refine per blocked corner).
pub fn fit_certified(
    polygon: &[Point],
    degree: usize,
    world: &World,
) -> Result<CertifiedFit, crate::curve::bspline::SplineError> {
    let reach = degree.saturating_sub(1) as f64;
    let corners: Vec<(f64, bool)> = (1..polygon.len().saturating_sub(1))
        .map(|i| corner_radius(polygon, i, reach, world))
        .collect();
    let radius: Vec<f64> = corners.iter().map(|&(r, _)| r).collect();
    let control = control_points(polygon, &radius, degree);
    Ok(CertifiedFit {
        spline: BSpline::clamped_uniform(control, degree)?,
        shrunk_corners: corners.iter().filter(|&&(_, shrunk)| shrunk).count(),
        sharp_corners: radius.iter().filter(|&&r| r == 0.0).count(),
    })
}

/// The radius of corner `i` (a polygon vertex) and whether it was shrunk. First half the
/// shorter of its edges over `reach`, so neighbouring corners never overlap; Step 8, refine:
/// a blocked corner gets the largest clear radius below that. The corner triangle grows with
/// the radius (the smaller is inside the larger), so whether it is clear is monotone in the
/// radius and bisection finds the boundary; below [`MIN_CORNER_RADIUS`] the corner is sharp.
fn corner_radius(polygon: &[Point], i: usize, reach: f64, world: &World) -> (f64, bool) {
    if reach == 0.0 {
        return (0.0, false);
    }
    let first = edge_len(polygon, i - 1).min(edge_len(polygon, i)) / (2.0 * reach);
    let free = |r: f64| world.convex_polygon_free(&corner_triangle(polygon, i, reach * r));
    if first <= 0.0 || free(first) {
        return (first, false);
    }
    let (mut lo, mut hi) = (0.0, first);
    for _ in 0..BISECTION_STEPS {
        let mid = 0.5 * (lo + hi);
        if free(mid) { lo = mid } else { hi = mid }
    }
    (if lo < MIN_CORNER_RADIUS { 0.0 } else { lo }, true)
}

fn edge_len(p: &[Point], i: usize) -> f64 {
    p[i].distance(p[i + 1])
}

fn unit_towards(from: Point, to: Point) -> Vec2 {
    let d = to - from;
    let l = d.length();
    if l > 0.0 {
        d * (1.0 / l)
    } else {
        Vec2::default()
    }
}

fn corner_triangle(p: &[Point], i: usize, reach: f64) -> [Point; 3] {
    let v = p[i];
    [
        v + unit_towards(v, p[i - 1]) * reach,
        v,
        v + unit_towards(v, p[i + 1]) * reach,
    ]
}

fn control_points(p: &[Point], radius: &[f64], degree: usize) -> Vec<Point> {
    let m = p.len();
    let mut out = Vec::with_capacity(m * (2 * degree - 1));
    out.push(p[0]);
    for i in 1..m - 1 {
        let v = p[i];
        let (u_in, u_out) = (unit_towards(v, p[i - 1]), unit_towards(v, p[i + 1]));
        let r = radius[i - 1];
        out.extend((1..degree).rev().map(|j| v + u_in * (j as f64 * r)));
        out.push(v);
        out.extend((1..degree).map(|j| v + u_out * (j as f64 * r)));
    }
    out.push(p[m - 1]);
    out
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::world::check::{CONTINUOUS_TOLERANCE, first_continuous_hit};
    use crate::world::map::{Map, Obstacle};

    #[test]
    fn rounding_a_corner_next_to_a_building_stays_clear() {
        // An L-shaped polygon hugging a block's corner: the unrounded B-spline would cut it.
        let mut m = Map::new(100.0, 100.0, Point::new(10.0, 10.0), Point::new(90.0, 90.0));
        m.obstacles.push(Obstacle::new(20.0, 20.0, 59.0, 70.0));
        let w = World::new(&m);
        let poly = [
            Point::new(10.0, 10.0),
            Point::new(80.0, 10.0),
            Point::new(80.0, 95.0),
            Point::new(90.0, 90.0),
        ];
        assert!(poly.windows(2).all(|e| w.segment_free(e[0], e[1])));
        let naive = BSpline::clamped_uniform(poly.to_vec(), 3).unwrap();
        assert!(
            first_continuous_hit(&naive, &w, CONTINUOUS_TOLERANCE).is_some(),
            "the test needs a cut to fix"
        );
        for k in 1..=5 {
            let fit = fit_certified(&poly, k, &w).unwrap();
            assert_eq!(
                first_continuous_hit(&fit.spline, &w, CONTINUOUS_TOLERANCE),
                None,
                "degree {k}"
            );
            assert!(fit.spline.eval(0.0).distance(poly[0]) < 1e-12);
            assert!(fit.spline.eval(1.0).distance(poly[3]) < 1e-12);
            if k > 1 {
                assert!(fit.shrunk_corners > 0, "degree {k} needed shrinking");
            }
        }
    }

    #[test]
    fn open_corners_keep_their_full_radius() {
        let m = Map::new(100.0, 100.0, Point::new(0.0, 0.0), Point::new(100.0, 100.0));
        let w = World::new(&m);
        let poly = [
            Point::new(0.0, 0.0),
            Point::new(60.0, 0.0),
            Point::new(100.0, 100.0),
        ];
        let fit = fit_certified(&poly, 3, &w).unwrap();
        assert_eq!((fit.shrunk_corners, fit.sharp_corners), (0, 0));
        assert_eq!(fit.spline.control_points().len(), 2 + 5);
    }
}
