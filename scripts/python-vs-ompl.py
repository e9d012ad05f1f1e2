"""bppt's Python package beside OMPL's Python bindings on one map, notebook style
(docs/python.md shows it and what it printed).

    target/ompl-venv/bin/python scripts/python-vs-ompl.py [MAP] [SEEDS]

Both plan from the map's start to its goal around the buildings that reach its flight
altitude, in the same process, seed by seed in alternation so that both are timed seconds
apart (OMPL's state validity checker is a Python function, as a notebook's would be, and
dominates its time: docs/comparison.md has the C++ comparison): bppt's default (certified: a curve proven clear and flyable by the 5 m/s, 1 rad/s
multirotor), OMPL's RRT-Connect in the Dubins space of the same turn radius (5 m: the peer
whose paths have bounded curvature) and plane RRT-Connect followed by OMPL's path
simplification (its corners unbounded). OMPL's motion check is its discrete one, every 0.25 m.
"""

import json
import statistics
import sys
import time

import numpy as np
from ompl import base as ob
from ompl import geometric as og
from ompl import util as ou

import bppt

MAP = sys.argv[1] if len(sys.argv) > 1 else "maps/paper-area-2.json"
SEEDS = int(sys.argv[2]) if len(sys.argv) > 2 else 20
TIME_LIMIT_S = 5.0

m = json.load(open(MAP))
alt = m.get("altitude", 0)
grow = m.get("clearance", 0)
boxes = np.array([[o["x"] - grow, o["y"] - grow, o["x"] + o["w"] + grow, o["y"] + o["h"] + grow]
                  for o in m["obstacles"] if o.get("height") is None or o["height"] >= alt])


def free(x, y):
    inside = (boxes[:, 0] < x) & (x < boxes[:, 2]) & (boxes[:, 1] < y) & (y < boxes[:, 3])
    return 0 <= x <= m["width"] and 0 <= y <= m["height"] and not inside.any()


def ompl_plan(space, simplify):
    ss = og.SimpleSetup(space)
    se2 = isinstance(space, ob.DubinsStateSpace)
    ss.setStateValidityChecker((lambda s: free(s.getX(), s.getY())) if se2 else (lambda s: free(s[0], s[1])))
    si = ss.getSpaceInformation()
    si.setStateValidityCheckingResolution(0.25 / space.getMaximumExtent())
    start, goal = space.allocState(), space.allocState()
    if se2:
        # Free headings are not offered: both face the goal, as a first try would.
        heading = float(np.arctan2(m["goal"][1] - m["start"][1], m["goal"][0] - m["start"][0]))
        start.setXY(*m["start"]); start.setYaw(heading)
        goal.setXY(*m["goal"]); goal.setYaw(heading)
    else:
        start[0], start[1] = m["start"]
        goal[0], goal[1] = m["goal"]
    ss.setStartAndGoalStates(start, goal, 0.5)
    ss.setPlanner(og.RRTConnect(si))
    t0 = time.perf_counter()
    solved = ss.solve(TIME_LIMIT_S)
    exact = bool(solved) and ss.haveExactSolutionPath()
    if exact and simplify:
        ss.simplifySolution()
    ms = (time.perf_counter() - t0) * 1e3
    return exact, ms, ss.getSolutionPath().length() if exact else float("nan")


def bounds(space):
    b = ob.RealVectorBounds(2)
    b.setLow(0, 0); b.setHigh(0, m["width"]); b.setLow(1, 0); b.setHigh(1, m["height"])
    space.setBounds(b)
    return space


ou.setLogLevel(ou.LOG_WARN)
# OMPL's seed is set once, before its first draw (it refuses a new one after); bppt's per plan.
ou.RNG.setSeed(1)
dubins = bounds(ob.DubinsStateSpace(5.0))
plane = bounds(ob.RealVectorStateSpace(2))
rows = {"bppt (certified, flyable curve)": [], "OMPL RRT-Connect, Dubins r = 5 m": [], "OMPL RRT-Connect + simplify, plane": []}
text = open(MAP).read()
for seed in range(1, SEEDS + 1):
    t0 = time.perf_counter()
    r = bppt.plan(text, seed=seed)
    ms = (time.perf_counter() - t0) * 1e3
    rows["bppt (certified, flyable curve)"].append((r["status"] == "found" and r["stats"]["flyable"], ms, r["stats"]["length"]))
    rows["OMPL RRT-Connect, Dubins r = 5 m"].append(ompl_plan(dubins, False))
    rows["OMPL RRT-Connect + simplify, plane"].append(ompl_plan(plane, True))

print(f"{MAP}, {SEEDS} seeds, each planner called from Python (times include the call)")
print("| planner | solved | median ms | median length m |")
print("|---|---|---|---|")
for name, runs in rows.items():
    ok = [x for x in runs if x[0]]
    med = lambda i: statistics.median(x[i] for x in ok) if ok else float("nan")
    print(f"| {name} | {len(ok)} / {len(runs)} | {med(1):.2f} | {med(2):.1f} |")
