//! Bézier pieces by de Casteljau's algorithm: a point, and the split into two pieces that
//! together are the same curve (what every subdivision proof here halves).

use crate::curve::pieces::MAX_DEGREE;
use crate::geometry::point::Point;

/// The control points of one Bézier piece of degree at most [`MAX_DEGREE`], as a slice kept
/// on the stack: the subdivision proofs split pieces millions of times a second, and an
/// allocation each time would cost more than the arithmetic.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct BezierSpan {
    points: [Point; MAX_DEGREE + 1],
    len: usize,
}

impl BezierSpan {
    /// The piece with control points `ctrl` (at most `MAX_DEGREE + 1` of them).
    ///
    /// # Panics
    /// With more than `MAX_DEGREE + 1` points.
    pub fn new(ctrl: &[Point]) -> Self {
        assert!(
            ctrl.len() <= MAX_DEGREE + 1,
            "a Bézier piece of degree {} is above MAX_DEGREE",
            ctrl.len().saturating_sub(1)
        );
        let mut points = [Point::new(0.0, 0.0); MAX_DEGREE + 1];
        points[..ctrl.len()].copy_from_slice(ctrl);
        BezierSpan {
            points,
            len: ctrl.len(),
        }
    }

    /// The first `len` points of `points`.
    pub(crate) fn from_array(points: [Point; MAX_DEGREE + 1], len: usize) -> Self {
        debug_assert!(len <= MAX_DEGREE + 1);
        BezierSpan { points, len }
    }
}

impl std::ops::Deref for BezierSpan {
    type Target = [Point];

    fn deref(&self) -> &[Point] {
        &self.points[..self.len]
    }
}

/// The point at `u` of the Bézier curve with control points `ctrl` (any number of them).
pub fn de_casteljau(ctrl: &[Point], u: f64) -> Point {
    if ctrl.len() > MAX_DEGREE + 1 {
        return casteljau_in(&mut ctrl.to_vec(), u);
    }
    let mut work = [Point::new(0.0, 0.0); MAX_DEGREE + 1];
    work[..ctrl.len()].copy_from_slice(ctrl);
    casteljau_in(&mut work[..ctrl.len()], u)
}

/// De Casteljau's triangle on `work`, in place: the point at `u`.
fn casteljau_in(work: &mut [Point], u: f64) -> Point {
    for r in 1..work.len() {
        for i in 0..work.len() - r {
            work[i] = work[i].lerp(work[i + 1], u);
        }
    }
    work[0]
}

/// De Casteljau at `u`: the control points of both parts (`ctrl` not empty and of at most
/// `MAX_DEGREE + 1` points).
///
/// # Panics
/// With no points, or more than `MAX_DEGREE + 1`.
pub fn split(ctrl: &[Point], u: f64) -> (BezierSpan, BezierSpan) {
    let n = ctrl.len();
    assert!(
        (1..=MAX_DEGREE + 1).contains(&n),
        "split: {n} control points"
    );
    let mut work = [Point::new(0.0, 0.0); MAX_DEGREE + 1];
    work[..n].copy_from_slice(ctrl);
    let mut left = [Point::new(0.0, 0.0); MAX_DEGREE + 1];
    let mut right = [Point::new(0.0, 0.0); MAX_DEGREE + 1];
    left[0] = work[0];
    right[n - 1] = work[n - 1];
    for r in 1..n {
        for i in 0..n - r {
            work[i] = work[i].lerp(work[i + 1], u);
        }
        left[r] = work[0];
        right[n - 1 - r] = work[n - 1 - r];
    }
    (
        BezierSpan::from_array(left, n),
        BezierSpan::from_array(right, n),
    )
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

    /// The point of a Bézier curve by its Bernstein sum, independently of de Casteljau.
    fn bernstein(ctrl: &[Point], u: f64) -> Point {
        let n = ctrl.len() - 1;
        let mut c = 1.0; // C(n, i), built up as i grows
        let (mut x, mut y) = (0.0, 0.0);
        for (i, p) in ctrl.iter().enumerate() {
            let w = c * u.powi(i as i32) * (1.0 - u).powi((n - i) as i32);
            x += w * p.x;
            y += w * p.y;
            c = c * (n - i) as f64 / (i + 1) as f64;
        }
        Point::new(x, y)
    }

    fn wavy(count: usize) -> Vec<Point> {
        (0..count)
            .map(|i| Point::new(i as f64 * 1.5, ((i * 7) % 5) as f64 - 2.0))
            .collect()
    }

    #[test]
    fn points_and_halves_at_the_highest_degree_and_past_it() {
        // The stack arrays hold MAX_DEGREE + 1 points: a piece of that degree splits and
        // evaluates as its Bernstein sum says; a longer control list still evaluates.
        let top = wavy(MAX_DEGREE + 1);
        let (l, r) = split(&top, 0.3);
        assert_eq!((l.len(), r.len()), (MAX_DEGREE + 1, MAX_DEGREE + 1));
        let long = wavy(MAX_DEGREE + 5);
        for i in 0..=20 {
            let u = i as f64 / 20.0;
            assert!(de_casteljau(&top, u).distance(bernstein(&top, u)) < 1e-9);
            assert!(de_casteljau(&long, u).distance(bernstein(&long, u)) < 1e-9);
            assert!(de_casteljau(&l, u).distance(bernstein(&top, 0.3 * u)) < 1e-9);
            assert!(de_casteljau(&r, u).distance(bernstein(&top, 0.3 + 0.7 * u)) < 1e-9);
        }
        assert_eq!(BezierSpan::new(&top)[..], top[..]);
    }

    #[test]
    #[should_panic(expected = "above MAX_DEGREE")]
    fn a_piece_above_the_highest_degree_is_refused() {
        let _ = BezierSpan::new(&wavy(MAX_DEGREE + 2));
    }
}
