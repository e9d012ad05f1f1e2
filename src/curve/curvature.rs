//! Curvature of a Bézier piece proven, not sampled: a bound that cannot miss a peak.
//!
//! On a Bézier piece `p(u)` of degree `n`, the numerator `N(u) = p'(u) × p''(u)` and the
//! squared speed `S(u) = |p'(u)|²` are polynomials of degree `2n - 3` and `2n - 2`. Written in
//! the Bernstein basis, each lies between its smallest and largest coefficient, so on the
//! piece
//!
//! ```text
//! |κ(u)| = |N(u)| / S(u)^(3/2) <= max_k |N_k| / (min_k S_k)^(3/2)      (when min_k S_k > 0)
//! ```
//!
//! The bound tightens quadratically under de Casteljau subdivision, so a branch and bound over
//! halves either proves `|κ| <= limit` everywhere, finds a parameter where `|κ| > limit`, or
//! (at a depth limit) reports that it could not prove the limit, which callers treat as a
//! violation.
//!
//! Every function here takes a piece of degree at most [`MAX_DEGREE`] (the splines' own
//! limit: their work arrays live on the stack) and panics, naming the degree, on a longer
//! control list.

use crate::curve::bezier::de_casteljau;
use crate::curve::pieces::{MAX_DEGREE, binomial};
use crate::geometry::point::{Point, Vec2};

/// Deepest halving of one piece before giving up on a proof (past about 20 halvings the
/// rounding of the sub-pieces' control points dominates their bounds).
const MAX_DEPTH: u32 = 20;

/// Curvatures this close (1/m) count as equal in [`max_curvature_certified`]: below it the
/// bound of a straight piece is rounding noise.
const ABSOLUTE_ACCURACY: f64 = 1e-6;

/// Relative accuracy of [`max_curvature_certified`]'s answer.
pub const DEFAULT_CURVATURE_ACCURACY: f64 = 1e-3;

/// What the proof of a curvature limit on a piece found.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum CurvatureProof {
    /// `|κ| <= limit` at every parameter of the piece.
    Within,
    /// `|κ| > limit` at this point of the piece (the curvature there is `kappa`).
    Exceeds {
        /// Where.
        at: Point,
        /// The curvature there, 1/m.
        kappa: f64,
    },
}

/// Proves `|κ| <= limit` on the Bézier piece with control points `ctrl` (degree >= 1).
pub fn prove_curvature_within(ctrl: &[Point], limit: f64) -> CurvatureProof {
    if ctrl.len() < 3 {
        return CurvatureProof::Within; // a line segment has no curvature
    }
    prove(ctrl, &Bernstein::of(ctrl), (0.0, 1.0), limit, 0)
}

/// The proof on the part `(u0, u1)` of the piece `whole`, whose curvature polynomials there
/// are `part`. Curvatures are evaluated on `whole`, where rounding is smallest.
fn prove(
    whole: &[Point],
    part: &Bernstein,
    (u0, u1): (f64, f64),
    limit: f64,
    depth: u32,
) -> CurvatureProof {
    if part.bound() <= limit {
        return CurvatureProof::Within;
    }
    let mid = 0.5 * (u0 + u1);
    let kappa = curvature_at(whole, mid).abs();
    // A NaN curvature (zero speed) is no proof either.
    if kappa.is_nan() || kappa > limit || depth >= MAX_DEPTH {
        return CurvatureProof::Exceeds {
            at: de_casteljau(whole, mid),
            kappa,
        };
    }
    let (left, right) = part.halves();
    match prove(whole, &left, (u0, mid), limit, depth + 1) {
        CurvatureProof::Within => prove(whole, &right, (mid, u1), limit, depth + 1),
        found => found,
    }
}

/// The largest `|κ|` of a curve: the largest evaluated, and a proven upper bound on all of it.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct CurvatureMax {
    /// The largest `|κ|` evaluated at a point of the curve, 1/m: a lower bound of the maximum.
    pub seen: f64,
    /// Above `|κ|` everywhere, rounding included (cusps, where the speed vanishes, left
    /// out), and within the search's accuracy of `seen`, 1/m.
    pub bound: f64,
}

/// The largest `|κ|` on the piece, to relative `accuracy` (and 1e-6 1/m): a proven upper
/// bound ([`CurvatureMax::bound`]), every part of the piece having its bound within that
/// accuracy of a curvature evaluated on it, down to the depth limit.
pub fn max_curvature_certified(ctrl: &[Point], accuracy: f64) -> f64 {
    max_curvature_certified_above(ctrl, accuracy, CurvatureMax::default()).bound
}

