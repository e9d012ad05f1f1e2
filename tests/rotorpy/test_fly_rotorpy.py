"""Checks of scripts/fly-rotorpy.py against closed forms, and two short RotorPy flights.

Run: target/rotorpy-venv/bin/python tests/rotorpy/test_fly_rotorpy.py (scripts/fly-rotorpy.sh
runs it first). Plans here are built in the `bppt plan --json` contract by hand: a straight
line (closed-form s(t)) and an L-shaped cubic whose phases come from a plain forward-backward
pass on sampled curvature, written independently of bppt's own.
"""

import importlib.util
import json
import math
import os
import subprocess
import sys
import tempfile

import numpy as np
from scipy.integrate import quad

HERE = os.path.dirname(os.path.abspath(__file__))
SCRIPT = os.path.join(HERE, "..", "..", "scripts", "fly-rotorpy.py")
spec = importlib.util.spec_from_file_location("fly", SCRIPT)
fly = importlib.util.module_from_spec(spec)
spec.loader.exec_module(fly)

LIMITS = {"max_speed": 5.0, "min_speed": 0.0, "max_accel": 3.0, "max_lateral_accel": 4.0, "max_turn_rate": 1.0}


def clamped_knots(n_cp, k):
    inner = np.linspace(0.0, 1.0, n_cp - k + 1)
    return np.concatenate([[0.0] * k, inner, [1.0] * k]).tolist()


def straight_plan(a, b, vmax=5.0, acc=3.0):
    """A degree-1 line from a to b, from rest to rest: trapezoid (or triangle) closed form."""
    length = math.dist(a, b)
    t_up = vmax / acc
    d_up = 0.5 * acc * t_up**2
    if 2 * d_up > length:
        d_up = length / 2
        t_up = math.sqrt(2 * d_up / acc)
        vmax = acc * t_up
    cruise = length - 2 * d_up
    phases = [{"s0": 0.0, "length": d_up, "t0": 0.0, "duration": t_up, "v0": 0.0, "accel": acc}]
    t = t_up
    if cruise > 0:
        phases.append({"s0": d_up, "length": cruise, "t0": t, "duration": cruise / vmax, "v0": vmax, "accel": 0.0})
        t += cruise / vmax
    phases.append({"s0": d_up + cruise, "length": d_up, "t0": t, "duration": t_up, "v0": vmax, "accel": -acc})
    t += t_up
    return plan_json([a, b], 1, phases, t, length)


def plan_json(cps, k, phases, duration, length):
    return {
        "status": "found",
        "spline": {"degree": k, "knots": clamped_knots(len(cps), k), "control_points": [list(map(float, c)) for c in cps]},
        "profile": {"limits": LIMITS, "duration_s": duration, "length": length, "phases": phases, "slow_sections": []},
    }


def forward_backward_plan(cps, k=3, ds=0.02):
    """A cubic through cps with a time-optimal profile from a plain discretised TOPP pass."""
    from scipy.interpolate import BSpline

    q = BSpline(np.array(clamped_knots(len(cps), k)), np.array(cps, float), k)
    u = np.linspace(0, 1, 200001)
    d1, d2 = q.derivative(1)(u), q.derivative(2)(u)
    sp = np.linalg.norm(d1, axis=1)
    s_u = np.concatenate([[0], np.cumsum((sp[1:] + sp[:-1]) / 2 * np.diff(u))])
    length = s_u[-1]
    s = np.linspace(0, length, int(length / ds) + 1)
    ui = np.interp(s, s_u, u)
    d1, d2 = q.derivative(1)(ui), q.derivative(2)(ui)
    kap = np.abs(d1[:, 0] * d2[:, 1] - d1[:, 1] * d2[:, 0]) / np.linalg.norm(d1, axis=1) ** 3
    cap = np.minimum(LIMITS["max_speed"], np.minimum(LIMITS["max_turn_rate"] / np.maximum(kap, 1e-12),
                                                      np.sqrt(LIMITS["max_lateral_accel"] / np.maximum(kap, 1e-12))))
    # Each interval takes the smaller cap of its two ends, so v² is linear in s (constant accel).
    cap2 = np.minimum(cap[:-1], cap[1:]) ** 2
    b = np.zeros(len(s))
    for i in range(len(s) - 1):
        b[i + 1] = min(b[i] + 2 * LIMITS["max_accel"] * (s[i + 1] - s[i]), cap2[i])
    b[-1] = 0.0
    for i in range(len(s) - 2, -1, -1):
        b[i] = min(b[i], b[i + 1] + 2 * LIMITS["max_accel"] * (s[i + 1] - s[i]))
    phases, t = [], 0.0
    for i in range(len(s) - 1):
        h = s[i + 1] - s[i]
        v0, v1 = math.sqrt(b[i]), math.sqrt(b[i + 1])
        dur = 2 * h / (v0 + v1)
        phases.append({"s0": s[i], "length": h, "t0": t, "duration": dur, "v0": v0, "accel": (b[i + 1] - b[i]) / (2 * h)})
        t += dur
    return plan_json(cps, k, phases, t, length), q


