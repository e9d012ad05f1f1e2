#!/usr/bin/env python3
"""Fly bppt plans in RotorPy (a multirotor simulator nobody on bppt wrote) and measure them.

For each MAP.json / PLAN.json pair (`bppt plan MAP --json`), the reference trajectory is
rebuilt here from the plan's contract alone: the clamped B-spline (scipy's BSpline), an arc
length table of our own, and the speed profile's constant-acceleration phases for s(t). RotorPy's
own Multirotor (its shipped hummingbird or crazyflie parameters, aerodynamic drag on) flies it
under RotorPy's own SE3Control, fed the flat outputs x, x' = q'(s) v, x'' = q''(s) v² + q'(s) a
at the map's altitude, yaw along the curve's tangent. Jerk and snap are given as 0: SE3Control
reads only position, velocity, acceleration, yaw and yaw rate.

Reported per run: cross-track distance of the flown path from the planned curve (max, median,
95th percentile, where the worst is), altitude error, whether any segment between two
simulation samples enters an obstacle rectangle or its clearance-inflated box, the least
distance to a building (planned and flown), whether the goal is reached within 1 m, and the
flown time against the profile's duration. Exit status 1 if any run touches a building,
2 on bad input.

Usage: fly-rotorpy.py [--wind WX,WY,WZ] [--vehicle hummingbird|crazyflie] [--dt S]
                      [--json OUT.json] [--name NAME] MAP.json PLAN.json [MAP.json PLAN.json ...]
"""

import argparse
import json
import math
import sys
import time

import numpy as np
from scipy.interpolate import BSpline
from scipy.spatial import cKDTree

GOAL_RADIUS = 1.0  # metres: "reached the goal"
SETTLE_RADIUS = 0.25  # metres (and 0.1 m/s): "settled at the goal", a steady wind offset included
SETTLE_SPEED = 0.1
SETTLE_TIME = 4.0  # seconds flown after the profile ends, to let the vehicle settle
POLYLINE_STEP = 0.02  # metres between vertices of the fine polyline of the planned curve
NEAR_RADIUS = 30.0  # metres: obstacle distances beyond this are reported as "> 30"
DEFAULT_ALTITUDE = 10.0  # metres, when the map gives none (the planner is 2-D)


class InputError(Exception):
    """Bad input: reported as one line, exit status 2."""


# ---------------------------------------------------------------------------- input


def load_json(path):
    try:
        with open(path, encoding="utf-8") as f:
            return json.load(f)
    except OSError as e:
        raise InputError(f"{path}: cannot read: {e.strerror}") from None
    except json.JSONDecodeError as e:
        raise InputError(f"{path}: not JSON: {e}") from None


def number(d, key, where, default=None):
    v = d.get(key, default)
    if isinstance(v, bool) or not isinstance(v, (int, float)) or not math.isfinite(v):
        raise InputError(f"{where}: `{key}` must be a finite number, got {v!r}")
    return float(v)


def parse_map(d, path):
    """Obstacles as (M, 4) [x0, y0, x1, y1] and their heights (inf where none is given): bppt
    plans in the plane at the map's altitude, where a building lower than it blocks nothing."""
    if not isinstance(d, dict) or not isinstance(d.get("obstacles"), list):
        raise InputError(f"{path}: not a bppt map (no `obstacles` list)")
    rects, heights = [], []
    for i, o in enumerate(d["obstacles"]):
        where = f"{path}: obstacles[{i}]"
        if not isinstance(o, dict):
            raise InputError(f"{where}: not an object")
        x, y, w, h = (number(o, k, where) for k in ("x", "y", "w", "h"))
        if w < 0 or h < 0:
            raise InputError(f"{where}: negative size {w} x {h}")
        rects.append((x, y, x + w, y + h))
        heights.append(math.inf if o.get("height") is None else number(o, "height", where))
    return {
        "name": d.get("name", path),
        "rects": np.array(rects, dtype=float).reshape(-1, 4),
        "heights": np.array(heights, dtype=float),
        "clearance": number(d, "clearance", path, 0.0),
        "altitude": number(d, "altitude", path, DEFAULT_ALTITUDE),
    }


