//! The height profile `h(s)`: a clamped cubic B-spline of the arc length `s` along the
//! horizontal curve, with bounds of `h`, `h'` and `h''` over any stretch of `s` read off its
//! control values (the convex hull of a B-spline's span holds the span), never off samples.

use crate::curve::knots::{de_boor, find_span};
use serde::Serialize;

/// The degree of every height profile: cubic, so `h''` is continuous and the height loop is
/// commanded a smooth climb.
pub const HEIGHT_DEGREE: usize = 3;

/// A height profile over `s` in `[0, length]`, metres above the ground; serializes as
/// `{"degree", "knots", "control_values"}`.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct HeightSpline {
    degree: usize,
    knots: Vec<f64>,
    control_values: Vec<f64>,
}

/// Bounds of a height profile over a stretch of arc length: `h` in `[lo, hi]`, `h'` (per metre
/// of arc) in `[slope_lo, slope_hi]`, `|h''| <= bend`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct HeightBounds {
    /// A lower bound of `h`, metres.
    pub lo: f64,
    /// An upper bound of `h`, metres.
    pub hi: f64,
    /// A lower bound of `dh/ds`.
    pub slope_lo: f64,
    /// An upper bound of `dh/ds`.
    pub slope_hi: f64,
    /// An upper bound of `|d²h/ds²|`, 1/m.
    pub bend: f64,
}

impl HeightSpline {
    /// The profile with uniform spans of `[0, length]` (`spans >= 1`) and `control_values`
    /// (`spans + 3` of them).
    pub fn uniform(length: f64, spans: usize, control_values: Vec<f64>) -> HeightSpline {
        let k = HEIGHT_DEGREE;
        assert_eq!(
            control_values.len(),
            spans + k,
            "one control value per basis function"
        );
        let mut knots = vec![0.0; k + 1];
        knots.extend((1..spans).map(|i| length * i as f64 / spans as f64));
        knots.extend(std::iter::repeat_n(length, k + 1));
        HeightSpline {
            degree: k,
            knots,
            control_values,
        }
    }

    /// A profile from its parts, as a plan's JSON writes them (`degree`, `knots`,
    /// `control_values`), checked: cubic, clamped at `0` and at its length, knots finite and
    /// non-decreasing, one finite control value per basis function.
    pub fn from_parts(
        degree: usize,
        knots: Vec<f64>,
        control_values: Vec<f64>,
    ) -> Result<HeightSpline, String> {
        let k = HEIGHT_DEGREE;
        if degree != k {
            return Err(format!(
                "a height profile is cubic (degree {k}), got degree {degree}"
            ));
        }
        let n = control_values.len();
        if n < k + 1 || knots.len() != n + k + 1 {
            return Err(format!(
                "a height profile needs at least {} control values and one knot more than control                  values + {k}, got {n} control values and {} knots",
                k + 1,
                knots.len()
            ));
        }
        if let Some(bad) = knots.iter().chain(&control_values).find(|v| !v.is_finite()) {
            return Err(format!(
                "a height profile's knots and control values must be finite, got {bad}"
            ));
        }
        if knots.windows(2).any(|w| w[1] < w[0]) {
            return Err("a height profile's knots must not decrease".into());
        }
        let length = knots[knots.len() - 1];
        if knots[..=k].iter().any(|&t| t != 0.0)
            || knots[n..].iter().any(|&t| t != length)
            || length <= 0.0
        {
            return Err(format!(
                "a height profile is clamped: its first {} knots are 0 and its last {} its length (> 0)",
                k + 1,
                k + 1
            ));
        }
        Ok(HeightSpline {
            degree,
            knots,
            control_values,
        })
    }

    /// The knots.
    pub fn knots(&self) -> &[f64] {
        &self.knots
    }

    /// The control values, metres.
    pub fn control_values(&self) -> &[f64] {
        &self.control_values
    }

    /// The arc length it covers, metres.
    pub fn length(&self) -> f64 {
        *self.knots.last().expect("a spline has knots")
    }

    /// The Greville abscissae: where each control value sits along `s`.
    pub fn greville(&self) -> Vec<f64> {
        let k = self.degree;
        (0..self.control_values.len())
            .map(|i| self.knots[i + 1..=i + k].iter().sum::<f64>() / k as f64)
            .collect()
    }

    /// `h(s)`, held at the end values outside `[0, length]`.
    pub fn eval(&self, s: f64) -> f64 {
        let (k, n) = (self.degree, self.control_values.len());
        let s = s.clamp(0.0, self.length());
        let j = find_span(&self.knots, k, n, s);
        de_boor(&self.knots, &self.control_values, k, j, |_| s, lerp)
    }

    /// `dh/ds` and `d²h/ds²` at `s` (by the derivative splines).
    pub fn derivatives(&self, s: f64) -> (f64, f64) {
        let (q, tq) = derivative(&self.control_values, &self.knots, self.degree);
        let (r, tr) = derivative(&q, &tq, self.degree - 1);
        let s = s.clamp(0.0, self.length());
        let at = |c: &[f64], t: &[f64], k: usize| {
            let j = find_span(t, k, c.len(), s);
            de_boor(t, c, k, j, |_| s, lerp)
        };
        (at(&q, &tq, self.degree - 1), at(&r, &tr, self.degree - 2))
    }

