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
//! * [`Mode::Certified`] keeps Steps 2 to 4 and replaces the greedy chain by a shortest path
//!   over a roadmap of the same positions (lazy A*), shortened, then fitted so that the curve
//!   is clear everywhere ([`crate::planner::certify`]), not only at the check points.

pub mod certify;
pub mod neighbours;
pub mod roadmap;
pub mod sampling;
pub mod selection;
pub mod trace;

use crate::curve::bspline::CurvePoint;
use crate::curve::bspline::signed_curvature;
use crate::curve::bspline::{BSpline, MAX_DEGREE};
use crate::geometry::point::Point;
use crate::planner::certify::fit_certified;
use crate::planner::neighbours::PointGrid;
use crate::planner::roadmap::{DEFAULT_NEIGHBOURS, shortcut, shortest_path};
use crate::planner::sampling::{grid_positions, subarea};
use crate::planner::selection::{Criterion, select_chain};
use crate::planner::trace::{FitTrace, Trace};
use crate::world::check::{
    CONTINUOUS_TOLERANCE, check_at_spacing, first_continuous_hit, piece_hits,
};
use crate::world::collision::World;
use crate::world::map::{Map, MapError};
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;
use serde::{Deserialize, Serialize};
use std::collections::HashMap;
use std::fmt;
use std::str::FromStr;

/// Most positions a request may ask for in total (`L` plus `M` per obstacle).
pub const MAX_TOTAL_SAMPLES: usize = 2_000_000;

/// The smallest discretization step accepted, metres.
pub const MIN_STEP: f64 = 1e-3;

/// The certified mode's default [`PlanRequest::margin`], metres.
pub const DEFAULT_MARGIN: f64 = 2.0;

/// Curvature is sampled at this many parameters per knot span for the report.
const CURVATURE_SAMPLES_PER_SPAN: usize = 16;

/// Which planner runs.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Mode {
    /// The paper's method, Steps 1 to 9.
    #[default]
    Paper,
    /// Roadmap search and a curve certified clear everywhere.
    Certified,
}

impl Mode {
    /// The names accepted on the command line and in requests.
    pub const NAMES: [&'static str; 2] = ["paper", "certified"];

    /// The name used in requests.
    pub fn name(self) -> &'static str {
        match self {
            Mode::Paper => "paper",
            Mode::Certified => "certified",
        }
    }
}

impl FromStr for Mode {
    type Err = String;

    fn from_str(s: &str) -> Result<Self, String> {
        match s {
            "paper" => Ok(Mode::Paper),
            "certified" => Ok(Mode::Certified),
            _ => Err(format!(
                "mode must be one of {}, got '{s}'",
                Mode::NAMES.join(", ")
            )),
        }
    }
}

/// The parameters of one run.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct PlanRequest {
    /// `L`: random positions over the whole area (Step 3).
    pub samples: usize,
    /// `Δ`: the discretization step, metres: the grid positions lie on and the check spacing.
    pub step: f64,
    /// The seed of every random draw.
    pub seed: u64,
    /// `k`: the spline degree, `1..=7`.
    pub degree: usize,
    /// The selection criterion of Step 5 (paper mode).
    pub criterion: Criterion,
    /// `M`: extra positions in the sub-area around each obstacle (§4, Fig. 13).
    pub subarea_samples: usize,
    /// Which planner runs.
    pub mode: Mode,
    /// Most fit/check/prune rounds (paper mode).
    pub max_iterations: usize,
    /// Roadmap neighbours per node (certified mode).
    pub neighbours: usize,
    /// Extra distance, metres, the certified mode first keeps its path from obstacles, so
    /// that corners can be rounded widely (lower curvature, flyable at higher speed); it falls
    /// back to no margin when no path keeps it.
    pub margin: f64,
    /// Record a [`Trace`] for animation.
    pub trace: bool,
}

impl Default for PlanRequest {
    fn default() -> Self {
        PlanRequest {
            samples: 200,
            step: 5.0,
            seed: 1,
            degree: 3,
            criterion: Criterion::Nearest,
            subarea_samples: 0,
            mode: Mode::Paper,
            max_iterations: 10_000,
            neighbours: DEFAULT_NEIGHBOURS,
            margin: DEFAULT_MARGIN,
            trace: false,
        }
    }
}

