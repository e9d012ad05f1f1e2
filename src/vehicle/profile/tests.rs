use super::*;
use crate::curve::bezier::split;
use crate::curve::bspline::BSpline;
use crate::curve::curvature::curvature_at;
use crate::curve::pieces::bezier_length;
use crate::geometry::point::Point;
use rand::{RngExt, SeedableRng};
use rand_chacha::ChaCha8Rng;

fn limits() -> SpeedLimits {
    SpeedLimits {
        max_speed: 5.0,
        min_speed: 0.0,
        max_accel: 2.0,
        max_lateral_accel: 4.0,
        max_turn_rate: 1.0,
    }
}

fn straight(length: f64) -> Vec<Stretch> {
    vec![Stretch {
        s0: 0.0,
        s1: length,
        kappa: 0.0,
    }]
}

#[test]
fn a_long_straight_from_rest_to_rest_is_ramp_cruise_ramp() {
    // T = L / v + v / a when the cruise speed is reached (L >= v² / a).
    let p = SpeedProfile::new(straight(100.0), limits(), Some(0.0), Some(0.0), &[]).unwrap();
    assert!((p.duration() - (100.0 / 5.0 + 5.0 / 2.0)).abs() < 1e-12);
    assert_eq!(p.phases().len(), 3);
    assert!((p.speed_at(50.0) - 5.0).abs() < 1e-12);
}

#[test]
fn a_short_straight_never_reaches_cruise() {
    // L < v² / a: up to the middle and down, T = 2 sqrt(L / a).
    let p = SpeedProfile::new(straight(8.0), limits(), Some(0.0), Some(0.0), &[]).unwrap();
    assert!((p.duration() - 2.0 * (8.0f64 / 2.0).sqrt()).abs() < 1e-12);
    assert!((p.speed_at(4.0) - (2.0 * 2.0 * 4.0f64).sqrt()).abs() < 1e-12);
}

#[test]
fn a_free_end_leaves_at_cruise() {
    let p = SpeedProfile::new(straight(100.0), limits(), Some(5.0), None, &[]).unwrap();
    assert!((p.duration() - 20.0).abs() < 1e-12);
}

#[test]
fn an_arc_is_capped_by_the_tighter_of_turn_rate_and_lateral_acceleration() {
    // R = 2 m: u R = 2 m/s, sqrt(a_lat R) = 2.83 m/s, so the turn rate caps at 2 m/s.
    let arc = vec![Stretch {
        s0: 0.0,
        s1: 40.0,
        kappa: 0.5,
    }];
    let p = SpeedProfile::new(arc, limits(), Some(0.0), Some(0.0), &[]).unwrap();
    assert_eq!(p.caps()[0], (2.0, Cap::TurnRate));
    // 1 m up, 38 m at 2 m/s, 1 m down: 1 + 19 + 1 s.
    assert!((p.duration() - 21.0).abs() < 1e-12);
    // R = 8 m: u R = 8, sqrt(a_lat R) = 5.66 > v_max; R = 5 m: 4.47 from a_lat.
    assert_eq!(limits().cap(1.0 / 8.0), (5.0, Cap::Cruise));
    let (v, why) = limits().cap(0.2);
    assert!((v - 20f64.sqrt()).abs() < 1e-12 && why == Cap::LateralAccel);
}

#[test]
fn the_vehicle_brakes_before_a_slow_stretch_and_accelerates_after() {
    let stretches = vec![
        Stretch {
            s0: 0.0,
            s1: 50.0,
            kappa: 0.0,
        },
        Stretch {
            s0: 50.0,
            s1: 60.0,
            kappa: 1.0, // 1 m/s
        },
        Stretch {
            s0: 60.0,
            s1: 110.0,
            kappa: 0.0,
        },
    ];
    let p = SpeedProfile::new(stretches, limits(), Some(5.0), Some(5.0), &[]).unwrap();
    // (25 - 1) / (2 * 2) = 6 m of braking before s = 50, of accelerating after s = 60.
    assert!((p.speed_at(44.0) - 5.0).abs() < 1e-9);
    assert!((p.speed_at(50.0) - 1.0).abs() < 1e-9);
    assert!((p.speed_at(66.0) - 5.0).abs() < 1e-9);
    let t = 44.0 / 5.0 + 2.0 * 6.0 / 6.0 + 10.0 + 2.0 * 6.0 / 6.0 + 44.0 / 5.0;
    assert!(
        (p.duration() - t).abs() < 1e-9,
        "{} against {t}",
        p.duration()
    );
    let slow = p.slow_sections();
    assert_eq!(slow.len(), 1);
    assert_eq!(
        (slow[0].s_start, slow[0].s_end, slow[0].speed),
        (50.0, 60.0, 1.0)
    );
    // The least speed over a span: at a boundary inside it, at its ends on a ramp, and the
    // same as a fine sampling of speed_at anywhere.
    assert!((p.least_speed_between(0.0, 110.0) - 1.0).abs() < 1e-9);
    assert!((p.least_speed_between(46.0, 47.0) - p.speed_at(47.0)).abs() < 1e-12);
    assert!((p.least_speed_between(62.0, 40.0) - 1.0).abs() < 1e-9);
    for (a, b) in [(0.0, 45.0), (30.0, 55.0), (58.0, 70.0), (61.0, 110.0)] {
        let sampled = (0..=1000)
            .map(|k| p.speed_at(a + (b - a) * k as f64 / 1000.0))
            .fold(f64::INFINITY, f64::min);
        let least = p.least_speed_between(a, b);
        assert!(
            least <= sampled + 1e-12 && least >= sampled - 1e-3,
            "{a}..{b}"
        );
    }
}

