//! The B-PPT planner (paper §2, Steps 1 to 9), and the certified mode that goes past it.
//!
//! [`plan`] is the one entry point. It never reads the clock or OS entropy: every random
//! draw comes from a ChaCha8 stream seeded with [`PlanRequest::seed`], so the same map,
//! parameters and seed give the same plan, bit for bit, natively and in WebAssembly.
//!
//! * [`Mode::Paper`] is the method as the paper states it: random positions (Step 3), the free
//!   ones (Step 4), a chain chosen by eq. (3) or (4) (Step 5), a clamped uniform B-spline
//!   through the chain (Step 6), a point check at arc-length spacing `Δ` (Step 7), removal of
//!   the control points that carry a colliding point, and a refit (Step 8), until the curve is
//!   clear or nothing is left to remove (Step 9). It can fail in dense areas and can cut an
//!   obstacle's corner between two check points; the report says when it does.
//! * [`Mode::Certified`], the default, keeps Steps 2 to 4 and replaces the greedy chain by a
//!   shortest path over a roadmap of the same positions and the obstacles' corners (lazy A*,
//!   densified on its own, [`search`]), shortened, then fitted so that the curve is clear
//!   everywhere and its curvature never exceeds the vehicle's `max_turn_rate / speed`
//!   ([`flyable`]), both proven, not sampled.
//! * [`Mode::Prm`], [`Mode::Rrt`] and [`Mode::RrtConnect`] are the baselines the paper builds
//!   on (§1.1, §1.2), on the same map, sampler, collision checks and seed ([`baseline`]); their
//!   result is the polyline they find, as a degree-1 spline.

pub mod baselines;
pub mod certified;
pub mod ending;
pub mod heap;
pub mod height;
pub mod neighbours;
pub mod outcome;
pub mod paper;
pub mod recorder;
pub mod request;
pub mod sampling;
pub mod trace;

pub use crate::error::RequestError;
pub use outcome::{Plan, PlanError, Stats, Status};
pub use request::{DEFAULT_MARGIN, MAX_TOTAL_SAMPLES, MIN_STEP, Mode, PlanRequest};

use crate::curve::bspline::{BSpline, BezierSpan, spacing_count, spans_length};
use crate::curve::curvature::{
    CurvatureMax, CurvatureProof, DEFAULT_CURVATURE_ACCURACY, max_curvature_certified_above,
    prove_curvature_within,
};
use crate::geometry::point::Point;
use crate::planner::certified::corners::CornerIndices;
use crate::planner::certified::search::Search;
use crate::planner::ending::{Curve, Ending, Inputs};
use crate::planner::recorder::{NoTrace, Recorder};
use crate::planner::sampling::{distinct_grid_positions, grid_positions, subarea};
use crate::planner::trace::Trace;
use crate::vehicle::profile::{ProfileError, SpeedProfile};
use crate::world::check::{CONTINUOUS_TOLERANCE, first_continuous_hit_in};
use crate::world::clearance::{CLEARANCE_TOLERANCE, least_clearance};
use crate::world::collision::World;
use crate::world::map::{Map, Obstacle};
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;

/// Turns below this, radians, leave a polyline straight for the `flyable` verdict.
const STRAIGHT_TOLERANCE: f64 = 1e-9;

/// Slack on the curvature bound in the `flyable` verdict (rounding only).
const CURVATURE_SLACK: f64 = 1e-9;

/// Plans a curve from `map.start` to `map.goal` (Steps 1 to 9).
pub fn plan(map: &Map, request: &PlanRequest) -> Result<Plan, PlanError> {
    Planner::default().plan(map, request)
}

/// A planner that keeps the obstacle index of the last map it planned on, so that the next
/// plan on the same obstacles (a new start, goal, seed or vehicle, as while the page's user
/// drags the start) does not build it again, nor the certified search's corner indices on them
/// ([`kept`]: each margin's clear obstacle corners, bucketed, to which a plan joins its start,
/// goal and positions). Its plans are exactly those of [`plan`]: the index is a pure function
/// of the obstacles, the area, the clearance and the altitude, and it is rebuilt when any of
/// them changes or a request needs it to reach farther; a corner index is kept for one world
/// (one margin).
#[derive(Debug, Default)]
pub struct Planner {
    kept: Option<(ObstacleKey, World)>,
    /// The certified search's corner indices on the kept obstacles ([`kept`]).
    corner_indices: CornerIndices,
    /// The planner of the map without the buildings a plan may fly over ([`height`]), so
    /// that both keep their obstacle indices.
    over: Option<Box<Planner>>,
}

