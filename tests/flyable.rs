//! The default mode's promise, checked from outside the planner: every `found` curve is clear
//! at a dense independent check, within the vehicle's curvature bound by an independent
//! evaluation (central differences of a textbook Cox–de Boor evaluator), and flown by eq. (10)
//! at constant speed within 0.5 m of the curve without touching anything; on random maps, on
//! the real city street grids and on the motion-planning benchmark images when they are
//! present; and where no flyable curve exists, the result says where and how fast it can go.

mod common;

use bppt::io::import::{DroppedFileOptions, import_by_name, import_movingai, parse_scenarios};
use bppt::planner::certified::heading::FIRST_TRY_BUDGET;
use bppt::uav::flight::fly_profiled;
use bppt::{FlightRequest, Map, Obstacle, PlanRequest, Point, Status, Vehicle, World, plan};
use common::independent::{dense, eval, free};
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;

/// The flown trajectory stays this close to the curve (the target).
const CROSS_TRACK_LIMIT: f64 = 0.5;

/// `|κ|` at `t` by central differences (step `h`) of the independent evaluator (0 where the
/// curve stops).
fn independent_curvature_at(s: &bppt::BSpline, t: f64, h: f64) -> f64 {
    let (a, b, c) = (eval(s, t - h), eval(s, t), eval(s, t + h));
    let (vx, vy) = ((c.x - a.x) / (2.0 * h), (c.y - a.y) / (2.0 * h));
    let (ax, ay) = (
        (c.x - 2.0 * b.x + a.x) / (h * h),
        (c.y - 2.0 * b.y + a.y) / (h * h),
    );
    let speed = vx.hypot(vy);
    if speed < 1e-9 {
        0.0
    } else {
        (vx * ay - vy * ax).abs() / speed.powi(3)
    }
}

/// Curvature by central differences of the independent evaluator, over `n` parameters.
fn independent_max_curvature(s: &bppt::BSpline, n: usize) -> f64 {
    let (t0, t1) = s.domain();
    let h = (t1 - t0) * 1e-5;
    (1..n)
        .map(|i| independent_curvature_at(s, t0 + (t1 - t0) * i as f64 / n as f64, h))
        .fold(0.0, f64::max)
}

/// The plan's speed profile against the independent evaluator: at 1,000 points along the
/// curve (arc length by the chords of a 10,000-point polyline), the profile's speed times the
/// curvature by central differences stays within the turn rate, and times its square within
/// the lateral acceleration (to the differences' accuracy, 0.5 %).
fn assert_profile_keeps_the_limits(s: &bppt::BSpline, p: &bppt::Plan, req: &PlanRequest) {
    let profile = p
        .profile
        .as_ref()
        .expect("a found curve has a speed profile");
    let v = &req.vehicle;
    let poly = dense(s, 10_000);
    let mut arc = vec![0.0];
    for w in poly.windows(2) {
        arc.push(arc.last().unwrap() + w[0].distance(w[1]));
    }
    let scale = profile.length() / arc.last().unwrap();
    let (t0, t1) = s.domain();
    let h = (t1 - t0) * 1e-5;
    for i in 1..1_000 {
        let f = i as f64 / 1_000.0;
        let t = t0 + (t1 - t0) * f;
        let k = independent_curvature_at(s, t, h);
        let speed_at = profile.speed_at(arc[(f * 10_000.0) as usize] * scale);
        assert!(
            k * speed_at <= v.max_turn_rate * 1.005 + 1e-9,
            "turn rate {} at t = {t}",
            k * speed_at
        );
        assert!(
            k * speed_at * speed_at <= v.max_lateral_accel * 1.005 + 1e-9,
            "lateral acceleration {} at t = {t}",
            k * speed_at * speed_at
        );
        assert!(speed_at <= v.speed * (1.0 + 1e-12) && speed_at >= v.min_speed * (1.0 - 1e-9));
    }
}

