//! The time-optimal speed along a fixed curve: the fastest `v(s)` that keeps every limit of
//! the vehicle everywhere, proven from curvature bounds, not read off samples.
//!
//! The limits along the arc length `s` of a curve of curvature `κ(s)`:
//!
//! ```text
//! v(s) <= v_max                      cruise speed
//! |κ(s)| v(s)   <= u_max             turn rate, eq. (10)'s |u|
//! |κ(s)| v(s)²  <= a_lat             lateral (centripetal) acceleration
//! |dv/dt| = |v dv/ds| <= a_max       longitudinal acceleration and braking
//! v(s) >= v_min                      stall margin (0 for a multirotor)
//! ```
//!
//! The curve is cut into stretches, each with a proven upper bound `κ̄` of `|κ|` over it
//! (Bernstein bounds of the Bézier pieces, subdivided where the bound is loose:
//! [`curvature_stretches`]), so `c = min(v_max, u_max / κ̄, sqrt(a_lat / κ̄))` caps the
//! speed on the whole stretch. Time-optimal path parametrisation (Bobrow, Dubowsky and
//! Gibson 1985) then reduces to two passes over the stretch ends on `b = v²`: forward from
//! the start speed, `b_(i+1) <= b_i + 2 a_max Δs`, and backward from the end speed. Between
//! two ends the speed is the least of the cap, the ramp up from the left end and the ramp down
//! to the right one; each phase has a constant acceleration (`+a_max`, 0 or `-a_max`), so
//! times, speeds and positions are closed forms ([`SpeedProfile::state_at_time`]).
//!
//! The profile is the largest of all that keep the caps (the pointwise largest of two feasible
//! profiles is feasible), so no speed law under the same proven bounds is quicker; against the
//! exact curvature it loses only where the bound is above it, which the subdivision keeps
//! within [`DEFAULT_CAP_ACCURACY`] of the cap.

use serde::Serialize;
use std::fmt;

pub mod stretches;
pub use stretches::curvature_stretches;

/// Relative accuracy of each stretch's speed cap: a stretch is halved until the cap its proven
/// bound gives is within this share of the cap of the curvature evaluated on it.
pub const DEFAULT_CAP_ACCURACY: f64 = 0.005;

/// Speeds this close (m/s) count as equal when a phase is merged or a cap compared.
const SPEED_EPS: f64 = 1e-12;

/// The limits a speed profile keeps (see the module's table).
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct SpeedLimits {
    /// Cruise speed `v_max`, m/s (> 0).
    pub max_speed: f64,
    /// Least speed `v_min`, m/s (0 for a vehicle that may hover; at most `max_speed`).
    pub min_speed: f64,
    /// Longitudinal acceleration and braking limit `a_max`, m/s² (> 0).
    pub max_accel: f64,
    /// Lateral acceleration limit `a_lat`, m/s² (> 0).
    pub max_lateral_accel: f64,
    /// Turn-rate limit `u_max`, rad/s (> 0).
    pub max_turn_rate: f64,
}

impl SpeedLimits {
    /// The highest speed these limits allow where `|κ| <= kappa`, and the limit that sets it.
    pub fn cap(&self, kappa: f64) -> (f64, Cap) {
        let mut best = (self.max_speed, Cap::Cruise);
        if kappa > 0.0 {
            let turn = self.max_turn_rate / kappa;
            if turn < best.0 {
                best = (turn, Cap::TurnRate);
            }
            let lateral = (self.max_lateral_accel / kappa).sqrt();
            if lateral < best.0 {
                best = (lateral, Cap::LateralAccel);
            }
        }
        best
    }

    /// The largest `|κ|` flown at full cruise speed: `min(u_max / v_max, a_lat / v_max²)`.
    pub fn cruise_curvature(&self) -> f64 {
        let v = self.max_speed;
        (self.max_turn_rate / v).min(self.max_lateral_accel / (v * v))
    }

