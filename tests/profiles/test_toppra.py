"""bppt's speed profile against TOPP-RA (Pham & Pham 2018, `toppra` on PyPI) on the same curves
and limits.

Each case plans a map with `bppt plan --json`, reads the curve (degree, knots, control points)
and bppt's flight time, rebuilds the curve with scipy's B-splines (an independent evaluation),
and asks toppra for the time-optimal parametrisation under the same limits, written in
toppra's canonical form `a(t) ẗ + b(t) ṫ² + c(t) = w, F w <= g` over the curve parameter t:

    tangential acceleration  σ ẗ + σ' ṫ²  in [-a_max, a_max]
    lateral acceleration     |κ| σ² ṫ²    <= a_lat
    turn rate (squared)      κ² σ² ṫ²     <= u_max²
    speed (squared)          σ² ṫ²        <= v_max²

with σ = |q'(t)|. toppra evaluates its constraints at grid points only, so its time is a
little below any profile that keeps them everywhere: bppt's must be no faster (within the
grid's slack) and within 1 % of it.
"""
import json
import os
import subprocess
import sys

import numpy as np
import toppra as ta
import toppra.algorithm as algo
import toppra.constraint as constraint
from scipy.interpolate import BSpline

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
BPPT = os.environ.get("BPPT", os.path.join(os.environ.get("CARGO_TARGET_DIR", os.path.join(ROOT, "target")), "debug", "bppt"))
# toppra checks its constraints at grid points only, so its time converges from above as the
# grid refines (on paper area 2: 62.16 s at 2,000 points, 61.00 at 8,000, 60.97 at 16,000):
# at least this many points, and this many per metre of curve.
GRID = 16000
GRID_PER_METRE = 60


class Geometry:
    """The curve of a plan, evaluated by scipy."""

    def __init__(self, spline):
        k = spline["degree"]
        t = np.array(spline["knots"], dtype=float)
        c = np.array(spline["control_points"], dtype=float)
        self.x = BSpline(t, c, k)
        self.lo, self.hi = t[k], t[-k - 1]

    def terms(self, ts):
        d1 = self.x.derivative(1)(ts)
        d2 = self.x.derivative(2)(ts)
        sigma = np.hypot(d1[:, 0], d1[:, 1])
        dsigma = (d1[:, 0] * d2[:, 0] + d1[:, 1] * d2[:, 1]) / sigma
        kappa = (d1[:, 0] * d2[:, 1] - d1[:, 1] * d2[:, 0]) / sigma**3
        return sigma, dsigma, kappa


class VehicleLimits(constraint.LinearConstraint):
    """The vehicle's four limits as one canonical linear constraint of toppra's."""

    def __init__(self, geometry, lim):
        super().__init__()
        self.geometry, self.lim = geometry, lim
        self.dof = 2
        self.set_discretization_type(constraint.DiscretizationType.Collocation)
        self.identical = True  # F and g are the same at every grid point
        self.n_extra_vars = 0

    def compute_constraint_params(self, path, gridpoints, *args, **kwargs):
        sigma, dsigma, kappa = self.geometry.terms(np.asarray(gridpoints))
        n = len(gridpoints)
        lim = self.lim
        a = np.zeros((n, 4))
        b = np.zeros((n, 4))
        c = np.zeros((n, 4))
        a[:, 0] = sigma
        b[:, 0] = dsigma
        b[:, 1] = np.abs(kappa) * sigma**2
        b[:, 2] = kappa**2 * sigma**2
        b[:, 3] = sigma**2
        # F w <= g: w0 <= a_max, -w0 <= a_max, w1 <= a_lat, w2 <= u_max², w3 <= v_max².
        F = np.array([[1, 0, 0, 0], [-1, 0, 0, 0], [0, 1, 0, 0], [0, 0, 1, 0], [0, 0, 0, 1]], float)
        g = np.array([lim["max_accel"], lim["max_accel"], lim["max_lateral_accel"],
                      lim["max_turn_rate"] ** 2, lim["max_speed"] ** 2])
        return a, b, c, F, g, None, None


class Path(ta.interpolator.AbstractGeometricPath):
    def __init__(self, geometry):
        self.g = geometry

    def __call__(self, ts, order=0):
        return self.g.x.derivative(order)(ts) if order else self.g.x(ts)

    @property
    def dof(self):
        return 2

    @property
    def path_interval(self):
        return np.array([self.g.lo, self.g.hi])

    @property
    def waypoints(self):
        return None


