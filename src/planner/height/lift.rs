//! Lifting a horizontal curve over the buildings it crosses: where the flown volume (the
//! curve's boxes grown by the margin) meets a building flown over, the height profile must
//! be at least its roof plus the roof clearance; the profile is designed to that, proven to
//! keep it, and the speed profile is capped by its climb, descent and bends.

use super::spline::{HEIGHT_DEGREE, HeightBounds, HeightSpline};
use crate::curve::bezier::{BezierSpan, split};
use crate::curve::pieces::bezier_length;
use crate::geometry::point::Point;
use crate::geometry::rect::Rect;
use crate::vehicle::profile::{
    Cap, DEFAULT_CAP_ACCURACY, SpeedLimits, SpeedProfile, Stretch, curvature_stretches,
};
use crate::vehicle::vertical::VerticalLimits;

/// The longest control polygon of a leaf of the horizontal curve, metres: its box is then at
/// most this wide, so a building beside the path is not taken for one under it.
pub const LEAF_LENGTH: f64 = 2.0;

/// Most leaves a Bézier piece is cut into.
const MAX_LEAVES_PER_PIECE: usize = 4096;

/// Most spans of a height profile (a 20 km path at 1 m spans).
pub const MAX_HEIGHT_SPANS: usize = 20_000;

/// The shortest height span, metres.
const MIN_HEIGHT_SPACING: f64 = 1.0;

/// Relative slack on every arc length read off the quadrature (its error is far below).
const ARC_SLACK: f64 = 1e-9;

/// A building the path may fly over: its footprint grown by the horizontal margin, and the
/// least height above it (roof plus roof clearance).
#[derive(Clone, Copy, Debug)]
pub struct Roof {
    /// The footprint grown by the margin.
    pub rect: Rect,
    /// Its height, metres.
    pub height: f64,
    /// The least height the profile keeps over it, metres.
    pub level: f64,
    /// Its index in the map's obstacles.
    pub index: usize,
}

/// A short part of the horizontal curve: a box that holds it (its control points') and the
/// arc lengths it lies between (chords below, control polygons above: both proven).
#[derive(Clone, Copy, Debug)]
pub struct Leaf {
    /// The box of its control points.
    pub bbox: Rect,
    /// A lower bound of the arc length where it starts.
    pub s_lo: f64,
    /// An upper bound of the arc length where it ends.
    pub s_hi: f64,
}

/// Where the profile must be high: over `[s_lo, s_hi]`, at least `level`.
#[derive(Clone, Copy, Debug)]
pub struct Need {
    /// Arc length from, metres.
    pub s_lo: f64,
    /// Arc length to, metres.
    pub s_hi: f64,
    /// The roof it is over (an index into the roofs).
    pub roof: usize,
}

/// The leaves of the curve of Bézier pieces `spans`, each piece cut evenly into parts of at
/// most [`LEAF_LENGTH`] of control polygon; also the curve's length (the profile's).
pub fn leaves(spans: &[BezierSpan]) -> (Vec<Leaf>, f64) {
    let total: f64 = spans.iter().map(|b| bezier_length(b)).sum();
    let slack = ARC_SLACK * (1.0 + total);
    let mut out = Vec::new();
    let mut start = 0.0;
    for piece in spans {
        let len = bezier_length(piece);
        let n = ((polygon(piece) / LEAF_LENGTH).ceil() as usize).clamp(1, MAX_LEAVES_PER_PIECE);
        let (mut rest, mut chords, mut polys) = (*piece, 0.0, 0.0);
        for i in 0..n {
            let part = if i + 1 == n {
                rest
            } else {
                let (left, right) = split(&rest, 1.0 / (n - i) as f64);
                rest = right;
                left
            };
            let s_lo = (start + chords - slack).max(0.0);
            chords += part[0].distance(part[part.len() - 1]);
            polys += polygon(&part);
            let bbox = Rect::bounding(&part).expect("a piece has points");
            out.push(Leaf {
                bbox,
                s_lo,
                s_hi: (start + polys).min(start + len) + slack,
            });
        }
        start += len;
    }
    (out, total)
}

fn polygon(p: &[Point]) -> f64 {
    p.windows(2).map(|w| w[0].distance(w[1])).sum()
}

