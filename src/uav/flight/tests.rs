//! Tests of `flight.rs`.

use super::*;
use crate::uav::models::AutopilotGains;
use crate::world::map::Map;
use std::f64::consts::PI;

/// The tests' closed forms are worked out at 10 m/s.
fn ten() -> FlightRequest {
    FlightRequest {
        speed: 10.0,
        ..FlightRequest::default()
    }
}

fn open_world() -> World {
    World::new(&Map::new(
        400.0,
        400.0,
        Point::new(1.0, 1.0),
        Point::new(2.0, 2.0),
    ))
}

fn straight() -> BSpline {
    BSpline::clamped_uniform(vec![Point::new(20.0, 50.0), Point::new(320.0, 50.0)], 3).unwrap()
}

/// A left-turning half circle of radius `r` around (200, 200), from its bottom point.
fn half_circle(r: f64) -> BSpline {
    let pts = (0..=32).map(|i| {
        let a = -PI / 2.0 + PI * i as f64 / 32.0;
        Point::new(200.0 + r * a.cos(), 200.0 + r * a.sin())
    });
    BSpline::clamped_uniform(pts.collect(), 3).unwrap()
}

fn tail_cross_track(f: &Flight, spline: &BSpline, seconds: f64) -> f64 {
    // Cross-track error over the last `seconds` by a global search over a fine polyline
    // (chords of 1 cm sag < 1e-6 m here): independent of the tracker under test.
    let curve = spline.polyline(20_000);
    let to_curve = |p: Point| {
        curve
            .windows(2)
            .map(|w| p.distance(w[0].lerp(w[1], chord_fraction(w[0], w[1], p))))
            .fold(f64::INFINITY, f64::min)
    };
    f.trajectory
        .iter()
        .filter(|s| s.t >= f.duration_s - seconds)
        .map(|s| to_curve(s.position()))
        .fold(0.0, f64::max)
}

fn chord_fraction(a: Point, b: Point, p: Point) -> f64 {
    ((p - a).dot(b - a) / (b - a).length_squared()).clamp(0.0, 1.0)
}

#[test]
fn straight_flight_on_a_straight_curve_has_no_error_and_takes_length_over_v() {
    let f = fly(&straight(), &open_world(), &ten()).unwrap();
    assert!(f.reached_goal && f.collision_free, "{:?}", f.end);
    assert!(f.max_cross_track < 1e-9 && f.max_turn_rate < 1e-9);
    assert!(
        (f.duration_s - 30.0).abs() <= 0.1 + 1e-9,
        "{}",
        f.duration_s
    );
    let last = f.trajectory.last().unwrap();
    assert!((last.x - 20.0 - 10.0 * last.t).abs() < 1e-9, "covers v t");
}

#[test]
fn follower_converges_onto_a_straight_curve_from_an_offset() {
    for model in [FlightModel::Eq10, FlightModel::Eq9] {
        let req = FlightRequest { model, ..ten() };
        let f = fly_from(&straight(), &open_world(), &req, Pose::new(20.0, 62.0, 0.4)).unwrap();
        assert!(f.reached_goal, "{model:?}: {:?}", f.end);
        assert!(f.max_turn_rate <= f.turn_rate_limit + 1e-12);
        assert!(tail_cross_track(&f, &straight(), 10.0) < 1e-3, "{model:?}");
    }
}

#[test]
fn follower_converges_onto_a_circular_arc() {
    // Radius 60 m at 10 m/s needs 1/6 rad/s, inside the 30° bank limit of 0.566 rad/s.
    let spline = half_circle(60.0);
    for model in [FlightModel::Eq10, FlightModel::Eq9] {
        let req = FlightRequest { model, ..ten() };
        let f = fly_from(&spline, &open_world(), &req, Pose::new(200.0, 135.0, 0.2)).unwrap();
        assert!(
            f.reached_goal && f.timing.feasible,
            "{model:?}: {:?}",
            f.end
        );
        assert!(
            tail_cross_track(&f, &spline, 5.0) < 1e-2,
            "{model:?}: {}",
            tail_cross_track(&f, &spline, 5.0)
        );
        // On the arc the turn rate is v / R.
        let mid = &f.trajectory[f.trajectory.len() / 2];
        assert!((mid.u - 10.0 / 60.0).abs() < 0.01, "{model:?}: {}", mid.u);
    }
}