/// What a world's obstacle index depends on, besides the reach it was built for: the area,
/// the clearance, the altitude and each obstacle's footprint and height (labels do not matter
/// to it).
#[derive(Debug, PartialEq)]
struct ObstacleKey {
    width: f64,
    height: f64,
    clearance: f64,
    altitude: Option<f64>,
    shapes: Vec<Shape>,
    /// The map it was made of passed [`Map::validate`].
    validated: bool,
}

/// An obstacle's footprint and height: what its index entry depends on. (Compared as fields;
/// a comparison of whole arrays of bits called `memcmp` once per obstacle.)
#[derive(Debug, PartialEq)]
struct Shape {
    x: f64,
    y: f64,
    w: f64,
    h: f64,
    height: Option<f64>,
}

impl Shape {
    fn of(o: &Obstacle) -> Self {
        Shape {
            x: o.x,
            y: o.y,
            w: o.w,
            h: o.h,
            height: o.height,
        }
    }
}

impl ObstacleKey {
    fn of(map: &Map, validated: bool) -> Self {
        ObstacleKey {
            validated,
            width: map.width,
            height: map.height,
            clearance: map.clearance,
            altitude: map.altitude,
            shapes: map.obstacles.iter().map(Shape::of).collect(),
        }
    }

    fn matches(&self, map: &Map) -> bool {
        self.width == map.width
            && self.height == map.height
            && self.clearance == map.clearance
            && self.altitude == map.altitude
            && self.shapes.len() == map.obstacles.len()
            && self
                .shapes
                .iter()
                .zip(&map.obstacles)
                .all(|(s, o)| *s == Shape::of(o))
    }
}

impl Planner {
    /// How many of the certified search's roadmaps so far found their corner index kept (for
    /// tests and benchmarks).
    #[doc(hidden)]
    pub fn roadmap_hits(&self) -> usize {
        self.corner_indices.hits()
    }

    /// Plans like [`plan`], reusing the kept obstacle index when the map's obstacles are the
    /// same: in the certified mode, where the map has heights and the vehicle a band, the
    /// quicker of a plan over the buildings it may fly over and [`Planner::plan_around`]
    /// ([`height`]).
    pub fn plan(&mut self, map: &Map, request: &PlanRequest) -> Result<Plan, PlanError> {
        let around = self.plan_around(map, request)?;
        Ok(match height::overflyable(map, request) {
            Some(over) => {
                let planner = self.over.get_or_insert_with(Box::default);
                height::over_or_around(around, planner, map, request, &over)
            }
            None => around,
        })
    }

    /// The flat plan: at the map's altitude throughout, round every building that blocks it
    /// (what [`Planner::plan`] gives where nothing is flown over).
    pub fn plan_around(&mut self, map: &Map, request: &PlanRequest) -> Result<Plan, PlanError> {
        self.validated_world(map, request)?;
        let world = &self.kept.as_ref().expect("validated just above").1;
        let (mut trace, mut no_trace) = (Trace::default(), NoTrace);
        let rec: &mut dyn Recorder = if request.trace {
            &mut trace
        } else {
            &mut no_trace
        };
        let inputs = Inputs {
            map,
            world,
            request,
        };
        let (ending, sampled) = steps(inputs, &self.corner_indices, rec);
        Ok(finish(inputs, ending, sampled, rec))
    }