    /// Proven bounds over `s` in `[a, b]` (clamped to the profile's length): the least and
    /// largest control values of every span the stretch meets, and those of its derivatives.
    pub fn bounds(&self, a: f64, b: f64) -> HeightBounds {
        let (first, last) = self.spans_meeting(a, b);
        let k = self.degree;
        let (q, tq) = derivative(&self.control_values, &self.knots, k);
        let (r, _) = derivative(&q, &tq, k - 1);
        let (lo, hi) = min_max(&self.control_values[first..=last + k]);
        let (slope_lo, slope_hi) = min_max(&q[first..=last + k - 1]);
        let (r_lo, r_hi) = min_max(&r[first..=last + k - 2]);
        HeightBounds {
            lo,
            hi,
            slope_lo,
            slope_hi,
            bend: r_lo.abs().max(r_hi.abs()),
        }
    }

    /// The first and last interior span index (0-based, of `spans`) meeting `[a, b]`.
    fn spans_meeting(&self, a: f64, b: f64) -> (usize, usize) {
        let (k, n) = (self.degree, self.control_values.len());
        let spans = n - k;
        let len = self.length();
        let (a, b) = (a.clamp(0.0, len), b.clamp(0.0, len));
        // Span m is [knots[m + k], knots[m + k + 1]]; a stretch touching a knot meets both
        // spans beside it.
        let first = (0..spans)
            .find(|&m| self.knots[m + k + 1] >= a)
            .unwrap_or(spans - 1);
        let last = (first..spans)
            .rev()
            .find(|&m| self.knots[m + k] <= b)
            .unwrap_or(first);
        (first, last)
    }
}

fn lerp(a: f64, b: f64, t: f64) -> f64 {
    a + (b - a) * t
}

fn min_max(v: &[f64]) -> (f64, f64) {
    v.iter()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), &x| {
            (lo.min(x), hi.max(x))
        })
}

/// The derivative of a degree-`k` spline: control values `k (c_(i+1) - c_i) / (t_(i+k+1) -
/// t_(i+1))` on the knots without their first and last.
fn derivative(c: &[f64], t: &[f64], k: usize) -> (Vec<f64>, Vec<f64>) {
    let q = c
        .windows(2)
        .enumerate()
        .map(|(i, w)| {
            let d = t[i + k + 1] - t[i + 1];
            if d > 0.0 {
                k as f64 * (w[1] - w[0]) / d
            } else {
                0.0
            }
        })
        .collect();
    (q, t[1..t.len() - 1].to_vec())
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A ramp from 10 m to 40 m and back over 300 m, control values at the Greville abscissae.
    fn hill() -> HeightSpline {
        let spans = 30;
        let probe = HeightSpline::uniform(300.0, spans, vec![0.0; spans + 3]);
        let c = probe
            .greville()
            .iter()
            .map(|&g| (10.0 + 0.6 * (g - 50.0).max(0.0)).min(40.0 - 0.3 * (g - 200.0).max(0.0)))
            .map(|h: f64| h.max(10.0))
            .collect();
        HeightSpline::uniform(300.0, spans, c)
    }

    #[test]
    fn a_linear_function_is_reproduced_and_its_slope_is_exact() {
        // Control values on a line at the Greville abscissae give the line (linear precision).
        let probe = HeightSpline::uniform(100.0, 7, vec![0.0; 10]);
        let c = probe.greville().iter().map(|g| 5.0 + 0.25 * g).collect();
        let h = HeightSpline::uniform(100.0, 7, c);
        for s in [0.0, 3.0, 33.3, 71.0, 100.0] {
            assert!((h.eval(s) - (5.0 + 0.25 * s)).abs() < 1e-12);
            let (d1, d2) = h.derivatives(s);
            assert!((d1 - 0.25).abs() < 1e-12 && d2.abs() < 1e-12);
        }
        let b = h.bounds(10.0, 20.0);
        assert!((b.slope_lo - 0.25).abs() < 1e-12 && (b.slope_hi - 0.25).abs() < 1e-12);
    }

    #[test]
    fn the_bounds_hold_at_dense_samples_and_finite_differences() {
        let h = hill();
        for (a, b) in [(0.0, 300.0), (40.0, 60.0), (95.0, 96.0), (180.0, 260.0)] {
            let bd = h.bounds(a, b);
            for i in 0..=400 {
                let s = a + (b - a) * i as f64 / 400.0;
                let v = h.eval(s);
                assert!(
                    bd.lo - 1e-9 <= v && v <= bd.hi + 1e-9,
                    "h({s}) = {v} outside {bd:?}"
                );
                let (d1, d2) = h.derivatives(s);
                assert!(bd.slope_lo - 1e-9 <= d1 && d1 <= bd.slope_hi + 1e-9);
                assert!(d2.abs() <= bd.bend + 1e-9);
                // The derivative against a central difference.
                if s > 1e-3 && s < 300.0 - 1e-3 {
                    let fd = (h.eval(s + 1e-4) - h.eval(s - 1e-4)) / 2e-4;
                    assert!((fd - d1).abs() < 1e-5, "{fd} vs {d1}");
                }
            }
        }
        // Flat before the ramp's support, at the top in the middle.
        assert_eq!(h.bounds(0.0, 5.0).hi, 10.0);
        assert!((h.eval(150.0) - 40.0).abs() < 1e-12);
    }
}