/// Every place a leaf's box meets a roof's grown footprint.
pub fn needs(leaves: &[Leaf], roofs: &[Roof]) -> Vec<Need> {
    let Some(all) = leaves.iter().map(|l| l.bbox).reduce(union) else {
        return Vec::new();
    };
    let near: Vec<usize> = (0..roofs.len())
        .filter(|&r| roofs[r].rect.intersection(all).is_some())
        .collect();
    let mut out = Vec::new();
    for l in leaves {
        for &r in &near {
            if roofs[r].rect.intersection(l.bbox).is_some() {
                out.push(Need {
                    s_lo: l.s_lo,
                    s_hi: l.s_hi,
                    roof: r,
                });
            }
        }
    }
    out
}

fn union(a: Rect, b: Rect) -> Rect {
    Rect {
        x0: a.x0.min(b.x0),
        y0: a.y0.min(b.y0),
        x1: a.x1.max(b.x1),
        y1: a.y1.max(b.y1),
    }
}

/// How a height profile is laid out: its span length and the slopes it climbs and descends.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Layout {
    /// Span length, metres.
    pub spacing: f64,
    /// Climb slope `dh/ds` before a roof.
    pub up: f64,
    /// Descent slope `-dh/ds` after it.
    pub down: f64,
}

/// The layouts tried: slopes at the vertical rates' share of cruise (at most what leaves half
/// the vertical acceleration to the bends), and spans long enough that the bends they make
/// keep the rest at cruise speed; then gentler and longer ones.
pub fn layouts(v: &VerticalLimits, s: &SpeedLimits, length: f64) -> Vec<Layout> {
    let steepest = v.max_vertical_accel / (2.0 * s.max_accel);
    let mut out = Vec::new();
    for share in [1.0, 0.5] {
        let up = share * (v.max_climb_rate / s.max_speed).min(steepest);
        let down = share * (v.max_descent_rate / s.max_speed).min(steepest);
        let g = up.max(down);
        let bend = (v.max_vertical_accel - g * s.max_accel) / (s.max_speed * s.max_speed);
        for stretch in [0.5, 1.0] {
            let spacing = (stretch * 2.0 * g / bend)
                .max(MIN_HEIGHT_SPACING)
                .max(length / MAX_HEIGHT_SPANS as f64);
            out.push(Layout { spacing, up, down });
        }
    }
    out
}

/// The profile over a curve `length` long that starts and ends at `cruise`, keeps at least
/// each need's level over its arc lengths (every control value whose span meets them is at
/// the level), and ramps there and back at the layout's slopes; else the roofs whose ramps
/// reach an end (the path cannot start or end over a roof, nor climb to it in time).
pub fn design(
    length: f64,
    cruise: f64,
    needs: &[Need],
    roofs: &[Roof],
    layout: Layout,
) -> Result<HeightSpline, Vec<usize>> {
    let spans = ((length / layout.spacing).ceil() as usize).clamp(1, MAX_HEIGHT_SPANS);
    let n = spans + HEIGHT_DEGREE;
    let probe = HeightSpline::uniform(length, spans, vec![cruise; n]);
    let (t, g) = (probe.knots(), probe.greville());
    let mut c = vec![cruise; n];
    let mut blamed = Vec::new();
    for need in needs {
        let level = roofs[need.roof].level;
        // Control value i acts on [t_i, t_(i+k+1)].
        let first = (0..n)
            .find(|&i| t[i + HEIGHT_DEGREE + 1] >= need.s_lo)
            .unwrap_or(n - 1);
        let last = (first..n)
            .rev()
            .find(|&i| t[i] <= need.s_hi)
            .unwrap_or(first);
        let at_start = level - layout.up * (g[first] - g[0]);
        let at_end = level - layout.down * (g[n - 1] - g[last]);
        if at_start > cruise || at_end > cruise {
            blamed.push(need.roof);
        }
        for ci in &mut c[first..=last] {
            *ci = ci.max(level);
        }
    }
    if !blamed.is_empty() {
        blamed.sort_unstable();
        blamed.dedup();
        return Err(blamed);
    }
    // Ramps: up before each high stretch, down after (two sweeps keep every slope).
    for i in (0..n - 1).rev() {
        c[i] = c[i].max(c[i + 1] - layout.up * (g[i + 1] - g[i]));
    }
    for i in 1..n {
        c[i] = c[i].max(c[i - 1] - layout.down * (g[i] - g[i - 1]));
    }
    Ok(HeightSpline::uniform(length, spans, c))
}