    /// Builds the obstacle index `request` needs on `map` now, so that a timed [`Planner::plan`]
    /// that follows does not (as a benchmark of another planner builds its index untimed): the
    /// obstacle lists and, in the certified mode, each margin's clear obstacle corners
    /// (bucketed for the roadmap, [`kept`]). Neither depends on the seed, the positions, the
    /// start or the goal. Returns whether it built the obstacle lists (`false`: the kept ones
    /// serve); errors as [`plan`] would.
    pub fn prepare(&mut self, map: &Map, request: &PlanRequest) -> Result<bool, PlanError> {
        let built = self.validated_world(map, request)?.1;
        if request.mode == Mode::Certified {
            let world = &self.kept.as_ref().expect("validated just above").1;
            let kappa_max = request.vehicle.curvature_bound();
            Search::prepare(
                world,
                &self.corner_indices,
                request.margin,
                kappa_max,
                request.samples,
            );
        }
        Ok(built)
    }

    /// The obstacle index of a validated `map` at its own clearance (what a flight over it is
    /// checked against): the kept one when it is of the same obstacles, else built and kept.
    pub fn obstacle_world(&mut self, map: &Map) -> &World {
        if !self.kept.as_ref().is_some_and(|(key, _)| key.matches(map)) {
            let validated = map.validate().is_ok();
            self.kept = Some((ObstacleKey::of(map, validated), World::new(map)));
            self.corner_indices.clear();
        }
        &self.kept.as_ref().expect("kept just above").1
    }

    /// Validates `map` and `request` (the obstacles only when they differ from the kept
    /// ones, which were validated when kept), then gives the world of the map, kept or
    /// built, and whether it was built.
    fn validated_world(
        &mut self,
        map: &Map,
        request: &PlanRequest,
    ) -> Result<(&World, bool), PlanError> {
        let known = self
            .kept
            .as_ref()
            .is_some_and(|(key, _)| key.validated && key.matches(map));
        map.validate_with(!known)?;
        request.validate(map)?;
        // The certified search asks for the same obstacles at wider clearances: one grid.
        let reach = match request.mode {
            Mode::Certified => certified::grid_reach(map, request),
            _ => map.clearance,
        };
        let built = !(known && self.kept.as_ref().is_some_and(|(_, w)| w.reach() >= reach));
        if built {
            self.kept = Some((ObstacleKey::of(map, true), World::with_reach(map, reach)));
            self.corner_indices.clear();
        }
        Ok((&self.kept.as_ref().expect("kept just above").1, built))
    }
}

/// Steps 2 to 9 in the request's mode: how the mode ended, and the positions the run drew
/// for it and the free ones among them (Steps 3 and 4; none for a mode that draws its own).
fn steps(
    inputs: Inputs,
    corner_indices: &CornerIndices,
    rec: &mut dyn Recorder,
) -> (Ending, (usize, usize)) {
    let (map, world, request) = (inputs.map, inputs.world, inputs.request);
    // Step 2: start and goal must be free.
    for (what, p, status) in [
        ("start", map.start, Status::InvalidStart),
        ("goal", map.goal, Status::InvalidGoal),
    ] {
        if !world.point_free(p) {
            let ending = Ending {
                status,
                curve: None,
                reason: Some(blocked_reason(what, p, map, world)),
                counts: Default::default(),
            };
            return (ending, (0, 0));
        }
    }
    if matches!(request.mode, Mode::Rrt | Mode::RrtConnect) {
        // Draws its own positions, as many as it grows toward.
        return (baselines::tree(inputs, rec), (0, 0));
    }
    let free = sample(inputs, rec);
    let sampled = (free.drawn, free.free.len());
    let ending = match request.mode {
        Mode::Paper => paper::plan(inputs, free.free, rec),
        Mode::Certified => certified::plan(inputs, free.free, corner_indices, rec),
        Mode::Prm => baselines::prm(inputs, free.free, rec),
        Mode::Rrt | Mode::RrtConnect => unreachable!("handled above"),
    };
    (ending, sampled)
}

