//! The certified method (the default mode), Steps 5 to 9 past the paper: the roadmap search
//! ([`search`]: positions and obstacle corners, margins that give way, densification, the
//! walled-off proof), the flyable fit of its polygon ([`fit`]) or, where the polygon cannot
//! be filleted, the heading search ([`heading`]), else the report of where the vehicle cannot
//! turn and how fast it could ([`speed_report`]).

pub mod corners;
pub mod edges;
pub mod fit;
pub mod heading;
#[cfg(test)]
mod lattice;
pub mod parts;
pub mod reach;
pub mod roadmap;
pub mod search;
pub mod slower;
pub mod speed_report;
pub mod walled_off;

use crate::curve::bspline::spans_length;
use crate::geometry::point::Point;
use crate::planner::certified::corners::CornerIndices;
use crate::planner::certified::fit::FlyableFit;
use crate::planner::certified::fit::polyline::fit_polyline;
use crate::planner::certified::search::{DENSIFY_BUDGET, Found, Search, Unjoined};
use crate::planner::ending::{Counts, Curve, Ending, Inputs};
use crate::planner::outcome::Status;
use crate::planner::recorder::Recorder;
use crate::vehicle::profile::SpeedProfile;
use crate::world::collision::World;
use crate::world::map::Map;
pub use reach::{FLIGHT_SKIN, grid_reach};

/// The world the certified curve is proven in: the map's obstacles grown by [`FLIGHT_SKIN`],
/// unless that would swallow the start or the goal.
fn skin_world(map: &Map, world: &World) -> Option<World> {
    let w = world.grown(map.clearance + FLIGHT_SKIN);
    (w.point_free(map.start) && w.point_free(map.goal)).then_some(w)
}

/// The certified mode on the free positions of Steps 3 and 4: roadmap, shortcut, flyable fit,
/// with the corner indices kept by the [`crate::Planner`].
pub fn plan(
    inputs: Inputs,
    free: Vec<Point>,
    corner_indices: &CornerIndices,
    rec: &mut dyn Recorder,
) -> Ending {
    let (map, world, req) = (inputs.map, inputs.world, inputs.request);
    let skin = skin_world(map, world);
    let proof_world = skin.as_ref().unwrap_or(world);
    let search = Search {
        map,
        world,
        proof_world,
        free: &free,
        corner_indices,
        degree: req.degree,
        neighbours: req.neighbours,
        margin: req.margin,
        kappa_max: req.vehicle.curvature_bound(),
        kappa_top: req.vehicle.top_curvature(),
        step: req.step,
        seed: req.seed,
        record: rec.is_recording(),
    };
    let found = match search.run() {
        Ok(found) => quicker_of(found, &search, inputs),
        Err(Unjoined::Apart) => {
            return Ending::no_path(
                "the goal is walled off from the start: no gap anywhere joins the free \
                 space around them (a flood fill of the free area)",
                Counts::default(),
            );
        }
        Err(Unjoined::Exhausted) => {
            return Ending::no_path(
                format!(
                    "no chain of clear straight moves joins start and goal, even through every \
                     obstacle corner and after {DENSIFY_BUDGET} more positions: the goal is \
                     walled off from the start"
                ),
                Counts::default(),
            );
        }
    };
    let mut counts = Counts {
        selected: found.path.len().saturating_sub(2),
        margin_used: found.margin,
        roadmap_edges: found.edges_tested,
        roadmap_nodes: found.nodes,
        heading_expansions: found.heading_expansions,
        densify_rounds: found.densify_rounds,
        removed: found.path.len() - found.short.len(),
        ..Counts::default()
    };
    rec.roadmap(&mut found.edges.iter().copied());
    rec.selected(&found.path);
    rec.shortcut(&found.short);
    if req.degree < 2 {
        // A polyline has corners, so no curvature bound holds: the clear polygon's fit.
        let fit = fit_polyline(&found.short).expect("points finite");
        counts.positions_used = found.short.len();
        counts.sharp_corners = fit.sharp_corners;
        rec.fitted(&fit.spline, fit.spline.control_points());
        return Ending::found(Curve::unchecked(fit.spline), counts);
    }
    match found.fit {
        Ok(fit) => {
            counts.iterations = 1 + fit.repairs;
            counts.positions_used = fit.polygon.len();
            Ending::found(flown(fit, rec), counts)
        }
        Err(tight) if search.kappa_top > search.kappa_max => {
            // A vehicle that may slow already had every radius down to its least tried
            // (`slower`): no speed would help, and none is searched for.
            counts.positions_used = found.short.len();
            counts.tight_at = Some(tight.at);
            Ending {
                status: Status::NotFlyable,
                curve: None,
                reason: Some(format!(
                    "no curve found with turns of at least {:.1} m radius (the least this \
                     vehicle is planned to fly): near [{:.1}, {:.1}] {}; move the start or the \
                     goal into the open",
                    1.0 / search.kappa_top,
                    tight.at.x,
                    tight.at.y,
                    tight.what.describe()
                )),
                counts,
            }
        }
        Err(tight) => {
            let report = speed_report::too_tight(req, &found.short, tight, &search);
            counts.positions_used = report.positions_used;
            counts.tight_at = Some(report.tight_at);
            let curve = report.slower.map(|(speed, fit)| {
                counts.flyable_speed = Some(speed);
                flown(fit, rec)
            });
            Ending {
                status: Status::NotFlyable,
                curve,
                reason: Some(report.reason),
                counts,
            }
        }
    }
}

/// A found curve this many times longer than the straight line from start to goal may be a
/// detour round a block that a vehicle able to slow would cut short: the shortest path is
/// then fitted too and the quicker flight kept.
pub const DETOUR_RATIO: f64 = 2.0;

/// `found`, or for a vehicle that may slow, the shortest path's curve ([`Search::shortest_slowed`])
/// where `found` is a detour ([`DETOUR_RATIO`]) and the shortest path's flight is quicker.
fn quicker_of(found: Found, search: &Search, inputs: Inputs) -> Found {
    let Ok(fit) = &found.fit else {
        return found;
    };
    let (map, req) = (inputs.map, inputs.request);
    let straight = map.start.distance(map.goal);
    let time = |f: &FlyableFit| {
        let (a, b) = req.profile_ends();
        SpeedProfile::of_pieces(&f.spans, req.vehicle.speed_limits(), a, b)
            .map_or(f64::INFINITY, |p| p.duration())
    };
    if spans_length(&fit.spans) <= DETOUR_RATIO * straight {
        return found;
    }
    match search.shortest_slowed() {
        Some(mut short) if short.fit.as_ref().is_ok_and(|s| time(s) < time(fit)) => {
            short.edges_tested += found.edges_tested;
            short.nodes = short.nodes.max(found.nodes);
            short.heading_expansions += found.heading_expansions;
            short
        }
        _ => found,
    }
}

/// The curve of a flyable fit, proven clear in the search's proof world (the map's world, or
/// grown from it by [`FLIGHT_SKIN`]).
fn flown(fit: FlyableFit, rec: &mut dyn Recorder) -> Curve {
    rec.fitted(&fit.spline, fit.spline.control_points());
    Curve {
        spline: fit.spline,
        proven_clear: Some(fit.spans),
        points_checked: false,
    }
}
