//! A B-spline as polynomial pieces, one per knot span, in the power basis of a local
//! parameter `u` in `[0, 1]`: the fast form for the many evaluations of Steps 7 and 8
//! (check points, arc length), where de Boor's recursion and the span search dominate.
//!
//! A piece is built from one span's Bézier control points and knows nothing of the spline:
//! the spline yields its own pieces (`BSpline::pieces`), as kurbo's `QuadSpline::to_quads`.

use crate::geometry::point::{Point, Vec2};

/// The highest degree accepted ("polynomials of any degree", within reason): a piece keeps its
/// power-basis coefficients in a fixed array of `MAX_DEGREE + 1`.
pub const MAX_DEGREE: usize = 7;

/// One knot span `[a, b]` of a curve as `p(u) = c_0 + c_1 u + ... + c_k u^k`, `u = (t - a) / (b - a)`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Piece {
    /// The span's knot index `j` in the curve (`[knots[j], knots[j + 1]]`).
    pub span: usize,
    /// Start of the span in the curve parameter.
    pub a: f64,
    /// End of the span in the curve parameter.
    pub b: f64,
    degree: usize,
    coeffs: [Vec2; MAX_DEGREE + 1],
    speed_bound: f64,
}

impl Piece {
    /// The piece of knot span `span`, `[a, b]` with `a < b`, from its Bézier control points
    /// `bez` (degree `bez.len() - 1`, at most [`MAX_DEGREE`]).
    pub fn from_bezier(span: usize, a: f64, b: f64, bez: &[Point]) -> Piece {
        let k = bez.len() - 1;
        let mut coeffs = [Vec2::default(); MAX_DEGREE + 1];
        // Bézier to power basis: c_m = C(k, m) * sum_i (-1)^(m - i) C(m, i) b_i.
        for (m, c) in coeffs.iter_mut().enumerate().take(k + 1) {
            let mut acc = Vec2::default();
            for (i, b) in bez.iter().enumerate().take(m + 1) {
                let sign = if (m - i) % 2 == 0 { 1.0 } else { -1.0 };
                acc = acc + b.to_vec2() * (sign * binomial(m, i));
            }
            *c = acc * binomial(k, m);
        }
        let speed_bound = bez
            .windows(2)
            .map(|w| (w[1] - w[0]).length() * k as f64)
            .fold(0.0, f64::max);
        Piece {
            span,
            a,
            b,
            degree: k,
            coeffs,
            speed_bound,
        }
    }

    /// The point at local parameter `u` (Horner).
    pub fn point(&self, u: f64) -> Point {
        let mut acc = self.coeffs[self.degree];
        for m in (0..self.degree).rev() {
            acc = acc * u + self.coeffs[m];
        }
        acc.to_point()
    }

    /// `dp/du` at `u`; divide by `b - a` for the curve's `ds/dt`.
    pub fn velocity_u(&self, u: f64) -> Vec2 {
        let k = self.degree;
        if k == 0 {
            return Vec2::default();
        }
        let mut acc = self.coeffs[k] * k as f64;
        for m in (1..k).rev() {
            acc = acc * u + self.coeffs[m] * m as f64;
        }
        acc
    }

    /// `d²p/du²` at `u`; divide by `(b - a)²` for the curve's `d²s/dt²`.
    pub fn acceleration_u(&self, u: f64) -> Vec2 {
        let k = self.degree;
        if k < 2 {
            return Vec2::default();
        }
        let mut acc = self.coeffs[k] * (k * (k - 1)) as f64;
        for m in (2..k).rev() {
            acc = acc * u + self.coeffs[m] * (m * (m - 1)) as f64;
        }
        acc
    }