/// Why the `what` (start or goal) at `p` is not in free space, naming the obstacle.
fn blocked_reason(what: &str, p: Point, map: &Map, world: &World) -> String {
    match world.point_hit(p) {
        Some(Some(i)) => {
            let o = &map.obstacles[world.source_index(i)];
            let name = o
                .label
                .as_deref()
                .map(|l| format!(" ({l})"))
                .unwrap_or_default();
            let within = if map.clearance > 0.0 {
                format!(" or within the {} m clearance of it", map.clearance)
            } else {
                String::new()
            };
            format!(
                "the {what} [{}, {}] lies inside obstacles[{}]{name}{within}: move the {what} into free space",
                p.x,
                p.y,
                world.source_index(i)
            )
        }
        _ => format!("the {what} [{}, {}] is not in free space", p.x, p.y),
    }
}

/// The positions of Steps 3 and 4: how many were drawn, and the free ones.
struct Sampled {
    drawn: usize,
    free: Vec<Point>,
}

/// Steps 3 and 4: the positions, and the free ones among them.
fn sample(inputs: Inputs, rec: &mut dyn Recorder) -> Sampled {
    let (world, req) = (inputs.world, inputs.request);
    let mut rng = ChaCha8Rng::seed_from_u64(req.seed);
    let area = world.area();
    let mut positions = Vec::new();
    // The paper mode's `distinct` reading draws without replacement (Step 3 as printed
    // draws L random vectors, repeats allowed).
    let draw = if req.mode == Mode::Paper && req.readings.distinct {
        distinct_grid_positions
    } else {
        grid_positions
    };
    draw(&mut rng, area, req.step, req.samples, &mut positions);
    if req.subarea_samples > 0 {
        // §4 (Fig. 13): M more positions around each obstacle.
        for (i, &r) in world.obstacles().iter().enumerate() {
            if let Some(sub) = subarea(r, world.clearance(), req.step, area) {
                let before = positions.len();
                draw(&mut rng, sub, req.step, req.subarea_samples, &mut positions);
                rec.subarea(world.source_index(i), sub, before..positions.len());
            }
        }
    }
    let flags: Vec<bool> = positions.iter().map(|&p| world.point_free(p)).collect();
    let free: Vec<Point> = positions
        .iter()
        .zip(&flags)
        .filter(|(_, f)| **f)
        .map(|(p, _)| *p)
        .collect();
    rec.positions(&mut positions.iter().copied().zip(flags.iter().copied()));
    Sampled {
        drawn: positions.len(),
        free,
    }
}

/// The one end of every run: the mode's [`Ending`] as a [`Plan`], its counts with the run's
/// measures of the curve (length, proven largest curvature, continuous clearance, the
/// `flyable` verdict), the positions `sampled` (drawn, free) unless the mode drew its own,
/// and the trace.
fn finish(inputs: Inputs, ending: Ending, sampled: (usize, usize), rec: &mut dyn Recorder) -> Plan {
    let Ending {
        status,
        curve,
        reason,
        counts: c,
    } = ending;
    let (samples, free_samples) = c.drawn.unwrap_or(sampled);
    let mut stats = Stats {
        samples,
        free_samples,
        selected: c.selected,
        positions_used: c.positions_used,
        iterations: c.iterations,
        removed: c.removed,
        check_points: c.check_points,
        roadmap_edges: c.roadmap_edges,
        sharp_corners: c.sharp_corners,
        margin_used: c.margin_used,
        curvature_bound: inputs.request.vehicle.curvature_bound(),
        flyable_speed: c.flyable_speed,
        tight_at: c.tight_at,
        roadmap_nodes: c.roadmap_nodes,
        densify_rounds: c.densify_rounds,
        heading_expansions: c.heading_expansions,
        ..Stats::default()
    };
    let mut profile: Option<Result<SpeedProfile, ProfileError>> = None;
    let spline = curve.map(|curve| {
        profile = measure(&mut stats, &curve, inputs);
        rec.found(&curve.spline);
        curve.spline
    });
    let reason = match (&profile, reason) {
        (Some(Err(e)), None) if status == Status::Found => {
            Some(format!("the curve cannot be flown: {e}"))
        }
        (_, r) => r,
    };
    Plan {
        status,
        reason,
        spline,
        profile: profile.and_then(Result::ok),
        height: None,
        stats,
        trace: rec.take(),
    }
}

