// Whether a plan of the wasm core is the native CLI's. The same decisions exactly (status,
// reason, every count, the curve's degree and size); the numbers to 1e-8 relative, not bit
// for bit: wasm's libm and the native one round hypot, sin, cos and atan2 differently in the
// last place, which the fit and the speed profile's phase boundaries carry (measured on the
// shipped maps: at most 1.7e-10 relative on a curve, and the profile's phase list may differ
// by sliver phases of opposite acceleration where the two passes meet); the profile is
// compared as the speed it gives along the curve.
import assert from 'node:assert/strict';

const REL = 1e-8;

/** `a` within REL of `b` (relative, absolute below 1), recursing through arrays and objects. */
export function assertClose(a, b, path = 'plan') {
  if (typeof b === 'number') {
    assert.equal(typeof a, 'number', `${path}: ${a} is not a number`);
    assert.ok(Math.abs(a - b) <= REL * Math.max(1, Math.abs(b)), `${path}: ${a} against ${b}`);
  } else if (Array.isArray(b)) {
    assert.ok(Array.isArray(a) && a.length === b.length, `${path}: ${a?.length} items against ${b.length}`);
    b.forEach((v, i) => assertClose(a[i], v, `${path}[${i}]`));
  } else if (b && typeof b === 'object') {
    assert.deepEqual(Object.keys(a).sort(), Object.keys(b).sort(), `${path}: its fields`);
    for (const k of Object.keys(b)) assertClose(a[k], b[k], `${path}.${k}`);
  } else {
    assert.equal(a, b, path);
  }
}

/** The profile's speed at arc length `s`. */
export function speedAt(profile, s) {
  const { phases } = profile;
  let i = phases.length - 1;
  while (i > 0 && phases[i].s0 > s) i--;
  const p = phases[i];
  return Math.sqrt(Math.max(0, p.v0 * p.v0 + 2 * p.accel * (s - p.s0)));
}

/** Asserts the wasm plan `r` is the native plan `native` (see the top of this file). */
export function assertSamePlan(r, native) {
  assert.equal(r.status, native.status);
  assert.equal(r.reason, native.reason);
  const { plan_ms, ...stats } = r.stats;
  const { plan_ms: _, ...nativeStats } = native.stats;
  assert.ok(plan_ms >= 0);
  for (const [k, v] of Object.entries(nativeStats)) {
    if (Number.isInteger(v) && !/length|curvature|margin|clearance|speed|time/.test(k)) assert.equal(stats[k], v, `stats.${k}`);
  }
  assertClose(stats, nativeStats, 'stats');
  assertClose(r.spline, native.spline, 'spline');
  assert.equal(r.profile === undefined, native.profile === undefined, 'a profile on one side only');
  if (native.profile) {
    const { phases, slow_sections, ...rest } = r.profile;
    const { phases: p2, slow_sections: s2, ...nativeRest } = native.profile;
    assertClose(rest, nativeRest, 'profile');
    assertClose(slow_sections, s2, 'profile.slow_sections');
    const n = 400;
    for (let i = 0; i <= n; i++) {
      const s = (native.profile.length * i) / n;
      const [v, w] = [speedAt(r.profile, s), speedAt(native.profile, s)];
      assert.ok(Math.abs(v - w) <= 1e-6, `profile: ${v} m/s against ${w} at s = ${s}`);
    }
  }
}