def parse_plan(d, path):
    """The spline and the profile's phases of a `bppt plan --json` answer."""
    if not isinstance(d, dict):
        raise InputError(f"{path}: not a plan object")
    if d.get("status") != "found":
        raise InputError(f"{path}: status is {d.get('status')!r}, not 'found': nothing to fly")
    sp = d.get("spline")
    if not isinstance(sp, dict):
        raise InputError(f"{path}: no `spline`")
    k = sp.get("degree")
    knots = np.asarray(sp.get("knots", []), dtype=float)
    cps = np.asarray(sp.get("control_points", []), dtype=float)
    if not isinstance(k, int) or k < 1:
        raise InputError(f"{path}: spline degree {k!r} is not a positive integer")
    if cps.ndim != 2 or cps.shape[1] != 2 or len(cps) < k + 1:
        raise InputError(f"{path}: spline needs at least {k + 1} control points [x, y]")
    if len(knots) != len(cps) + k + 1:
        raise InputError(
            f"{path}: {len(knots)} knots for {len(cps)} control points of degree {k} "
            f"(need {len(cps) + k + 1})"
        )
    if np.any(np.diff(knots) < 0) or not np.all(np.isfinite(knots)) or not np.all(np.isfinite(cps)):
        raise InputError(f"{path}: knots must be finite and non-decreasing")
    prof = d.get("profile")
    if not isinstance(prof, dict) or not isinstance(prof.get("phases"), list) or not prof["phases"]:
        raise InputError(f"{path}: no `profile` with phases (a bppt from before issue 27?)")
    keys = ("s0", "length", "t0", "duration", "v0", "accel")
    phases = np.array(
        [[number(p, key, f"{path}: profile.phases[{i}]") for key in keys] for i, p in enumerate(prof["phases"])]
    )
    return {
        "spline": BSpline(knots, cps, k, extrapolate=False),
        "phases": phases,
        "duration": number(prof, "duration_s", f"{path}: profile"),
        "length": number(prof, "length", f"{path}: profile"),
        "limits": prof.get("limits", {}),
        "slow_sections": prof.get("slow_sections", []),
    }


# ---------------------------------------------------------------------------- reference