/// `floor` (the largest curvature over the pieces before this one) joined with the piece's
/// own, to [`max_curvature_certified`]'s accuracy: the parts of the piece whose bound is
/// within it of `floor.seen` are not searched (their bounds are kept), so the largest over
/// many pieces costs little more than over the one that holds it.
pub fn max_curvature_certified_above(
    ctrl: &[Point],
    accuracy: f64,
    floor: CurvatureMax,
) -> CurvatureMax {
    if ctrl.len() < 3 {
        return floor;
    }
    let ends = curvature_at(ctrl, 0.0)
        .abs()
        .max(curvature_at(ctrl, 1.0).abs());
    let mut best = floor;
    if ends.is_finite() {
        best.seen = best.seen.max(ends);
    }
    branch(
        ctrl,
        &Bernstein::of(ctrl),
        (0.0, 1.0),
        accuracy,
        0,
        &mut best,
    );
    best.bound = best.bound.max(best.seen);
    best
}

/// Branch and bound on the part `(u0, u1)` of `whole`: `best` holds the largest value seen
/// and the largest bound of the parts not searched further.
fn branch(
    whole: &[Point],
    part: &Bernstein,
    (u0, u1): (f64, f64),
    accuracy: f64,
    depth: u32,
    best: &mut CurvatureMax,
) {
    let b = part.bound();
    if b <= best.seen * (1.0 + accuracy) + ABSOLUTE_ACCURACY {
        best.bound = best.bound.max(b);
        return;
    }
    let mid = 0.5 * (u0 + u1);
    let kappa = curvature_at(whole, mid).abs();
    if kappa.is_finite() {
        best.seen = best.seen.max(kappa);
    }
    if depth >= MAX_DEPTH {
        // So deep, only a cusp (no bound at all) or a peak far steeper than the rest is
        // left: keep the bound where there is one.
        if b.is_finite() {
            best.bound = best.bound.max(b);
        }
        return;
    }
    let (left, right) = part.halves();
    branch(whole, &left, (u0, mid), accuracy, depth + 1, best);
    branch(whole, &right, (mid, u1), accuracy, depth + 1, best);
}

/// The Bernstein bound on `|κ|` over the whole piece, rounding included (infinite when the
/// speed may vanish).
pub fn bound(ctrl: &[Point]) -> f64 {
    if ctrl.len() < 3 {
        return 0.0;
    }
    Bernstein::of(ctrl).bound()
}

/// The unit roundoff of `f64` arithmetic, doubled for slack (the error bounds below take
/// first-order terms only).
const EPS: f64 = f64::EPSILON;

/// The curvature's polynomials on a part of a piece, in the Bernstein basis: the numerator
/// `N = p' × p''` and the squared speed `S = |p'|²`, each with a bound on the rounding its
/// coefficients carry. Parts are cut from these scalar polynomials, not from control points:
/// halving control points rounds them by their coordinates' size, which past a few
/// halvings swamps the small part's own shape, while a halving of coefficients only adds
/// `degree` roundings of the largest of them.
#[derive(Clone, Copy, Debug)]
struct Bernstein {
    num: [f64; 2 * MAX_DEGREE],
    speed2: [f64; 2 * MAX_DEGREE],
    num_len: usize,
    speed2_len: usize,
    /// Bounds on `|computed - exact|` of every coefficient.
    num_error: f64,
    speed2_error: f64,
}