    /// The largest `|κ|` flown at the least speed (infinite when `v_min = 0`): a hard limit of
    /// the curve for a vehicle that cannot slow below `v_min`.
    pub fn hard_curvature(&self) -> f64 {
        let v = self.min_speed;
        if v <= 0.0 {
            return f64::INFINITY;
        }
        (self.max_turn_rate / v).min(self.max_lateral_accel / (v * v))
    }
}

/// What caps the speed on a stretch.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Cap {
    /// The cruise speed `v_max`.
    Cruise,
    /// The turn rate: `v = u_max / κ̄`.
    TurnRate,
    /// The lateral acceleration: `v = sqrt(a_lat / κ̄)`.
    LateralAccel,
    /// A corner of a polyline (unbounded curvature): the vehicle stops to turn.
    Corner,
    /// The climb rate over a rising height profile: `v = climb / h'`.
    Climb,
    /// The descent rate over a falling height profile: `v = descent / -h'`.
    Descent,
    /// The vertical acceleration where the height profile bends:
    /// `|h''| v² + |h'| a_max <= a_vert`.
    VerticalAccel,
}

/// A stretch of the curve with a proven bound of its curvature.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct Stretch {
    /// Arc length where it starts, metres.
    pub s0: f64,
    /// Arc length where it ends, metres.
    pub s1: f64,
    /// An upper bound of `|κ|` over it, 1/m (infinite where the bound fails, as at a cusp).
    pub kappa: f64,
}

/// Why a profile cannot be flown.
#[derive(Clone, Debug, PartialEq)]
pub enum ProfileError {
    /// A stretch needs a speed below `v_min`.
    BelowMinSpeed {
        /// Arc length where it starts, metres.
        s: f64,
        /// The most the stretch allows, m/s.
        cap: f64,
        /// The vehicle's least speed, m/s.
        min_speed: f64,
    },
    /// The start or end speed asked is outside what the curve allows there.
    EndSpeed {
        /// `"start"` or `"end"`.
        which: &'static str,
        /// The speed asked, m/s.
        asked: f64,
        /// The most the curve allows there, m/s.
        allowed: f64,
    },
    /// The curve has no length.
    Empty,
}

impl fmt::Display for ProfileError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            ProfileError::BelowMinSpeed { s, cap, min_speed } => write!(
                f,
                "the curve is too tight at {s:.1} m along it: it allows at most {cap:.2} m/s, \
                 below the vehicle's least speed of {min_speed} m/s"
            ),
            ProfileError::EndSpeed {
                which,
                asked,
                allowed,
            } => write!(
                f,
                "the {which} speed {asked} m/s is above the {allowed:.2} m/s the curve allows there"
            ),
            ProfileError::Empty => write!(f, "the curve has no length to fly"),
        }
    }
}

impl std::error::Error for ProfileError {}

/// One phase of constant acceleration.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct Phase {
    /// Arc length where it starts, metres.
    pub s0: f64,
    /// Its length, metres.
    pub length: f64,
    /// Time when it starts, seconds.
    pub t0: f64,
    /// Its duration, seconds.
    pub duration: f64,
    /// Speed at its start, m/s.
    pub v0: f64,
    /// Its acceleration along the path, m/s² (`+a_max`, 0 or `-a_max`).
    pub accel: f64,
}

impl Phase {
    /// Speed at its end.
    pub fn v1(&self) -> f64 {
        (self.v0 + self.accel * self.duration).max(0.0)
    }
}

/// A stretch where the cap holds the vehicle below its cruise speed: where it slows and why.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct SlowSection {
    /// Arc length where the capped part starts, metres.
    pub s_start: f64,
    /// Arc length where it ends, metres.
    pub s_end: f64,
    /// The least cap in it, m/s.
    pub speed: f64,
    /// What sets that cap.
    pub why: Cap,
}

/// The time-optimal speed along a curve under [`SpeedLimits`]. Serializes as `{"limits",
/// "duration_s", "length", "min_speed", "phases", "slow_sections"}` (the `plan --json`
/// contract; the stretches stay inside).
#[derive(Clone, Debug, PartialEq)]
pub struct SpeedProfile {
    limits: SpeedLimits,
    /// The capped stretches, in order.
    stretches: Vec<Stretch>,
    /// Each stretch's cap and what sets it.
    caps: Vec<(f64, Cap)>,
    /// The phases of constant acceleration, in order, covering the whole length.
    phases: Vec<Phase>,
}