class Reference:
    """The planned trajectory rebuilt from the spline and the profile's phases."""

    def __init__(self, spline, phases, duration, altitude):
        self.q = spline
        self.dq = spline.derivative(1)
        self.ddq = spline.derivative(2) if spline.k >= 2 else None
        self.phases = phases
        self.duration = duration
        self.altitude = altitude
        t = spline.t
        self.u0, self.u1 = t[spline.k], t[-spline.k - 1]
        # Arc length by 5-point Gauss-Legendre on fine parameter intervals inside each knot span
        # (the speed |q'(u)| is a polynomial there, so this is exact to rounding for k <= 5).
        breaks = np.unique(t[spline.k : len(t) - spline.k])
        sub = 64
        grid = np.concatenate(
            [np.linspace(a, b, sub + 1)[:-1] for a, b in zip(breaks[:-1], breaks[1:])] + [[breaks[-1]]]
        )
        xg, wg = np.polynomial.legendre.leggauss(5)
        a, b = grid[:-1], grid[1:]
        mid, half = (a + b) / 2, (b - a) / 2
        nodes = mid[:, None] + half[:, None] * xg[None, :]
        speed = np.linalg.norm(self._eval(self.dq, nodes.ravel()), axis=1).reshape(nodes.shape)
        seg = (speed * wg[None, :]).sum(axis=1) * half
        self.u_table = grid
        self.s_table = np.concatenate([[0.0], np.cumsum(seg)])
        self.length = self.s_table[-1]

    def _eval(self, f, u):
        return f(np.clip(u, self.u0, self.u1))

    def u_of_s(self, s):
        return np.interp(s, self.s_table, self.u_table)

    def profile(self, t):
        """(s, v, a) of the profile at times t (array); at rest at either end outside it."""
        t = np.atleast_1d(np.asarray(t, dtype=float))
        ph = self.phases
        i = np.clip(np.searchsorted(ph[:, 2], t, side="right") - 1, 0, len(ph) - 1)
        tau = np.clip(t - ph[i, 2], 0.0, ph[i, 3])
        s = ph[i, 0] + ph[i, 4] * tau + 0.5 * ph[i, 5] * tau**2
        v = np.maximum(ph[i, 4] + ph[i, 5] * tau, 0.0)
        a = ph[i, 5].copy()
        done = (t >= ph[-1, 2] + ph[-1, 3]) | (t < ph[0, 2])
        a[done] = 0.0
        v[done & (t >= ph[-1, 2])] = ph[-1, 4] + ph[-1, 5] * ph[-1, 3]
        v[t < ph[0, 2]] = ph[0, 4]
        return np.clip(s, 0.0, self.length), v, a

    def geometry(self, s):
        """Position, unit tangent, d²q/ds² and signed curvature at arc lengths s."""
        u = self.u_of_s(s)
        p = self._eval(self.q, u)
        d1 = self._eval(self.dq, u)
        d2 = self._eval(self.ddq, u) if self.ddq is not None else np.zeros_like(d1)
        sp = np.maximum(np.linalg.norm(d1, axis=1), 1e-12)
        tan = d1 / sp[:, None]
        normal_part = d2 - tan * (tan * d2).sum(axis=1)[:, None]
        qss = normal_part / (sp**2)[:, None]
        kappa = tan[:, 0] * qss[:, 1] - tan[:, 1] * qss[:, 0]
        return p, tan, qss, kappa

    def flat(self, t):
        """RotorPy's flat outputs at time t."""
        s, v, a = self.profile(t)
        p, tan, qss, kappa = self.geometry(s)
        z = np.zeros(3)
        x = np.array([p[0, 0], p[0, 1], self.altitude])
        xd = np.array([tan[0, 0] * v[0], tan[0, 1] * v[0], 0.0])
        acc = qss[0] * v[0] ** 2 + tan[0] * a[0]
        return {
            "x": x,
            "x_dot": xd,
            "x_ddot": np.array([acc[0], acc[1], 0.0]),
            "x_dddot": z,
            "x_ddddot": z,
            "yaw": math.atan2(tan[0, 1], tan[0, 0]),
            "yaw_dot": kappa[0] * v[0],
            "yaw_ddot": 0.0,
        }

    def polyline(self):
        """A fine polyline of the curve and the arc length of each vertex."""
        n = max(2, int(math.ceil(self.length / POLYLINE_STEP)) + 1)
        s = np.linspace(0.0, self.length, n)
        return self._eval(self.q, self.u_of_s(s)), s


# ---------------------------------------------------------------------------- geometry


def polyline_distance(poly, pts):
    """Distance of each point to the polyline and the index of the nearest vertex."""
    tree = cKDTree(poly)
    _, i = tree.query(pts)
    best = np.full(len(pts), np.inf)
    for j0 in (i - 1, i):
        a_idx = np.clip(j0, 0, len(poly) - 2)
        a, b = poly[a_idx], poly[a_idx + 1]
        ab = b - a
        den = np.maximum((ab * ab).sum(axis=1), 1e-300)
        lam = np.clip(((pts - a) * ab).sum(axis=1) / den, 0.0, 1.0)
        d = np.linalg.norm(pts - (a + lam[:, None] * ab), axis=1)
        best = np.minimum(best, d)
    return best, i


def blocking(mp, z):
    """The obstacles a flight as low as `z` metres can touch: those at least that tall."""
    return mp["rects"][mp["heights"] >= z]


def segments_hit_rects(pts, rects, inflate=0.0):
    """Indices of rectangles (grown by `inflate` on each side) that any segment pts[j] -> pts[j+1]
    (or a single point) enters or touches (Liang-Barsky clipping)."""
    if len(rects) == 0:
        return []
    r = rects + np.array([-inflate, -inflate, inflate, inflate])
    seg_len = np.linalg.norm(np.diff(pts, axis=0), axis=1).max() if len(pts) > 1 else 0.0
    centres = (r[:, :2] + r[:, 2:]) / 2
    radii = np.hypot(r[:, 2] - r[:, 0], r[:, 3] - r[:, 1]) / 2 + seg_len + 1e-9
    tree = cKDTree(pts)
    hits = []
    for m, near in enumerate(tree.query_ball_point(centres, radii)):
        if not near:
            continue
        j = np.unique(np.clip(np.concatenate([np.array(near) - 1, near]), 0, max(len(pts) - 2, 0)))
        p0 = pts[j]
        p1 = pts[np.minimum(j + 1, len(pts) - 1)]
        if segment_box_any(p0, p1, r[m]):
            hits.append(m)
    return hits


