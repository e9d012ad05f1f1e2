//! Issue 30, truthful statistics: a plan's proven numbers against computations written apart
//! from the planner, on the shipped maps and the Moving AI street lines. `max_curvature` must
//! bound the curvature found by dense sampling of the exact derivatives (it was found 2.2e-7
//! below a sampled maximum: the largest curvature *evaluated*, not the bound).
#![cfg(not(target_arch = "wasm32"))] // native only: the shared data is read from disk

use bppt::io::import::{import_movingai, parse_scenarios};
use bppt::{BSpline, Map, Mode, Plan, PlanRequest, Point, Status, plan};

mod common;

use common::independent::basis;

/// A B-spline as plain data: degree, knots, control points.
#[derive(Clone)]
struct Curve {
    k: usize,
    knots: Vec<f64>,
    ctrl: Vec<Point>,
}

impl Curve {
    fn of(s: &BSpline) -> Curve {
        Curve {
            k: s.degree(),
            knots: s.knots().to_vec(),
            ctrl: s.control_points().to_vec(),
        }
    }

    /// The derivative curve: degree `k - 1`, control points `k (P_{i+1} - P_i) / (t_{i+k+1}
    /// - t_{i+1})`, the knots without the first and the last (the textbook formula).
    fn derivative(&self) -> Curve {
        let k = self.k;
        let ctrl = self
            .ctrl
            .windows(2)
            .enumerate()
            .map(|(i, w)| {
                let d = self.knots[i + k + 1] - self.knots[i + 1];
                let f = if d > 0.0 { k as f64 / d } else { 0.0 };
                Point::new((w[1].x - w[0].x) * f, (w[1].y - w[0].y) * f)
            })
            .collect();
        Curve {
            k: k - 1,
            knots: self.knots[1..self.knots.len() - 1].to_vec(),
            ctrl,
        }
    }

    /// The point at `t`, summing only the basis functions that may be non-zero there.
    fn eval(&self, t: f64) -> Point {
        let n = self.ctrl.len();
        let t_end = self.knots[n];
        let (mut x, mut y) = (0.0, 0.0);
        for (i, p) in self.ctrl.iter().enumerate() {
            if t < self.knots[i] || t > self.knots[i + self.k + 1] {
                continue;
            }
            let b = basis(&self.knots, i, self.k, t, t_end);
            x += b * p.x;
            y += b * p.y;
        }
        Point::new(x, y)
    }
}

/// `|κ(t)|` from the exact first and second derivatives (0 where the curve stops).
fn curvature(d1: &Curve, d2: &Curve, t: f64) -> f64 {
    let (v, a) = (d1.eval(t), d2.eval(t));
    let speed = v.x.hypot(v.y);
    if speed < 1e-9 {
        0.0
    } else {
        (v.x * a.y - v.y * a.x).abs() / speed.powi(3)
    }
}

