//! What a run reports of its steps as they happen: a [`Recorder`] is passed into the run, and
//! the algorithm calls one method per event (positions drawn, chain selected, fit, hits,
//! pruned, roadmap edges, final curve) without asking whether anyone listens.
//!
//! [`NoTrace`] ignores every event (a run without `trace` builds nothing for it);
//! [`Trace`] keeps them, in the shape the page animates. Arguments that cost something to
//! build are passed as iterators, which only [`Trace`] consumes.

use crate::curve::bspline::BSpline;
use crate::geometry::point::Point;
use crate::geometry::rect::Rect;
use crate::planner::sampling::SampleOrigin;
use crate::planner::trace::{FitTrace, Trace};
use std::ops::Range;

/// Drawing polylines get this many points per span.
const DRAWING_POINTS_PER_SPAN: usize = 12;

/// Most points of a drawing polyline.
const MAX_DRAWING_POINTS: usize = 20_000;

/// The events of a run, in the paper's steps. Every method but [`Recorder::is_recording`]
/// does nothing unless implemented.
pub trait Recorder {
    /// Whether events are kept: the searches collect what only a trace needs (edges, tree
    /// targets) when they are.
    fn is_recording(&self) -> bool;

    /// §4 (Fig. 13): the positions `drawn` (indices into Step 3's positions) were drawn in
    /// `area`, the sub-area of map obstacle `obstacle`.
    fn subarea(&mut self, _obstacle: usize, _area: Rect, _drawn: Range<usize>) {}

    /// Steps 3 and 4: every position drawn, in draw order, and whether it is free.
    fn positions(&mut self, _drawn: &mut dyn Iterator<Item = (Point, bool)>) {}

    /// Step 5: the chain selected, or the path found, start and goal included.
    fn selected(&mut self, _chain: &[Point]) {}

    /// The roadmap's edges tested clear, or the trees' edges in growth order.
    fn roadmap(&mut self, _edges: &mut dyn Iterator<Item = [Point; 2]>) {}

    /// The path after shortcutting (certified mode).
    fn shortcut(&mut self, _path: &[Point]) {}

    /// Step 6: a curve fitted to `control`.
    fn fitted(&mut self, _spline: &BSpline, _control: &[Point]) {}

    /// Step 7: the last fit's check points in collision.
    fn hits(&mut self, _hits: &mut dyn Iterator<Item = Point>) {}

    /// Step 8: the indices of the last fit's control points removed.
    fn pruned(&mut self, _removed: &[usize]) {}

    /// Step 9: the curve the run returns.
    fn found(&mut self, _spline: &BSpline) {}

    /// What was recorded, taken out (`None` when nothing is kept).
    fn take(&mut self) -> Option<Trace> {
        None
    }
}

/// The recorder of a run without a trace: every event is dropped.
#[derive(Clone, Copy, Debug, Default)]
pub struct NoTrace;

impl Recorder for NoTrace {
    fn is_recording(&self) -> bool {
        false
    }
}

impl Recorder for Trace {
    fn is_recording(&self) -> bool {
        true
    }

    fn subarea(&mut self, obstacle: usize, area: Rect, drawn: Range<usize>) {
        self.sample_origin.resize(drawn.start, SampleOrigin::Area);
        self.sample_origin
            .resize(drawn.end, SampleOrigin::SubArea(obstacle));
        self.subareas.push(area);
    }

    fn positions(&mut self, drawn: &mut dyn Iterator<Item = (Point, bool)>) {
        (self.samples, self.free) = drawn.unzip();
        // Origins are kept only when some position came from a sub-area.
        if !self.sample_origin.is_empty() {
            self.sample_origin
                .resize(self.samples.len(), SampleOrigin::Area);
        }
    }

    fn selected(&mut self, chain: &[Point]) {
        self.chain = chain.to_vec();
    }

    fn roadmap(&mut self, edges: &mut dyn Iterator<Item = [Point; 2]>) {
        self.roadmap_edges = edges.collect();
    }

    fn shortcut(&mut self, path: &[Point]) {
        self.shortcut = path.to_vec();
    }

    fn fitted(&mut self, spline: &BSpline, control: &[Point]) {
        self.fits.push(FitTrace {
            control_points: control.to_vec(),
            removed: Vec::new(),
            hits: Vec::new(),
            curve: drawing_polyline(spline),
        });
    }

    fn hits(&mut self, hits: &mut dyn Iterator<Item = Point>) {
        if let Some(fit) = self.fits.last_mut() {
            fit.hits = hits.collect();
        }
    }

    fn pruned(&mut self, removed: &[usize]) {
        if let Some(fit) = self.fits.last_mut() {
            fit.removed = removed.to_vec();
        }
    }

    fn found(&mut self, spline: &BSpline) {
        self.curve = drawing_polyline(spline);
    }

    fn take(&mut self) -> Option<Trace> {
        Some(std::mem::take(self))
    }
}

/// A polyline for drawing a curve: [`DRAWING_POINTS_PER_SPAN`] points per span.
fn drawing_polyline(spline: &BSpline) -> Vec<Point> {
    let spans = spline.spans().count().max(1);
    spline.polyline((spans * DRAWING_POINTS_PER_SPAN).clamp(2, MAX_DRAWING_POINTS))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn hits_and_removals_belong_to_the_last_fit_and_no_trace_keeps_nothing() {
        let line = BSpline::clamped_uniform(vec![Point::ORIGIN, Point::new(3.0, 4.0)], 1).unwrap();
        let mut t = Trace::default();
        t.fitted(&line, line.control_points());
        t.fitted(&line, line.control_points());
        t.hits(&mut std::iter::once(Point::new(1.0, 1.0)));
        t.pruned(&[1]);
        assert!(t.fits[0].hits.is_empty() && t.fits[0].removed.is_empty());
        assert_eq!(
            (t.fits[1].hits.len(), &t.fits[1].removed[..]),
            (1, &[1][..])
        );
        t.subarea(4, Rect::from_origin_size(0.0, 0.0, 1.0, 1.0), 2..3);
        t.positions(&mut [(Point::ORIGIN, true); 5].into_iter());
        use SampleOrigin::{Area, SubArea};
        assert_eq!(t.sample_origin, [Area, Area, SubArea(4), Area, Area]);
        assert!(t.take().is_some() && NoTrace.take().is_none());
    }
}