/// The run's measures of `curve` into `stats`. Spans the mode proved clear in the run's world
/// or a grown one are not checked again ([`Curve::proven_clear`]); a mode that checked no
/// points along its curve gets those the paper's Step 7 would check at `Δ`, counted from the
/// curve's length.
fn measure(
    stats: &mut Stats,
    curve: &Curve,
    inputs: Inputs,
) -> Option<Result<SpeedProfile, ProfileError>> {
    let s = &curve.spline;
    let proven = curve.proven_clear.is_some();
    let bezier;
    let spans = match &curve.proven_clear {
        Some(spans) => spans,
        None => {
            bezier = s.bezier_spans();
            &bezier
        }
    };
    stats.length = spans_length(spans);
    stats.clearance_kept = least_clearance(spans, inputs.world, CLEARANCE_TOLERANCE);
    stats.max_curvature = max_curvature_of(s.degree(), spans);
    stats.corner_cut_at = if proven {
        None
    } else {
        first_continuous_hit_in(spans, inputs.world, CONTINUOUS_TOLERANCE)
    };
    stats.continuous_clear = stats.corner_cut_at.is_none();
    let vehicle = &inputs.request.vehicle;
    let (start, end) = inputs.request.profile_ends();
    let profile = SpeedProfile::of_pieces(spans, vehicle.speed_limits(), start, end);
    if let Ok(p) = &profile {
        stats.flight_time_s = Some(p.duration());
        stats.min_profile_speed = Some(p.min_speed());
    }
    let top = vehicle.top_curvature() * (1.0 + CURVATURE_SLACK);
    // The bound is within the search's accuracy of the curvature, so a curve fitted up to
    // the vehicle's limit may have its bound a little above it: the limit itself is then
    // proven on every span (as the fit proved it), and is the tighter bound.
    if stats.max_curvature > top
        && s.degree() >= 2
        && spans
            .iter()
            .all(|b| prove_curvature_within(b, top) == CurvatureProof::Within)
    {
        stats.max_curvature = top;
    }
    stats.flyable = stats.continuous_clear
        && !polyline_corner(s)
        && profile.is_ok()
        && stats.max_curvature <= top;
    if !curve.points_checked {
        stats.check_points = spacing_count(stats.length, inputs.request.step);
    }
    (stats.length > 0.0).then_some(profile)
}

/// An upper bound of `|κ|` along the curve, rounding included, proven span by span and
/// within [`DEFAULT_CURVATURE_ACCURACY`] of the largest curvature on it
/// ([`crate::curve::curvature`]), so no peak between samples is missed; cusps, where the
/// speed vanishes (sharp corners), are left out.
pub fn max_curvature(spline: &BSpline) -> f64 {
    max_curvature_of(spline.degree(), &spline.bezier_spans())
}

/// [`max_curvature`] of a curve of `degree` given its Bézier spans.
fn max_curvature_of(degree: usize, spans: &[BezierSpan]) -> f64 {
    if degree < 2 {
        return 0.0;
    }
    let found = spans.iter().fold(CurvatureMax::default(), |best, b| {
        max_curvature_certified_above(b, DEFAULT_CURVATURE_ACCURACY, best)
    });
    // A straight curve's bound is its rounding alone (about 1e-16 1/m): shown as straight.
    if found.bound < STRAIGHT_CURVATURE {
        0.0
    } else {
        found.bound
    }
}

/// Curvature bounds below this (1/m, a turn radius of 10^12 m, a million times the largest
/// flight area) are rounding on a straight curve, and reported as 0.
const STRAIGHT_CURVATURE: f64 = 1e-12;

/// A degree-1 curve turns somewhere (a corner: no curvature bound holds there). Corners of
/// less than [`STRAIGHT_TOLERANCE`] radians do not count.
fn polyline_corner(spline: &BSpline) -> bool {
    spline.degree() == 1
        && spline.control_points().windows(3).any(|w| {
            let (a, b) = (w[1] - w[0], w[2] - w[1]);
            let (la, lb) = (a.length(), b.length());
            la > 0.0
                && lb > 0.0
                && (a.cross(b).abs() > STRAIGHT_TOLERANCE * la * lb || a.dot(b) < 0.0)
        })
}

#[cfg(test)]
mod tests;