/// Asserts everything a user flies on; returns the curve length.
fn assert_flyable(map: &Map, req: &PlanRequest, what: &str) -> f64 {
    let p = plan(map, req).unwrap();
    assert_eq!(p.status, Status::Found, "{what}: {:?}", p.reason);
    let s = p.spline.as_ref().unwrap();
    assert!(p.stats.flyable && p.stats.continuous_clear, "{what}");
    let poly = dense(s, 5_000);
    assert!(
        poly.iter().all(|&q| free(map, q)),
        "{what}: the dense check found a collision"
    );
    // The tightest curvature the vehicle flies: its cruise bound when it holds one speed,
    // tighter (slower there) when it may slow.
    let bound = req.vehicle.top_curvature();
    let k = independent_max_curvature(s, 5_000);
    assert!(
        k <= bound * 1.001,
        "{what}: curvature {k} over the bound {bound}"
    );
    assert!(p.stats.max_curvature <= bound * (1.0 + 1e-9), "{what}");
    assert_profile_keeps_the_limits(s, &p, req);
    let fr = FlightRequest::of(req.vehicle);
    let f = fly_profiled(s, &World::new(map), &fr, p.profile.as_ref()).unwrap();
    assert!(
        f.collision_free && f.reached_goal,
        "{what}: flight {:?} at {:?}",
        f.end,
        f.collision_at
    );
    assert!(
        f.max_cross_track <= CROSS_TRACK_LIMIT,
        "{what}: cross-track {}",
        f.max_cross_track
    );
    p.stats.length
}

#[test]
fn every_found_curve_on_random_maps_is_clear_within_the_bound_and_flown() {
    let mut rng = ChaCha8Rng::seed_from_u64(2026);
    let (mut found, mut tight, mut none) = (0, 0, 0);
    for i in 0..60 {
        let map = common::random_map(&mut rng, 80.0..300.0, 0..25);
        let req = PlanRequest {
            seed: i,
            ..PlanRequest::default()
        };
        match plan(&map, &req).unwrap().status {
            Status::Found => {
                assert_flyable(&map, &req, &format!("random map {i}"));
                found += 1;
            }
            Status::NotFlyable => tight += 1,
            _ => none += 1,
        }
    }
    // Random clutter can wall the goal off; it rarely leaves a path too tight to fly.
    assert!(
        found >= 50,
        "found {found}, not flyable {tight}, no path {none}"
    );
}

#[test]
fn a_corridor_narrower_than_the_turn_says_where_and_how_fast_it_can_go() {
    // An L-shaped corridor 3 m wide: at 20 m/s and 1 rad/s the turn needs a 20 m radius.
    let mut m = Map::new(
        120.0,
        120.0,
        Point::new(5.0, 10.0),
        Point::new(110.0, 115.0),
    );
    m.obstacles.push(Obstacle::new(0.0, 11.5, 107.0, 108.5));
    m.obstacles.push(Obstacle::new(0.0, 0.0, 120.0, 8.5));
    m.obstacles.push(Obstacle::new(113.0, 8.5, 7.0, 111.5));
    let fast = PlanRequest {
        // Held at one speed (eq. 10 as printed): it cannot slow for the bend.
        vehicle: Vehicle::constant(20.0, 1.0),
        ..PlanRequest::default()
    };
    let p = plan(&m, &fast).unwrap();
    assert_eq!(p.status, Status::NotFlyable, "{:?}", p.reason);
    let at = p.stats.tight_at.unwrap();
    assert!(
        at.distance(Point::new(110.0, 10.0)) < 10.0,
        "the bend, not {at:?}"
    );
    let v = p.stats.flyable_speed.expect("a slower speed flies it");
    assert!(v > 1.0 && v < 20.0, "{v}");
    assert!(p.reason.unwrap().contains("m/s"));
    // The speed it names, typed back, does fly the corridor (the heading search's lattice
    // scales with the turn radius, so a speed a little below may find no curve there).
    assert_flyable(
        &m,
        &PlanRequest {
            vehicle: Vehicle::constant(v, fast.vehicle.max_turn_rate),
            ..fast
        },
        "at the flyable speed",
    );
}