#[test]
fn turn_rate_never_exceeds_u_max_even_on_a_curve_too_tight() {
    let spline = half_circle(8.0);
    for model in [FlightModel::Eq10, FlightModel::Eq9] {
        let req = FlightRequest {
            model,
            max_turn_rate: Some(0.4),
            ..ten()
        };
        let f = fly(&spline, &open_world(), &req).unwrap();
        assert!(!f.timing.feasible);
        assert!(f.trajectory.iter().all(|s| s.u.abs() <= 0.4 + 1e-12));
        assert!((f.max_turn_rate - 0.4).abs() < 1e-12, "saturates");
        // Consecutive headings differ by at most u_max dt.
        assert!(
            f.trajectory
                .windows(2)
                .all(|w| (w[1].psi - w[0].psi).abs() <= 0.4 * req.dt + 1e-12)
        );
    }
}

#[test]
fn flight_through_an_obstacle_is_not_collision_free() {
    let mut map = Map::new(400.0, 400.0, Point::new(1.0, 1.0), Point::new(2.0, 2.0));
    map.obstacles
        .push(crate::world::map::Obstacle::new(150.0, 40.0, 10.0, 20.0));
    let f = fly(&straight(), &World::new(&map), &ten()).unwrap();
    let at = f.collision_at.unwrap();
    assert!(!f.collision_free && (at - 13.0).abs() < 0.1, "{at}");
}

#[test]
fn step_budget_ends_the_flight() {
    let req = FlightRequest {
        max_steps: 10,
        ..ten()
    };
    // Not a result: `reached_goal: false` beside `collision_free: true` read as safe.
    let e = fly(&straight(), &open_world(), &req).unwrap_err();
    assert_eq!(
        e,
        FlightError::Budget {
            steps: 10,
            dt: req.dt
        }
    );
    assert!(
        e.to_string()
            .starts_with("the flight spent its budget of 10 steps of"),
        "{e}"
    );
}

#[test]
fn bad_requests_name_the_field() {
    let w = open_world();
    let err = |req: FlightRequest| fly(&straight(), &w, &req).unwrap_err().to_string();
    assert_eq!(
        err(FlightRequest {
            speed: -1.0,
            ..ten()
        }),
        "speed must be a speed in [0.01, 1000] m/s, got -1"
    );
    assert_eq!(
        err(FlightRequest {
            dt: f64::NAN,
            ..ten()
        }),
        "dt must be > 0 s, got NaN"
    );
    assert_eq!(
        err(FlightRequest { dt: 2.0, ..ten() }),
        "dt must be in [0.0001, 1] s, got 2"
    );
    assert_eq!(
        err(FlightRequest { dt: 1e-12, ..ten() }),
        "dt must be in [0.0001, 1] s, got 1e-12"
    );
    assert_eq!(
        err(FlightRequest {
            max_turn_rate: Some(0.0),
            ..ten()
        }),
        "max_turn_rate must be a turn rate in [0.0001, 100] rad/s, got 0"
    );
    assert_eq!(
        err(FlightRequest {
            max_steps: 0,
            ..ten()
        }),
        "max_steps must be in 1..=2000000, got 0"
    );
    let mut g = ten();
    g.gains.alpha_psi = -2.0;
    assert_eq!(err(g), "gains.alpha_psi must be > 0 1/s, got -2");
}

#[test]
fn malformed_curves_are_errors_not_panics() {
    let w = open_world();
    let req = ten();
    let point =
        BSpline::clamped_uniform(vec![Point::new(5.0, 5.0), Point::new(5.0, 5.0)], 3).unwrap();
    assert_eq!(
        fly(&point, &w, &req).unwrap_err().to_string(),
        "curve must have a positive length, got 0 m"
    );
}

