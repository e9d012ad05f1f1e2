//! A curve prepared once for flying: the spline, its first and second derivative curves and
//! its arc-length table, built once per flight and shared by the timing law
//! ([`crate::uav::timing`]) and the guidance ([`crate::uav::guidance`]).

use crate::curve::bspline::{BSpline, CurvePoint, signed_curvature};
use crate::curve::derivative::DerivativeCurve;
use crate::curve::pieces::Piece;
use crate::geometry::point::{Point, Vec2};

/// The spline with what flying it evaluates again and again: its polynomial pieces (a point
/// and two derivatives by Horner's rule, where de Boor's recursion and the knot search took
/// most of a flight's time) and its arc-length table.
#[derive(Clone, Debug)]
pub struct FlightCurve<'a> {
    spline: &'a BSpline,
    /// The non-empty spans as polynomials, in curve order (at least one: a spline's domain is
    /// not empty).
    pieces: Vec<Piece>,
    table: ArcLengthTable,
}

impl<'a> FlightCurve<'a> {
    /// `spline` prepared, its table at `spacing` metres of arc length.
    pub fn new(spline: &'a BSpline, spacing: f64) -> Self {
        let derivatives = spline.derivatives();
        let table = ArcLengthTable::new(spline, &derivatives.d1, spacing);
        FlightCurve {
            spline,
            pieces: spline.pieces(),
            table,
        }
    }

    /// The piece holding `t` (`[a, b)`, the end pieces beyond the domain, as the spline's
    /// own span search) and `t`'s local parameter in it.
    fn piece_at(&self, t: f64) -> (&Piece, f64) {
        let i = self
            .pieces
            .partition_point(|p| p.b <= t)
            .min(self.pieces.len() - 1);
        let p = &self.pieces[i];
        (p, (t - p.a) / (p.b - p.a))
    }

    /// The point, first and second derivative at `t`, with one search for its piece.
    pub fn jet(&self, t: f64) -> (Point, Vec2, Vec2) {
        let (p, u) = self.piece_at(t);
        let rate = 1.0 / (p.b - p.a);
        let (point, d1, d2) = p.jet_u(u);
        (point, d1 * rate, d2 * (rate * rate))
    }

    /// The spline.
    pub fn spline(&self) -> &'a BSpline {
        self.spline
    }

    /// The arc-length table.
    pub fn table(&self) -> &ArcLengthTable {
        &self.table
    }

    /// The arc length, metres.
    pub fn length(&self) -> f64 {
        self.table.length
    }

    /// The point `s(t)`.
    pub fn point(&self, t: f64) -> Point {
        let (p, u) = self.piece_at(t);
        p.point(u)
    }

    /// The first derivative `s'(t)`.
    pub fn d1(&self, t: f64) -> Vec2 {
        self.jet(t).1
    }

    /// The second derivative `s''(t)`.
    pub fn d2(&self, t: f64) -> Vec2 {
        self.jet(t).2
    }

    /// The signed curvature at arc length `s` (clamped to the curve).
    pub fn curvature_at_arc(&self, s: f64) -> f64 {
        let t = self.table.t_at(s.clamp(0.0, self.table.length));
        let (_, d1, d2) = self.jet(t);
        signed_curvature(d1, d2)
    }
}

/// Parametric speeds `|s'(t)|` below this are treated as a stop of the parametrisation (a
/// sharp corner), where the parameter rate is not finite.
pub(crate) const MIN_PARAMETRIC_SPEED: f64 = 1e-12;

/// Points of a curve at equal arc length, the table behind `t(s)`.
///
/// Invariant: `points[i]` lies at arc length `i * spacing` (the last one at `length`), at
/// least two points.
#[derive(Clone, Debug)]
pub struct ArcLengthTable {
    /// The spacing, metres.
    pub spacing: f64,
    /// The arc length of the curve, metres.
    pub length: f64,
    /// The table points.
    pub points: Vec<CurvePoint>,
    /// `|s'(t)|` at each table point.
    pub parametric_speeds: Vec<f64>,
}

impl ArcLengthTable {
    /// The table of `spline` at `spacing` metres (`d1` is its derivative).
    pub fn new(spline: &BSpline, d1: &DerivativeCurve, spacing: f64) -> Self {
        // Both ends are always in: `points_at_spacing` returns at least two points.
        let points = spline.points_at_spacing(spacing);
        let length = spline.length();
        let parametric_speeds = points.iter().map(|p| d1.eval(p.t).length()).collect();
        ArcLengthTable {
            spacing,
            length,
            points,
            parametric_speeds,
        }
    }

    /// The arc length at table point `i`.
    pub fn s_at(&self, i: usize) -> f64 {
        if i + 1 >= self.points.len() {
            self.length
        } else {
            self.spacing * i as f64
        }
    }