/// A request parameter out of range, naming the parameter and the value.
#[derive(Clone, Debug, PartialEq)]
pub struct RequestError {
    /// The parameter, as named in requests.
    pub field: &'static str,
    /// What is wrong, in words.
    pub message: String,
}

impl fmt::Display for RequestError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{} {}", self.field, self.message)
    }
}

impl std::error::Error for RequestError {}

/// Why [`plan`] could not run at all (a run that finds no path is not an error).
#[derive(Clone, Debug, PartialEq)]
pub enum PlanError {
    /// The map is invalid.
    Map(MapError),
    /// A parameter is out of range.
    Request(RequestError),
}

impl fmt::Display for PlanError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            PlanError::Map(e) => e.fmt(f),
            PlanError::Request(e) => e.fmt(f),
        }
    }
}

impl std::error::Error for PlanError {}

impl From<MapError> for PlanError {
    fn from(e: MapError) -> Self {
        PlanError::Map(e)
    }
}

impl From<RequestError> for PlanError {
    fn from(e: RequestError) -> Self {
        PlanError::Request(e)
    }
}

impl PlanRequest {
    /// Checks every parameter against `map` (the total sample count depends on its obstacles).
    pub fn validate(&self, map: &Map) -> Result<(), RequestError> {
        let err = |field, message: String| Err(RequestError { field, message });
        if !self.step.is_finite() || self.step < MIN_STEP {
            return err(
                "step",
                format!("must be a number >= {MIN_STEP} m, got {}", self.step),
            );
        }
        if self.step > map.width.min(map.height) {
            return err(
                "step",
                format!(
                    "must not exceed the area's shorter side ({} m), got {}",
                    map.width.min(map.height),
                    self.step
                ),
            );
        }
        if !(1..=MAX_DEGREE).contains(&self.degree) {
            return err(
                "degree",
                format!("must be in 1..={MAX_DEGREE}, got {}", self.degree),
            );
        }
        if self.max_iterations == 0 {
            return err("max_iterations", "must be at least 1, got 0".into());
        }
        if !self.margin.is_finite() || self.margin < 0.0 || self.margin > map.width.max(map.height)
        {
            return err(
                "margin",
                format!(
                    "must be a number of metres in [0, {}], got {}",
                    map.width.max(map.height),
                    self.margin
                ),
            );
        }
        if !(1..=64).contains(&self.neighbours) {
            return err(
                "neighbours",
                format!("must be in 1..=64, got {}", self.neighbours),
            );
        }
        let total = self
            .samples
            .checked_add(self.subarea_samples.saturating_mul(map.obstacles.len()));
        match total {
            Some(t) if self.samples <= MAX_TOTAL_SAMPLES && t <= MAX_TOTAL_SAMPLES => Ok(()),
            _ if self.samples > MAX_TOTAL_SAMPLES => err(
                "samples",
                format!("must be at most {MAX_TOTAL_SAMPLES}, got {}", self.samples),
            ),
            _ => err(
                "subarea_samples",
                format!(
                    "gives {} + {} x {} obstacles positions, more than the {MAX_TOTAL_SAMPLES} allowed",
                    self.samples,
                    self.subarea_samples,
                    map.obstacles.len()
                ),
            ),
        }
    }
}

/// How a run ended (Steps 2 and 9).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Status {
    /// A curve was found.
    Found,
    /// No curve was found with these settings.
    NoPath,
    /// The start is inside an obstacle (Step 2).
    InvalidStart,
    /// The goal is inside an obstacle (Step 2).
    InvalidGoal,
}

impl Status {
    /// The status name of the JSON contract.
    pub fn name(self) -> &'static str {
        match self {
            Status::Found => "found",
            Status::NoPath => "no_path",
            Status::InvalidStart => "invalid_start",
            Status::InvalidGoal => "invalid_goal",
        }
    }
}