#[test]
fn request_round_trips_through_json_with_defaults() {
    let r: FlightRequest = serde_json::from_str(r#"{"speed": 4, "model": "eq9"}"#).unwrap();
    assert_eq!(
        (r.speed, r.model, r.dt),
        (4.0, FlightModel::Eq9, DEFAULT_DT)
    );
    assert!(serde_json::from_str::<FlightRequest>(r#"{"sped": 4}"#).is_err());
    assert!((r.turn_rate_limit() - GRAVITY_TAN_30 / 4.0).abs() < 1e-12);
}

const GRAVITY_TAN_30: f64 = crate::uav::models::GRAVITY * 0.577_350_269_189_625_8;

mod properties {
    use super::*;
    use proptest::prelude::*;

    fn any_number() -> impl Strategy<Value = f64> {
        prop_oneof![
            -100.0..100.0f64,
            Just(0.0),
            Just(f64::NAN),
            Just(f64::INFINITY),
            Just(-f64::INFINITY),
            1e-9..1e-3f64
        ]
    }

    proptest! {
        // A fixed seed: the same cases on every run (house style), nothing written to disk.
        #![proptest_config(ProptestConfig {
            cases: 64,
            rng_seed: proptest::test_runner::RngSeed::Fixed(5),
            failure_persistence: None,
            ..ProptestConfig::default()
        })]

        /// Any request is either an error naming a field or a flight within the limits.
        #[test]
        fn any_request_is_an_error_or_a_bounded_flight(
            speed in any_number(), dt in any_number(), u in any_number(), alpha in any_number(), eq9 in any::<bool>()
        ) {
            let req = FlightRequest {
                speed, dt, max_turn_rate: Some(u), model: if eq9 { FlightModel::Eq9 } else { FlightModel::Eq10 },
                gains: AutopilotGains { alpha_psi: alpha, ..AutopilotGains::DEFAULT }, max_steps: 2_000,
                ..ten()
            };
            match fly(&half_circle(30.0), &open_world(), &req) {
                Err(FlightError::Request(e)) => prop_assert!(e.to_string().starts_with(e.field)),
                // A slow vehicle or a fine step: 2,000 steps do not fly the half circle.
                Err(FlightError::Budget { steps, .. }) => prop_assert_eq!(steps, 2_000),
                Err(e) => prop_assert!(false, "unexpected {e}"),
                Ok(f) => {
                    prop_assert!(f.trajectory.len() <= 2_001);
                    prop_assert!(f.trajectory.iter().all(|s| s.to_array().iter().all(|v| v.is_finite()) && s.u.abs() <= u + 1e-12));
                }
            }
        }

        /// Random curves fly without panicking and keep |u| <= u_max.
        #[test]
        fn random_curves_fly(pts in proptest::collection::vec((0.0..400.0f64, 0.0..400.0f64), 2..12), degree in 1usize..=5) {
            let pts: Vec<Point> = pts.into_iter().map(|(x, y)| Point::new(x, y)).collect();
            let spline = BSpline::clamped_uniform(pts, degree).unwrap();
            let req = FlightRequest { max_steps: 5_000, ..ten() };
            match fly(&spline, &open_world(), &req) {
                Ok(f) => prop_assert!(f.max_turn_rate <= f.turn_rate_limit + 1e-12),
                Err(e) => prop_assert!(matches!(e, FlightError::Curve(_) | FlightError::Budget { .. }), "{e}"),
            }
        }
    }
}

/// A fingerprint of every number of a flight's trajectory, bit for bit (FNV-1a over the bits).
fn fingerprint(f: &Flight) -> u64 {
    f.trajectory
        .iter()
        .flat_map(|s| s.to_array())
        .fold(0xcbf2_9ce4_8422_2325, |h, v| {
            (h ^ v.to_bits()).wrapping_mul(0x0100_0000_01b3)
        })
}

#[test]
fn fixed_flights_keep_their_numbers_bit_for_bit() {
    // Pinned when the state moved from arrays to nalgebra vectors: the same RK4 sums in the
    // same order give the same bits. A change here is a change of every flight. Re-pinned when
    // the guidance evaluated the curve by its polynomial pieces (Horner) instead of de Boor's
    // recursion: the same curve, different rounding in the last bits.
    let spline = half_circle(30.0);
    let mut got = Vec::new();
    for model in [FlightModel::Eq10, FlightModel::Eq9] {
        let req = FlightRequest {
            model,
            max_turn_rate: Some(0.3),
            ..ten()
        };
        let f = fly_from(&spline, &open_world(), &req, Pose::new(200.0, 165.0, 0.2)).unwrap();
        got.push((f.trajectory.len(), fingerprint(&f)));
    }
    assert_eq!(
        got,
        vec![
            (201, 10_466_696_293_190_989_263),
            (204, 13_721_772_098_141_217_880)
        ]
    );
}