impl SpeedProfile {
    /// The fastest profile over `stretches` (contiguous from arc length 0) that keeps
    /// `limits`, starting at `start_speed` and ending at `end_speed` (`None`: as fast as the
    /// limits allow there). `corners` lists arc lengths where the curve turns without a
    /// bounded curvature (a polyline's vertices): the speed there is 0.
    pub fn new(
        stretches: Vec<Stretch>,
        limits: SpeedLimits,
        start_speed: Option<f64>,
        end_speed: Option<f64>,
        corners: &[f64],
    ) -> Result<SpeedProfile, ProfileError> {
        let caps: Vec<(f64, Cap)> = stretches.iter().map(|s| limits.cap(s.kappa)).collect();
        SpeedProfile::with_caps(stretches, caps, limits, start_speed, end_speed, corners)
    }

    /// As [`SpeedProfile::new`], with each stretch's cap given (`caps[i]` for `stretches[i]`,
    /// at most what its curvature allows): a height profile's climb, descent and vertical
    /// acceleration limits cap the speed too.
    pub fn with_caps(
        stretches: Vec<Stretch>,
        caps: Vec<(f64, Cap)>,
        limits: SpeedLimits,
        start_speed: Option<f64>,
        end_speed: Option<f64>,
        corners: &[f64],
    ) -> Result<SpeedProfile, ProfileError> {
        let length = stretches.last().map_or(0.0, |s| s.s1);
        if length.is_nan() || length <= 0.0 || caps.len() != stretches.len() {
            return Err(ProfileError::Empty);
        }
        if let Some((i, c)) = caps
            .iter()
            .enumerate()
            .find(|(_, c)| c.0 < limits.min_speed * (1.0 - SPEED_EPS))
        {
            return Err(ProfileError::BelowMinSpeed {
                s: stretches[i].s0,
                cap: c.0,
                min_speed: limits.min_speed,
            });
        }
        let n = stretches.len();
        // The most each end of a stretch allows: the caps on both sides, 0 at a corner.
        let mut node: Vec<f64> = (0..=n)
            .map(|i| {
                let left = if i > 0 { caps[i - 1].0 } else { f64::INFINITY };
                let right = if i < n { caps[i].0 } else { f64::INFINITY };
                left.min(right)
            })
            .collect();
        for &c in corners {
            if let Some(i) = nearest_node(&stretches, c) {
                node[i] = 0.0;
            }
        }
        for (which, asked, i) in [("start", start_speed, 0), ("end", end_speed, n)] {
            if let Some(v) = asked {
                if v > node[i] * (1.0 + SPEED_EPS) + SPEED_EPS {
                    return Err(ProfileError::EndSpeed {
                        which,
                        asked: v,
                        allowed: node[i],
                    });
                }
                node[i] = v.min(node[i]);
            }
        }
        let a = limits.max_accel;
        for i in 0..n {
            let d = stretches[i].s1 - stretches[i].s0;
            node[i + 1] = node[i + 1].min((node[i] * node[i] + 2.0 * a * d).sqrt());
        }
        for i in (0..n).rev() {
            let d = stretches[i].s1 - stretches[i].s0;
            node[i] = node[i].min((node[i + 1] * node[i + 1] + 2.0 * a * d).sqrt());
        }
        if let Some(i) = node
            .iter()
            .position(|&v| v < limits.min_speed * (1.0 - SPEED_EPS))
        {
            // Only a corner or an end speed below v_min can do this (caps are above it).
            return Err(ProfileError::BelowMinSpeed {
                s: if i < n { stretches[i].s0 } else { length },
                cap: node[i],
                min_speed: limits.min_speed,
            });
        }
        let mut phases = Vec::with_capacity(n);
        let mut t = 0.0;
        for i in 0..n {
            let st = stretches[i];
            stretch_phases(st.s0, st.s1 - st.s0, caps[i].0, (node[i], node[i + 1]), a)
                .into_iter()
                .flatten()
                .for_each(|(s0, len, v0, v1, acc)| {
                    let duration = ramp_time(len, v0, v1);
                    push_phase(
                        &mut phases,
                        Phase {
                            s0,
                            length: len,
                            t0: t,
                            duration,
                            v0,
                            accel: acc,
                        },
                    );
                    t += duration;
                });
        }
        Ok(SpeedProfile {
            limits,
            stretches,
            caps,
            phases,
        })
    }