impl Bernstein {
    /// The polynomials of the piece `ctrl` (degree 2 to `MAX_DEGREE`), with the rounding of
    /// the hodographs and of the products bounded to first order.
    fn of(ctrl: &[Point]) -> Bernstein {
        let n = ctrl.len() - 1;
        let (h, a) = hodographs(ctrl);
        let (h, a) = (&h[..n], &a[..n - 1]);
        // h_i = n (P_{i+1} - P_i): one rounding in the difference, one in the product.
        let mut dh = [0.0; MAX_DEGREE];
        for (d, v) in dh.iter_mut().zip(h) {
            *d = 2.0 * EPS * v.length();
        }
        // a_i = (n - 1) (h_{i+1} - h_i): the errors of both, then two roundings.
        let mut da = [0.0; MAX_DEGREE];
        for (i, d) in da.iter_mut().enumerate().take(n - 1) {
            *d = (n - 1) as f64 * (dh[i] + dh[i + 1]) + 2.0 * EPS * a[i].length();
        }
        let mut num = [0.0; 2 * MAX_DEGREE];
        let mut speed2 = [0.0; 2 * MAX_DEGREE];
        let num_len = product_coefficients(h, a, |x, y| x.cross(y), &mut num).len();
        let speed2_len = product_coefficients(h, h, |x, y| x.dot(y), &mut speed2).len();
        // Each product's error (of its inputs, and its own rounding), weighted as the
        // coefficients weigh the products; the sums' rounding is a few more EPS of the
        // magnitudes summed.
        let terms = (2 * n + 4) as f64 * EPS;
        let (mut hs, mut as_) = ([(0.0, 0.0); MAX_DEGREE], [(0.0, 0.0); MAX_DEGREE]);
        for (i, v) in h.iter().enumerate() {
            hs[i] = (v.length(), dh[i]);
        }
        for (i, v) in a.iter().enumerate() {
            as_[i] = (v.length(), da[i]);
        }
        let (hs, as_) = (&hs[..n], &as_[..n - 1]);
        let mut num_err = [0.0; 2 * MAX_DEGREE];
        let num_err = product_coefficients_abs(hs, as_, terms, &mut num_err);
        let mut speed2_err = [0.0; 2 * MAX_DEGREE];
        let speed2_err = product_coefficients_abs(hs, hs, terms, &mut speed2_err);
        Bernstein {
            num,
            speed2,
            num_len,
            speed2_len,
            num_error: num_err.iter().copied().fold(0.0, f64::max),
            speed2_error: speed2_err.iter().copied().fold(0.0, f64::max),
        }
    }

    /// `max |N_k| / (min S_k)^(3/2)` with the coefficients' errors against the bound: above
    /// `|κ|` on the part (infinite when the speed may vanish).
    fn bound(&self) -> f64 {
        let min_s = self.speed2[..self.speed2_len]
            .iter()
            .copied()
            .fold(f64::INFINITY, f64::min)
            - self.speed2_error;
        if min_s.is_nan() || min_s <= 0.0 {
            return f64::INFINITY;
        }
        let max_n = self.num[..self.num_len]
            .iter()
            .fold(0.0f64, |m, c| m.max(c.abs()))
            + self.num_error;
        // The division, the square root and the products round a few times more.
        max_n / (min_s * min_s.sqrt()) * (1.0 + 8.0 * EPS)
    }

    /// The two halves (de Casteljau at 1/2), each halving adding `degree` roundings of
    /// the largest coefficient to the error.
    fn halves(&self) -> (Bernstein, Bernstein) {
        let (mut l, mut r) = (*self, *self);
        let num_grow = halve(&self.num[..self.num_len], &mut l.num, &mut r.num);
        let speed2_grow = halve(
            &self.speed2[..self.speed2_len],
            &mut l.speed2,
            &mut r.speed2,
        );
        for part in [&mut l, &mut r] {
            part.num_error += num_grow;
            part.speed2_error += speed2_grow;
        }
        (l, r)
    }
}

/// De Casteljau at 1/2 of the scalar coefficients `c` into `left` and `right`; the bound on
/// the rounding it adds to any coefficient.
fn halve(c: &[f64], left: &mut [f64], right: &mut [f64]) -> f64 {
    let n = c.len();
    let mut work = [0.0; 2 * MAX_DEGREE];
    work[..n].copy_from_slice(c);
    let largest = c.iter().fold(0.0f64, |m, v| m.max(v.abs()));
    left[0] = work[0];
    right[n - 1] = work[n - 1];
    for r in 1..n {
        for i in 0..n - r {
            work[i] = 0.5 * (work[i] + work[i + 1]);
        }
        left[r] = work[0];
        right[n - 1 - r] = work[n - 1 - r];
    }
    // Each level is a mean of two values no larger than the largest: one rounding of it.
    n as f64 * EPS * largest
}

/// The error bound of [`product_coefficients`] given each input's magnitude and error
/// (`(|v|, δ)`): `Σ c_ij (|f_i| δg_j + δf_i |g_j| + δf_i δg_j + terms |f_i| |g_j|)`.
fn product_coefficients_abs<'a>(
    f: &[(f64, f64)],
    g: &[(f64, f64)],
    terms: f64,
    out: &'a mut [f64],
) -> &'a [f64] {
    let (m, n) = (f.len() - 1, g.len() - 1);
    let out = &mut out[..=m + n];
    out.fill(0.0);
    for (i, &(fv, fd)) in f.iter().enumerate() {
        for (j, &(gv, gd)) in g.iter().enumerate() {
            let e = fv * gd + fd * gv + fd * gd + terms * fv * gv;
            out[i + j] += binomial(m, i) * binomial(n, j) * e;
        }
    }
    for (k, c) in out.iter_mut().enumerate() {
        *c = *c / binomial(m + n, k) * (1.0 + 4.0 * EPS);
    }
    out
}