def segment_box_any(p0, p1, box):
    d = p1 - p0
    lo = np.zeros(len(p0))
    hi = np.ones(len(p0))
    for ax, (bmin, bmax) in enumerate(((box[0], box[2]), (box[1], box[3]))):
        with np.errstate(divide="ignore", invalid="ignore"):
            t1 = (bmin - p0[:, ax]) / d[:, ax]
            t2 = (bmax - p0[:, ax]) / d[:, ax]
        still = d[:, ax] == 0
        inside = (p0[:, ax] >= bmin) & (p0[:, ax] <= bmax)
        tmin = np.where(still, np.where(inside, -np.inf, np.inf), np.minimum(t1, t2))
        tmax = np.where(still, np.where(inside, np.inf, -np.inf), np.maximum(t1, t2))
        lo = np.maximum(lo, tmin)
        hi = np.minimum(hi, tmax)
    return bool(np.any(lo <= hi))


def least_distance(pts, rects):
    """Least distance from the points to any rectangle (NEAR_RADIUS when none is nearer) and the
    index of the point where it is least."""
    best, where = NEAR_RADIUS, None
    if len(rects) == 0:
        return best, where
    centres = (rects[:, :2] + rects[:, 2:]) / 2
    radii = np.hypot(rects[:, 2] - rects[:, 0], rects[:, 3] - rects[:, 1]) / 2 + NEAR_RADIUS
    tree = cKDTree(pts)
    for m, near in enumerate(tree.query_ball_point(centres, radii)):
        if not near:
            continue
        p = pts[near]
        dx = np.maximum.reduce([rects[m, 0] - p[:, 0], np.zeros(len(p)), p[:, 0] - rects[m, 2]])
        dy = np.maximum.reduce([rects[m, 1] - p[:, 1], np.zeros(len(p)), p[:, 1] - rects[m, 3]])
        d = np.hypot(dx, dy)
        k = int(np.argmin(d))
        if d[k] < best:
            best, where = float(d[k]), near[k]
    return best, where


# ---------------------------------------------------------------------------- flight


def vehicle_params(name):
    if name == "hummingbird":
        from rotorpy.vehicles.hummingbird_params import quad_params
    elif name == "crazyflie":
        from rotorpy.vehicles.crazyflie_params import quad_params
    else:
        raise InputError(f"--vehicle: {name!r} is not hummingbird or crazyflie")
    return quad_params


def fly(ref, params, wind, dt):
    """RotorPy's Multirotor under its SE3Control along `ref`; the sampled state history."""
    from rotorpy.controllers.quadrotor_control import SE3Control
    from rotorpy.vehicles.multirotor import Multirotor
    from rotorpy.wind.default_winds import ConstantWind
    from scipy.spatial.transform import Rotation

    f0 = ref.flat(0.0)
    hover = math.sqrt(params["mass"] * 9.81 / (params["num_rotors"] * params["k_eta"]))
    state = {
        "x": f0["x"].copy(),
        "v": np.zeros(3),
        "q": Rotation.from_euler("z", f0["yaw"]).as_quat(),
        "w": np.zeros(3),
        "wind": np.zeros(3),
        "rotor_speeds": np.full(params["num_rotors"], hover),
    }
    vehicle = Multirotor(params, initial_state=state, aero=True)
    ctrl = SE3Control(params)
    gust = ConstantWind(*wind)
    steps = int(math.ceil((ref.duration + SETTLE_TIME) / dt))
    xs = np.empty((steps + 1, 3))
    vs = np.empty((steps + 1, 3))
    refx = np.empty((steps + 1, 3))
    cmd_max = 0.0
    tilt_max = 0.0
    for k in range(steps + 1):
        t = k * dt
        flat = ref.flat(t)
        xs[k], vs[k], refx[k] = state["x"], state["v"], flat["x"]
        if k == steps:
            break
        state["wind"] = gust.update(t, state["x"])
        cmd = ctrl.update(t, state, flat)
        cmd_max = max(cmd_max, float(np.max(np.abs(cmd["cmd_motor_speeds"]))))
        zb = Rotation.from_quat(state["q"]).as_matrix()[:, 2]
        tilt_max = max(tilt_max, math.degrees(math.acos(max(-1.0, min(1.0, zb[2])))))
        state = vehicle.step(state, cmd, dt)
        if not np.all(np.isfinite(state["x"])) or np.linalg.norm(state["x"] - flat["x"]) > 50:
            xs, vs, refx = xs[: k + 2], vs[: k + 2], refx[: k + 2]
            xs[-1], vs[-1], refx[-1] = state["x"], state["v"], flat["x"]
            break
    return {
        "t": np.arange(len(xs)) * dt,
        "x": xs,
        "v": vs,
        "ref": refx,
        "motor_frac": cmd_max / params["rotor_speed_max"],
        "tilt_deg": tilt_max,
    }


