//! Derivative curves: `s'(t)` of a B-spline is a B-spline of one degree less whose control
//! values are vectors, `k (d_(i+1) - d_i) / (u_(i+k+1) - u_(i+1))`. A type of its own, because
//! its degree may be 0 and its values are velocities, not positions.

use crate::curve::knots::{de_boor, find_span};
use crate::geometry::point::Vec2;

/// A B-spline of degree `>= 0` with vector control values: the derivative of a curve.
#[derive(Clone, Debug, PartialEq)]
pub struct DerivativeCurve {
    degree: usize,
    knots: Vec<f64>,
    control: Vec<Vec2>,
}

impl DerivativeCurve {
    /// The derivative of the spline of degree `k` with these knots and control values
    /// (`k = 0` gives the zero curve of degree 0).
    pub fn of_parts<P: Copy>(
        k: usize,
        knots: &[f64],
        ctrl: &[P],
        diff: impl Fn(P, P) -> Vec2,
    ) -> Self {
        if k == 0 {
            return DerivativeCurve {
                degree: 0,
                knots: knots.to_vec(),
                control: vec![Vec2::default(); ctrl.len()],
            };
        }
        let control = ctrl
            .windows(2)
            .enumerate()
            .map(|(i, w)| {
                let du = knots[i + k + 1] - knots[i + 1];
                let scale = if du > 0.0 { k as f64 / du } else { 0.0 };
                diff(w[0], w[1]) * scale
            })
            .collect();
        DerivativeCurve {
            degree: k - 1,
            knots: knots[1..knots.len() - 1].to_vec(),
            control,
        }
    }

    /// The degree, one less than the curve's (0 stays 0).
    pub fn degree(&self) -> usize {
        self.degree
    }

    /// The vector `s'(t)` (or the derivative of this derivative's curve), by de Boor.
    pub fn eval(&self, t: f64) -> Vec2 {
        let (k, n) = (self.degree, self.control.len());
        let j = find_span(&self.knots, k, n, t);
        de_boor(
            &self.knots,
            &self.control,
            k,
            j,
            |_| t,
            |a, b, s| a + (b - a) * s,
        )
    }

    /// The next derivative.
    pub fn derivative(&self) -> DerivativeCurve {
        DerivativeCurve::of_parts(self.degree, &self.knots, &self.control, |a, b| b - a)
    }
}