#[test]
fn a_corner_stops_the_vehicle() {
    let stretches = vec![
        Stretch {
            s0: 0.0,
            s1: 20.0,
            kappa: 0.0,
        },
        Stretch {
            s0: 20.0,
            s1: 40.0,
            kappa: 0.0,
        },
    ];
    let p = SpeedProfile::new(stretches, limits(), Some(0.0), Some(0.0), &[20.0]).unwrap();
    assert!(p.speed_at(20.0).abs() < 1e-12);
    // Each leg: 20 m from rest to rest at 2 m/s², cruise 5 reached: 20 / 5 + 5 / 2.
    assert!((p.duration() - 2.0 * (4.0 + 2.5)).abs() < 1e-12);
}

#[test]
fn a_stall_speed_above_a_cap_is_refused_with_where() {
    let lim = SpeedLimits {
        min_speed: 3.0,
        ..limits()
    };
    let arc = vec![Stretch {
        s0: 0.0,
        s1: 10.0,
        kappa: 0.5,
    }];
    let err = SpeedProfile::new(arc, lim, Some(3.0), None, &[]).unwrap_err();
    assert!(matches!(err, ProfileError::BelowMinSpeed { cap, .. } if cap == 2.0));
    assert!(err.to_string().contains("least speed of 3 m/s"));
    assert_eq!(lim.hard_curvature(), (1.0f64 / 3.0).min(4.0 / 9.0));
}

#[test]
fn random_profiles_keep_every_limit_and_are_continuous() {
    let mut rng = ChaCha8Rng::seed_from_u64(27);
    let lim = limits();
    for _ in 0..200 {
        let n = rng.random_range(1..30);
        let mut s = 0.0;
        let stretches: Vec<Stretch> = (0..n)
            .map(|_| {
                let len = rng.random_range(0.01..20.0);
                let kappa = if rng.random_bool(0.5) {
                    0.0
                } else {
                    rng.random_range(0.0..3.0)
                };
                let st = Stretch {
                    s0: s,
                    s1: s + len,
                    kappa,
                };
                s += len;
                st
            })
            .collect();
        let p = SpeedProfile::new(stretches.clone(), lim, Some(0.0), Some(0.0), &[]).unwrap();
        // Phases tile the length, speeds join, every speed under its stretch's cap.
        let phases = p.phases();
        assert!(phases[0].s0.abs() < 1e-12 && phases[0].v0 == 0.0);
        for w in phases.windows(2) {
            assert!((w[0].s0 + w[0].length - w[1].s0).abs() < 1e-9);
            assert!((w[0].v1() - w[1].v0).abs() < 1e-7, "{w:?}");
            assert!((w[0].t0 + w[0].duration - w[1].t0).abs() < 1e-9);
        }
        let last = phases.last().unwrap();
        assert!((last.s0 + last.length - s).abs() < 1e-9 && last.v1() < 1e-6);
        for ph in phases {
            assert!(ph.accel.abs() <= lim.max_accel);
        }
        for (st, &(cap, _)) in stretches.iter().zip(p.caps()) {
            for f in [0.0, 0.3, 0.5, 0.9, 1.0] {
                let x = st.s0 + f * (st.s1 - st.s0);
                let v = p.speed_at(x);
                assert!(v <= cap * (1.0 + 1e-9) + 1e-9, "{v} over {cap} at {x}");
                assert!(st.kappa * v <= lim.max_turn_rate * (1.0 + 1e-9) + 1e-9);
                assert!(st.kappa * v * v <= lim.max_lateral_accel * (1.0 + 1e-9) + 1e-9);
            }
        }
        // Time and position agree both ways.
        for f in [0.1, 0.5, 0.77] {
            let t = f * p.duration();
            let (x, v, _) = p.state_at_time(t);
            assert!((p.time_at(x) - t).abs() < 1e-6 * p.duration().max(1.0));
            assert!((p.speed_at(x) - v).abs() < 1e-6);
        }
    }
}