def first_time_after_which(t, ok):
    """The first time from which `ok` holds to the end (None if it does not hold at the end)."""
    if len(ok) == 0 or not ok[-1]:
        return None
    bad = np.nonzero(~ok)[0]
    return float(t[bad[-1] + 1]) if len(bad) else float(t[0])


def phase_at(ref, s):
    ph = ref.phases
    i = int(np.clip(np.searchsorted(ph[:, 0], s, side="right") - 1, 0, len(ph) - 1))
    a = ph[i, 5]
    return "accelerating" if a > 0 else "braking" if a < 0 else "steady"


def slow_section_near(plan, s, scale, reach=10.0):
    """The `why` of the profile's slow section within `reach` metres of arc length s, if any."""
    best = None
    for sec in plan["slow_sections"]:
        try:
            a, b = sec["s_start"] * scale, sec["s_end"] * scale
        except (KeyError, TypeError):
            continue
        gap = max(a - s, 0.0, s - b)
        if gap <= reach and (best is None or gap < best[0]):
            best = (gap, str(sec.get("why", "?")))
    return None if best is None else best[1]


def measure(name, mp, plan, params, wind, dt):
    ref = Reference(plan["spline"], plan["phases"], plan["duration"], mp["altitude"])
    length_err = (ref.length - plan["length"]) / max(plan["length"], 1e-9)
    # bppt's arc length and ours differ by rounding only; map its s onto ours so the end is ours.
    ref.phases = ref.phases.copy()
    scale = ref.length / plan["length"]
    ref.phases[:, [0, 1, 4, 5]] *= scale
    poly, poly_s = ref.polyline()
    goal = poly[-1]

    wall = time.perf_counter()
    run = fly(ref, params, wind, dt)
    wall = time.perf_counter() - wall
    xy = run["x"][:, :2]
    cross, nearest = polyline_distance(poly, xy)
    worst = int(np.argmax(cross))
    _, _, _, kappa = ref.geometry(np.array([poly_s[nearest[worst]]]))
    to_goal = np.linalg.norm(xy - goal, axis=1)
    speed = np.linalg.norm(run["v"], axis=1)
    t_goal = first_time_after_which(run["t"], to_goal <= GOAL_RADIUS)
    t_settle = first_time_after_which(run["t"], (to_goal <= SETTLE_RADIUS) & (speed <= SETTLE_SPEED))

    # In 3D: the flown path against every building as tall as its lowest point, the plan
    # against those bppt keeps (as tall as the altitude or more).
    rects, c = blocking(mp, float(np.min(run["x"][:, 2]))), mp["clearance"]
    planned = blocking(mp, mp["altitude"])
    touched = segments_hit_rects(xy, rects)
    in_clear = segments_hit_rects(xy, rects, c) if c > 0 else touched
    plan_touch = segments_hit_rects(poly, planned)
    d_plan, _ = least_distance(poly, planned)
    d_flown, d_at = least_distance(xy, rects)

    # The profile's own limits checked on our rebuilt curve, sampled densely in time.
    ts = np.linspace(0.0, ref.duration, max(2, int(ref.duration / 0.005)))
    s, v, a = ref.profile(ts)
    _, _, _, k_s = ref.geometry(s)
    lim = plan["limits"]
    ratio = {}
    for key, val in (
        ("max_speed", v),
        ("max_turn_rate", np.abs(k_s) * v),
        ("max_lateral_accel", np.abs(k_s) * v**2),
        ("max_accel", np.abs(a)),
    ):
        if isinstance(lim.get(key), (int, float)) and lim[key] > 0:
            ratio[key] = float(np.max(val) / lim[key])

    return {
        "name": name,
        "wind": list(wind),
        "length_m": ref.length,
        "length_rel_diff_vs_bppt": length_err,
        "duration_s": plan["duration"],
        "cross_max_m": float(cross.max()),
        "cross_median_m": float(np.median(cross)),
        "cross_p95_m": float(np.percentile(cross, 95)),
        "worst_at_s_m": float(poly_s[nearest[worst]]),
        "worst_at_t_s": float(run["t"][worst]),
        "worst_curvature_per_m": float(abs(kappa[0])),
        "worst_phase": phase_at(ref, poly_s[nearest[worst]]),
        "worst_near_slow_section": slow_section_near(plan, poly_s[nearest[worst]], scale),
        "track_err_max_m": float(np.max(np.linalg.norm(run["x"] - run["ref"], axis=1))),
        "alt_err_max_m": float(np.max(np.abs(run["x"][:, 2] - mp["altitude"]))),
        "touches_building": len(touched) > 0,
        "buildings_touched": len(touched),
        "enters_clearance_box": len(in_clear) > 0,
        "clearance_m": c,
        "plan_touches_building": len(plan_touch) > 0,
        "least_dist_plan_m": d_plan,
        "least_dist_flown_m": d_flown,
        "least_dist_flown_at_t_s": None if d_at is None else float(run["t"][d_at]),
        "reached_goal": bool(to_goal[-1] <= GOAL_RADIUS),
        "final_dist_to_goal_m": float(to_goal[-1]),
        "t_within_1m_s": t_goal,
        "t_settled_s": t_settle,
        "max_speed_flown": float(speed.max()),
        "max_tilt_deg": run["tilt_deg"],
        "max_motor_cmd_frac": run["motor_frac"],
        "profile_limit_ratios": ratio,
        "steps": len(run["t"]),
        "wall_s": wall,
    }


