//! The "UAV flying" stage: the eq. (10) trajectory when the core offers `fly`, otherwise a point
//! moving along the curve at constant speed with its heading taken from the curve's tangent.

/** Samples per path for the constant-speed stand-in. */
export const FLIGHT_SAMPLES = 800;
/** Values per trajectory row: `t, x, y, psi, u`. */
export const TRAJECTORY_STRIDE = 5;

/** Constant speed along the spline: equally spaced points by arc length, heading from neighbours. */
export function constantSpeedFlight(wasm, spline, length, speed) {
  const spacing = Math.max(length / FLIGHT_SAMPLES, 1e-3);
  const pts = wasm.pointsAtSpacing(spline, spacing);
  const n = pts.length / 2;
  const duration = length / speed;
  const heading = (i) => {
    const a = Math.max(0, i - 1), b = Math.min(n - 1, i + 1);
    return Math.atan2(pts[2 * b + 1] - pts[2 * a + 1], pts[2 * b] - pts[2 * a]);
  };
  return {
    kind: 'constant',
    speed,
    duration,
    at(p) {
      const f = Math.min(1, Math.max(0, p)) * (n - 1);
      const i = Math.min(n - 2, Math.floor(f)), r = f - i;
      return {
        x: pts[2 * i] + r * (pts[2 * i + 2] - pts[2 * i]),
        y: pts[2 * i + 1] + r * (pts[2 * i + 3] - pts[2 * i + 1]),
        psi: heading(r < 0.5 ? i : i + 1),
        t: p * duration,
      };
    },
    trail: () => null,
  };
}

/** The trajectory from `fly` (flat rows `t, x, y, psi, u`). */
export function trajectoryFlight(out, speed, maxTurnRate) {
  const tr = out.trajectory;
  const rows = tr.length / TRAJECTORY_STRIDE;
  const duration = out.duration_s ?? tr[(rows - 1) * TRAJECTORY_STRIDE];
  const xy = new Float64Array(rows * 2);
  for (let i = 0; i < rows; i++) { xy[2 * i] = tr[i * TRAJECTORY_STRIDE + 1]; xy[2 * i + 1] = tr[i * TRAJECTORY_STRIDE + 2]; }
  const rowAt = (time) => {
    let lo = 0, hi = rows - 1;
    while (hi - lo > 1) { const mid = (lo + hi) >> 1; if (tr[mid * TRAJECTORY_STRIDE] <= time) lo = mid; else hi = mid; }
    return lo;
  };
  return {
    kind: 'trajectory',
    speed,
    maxTurnRate,
    duration,
    maxCrossTrack: out.max_cross_track ?? NaN,
    rmsCrossTrack: out.rms_cross_track ?? NaN,
    maxTurnRateUsed: out.max_turn_rate ?? NaN,
    turnRateLimit: out.turn_rate_limit ?? maxTurnRate,
    collisionFree: out.collision_free !== false,
    collisionAt: out.collision_at ?? null,
    reachedGoal: out.reached_goal !== false,
    feasible: out.timing?.feasible !== false,
    tightSections: out.timing?.tight_sections?.length ?? 0,
    curveMaxCurvature: out.timing?.max_curvature ?? NaN,
    at(p) {
      const time = Math.min(1, Math.max(0, p)) * duration;
      const i = rowAt(time), j = Math.min(rows - 1, i + 1);
      const t0 = tr[i * TRAJECTORY_STRIDE], t1 = tr[j * TRAJECTORY_STRIDE];
      const r = t1 > t0 ? (time - t0) / (t1 - t0) : 0;
      const lerp = (k) => tr[i * TRAJECTORY_STRIDE + k] + r * (tr[j * TRAJECTORY_STRIDE + k] - tr[i * TRAJECTORY_STRIDE + k]);
      return { x: lerp(1), y: lerp(2), psi: tr[(r < 0.5 ? i : j) * TRAJECTORY_STRIDE + 3], t: time };
    },
    trail(p) {
      const i = rowAt(Math.min(1, Math.max(0, p)) * duration);
      return xy.subarray(0, 2 * (i + 1));
    },
    /** Time, heading and turn-rate columns, for the plots. */
    turnRate() {
      const ts = new Float64Array(rows), us = new Float64Array(rows), psis = new Float64Array(rows);
      for (let i = 0; i < rows; i++) {
        ts[i] = tr[i * TRAJECTORY_STRIDE];
        psis[i] = tr[i * TRAJECTORY_STRIDE + 3];
        us[i] = tr[i * TRAJECTORY_STRIDE + 4];
      }
      return { ts, us, psis };
    },
  };
}