#[test]
fn no_profile_under_the_same_caps_is_quicker() {
    // Against a fine independent discretisation of the same problem: forward-backward passes
    // on a grid of 20,000 points, with the cap at each grid point from its stretch.
    let stretches = vec![
        Stretch {
            s0: 0.0,
            s1: 30.0,
            kappa: 0.0,
        },
        Stretch {
            s0: 30.0,
            s1: 34.0,
            kappa: 0.8,
        },
        Stretch {
            s0: 34.0,
            s1: 36.0,
            kappa: 0.1,
        },
        Stretch {
            s0: 36.0,
            s1: 41.0,
            kappa: 2.0,
        },
        Stretch {
            s0: 41.0,
            s1: 90.0,
            kappa: 0.0,
        },
    ];
    let lim = limits();
    let p = SpeedProfile::new(stretches.clone(), lim, Some(0.0), Some(0.0), &[]).unwrap();
    let m = 20_000;
    let ds = 90.0 / m as f64;
    let cap_at = |s: f64| {
        stretches
            .iter()
            .filter(|st| s >= st.s0 - 1e-12 && s <= st.s1 + 1e-12)
            .map(|st| lim.cap(st.kappa).0)
            .fold(f64::INFINITY, f64::min)
    };
    let mut b: Vec<f64> = (0..=m).map(|i| cap_at(i as f64 * ds).powi(2)).collect();
    b[0] = 0.0;
    b[m] = 0.0;
    for i in 0..m {
        b[i + 1] = b[i + 1].min(b[i] + 2.0 * lim.max_accel * ds);
    }
    for i in (0..m).rev() {
        b[i] = b[i].min(b[i + 1] + 2.0 * lim.max_accel * ds);
    }
    let t: f64 = (0..m)
        .map(|i| 2.0 * ds / (b[i].sqrt() + b[i + 1].sqrt()))
        .sum();
    assert!(
        (p.duration() - t).abs() < 1e-3 * t,
        "{} against {t}",
        p.duration()
    );
}

#[test]
fn stretches_of_a_curve_bound_its_curvature_and_sum_to_its_length() {
    let spline = BSpline::clamped_uniform(
        vec![
            Point::new(0.0, 0.0),
            Point::new(10.0, 0.0),
            Point::new(12.0, 2.0),
            Point::new(12.0, 12.0),
            Point::new(20.0, 14.0),
        ],
        3,
    )
    .unwrap();
    let lim = limits();
    let spans = spline.bezier_spans();
    let stretches = curvature_stretches(&spans, &lim, DEFAULT_CAP_ACCURACY);
    let length = spline.length();
    assert!((stretches.last().unwrap().s1 - length).abs() < 1e-6 * length);
    // Every evaluated curvature lies under the bound of the stretch it falls in.
    let mut before = 0.0;
    for span in &spans {
        for i in 1..200 {
            let u = i as f64 / 200.0;
            let s = before + bezier_length(&split(span, u).0);
            let k = curvature_at(span, u).abs();
            let st = stretches
                .iter()
                .filter(|st| s >= st.s0 - 1e-6 && s <= st.s1 + 1e-6)
                .map(|st| st.kappa)
                .fold(0.0, f64::max);
            assert!(
                k <= st * (1.0 + 1e-9),
                "κ {k} over the bound {st} at s = {s}"
            );
        }
        before += bezier_length(span);
    }
    // The cap is within the accuracy where it is not cruise: a profile over the stretches is
    // at most a little slower than one over a much finer cut.
    let fine = curvature_stretches(&spans, &lim, 1e-4);
    let coarse = SpeedProfile::new(stretches, lim, Some(0.0), Some(0.0), &[]).unwrap();
    let finer = SpeedProfile::new(fine, lim, Some(0.0), Some(0.0), &[]).unwrap();
    assert!(coarse.duration() >= finer.duration() * (1.0 - 1e-9));
    assert!(coarse.duration() <= finer.duration() * (1.0 + DEFAULT_CAP_ACCURACY));
}

#[test]
fn a_wiggly_curve_of_thousands_of_pieces_keeps_to_the_stretch_budget_and_its_bounds() {
    use super::stretches::STRETCH_BUDGET;
    // A zigzag of 3,000 control points 1 m apart: every piece turns hard.
    let pts: Vec<Point> = (0..3_000)
        .map(|i| Point::new(i as f64, if i % 2 == 0 { 0.0 } else { 0.8 }))
        .collect();
    let spline = BSpline::clamped_uniform(pts, 3).unwrap();
    let spans = spline.bezier_spans();
    let lim = limits();
    let stretches = curvature_stretches(&spans, &lim, DEFAULT_CAP_ACCURACY);
    assert!(stretches.len() <= STRETCH_BUDGET, "{}", stretches.len());
    assert!(stretches.len() >= spans.len());
    // Still bounds: the curvature at the middle of every piece is under its stretch's bound.
    let mut s = 0.0;
    let mut k = 0;
    for span in &spans {
        let mid = s + bezier_length(&split(span, 0.5).0);
        while stretches[k].s1 < mid {
            k += 1;
        }
        let seen = curvature_at(span, 0.5).abs();
        assert!(
            seen <= stretches[k].kappa,
            "{seen} over {}",
            stretches[k].kappa
        );
        s += bezier_length(span);
    }
    // And the profile over it is as small.
    let p = SpeedProfile::new(stretches, lim, Some(0.0), Some(0.0), &[]).unwrap();
    assert!(p.phases().len() <= 3 * STRETCH_BUDGET);
}