def fmt(x, nd=2):
    return "-" if x is None else f"{x:.{nd}f}"


def row(r):
    return (
        f"| {r['name']} | {fmt(r['wind'][0], 1)},{fmt(r['wind'][1], 1)} | {r['length_m']:.0f} | "
        f"{r['duration_s']:.1f} | {fmt(r['t_settled_s'], 1)} | {r['cross_max_m']:.3f} | "
        f"{r['cross_median_m']:.3f} | {r['cross_p95_m']:.3f} | {r['worst_at_s_m']:.0f} "
        f"({r['worst_phase']}{', near ' + r['worst_near_slow_section'] if r['worst_near_slow_section'] else ''}, "
        f"κ {r['worst_curvature_per_m']:.2f}) | {r['alt_err_max_m']:.3f} | "
        f"{r['least_dist_plan_m']:.2f} / {r['least_dist_flown_m']:.2f} | "
        f"{'YES' if r['touches_building'] else 'no'} | {'yes' if r['enters_clearance_box'] else 'no'} | "
        f"{'yes' if r['reached_goal'] else 'NO'} |"
    )


HEADER = (
    "| plan | wind m/s | length m | profile s | settled s | cross max m | median m | p95 m | "
    "worst at s m | alt err m | least dist plan / flown m | touches | in clearance box | goal |\n"
    "|---|---|---|---|---|---|---|---|---|---|---|---|---|---|"
)


HEADER2 = (
    "| plan | wind m/s | profile s | within 1 m s | settled s | lag max m | tilt max ° | "
    "motor max | v/v_max | κv/u_max | κv²/a_lat | \\|a\\|/a_max |\n"
    "|---|---|---|---|---|---|---|---|---|---|---|---|"
)


