//! Clamped ("open uniform") B-spline curves, paper §2.2, eqs. (5) to (7).
//!
//! The paper's "open uniform B-spline of third degree" is the textbook clamped spline: the
//! end knots are repeated `degree + 1` times and the interior knots are uniform, so the curve
//! interpolates its first and last control points (start and goal). Evaluation is de Boor's
//! algorithm; derivatives are B-splines of lower degree (the hodograph), exact, not
//! finite differences. The knot vector is the full one, so any standard evaluator
//! (`scipy.interpolate.BSpline(knots, control_points, degree)`) reproduces the curve.

use crate::curve::derivative::DerivativeCurve;
pub use crate::curve::knots::clamped_uniform_knots;
use crate::curve::knots::{de_boor, find_span};
pub use crate::curve::pieces::MAX_DEGREE;
use crate::curve::pieces::Piece;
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

    /// The Bézier control points of span `j` (`degree + 1` of them).
    pub fn bezier_span(&self, j: usize) -> Vec<Point> {
        let k = self.degree;
        let (a, b) = (self.knots[j], self.knots[j + 1]);
        (0..=k)
            .map(|i| self.de_boor(j, |r| if r <= k - i { a } else { b }))
            .collect()
    }

    /// The arc length, by Gauss–Legendre quadrature of `|s'(t)|`.
    pub fn length(&self) -> f64 {
        self.pieces().iter().map(Piece::length).sum()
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
        let mut out = Vec::with_capacity((total / step) as usize + 2);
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
mod tests {
    use super::*;

    fn zigzag(n: usize) -> Vec<Point> {
        (0..n)
            .map(|i| {
                Point::new(
                    i as f64 * 3.0,
                    if i % 2 == 0 { 0.0 } else { 4.0 + i as f64 },
                )
            })
            .collect()
    }

    #[test]
    fn eq5_basis_matches_cox_de_boor_on_uniform_knots() {
        // A spline with unit-spaced knots: N_{i,3}(t) = B(t - (i + 2)) by eq. (5).
        let s = BSpline {
            degree: 3,
            knots: (0..12).map(f64::from).collect(),
            control_points: zigzag(8),
        };
        for step in 0..=100 {
            let t = 3.0 + 5.0 * step as f64 / 100.0;
            let j = s.span(t);
            let n = s.basis_functions(j, t);
            for (r, value) in n.iter().enumerate() {
                let i = j - 3 + r;
                let expected = uniform_cubic_basis(t - (i as f64 + 2.0));
                assert!(
                    (value - expected).abs() < 1e-12,
                    "t={t} i={i}: {value} vs {expected}"
                );
            }
        }
    }

    #[test]
    fn eq5_basis_sums_to_one() {
        for step in 0..=50 {
            let t = step as f64 / 50.0;
            let sum: f64 = (-3..=3).map(|i| uniform_cubic_basis(t - i as f64)).sum();
            assert!((sum - 1.0).abs() < 1e-14, "{sum}");
        }
    }

    #[test]
    fn clamped_basis_is_a_partition_of_unity_for_every_degree() {
        for k in 1..=MAX_DEGREE {
            let s = BSpline::clamped_uniform(zigzag(12), k).unwrap();
            for step in 0..=200 {
                let t = step as f64 / 200.0;
                let n = s.basis_functions(s.span(t), t);
                let sum: f64 = n.iter().sum();
                assert!((sum - 1.0).abs() < 1e-12, "k={k} t={t} sum={sum}");
                assert!(n.iter().all(|&v| v >= -1e-15));
            }
        }
    }

    #[test]
    fn interpolates_start_and_goal_for_every_degree() {
        for k in 1..=MAX_DEGREE {
            let pts = zigzag(10);
            let s = BSpline::clamped_uniform(pts.clone(), k).unwrap();
            assert_eq!(s.knots.len(), s.control_points.len() + k + 1);
            assert!(s.eval(0.0).distance(pts[0]) < 1e-12, "k={k}");
            assert!(s.eval(1.0).distance(pts[9]) < 1e-12, "k={k}");
        }
    }

    #[test]
    fn de_boor_agrees_with_the_basis_sum_of_eq6() {
        let s = BSpline::clamped_uniform(zigzag(9), 3).unwrap();
        for step in 0..=77 {
            let t = step as f64 / 77.0;
            let j = s.span(t);
            let n = s.basis_functions(j, t);
            let sum = n.iter().enumerate().fold(Vec2::default(), |acc, (r, &w)| {
                acc + s.control_points[j - 3 + r].to_vec2() * w
            });
            assert!(s.eval(t).distance(sum.to_point()) < 1e-12);
        }
    }

    #[test]
    fn derivatives_match_finite_differences() {
        for k in 2..=5 {
            let s = BSpline::clamped_uniform(zigzag(9), k).unwrap();
            let d = s.derivatives();
            let h = 1e-6;
            for step in 1..40 {
                let t = step as f64 / 40.0 + 0.003; // stay off the knots, where s'' jumps
                let fd1 = (s.eval(t + h) - s.eval(t - h)) * (0.5 / h);
                let fd2 = (d.d1.eval(t + h) - d.d1.eval(t - h)) * (0.5 / h);
                let e1 = (d.d1.eval(t) - fd1).length() / (1.0 + fd1.length());
                let e2 = (d.d2.eval(t) - fd2).length() / (1.0 + fd2.length());
                assert!(e1 < 1e-6 && e2 < 1e-5, "k={k} t={t}: {e1} {e2}");
            }
        }
    }

    #[test]
    fn quadratic_bezier_curvature_matches_the_parabola() {
        // Control points (-1, 1), (0, -1), (1, 1) give x = 2t - 1, y = (1 - 2t)^2: the parabola
        // y = x^2, whose curvature at x is 2 / (1 + 4 x^2)^(3/2).
        let s = BSpline::clamped_uniform(
            vec![
                Point::new(-1.0, 1.0),
                Point::new(0.0, -1.0),
                Point::new(1.0, 1.0),
            ],
            2,
        )
        .unwrap();
        let d = s.derivatives();
        for step in 0..=10 {
            let t = step as f64 / 10.0;
            let x = s.eval(t).x;
            assert!((s.eval(t).y - x * x).abs() < 1e-12);
            let expected = 2.0 / (1.0 + 4.0 * x * x).powf(1.5);
            assert!((d.curvature(t) - expected).abs() < 1e-10, "t={t}");
        }
    }

    #[test]
    fn new_checks_every_part() {
        let cp = zigzag(5);
        let good = clamped_uniform_knots(5, 3);
        assert!(BSpline::new(3, good.clone(), cp.clone()).is_ok());
        let e = |k, u: Vec<f64>, c: Vec<Point>| BSpline::new(k, u, c).unwrap_err().to_string();
        assert_eq!(
            e(3, good[1..].to_vec(), cp.clone()),
            "knots must have 9 entries for 5 control points of degree 3, got 8"
        );
        let mut bad = good.clone();
        bad.swap(4, 5);
        assert_eq!(
            e(3, bad, cp.clone()),
            "knots must not decrease, but [5] < [4]"
        );
        assert_eq!(
            e(0, good.clone(), cp.clone()),
            "degree must be in 1..=7, got 0"
        );
        assert_eq!(
            e(3, vec![0.0; 9], cp.clone()),
            "knots leave an empty domain"
        );
        assert_eq!(
            e(5, clamped_uniform_knots(5, 3), cp),
            "a curve needs at least 6 control points, got 5"
        );
    }

    #[test]
    fn straight_segment_length_and_spacing() {
        let s = BSpline::clamped_uniform(vec![Point::new(0.0, 0.0), Point::new(30.0, 40.0)], 3)
            .unwrap();
        assert_eq!(s.control_points.len(), 4);
        assert!((s.length() - 50.0).abs() < 1e-9);
        let pts = s.points_at_spacing(5.0);
        assert_eq!(pts.len(), 11);
        for w in pts.windows(2) {
            assert!((w[0].point.distance(w[1].point) - 5.0).abs() < 1e-9);
        }
        assert!(s.derivatives().curvature(0.3).abs() < 1e-12);
    }

    #[test]
    fn points_at_spacing_are_equally_spaced_along_a_curve() {
        let s = BSpline::clamped_uniform(zigzag(8), 3).unwrap();
        let pts = s.points_at_spacing(0.5);
        let n = pts.len();
        // The arc between neighbours, by 200 fine chords, is the step to 0.2 %.
        let arc = |t0: f64, t1: f64| -> f64 {
            (0..200)
                .map(|i| {
                    s.eval(t0 + (t1 - t0) * i as f64 / 200.0)
                        .distance(s.eval(t0 + (t1 - t0) * (i + 1) as f64 / 200.0))
                })
                .sum()
        };
        for w in pts[..n - 1].windows(2) {
            let a = arc(w[0].t, w[1].t);
            assert!((a - 0.5).abs() < 1e-3, "{a}");
        }
        // As many points as the length holds, and the last gap is at most one step.
        assert_eq!(n, (s.length() / 0.5).ceil() as usize + 1);
        let last = arc(pts[n - 2].t, pts[n - 1].t);
        assert!(last > 0.0 && last <= 0.5 + 1e-3, "{last}");
    }

    #[test]
    fn bezier_spans_reproduce_the_curve() {
        let s = BSpline::clamped_uniform(zigzag(7), 3).unwrap();
        for j in s.spans() {
            let b = s.bezier_span(j);
            let (a, c) = (s.knots[j], s.knots[j + 1]);
            for step in 0..=10 {
                let u = step as f64 / 10.0;
                let direct = s.eval(a + (c - a) * u);
                assert!(de_casteljau(&b, u).distance(direct) < 1e-11);
            }
        }
    }

    fn de_casteljau(b: &[Point], u: f64) -> Point {
        let mut p = b.to_vec();
        for r in 1..p.len() {
            for i in 0..p.len() - r {
                p[i] = p[i].lerp(p[i + 1], u);
            }
        }
        p[0]
    }

    #[test]
    fn bad_input_is_an_error() {
        assert_eq!(
            BSpline::clamped_uniform(zigzag(5), 0).unwrap_err(),
            SplineError::Degree(0)
        );
        assert_eq!(
            BSpline::clamped_uniform(zigzag(5), 8)
                .unwrap_err()
                .to_string(),
            "degree must be in 1..=7, got 8"
        );
        assert_eq!(
            BSpline::clamped_uniform(zigzag(1), 3).unwrap_err(),
            SplineError::TooFewPoints { needed: 2, got: 1 }
        );
        let mut p = zigzag(5);
        p[2].x = f64::NAN;
        assert_eq!(
            BSpline::clamped_uniform(p, 3).unwrap_err(),
            SplineError::NotFinite(2)
        );
    }
}

#[cfg(test)]
mod piece_tests {
    use super::*;

    fn curve(k: usize) -> BSpline {
        let pts = (0..9)
            .map(|i| Point::new(i as f64 * 2.0, ((i * 7) % 5) as f64))
            .collect();
        BSpline::clamped_uniform(pts, k).unwrap()
    }

    #[test]
    fn pieces_agree_with_de_boor_and_the_derivative_curve() {
        for k in 1..=MAX_DEGREE.min(7) {
            let c = curve(k.min(8));
            let d1 = c.derivative();
            for p in c.pieces() {
                for i in 0..=10 {
                    let u = i as f64 / 10.0;
                    let t = p.t(u);
                    assert!(p.point(u).distance(c.eval(t)) < 1e-9, "k={k}");
                    if k >= 2 && i > 0 && i < 10 {
                        let a = p.acceleration_u(u) * (1.0 / ((p.b - p.a) * (p.b - p.a)));
                        assert!(
                            (a - c.derivative().derivative().eval(t)).length()
                                < 1e-5 * (1.0 + a.length()),
                            "k={k}"
                        );
                    }
                    // At a knot the derivative curve of degree 0 takes the next span's value.
                    if i > 0 && i < 10 {
                        let v = p.velocity_u(u) * (1.0 / (p.b - p.a));
                        assert!((v - d1.eval(t)).length() < 1e-7, "k={k}");
                    }
                }
            }
        }
    }

    #[test]
    fn speed_bound_holds() {
        for p in curve(3).pieces() {
            let max = (0..=100)
                .map(|i| p.velocity_u(i as f64 / 100.0).length())
                .fold(0.0, f64::max);
            assert!(max <= p.speed_bound() + 1e-12 && p.speed_bound() < 3.0 * max);
        }
    }

    #[test]
    fn length_of_a_straight_piece_is_exact() {
        let c =
            BSpline::clamped_uniform(vec![Point::new(0.0, 0.0), Point::new(3.0, 4.0)], 3).unwrap();
        let total: f64 = c.pieces().iter().map(Piece::length).sum();
        assert!((total - 5.0).abs() < 1e-12);
    }
}
