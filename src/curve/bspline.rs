//! Clamped ("open uniform") B-spline curves, paper §2.2, eqs. (5) to (7).
//!
//! The paper's "open uniform B-spline of third degree" is the textbook clamped spline: the
//! end knots are repeated `degree + 1` times and the interior knots are uniform, so the curve
//! interpolates its first and last control points (start and goal). Evaluation is de Boor's
//! algorithm; derivatives are B-splines of lower degree (the hodograph), exact, not
//! finite differences. The knot vector is the full one, so any standard evaluator
//! (`scipy.interpolate.BSpline(knots, control_points, degree)`) reproduces the curve.

pub use crate::curve::bezier::BezierSpan;
use crate::curve::derivative::DerivativeCurve;
pub use crate::curve::knots::clamped_uniform_knots;
use crate::curve::knots::{de_boor, find_span};
pub use crate::curve::pieces::MAX_DEGREE;
use crate::curve::pieces::{Piece, bezier_length};
use crate::geometry::point::{Point, Vec2};
use serde::Serialize;
use std::fmt;

/// A B-spline curve in the plane.
///
/// Invariants, kept by the two constructors ([`BSpline::new`], [`BSpline::clamped_uniform`])
/// and private fields: `1 <= degree <= MAX_DEGREE`, at least `degree + 1` finite control points,
/// `knots.len() == control_points.len() + degree + 1` finite non-decreasing knots, a non-empty
/// domain. Serializes as `{"degree", "knots", "control_points"}` (the `plan --json` contract).
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct BSpline {
    /// Polynomial degree `k` of every piece.
    degree: usize,
    /// The full knot vector.
    knots: Vec<f64>,
    /// The control points `d_i` of eq. (6).
    control_points: Vec<Point>,
}

/// Why a spline could not be built.
#[derive(Clone, Debug, PartialEq)]
pub enum SplineError {
    /// The degree is outside `1..=MAX_DEGREE`.
    Degree(usize),
    /// Fewer than two control points.
    TooFewPoints {
        /// How many the curve needs.
        needed: usize,
        /// How many were given.
        got: usize,
    },
    /// A control point is NaN or infinite.
    NotFinite(usize),
    /// The knot vector does not fit the control points and degree.
    Knots(String),
}

impl fmt::Display for SplineError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            SplineError::Degree(k) => write!(f, "degree must be in 1..={MAX_DEGREE}, got {k}"),
            SplineError::TooFewPoints { needed, got } => write!(
                f,
                "a curve needs at least {needed} control points, got {got}"
            ),
            SplineError::NotFinite(i) => write!(f, "control_points[{i}] must be finite"),
            SplineError::Knots(why) => write!(f, "knots {why}"),
        }
    }
}

impl std::error::Error for SplineError {}

/// A point of a curve together with its parameter.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct CurvePoint {
    /// The curve parameter.
    pub t: f64,
    /// The position `s(t)`.
    pub point: Point,
}

/// The cubic uniform B-spline basis of eq. (5), centred at 0 on unit knot spacing.
///
/// (The paper prints the last piece as `(2 - t)^(5/3) / 6`, a typesetting slip: the cubic
/// basis is `(2 - |t|)^3 / 6` there, which is what makes it `C^2` and sum to one.)
pub fn uniform_cubic_basis(t: f64) -> f64 {
    let a = t.abs();
    if a >= 2.0 {
        0.0
    } else if a >= 1.0 {
        (2.0 - a).powi(3) / 6.0
    } else {
        (4.0 - 6.0 * a * a + 3.0 * a * a * a) / 6.0
    }
}

/// Table points per check step when placing points at equal arc length.
const ARC_TABLE_PER_STEP: f64 = 2.0;

/// Newton refinements of each point placed at equal arc length.
const NEWTON_STEPS: usize = 2;

/// Most table points per knot span, so a huge span cannot exhaust memory.
const ARC_TABLE_MAX_PER_SPAN: usize = 1 << 14;

