//! The plan's speed profile (`result.profile`, the core's `SpeedProfile`): its phases of
//! constant acceleration read as closed forms, for the speed plot and for where the UAV is
//! along the path at a time of its flight.

/** Points per accelerating or braking phase in the plot (the speed is `sqrt(v0² + 2 a x)`). */
export const RAMP_POINTS = 16;

/** The speed along the path: `{s, v}` typed arrays through every phase, and the limits. */
export function profileSeries(profile) {
  const s = [], v = [];
  for (const p of profile.phases) {
    const n = p.accel === 0 ? 1 : RAMP_POINTS;
    for (let i = 0; i <= n; i++) {
      if (i === 0 && s.length) continue;
      const x = (p.length * i) / n;
      s.push(p.s0 + x);
      v.push(Math.sqrt(Math.max(0, p.v0 * p.v0 + 2 * p.accel * x)));
    }
  }
  return {
    s: Float64Array.from(s),
    v: Float64Array.from(v),
    maxSpeed: profile.limits.max_speed,
    minSpeed: profile.limits.min_speed,
    duration: profile.duration_s,
    slow: profile.slow_sections,
  };
}

/** Arc length along the path at time `t` of a flight that follows `profile` (clamped). */
export function arcAtTime(profile, t) {
  const p = phaseAt(profile.phases, t);
  if (!p) return 0;
  const tau = Math.min(Math.max(0, t - p.t0), p.duration);
  return Math.min(p.s0 + p.v0 * tau + 0.5 * p.accel * tau * tau, p.s0 + p.length);
}

/** Whether a flight at cruise `speed` follows `profile` (the core flies the last plan's
 *  profile when asked for its cruise speed, and a constant speed otherwise). */
export function follows(profile, speed) {
  return Boolean(profile) && profile.limits.max_speed === speed && profile.limits.min_speed < profile.limits.max_speed;
}

/** "slows to 2.3 m/s at 4 corners (turn rate)": where and why the UAV slows, in words. */
export function slowText(profile) {
  const slow = profile.slow_sections || [];
  if (!slow.length) return `never slows below ${profile.limits.max_speed} m/s for a corner`;
  const least = slow.reduce((a, b) => (b.speed < a.speed ? b : a));
  const why = { turn_rate: 'the turn rate', lateral_accel: 'the lateral acceleration', corner: 'a sharp corner: it stops to turn' }[least.why] || least.why;
  return `slows at ${slow.length} corner${slow.length === 1 ? '' : 's'}, to ${least.speed.toFixed(2)} m/s at the tightest (set by ${why})`;
}

/** Speed at time `t` of a flight that follows `profile` (clamped), m/s. */
export function speedAtTime(profile, t) {
  const p = phaseAt(profile.phases, t);
  if (!p) return 0;
  return Math.max(0, p.v0 + p.accel * Math.min(Math.max(0, t - p.t0), p.duration));
}

/** The phase under way at time `t` (the first before it starts, the last after it ends). */
function phaseAt(phases, t) {
  if (!phases.length) return null;
  let lo = 0, hi = phases.length - 1;
  while (lo < hi) { const mid = (lo + hi + 1) >> 1; if (phases[mid].t0 <= t) lo = mid; else hi = mid - 1; }
  return phases[lo];
}
