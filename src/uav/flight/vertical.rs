//! The flight of a plan with a height profile `h(s)` (issue 28): the height each model flies
//! (eq. (8)'s height loop commanded by `h(s)` with its feed-forward, a kinematic vertical
//! channel for eqs. (9) and (10)), the 3D touch test against every box `rect x [0, height]`,
//! and what the flight shows vertically.

use crate::geometry::point::Point;
use crate::planner::height::HeightPlan;
use crate::planner::height::HeightSpline;
use crate::uav::models::AutopilotGains;
use crate::world::collision::World;
use crate::world::map::Map;
use serde::Serialize;

/// Every obstacle of a map as a box `rect x [0, height]` (no height: as tall as any flight),
/// for the 3D touch test of a flight: a point touches a box when it is within the map's
/// clearance of it, horizontally or above its roof.
#[derive(Clone, Debug)]
pub struct Boxes {
    /// Every obstacle, whatever the map's flight altitude.
    world: World,
    /// The height of each of `world`'s obstacles, metres (infinite: no height).
    heights: Vec<f64>,
}

impl Boxes {
    /// The boxes of a validated map.
    pub fn new(map: &Map) -> Boxes {
        // At no flight altitude every obstacle blocks: the world holds them all.
        let every = Map {
            altitude: None,
            ..map.clone()
        };
        let world = World::new(&every);
        let heights = (0..world.obstacles().len())
            .map(|i| {
                map.obstacles[world.source_index(i)]
                    .height
                    .unwrap_or(f64::INFINITY)
            })
            .collect();
        Boxes { world, heights }
    }

    /// The clearance kept round every box, metres (the map's).
    pub fn clearance(&self) -> f64 {
        self.world.clearance()
    }

    /// What the straight 3D segment from `a` at height `za` to `b` at height `zb` touches:
    /// `None` nothing, `Some(None)` the area's edge, `Some(Some(i))` the obstacle `i` of the
    /// map. A box is touched where the segment comes within the clearance of its footprint
    /// over a stretch whose lowest height is at most its roof plus the clearance: the box
    /// grown by the clearance, square at its edges and top (a superset of the points within
    /// the clearance of it, so no touch is missed).
    pub fn segment_hit(&self, a: Point, za: f64, b: Point, zb: f64) -> Option<Option<usize>> {
        let area = self.world.area();
        if !(area.contains(a) && area.contains(b)) {
            return Some(None);
        }
        let c = self.world.clearance();
        self.world
            .segment_hit_where(a, b, |i| {
                let r = self.world.obstacles()[i].inflate(c);
                clip(a, b, [r.x0, r.y0], [r.x1, r.y1]).is_some_and(|(t0, t1)| {
                    let z = |t: f64| za + (zb - za) * t;
                    z(t0).min(z(t1)) <= self.heights[i] + c
                })
            })
            .map(|i| Some(self.world.source_index(i)))
    }

    /// The least height of a point at `p`, height `z`, above the roofs of the boxes whose
    /// footprint it is within the clearance of (`None`: over none of them; negative: below a
    /// roof).
    pub fn height_above_roofs(&self, p: Point, z: f64) -> Option<f64> {
        let mut least: Option<f64> = None;
        // Every obstacle near the point is asked and none accepted: a survey.
        self.world.segment_hit_where(p, p, |i| {
            let above = z - self.heights[i];
            least = Some(least.map_or(above, |l| l.min(above)));
            false
        });
        least
    }
}

/// The parameter interval `[t0, t1]` of `a + t (b - a)`, `t` in `[0, 1]`, inside the box
/// `lo..hi` (Liang–Barsky), `None` where it misses it.
fn clip(a: Point, b: Point, lo: [f64; 2], hi: [f64; 2]) -> Option<(f64, f64)> {
    let (mut t0, mut t1) = (0.0f64, 1.0f64);
    for (p, d, lo, hi) in [
        (a.x, b.x - a.x, lo[0], hi[0]),
        (a.y, b.y - a.y, lo[1], hi[1]),
    ] {
        if d == 0.0 {
            if p < lo || p > hi {
                return None;
            }
            continue;
        }
        let (ta, tb) = ((lo - p) / d, (hi - p) / d);
        t0 = t0.max(ta.min(tb));
        t1 = t1.min(ta.max(tb));
    }
    (t0 <= t1).then_some((t0, t1))
}

/// The height a flight follows: the plan's `h(s)`. Its climb `h'(s) v` keeps within the
/// plan's proven one as long as the vehicle is no faster than the plan's speed profile where
/// it is, which the flight of a height profile sees to (it catches up its schedule no faster).
#[derive(Clone, Copy, Debug)]
pub struct HeightTrack<'a> {
    /// `h(s)`.
    pub spline: &'a HeightSpline,
}