fn eq8(altitude: Option<f64>) -> FlightRequest {
    FlightRequest {
        model: FlightModel::Eq8,
        altitude,
        ..ten()
    }
}

fn speed_height(s: &TrajectorySample) -> SpeedHeight {
    s.speed_height.expect("eq. (8) rows carry speed and height")
}

#[test]
fn eq8_on_a_straight_curve_speeds_up_and_climbs_as_its_closed_forms() {
    // From 0.8 v^c = 8 m/s and h^c - 5 m at rest, with α_v = 1 and the critically damped
    // height loop (α_ḣ = 2, α_h = 1): v = 10 - 2 e^(-t), h = h^c - 5 (1 + t) e^(-t), and on
    // the line x = x0 + ∫v = x0 + 10 t - 2 (1 - e^(-t)).
    let f = fly(&straight(), &open_world(), &eq8(Some(40.0))).unwrap();
    assert!(f.reached_goal && f.collision_free, "{:?}", f.end);
    assert_eq!(f.altitude, Some(40.0));
    for s in &f.trajectory {
        let (t, sh) = (s.t, speed_height(s));
        let e = (-t).exp();
        assert!((sh.v - (10.0 - 2.0 * e)).abs() < 1e-7, "t={t}: v {}", sh.v);
        // RK4 at dt = 0.05 s: the height, a second-order response, is off by < 1e-6 m.
        assert!((sh.h - (40.0 - 5.0 * (1.0 + t) * e)).abs() < 1e-6, "t={t}");
        assert!(
            (s.x - (20.0 + 10.0 * t - 2.0 * (1.0 - e))).abs() < 1e-6,
            "t={t}"
        );
        assert!((s.y - 50.0).abs() < 1e-9 && s.psi.abs() < 1e-12);
    }
    // The flight ends at the goal (a last, partial step), x = 320: 10 t - 2 = 300 once
    // e^(-t) is gone, so t = 30.2 s, 0.2 s later than at a constant 10 m/s.
    assert!((f.duration_s - 30.2).abs() <= 1e-6, "{}", f.duration_s);
}

#[test]
fn eq8_underdamped_height_overshoots_as_the_second_order_response() {
    // α_h = 4, α_ḣ = 2: ω = 2, ζ = 0.5, so from rest 5 m low
    // h = h^c - 5 e^(-t) (cos(√3 t) + sin(√3 t) / √3), which overshoots h^c.
    let mut req = eq8(Some(20.0));
    req.gains.alpha_h = 4.0;
    let f = fly(&straight(), &open_world(), &req).unwrap();
    let w = 3f64.sqrt();
    for s in &f.trajectory {
        let t = s.t;
        let h = 20.0 - 5.0 * (-t).exp() * ((w * t).cos() + (w * t).sin() / w);
        assert!(
            (speed_height(s).h - h).abs() < 1e-5,
            "t={t}: {}",
            speed_height(s).h - h
        );
    }
    let peak = f
        .trajectory
        .iter()
        .map(|s| speed_height(s).h)
        .fold(0.0, f64::max);
    // The first peak at t = π/√3: 20 + 5 e^(-π/√3).
    assert!((peak - (20.0 + 5.0 * (-std::f64::consts::PI / w).exp())).abs() < 1e-3);
}

#[test]
fn eq8_takes_the_map_altitude_and_the_requested_start() {
    let mut map = Map::new(400.0, 400.0, Point::new(1.0, 1.0), Point::new(2.0, 2.0));
    map.altitude = Some(25.0);
    let f = fly(&straight(), &World::new(&map), &eq8(None)).unwrap();
    assert_eq!(f.altitude, Some(25.0));
    assert_eq!(
        speed_height(&f.trajectory[0]),
        SpeedHeight { v: 8.0, h: 20.0 }
    );
    let f = fly(&straight(), &open_world(), &eq8(None)).unwrap();
    assert_eq!(f.altitude, Some(DEFAULT_ALTITUDE));
    let req = FlightRequest {
        initial_speed: Some(12.0),
        initial_altitude: Some(31.0),
        ..eq8(Some(30.0))
    };
    let f = fly(&straight(), &open_world(), &req).unwrap();
    let last = speed_height(f.trajectory.last().unwrap());
    assert_eq!(
        speed_height(&f.trajectory[0]),
        SpeedHeight { v: 12.0, h: 31.0 }
    );
    assert!(
        (last.v - 10.0).abs() < 1e-6 && (last.h - 30.0).abs() < 1e-6,
        "{last:?}"
    );
}