/// The numbers of a run.
#[derive(Clone, Debug, Default, PartialEq, Serialize)]
pub struct Stats {
    /// Positions drawn (Step 3), sub-area ones included.
    pub samples: usize,
    /// Of those, the ones clear of obstacles (Step 4).
    pub free_samples: usize,
    /// Positions the selection took into the first chain (Step 5), start and goal excluded.
    pub selected: usize,
    /// Control points of the final curve that are sampled positions or start and goal.
    pub positions_used: usize,
    /// Fit-and-check rounds (Steps 6 to 8).
    pub iterations: usize,
    /// Control points removed over all rounds (Step 8).
    pub removed: usize,
    /// Points checked along the final curve at spacing `Δ` (Step 7).
    pub check_points: usize,
    /// Arc length of the final curve, metres (0 without one).
    pub length: f64,
    /// Largest curvature `|κ|` along the final curve, 1/m.
    pub max_curvature: f64,
    /// The final curve is clear everywhere, to 1 mm, not only at the check points.
    pub continuous_clear: bool,
    /// Where the final curve first enters an obstacle between check points.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub corner_cut_at: Option<Point>,
    /// Roadmap edges whose segment test ran (certified mode).
    pub roadmap_edges: usize,
    /// Corners the certified fit had to make sharp.
    pub sharp_corners: usize,
    /// The margin the certified path keeps from obstacles (the request's, or 0 after the
    /// fallback).
    pub margin_used: f64,
}

/// The result of a run.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Plan {
    /// How it ended.
    pub status: Status,
    /// Why it did not find a path, and what to try, in words.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub reason: Option<String>,
    /// The final curve (`None` unless found).
    pub spline: Option<BSpline>,
    /// The numbers.
    pub stats: Stats,
    /// The trace, when asked for.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub trace: Option<Trace>,
}

/// Plans a curve from `map.start` to `map.goal` (Steps 1 to 9).
pub fn plan(map: &Map, request: &PlanRequest) -> Result<Plan, PlanError> {
    map.validate()?;
    request.validate(map)?;
    let world = World::new(map);
    let mut run = Run {
        map,
        world: &world,
        request,
        stats: Stats::default(),
        trace: request.trace.then(Trace::default),
    };

    // Step 2: start and goal must be free.
    if !world.point_free(map.start) {
        return Ok(run.finish(
            Status::InvalidStart,
            None,
            Some(blocked_reason("start", map, &world)),
        ));
    }
    if !world.point_free(map.goal) {
        return Ok(run.finish(
            Status::InvalidGoal,
            None,
            Some(blocked_reason("goal", map, &world)),
        ));
    }
    let free = run.sample();
    match request.mode {
        Mode::Paper => run.paper(free),
        Mode::Certified => run.certified(free),
    }
}

fn blocked_reason(what: &str, map: &Map, world: &World) -> String {
    let p = if what == "start" { map.start } else { map.goal };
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

struct Run<'a> {
    map: &'a Map,
    world: &'a World,
    request: &'a PlanRequest,
    stats: Stats,
    trace: Option<Trace>,
}