#[test]
fn the_speed_a_too_tight_plan_names_is_flown_when_asked() {
    // At 0.5 rad/s the rebuilt paper areas (about 80 % free) are too tight for 60 m/s (a
    // 120 m turn radius); the heading search turns where the roadmap's polygon cannot, and
    // the speed named must be one a plan then finds.
    for (name, speed, at_least) in [
        ("paper-area-1.json", 60.0, 25.0),
        ("paper-area-2.json", 60.0, 25.0),
    ] {
        let m = common::shipped_map(name);
        let fast = PlanRequest {
            vehicle: Vehicle::constant(speed, 0.5),
            ..PlanRequest::default()
        };
        let p = plan(&m, &fast).unwrap();
        assert_eq!(p.status, Status::NotFlyable, "{name}: {:?}", p.reason);
        let v = p.stats.flyable_speed.expect("a slower speed flies it");
        assert!(v >= at_least && v < speed, "{name}: {v}");
        assert_eq!(
            (v * 10.0).round() / 10.0,
            v,
            "{name}: a tenth of a m/s, as typed"
        );
        assert!(
            p.reason
                .as_deref()
                .unwrap()
                .contains(&format!("flown at {v} m/s"))
        );
        // The curve returned is the one for that speed: clear, and within its bound.
        let shown = p.spline.as_ref().expect("the curve for the slower speed");
        assert!(dense(shown, 5_000).iter().all(|&q| free(&m, q)), "{name}");
        let k = independent_max_curvature(shown, 5_000);
        assert!(k <= 0.5 / v * 1.001, "{name}: {k} at {v} m/s");
        assert_flyable(
            &m,
            &PlanRequest {
                vehicle: Vehicle::constant(v, fast.vehicle.max_turn_rate),
                ..fast
            },
            &format!("{name} at the speed named"),
        );
    }
}

#[test]
fn a_two_metre_gap_is_found_with_the_default_step() {
    let mut m = Map::new(
        200.0,
        100.0,
        Point::new(10.0, 50.0),
        Point::new(190.0, 50.0),
    );
    m.obstacles.push(Obstacle::new(99.0, 0.0, 2.0, 49.0));
    m.obstacles.push(Obstacle::new(99.0, 51.0, 2.0, 49.0));
    let p = plan(&m, &PlanRequest::default()).unwrap();
    assert_eq!(p.stats.margin_used, 0.0, "the gap cannot keep a margin");
    assert_flyable(&m, &PlanRequest::default(), "2 m gap");
}

fn data(path: &str) -> Option<String> {
    let p = format!("{}/../shared/data/{path}", env!("CARGO_MANIFEST_DIR"));
    if std::path::Path::new(&p).exists() {
        Some(p)
    } else {
        eprintln!("skipped: {p} is absent");
        None
    }
}

/// Scenario `line` of a Moving AI city (`Boston_2_256`...) at 2 m cells, with its octile
/// optimum in metres; `None` when the data is absent.
fn city_line(city: &str, line: usize) -> Option<(Map, f64)> {
    let map_path = data(&format!("movingai-street/{city}.map"))?;
    let text = std::fs::read_to_string(&map_path).unwrap();
    let scen =
        parse_scenarios(&std::fs::read_to_string(format!("{map_path}.scen")).unwrap()).unwrap();
    let s = scen.iter().find(|s| s.line == line).unwrap();
    Some((
        import_movingai(&text, Some(s), 2.0).unwrap(),
        s.optimal * 2.0,
    ))
}

#[test]
fn city_street_scenarios_are_flown_near_the_grid_optimum() {
    for city in ["Berlin_1_256", "Boston_2_256", "Paris_0_256"] {
        let Some(map_path) = data(&format!("movingai-street/{city}.map")) else {
            return;
        };
        let text = std::fs::read_to_string(&map_path).unwrap();
        let scen =
            parse_scenarios(&std::fs::read_to_string(format!("{map_path}.scen")).unwrap()).unwrap();
        let step = scen.len() / 10;
        let mut ratios = Vec::new();
        for s in scen.iter().skip(step / 2).step_by(step).take(10) {
            let map = import_movingai(&text, Some(s), 2.0).unwrap();
            let req = PlanRequest::default();
            let len = assert_flyable(&map, &req, &format!("{city} line {}", s.line));
            ratios.push(len / (s.optimal * 2.0));
        }
        ratios.sort_by(f64::total_cmp);
        let median = ratios[ratios.len() / 2];
        assert!(
            median <= 1.10,
            "{city}: median length {median} of the octile optimum"
        );
    }
}

