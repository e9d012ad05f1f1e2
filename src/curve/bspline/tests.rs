//! Tests of `bspline.rs`.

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
    let s =
        BSpline::clamped_uniform(vec![Point::new(0.0, 0.0), Point::new(30.0, 40.0)], 3).unwrap();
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
fn the_spacing_count_is_the_number_of_points_placed() {
    // Curves of every degree, steps from much shorter than a span to longer than the curve,
    // and the straight 50 m segment at steps that divide it exactly.
    for degree in 1..=5 {
        for n in [degree + 1, 8, 13] {
            let s = BSpline::clamped_uniform(zigzag(n), degree).unwrap();
            for step in [0.05, 0.3, 1.0, 2.5, 7.0, 1e3] {
                assert_eq!(
                    spacing_count(s.length(), step),
                    s.points_at_spacing(step).len(),
                    "degree {degree}, {n} points, step {step}"
                );
            }
        }
    }
    let line =
        BSpline::clamped_uniform(vec![Point::new(0.0, 0.0), Point::new(30.0, 40.0)], 3).unwrap();
    for (step, count) in [(5.0, 11), (10.0, 6), (50.0, 2), (25.0, 3), (100.0, 2)] {
        assert_eq!(spacing_count(line.length(), step), count, "step {step}");
        assert_eq!(line.points_at_spacing(step).len(), count, "step {step}");
    }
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

mod piece_tests {
    use super::super::*;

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
    fn one_horner_pass_gives_the_point_and_both_derivatives() {
        for k in 1..=MAX_DEGREE.min(7) {
            for p in curve(k).pieces() {
                for i in -2..=12 {
                    // Inside the span and a little beyond it (the end pieces extrapolate).
                    let u = i as f64 / 10.0;
                    let (point, d1, d2) = p.jet_u(u);
                    assert!(point.distance(p.point(u)) < 1e-12, "k={k} u={u}");
                    assert!((d1 - p.velocity_u(u)).length() < 1e-12, "k={k} u={u}");
                    assert!((d2 - p.acceleration_u(u)).length() < 1e-11, "k={k} u={u}");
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
