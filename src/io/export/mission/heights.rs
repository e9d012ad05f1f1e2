//! A mission over buildings (issue 28): its waypoints carry the plan's height profile `h(s)`
//! as altitudes relative to home, and every leg is checked above the roofs it passes over.
//!
//! An autopilot flies a straight line between two waypoints with its altitude linear along it
//! (PX4 and ArduPilot both do) and strays from that line by at most the mission's corner cut.
//! So each leg is checked against each building flown over, its footprint grown by the map's
//! clearance and that stray: the leg's altitude is linear, so its least value over the stretch
//! inside the grown footprint is at an end of that stretch, and where it is below the roof
//! plus the roof clearance both waypoints of the leg are raised to that level. The check reads
//! only the map, the waypoints and their altitudes, never the plan's proof, so a height profile
//! given by hand gets the same guarantee.
//!
//! Waypoints are added first where `h(s)` strays from the straight climb between two of them
//! by more than [`VERTICAL_TOLERANCE`], so the mission climbs where the plan does and raising
//! is the exception (a ramp's crest between two waypoints).

use super::speeds::{FINE_SPEED_STEP, LegSpeeds, arc_lengths_at, rounded_down};
use crate::curve::bspline::{BSpline, CurvePoint};
use crate::geometry::point::Point;
use crate::io::export::ExportError;
use crate::planner::height::{HeightPlan, HeightSpline};
use crate::vehicle::vertical::VerticalLimits;
use crate::world::map::Map;
use serde::Deserialize;

/// How far the straight climb between two waypoints may stray from `h(s)` before a waypoint
/// is added between them, metres.
pub const VERTICAL_TOLERANCE: f64 = 0.5;

/// Probes of `h(s)` per leg when checking [`VERTICAL_TOLERANCE`].
const VERTICAL_PROBES: usize = 16;

/// Deepest bisection of a leg for the vertical tolerance.
const MAX_VERTICAL_DEPTH: u32 = 10;

/// How much farther than the map's clearance and the turn's stray a leg keeps the roof
/// clearance past a roof's edge, metres: the certified planner's default margin, which its
/// height profile already keeps (a position error of the autopilot is not in the stray).
pub const ROOF_EDGE_MARGIN: f64 = crate::planner::request::DEFAULT_MARGIN;

/// How far a height profile's length may differ from the curve's, relative (both are
/// quadratures of the same arc length).
const LENGTH_TOLERANCE: f64 = 1e-3;

/// A plan's climb over buildings, as a mission flies it.
#[derive(Clone, Debug, PartialEq)]
pub struct Climb {
    /// `h(s)` along the curve's arc length, metres above the ground at the start (maps carry
    /// no ground elevation, so that is above home).
    pub profile: HeightSpline,
    /// The obstacles the plan flies over (indices into the map's): they are left out of the
    /// geofence and each leg is kept above them.
    pub overflown: Vec<usize>,
}

impl From<&HeightPlan> for Climb {
    fn from(h: &HeightPlan) -> Climb {
        Climb {
            profile: h.spline.clone(),
            overflown: h.overflown.clone(),
        }
    }
}

/// A plan's `height` as its JSON has it (the page and Python pass it back); fields other
/// than the profile and the buildings flown over are ignored.
#[derive(Deserialize)]
pub struct ClimbInput {
    spline: ProfileParts,
    overflown: Vec<usize>,
}

#[derive(Deserialize)]
struct ProfileParts {
    degree: usize,
    knots: Vec<f64>,
    control_values: Vec<f64>,
}

impl ClimbInput {
    /// The climb, its profile checked ([`HeightSpline::from_parts`]).
    pub fn climb(self) -> Result<Climb, String> {
        let p = self.spline;
        Ok(Climb {
            profile: HeightSpline::from_parts(p.degree, p.knots, p.control_values)
                .map_err(|e| format!("height: {e}"))?,
            overflown: self.overflown,
        })
    }
}

fn bad(message: String) -> ExportError {
    ExportError::BadOption {
        option: "height:",
        message,
    }
}

impl Climb {
    /// Checks the climb against the map, the curve and the vehicle: every building flown over
    /// exists, has a height and fits under the band's ceiling with the roof clearance; the
    /// profile covers the curve's length and stays within `[0, ceiling]`.
    pub fn check(
        &self,
        map: &Map,
        spline: &BSpline,
        v: &VerticalLimits,
    ) -> Result<(), ExportError> {
        for &i in &self.overflown {
            let o = map.obstacles.get(i).ok_or_else(|| {
                bad(format!(
                    "flies over obstacle {i}, but the map has {} obstacles",
                    map.obstacles.len()
                ))
            })?;
            let h = o.height.ok_or_else(|| {
                bad(format!(
                    "flies over obstacle {i}, which has no height (taller than any flight)"
                ))
            })?;
            if h + v.roof_clearance > v.max_altitude {
                return Err(bad(format!(
                    "flies over obstacle {i}, {h} m tall, but its roof plus the {} m roof \
                     clearance is above the {} m ceiling",
                    v.roof_clearance, v.max_altitude
                )));
            }
        }
        let (length, curve) = (self.profile.length(), spline.length());
        if (length - curve).abs() > LENGTH_TOLERANCE * curve.max(1.0) {
            return Err(bad(format!(
                "the height profile covers {length:.3} m, but the curve is {curve:.3} m long: \
                 it belongs to another plan"
            )));
        }
        // The least and largest control values: the profile's own proven bounds over all of it.
        let b = self.profile.bounds(0.0, length);
        let (lo, hi) = (b.lo, b.hi);
        if lo < 0.0 || hi > v.max_altitude {
            return Err(bad(format!(
                "the height profile goes from {lo:.2} to {hi:.2} m, outside the band's [0, {}] m",
                v.max_altitude
            )));
        }
        Ok(())
    }
}