/// The proof that `h` keeps every roof's level wherever the flown volume meets it: the
/// least margin above the roofs (`h` less the roof's height) proven, or the first need it
/// fails.
pub fn certify(h: &HeightSpline, needs: &[Need], roofs: &[Roof]) -> Result<Option<f64>, Need> {
    let mut least: Option<f64> = None;
    for need in needs {
        let roof = &roofs[need.roof];
        let lo = h.bounds(need.s_lo, need.s_hi).lo;
        if lo < roof.level {
            return Err(*need);
        }
        least = Some(least.map_or(lo - roof.height, |m: f64| m.min(lo - roof.height)));
    }
    Ok(least)
}

/// The vertical rates and acceleration a profile is proven to keep (upper bounds).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct VerticalProof {
    /// Most climb rate, m/s.
    pub climb: f64,
    /// Most descent rate, m/s.
    pub descent: f64,
    /// Most vertical acceleration, m/s².
    pub accel: f64,
}

/// The speed profile along the curve of `spans` flying the height profile `h`: each
/// curvature stretch is cut at `h`'s knots, and capped by the curvature and by `h`'s
/// proven slopes and bend there (the speed along the 3D path at most cruise, the climb and
/// descent rates, the vertical acceleration); `None` where a slope leaves no vertical
/// acceleration for the bends, or the speed cannot be kept.
pub fn profile_3d(
    spans: &[BezierSpan],
    h: &HeightSpline,
    limits: SpeedLimits,
    v: &VerticalLimits,
    ends: (Option<f64>, Option<f64>),
) -> Option<(SpeedProfile, VerticalProof)> {
    let flat = curvature_stretches(spans, &limits, DEFAULT_CAP_ACCURACY);
    let slack = ARC_SLACK * (1.0 + h.length());
    let knots = h.knots();
    let (mut stretches, mut caps) = (Vec::new(), Vec::new());
    let mut proof = VerticalProof::default();
    let mut k = 0;
    for st in flat {
        let mut s0 = st.s0;
        while s0 < st.s1 {
            while k < knots.len() && knots[k] <= s0 {
                k += 1;
            }
            let s1 = knots.get(k).map_or(st.s1, |&t| t.min(st.s1));
            let b = h.bounds(s0 - slack, s1 + slack);
            let (cap, why) = vertical_cap(&b, v, &limits, limits.cap(st.kappa))?;
            let (up, down) = (b.slope_hi.max(0.0), (-b.slope_lo).max(0.0));
            proof.climb = proof.climb.max(up * cap);
            proof.descent = proof.descent.max(down * cap);
            proof.accel = proof
                .accel
                .max(b.bend * cap * cap + up.max(down) * limits.max_accel);
            stretches.push(Stretch {
                s0,
                s1,
                kappa: st.kappa,
            });
            caps.push((cap, why));
            s0 = s1;
        }
    }
    let p = SpeedProfile::with_caps(stretches, caps, limits, ends.0, ends.1, &[]).ok()?;
    Some((p, proof))
}

/// The least of the curvature's cap and those of the height profile's bounds `b`.
fn vertical_cap(
    b: &HeightBounds,
    v: &VerticalLimits,
    limits: &SpeedLimits,
    curvature: (f64, Cap),
) -> Option<(f64, Cap)> {
    let (up, down) = (b.slope_hi.max(0.0), (-b.slope_lo).max(0.0));
    let g = up.max(down);
    let spare = v.max_vertical_accel - g * limits.max_accel;
    if spare <= 0.0 {
        return None;
    }
    let mut best = curvature;
    let mut keep = |c: f64, why: Cap| {
        if c < best.0 {
            best = (c, why);
        }
    };
    // The speed along the 3D path is at most cruise.
    keep(limits.max_speed / (1.0 + g * g).sqrt(), Cap::Cruise);
    if up > 0.0 {
        keep(v.max_climb_rate / up, Cap::Climb);
    }
    if down > 0.0 {
        keep(v.max_descent_rate / down, Cap::Descent);
    }
    if b.bend > 0.0 {
        keep((spare / b.bend).sqrt(), Cap::VerticalAccel);
    }
    Some(best)
}