def toppra_duration(spline, lim):
    geometry = Geometry(spline)
    path = Path(geometry)
    n = max(GRID, int(GRID_PER_METRE * arc_length(geometry)))
    grid = np.linspace(geometry.lo, geometry.hi, n + 1)
    instance = algo.TOPPRA([VehicleLimits(geometry, lim)], path, gridpoints=grid,
                           parametrizer="ParametrizeConstAccel")
    sd = instance.compute_parameterization(0, 0)[1]  # (ẗ, ṫ, w) at the grid points
    if sd is None or np.isnan(sd).any():
        raise RuntimeError("toppra found no parametrisation")
    return float(np.sum(2.0 * np.diff(grid) / (sd[:-1] + sd[1:])))

def arc_length(geometry, n=200000):
    ts = np.linspace(geometry.lo, geometry.hi, n + 1)
    sigma = geometry.terms(ts)[0]
    return float(np.sum(0.5 * (sigma[1:] + sigma[:-1]) * np.diff(ts)))


def limits_kept(spline, prof):
    """bppt's profile against the exact curvature on a dense grid: the largest turn rate,
    lateral acceleration and speed it asks, over their limits (each must be <= 1)."""
    g = Geometry(spline)
    ts = np.linspace(g.lo, g.hi, 400001)
    sigma, _, kappa = g.terms(ts)
    s = np.concatenate([[0.0], np.cumsum(0.5 * (sigma[1:] + sigma[:-1]) * np.diff(ts))])
    s *= prof["length"] / s[-1]  # the two arc lengths agree to 1e-8; use bppt's frame
    phases = prof["phases"]
    s0 = np.array([p["s0"] for p in phases])
    i = np.clip(np.searchsorted(s0, s, side="right") - 1, 0, len(phases) - 1)
    v0 = np.array([phases[j]["v0"] for j in i])
    acc = np.array([phases[j]["accel"] for j in i])
    v = np.sqrt(np.maximum(v0**2 + 2 * acc * np.clip(s - s0[i], 0, None), 0))
    lim = prof["limits"]
    return (np.max(np.abs(kappa) * v) / lim["max_turn_rate"],
            np.max(np.abs(kappa) * v * v) / lim["max_lateral_accel"],
            np.max(v) / lim["max_speed"],
            max(abs(p["accel"]) for p in phases) / lim["max_accel"])


# (map, extra plan options): the shipped maps with the default multirotor, and a vehicle
# limited by its lateral acceleration and one by its turn rate.
CASES = [
    ("maps/paper-area-1.json", []),
    ("maps/paper-area-2.json", []),
    ("maps/atlanta.json", []),
    ("maps/helsinki.json", []),
    ("maps/paper-area-2.json", ["--max-lateral-accel", "1.5", "--max-accel", "1"]),
    ("maps/paper-area-1.json", ["--max-turn-rate", "0.5", "--speed", "4", "--max-lateral-accel", "9"]),
]


# A band of one altitude: the flat plan, whose profile has only the four limits toppra is
# given (a plan over buildings adds the climb, descent and vertical acceleration caps).
FLAT = ["--min-altitude", "0", "--max-altitude", "0"]


def plan(map_path, extra):
    out = subprocess.run([BPPT, "plan", os.path.join(ROOT, map_path), "--json", *FLAT, *extra],
                         check=True, capture_output=True, text=True).stdout
    return json.loads(out)


def main():
    failures = 0
    for map_path, extra in CASES:
        if not os.path.exists(os.path.join(ROOT, map_path)):
            print(f"[toppra] skip {map_path}: not found")
            continue
        result = plan(map_path, extra)
        if result.get("status") != "found":
            print(f"[toppra] {map_path}: status {result.get('status')}, nothing to compare")
            failures += 1
            continue
        prof = result["profile"]
        ours = prof["duration_s"]
        theirs = toppra_duration(result["spline"], prof["limits"])
        ratio = ours / theirs
        kept = limits_kept(result["spline"], prof)
        # Within 1 % of toppra and not faster than its grid's slack; every limit kept (to 1e-6:
        # the two arc-length frames differ by about 1e-8 m, where a ramp starts).
        ok = 1.0 - 1e-3 <= ratio <= 1.01 and max(kept) <= 1.0 + 1e-6
        failures += not ok
        print(f"[toppra] {map_path} {' '.join(extra)}: bppt {ours:.3f} s, toppra {theirs:.3f} s, "
              f"ratio {ratio:.5f}; limits used: turn {kept[0]:.7f}, lateral {kept[1]:.7f}, "
              f"speed {kept[2]:.4f}, accel {kept[3]:.4f} {'ok' if ok else 'FAIL'}")
    sys.exit(1 if failures else 0)


if __name__ == "__main__":
    main()