/// `wps` with waypoints added on the curve wherever `h(s)` strays from the straight climb
/// between two consecutive ones by more than [`VERTICAL_TOLERANCE`].
pub fn refine(spline: &BSpline, wps: &[CurvePoint], profile: &HeightSpline) -> Vec<CurvePoint> {
    let arcs = arc_lengths_at(spline, wps);
    let mut out = vec![wps[0]];
    for i in 1..wps.len() {
        let a = (wps[i - 1], arcs[i - 1]);
        let b = (wps[i], arcs[i]);
        split(spline, profile, a, b, 0, &mut out);
    }
    out
}

/// Pushes `b` after the waypoints bisecting the leg from `a` (each a curve point and its arc
/// length) while the leg strays from the profile.
fn split(
    spline: &BSpline,
    h: &HeightSpline,
    a: (CurvePoint, f64),
    b: (CurvePoint, f64),
    depth: u32,
    out: &mut Vec<CurvePoint>,
) {
    let (ha, hb) = (h.eval(a.1), h.eval(b.1));
    let strays = (1..VERTICAL_PROBES).any(|k| {
        let u = k as f64 / VERTICAL_PROBES as f64;
        let s = a.1 + u * (b.1 - a.1);
        (h.eval(s) - (ha + u * (hb - ha))).abs() > VERTICAL_TOLERANCE
    });
    if strays && depth < MAX_VERTICAL_DEPTH {
        let t = 0.5 * (a.0.t + b.0.t);
        let m = CurvePoint {
            t,
            point: spline.eval(t),
        };
        let s = arc_lengths_at(spline, &[m])[0];
        split(spline, h, a, (m, s), depth + 1, out);
        split(spline, h, (m, s), b, depth + 1, out);
    } else {
        out.push(b.0);
    }
}

/// The altitude of each waypoint of `path` (at arc lengths `arcs` along the curve): `h(s)`
/// there, raised where a leg would pass lower than roof + roof clearance over a building flown
/// over, its footprint grown by `grow` metres (the map's clearance, the mission's stray and
/// [`ROOF_EDGE_MARGIN`]).
pub fn altitudes(
    map: &Map,
    path: &[Point],
    arcs: &[f64],
    climb: &Climb,
    grow: f64,
    v: &VerticalLimits,
) -> Result<Vec<f64>, ExportError> {
    let mut alt: Vec<f64> = arcs.iter().map(|&s| climb.profile.eval(s)).collect();
    let roofs: Vec<_> = climb
        .overflown
        .iter()
        .filter_map(|&i| {
            let o = &map.obstacles[i];
            o.height
                .map(|h| (o.rect().inflate(grow), h + v.roof_clearance))
        })
        .collect();
    // Raising only lifts legs, so one pass leaves every leg checked above every roof.
    for i in 1..path.len() {
        for &(rect, level) in &roofs {
            let Some((t0, t1)) = rect.clip_segment(path[i - 1], path[i]) else {
                continue;
            };
            let at = |t: f64| alt[i - 1] + t * (alt[i] - alt[i - 1]);
            if at(t0).min(at(t1)) < level {
                alt[i - 1] = alt[i - 1].max(level);
                alt[i] = alt[i].max(level);
            }
        }
    }
    if let Some((i, &a)) = alt
        .iter()
        .enumerate()
        .find(|&(_, &a)| a > v.max_altitude + 1e-9)
    {
        return Err(bad(format!(
            "waypoint {i} would fly at {a:.2} m, above the {} m ceiling",
            v.max_altitude
        )));
    }
    Ok(alt)
}

/// Lowers each leg's commanded speed so that it climbs and descends within the vehicle's rates:
/// a leg of horizontal length `d` that climbs `Δa` is flown at most at `rate d / |Δa|` (read
/// as the horizontal speed, which bounds the vertical one whatever speed the autopilot means).
pub fn cap_for_climb(speeds: &mut LegSpeeds, path: &[Point], alt: &[f64], v: &VerticalLimits) {
    for i in 0..speeds.legs.len() {
        let (d, rise) = (path[i].distance(path[i + 1]), alt[i + 1] - alt[i]);
        let rate = if rise > 0.0 {
            v.max_climb_rate
        } else {
            v.max_descent_rate
        };
        let cap = rate * d / rise.abs();
        if rise == 0.0 || cap >= speeds.legs[i] {
            continue;
        }
        if cap < FINE_SPEED_STEP {
            if !speeds.below_step.contains(&i) {
                speeds.below_step.push(i);
            }
            speeds.legs[i] = FINE_SPEED_STEP;
        } else {
            speeds.legs[i] = rounded_down(cap);
        }
    }
    speeds.below_step.sort_unstable();
}