impl BSpline {
    /// The clamped uniform B-spline of `degree` with these control points (Step 6).
    ///
    /// With fewer than `degree + 1` points the longest control-polygon edge is split at its
    /// midpoint until there are enough: the curve stays in the polygon's hull and a two-point
    /// polygon gives the straight segment flown at constant speed.
    pub fn clamped_uniform(
        mut control_points: Vec<Point>,
        degree: usize,
    ) -> Result<Self, SplineError> {
        if !(1..=MAX_DEGREE).contains(&degree) {
            return Err(SplineError::Degree(degree));
        }
        if control_points.len() < 2 {
            return Err(SplineError::TooFewPoints {
                needed: 2,
                got: control_points.len(),
            });
        }
        if let Some(i) = control_points.iter().position(|p| !p.is_finite()) {
            return Err(SplineError::NotFinite(i));
        }
        while control_points.len() < degree + 1 {
            split_longest_edge(&mut control_points);
        }
        let knots = clamped_uniform_knots(control_points.len(), degree);
        Ok(BSpline {
            degree,
            knots,
            control_points,
        })
    }

    /// A spline from its parts, as written by `bppt plan --json`, checked: degree in
    /// `1..=MAX_DEGREE`, at least `degree + 1` finite control points, `n + degree + 1` finite
    /// non-decreasing knots with a non-empty domain.
    pub fn new(
        degree: usize,
        knots: Vec<f64>,
        control_points: Vec<Point>,
    ) -> Result<Self, SplineError> {
        if !(1..=MAX_DEGREE).contains(&degree) {
            return Err(SplineError::Degree(degree));
        }
        let n = control_points.len();
        if n < degree + 1 {
            return Err(SplineError::TooFewPoints {
                needed: degree + 1,
                got: n,
            });
        }
        if let Some(i) = control_points.iter().position(|p| !p.is_finite()) {
            return Err(SplineError::NotFinite(i));
        }
        if knots.len() != n + degree + 1 {
            return Err(SplineError::Knots(format!(
                "must have {} entries for {n} control points of degree {degree}, got {}",
                n + degree + 1,
                knots.len()
            )));
        }
        if let Some(i) = knots.iter().position(|u| !u.is_finite()) {
            return Err(SplineError::Knots(format!("[{i}] must be finite")));
        }
        if let Some(i) = knots.windows(2).position(|w| w[1] < w[0]) {
            return Err(SplineError::Knots(format!(
                "must not decrease, but [{}] < [{i}]",
                i + 1
            )));
        }
        if knots[n] <= knots[degree] {
            return Err(SplineError::Knots("leave an empty domain".into()));
        }
        Ok(BSpline {
            degree,
            knots,
            control_points,
        })
    }

    /// Polynomial degree `k` of every piece, in `1..=MAX_DEGREE`.
    pub fn degree(&self) -> usize {
        self.degree
    }

    /// The full knot vector, `control_points().len() + degree() + 1` entries.
    pub fn knots(&self) -> &[f64] {
        &self.knots
    }

    /// The control points `d_i` of eq. (6).
    pub fn control_points(&self) -> &[Point] {
        &self.control_points
    }

    /// The parameter interval `[t0, t1]` the curve is defined on.
    pub fn domain(&self) -> (f64, f64) {
        (
            self.knots[self.degree],
            self.knots[self.control_points.len()],
        )
    }

    /// The index `j` of the knot span `[u_j, u_j+1)` holding `t`, with `degree <= j < n`.
    pub fn span(&self, t: f64) -> usize {
        find_span(&self.knots, self.degree, self.control_points.len(), t)
    }

    /// The point `s(t)` of eq. (6), by de Boor's algorithm.
    pub fn eval(&self, t: f64) -> Point {
        let j = self.span(t);
        self.de_boor(j, |_| t)
    }

    /// The blossom of span `j` at the parameters `ts(1..=degree)` ([`de_boor`]).
    fn de_boor(&self, j: usize, ts: impl Fn(usize) -> f64) -> Point {
        de_boor(
            &self.knots,
            &self.control_points,
            self.degree,
            j,
            ts,
            Point::lerp,
        )
    }

    /// The derivative curve `s'(t)`, a spline of vectors of one degree less.
    pub fn derivative(&self) -> DerivativeCurve {
        DerivativeCurve::of_parts(self.degree, &self.knots, &self.control_points, |a, b| b - a)
    }

    /// The first and second derivative curves, for repeated evaluation.
    pub fn derivatives(&self) -> Derivatives {
        let d1 = self.derivative();
        let d2 = d1.derivative();
        Derivatives { d1, d2 }
    }

    /// The basis functions `N_{j-k..=j, k}(t)` that are non-zero on span `j` (Cox–de Boor).
    pub fn basis_functions(&self, j: usize, t: f64) -> Vec<f64> {
        self.basis_array(j, t)[..=self.degree].to_vec()
    }

