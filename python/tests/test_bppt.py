"""The Python package as its users get it (installed from the wheel by scripts/build-python.sh):
plans equal to the native CLI's, the curve as numpy arrays checked against an independent
evaluation, flights, imports, exports and errors with the core's text.

    BPPT_REPO=... BPPT_BIN=.../bppt target/python-venv/bin/python -m pytest python/tests
"""

import json
import math
import os
import subprocess
from pathlib import Path

import numpy as np
import pytest

import bppt

REPO = Path(os.environ.get("BPPT_REPO", Path(__file__).resolve().parents[2]))
BIN = os.environ.get("BPPT_BIN")
MAPS = REPO / "maps"
SHARED = REPO.parent / "shared" / "data"
REL = 1e-8


def native(map_name, *args):
    """The native CLI's ``plan --json``."""
    if not BIN:
        pytest.skip("BPPT_BIN names no native bppt to compare with")
    out = subprocess.run([BIN, "plan", str(MAPS / map_name), "--json", *args], check=True, capture_output=True, text=True)
    return json.loads(out.stdout)


def assert_close(a, b, path="plan"):
    """``a`` within REL of ``b``: the native and this build may round libm calls apart."""
    if isinstance(b, bool) or b is None or isinstance(b, str):
        assert a == b, path
    elif isinstance(b, (int, float)):
        assert abs(float(a) - b) <= REL * max(1.0, abs(b)), f"{path}: {a} against {b}"
    elif isinstance(b, list):
        a = list(a)
        assert len(a) == len(b), f"{path}: {len(a)} items against {len(b)}"
        for i, (x, y) in enumerate(zip(a, b)):
            assert_close(x, y, f"{path}[{i}]")
    elif isinstance(b, dict):
        assert sorted(a) == sorted(b), f"{path}: its fields"
        for k in b:
            assert_close(a[k], b[k], f"{path}.{k}")


def assert_same_plan(r, n):
    assert r["status"] == n["status"]
    assert r.get("reason") == n.get("reason")
    stats = {k: v for k, v in r["stats"].items() if k != "plan_ms"}
    nstats = {k: v for k, v in n["stats"].items() if k != "plan_ms"}
    for k in ("samples", "free_samples", "positions_used", "iterations", "removed", "roadmap_nodes", "roadmap_edges"):
        assert stats[k] == nstats[k], k
    assert_close(stats, nstats, "stats")
    s, ns = r["spline"], n["spline"]
    assert s["degree"] == ns["degree"]
    assert isinstance(s["control_points"], np.ndarray) and s["control_points"].shape == (len(ns["control_points"]), 2)
    assert isinstance(s["knots"], np.ndarray) and s["knots"].dtype == np.float64
    assert_close(s["knots"].tolist(), ns["knots"], "knots")
    assert_close(s["control_points"].tolist(), ns["control_points"], "control_points")
    assert ("profile" in r) == ("profile" in n)
    if "profile" in n:
        assert_close(r["profile"]["duration_s"], n["profile"]["duration_s"], "profile.duration_s")
        assert r["profile"]["limits"] == n["profile"]["limits"]


def test_version_is_the_crate_version():
    cargo = (REPO / "Cargo.toml").read_text()
    version = next(line.split('"')[1] for line in cargo.splitlines() if line.startswith("version = "))
    assert bppt.__version__ == version


def test_certified_plan_is_the_native_cli_plan_with_numpy_arrays():
    r = bppt.plan(MAPS / "paper-area-2.json", seed=7)
    assert_same_plan(r, native("paper-area-2.json", "--seed", "7"))
    assert r["status"] == "found" and r["stats"]["flyable"]
    assert r["stats"]["flight_time_s"] == r["profile"]["duration_s"]
    assert r["stats"]["plan_ms"] > 0


def test_paper_mode_and_a_named_vehicle_plan_as_the_cli():
    m = json.loads((MAPS / "paper-area-1.json").read_text())
    r = bppt.plan(m, mode="paper", samples=200, step=5, seed=7)
    assert_same_plan(r, native("paper-area-1.json", "--mode", "paper", "--samples", "200", "--step", "5", "--seed", "7"))
    f = bppt.plan(MAPS / "paper-area-2.json", seed=2, vehicle="fixed-wing")
    assert_same_plan(f, native("paper-area-2.json", "--seed", "2", "--vehicle", "fixed-wing"))
    assert f["profile"]["min_speed"] >= 9 - 1e-9
    assert bppt.vehicles()["fixed-wing"]["min_speed"] == 9
    # The vertical limits and the band map as the CLI's options do.
    fw = bppt.vehicles()["fixed-wing"]
    assert (fw["max_climb_rate"], fw["min_altitude"], fw["max_altitude"], fw["roof_clearance"]) == (2.5, 30, 120, 10)
    with pytest.raises(bppt.BpptError, match=r"max_altitude must be a height in \[30, 10000\] m"):
        bppt.plan(MAPS / "paper-area-2.json", vehicle="fixed-wing", max_altitude=20)