    /// The limits it keeps.
    pub fn limits(&self) -> &SpeedLimits {
        &self.limits
    }

    /// The curve's length, metres.
    pub fn length(&self) -> f64 {
        self.stretches.last().map_or(0.0, |s| s.s1)
    }

    /// The flight time, seconds.
    pub fn duration(&self) -> f64 {
        self.phases.last().map_or(0.0, |p| p.t0 + p.duration)
    }

    /// The phases of constant acceleration.
    pub fn phases(&self) -> &[Phase] {
        &self.phases
    }

    /// The capped stretches.
    pub fn stretches(&self) -> &[Stretch] {
        &self.stretches
    }

    /// Each stretch's cap, m/s, and what sets it.
    pub fn caps(&self) -> &[(f64, Cap)] {
        &self.caps
    }

    /// The speed at arc length `s` (clamped to the curve).
    pub fn speed_at(&self, s: f64) -> f64 {
        let p = self.phase_at_arc(s);
        let x = (s - p.s0).clamp(0.0, p.length);
        (p.v0 * p.v0 + 2.0 * p.accel * x).max(0.0).sqrt()
    }

    /// The acceleration along the path at arc length `s`, m/s² (`+a_max`, 0 or `-a_max`).
    pub fn accel_at(&self, s: f64) -> f64 {
        self.phase_at_arc(s).accel
    }

    /// The time at which arc length `s` is reached.
    pub fn time_at(&self, s: f64) -> f64 {
        let p = self.phase_at_arc(s);
        let x = (s - p.s0).clamp(0.0, p.length);
        let v = (p.v0 * p.v0 + 2.0 * p.accel * x).max(0.0).sqrt();
        p.t0 + ramp_time(x, p.v0, v)
    }

    /// Arc length, speed and acceleration along the path at time `t` (clamped to the flight).
    pub fn state_at_time(&self, t: f64) -> (f64, f64, f64) {
        let i = self.phases.partition_point(|p| p.t0 <= t).saturating_sub(1);
        let p = &self.phases[i];
        let tau = (t - p.t0).clamp(0.0, p.duration);
        let v = (p.v0 + p.accel * tau).max(0.0);
        let s = (p.s0 + p.v0 * tau + 0.5 * p.accel * tau * tau).min(p.s0 + p.length);
        let past_end = i + 1 == self.phases.len() && t >= p.t0 + p.duration;
        (s, v, if past_end { 0.0 } else { p.accel })
    }

    /// The least speed anywhere, m/s.
    pub fn min_speed(&self) -> f64 {
        self.phases
            .iter()
            .map(|p| p.v0.min(p.v1()))
            .fold(f64::INFINITY, f64::min)
    }

    /// The least speed over arc lengths `[a, b]` (clamped to the curve), m/s: within a phase
    /// `v²` is linear in `s`, so the least is at `a`, `b` or a phase boundary between them.
    pub fn least_speed_between(&self, a: f64, b: f64) -> f64 {
        let (a, b) = (a.min(b), a.max(b));
        // Phases are in order of `s0`: only those starting inside `(a, b)` are read.
        let first = self.phases.partition_point(|p| p.s0 <= a);
        self.phases[first..]
            .iter()
            .take_while(|p| p.s0 < b)
            .map(|p| p.v0)
            .fold(self.speed_at(a).min(self.speed_at(b)), f64::min)
    }