    /// [`BSpline::basis_functions`] without allocating: the first `degree + 1` entries.
    pub fn basis_array(&self, j: usize, t: f64) -> [f64; MAX_DEGREE + 1] {
        let k = self.degree;
        let u = &self.knots;
        let mut n = [0.0; MAX_DEGREE + 1];
        n[0] = 1.0;
        let mut left = [0.0; MAX_DEGREE + 1];
        let mut right = [0.0; MAX_DEGREE + 1];
        for r in 1..=k {
            left[r] = t - u[j + 1 - r];
            right[r] = u[j + r] - t;
            let mut saved = 0.0;
            for s in 0..r {
                let den = right[s + 1] + left[r - s];
                let temp = if den != 0.0 { n[s] / den } else { 0.0 };
                n[s] = saved + right[s + 1] * temp;
                saved = left[r - s] * temp;
            }
            n[r] = saved;
        }
        n
    }

    /// The indices of the knot spans of non-zero length.
    pub fn spans(&self) -> impl Iterator<Item = usize> + '_ {
        (self.degree..self.control_points.len()).filter(|&j| self.knots[j + 1] > self.knots[j])
    }

    /// Span `j` (a non-empty span) as a polynomial [`Piece`].
    pub fn piece(&self, j: usize) -> Piece {
        Piece::from_bezier(j, self.knots[j], self.knots[j + 1], &self.bezier_span(j))
    }

    /// Every non-empty span as a [`Piece`], in curve order.
    pub fn pieces(&self) -> Vec<Piece> {
        self.spans().map(|j| self.piece(j)).collect()
    }

    /// The Bézier control points of span `j` (`degree + 1` of them): point `i` is the
    /// span's blossom at `a` taken `degree - i` times and `b` taken `i` times (`[a, b]` the
    /// span), de Boor's steps at `a` shared by every point that starts with them.
    pub fn bezier_span(&self, j: usize) -> BezierSpan {
        let k = self.degree;
        let (a, b) = (self.knots[j], self.knots[j + 1]);
        let knots = &self.knots;
        // One de Boor step `r` at parameter `t` ([`de_boor`]'s inner loop).
        let step = |d: &mut [Point; MAX_DEGREE + 1], r: usize, t: f64| {
            for i in (r..=k).rev() {
                let lo = knots[j - k + i];
                let hi = knots[j + 1 + i - r];
                let alpha = if hi > lo { (t - lo) / (hi - lo) } else { 0.0 };
                d[i] = d[i - 1].lerp(d[i], alpha);
            }
        };
        let mut at_a = [Point::new(0.0, 0.0); MAX_DEGREE + 1];
        at_a[..=k].copy_from_slice(&self.control_points[j - k..=j]);
        let mut points = [Point::new(0.0, 0.0); MAX_DEGREE + 1];
        for m in 0..=k {
            // `at_a` has had its first `m` steps at `a`; the rest are at `b`.
            if m > 0 {
                step(&mut at_a, m, a);
            }
            let mut d = at_a;
            for r in m + 1..=k {
                step(&mut d, r, b);
            }
            points[k - m] = d[k];
        }
        BezierSpan::from_array(points, k + 1)
    }

    /// The Bézier control points of every non-empty span, in curve order (those of
    /// [`BSpline::spans`]): for the checks that each go over the whole curve.
    pub fn bezier_spans(&self) -> Vec<BezierSpan> {
        self.spans().map(|j| self.bezier_span(j)).collect()
    }

    /// The arc length, by Gauss–Legendre quadrature of `|s'(t)|`.
    pub fn length(&self) -> f64 {
        spans_length(&self.bezier_spans())
    }

    /// Points along the curve at arc-length spacing `step`, both ends included (Step 7).
    ///
    /// Consecutive points are `step` apart along the curve to about `1e-9` of the step (the
    /// last gap may be shorter): a table of Gauss–Legendre arc lengths brackets each target,
    /// and Newton steps on `|s'|` refine it, all on the curve's polynomial pieces.
    pub fn points_at_spacing(&self, step: f64) -> Vec<CurvePoint> {
        let pieces = self.pieces();
        // (piece, u, arc length from the curve's start to there)
        let mut table: Vec<(usize, f64, f64)> = Vec::new();
        let mut s = 0.0;
        for (pi, p) in pieces.iter().enumerate() {
            let n = ((p.length() * ARC_TABLE_PER_STEP / step).ceil() as usize)
                .clamp(1, ARC_TABLE_MAX_PER_SPAN);
            table.push((pi, 0.0, s));
            for q in 1..=n {
                let (u0, u1) = ((q - 1) as f64 / n as f64, q as f64 / n as f64);
                s += p.arc(u0, u1);
                table.push((pi, u1, s));
            }
        }
        let total = s;
        // Callers bound `total / step` (`limits::check_points`); the capacity is capped anyway.
        let capacity = ((total / step) as usize)
            .saturating_add(2)
            .min(crate::limits::MAX_CHECK_POINTS as usize);
        let mut out = Vec::with_capacity(capacity);
        let (t_start, t_end) = self.domain();
        out.push(CurvePoint {
            t: t_start,
            point: self.control_points[0],
        });
        let mut target = step;
        let mut i = 0;
        // The end point is pushed below; a target within rounding of the end is that point.
        while target < total - 1e-9 * total.max(step) {
            while table[i + 1].2 < target || table[i + 1].0 != table[i].0 {
                i += 1;
            }
            let (pi, u0, s0) = table[i];
            let (_, u1, s1) = table[i + 1];
            let p = &pieces[pi];
            let want = target - s0;
            let mut u = if s1 > s0 {
                u0 + (u1 - u0) * want / (s1 - s0)
            } else {
                u0
            };
            for _ in 0..NEWTON_STEPS {
                let speed = p.velocity_u(u).length();
                if speed <= 0.0 {
                    break;
                }
                u = (u - (p.arc(u0, u) - want) / speed).clamp(u0, u1);
            }
            out.push(CurvePoint {
                t: p.t(u),
                point: p.point(u),
            });
            target += step;
        }
        out.push(CurvePoint {
            t: t_end,
            point: *self
                .control_points
                .last()
                .expect("a curve has control points"),
        });
        out
    }

    /// Evenly spaced points in the parameter, for drawing.
    pub fn polyline(&self, count: usize) -> Vec<Point> {
        let (t0, t1) = self.domain();
        let n = count.max(2);
        (0..n)
            .map(|i| self.eval(t0 + (t1 - t0) * i as f64 / (n - 1) as f64))
            .collect()
    }
}