impl Run<'_> {
    /// Steps 3 and 4: the positions, and the free ones among them.
    fn sample(&mut self) -> Vec<Point> {
        let req = self.request;
        let mut rng = ChaCha8Rng::seed_from_u64(req.seed);
        let area = self.world.area();
        let mut positions = Vec::new();
        grid_positions(&mut rng, area, req.step, req.samples, &mut positions);
        let mut origins = Vec::new();
        if req.subarea_samples > 0 {
            // §4 (Fig. 13): M more positions around each obstacle.
            let mut areas = Vec::new();
            for (i, &r) in self.world.obstacles().iter().enumerate() {
                if let Some(sub) = subarea(r, self.world.clearance(), req.step, area) {
                    let before = positions.len();
                    grid_positions(&mut rng, sub, req.step, req.subarea_samples, &mut positions);
                    if self.trace.is_some() {
                        origins.resize(before, -1);
                        origins.resize(positions.len(), self.world.source_index(i) as i32);
                        areas.push(sub);
                    }
                }
            }
            if let Some(t) = &mut self.trace {
                t.subareas = areas;
            }
        }
        let flags: Vec<bool> = positions
            .iter()
            .map(|&p| self.world.point_free(p))
            .collect();
        let free: Vec<Point> = positions
            .iter()
            .zip(&flags)
            .filter(|(_, f)| **f)
            .map(|(p, _)| *p)
            .collect();
        self.stats.samples = positions.len();
        self.stats.free_samples = free.len();
        if let Some(t) = &mut self.trace {
            if !origins.is_empty() {
                origins.resize(positions.len(), -1);
            }
            t.sample_origin = origins;
            t.samples = positions;
            t.free = flags;
        }
        free
    }

    /// Steps 5 to 9 as the paper states them.
    fn paper(mut self, free: Vec<Point>) -> Result<Plan, PlanError> {
        let (start, goal) = (self.map.start, self.map.goal);
        let k = self.request.degree;
        let grid = PointGrid::new(free, self.world.area());
        // Step 5: the chain; start and goal are its first and last control points.
        let chain = select_chain(&grid, start, goal, self.request.criterion);
        self.stats.selected = chain.len();
        let mut polygon: Vec<Point> = std::iter::once(start)
            .chain(chain.iter().map(|&i| grid.points()[i]))
            .chain(std::iter::once(goal))
            .collect();
        if let Some(t) = &mut self.trace {
            t.chain = polygon.clone();
        }
        // Each polygon vertex keeps an id, so that a span's check result can be reused while
        // the k + 1 control points it depends on (and its place among the clamped end spans)
        // stay the same: a uniform B-spline's span is fixed by its control points alone.
        let mut ids: Vec<u32> = (0..polygon.len() as u32).collect();
        let mut cache: HashMap<SpanKey, Vec<(f64, Point)>> = HashMap::new();
        loop {
            // Step 6: the curve through the current control points.
            let spline = BSpline::clamped_uniform(polygon.clone(), k)
                .expect("degree validated, points finite");
            self.stats.iterations += 1;
            // Step 7: check it, span by span, then at spacing Δ along the whole curve.
            let mut hits = self.span_checks(&spline, &ids, &mut cache);
            if hits.is_empty() {
                let check = check_at_spacing(&spline, self.world, self.request.step);
                self.stats.check_points = check.checked;
                hits = check.hits;
            }
            if hits.is_empty() {
                self.stats.positions_used = polygon.len();
                self.record_fit(&spline, &polygon, Vec::new(), Vec::new());
                return Ok(self.finish(Status::Found, Some(spline), None));
            }
            // Step 8: remove the control points that carry a colliding point.
            let removed = removals(&spline, &polygon, &hits);
            self.record_fit(
                &spline,
                &polygon,
                removed.clone(),
                hits.iter().map(|h| h.point).collect(),
            );
            if removed.is_empty() {
                return Ok(self.no_path(
                    "the curve still hits an obstacle after every removable control point was removed: \
                     try more positions (L), a smaller step, sub-area positions (M), or the certified mode",
                ));
            }
            if self.stats.iterations >= self.request.max_iterations {
                return Ok(self.no_path("the iteration limit was reached before the curve was clear: raise max_iterations"));
            }
            self.stats.removed += removed.len();
            polygon = without(polygon, &removed);
            ids = without(ids, &removed);
        }
    }

    /// Step 7 span by span, reusing the result of every span whose control points did not
    /// change since an earlier fit. Hits are returned in curve order.
    fn span_checks(
        &self,
        spline: &BSpline,
        ids: &[u32],
        cache: &mut HashMap<SpanKey, Vec<(f64, Point)>>,
    ) -> Vec<CurvePoint> {
        let k = spline.degree;
        let n = spline.control_points.len();
        let mut hits = Vec::new();
        for j in spline.spans() {
            // With padding (fewer positions than k + 1) the control points are not the ids'.
            let key = (n == ids.len()).then(|| SpanKey {
                ids: ids[j - k..=j].to_vec(),
                from_start: (j - k).min(k) as u8,
                from_end: (n - 1 - j).min(k) as u8,
            });
            let (a, b) = (spline.knots[j], spline.knots[j + 1]);
            // Cached hits are (local fraction, point): the span's shape is the same.
            match key.as_ref().and_then(|key| cache.get(key)) {
                Some(found) => hits.extend(found.iter().map(|&(f, point)| CurvePoint {
                    t: a + f * (b - a),
                    point,
                })),
                None => {
                    let found = piece_hits(&spline.piece(j), self.world, self.request.step);
                    if let Some(key) = key {
                        cache.insert(
                            key,
                            found
                                .iter()
                                .map(|h| ((h.t - a) / (b - a), h.point))
                                .collect(),
                        );
                    }
                    hits.extend(found);
                }
            }
        }
        hits
    }

    /// The certified mode: roadmap, shortcut, certified fit.
    fn certified(mut self, free: Vec<Point>) -> Result<Plan, PlanError> {
        // First keeping the margin (when start and goal allow it), then without.
        let wide = (self.request.margin > 0.0)
            .then(|| {
                let mut m = self.map.clone();
                m.clearance += self.request.margin;
                World::new(&m)
            })
            .filter(|w| w.point_free(self.map.start) && w.point_free(self.map.goal));
        let mut attempt = None;
        if let Some(w) = &wide {
            let kept: Vec<Point> = free.iter().copied().filter(|&p| w.point_free(p)).collect();
            let (path, grid, search) = self.roadmap_path(w, kept);
            self.stats.roadmap_edges += search.tested;
            if !path.is_empty() {
                attempt = Some((path, grid, search, w, self.request.margin));
            }
        }
        let (path, grid, search, path_world, margin) = match attempt {
            Some(a) => a,
            None => {
                let (path, grid, search) = self.roadmap_path(self.world, free);
                self.stats.roadmap_edges += search.tested;
                (path, grid, search, self.world, 0.0)
            }
        };
        self.stats.selected = path.len().saturating_sub(2);
        self.stats.margin_used = margin;
        if let Some(t) = &mut self.trace {
            t.roadmap_edges = search
                .edges_tested
                .iter()
                .map(|&(a, b)| [grid.points()[a as usize], grid.points()[b as usize]])
                .collect();
            t.chain = path.clone();
        }
        if path.is_empty() {
            return Ok(self.no_path(
                "no chain of clear straight moves joins start and goal through the free positions: \
                 try more positions (L), more neighbours, or sub-area positions (M)",
            ));
        }
        let short = shortcut(&path, path_world);
        self.stats.removed = path.len() - short.len();
        let fit = fit_certified(&short, self.request.degree, self.world)
            .expect("degree validated, points finite");
        self.stats.iterations = fit.rounds;
        self.stats.sharp_corners = fit.sharp_corners;
        self.stats.positions_used = short.len();
        self.stats.check_points =
            check_at_spacing(&fit.spline, self.world, self.request.step).checked;
        if let Some(t) = &mut self.trace {
            t.shortcut = short.clone();
            for shrunk in &fit.shrunk {
                t.fits.push(FitTrace {
                    control_points: short.clone(),
                    removed: Vec::new(),
                    hits: shrunk.clone(),
                    curve: Vec::new(),
                });
            }
        }
        let spline = fit.spline;
        let control = spline.control_points.clone();
        self.record_fit(&spline, &control, Vec::new(), Vec::new());
        Ok(self.finish(Status::Found, Some(spline), None))
    }

    /// Lazy A* over the roadmap of start, goal and `free` (positions free in `world`).
    fn roadmap_path(
        &self,
        world: &World,
        free: Vec<Point>,
    ) -> (
        Vec<Point>,
        PointGrid,
        crate::planner::roadmap::RoadmapSearch,
    ) {
        let mut nodes = Vec::with_capacity(free.len() + 2);
        nodes.push(self.map.start);
        nodes.push(self.map.goal);
        nodes.extend(free);
        let grid = PointGrid::new(nodes, world.area());
        let search = shortest_path(&grid, world, self.request.neighbours, self.trace.is_some());
        let path = search
            .path
            .iter()
            .map(|&v| grid.points()[v as usize])
            .collect();
        (path, grid, search)
    }

    fn record_fit(
        &mut self,
        spline: &BSpline,
        polygon: &[Point],
        removed: Vec<usize>,
        hits: Vec<Point>,
    ) {
        if let Some(t) = &mut self.trace {
            t.fits.push(FitTrace {
                control_points: polygon.to_vec(),
                removed,
                hits,
                curve: drawing_polyline(spline),
            });
        }
    }

    fn no_path(self, reason: &str) -> Plan {
        self.finish(Status::NoPath, None, Some(reason.to_string()))
    }

    fn finish(mut self, status: Status, spline: Option<BSpline>, reason: Option<String>) -> Plan {
        if let Some(s) = &spline {
            self.stats.length = s.length();
            self.stats.max_curvature = max_curvature(s);
            self.stats.corner_cut_at = first_continuous_hit(s, self.world, CONTINUOUS_TOLERANCE);
            self.stats.continuous_clear = self.stats.corner_cut_at.is_none();
            if let Some(t) = &mut self.trace {
                t.curve = drawing_polyline(s);
            }
        }
        Plan {
            status,
            reason,
            spline,
            stats: self.stats,
            trace: self.trace,
        }
    }
}