    /// The stretches where the curve's curvature caps the speed below cruise, merged where
    /// they touch, with the least cap in each and what sets it.
    pub fn slow_sections(&self) -> Vec<SlowSection> {
        let mut out: Vec<SlowSection> = Vec::new();
        for (st, &(cap, why)) in self.stretches.iter().zip(&self.caps) {
            if why == Cap::Cruise {
                continue;
            }
            match out.last_mut() {
                Some(last) if (last.s_end - st.s0).abs() <= SPEED_EPS * st.s1.max(1.0) => {
                    last.s_end = st.s1;
                    if cap < last.speed {
                        last.speed = cap;
                        last.why = why;
                    }
                }
                _ => out.push(SlowSection {
                    s_start: st.s0,
                    s_end: st.s1,
                    speed: cap,
                    why,
                }),
            }
        }
        out
    }

    fn phase_at_arc(&self, s: f64) -> &Phase {
        let i = self.phases.partition_point(|p| p.s0 <= s).saturating_sub(1);
        &self.phases[i]
    }
}

impl Serialize for SpeedProfile {
    fn serialize<S: serde::Serializer>(&self, ser: S) -> Result<S::Ok, S::Error> {
        use serde::ser::SerializeStruct;
        let mut st = ser.serialize_struct("SpeedProfile", 6)?;
        st.serialize_field("limits", &self.limits)?;
        st.serialize_field("duration_s", &self.duration())?;
        st.serialize_field("length", &self.length())?;
        st.serialize_field("min_speed", &self.min_speed())?;
        st.serialize_field("phases", &self.phases)?;
        st.serialize_field("slow_sections", &self.slow_sections())?;
        st.end()
    }
}

/// The index of the stretch end nearest arc length `s`.
fn nearest_node(stretches: &[Stretch], s: f64) -> Option<usize> {
    let ends: Vec<f64> = std::iter::once(0.0)
        .chain(stretches.iter().map(|st| st.s1))
        .collect();
    (0..ends.len()).min_by(|&a, &b| (ends[a] - s).abs().total_cmp(&(ends[b] - s).abs()))
}

/// Appends `p`, merged into the phase before when it has the same acceleration.
fn push_phase(phases: &mut Vec<Phase>, p: Phase) {
    if p.length <= 0.0 {
        return;
    }
    if let Some(last) = phases.last_mut()
        && last.accel == p.accel
        && (last.v1() - p.v0).abs() <= SPEED_EPS * p.v0.max(1.0)
    {
        last.length += p.length;
        last.duration += p.duration;
        return;
    }
    phases.push(p);
}

/// Time to cover `x` metres at a constant acceleration from `v0` to `v1`.
fn ramp_time(x: f64, v0: f64, v1: f64) -> f64 {
    if x <= 0.0 { 0.0 } else { 2.0 * x / (v0 + v1) }
}

/// One phase: start, length, speeds at both ends, acceleration.
type PhaseSpec = (f64, f64, f64, f64, f64);

/// The phases over one stretch from `s0` of length `d` under the cap `c`, between end speeds
/// `v0` and `v1` that the passes made reachable from each other: up at `a`, hold the cap,
/// down at `a`; or up and straight down where the cap is not reached.
fn stretch_phases(s0: f64, d: f64, c: f64, (v0, v1): (f64, f64), a: f64) -> [Option<PhaseSpec>; 3] {
    let up = ((c * c - v0 * v0) / (2.0 * a)).max(0.0);
    let down = ((c * c - v1 * v1) / (2.0 * a)).max(0.0);
    if up + down <= d {
        let hold = d - up - down;
        [
            (up > 0.0).then_some((s0, up, v0, c, a)),
            (hold > 0.0).then_some((s0 + up, hold, c, c, 0.0)),
            (down > 0.0).then_some((s0 + up + hold, down, c, v1, -a)),
        ]
    } else {
        let x = ((v1 * v1 - v0 * v0 + 2.0 * a * d) / (4.0 * a)).clamp(0.0, d);
        let peak = (v0 * v0 + 2.0 * a * x).sqrt().min(c);
        [
            (x > 0.0).then_some((s0, x, v0, peak, a)),
            None,
            (d - x > 0.0).then_some((s0 + x, d - x, peak, v1, -a)),
        ]
    }
}

#[cfg(test)]
mod tests;