    /// The point, `dp/du` and `d²p/du²` at `u`, in one Horner pass.
    pub fn jet_u(&self, u: f64) -> (Point, Vec2, Vec2) {
        let mut p = self.coeffs[self.degree];
        let (mut d1, mut d2) = (Vec2::default(), Vec2::default());
        for m in (0..self.degree).rev() {
            d2 = d2 * u + d1;
            d1 = d1 * u + p;
            p = p * u + self.coeffs[m];
        }
        (p.to_point(), d1, d2 * 2.0)
    }

    /// An upper bound of `|dp/du|` on `[0, 1]`: the longest control point of the derivative's
    /// Bézier form, `k |b_(i+1) - b_i|` (convex-hull property), close to the true maximum.
    pub fn speed_bound(&self) -> f64 {
        self.speed_bound
    }

    /// The curve parameter of local `u`.
    pub fn t(&self, u: f64) -> f64 {
        self.a + (self.b - self.a) * u
    }

    /// Arc length over `[u0, u1]`, by one 5-point Gauss–Legendre rule.
    pub fn arc(&self, u0: f64, u1: f64) -> f64 {
        let (mid, half) = (0.5 * (u0 + u1), 0.5 * (u1 - u0));
        GAUSS_5
            .iter()
            .map(|&(x, w)| w * self.velocity_u(mid + half * x).length())
            .sum::<f64>()
            * half
    }

    /// Arc length of the whole span, by [`ARC_PIECES`] Gauss–Legendre pieces.
    pub fn length(&self) -> f64 {
        (0..ARC_PIECES)
            .map(|p| {
                self.arc(
                    p as f64 / ARC_PIECES as f64,
                    (p + 1) as f64 / ARC_PIECES as f64,
                )
            })
            .sum()
    }
}

/// The arc length of the Bézier piece `bez` ([`Piece::length`] of its piece: the same
/// quadrature, so the same value).
pub fn bezier_length(bez: &[Point]) -> f64 {
    Piece::from_bezier(0, 0.0, 1.0, bez).length()
}

/// Gauss–Legendre pieces per span for [`Piece::length`].
pub const ARC_PIECES: usize = 4;

/// Gauss–Legendre nodes and weights on `[-1, 1]`, 5 points (exact to degree 9).
pub const GAUSS_5: [(f64, f64); 5] = [
    (0.0, 0.568_888_888_888_888_9),
    (-0.538_469_310_105_683, 0.478_628_670_499_366_5),
    (0.538_469_310_105_683, 0.478_628_670_499_366_5),
    (-0.906_179_845_938_664, 0.236_926_885_056_189_1),
    (0.906_179_845_938_664, 0.236_926_885_056_189_1),
];

/// The binomial coefficient `C(n, r)`, `n <= 2 * MAX_DEGREE` (the degree of a product of two
/// pieces' derivatives), from a table: the Bernstein conversions and bounds ask for them in
/// their innermost loops. Every entry is an integer, exact in an `f64`.
pub(crate) fn binomial(n: usize, r: usize) -> f64 {
    BINOMIALS[n][r]
}

const BINOMIAL_ROWS: usize = 2 * MAX_DEGREE + 1;

/// Pascal's triangle up to row `2 * MAX_DEGREE` (zero past the diagonal).
const BINOMIALS: [[f64; BINOMIAL_ROWS]; BINOMIAL_ROWS] = {
    let mut t = [[0u64; BINOMIAL_ROWS]; BINOMIAL_ROWS];
    let mut n = 0;
    while n < BINOMIAL_ROWS {
        t[n][0] = 1;
        let mut r = 1;
        while r <= n {
            t[n][r] = t[n - 1][r - 1] + t[n - 1][r];
            r += 1;
        }
        n += 1;
    }
    let mut out = [[0.0; BINOMIAL_ROWS]; BINOMIAL_ROWS];
    let mut n = 0;
    while n < BINOMIAL_ROWS {
        let mut r = 0;
        while r < BINOMIAL_ROWS {
            out[n][r] = t[n][r] as f64;
            r += 1;
        }
        n += 1;
    }
    out
};