#[test]
fn benchmark_images_are_flown_from_corner_to_corner() {
    for family in ["forest", "single_bugtrap", "alternating_gaps", "mazes"] {
        for i in 900..905 {
            let Some(path) = data(&format!("motion-planning-datasets/{family}/{i}.png")) else {
                return;
            };
            let opts = DroppedFileOptions {
                cell: Some(1.0),
                ..DroppedFileOptions::default()
            };
            let map = import_by_name("image.png", &std::fs::read(&path).unwrap(), &opts).unwrap();
            assert_flyable(&map, &PlanRequest::default(), &format!("{family}/{i}"));
        }
    }
}

/// Regression: Paris line 434 ends at a goal 1 m from a wall; its curve, proven clear to the
/// millimetre, grazed the wall within 2 mm, and the flight's straight steps between samples
/// touched it. The curve now keeps a 5 cm skin where the ends allow.
#[test]
fn a_goal_beside_a_wall_is_flown_without_touching_it() {
    let Some((map, _)) = city_line("Paris_0_256", 434) else {
        return;
    };
    assert_flyable(&map, &PlanRequest::default(), "Paris line 434");
}

/// A goal tucked beside a building's corner just off a narrow street (Berlin line 858 in
/// small): the roadmap's polygon turns at the corner, too close to the goal for an arc of the
/// turn radius; the heading search swings wide into the pocket beside it instead.
#[test]
fn a_goal_tucked_beside_a_corner_is_reached_by_the_heading_search() {
    // A street 4 m wide along the top; the goal 1 m east of the west block's corner, 1.5 m
    // below the street, with a pocket 12.5 m wide to its east.
    let mut m = Map::new(80.0, 60.0, Point::new(5.0, 58.0), Point::new(49.0, 54.5));
    m.obstacles.push(Obstacle::new(0.0, 0.0, 48.0, 56.0)); // west block
    m.obstacles.push(Obstacle::new(48.0, 0.0, 12.5, 35.0)); // the pocket's floor
    m.obstacles.push(Obstacle::new(60.5, 0.0, 19.5, 56.0)); // east block
    // Held at one speed: only the heading search finds a way in (a multirotor slows for it,
    // `a_multirotor_slows_where_the_constant_speed_needs_the_heading_search`).
    let req = constant();
    let p = plan(&m, &req).unwrap();
    assert!(
        p.stats.heading_expansions > 0,
        "{:?} {:?}",
        p.status,
        p.reason
    );
    assert_flyable(&m, &req, "pocket");
}

/// Boston_2_256 line 7: start and goal 4.5 m apart on two faces of a small block, the straight
/// move through its corner; a 5 m turn fits only out in the open beside them, so the curve
/// loops there. (The heading search once tried its final turn straight from the start, which
/// the spline cannot follow: the line was reported not flyable.)
#[test]
fn a_city_line_only_a_loop_can_fly_is_flown() {
    let Some((map, _)) = city_line("Boston_2_256", 7) else {
        return;
    };
    let len = assert_flyable(&map, &constant(), "Boston 7");
    // About one turn of the 5.25 m radius, not a detour round blocks.
    assert!(len > 25.0 && len < 50.0, "{len}");
}

/// The city scenario lines whose roadmap polygon could not be filleted at 5 m/s and 1 rad/s
/// (Berlin's goal beside a corner, jogs between blocks): flown, near the grid optimum.
#[test]
fn city_lines_the_roadmap_could_not_turn_are_flown() {
    for (city, lines) in [
        ("Berlin_1_256", &[858, 874, 889][..]),
        ("Paris_0_256", &[973][..]),
    ] {
        for &line in lines {
            let Some((map, optimum)) = city_line(city, line) else {
                return;
            };
            let len = assert_flyable(&map, &PlanRequest::default(), &format!("{city} {line}"));
            let ratio = len / optimum;
            assert!(
                ratio < 1.10,
                "{city} line {line}: {ratio} of the octile optimum"
            );
        }
    }
}