/// The Bézier control vectors of the first and second derivatives of the piece `ctrl` (of
/// degree `n >= 2`): the first `n` and `n - 1` entries.
fn hodographs(ctrl: &[Point]) -> ([Vec2; MAX_DEGREE], [Vec2; MAX_DEGREE]) {
    let n = ctrl.len() - 1;
    assert!(
        n <= MAX_DEGREE,
        "a Bézier piece of degree {n} is above MAX_DEGREE ({MAX_DEGREE})"
    );
    let mut h = [Vec2::new(0.0, 0.0); MAX_DEGREE];
    let mut a = [Vec2::new(0.0, 0.0); MAX_DEGREE];
    for (i, w) in ctrl.windows(2).enumerate() {
        h[i] = (w[1] - w[0]) * n as f64;
    }
    for i in 0..n - 1 {
        a[i] = (h[i + 1] - h[i]) * (n - 1) as f64;
    }
    (h, a)
}

/// Bernstein coefficients of the product of two Bernstein polynomials with vector
/// coefficients, combined by `op` (a cross or a dot product), written into `out` (at least
/// `f.len() + g.len() - 1` long): the slice of them.
fn product_coefficients<'a>(
    f: &[Vec2],
    g: &[Vec2],
    op: impl Fn(Vec2, Vec2) -> f64,
    out: &'a mut [f64],
) -> &'a [f64] {
    let (m, n) = (f.len() - 1, g.len() - 1);
    let out = &mut out[..=m + n];
    out.fill(0.0);
    for (i, &fi) in f.iter().enumerate() {
        for (j, &gj) in g.iter().enumerate() {
            out[i + j] += binomial(m, i) * binomial(n, j) * op(fi, gj);
        }
    }
    for (k, c) in out.iter_mut().enumerate() {
        *c /= binomial(m + n, k);
    }
    out
}

/// Signed curvature of the Bézier piece at `u`.
pub fn curvature_at(ctrl: &[Point], u: f64) -> f64 {
    let n = ctrl.len() - 1;
    if n < 2 {
        return 0.0;
    }
    let (h, a) = hodographs(ctrl);
    let v = casteljau_vec(&h[..n], u);
    let acc = casteljau_vec(&a[..n - 1], u);
    let speed = v.length();
    v.cross(acc) / (speed * speed * speed)
}