def test_straight_closed_form():
    plan = fly.parse_plan(straight_plan([2.0, 3.0], [42.0, 33.0]), "line")
    ref = fly.Reference(plan["spline"], plan["phases"], plan["duration"], 12.0)
    assert abs(ref.length - 50.0) < 1e-9, ref.length
    d = np.array([0.8, 0.6])
    for t in np.linspace(-1.0, plan["duration"] + 1.0, 97):
        te = min(max(t, 0.0), plan["duration"])
        # Closed form of the trapezoid: accelerate 5/3 s, cruise, brake 5/3 s.
        t_up, T = 5.0 / 3.0, plan["duration"]
        if te < t_up:
            s, v, a = 1.5 * te**2, 3.0 * te, 3.0
        elif te < T - t_up:
            s, v, a = 1.5 * t_up**2 + 5.0 * (te - t_up), 5.0, 0.0
        else:
            r = T - te
            s, v, a = 50.0 - 1.5 * r**2, 3.0 * r, -3.0
        if t < 0 or t > T:
            a = 0.0
        f = ref.flat(t)
        assert np.allclose(f["x"], [2.0 + d[0] * s, 3.0 + d[1] * s, 12.0], atol=1e-9), (t, f["x"])
        assert np.allclose(f["x_dot"], [d[0] * v, d[1] * v, 0.0], atol=1e-9), (t, f["x_dot"])
        assert np.allclose(f["x_ddot"], [d[0] * a, d[1] * a, 0.0], atol=1e-9), (t, f["x_ddot"])
        assert abs(f["yaw"] - math.atan2(0.6, 0.8)) < 1e-12 and f["yaw_dot"] == 0.0


def test_cubic_arc_length_and_curvature():
    cps = [[0, 0], [20, 0], [30, 0], [30, 10], [30, 30]]
    plan, q = forward_backward_plan(cps)
    p = fly.parse_plan(plan, "L")
    ref = fly.Reference(p["spline"], p["phases"], p["duration"], 5.0)
    exact, _ = quad(lambda u: np.linalg.norm(q.derivative(1)(u)), 0, 1, limit=200, epsabs=1e-12)
    assert abs(ref.length - exact) < 1e-8, (ref.length, exact)
    # Curvature at the parameter midpoint from the closed form of the parametric curvature.
    u = 0.5
    d1, d2 = q.derivative(1)(u), q.derivative(2)(u)
    kappa = (d1[0] * d2[1] - d1[1] * d2[0]) / np.linalg.norm(d1) ** 3
    s_mid = np.interp(u, ref.u_table, ref.s_table)
    pos, tan, qss, k = ref.geometry(np.array([s_mid]))
    assert np.allclose(pos[0], q(u), atol=1e-9)
    assert abs(k[0] - kappa) < 1e-7, (k[0], kappa)
    assert abs(np.linalg.norm(qss[0]) - abs(kappa)) < 1e-7