/// The Paris lines whose start or goal sits in a pocket of the narrow diagonal streets, where
/// the curve must turn as it leaves (or reaches) it: flown, near the grid optimum. On 655 and
/// 921 only the heading search's rescues (turning out of the pocket) find the curve: they run
/// early, before the first try (which leaves the start straight) has spent its part of the
/// budget, 50,000 poses, as it did when the rescues came only after it.
#[test]
fn city_lines_that_turn_out_of_a_pocket_are_flown() {
    for line in [655, 721, 866, 921] {
        let Some((map, optimum)) = city_line("Paris_0_256", line) else {
            return;
        };
        let req = constant();
        let len = assert_flyable(&map, &req, &format!("Paris {line}"));
        let ratio = len / optimum;
        assert!(
            ratio < 1.10,
            "Paris line {line}: {ratio} of the octile optimum"
        );
        let spent = plan(&map, &req).unwrap().stats.heading_expansions;
        assert!(
            spent > 0 && spent < FIRST_TRY_BUDGET,
            "Paris line {line}: the heading search expanded {spent} poses"
        );
    }
}

/// The default request with the paper's constant-speed vehicle (5 m/s, 1 rad/s).
fn constant() -> PlanRequest {
    PlanRequest {
        vehicle: Vehicle::constant(5.0, 1.0),
        ..PlanRequest::default()
    }
}

/// The lines the constant-speed vehicle flies only by the heading search (a loop, a pocket),
/// and Paris 865 (a 2 m slot it cannot leave at 5 m/s: `not_flyable`), are flown by the default
/// multirotor, which slows for the tight turn instead: near the grid optimum, within every
/// limit of its speed profile.
#[test]
fn a_multirotor_slows_where_the_constant_speed_needs_the_heading_search() {
    for (city, line) in [
        ("Boston_2_256", 7),
        ("Paris_0_256", 655),
        ("Paris_0_256", 865),
        ("Paris_0_256", 921),
    ] {
        let Some((map, optimum)) = city_line(city, line) else {
            return;
        };
        let req = PlanRequest::default();
        let len = assert_flyable(&map, &req, &format!("{city} {line}"));
        assert!(
            len / optimum < 2.0,
            "{city} {line}: {} of the optimum",
            len / optimum
        );
    }
}

/// The 4-connected components of a Moving AI grid's free cells (`.`), read from its text
/// independently of the importer: `comp[row * width + col]`, `-1` for a blocked cell.
fn grid_components(text: &str) -> (Vec<i32>, usize, usize) {
    let rows: Vec<&[u8]> = text
        .lines()
        .skip_while(|l| l.trim() != "map")
        .skip(1)
        .map(str::as_bytes)
        .collect();
    let (h, w) = (rows.len(), rows[0].len());
    let mut comp = vec![-1; w * h];
    let mut next = 0;
    for s in 0..w * h {
        if comp[s] >= 0 || rows[s / w][s % w] != b'.' {
            continue;
        }
        comp[s] = next;
        let mut stack = vec![s];
        while let Some(c) = stack.pop() {
            let (r, k) = (c / w, c % w);
            let around = [
                (r > 0).then(|| c - w),
                (r + 1 < h).then(|| c + w),
                (k > 0).then(|| c - 1),
                (k + 1 < w).then(|| c + 1),
            ];
            for n in around.into_iter().flatten() {
                if comp[n] < 0 && rows[n / w][n % w] == b'.' {
                    comp[n] = next;
                    stack.push(n);
                }
            }
        }
        next += 1;
    }
    (comp, w, h)
}

