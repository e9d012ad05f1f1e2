//! Bézier pieces by de Casteljau's algorithm: a point, and the split into two pieces that
//! together are the same curve (what every subdivision proof here halves).

use crate::geometry::point::Point;

/// The point at `u` of the Bézier curve with control points `ctrl`.
pub fn de_casteljau(ctrl: &[Point], u: f64) -> Point {
    let mut work = ctrl.to_vec();
    for r in 1..work.len() {
        for i in 0..work.len() - r {
            work[i] = work[i].lerp(work[i + 1], u);
        }
    }
    work[0]
}

/// De Casteljau at `u`: the control points of both parts.
pub fn split(ctrl: &[Point], u: f64) -> (Vec<Point>, Vec<Point>) {
    let n = ctrl.len();
    let mut work = ctrl.to_vec();
    let mut left = Vec::with_capacity(n);
    let mut right = Vec::with_capacity(n);
    left.push(work[0]);
    right.push(work[n - 1]);
    for r in 1..n {
        for i in 0..n - r {
            work[i] = work[i].lerp(work[i + 1], u);
        }
        left.push(work[0]);
        right.push(work[n - 1 - r]);
    }
    right.reverse();
    (left, right)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn halves_reproduce_the_piece() {
        let ctrl = [
            Point::new(0.0, 0.0),
            Point::new(1.0, 3.0),
            Point::new(4.0, -1.0),
            Point::new(5.0, 2.0),
        ];
        let (l, r) = split(&ctrl, 0.5);
        assert_eq!(l[0], ctrl[0]);
        assert_eq!(r[3], ctrl[3]);
        assert_eq!(l[3], r[0]);
        // Each half at its own u is the whole at the matching u.
        for i in 0..=10 {
            let u = i as f64 / 10.0;
            assert!(de_casteljau(&l, u).distance(de_casteljau(&ctrl, 0.5 * u)) < 1e-12);
            assert!(de_casteljau(&r, u).distance(de_casteljau(&ctrl, 0.5 + 0.5 * u)) < 1e-12);
        }
    }
}
