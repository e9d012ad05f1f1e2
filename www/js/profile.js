//! The plan's speed profile (`result.profile`, the core's `SpeedProfile`): its phases of
//! constant acceleration read as closed forms, for the speed plot and for where the UAV is
//! along the path at a time of its flight.

/** Points per accelerating or braking phase in the plot (the speed is `sqrt(v0² + 2 a x)`). */
export const RAMP_POINTS = 16;

/** Most points of the speed plot: a profile of more phases (a wiggly curve has thousands) is
 *  read at this many evenly spaced arc lengths, the least speed in each gap kept. */
export const MAX_PLOT_POINTS = 2000;

/** The speed along the path: `{s, v}` typed arrays through every phase (or at most
 *  `MAX_PLOT_POINTS` of them, each the least speed near it), and the limits. */
export function profileSeries(profile) {
  const phases = profile.phases;
  const speed = (p, x) => Math.sqrt(Math.max(0, p.v0 * p.v0 + 2 * p.accel * x));
  const s = [], v = [];
  const exact = phases.reduce((n, p) => n + (p.accel === 0 ? 1 : RAMP_POINTS), 1) <= MAX_PLOT_POINTS;
  if (exact) {
    for (const p of phases) {
      const n = p.accel === 0 ? 1 : RAMP_POINTS;
      for (let i = s.length ? 1 : 0; i <= n; i++) {
        const x = (p.length * i) / n;
        s.push(p.s0 + x);
        v.push(speed(p, x));
      }
    }
  } else {
    // Each bin takes the least of the phase ends in it and the speed at its edges (v² is
    // linear within a phase, so the least is at one of them): a slow corner never vanishes.
    const total = profile.length;
    const bins = MAX_PLOT_POINTS - 1;
    let k = 0;
    for (let b = 0; b <= bins; b++) {
      const at = (total * b) / bins;
      while (k + 1 < phases.length && phases[k + 1].s0 <= at) k++;
      const p = phases[k];
      let least = speed(p, Math.min(Math.max(0, at - p.s0), p.length));
      for (let j = k + 1; j < phases.length && phases[j].s0 < at + total / bins; j++) least = Math.min(least, phases[j].v0);
      s.push(at);
      v.push(least);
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

/** "4 corners, down to 2.30 m/s (turn rate)": where and why the UAV slows, in words. */
export function slowText(profile) {
  const slow = profile.slow_sections || [];
  if (!slow.length) return `never slows below ${profile.limits.max_speed} m/s for a corner`;
  const least = slow.reduce((a, b) => (b.speed < a.speed ? b : a));
  const why = { turn_rate: 'turn rate', lateral_accel: 'lateral acceleration', corner: 'a sharp corner: it stops' }[least.why] || least.why;
  return `${slow.length} corner${slow.length === 1 ? '' : 's'}, down to ${least.speed.toFixed(2)} m/s (${why})`;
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