def test_the_curve_from_the_arrays_starts_and_ends_at_start_and_goal_and_has_the_reported_length():
    m = json.loads((MAPS / "paper-area-2.json").read_text())
    r = bppt.plan(m, seed=3)
    xy = bppt.curve_points(r["spline"], 20001)
    assert np.allclose(xy[0], m["start"], atol=1e-9) and np.allclose(xy[-1], m["goal"], atol=1e-9)
    # The polyline through 20,001 parameter-spaced points, from below: within 1e-4 of the length.
    chord = np.hypot(*np.diff(xy, axis=0).T).sum()
    assert chord <= r["stats"]["length"] + 1e-9
    assert abs(chord - r["stats"]["length"]) < 1e-4 * r["stats"]["length"]
    # Every point stays clear of every blocking footprint by what the plan proved it keeps,
    # but for those a plan in 3D flies over (at least its roof clearance above their roofs).
    kept = r["stats"]["clearance_kept"]
    over = set(r.get("height", {}).get("overflown", []))
    if over:
        assert r["height"]["roof_margin"] >= bppt.vehicles()["multirotor"]["roof_clearance"] - 1e-9
    for i, o in enumerate(m["obstacles"]):
        if i in over:
            continue
        dx = np.maximum(np.maximum(o["x"] - xy[:, 0], xy[:, 0] - (o["x"] + o["w"])), 0)
        dy = np.maximum(np.maximum(o["y"] - xy[:, 1], xy[:, 1] - (o["y"] + o["h"])), 0)
        assert np.hypot(dx, dy).min() >= kept - 1e-6


def test_curve_points_is_de_boor_on_a_closed_form():
    # A clamped quadratic with one segment is the Bézier curve (1-u)^2 P0 + 2u(1-u) P1 + u^2 P2.
    spline = {"degree": 2, "knots": [0, 0, 0, 1, 1, 1], "control_points": [[0, 0], [1, 2], [3, 0]]}
    u = np.linspace(0, 1, 11)[:, None]
    p = np.array([[0, 0], [1, 2], [3, 0]], dtype=float)
    expected = (1 - u) ** 2 * p[0] + 2 * u * (1 - u) * p[1] + u**2 * p[2]
    assert np.allclose(bppt.curve_points(spline, 11), expected, atol=1e-12)


def test_fly_follows_the_profile_and_returns_the_trajectory_as_an_array():
    path = MAPS / "paper-area-2.json"
    r = bppt.plan(path, seed=7)
    bppt.plan(path, seed=7, vehicle="fixed-wing")   # another plan between: r's profile is kept
    f = bppt.fly(r["spline"], path, speed=5)
    assert f["trajectory"].shape[1] == len(f["columns"]) == 7
    assert f["reached_goal"] and f["collision_free"]
    assert f["profile_duration_s"] == r["stats"]["flight_time_s"]
    t, v = f["trajectory"][:, 0], f["trajectory"][:, 5]
    assert np.all(np.diff(t) > 0) and v.max() <= 5 + 1e-9
    assert abs(t[-1] - f["duration_s"]) < 0.1
    assert set(f["timing"]["profile"]) >= {"s", "time", "curvature"}
    # Another speed: a constant-speed eq. (10) flight, five columns.
    g = bppt.fly(r["spline"], path, speed=4)
    assert g["trajectory"].shape[1] == 5 and "profile_duration_s" not in g


def test_a_plan_over_a_building_is_flown_and_exported_at_its_height_profile():
    # Issue 28: a 40 m box across the line at 20 m; the default multirotor climbs over it.
    m = {"version": 1, "width": 300, "height": 300, "start": [20, 150], "goal": [280, 150], "altitude": 20,
         "obstacles": [{"x": 120, "y": 20, "w": 60, "h": 260, "height": 40}]}
    r = bppt.plan(m)
    top = r["height"]["top_altitude"]
    for model in ["eq8", "eq9", "eq10"]:
        f = bppt.fly(r["spline"], m, speed=5, max_turn_rate=1, model=model)
        assert f["collision_free"] and f["reached_goal"], model
        assert f["columns"][-1] == "h" and f["vertical"]["max_height_error"] < 1
        x, h = f["trajectory"][:, 1], f["trajectory"][:, 6]
        over = h[(x >= 120) & (x <= 180)]
        assert over.size > 50 and over.min() >= 45 - 1e-3 and h.max() <= top + 1, model
        assert abs(h[0] - 20) < 1e-9 and abs(h[-1] - 20) < 0.1
    text, notes = bppt.export(m, r["spline"], "csv")
    assert text.startswith("t,x,y,psi,u,h\n") and any("touching no building" in n for n in notes)