def row2(r):
    lim = r["profile_limit_ratios"]
    cells = [fmt(lim.get(k), 4) for k in ("max_speed", "max_turn_rate", "max_lateral_accel", "max_accel")]
    return (
        f"| {r['name']} | {fmt(r['wind'][0], 1)},{fmt(r['wind'][1], 1)} | {r['duration_s']:.1f} | "
        f"{fmt(r['t_within_1m_s'], 1)} | {fmt(r['t_settled_s'], 1)} | {r['track_err_max_m']:.2f} | "
        f"{r['max_tilt_deg']:.0f} | {r['max_motor_cmd_frac']:.2f} | " + " | ".join(cells) + " |"
    )


def tables(results):
    """Both markdown tables of a list of results, one block per wind."""
    out = []
    winds = []
    for r in results:
        if r["wind"] not in winds:
            winds.append(r["wind"])
    for w in winds:
        rs = [r for r in results if r["wind"] == w]
        out.append(f"Wind ({', '.join(fmt(x, 2) for x in w)}) m/s:\n")
        out.append(HEADER + "\n" + "\n".join(row(r) for r in rs) + "\n")
        out.append(HEADER2 + "\n" + "\n".join(row2(r) for r in rs) + "\n")
    return "\n".join(out)


def main(argv):
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("files", nargs="*", help="MAP.json PLAN.json pairs")
    ap.add_argument("--wind", default="0,0,0", help="constant wind WX,WY,WZ in m/s (default 0,0,0)")
    ap.add_argument("--vehicle", default="hummingbird", help="hummingbird (default) or crazyflie")
    ap.add_argument("--dt", type=float, default=0.01, help="simulation step, s (default 0.01)")
    ap.add_argument("--name", action="append", default=[], help="a name per pair (repeat)")
    ap.add_argument("--json", help="append the results as JSON lines to this file")
    ap.add_argument("--header", action="store_true", help="print the table's header first")
    ap.add_argument("--header-only", action="store_true", help="print the table's header, fly nothing")
    ap.add_argument("--tables", metavar="RESULTS.jsonl", help="print the tables of earlier results, fly nothing")
    args = ap.parse_intermixed_args(argv)
    if args.tables:
        try:
            results = [json.loads(line) for line in open(args.tables, encoding="utf-8") if line.strip()]
        except (OSError, json.JSONDecodeError) as e:
            raise InputError(f"--tables: {args.tables}: {e}") from None
        print(tables(results))
        return 0
    if args.header_only:
        print(HEADER)
        return 0
    if not args.files or len(args.files) % 2:
        raise InputError("give MAP.json PLAN.json pairs")
    try:
        wind = tuple(float(w) for w in args.wind.split(","))
    except ValueError:
        wind = ()
    if len(wind) != 3 or not all(math.isfinite(w) for w in wind):
        raise InputError(f"--wind: {args.wind!r} is not WX,WY,WZ")
    if not (0 < args.dt <= 0.05):
        raise InputError(f"--dt: {args.dt} is not in (0, 0.05] s")
    params = vehicle_params(args.vehicle)
    pairs = list(zip(args.files[0::2], args.files[1::2]))
    if args.header:
        print(HEADER)
    touched = False
    for n, (mpath, ppath) in enumerate(pairs):
        mp = parse_map(load_json(mpath), mpath)
        plan = parse_plan(load_json(ppath), ppath)
        name = args.name[n] if n < len(args.name) else mp["name"]
        r = measure(name, mp, plan, params, wind, args.dt)
        r["vehicle"] = args.vehicle
        print(row(r), flush=True)
        if args.json:
            with open(args.json, "a", encoding="utf-8") as f:
                f.write(json.dumps(r) + "\n")
        if r["touches_building"]:
            touched = True
            print(f"fly-rotorpy: {name}: the flown path touches {r['buildings_touched']} building(s)", file=sys.stderr)
    return 1 if touched else 0


if __name__ == "__main__":
    try:
        sys.exit(main(sys.argv[1:]))
    except InputError as e:
        print(f"fly-rotorpy: {e}", file=sys.stderr)
        sys.exit(2)