/// De Casteljau on vectors (at most `MAX_DEGREE` of them), as [`de_casteljau`] does on points.
fn casteljau_vec(ctrl: &[Vec2], u: f64) -> Vec2 {
    let mut work = [Vec2::new(0.0, 0.0); MAX_DEGREE];
    let work = &mut work[..ctrl.len()];
    work.copy_from_slice(ctrl);
    for r in 1..work.len() {
        for i in 0..work.len() - r {
            work[i] = work[i] + (work[i + 1] - work[i]) * u;
        }
    }
    work[0]
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The quarter circle of radius `r` as a cubic with the classic handle length 0.5523 r.
    fn quarter(r: f64) -> [Point; 4] {
        let c = 0.552_284_749_8 * r;
        [
            Point::new(r, 0.0),
            Point::new(r, c),
            Point::new(c, r),
            Point::new(0.0, r),
        ]
    }

    #[test]
    fn a_straight_piece_has_no_curvature() {
        let line = [
            Point::new(0.0, 0.0),
            Point::new(1.0, 1.0),
            Point::new(2.0, 2.0),
            Point::new(4.0, 4.0),
        ];
        // Zero but for the rounding the bound must allow for.
        assert!(bound(&line) < 1e-13, "{}", bound(&line));
        assert_eq!(prove_curvature_within(&line, 1e-9), CurvatureProof::Within);
    }

    #[test]
    fn the_parabola_peak_is_found_against_its_closed_form() {
        // y = x² on [-1, 1] as a quadratic Bézier: κ(0) = 2 is the maximum.
        let p = [
            Point::new(-1.0, 1.0),
            Point::new(0.0, -1.0),
            Point::new(1.0, 1.0),
        ];
        let k = max_curvature_certified(&p, 1e-6);
        assert!((k - 2.0).abs() < 2e-6, "{k}");
        assert_eq!(prove_curvature_within(&p, 2.0001), CurvatureProof::Within);
        match prove_curvature_within(&p, 1.99) {
            CurvatureProof::Exceeds { kappa, at } => {
                assert!(kappa > 1.99);
                assert!(at.x.abs() < 0.2, "{at:?}");
            }
            CurvatureProof::Within => panic!("the peak of 2 was missed"),
        }
    }

    #[test]
    fn a_quarter_circle_is_bounded_near_one_over_r() {
        let q = quarter(5.0);
        let k = max_curvature_certified(&q, 1e-4);
        // The cubic's curvature wanders around 1/r by well under 2 %.
        assert!((k * 5.0 - 1.0).abs() < 0.02, "{k}");
        // Dense sampling never exceeds the certified maximum.
        let sampled = (0..=1000)
            .map(|i| curvature_at(&q, i as f64 / 1000.0).abs())
            .fold(0.0, f64::max);
        assert!(sampled <= k * (1.0 + 1e-12), "{sampled} > {k}");
        assert!(k <= sampled * (1.0 + 2e-4));
    }

    #[test]
    fn the_maximum_is_an_upper_bound_far_from_the_origin() {
        // A quarter circle 100 km out, searched to 1e-9: halving its control points would
        // round them by their coordinates (1e-11 m) against a shape of metres; the bound is
        // still above every sample and within the accuracy of the largest.
        for r in [0.5, 5.0, 500.0] {
            let q = quarter(r).map(|p| Point::new(p.x + 1e5, p.y - 1e5));
            let accuracy = 1e-9;
            let k = max_curvature_certified(&q, accuracy);
            let sampled = (0..=20_000)
                .map(|i| curvature_at(&q, i as f64 / 20_000.0).abs())
                .fold(0.0, f64::max);
            assert!(sampled <= k, "r {r}: {sampled} > {k}");
            assert!(
                k <= sampled * (1.0 + 1e-6) + ABSOLUTE_ACCURACY,
                "r {r}: {k} vs {sampled}"
            );
            let found = max_curvature_certified_above(&q, accuracy, CurvatureMax::default());
            assert!(found.seen <= found.bound && found.bound == k);
        }
    }

    #[test]
    fn a_cusp_is_never_proven_within() {
        // Control points that double back: the speed vanishes inside.
        let p = [
            Point::new(0.0, 0.0),
            Point::new(2.0, 0.0),
            Point::new(0.0, 0.0),
        ];
        assert!(matches!(
            prove_curvature_within(&p, 1e3),
            CurvatureProof::Exceeds { .. }
        ));
    }

    #[test]
    fn the_bound_holds_and_the_curvature_matches_at_the_highest_degree() {
        // A wavy piece of degree MAX_DEGREE (the stack arrays' largest): the curvature at a
        // point agrees with central differences of de Casteljau, no sample exceeds the
        // certified maximum, and the bound is above both.
        let p: Vec<Point> = (0..=MAX_DEGREE)
            .map(|i| Point::new(i as f64 * 2.0, if i % 2 == 0 { 0.0 } else { 1.5 }))
            .collect();
        let h = 1e-4;
        let mut sampled: f64 = 0.0;
        for i in 1..100 {
            let u = i as f64 / 100.0;
            let (a, b, c) = (
                de_casteljau(&p, u - h),
                de_casteljau(&p, u),
                de_casteljau(&p, u + h),
            );
            let d1 = (c - a) * (0.5 / h);
            let d2 = (c - b - (b - a)) * (1.0 / (h * h));
            let finite = d1.cross(d2) / d1.length().powi(3);
            let k = curvature_at(&p, u);
            assert!(
                (k - finite).abs() < 1e-4 * (1.0 + k.abs()),
                "{u}: {k} vs {finite}"
            );
            sampled = sampled.max(k.abs());
        }
        let max = max_curvature_certified(&p, 1e-4);
        assert!(sampled <= max * (1.0 + 1e-9), "{sampled} > {max}");
        assert!(bound(&p) >= max);
    }

    #[test]
    #[should_panic(expected = "above MAX_DEGREE")]
    fn a_piece_above_the_highest_degree_is_refused_by_name() {
        let p: Vec<Point> = (0..MAX_DEGREE + 2)
            .map(|i| Point::new(i as f64, (i % 2) as f64))
            .collect();
        let _ = bound(&p);
    }
}