/// The largest `|κ|` found by sampling each knot span at `per_span` parameters, then
/// refining the best few samples by golden-section search (a peak between samples is found
/// to the last bits).
fn sampled_max_curvature(s: &BSpline, per_span: usize) -> f64 {
    let c = Curve::of(s);
    if c.k < 2 {
        return 0.0;
    }
    let d1 = c.derivative();
    let d2 = d1.derivative();
    let (t0, t1) = s.domain();
    let mut spans: Vec<f64> = c
        .knots
        .iter()
        .copied()
        .filter(|&t| (t0..=t1).contains(&t))
        .collect();
    spans.dedup();
    let mut samples = Vec::new();
    for w in spans.windows(2) {
        for i in 0..=per_span {
            let t = w[0] + (w[1] - w[0]) * i as f64 / per_span as f64;
            samples.push((curvature(&d1, &d2, t), t, (w[1] - w[0]) / per_span as f64));
        }
    }
    samples.sort_by(|a, b| b.0.total_cmp(&a.0));
    let mut best = samples.first().map_or(0.0, |s| s.0);
    for &(_, t, h) in samples.iter().take(8) {
        let (mut a, mut b) = ((t - h).max(t0), (t + h).min(t1));
        let g = (5f64.sqrt() - 1.0) / 2.0;
        for _ in 0..80 {
            let (x, y) = (b - g * (b - a), a + g * (b - a));
            if curvature(&d1, &d2, x) > curvature(&d1, &d2, y) {
                b = y;
            } else {
                a = x;
            }
        }
        best = best.max(curvature(&d1, &d2, 0.5 * (a + b)));
    }
    best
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

/// Up to `take` street lines of a Moving AI city at 2 m cells, spread over its scenarios.
fn street_lines(city: &str, take: usize) -> Vec<(String, Map)> {
    let Some(map_path) = data(&format!("movingai-street/{city}.map")) else {
        return Vec::new();
    };
    let text = std::fs::read_to_string(&map_path).unwrap();
    let scen =
        parse_scenarios(&std::fs::read_to_string(format!("{map_path}.scen")).unwrap()).unwrap();
    let step = (scen.len() / take).max(1);
    scen.iter()
        .skip(step / 2)
        .step_by(step)
        .take(take)
        .map(|s| {
            (
                format!("{city} line {}", s.line),
                import_movingai(&text, Some(s), 2.0).unwrap(),
            )
        })
        .collect()
}

/// The maps of these tests: every shipped map, and street lines when the data is present.
fn maps() -> Vec<(String, Map)> {
    let mut out: Vec<(String, Map)> = [
        "paper-area-1.json",
        "paper-area-2.json",
        "atlanta.json",
        "helsinki.json",
    ]
    .iter()
    .map(|n| (n.to_string(), common::shipped_map(n)))
    .collect();
    for city in ["Berlin_1_256", "Boston_2_256", "Paris_0_256"] {
        out.extend(street_lines(city, 3));
    }
    out
}

fn found(map: &Map, req: &PlanRequest, what: &str) -> Option<Plan> {
    let p = plan(map, req).unwrap_or_else(|e| panic!("{what}: {e}"));
    (p.status == Status::Found).then_some(p)
}

#[test]
fn max_curvature_bounds_the_sampled_curvature_on_real_maps() {
    let mut checked = 0;
    for (name, map) in maps() {
        for mode in [Mode::Certified, Mode::Paper] {
            let req = PlanRequest {
                mode,
                ..PlanRequest::default()
            };
            let what = format!("{name}, {mode:?}");
            let Some(p) = found(&map, &req, &what) else {
                continue;
            };
            let s = p.spline.as_ref().unwrap();
            let sampled = sampled_max_curvature(s, 64);
            let proven = p.stats.max_curvature;
            // The independent evaluator's own rounding is far below a part in 10^11; a
            // straight curve's bound (its rounding alone, under 1e-12 1/m) is reported as 0.
            assert!(
                sampled <= proven * (1.0 + 1e-11) + 1e-12,
                "{what}: sampled {sampled} above the proven {proven} (by {:e})",
                sampled - proven
            );
            // And the bound is tight: within the search's accuracy (0.1 %, 1e-6 1/m).
            assert!(
                proven <= sampled * (1.0 + 2e-3) + 2e-6,
                "{what}: proven {proven} far above the sampled {sampled}"
            );
            checked += 1;
        }
    }
    eprintln!("max_curvature checked on {checked} plans");
    assert!(checked >= 6, "only {checked} plans found");
}

/// The least distance from `p` to a footprint of `map` that blocks its flight altitude,
/// by brute force over every obstacle (`None` without one).
fn brute_distance(map: &Map, p: Point) -> Option<f64> {
    let alt = map.altitude.unwrap_or(0.0);
    map.obstacles
        .iter()
        .filter(|o| o.height.is_none_or(|h| h >= alt))
        .map(|o| {
            let dx = (o.x - p.x).max(p.x - (o.x + o.w)).max(0.0);
            let dy = (o.y - p.y).max(p.y - (o.y + o.h)).max(0.0);
            dx.hypot(dy)
        })
        .reduce(f64::min)
}

#[test]
fn clearance_kept_is_the_distance_measured_apart_on_real_maps() {
    let mut checked = 0;
    let mut closer = 0;
    for (name, map) in maps() {
        for mode in [Mode::Certified, Mode::Paper, Mode::Rrt] {
            let req = PlanRequest {
                mode,
                ..PlanRequest::default()
            };
            let what = format!("{name}, {mode:?}");
            let Some(p) = found(&map, &req, &what) else {
                continue;
            };
            let s = p.spline.as_ref().unwrap();
            // Points 5 cm apart on the curve by the textbook evaluator: the distance changes
            // by at most 2.5 cm between them.
            let n = ((p.stats.length / 0.05) as usize).clamp(1000, 100_000);
            let around = common::independent::around_map(&map, &p);
            let sampled = common::independent::dense(s, n)
                .into_iter()
                .filter_map(|q| brute_distance(&around, q))
                .reduce(f64::min);
            let (Some(kept), Some(sampled)) = (p.stats.clearance_kept, sampled) else {
                assert_eq!(p.stats.clearance_kept, sampled, "{what}");
                continue;
            };
            let spacing = p.stats.length / n as f64;
            assert!(
                kept <= sampled + 1e-9,
                "{what}: clearance {kept} m above the sampled {sampled} m"
            );
            assert!(
                kept >= sampled - 0.5 * spacing - 1e-3,
                "{what}: clearance {kept} m far below the sampled {sampled} m"
            );
            if kept < p.stats.margin_used - 1e-3 {
                closer += 1;
            }
            checked += 1;
        }
    }
    eprintln!(
        "clearance_kept checked on {checked} plans; {closer} pass closer than the search margin"
    );
    assert!(checked >= 8, "only {checked} plans found");
}
