//! The certified mode's Steps 5 to 8: a shortest path over a roadmap of the free positions,
//! shortened, then a curve fitted so that it is clear everywhere ([`super::certify`]).

use super::Run;
use crate::geometry::point::Point;
use crate::planner::certify::fit_certified;
use crate::planner::neighbours::PointGrid;
use crate::planner::outcome::{Plan, PlanError, Status};
use crate::planner::roadmap::{RoadmapSearch, shortcut, shortest_path};
use crate::planner::trace::FitTrace;
use crate::world::check::check_at_spacing;
use crate::world::collision::World;

impl Run<'_> {
    /// The certified mode: roadmap, shortcut, certified fit.
    pub(super) fn certified(mut self, free: Vec<Point>) -> Result<Plan, PlanError> {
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
        let control = spline.control_points().to_vec();
        self.record_fit(&spline, &control, Vec::new(), Vec::new());
        Ok(self.finish(Status::Found, Some(spline), None))
    }

    /// Lazy A* over the roadmap of start, goal and `free` (positions free in `world`).
    fn roadmap_path(
        &self,
        world: &World,
        free: Vec<Point>,
    ) -> (Vec<Point>, PointGrid, RoadmapSearch) {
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
}
