//! A curve's stretches with proven curvature bounds, and the profile of a curve given by its
//! Bézier pieces: the input of [`SpeedProfile::new`] read off the curve.

use super::{DEFAULT_CAP_ACCURACY, ProfileError, SpeedLimits, SpeedProfile, Stretch};
use crate::curve::bezier::{BezierSpan, split};
use crate::curve::curvature::{bound, curvature_at};
use crate::curve::pieces::bezier_length;
use crate::geometry::point::{Point, Vec2};

/// Deepest halving of one Bézier piece into stretches (a cusp's bound never tightens).
const MAX_STRETCH_DEPTH: u32 = 10;

/// Most stretches a curve is cut into: a curve of many pieces halves each less deeply (its
/// bounds, still proven, are looser there and its profile a little slower), so that a
/// wiggly curve of thousands of pieces keeps its profile, and the plan's JSON, small.
pub const STRETCH_BUDGET: usize = 65_536;

/// The deepest halving of each of `pieces` pieces within [`STRETCH_BUDGET`].
fn depth_for(pieces: usize) -> u32 {
    let per_piece = STRETCH_BUDGET / pieces.max(1);
    per_piece.max(1).ilog2().min(MAX_STRETCH_DEPTH)
}

/// Relative inflation of every proven curvature bound: the bound's own rounding (a few
/// ulps of each Bernstein coefficient) must not make it a hair below the true curvature.
const BOUND_ROUNDING: f64 = 1e-12;

/// Turns between two straight pieces below this (radians) are no corner.
const STRAIGHT_TURN: f64 = 1e-9;

impl SpeedProfile {
    /// The profile of the curve whose Bézier pieces are `pieces` (in order), stretches cut
    /// at [`DEFAULT_CAP_ACCURACY`]; where two pieces meet at an angle (a polyline's vertex)
    /// the vehicle stops to turn.
    pub fn of_pieces(
        pieces: &[BezierSpan],
        limits: SpeedLimits,
        start_speed: Option<f64>,
        end_speed: Option<f64>,
    ) -> Result<SpeedProfile, ProfileError> {
        let stretches = curvature_stretches(pieces, &limits, DEFAULT_CAP_ACCURACY);
        let mut corners = Vec::new();
        let mut s = 0.0;
        for w in pieces.windows(2) {
            s += bezier_length(&w[0]);
            let (a, b) = (end_tangent(&w[0], true), end_tangent(&w[1], false));
            let turned =
                a.cross(b).abs() > STRAIGHT_TURN * a.length() * b.length() || a.dot(b) < 0.0;
            if turned && a.length() > 0.0 && b.length() > 0.0 {
                corners.push(s);
            }
        }
        SpeedProfile::new(stretches, limits, start_speed, end_speed, &corners)
    }
}

/// The direction a piece leaves its start (`at_end` false) or reaches its end, from its first
/// or last distinct pair of control points.
fn end_tangent(piece: &[Point], at_end: bool) -> Vec2 {
    let n = piece.len();
    let pairs: Box<dyn Iterator<Item = (usize, usize)>> = if at_end {
        Box::new((0..n - 1).rev().map(|i| (i, n - 1)))
    } else {
        Box::new((1..n).map(|i| (0, i)))
    };
    for (i, j) in pairs {
        let d = piece[j] - piece[i];
        if d.length() > 0.0 {
            return d;
        }
    }
    piece[n - 1] - piece[0]
}

/// The stretches of a curve given by its Bézier pieces, each with a proven bound of `|κ|`:
/// every piece is halved (de Casteljau) until the cap its bound gives is cruise, or within
/// `accuracy` of the cap of the curvature evaluated at its ends and middle, or the depth
/// limit is reached (the bound stays, a cusp's infinite): at most [`STRETCH_BUDGET`] in all.
pub fn curvature_stretches(
    pieces: &[BezierSpan],
    limits: &SpeedLimits,
    accuracy: f64,
) -> Vec<Stretch> {
    let mut out = Vec::with_capacity(pieces.len());
    let mut s = 0.0;
    let cruise = limits.cruise_curvature();
    let depth = Depth {
        now: 0,
        most: depth_for(pieces.len()),
    };
    for piece in pieces {
        halve(
            piece,
            piece,
            (0.0, 1.0),
            limits,
            cruise,
            accuracy,
            depth,
            &mut s,
            &mut out,
        );
    }
    out
}

/// How deep a halving is, and how deep it may go.
#[derive(Clone, Copy)]
struct Depth {
    now: u32,
    most: u32,
}

impl Depth {
    fn deeper(self) -> Depth {
        Depth {
            now: self.now + 1,
            ..self
        }
    }
}

#[allow(clippy::too_many_arguments)]
fn halve(
    whole: &[Point],
    part: &[Point],
    (u0, u1): (f64, f64),
    limits: &SpeedLimits,
    cruise: f64,
    accuracy: f64,
    depth: Depth,
    s: &mut f64,
    out: &mut Vec<Stretch>,
) {
    let kappa = if part.len() < 3 {
        0.0
    } else {
        bound(part) * (1.0 + BOUND_ROUNDING)
    };
    let leaf = kappa <= cruise || depth.now >= depth.most || {
        let seen = [u0, 0.5 * (u0 + u1), u1]
            .iter()
            .map(|&u| curvature_at(whole, u).abs())
            .fold(f64::INFINITY, f64::min);
        // Accurate enough, and (as a proof would) not below the least speed while halving
        // can still lower the bound.
        let cap = limits.cap(kappa).0;
        seen.is_finite() && cap * (1.0 + accuracy) >= limits.cap(seen).0 && cap >= limits.min_speed
    };
    if leaf {
        let len = bezier_length(part);
        out.push(Stretch {
            s0: *s,
            s1: *s + len,
            kappa,
        });
        *s += len;
        return;
    }
    let (left, right) = split(part, 0.5);
    let mid = 0.5 * (u0 + u1);
    halve(
        whole,
        &left,
        (u0, mid),
        limits,
        cruise,
        accuracy,
        depth.deeper(),
        s,
        out,
    );
    halve(
        whole,
        &right,
        (mid, u1),
        limits,
        cruise,
        accuracy,
        depth.deeper(),
        s,
        out,
    );
}