impl<'a> HeightTrack<'a> {
    /// The track of a plan's height profile.
    pub fn of(plan: &'a HeightPlan) -> HeightTrack<'a> {
        HeightTrack {
            spline: &plan.spline,
        }
    }

    /// The reference height, climb rate and vertical acceleration of a vehicle `s` metres
    /// along the curve, moving along it at `v` m/s and accelerating at `a` m/s²:
    /// `h(s)`, `h'(s) v` and `h''(s) v² + h'(s) a`.
    pub fn reference(&self, s: f64, v: f64, a: f64) -> (f64, f64, f64) {
        let (d1, d2) = self.spline.derivatives(s);
        (self.spline.eval(s), d1 * v, d2 * v * v + d1 * a)
    }

    /// Eq. (8)'s commanded height `h^c` that makes its height loop `ḧ = α_h (h^c - h) - α_ḣ ḣ`
    /// follow the reference exactly: `h^c = h + (α_ḣ ḣ + ḧ) / α_h` (with `h = h(s)`, the loop
    /// then has the reference as a solution, so a flight started on it stays on it).
    pub fn command(&self, gains: &AutopilotGains, s: f64, v: f64, a: f64) -> f64 {
        let (h, rate, accel) = self.reference(s, v, a);
        h + (gains.alpha_h_dot * rate + accel) / gains.alpha_h
    }
}

/// What a flight with a height profile shows vertically (`vertical` in the flight's JSON).
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct VerticalFlight {
    /// Largest `|h - h(s)|` at the trajectory samples, `s` the tracked closest point, metres.
    pub max_height_error: f64,
    /// The least height above a roof the trajectory passed over (within the clearance of its
    /// footprint), metres; `None` where it passed over none.
    pub least_height_above_roofs: Option<f64>,
    /// The lowest and highest heights flown, metres.
    pub height_range: [f64; 2],
    /// The largest climb and descent rates flown (between samples), m/s.
    pub max_climb_rate: f64,
    /// The largest descent rate flown, m/s.
    pub max_descent_rate: f64,
    /// The clearance the touch test kept round every box, metres.
    pub clearance: f64,
}

impl VerticalFlight {
    /// The report of samples `(t, p, h)` whose references are `h_ref`.
    pub fn of(samples: &[(f64, Point, f64)], h_ref: &[f64], boxes: &Boxes) -> VerticalFlight {
        let max_height_error = samples
            .iter()
            .zip(h_ref)
            .map(|(&(_, _, h), r)| (h - r).abs())
            .fold(0.0, f64::max);
        let least_height_above_roofs = samples
            .iter()
            .filter_map(|&(_, p, h)| boxes.height_above_roofs(p, h))
            .reduce(f64::min);
        let (lo, hi) = samples.iter().fold(
            (f64::INFINITY, f64::NEG_INFINITY),
            |(lo, hi), &(_, _, h)| (lo.min(h), hi.max(h)),
        );
        let rates = samples.windows(2).filter_map(|w| {
            let dt = w[1].0 - w[0].0;
            (dt > 0.0).then(|| (w[1].2 - w[0].2) / dt)
        });
        let (descent, climb) = rates.fold((0.0f64, 0.0f64), |(d, c), r| (d.max(-r), c.max(r)));
        VerticalFlight {
            max_height_error,
            least_height_above_roofs,
            height_range: [lo, hi],
            max_climb_rate: climb,
            max_descent_rate: descent,
            clearance: boxes.clearance(),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::world::map::Obstacle;

    fn map() -> Map {
        let mut m = Map::new(100.0, 100.0, Point::new(5.0, 50.0), Point::new(95.0, 50.0));
        m.clearance = 1.0;
        m.altitude = Some(20.0);
        let mut low = Obstacle::new(40.0, 40.0, 20.0, 20.0);
        low.height = Some(10.0);
        m.obstacles.push(low);
        // No height: a wall to any flight.
        m.obstacles.push(Obstacle::new(70.0, 0.0, 5.0, 10.0));
        m
    }

    /// The Euclidean distance from `(p, z)` to the box `rect x [0, height]`.
    fn distance(o: &Obstacle, p: Point, z: f64) -> f64 {
        let height = o.height.unwrap_or(f64::INFINITY);
        let dx = (o.x - p.x).max(p.x - (o.x + o.w)).max(0.0);
        let dy = (o.y - p.y).max(p.y - (o.y + o.h)).max(0.0);
        let dz = (z - height).max(0.0);
        (dx * dx + dy * dy + dz * dz).sqrt()
    }

    #[test]
    fn the_touch_test_never_misses_a_point_within_the_clearance_of_a_box() {
        // Against a dense independent check: segments at random across the boxes, each cut
        // into 2,000 points whose distance to each box is computed directly.
        let m = map();
        let boxes = Boxes::new(&m);
        let mut seed = 12345u64;
        let mut rnd = |lo: f64, hi: f64| {
            seed = seed
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            lo + (hi - lo) * ((seed >> 11) as f64 / (1u64 << 53) as f64)
        };
        let (mut hits, mut misses) = (0, 0);
        for _ in 0..3000 {
            let a = Point::new(rnd(30.0, 80.0), rnd(0.0, 70.0));
            let b = a + crate::geometry::point::Vec2::new(rnd(-3.0, 3.0), rnd(-3.0, 3.0));
            let b = Point::new(b.x.clamp(0.0, 100.0), b.y.clamp(0.0, 100.0));
            let (za, zb) = (rnd(5.0, 15.0), rnd(5.0, 15.0));
            let near = (0..=2000).any(|k| {
                let t = k as f64 / 2000.0;
                let p = Point::new(a.x + (b.x - a.x) * t, a.y + (b.y - a.y) * t);
                let z = za + (zb - za) * t;
                m.obstacles.iter().any(|o| distance(o, p, z) <= m.clearance)
            });
            let hit = boxes.segment_hit(a, za, b, zb);
            if near {
                assert!(hit.is_some(), "missed {a:?}@{za} -> {b:?}@{zb}");
                hits += 1;
            } else if hit.is_none() {
                misses += 1;
            }
        }
        // Both sides are exercised.
        assert!(hits > 300 && misses > 300, "{hits} hits, {misses} clear");
    }

    #[test]
    fn a_segment_over_the_roof_is_clear_and_one_through_it_is_not() {
        let boxes = Boxes::new(&map());
        let (a, b) = (Point::new(30.0, 50.0), Point::new(70.0, 45.0));
        // The roof is 10 m, the clearance 1 m: 11.01 m clears it, 10.99 m does not.
        assert_eq!(boxes.segment_hit(a, 11.01, b, 11.01), None);
        assert_eq!(boxes.segment_hit(a, 10.99, b, 10.99), Some(Some(0)));
        // Descending only after passing the box: clear; before it: touching.
        let past = Point::new(62.0, 50.0);
        assert_eq!(
            boxes.segment_hit(past, 11.5, Point::new(64.0, 50.0), 2.0),
            None
        );
        assert_eq!(
            boxes.segment_hit(Point::new(58.0, 50.0), 11.5, past, 2.0),
            Some(Some(0))
        );
        // The box without a height is touched at any height; the area's edge too.
        let wall = (Point::new(72.0, 12.0), Point::new(72.0, 10.5));
        assert_eq!(
            boxes.segment_hit(wall.0, 500.0, wall.1, 500.0),
            Some(Some(1))
        );
        assert_eq!(
            boxes.segment_hit(a, 50.0, Point::new(101.0, 50.0), 50.0),
            Some(None)
        );
        assert_eq!(
            boxes.height_above_roofs(Point::new(50.0, 50.0), 14.0),
            Some(4.0)
        );
        assert_eq!(boxes.height_above_roofs(Point::new(20.0, 50.0), 14.0), None);
    }

    #[test]
    fn the_command_makes_the_reference_a_solution_of_the_height_loop() {
        // h(s) = 10 + 0.1 s (linear precision), flown at 5 m/s: h' v = 0.5 m/s, ḧ = 0, so
        // h^c = h + α_ḣ 0.5 / α_h.
        let probe = HeightSpline::uniform(100.0, 4, vec![0.0; 7]);
        let c = probe.greville().iter().map(|g| 10.0 + 0.1 * g).collect();
        let h = HeightSpline::uniform(100.0, 4, c);
        let track = HeightTrack { spline: &h };
        let g = AutopilotGains::DEFAULT;
        let hc = track.command(&g, 40.0, 5.0, 0.0);
        assert!((hc - (14.0 + g.alpha_h_dot * 0.5 / g.alpha_h)).abs() < 1e-12);
        // Accelerating along it at 2 m/s²: ḧ = h' a = 0.2 m/s², fed forward as 0.2 / α_h.
        let (_, rate, accel) = track.reference(40.0, 5.0, 2.0);
        assert!((rate - 0.5).abs() < 1e-12 && (accel - 0.2).abs() < 1e-12);
        let hc = track.command(&g, 40.0, 5.0, 2.0);
        assert!((hc - (14.0 + (g.alpha_h_dot * 0.5 + 0.2) / g.alpha_h)).abs() < 1e-12);
    }
}
