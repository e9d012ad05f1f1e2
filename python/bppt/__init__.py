"""bppt: B-PPT path planning for small UAVs (Babiarz & Jaskot) from Python.

Plans flyable, proven-clear B-spline paths over a map of buildings with the Rust core (the
same plans as the ``bppt`` CLI), flies them with the paper's UAV models, imports building
footprints and grids, and exports missions::

    import bppt
    r = bppt.plan("maps/paper-area-2.json", seed=7)          # a path, a dict or JSON text
    r["status"], r["stats"]["length"], r["stats"]["flight_time_s"]
    r["spline"]["control_points"]                             # numpy array, shape (n, 2)
    xy = bppt.curve_points(r["spline"], 200)                  # points along the curve
    f = bppt.fly(r["spline"], "maps/paper-area-2.json")       # f["trajectory"]: (rows, columns)
    text, notes = bppt.export(map_with_origin, r["spline"], "plan")

Every error is a :class:`BpptError` (a ``ValueError``) whose message is the core's text.
"""

from __future__ import annotations

import json
import os
from typing import Any, Mapping, Union

import numpy as np

from . import _core
from ._core import BpptError

__all__ = [
    "BpptError",
    "plan",
    "fly",
    "import_file",
    "export",
    "vehicles",
    "curve_points",
    "__version__",
]

__version__: str = _core.version()

MapLike = Union[str, "os.PathLike[str]", Mapping[str, Any]]


def _map_text(map: MapLike) -> str:
    """A map's JSON text: of a dict, of a file at a path, or the JSON text itself."""
    if isinstance(map, Mapping):
        return json.dumps(_plain(map))
    if isinstance(map, os.PathLike) or (isinstance(map, str) and not map.lstrip().startswith("{")):
        with open(map, encoding="utf-8") as f:
            return f.read()
    if isinstance(map, str):
        return map
    raise TypeError(f"map must be a dict, a path or JSON text, got {type(map).__name__}")


def _plain(value: Any) -> Any:
    """``value`` with numpy arrays and scalars as lists and floats, for JSON."""
    if isinstance(value, np.ndarray):
        return value.tolist()
    if isinstance(value, np.generic):
        return value.item()
    if isinstance(value, Mapping):
        return {k: _plain(v) for k, v in value.items()}
    if isinstance(value, (list, tuple)):
        return [_plain(v) for v in value]
    return value


def _options(options: Mapping[str, Any]) -> str:
    return json.dumps(_plain({k: v for k, v in options.items() if v is not None}))


def _spline_text(spline: Mapping[str, Any]) -> str:
    if not isinstance(spline, Mapping):
        raise TypeError(f"spline must be a dict with degree, knots and control_points, got {type(spline).__name__}")
    keys = ("degree", "knots", "control_points")
    return json.dumps(_plain({k: spline[k] for k in keys if k in spline}))


def _spline_arrays(spline: dict[str, Any] | None) -> dict[str, Any] | None:
    if spline is None:
        return None
    return {
        "degree": spline["degree"],
        "knots": np.asarray(spline["knots"], dtype=float),
        "control_points": np.asarray(spline["control_points"], dtype=float).reshape(-1, 2),
    }


def plan(map: MapLike, **request: Any) -> dict[str, Any]:
    """Plans on ``map`` (a path, a dict or JSON text) with the request's fields as keywords
    (``samples, step, seed, degree, criterion, subarea_samples, mode, max_iterations,
    neighbours, margin, speed, max_turn_rate, min_speed, max_accel, max_lateral_accel,
    max_climb_rate, max_descent_rate, max_vertical_accel, min_altitude, max_altitude,
    roof_clearance, start_speed, end_speed``; ``vehicle="fixed-wing"`` takes a named vehicle's limits,
    keywords given beside it override them). Unknown keywords are refused.

    Returns the ``bppt plan --json`` contract: ``status``, ``reason`` (when not found),
    ``spline`` (``degree``, ``knots`` as an array, ``control_points`` as an ``(n, 2)`` array;
    ``scipy.interpolate.BSpline(knots, control_points, degree)`` is the curve), ``profile``
    (the speed along it) and ``stats``.
    """
    kind = request.pop("vehicle", None)
    if kind is not None:
        presets = vehicles()
        if kind not in presets:
            raise BpptError(f"vehicle must be one of {', '.join(presets)}, got {kind!r}")
        request = {**presets[kind], **request}
    if request.get("trace"):
        raise BpptError("trace is for the page's animation: not offered in Python")
    out = json.loads(_core.plan(_map_text(map), _options(request)))
    out["spline"] = _spline_arrays(out.get("spline"))
    return out