/// Start and goal drawn at random free cells of the real city grids, not the scenario
/// lines: a path is found (and flown) exactly when the two cells are joined through free
/// cells, by an independent flood fill of the grid's text; a few cities' courtyards are
/// walled off, and their plans say `no_path`. 40 pairs per city, or `BPPT_RANDOM_PAIRS`.
#[test]
fn random_city_pairs_are_flown_exactly_when_joined() {
    let pairs = std::env::var("BPPT_RANDOM_PAIRS").map_or(40, |n| n.parse().expect("a count"));
    for city in ["Berlin_1_256", "Boston_2_256", "Paris_0_256"] {
        let Some(map_path) = data(&format!("movingai-street/{city}.map")) else {
            return;
        };
        let text = std::fs::read_to_string(&map_path).unwrap();
        let (comp, w, h) = grid_components(&text);
        let mut map = import_movingai(&text, None, 2.0).unwrap();
        let mut rng = ChaCha8Rng::seed_from_u64(7);
        let mut free_cell = || loop {
            let c = rand::RngExt::random_range(&mut rng, 0..w * h);
            if comp[c] >= 0 {
                // Row 0 is the grid's top: the map's y grows north.
                let (r, k) = (c / w, c % w);
                return (
                    c,
                    Point::new(k as f64 * 2.0 + 1.0, (h - 1 - r) as f64 * 2.0 + 1.0),
                );
            }
        };
        let (mut walled, mut flown) = (0, 0);
        for k in 0..pairs {
            let ((a, start), (b, goal)) = (free_cell(), free_cell());
            (map.start, map.goal) = (start, goal);
            let what = format!("{city} pair {k}: {start:?} -> {goal:?}");
            if comp[a] == comp[b] {
                assert_flyable(&map, &PlanRequest::default(), &what);
                flown += 1;
            } else {
                let p = plan(&map, &PlanRequest::default()).unwrap();
                assert_eq!(p.status, Status::NoPath, "{what}");
                walled += 1;
            }
        }
        eprintln!("{city}: {flown} flown, {walled} walled off");
    }
}

/// A fixed wing keeps the guarantees of one speed: it may slow only to its stall margin, so
/// its curves stay within `u_max / v_min` and every found curve is flown within its limits; a
/// corner too tight at the stall margin is `not_flyable`, naming where.
#[test]
fn a_fixed_wing_never_flies_below_its_stall_margin_and_says_where_it_cannot_turn() {
    let wing = PlanRequest {
        vehicle: bppt::VehicleKind::FixedWing.vehicle(),
        ..PlanRequest::default()
    };
    let v = wing.vehicle;
    assert!((v.top_curvature() - v.max_turn_rate / v.min_speed).abs() < 1e-12);
    let mut rng = ChaCha8Rng::seed_from_u64(1227);
    let (mut found, mut tight) = (0, 0);
    for i in 0..40 {
        // Open maps of a few buildings: room for a 15 m turn radius.
        let map = common::random_map(&mut rng, 200.0..400.0, 0..8);
        let req = PlanRequest { seed: i, ..wing };
        let p = plan(&map, &req).unwrap();
        match p.status {
            Status::Found => {
                assert_flyable(&map, &req, &format!("fixed wing, random map {i}"));
                let profile = p.profile.as_ref().unwrap();
                assert!(profile.min_speed() >= v.min_speed * (1.0 - 1e-9));
                found += 1;
            }
            Status::NotFlyable => {
                assert!(p.stats.tight_at.is_some(), "map {i}: no place named");
                tight += 1;
            }
            _ => {}
        }
    }
    assert!(found >= 25, "found {found}, not flyable {tight}");
    // The L corridor of the test above: 3 m wide, far under the 15 m stall-margin radius.
    let mut m = Map::new(
        120.0,
        120.0,
        Point::new(5.0, 10.0),
        Point::new(110.0, 115.0),
    );
    m.obstacles.push(Obstacle::new(0.0, 11.5, 107.0, 108.5));
    m.obstacles.push(Obstacle::new(0.0, 0.0, 120.0, 8.5));
    m.obstacles.push(Obstacle::new(113.0, 8.5, 7.0, 111.5));
    let p = plan(&m, &wing).unwrap();
    assert_eq!(p.status, Status::NotFlyable, "{:?}", p.reason);
    let at = p.stats.tight_at.unwrap();
    assert!(
        at.distance(Point::new(110.0, 10.0)) < 15.0,
        "the bend, not {at:?}"
    );
    // The multirotor flies the same corridor, slower at the bend.
    assert_flyable(&m, &PlanRequest::default(), "multirotor in the L corridor");
}