#[test]
fn eq8_at_the_commanded_speed_and_height_flies_eq9_exactly() {
    let spline = half_circle(30.0);
    let start = Pose::new(200.0, 165.0, 0.2);
    let at_command = FlightRequest {
        initial_speed: Some(10.0),
        initial_altitude: Some(30.0),
        max_turn_rate: Some(0.3),
        ..eq8(Some(30.0))
    };
    let nine = FlightRequest {
        model: FlightModel::Eq9,
        ..at_command.clone()
    };
    let a = fly_from(&spline, &open_world(), &at_command, start).unwrap();
    let b = fly_from(&spline, &open_world(), &nine, start).unwrap();
    let rows = |f: &Flight| {
        f.trajectory
            .iter()
            .map(|s| s.to_array())
            .collect::<Vec<_>>()
    };
    assert_eq!(rows(&a), rows(&b));
    assert!(
        a.trajectory
            .iter()
            .all(|s| speed_height(s) == SpeedHeight { v: 10.0, h: 30.0 })
    );
}

#[test]
fn eq8_follows_an_arc_within_the_turn_limit() {
    let spline = half_circle(60.0);
    let f = fly(&spline, &open_world(), &eq8(None)).unwrap();
    assert!(f.reached_goal && f.collision_free, "{:?}", f.end);
    assert!(f.max_turn_rate <= f.turn_rate_limit + 1e-12);
    assert!(tail_cross_track(&f, &spline, 5.0) < 1e-2);
}

#[test]
fn eq8_rows_have_seven_columns_and_eq9_rows_keep_five() {
    let json = |req: &FlightRequest| {
        let f = fly(&straight(), &open_world(), req).unwrap();
        serde_json::to_value(&f).unwrap()
    };
    let e8 = json(&eq8(None));
    let e9 = json(&FlightRequest {
        model: FlightModel::Eq9,
        ..FlightRequest::default()
    });
    assert_eq!(e8["trajectory"][0].as_array().unwrap().len(), 7);
    assert_eq!(e8["altitude"], 30.0);
    assert_eq!(e9["trajectory"][0].as_array().unwrap().len(), 5);
    assert!(e9.get("altitude").is_none());
}

