//! What a run did, step by step, for the page's animation and for teaching.
//!
//! Recorded only when [`crate::PlanRequest::trace`] is set, by the run's
//! [`crate::planner::recorder::Recorder`]; a run without it allocates none of this.

use crate::geometry::point::Point;
use crate::geometry::rect::Rect;
use crate::planner::sampling::SampleOrigin;
use serde::Serialize;

/// The stages of a run, in order.
#[derive(Clone, Debug, Default, PartialEq, Serialize)]
pub struct Trace {
    /// Every position drawn (Step 3), in draw order.
    pub samples: Vec<Point>,
    /// For each position, whether it is free (Step 4).
    pub free: Vec<bool>,
    /// For each position, where it was drawn (empty when no sub-area positions were drawn).
    pub sample_origin: Vec<SampleOrigin>,
    /// The sub-areas of §4 (Fig. 13), one per blocking obstacle.
    pub subareas: Vec<Rect>,
    /// The selected chain (Step 5) or the roadmap path, start and goal included.
    pub chain: Vec<Point>,
    /// Roadmap edges tested, certified mode.
    pub roadmap_edges: Vec<[Point; 2]>,
    /// The roadmap path after shortcutting, certified mode.
    pub shortcut: Vec<Point>,
    /// Each fit (Steps 6 to 8).
    pub fits: Vec<FitTrace>,
    /// The final curve as a polyline (empty when none was found).
    pub curve: Vec<Point>,
}

/// One fit of Step 6 and what Steps 7 and 8 did with it.
#[derive(Clone, Debug, Default, PartialEq, Serialize)]
pub struct FitTrace {
    /// The control polygon of this fit.
    pub control_points: Vec<Point>,
    /// Indices into `control_points` removed after this fit (Step 8).
    pub removed: Vec<usize>,
    /// Check points in collision (Step 7).
    pub hits: Vec<Point>,
    /// The fitted curve as a polyline.
    pub curve: Vec<Point>,
}
