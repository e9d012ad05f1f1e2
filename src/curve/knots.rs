//! Knot vectors and de Boor's algorithm on raw parts, shared by the spline of points
//! ([`super::bspline::BSpline`]) and its derivative curves of vectors
//! ([`super::derivative::DerivativeCurve`]).

use crate::curve::pieces::MAX_DEGREE;

/// The index `j` of the knot span `[u_j, u_j+1)` holding `t`, with `k <= j < n`, for `n`
/// control points of degree `k`; past either end, the end span.
pub fn find_span(knots: &[f64], k: usize, n: usize, t: f64) -> usize {
    if t >= knots[n] {
        return last_nonempty_span(knots, k, n);
    }
    if t <= knots[k] {
        return k;
    }
    // The last j in [k, n) with knots[j] <= t.
    let j = knots[k..n].partition_point(|&u| u <= t) + k - 1;
    j.clamp(k, n - 1)
}

/// The last span of non-zero length (`k` when there is none).
pub fn last_nonempty_span(knots: &[f64], k: usize, n: usize) -> usize {
    (k..n).rev().find(|&j| knots[j + 1] > knots[j]).unwrap_or(k)
}

/// The blossom (polar form) of span `j` at the parameters `ts(1..=k)`, over control values
/// of any type that `lerp` interpolates.
///
/// With every `ts(r) = t` this is de Boor's algorithm; with the span's end knots it gives
/// the span's Bézier control points.
pub fn de_boor<P: Copy>(
    knots: &[f64],
    ctrl: &[P],
    k: usize,
    j: usize,
    ts: impl Fn(usize) -> f64,
    lerp: impl Fn(P, P, f64) -> P,
) -> P {
    let mut d = [ctrl[j - k]; MAX_DEGREE + 1];
    d[..=k].copy_from_slice(&ctrl[j - k..=j]);
    for r in 1..=k {
        let t = ts(r);
        for i in (r..=k).rev() {
            let lo = knots[j - k + i];
            let hi = knots[j + 1 + i - r];
            let alpha = if hi > lo { (t - lo) / (hi - lo) } else { 0.0 };
            d[i] = lerp(d[i - 1], d[i], alpha);
        }
    }
    d[k]
}

/// The clamped knot vector on `[0, 1]` for `n` control points of degree `k`.
pub fn clamped_uniform_knots(n: usize, k: usize) -> Vec<f64> {
    let interior = n - k; // number of spans
    let mut knots = Vec::with_capacity(n + k + 1);
    knots.extend(std::iter::repeat_n(0.0, k + 1));
    knots.extend((1..interior).map(|i| i as f64 / interior as f64));
    knots.extend(std::iter::repeat_n(1.0, k + 1));
    knots
}