/// What fixes the shape of one span of a clamped uniform spline: its control points and how
/// near it is to either clamped end.
#[derive(Clone, PartialEq, Eq, Hash)]
struct SpanKey {
    ids: Vec<u32>,
    from_start: u8,
    from_end: u8,
}

/// `items` without the entries at the ascending indices `drop`.
fn without<T>(items: Vec<T>, drop: &[usize]) -> Vec<T> {
    let mut drop = drop.iter().peekable();
    items
        .into_iter()
        .enumerate()
        .filter(|(i, _)| {
            let gone = drop.peek() == Some(&i);
            if gone {
                drop.next();
            }
            !gone
        })
        .map(|(_, x)| x)
        .collect()
}

/// Step 8: for each colliding check point, the interior control point of its span with the
/// largest basis weight there (the one that pulls the curve into the obstacle most).
/// Returns polygon indices, ascending and distinct; start and goal are never removed.
///
/// When the fit had to add midpoints (fewer positions than `degree + 1`), the interior
/// position nearest the hit is removed instead.
fn removals(spline: &BSpline, polygon: &[Point], hits: &[CurvePoint]) -> Vec<usize> {
    let n = polygon.len();
    if n <= 2 {
        return Vec::new();
    }
    let padded = spline.control_points.len() != n;
    let mut out: Vec<usize> = hits
        .iter()
        .map(|h| {
            if padded {
                (1..n - 1)
                    .min_by(|&a, &b| {
                        polygon[a]
                            .distance_squared(h.point)
                            .total_cmp(&polygon[b].distance_squared(h.point))
                    })
                    .expect("n > 2")
            } else {
                let j = spline.span(h.t);
                let k = spline.degree;
                let w = spline.basis_array(j, h.t);
                (0..=k)
                    .map(|r| (j - k + r, w[r]))
                    .filter(|&(i, _)| i > 0 && i < n - 1)
                    .max_by(|a, b| a.1.total_cmp(&b.1).then(b.0.cmp(&a.0)))
                    .map(|(i, _)| i)
                    .unwrap_or_else(|| nearest_interior(polygon, h.point))
            }
        })
        .collect();
    out.sort_unstable();
    out.dedup();
    out
}