def fly(spline: Mapping[str, Any], map: MapLike, **flight: Any) -> dict[str, Any]:
    """Flies ``spline`` over ``map``'s buildings with the UAV model of eq. (8), (9) or (10)
    (``model="eq10"``, the default; ``speed``, ``max_turn_rate``, ``dt``, ...). A flight of one
    of the last 16 plans' curves at its plan's cruise speed follows that plan's speed profile;
    at any speed it flies that plan's height profile ``h(s)`` when it has one (eq. (8)'s height
    loop commanded by it), checked in 3D against every building, reported in ``vertical``.

    Returns the flight with ``trajectory`` as an array of rows ``[t, x, y, psi, u]`` (then
    ``v, h`` for eq. (8) and a profiled flight or height profile), ``columns`` naming them, and
    ``timing["profile"]`` as a dict of arrays.
    """
    out = json.loads(_core.fly(_spline_text(spline), _map_text(map), _options(flight)))
    rows = out["trajectory"]
    width = len(rows[0]) if rows else 5
    out["trajectory"] = np.asarray(rows, dtype=float).reshape(-1, width)
    out["columns"] = ["t", "x", "y", "psi", "u", "v", "h"][:width]
    samples = out["timing"]["profile"]
    names = samples[0].keys() if samples else []
    out["timing"]["profile"] = {
        k: np.asarray([np.nan if s[k] is None else s[k] for s in samples], dtype=float) for k in names
    }
    return out


def import_file(path: Union[str, "os.PathLike[str]"], *, cell: float | None = None,
                cover: str | None = None, origin: tuple[float, float] | None = None) -> dict[str, Any]:
    """Imports building footprints (``.geojson``/``.json``), a Moving AI grid (``.map``) or
    an occupancy image (``.png``), told by the extension, into a new map (a dict); with no
    start and goal in the file, both are put in the largest piece of free space."""
    return json.loads(_core.import_file(os.fspath(path), _options({"cell": cell, "cover": cover, "origin": origin})))


def export(map: MapLike, spline: Mapping[str, Any], format: str,
           height: Mapping[str, Any] | None = None, **options: Any) -> tuple[str, list[str]]:
    """Exports ``spline`` on ``map`` as ``format``: ``plan`` (a QGroundControl mission),
    ``wpl``, ``geojson``, ``svg`` or ``csv`` (the flight), with the mission options as
    keywords (``tolerance``, ``spacing``, ``speed``, ``max_turn_rate``, ``vehicle``
    (``multirotor``, ``fixed_wing``), ``end``, ``yaw``, ``fence_vertices``, ...). ``height``
    is the plan's ``height`` (``r.get("height")``) where it climbs over buildings: the
    mission then flies that profile. Returns the file's text and what the autopilot will do
    with it, in sentences."""
    h = None if height is None else json.dumps(_plain(height))
    return _core.export(_map_text(map), _spline_text(spline), format, _options(options), h)


def vehicles() -> dict[str, dict[str, float]]:
    """The named vehicles (``multirotor``, ``fixed-wing``, ``constant``) and their limits."""
    return json.loads(_core.vehicles())


def curve_points(spline: Mapping[str, Any], n: int = 200) -> np.ndarray:
    """``n`` points of the clamped B-spline at parameters equally spaced over its domain, an
    ``(n, 2)`` array (de Boor's algorithm, no scipy needed)."""
    k = int(spline["degree"])
    t = np.asarray(spline["knots"], dtype=float)
    c = np.asarray(spline["control_points"], dtype=float).reshape(-1, 2)
    if n < 2:
        raise BpptError(f"n must be at least 2, got {n}")
    us = np.linspace(t[k], t[len(c)], n)
    out = np.empty((n, 2))
    for j, u in enumerate(us):
        # The span holding u (the last non-empty one at the end of the domain).
        i = min(max(int(np.searchsorted(t, u, side="right")) - 1, k), len(c) - 1)
        d = c[i - k:i + 1].copy()
        for r in range(1, k + 1):
            for m in range(k, r - 1, -1):
                lo, hi = t[i - k + m], t[i + 1 + m - r]
                a = 0.0 if hi == lo else (u - lo) / (hi - lo)
                d[m] = (1 - a) * d[m - 1] + a * d[m]
        out[j] = d[k]
    return out