def test_segment_box_and_distances():
    box = np.array([0.0, 0.0, 2.0, 1.0])
    P = lambda *a: np.array(a, float).reshape(-1, 2)  # noqa: E731
    assert fly.segment_box_any(P(-1, -1), P(3, 2), box)  # crosses the box
    assert not fly.segment_box_any(P(-1, 1.01), P(3, 1.01), box)  # passes just above
    assert fly.segment_box_any(P(-1, 1.0), P(3, 1.0), box)  # grazes the top edge
    assert not fly.segment_box_any(P(2.5, -1), P(2.5, 3), box)  # vertical, beside it
    assert fly.segment_box_any(P(1, 0.5), P(1, 0.5), box)  # a point inside
    assert not fly.segment_box_any(P(-1, 0.6), P(0.45, 2.05), box)  # cuts past the corner
    rects = np.array([[10.0, 10.0, 12.0, 11.0]])
    pts = np.array([[0.0, 0.0], [5.0, 5.0], [9.0, 12.0], [13.0, 9.0]])
    assert fly.segments_hit_rects(pts, rects) == [0]  # segment 2 -> 3 crosses it
    assert fly.segments_hit_rects(pts[:3], rects) == []
    assert fly.segments_hit_rects(pts[:3], rects, inflate=1.0) == [0]
    d, at = fly.least_distance(pts[:3], rects)
    assert abs(d - math.sqrt(2.0)) < 1e-12 and at == 2
    # Distance to a fine polyline of the unit circle: |r - 1| within the chord sagitta.
    th = np.linspace(0, 2 * np.pi, 20001)
    circle = np.c_[np.cos(th), np.sin(th)]
    q = np.array([[0.0, 0.0], [2.0, 0.0], [0.3, 0.4], [-1.5, 1.5]])
    dist, _ = fly.polyline_distance(circle, q)
    assert np.allclose(dist, np.abs(np.linalg.norm(q, axis=1) - 1.0), atol=1e-7), dist


def run_script(plan, mp, extra=()):
    with tempfile.TemporaryDirectory() as d:
        mpath, ppath, jpath = (os.path.join(d, n) for n in ("map.json", "plan.json", "out.jsonl"))
        with open(mpath, "w") as f:
            json.dump(mp, f)
        with open(ppath, "w") as f:
            json.dump(plan, f)
        res = subprocess.run([sys.executable, SCRIPT, "--json", jpath, *extra, mpath, ppath], capture_output=True, text=True)
        out = [json.loads(line) for line in open(jpath)] if os.path.exists(jpath) else []
    return res, out


def test_flights():
    # An L corner with a building inside the turn, 2.7 m clear of the planned curve: flown, clear.
    plan, _ = forward_backward_plan([[0, 0], [20, 0], [30, 0], [30, 10], [30, 30]])
    mp = {"width": 40, "height": 40, "clearance": 1.0, "altitude": 10.0,
          "obstacles": [{"x": 20.0, "y": 4.0, "w": 5.0, "h": 5.0}]}
    res, out = run_script(plan, mp)
    assert res.returncode == 0, res.stderr
    r = out[0]
    assert not r["plan_touches_building"] and not r["touches_building"], r
    assert r["reached_goal"] and r["cross_max_m"] < 0.5 and r["alt_err_max_m"] < 0.1, r
    assert 2.6 < r["least_dist_plan_m"] < 2.8 and r["least_dist_flown_m"] > 2.0, r
    assert not r["enters_clearance_box"] and r["profile_limit_ratios"]["max_speed"] <= 1 + 1e-9, r
    assert r["duration_s"] < r["t_settled_s"] < r["duration_s"] + 4.0, r
    # A straight plan through a building: the script must say so and exit 1.
    mp2 = {"width": 60, "height": 20, "clearance": 1.0, "obstacles": [{"x": 20.0, "y": 9.0, "w": 2.0, "h": 2.0}]}
    res, out = run_script(straight_plan([2.0, 10.0], [50.0, 10.0]), mp2)
    assert res.returncode == 1 and "touches 1 building" in res.stderr, (res.returncode, res.stderr)
    assert out[0]["plan_touches_building"] and out[0]["touches_building"]
    # Bad input: one line naming what is wrong, exit 2.
    bad = straight_plan([0.0, 0.0], [10.0, 0.0])
    del bad["profile"]
    res, _ = run_script(bad, mp2)
    assert res.returncode == 2 and "no `profile`" in res.stderr and res.stderr.count("\n") == 1, res.stderr


def test_a_building_lower_than_the_flight_blocks_nothing():
    # bppt flies over a building lower than the map's altitude: only the taller one counts.
    mp = fly.parse_map({"altitude": 20, "obstacles": [
        {"x": 0, "y": 0, "w": 5, "h": 5, "height": 12},
        {"x": 10, "y": 0, "w": 5, "h": 5, "height": 30},
        {"x": 20, "y": 0, "w": 5, "h": 5},
    ]}, "m")
    assert fly.blocking(mp, 20.0).tolist() == [[10, 0, 15, 5], [20, 0, 25, 5]]
    assert len(fly.blocking(mp, 11.0)) == 3


if __name__ == "__main__":
    tests = [v for k, v in sorted(globals().items()) if k.startswith("test_")]
    for t in tests:
        t()
        print(f"ok {t.__name__}")
    print(f"{len(tests)} passed")