fn nearest_interior(polygon: &[Point], p: Point) -> usize {
    (1..polygon.len() - 1)
        .min_by(|&a, &b| {
            polygon[a]
                .distance_squared(p)
                .total_cmp(&polygon[b].distance_squared(p))
        })
        .expect("interior exists")
}

/// The largest `|κ|` over [`CURVATURE_SAMPLES_PER_SPAN`] parameters per span, both ends of
/// each span included; points where the speed vanishes (sharp corners) are skipped.
pub fn max_curvature(spline: &BSpline) -> f64 {
    if spline.degree < 2 {
        return 0.0;
    }
    let mut best: f64 = 0.0;
    for p in spline.pieces() {
        for s in 0..=CURVATURE_SAMPLES_PER_SPAN {
            let u = s as f64 / CURVATURE_SAMPLES_PER_SPAN as f64;
            // The local parameter's scale cancels in the curvature.
            let kappa = signed_curvature(p.velocity_u(u), p.acceleration_u(u)).abs();
            if kappa.is_finite() {
                best = best.max(kappa);
            }
        }
    }
    best
}

/// A polyline for drawing a curve: 12 points per span.
fn drawing_polyline(spline: &BSpline) -> Vec<Point> {
    let spans = spline.spans().count().max(1);
    spline.polyline((spans * 12).clamp(2, 20_000))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::world::map::Obstacle;

    fn map_with_block() -> Map {
        let mut m = Map::new(100.0, 60.0, Point::new(5.0, 30.0), Point::new(95.0, 30.0));
        m.obstacles.push(Obstacle::new(40.0, 10.0, 20.0, 40.0));
        m
    }

    #[test]
    fn empty_map_gives_the_straight_segment() {
        let m = Map::new(100.0, 50.0, Point::new(10.0, 10.0), Point::new(90.0, 40.0));
        let p = plan(
            &m,
            &PlanRequest {
                samples: 0,
                ..PlanRequest::default()
            },
        )
        .unwrap();
        assert_eq!(p.status, Status::Found);
        let expected = Point::new(10.0, 10.0).distance(Point::new(90.0, 40.0));
        assert!(
            (p.stats.length - expected).abs() < 1e-9,
            "{}",
            p.stats.length
        );
        assert_eq!(p.stats.max_curvature, 0.0);
        assert_eq!(p.stats.positions_used, 2);
    }

    #[test]
    fn start_or_goal_in_an_obstacle_is_reported_with_the_obstacle() {
        let mut m = map_with_block();
        m.start = Point::new(45.0, 20.0);
        let p = plan(&m, &PlanRequest::default()).unwrap();
        assert_eq!(p.status, Status::InvalidStart);
        assert!(p.reason.unwrap().contains("obstacles[0]"));
        let mut m = map_with_block();
        m.goal = Point::new(50.0, 50.0);
        assert_eq!(
            plan(&m, &PlanRequest::default()).unwrap().status,
            Status::InvalidGoal
        );
    }

    #[test]
    fn paper_mode_goes_around_a_block_and_is_clear_at_every_check_point() {
        let m = map_with_block();
        let world = World::new(&m);
        let mut found = 0;
        for seed in 0..20 {
            let p = plan(
                &m,
                &PlanRequest {
                    samples: 400,
                    step: 1.0,
                    seed,
                    ..PlanRequest::default()
                },
            )
            .unwrap();
            if p.status == Status::Found {
                found += 1;
                let s = p.spline.unwrap();
                for cp in s.points_at_spacing(1.0) {
                    assert!(world.point_free(cp.point));
                }
                assert!(p.stats.length > 90.0);
            }
        }
        // The greedy chain often cannot pass a wide block (the paper's own limit); it must
        // still succeed sometimes, and every success must be clear at the check points.
        assert!(found >= 1, "found {found} of 20");
    }

    #[test]
    fn certified_mode_is_clear_everywhere() {
        let m = map_with_block();
        for seed in 0..10 {
            let p = plan(
                &m,
                &PlanRequest {
                    samples: 300,
                    seed,
                    mode: Mode::Certified,
                    ..PlanRequest::default()
                },
            )
            .unwrap();
            assert_eq!(p.status, Status::Found, "seed {seed}");
            assert!(
                p.stats.continuous_clear,
                "seed {seed}: cut at {:?}",
                p.stats.corner_cut_at
            );
        }
    }

    #[test]
    fn same_seed_same_plan_and_trace_does_not_change_the_result() {
        let m = map_with_block();
        let req = PlanRequest {
            samples: 500,
            step: 0.5,
            seed: 42,
            ..PlanRequest::default()
        };
        let a = plan(&m, &req).unwrap();
        let b = plan(
            &m,
            &PlanRequest {
                trace: true,
                ..req.clone()
            },
        )
        .unwrap();
        assert_eq!(a.spline, b.spline);
        assert_eq!(a.stats, b.stats);
        let t = b.trace.unwrap();
        assert_eq!(t.samples.len(), 500);
        assert_eq!(t.free.iter().filter(|f| **f).count(), b.stats.free_samples);
        assert_eq!(t.fits.len(), b.stats.iterations);
        assert_eq!(t.chain.len(), b.stats.selected + 2);
    }

    #[test]
    fn certified_stats_do_not_depend_on_the_trace() {
        let m = map_with_block();
        let req = PlanRequest {
            samples: 300,
            seed: 5,
            mode: Mode::Certified,
            ..PlanRequest::default()
        };
        let a = plan(&m, &req).unwrap();
        let b = plan(&m, &PlanRequest { trace: true, ..req }).unwrap();
        assert_eq!(a.stats, b.stats);
        assert_eq!(a.spline, b.spline);
        assert!(a.stats.roadmap_edges >= b.trace.unwrap().roadmap_edges.len());
    }

    #[test]
    fn removals_pick_the_span_point_with_most_weight_and_never_the_ends() {
        let polygon: Vec<Point> = (0..6)
            .map(|i| Point::new(i as f64, if i == 3 { 5.0 } else { 0.0 }))
            .collect();
        let s = BSpline::clamped_uniform(polygon.clone(), 3).unwrap();
        // The curve's peak is pulled by control point 3.
        let t = 0.5;
        let hit = CurvePoint {
            t,
            point: s.eval(t),
        };
        assert_eq!(removals(&s, &polygon, &[hit]), vec![3]);
        let two = vec![Point::new(0.0, 0.0), Point::new(1.0, 0.0)];
        let s2 = BSpline::clamped_uniform(two.clone(), 3).unwrap();
        assert!(removals(&s2, &two, &[hit]).is_empty());
    }

    #[test]
    fn bad_parameters_name_themselves() {
        let m = map_with_block();
        let e = plan(
            &m,
            &PlanRequest {
                step: 0.0,
                ..PlanRequest::default()
            },
        )
        .unwrap_err();
        assert_eq!(e.to_string(), "step must be a number >= 0.001 m, got 0");
        let e = plan(
            &m,
            &PlanRequest {
                degree: 9,
                ..PlanRequest::default()
            },
        )
        .unwrap_err();
        assert_eq!(e.to_string(), "degree must be in 1..=7, got 9");
        let e = plan(
            &m,
            &PlanRequest {
                step: 80.0,
                ..PlanRequest::default()
            },
        )
        .unwrap_err();
        assert_eq!(
            e.to_string(),
            "step must not exceed the area's shorter side (60 m), got 80"
        );
        let e = plan(
            &m,
            &PlanRequest {
                samples: 3_000_000,
                ..PlanRequest::default()
            },
        )
        .unwrap_err();
        assert!(e.to_string().starts_with("samples must be at most"));
        let e = plan(
            &m,
            &PlanRequest {
                samples: 10,
                subarea_samples: usize::MAX,
                ..PlanRequest::default()
            },
        )
        .unwrap_err();
        assert!(e.to_string().starts_with("subarea_samples gives"), "{e}");
    }

    #[test]
    fn subarea_positions_lie_around_obstacles() {
        let m = map_with_block();
        let p = plan(
            &m,
            &PlanRequest {
                samples: 10,
                subarea_samples: 50,
                trace: true,
                ..PlanRequest::default()
            },
        )
        .unwrap();
        assert_eq!(p.stats.samples, 60);
        let t = p.trace.unwrap();
        assert_eq!(t.subareas.len(), 1);
        let sub = t.subareas[0];
        for (i, s) in t.samples.iter().enumerate().skip(10) {
            assert!(sub.contains(*s));
            assert_eq!(t.sample_origin[i], 0);
        }
        assert!(t.sample_origin[..10].iter().all(|&o| o == -1));
    }
}