    /// The table segment `[i, i + 1]` holding arc length `s` (clamped to the curve).
    pub fn segment_of(&self, s: f64) -> usize {
        let last = self.points.len() - 2;
        if s <= 0.0 {
            0
        } else {
            ((s / self.spacing) as usize).min(last)
        }
    }

    /// The parameter `t(s)` at arc length `s`: cubic Hermite in the table, with the exact
    /// slopes `dt/ds = 1 / |s'(t)|` at the ends of each segment.
    pub fn t_at(&self, s: f64) -> f64 {
        let i = self.segment_of(s);
        let (s0, s1) = (self.s_at(i), self.s_at(i + 1));
        let (t0, t1) = (self.points[i].t, self.points[i + 1].t);
        let h = s1 - s0;
        if h <= 0.0 {
            return t0;
        }
        let secant = (t1 - t0) / h;
        let slope = |speed: f64| {
            if speed > MIN_PARAMETRIC_SPEED && 1.0 / speed < HERMITE_SLOPE_LIMIT * secant {
                1.0 / speed
            } else {
                secant
            }
        };
        let (m0, m1) = (
            slope(self.parametric_speeds[i]),
            slope(self.parametric_speeds[i + 1]),
        );
        let u = ((s - s0) / h).clamp(0.0, 1.0);
        let (u2, u3) = (u * u, u * u * u);
        (2.0 * u3 - 3.0 * u2 + 1.0) * t0
            + (u3 - 2.0 * u2 + u) * h * m0
            + (-2.0 * u3 + 3.0 * u2) * t1
            + (u3 - u2) * h * m1
    }
}

/// Hermite end slopes larger than this multiple of the secant slope (near a stop of the
/// parametrisation) fall back to the secant, which keeps `t(s)` monotone there.
const HERMITE_SLOPE_LIMIT: f64 = 3.0;

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_pieces_evaluate_as_de_boor_does_at_knots_and_past_the_ends() {
        for k in 1..=5 {
            let pts = (0..9).map(|i| Point::new(i as f64 * 3.0, ((i * 7) % 5) as f64));
            let spline = BSpline::clamped_uniform(pts.collect(), k).unwrap();
            let d = spline.derivatives();
            let curve = FlightCurve::new(&spline, 0.5);
            let (a, b) = spline.domain();
            let knots = spline.knots().iter().copied();
            let inside = (0..=40).map(|i| a + (b - a) * i as f64 / 40.0);
            for t in knots.chain(inside).chain([a - 0.1, b + 0.1]) {
                let (p, d1, d2) = curve.jet(t);
                let scale = 1.0 + d1.length() + d2.length();
                assert!(p.distance(spline.eval(t)) < 1e-9, "k={k} t={t}");
                assert!((d1 - d.d1.eval(t)).length() < 1e-9 * scale, "k={k} t={t}");
                assert!((d2 - d.d2.eval(t)).length() < 1e-9 * scale, "k={k} t={t}");
                assert_eq!((curve.point(t), curve.d1(t), curve.d2(t)), (p, d1, d2));
            }
        }
    }

    #[test]
    fn straight_line_reparametrised_by_arc_length() {
        // Unevenly spaced collinear control points: the parametrisation is far from uniform,
        // yet s(t(s)) must be the point at distance s along the line.
        let pts = [0.0, 0.1, 0.9, 1.0].map(|f| Point::new(60.0 * f, 80.0 * f));
        let spline = BSpline::clamped_uniform(pts.to_vec(), 3).unwrap();
        // Near t = 0 the inverse t(s) has a singularity about 1 m away, so the table must be
        // finer than that: 0.25 m gives about 1e-5 m.
        let curve = FlightCurve::new(&spline, 0.25);
        let table = curve.table();
        assert!((table.length - 100.0).abs() < 1e-9);
        for i in 0..=137 {
            let s = 100.0 * i as f64 / 137.0;
            let p = spline.eval(table.t_at(s));
            assert!(
                p.distance(Point::new(0.6 * s, 0.8 * s)) < 2e-5,
                "s={s}: {p:?}"
            );
        }
    }

    #[test]
    fn a_circle_has_curvature_one_over_its_radius_along_its_arc() {
        let r = 40.0;
        let pts = (0..25).map(|i| {
            let a = 1.5 * i as f64 / 24.0;
            Point::new(r * a.sin(), r * (1.0 - a.cos()))
        });
        let spline = BSpline::clamped_uniform(pts.collect(), 3).unwrap();
        let curve = FlightCurve::new(&spline, 0.5);
        assert!((curve.length() - 1.5 * r).abs() < 0.1, "{}", curve.length());
        let mid = curve.curvature_at_arc(0.5 * curve.length());
        assert!((mid - 1.0 / r).abs() < 1e-3 / r, "{mid}");
        assert_eq!(curve.curvature_at_arc(-5.0), curve.curvature_at_arc(0.0));
    }
}