/// The arc length of a curve given its Bézier spans ([`BSpline::bezier_spans`]), as
/// [`BSpline::length`] measures it.
pub fn spans_length(spans: &[BezierSpan]) -> f64 {
    spans.iter().map(|b| bezier_length(b)).sum()
}

/// How many points [`BSpline::points_at_spacing`] places at `step` on a curve of arc length
/// `length` ([`BSpline::length`]), without placing them: what a report of the paper's Step 7
/// needs where no point is checked. Where the length is within rounding of a whole number of
/// steps the two can differ by one.
pub fn spacing_count(length: f64, step: f64) -> usize {
    // The targets `k * step`, `k >= 1`, short of the end by more than rounding, then the two
    // ends.
    let short_of_end = length - 1e-9 * length.max(step);
    let targets = ((short_of_end / step).ceil() - 1.0).max(0.0);
    // Saturating: a count past `usize` is of no curve a plan could hold.
    (targets as usize).saturating_add(2)
}

/// First and second derivative curves of a spline.
#[derive(Clone, Debug)]
pub struct Derivatives {
    /// `s'(t)`.
    pub d1: DerivativeCurve,
    /// `s''(t)`.
    pub d2: DerivativeCurve,
}

impl Derivatives {
    /// Signed curvature `κ = (x'y'' - y'x'') / |s'|^3` at `t` (0 where the speed vanishes).
    pub fn curvature(&self, t: f64) -> f64 {
        let v = self.d1.eval(t);
        let a = self.d2.eval(t);
        signed_curvature(v, a)
    }
}

/// Signed curvature from velocity and acceleration vectors.
pub fn signed_curvature(v: Vec2, a: Vec2) -> f64 {
    let speed = v.length();
    if speed < 1e-12 {
        0.0
    } else {
        v.cross(a) / (speed * speed * speed)
    }
}

fn split_longest_edge(points: &mut Vec<Point>) {
    let i = (0..points.len() - 1)
        .max_by(|&a, &b| {
            let la = points[a].distance_squared(points[a + 1]);
            let lb = points[b].distance_squared(points[b + 1]);
            la.total_cmp(&lb)
        })
        .expect("at least two points");
    let mid = points[i].lerp(points[i + 1], 0.5);
    points.insert(i + 1, mid);
}

#[cfg(test)]
mod tests;