#[test]
fn eq8_options_are_checked() {
    let w = open_world();
    let err = |req: FlightRequest| fly(&straight(), &w, &req).unwrap_err().to_string();
    assert_eq!(
        err(FlightRequest {
            initial_speed: Some(0.0),
            ..eq8(None)
        }),
        "initial_speed must be > 0 m/s, got 0"
    );
    assert_eq!(
        err(eq8(Some(f64::NAN))),
        "altitude must be a finite height >= 0 m, got NaN"
    );
    assert_eq!(
        err(FlightRequest {
            initial_altitude: Some(-3.0),
            ..eq8(None)
        }),
        "initial_altitude must be a finite height >= 0 m, got -3"
    );
    let r: FlightRequest =
        serde_json::from_str(r#"{"model": "eq8", "altitude": 12, "initial_speed": 3}"#).unwrap();
    assert_eq!(
        (r.model, r.altitude, r.initial_speed),
        (FlightModel::Eq8, Some(12.0), Some(3.0))
    );
    assert_eq!("eq8".parse::<FlightModel>(), Ok(FlightModel::Eq8));
}

#[test]
fn a_vehicles_flight_flies_at_its_speed_and_turn_rate() {
    let v = crate::vehicle::Vehicle::new(7.0, 0.5).unwrap();
    let r = FlightRequest::of(v);
    assert_eq!((r.vehicle(), r.validate()), (v, Ok(())));
    assert_eq!(
        FlightRequest::default().speed,
        crate::Vehicle::default().speed
    );
}

mod profiled {
    use super::*;
    use crate::vehicle::profile::{SpeedLimits, SpeedProfile};

    fn multirotor() -> SpeedLimits {
        SpeedLimits {
            max_speed: 5.0,
            min_speed: 0.0,
            max_accel: 2.0,
            max_lateral_accel: 4.0,
            max_turn_rate: 1.0,
        }
    }

    fn request(model: FlightModel) -> FlightRequest {
        FlightRequest {
            speed: 5.0,
            max_turn_rate: Some(1.0),
            model,
            ..FlightRequest::default()
        }
    }

    fn profile_of(spline: &BSpline) -> SpeedProfile {
        SpeedProfile::of_pieces(&spline.bezier_spans(), multirotor(), Some(0.0), Some(0.0)).unwrap()
    }

    #[test]
    fn a_straight_flown_from_rest_to_rest_takes_the_profiles_time() {
        let spline = straight();
        let p = profile_of(&spline);
        // 300 m at 5 m/s, 2 m/s²: 300 / 5 + 5 / 2 s.
        assert!((p.duration() - 62.5).abs() < 1e-9);
        for model in [FlightModel::Eq10, FlightModel::Eq9, FlightModel::Eq8] {
            let f = fly_profiled(&spline, &open_world(), &request(model), Some(&p)).unwrap();
            assert!(f.reached_goal && f.collision_free, "{model:?}: {:?}", f.end);
            assert!(f.max_speed_flown <= 5.0 + 1e-9);
            // Arrival within the goal tolerance (1 m), reached while braking: at most the time
            // to brake over that last metre (1 s) early, and a step or two late.
            assert!(
                f.duration_s > 62.5 - 1.1 && f.duration_s < 62.5 + 0.5,
                "{model:?}: {} s",
                f.duration_s
            );
            assert_eq!(f.profile_duration_s, Some(p.duration()));
        }
    }

    #[test]
    fn a_tight_half_circle_is_flown_slowly_on_it() {
        // R = 3 m: 3 m/s by the turn rate, sqrt(12) = 3.46 by the lateral acceleration.
        let spline = half_circle(3.0);
        let p = profile_of(&spline);
        assert!(p.speed_at(0.5 * p.length()) <= 3.0 * 1.001 + 1e-9);
        let f = fly_profiled(
            &spline,
            &open_world(),
            &request(FlightModel::Eq10),
            Some(&p),
        )
        .unwrap();
        assert!(f.reached_goal && f.collision_free);
        assert!(f.max_turn_rate <= 1.0 + 1e-9);
        assert!(f.max_cross_track < 0.1, "{} m", f.max_cross_track);
        // At constant cruise speed the same curve is too tight (5 m/s needs R >= 5 m).
        let constant = fly(&spline, &open_world(), &request(FlightModel::Eq10)).unwrap();
        assert!(!constant.timing.feasible);
        assert!(constant.max_cross_track > f.max_cross_track);
    }

    #[test]
    fn a_profile_of_another_curve_is_refused() {
        let p = profile_of(&half_circle(3.0));
        let err = fly_profiled(
            &straight(),
            &open_world(),
            &request(FlightModel::Eq10),
            Some(&p),
        )
        .unwrap_err();
        assert!(err.to_string().contains("speed profile"), "{err}");
    }

    #[test]
    fn a_curve_that_doubles_back_is_flown_along_its_own_profile() {
        // Out and back with a turn of about 1 cm radius: the profile's and the flight's
        // quadratures of its length differ past a millimetre per kilometre (paper area 1's
        // as-printed curve at seed 11 did so) and the flight must still take the profile.
        let pts = [
            (20.0, 50.0),
            (100.0, 50.0),
            (180.0, 50.0),
            (100.0, 50.2),
            (20.0, 50.4),
        ];
        let spline =
            BSpline::clamped_uniform(pts.iter().map(|&(x, y)| Point::new(x, y)).collect(), 3)
                .unwrap();
        let p = profile_of(&spline);
        let gap = (p.length() - spline.length()).abs() / spline.length();
        assert!(gap > 1e-6 && gap < PROFILE_LENGTH_TOLERANCE, "{gap}");
        let f = fly_profiled(
            &spline,
            &open_world(),
            &request(FlightModel::Eq10),
            Some(&p),
        )
        .unwrap();
        assert!(f.reached_goal, "{:?}", f.end);
    }
}