def test_import_file_and_export():
    grid = REPO / "target" / "python-test.map"
    grid.write_text("type octile\nheight 4\nwidth 6\nmap\n......\n..@@..\n..@@..\n......\n")
    m = bppt.import_file(grid, cell=5)
    assert (m["width"], m["height"], len(m["obstacles"])) == (30, 20, 1)
    r = bppt.plan(m, seed=1)
    assert r["status"] == "found"
    with pytest.raises(bppt.BpptError, match="latitude and longitude"):
        bppt.export(m, r["spline"], "plan")
    m["origin"] = {"lat": 60.17, "lon": 24.94}
    text, notes = bppt.export(m, r["spline"], "plan", end="rtl")
    mission = json.loads(text)
    assert mission["fileType"] == "Plan" and notes and all(isinstance(n, str) for n in notes)
    svg, _ = bppt.export(m, r["spline"], "svg")
    assert svg.lstrip().startswith("<svg") or svg.lstrip().startswith("<?xml")


def test_a_plan_over_a_building_exports_a_mission_that_climbs_over_it():
    # A 40 m block across a 260 m line flown at 20 m: the default multirotor climbs over it.
    m = {"version": 1, "width": 300, "height": 300, "start": [20, 150], "goal": [280, 150],
         "altitude": 20, "origin": [60.17, 24.94],
         "obstacles": [{"x": 120, "y": 20, "w": 60, "h": 260, "height": 40}]}
    r = bppt.plan(m)
    assert r["height"]["overflown"] == [0]
    text, notes = bppt.export(m, r["spline"], "wpl", height=r["height"])
    rows = [line.split("\t") for line in text.splitlines()[2:]]
    alts = [float(f[10]) for f in rows if f[3] == "16"]
    assert max(alts) >= 45.0, alts
    assert any(n.startswith("Climbs over 1 building(s)") for n in notes)
    # Without the height argument the last plan of this curve gives it: the same climb.
    same, _ = bppt.export(m, r["spline"], "wpl")
    assert same == text
    with pytest.raises(bppt.BpptError, match="height: .*cubic"):
        bppt.export(m, r["spline"], "plan", height={"spline": {"degree": 2, "knots": [0, 0, 0, 1, 1, 1],
                                                                "control_values": [1, 2, 3]}, "overflown": [0]})


@pytest.mark.skipif(not (SHARED / "osm-helsinki").is_dir(), reason="the shared Helsinki buildings are absent")
def test_the_shared_helsinki_buildings_import_and_plan_with_no_option():
    src = next((SHARED / "osm-helsinki").glob("*.geojson"))
    m = bppt.import_file(src)
    r = bppt.plan(m)
    assert r["status"] == "found" and r["stats"]["flyable"]


def test_errors_are_bppt_errors_with_the_core_text():
    m = json.loads((MAPS / "paper-area-1.json").read_text())
    m["obstacles"] = [{"x": 1, "y": 1, "w": -2, "h": 3}]
    with pytest.raises(bppt.BpptError, match=r"obstacles\[0\]\.w must be > 0, got -2"):
        bppt.plan(m)
    with pytest.raises(bppt.BpptError, match="unknown field `sampels`"):
        bppt.plan(MAPS / "paper-area-1.json", sampels=3)
    with pytest.raises(bppt.BpptError, match="vehicle must be one of"):
        bppt.plan(MAPS / "paper-area-1.json", vehicle="glider")
    with pytest.raises(bppt.BpptError, match="told by the extension"):
        bppt.import_file(MAPS / "README.md")
    with pytest.raises(ValueError, match="version is missing"):
        bppt.plan({"width": 10, "height": 10, "start": [1, 1], "goal": [9, 9], "obstacles": []})
    with pytest.raises(bppt.BpptError, match="spline"):
        bppt.fly({"degree": 3, "knots": [0, 1], "control_points": []}, MAPS / "paper-area-1.json")
    with pytest.raises(FileNotFoundError):
        bppt.plan(REPO / "maps" / "no-such-map.json")
    assert math.isfinite(bppt.plan(MAPS / "paper-area-1.json", seed=1)["stats"]["length"])
