"""Every mission export read back by real ground-station parsers.

pymavlink's MAVWPLoader reads the QGC WPL files, MAVSDK's MissionRaw imports both the .plan
(`import_qgroundcontrol_mission_from_string`) and the WPL (`import_mission_planner_mission`),
shapely checks the fence polygons against the building footprints and the path, and the
GeoJSON and CSV are read with the standard library. MAVSDK only imports once it has seen a
vehicle: a pymavlink HEARTBEAT on loopback UDP stands in for one.

Run by scripts/test-missions.sh (which builds bppt and installs the packages when missing).
"""

import csv
import io
import json
import math
import os
import socket
import subprocess
import sys
import threading
import time
import unittest

from pymavlink import mavutil, mavwp
import mavsdk
from mavsdk.plugins.mission_raw.mission_raw import MissionRaw
from shapely.geometry import LineString, Polygon, box

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
BPPT = os.environ.get("BPPT", os.path.join(ROOT, "target", "debug", "bppt"))

NAV_WAYPOINT, LOITER_UNLIM, RTL, LAND, TAKEOFF, CHANGE_SPEED = 16, 17, 20, 21, 22, 178
FENCE_POLYGON_VERTEX_EXCLUSION = 5002
WGS84_A, WGS84_F = 6378137.0, 1 / 298.257223563

# name, map, CLI options, expected vehicle, speed, end, yaw, fence budget, turn rate
CASES = [
    ("atlanta-default", "atlanta.json", [], "multirotor", 5.0, "land", "unchanged", 64, 1.0),
    ("atlanta-fw", "atlanta.json",
     ["--vehicle", "fixed_wing", "--speed", "12", "--max-turn-rate", "0.6", "--end", "loiter",
      "--yaw", "heading", "--samples", "1000"],
     "fixed_wing", 12.0, "loiter", "heading", 64, 0.6),
    ("helsinki-default", "helsinki.json", [], "multirotor", 5.0, "land", "unchanged", 64, 1.0),
    ("helsinki-rtl", "helsinki.json",
     ["--end", "rtl", "--yaw", "heading", "--speed", "7", "--fence-vertices", "128",
      "--home-altitude", "12.5", "--tolerance", "0.25"],
     "multirotor", 7.0, "rtl", "heading", 128, 1.0),
]


def export(map_name, fmt, options):
    out = subprocess.run(
        [BPPT, "export", os.path.join(ROOT, "maps", map_name), "--format", fmt] + options,
        capture_output=True, text=True, check=False)
    if out.returncode != 0:
        raise AssertionError(f"bppt export {map_name} {fmt} {options}: {out.stderr}")
    return out.stdout, out.stderr


class LocalFrame:
    """The map's tangent plane, from the formula in src/io/geo.rs (written anew here)."""

    def __init__(self, origin):
        self.lat0, self.lon0 = origin["lat"], origin["lon"]
        g = math.radians(origin.get("rotation", 0.0))
        self.sin, self.cos = math.sin(g), math.cos(g)
        e2 = WGS84_F * (2 - WGS84_F)
        s = math.sin(math.radians(self.lat0))
        w = math.sqrt(1 - e2 * s * s)
        self.east_r = WGS84_A / w * math.cos(math.radians(self.lat0))
        self.north_r = WGS84_A * (1 - e2) / w ** 3

    def to_geo(self, x, y):
        east = x * self.cos + y * self.sin
        north = y * self.cos - x * self.sin
        return (self.lat0 + math.degrees(north / self.north_r),
                self.lon0 + math.degrees(east / self.east_r))

    def to_local(self, lat, lon):
        east = math.radians(lon - self.lon0) * self.east_r
        north = math.radians(lat - self.lat0) * self.north_r
        return (east * self.cos - north * self.sin, east * self.sin + north * self.cos)


class Vehicle:
    """A HEARTBEAT on loopback UDP, so that MAVSDK sees an autopilot."""

    def __enter__(self):
        with socket.socket(socket.AF_INET, socket.SOCK_DGRAM) as s:
            s.bind(("127.0.0.1", 0))
            port = s.getsockname()[1]
        self.sdk = mavsdk.Mavsdk(mavsdk.Configuration.create_with_component_type(
            mavsdk.ComponentType.GROUND_STATION))
        self.sdk.add_any_connection(f"udpin://127.0.0.1:{port}")
        self.stop = threading.Event()
        link = mavutil.mavlink_connection(f"udpout:127.0.0.1:{port}", source_system=1,
                                          source_component=1)

        def beat():
            while not self.stop.is_set():
                link.mav.heartbeat_send(mavutil.mavlink.MAV_TYPE_QUADROTOR,
                                        mavutil.mavlink.MAV_AUTOPILOT_PX4, 0, 0, 0)
                self.stop.wait(0.2)

        self.thread = threading.Thread(target=beat, daemon=True)
        self.thread.start()
        system = self.sdk.first_autopilot(10.0)
        if system is None:
            raise AssertionError("MAVSDK saw no vehicle on loopback")
        self.mission_raw = MissionRaw(system)
        return self

    def __exit__(self, *exc):
        self.stop.set()
        self.thread.join(2)


def yaw_equal(a, b):
    return (math.isnan(a) and math.isnan(b)) or abs(a - b) < 1e-4


class Missions(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.vehicle = Vehicle().__enter__()
        cls.exports = {}
        for case in CASES:
            name, map_name, options = case[0], case[1], case[2]
            files = {fmt: export(map_name, fmt, options)[0] for fmt in ("plan", "wpl", "geojson", "csv")}
            with open(os.path.join(ROOT, "maps", map_name)) as f:
                files["map"] = json.load(f)
            cls.exports[name] = (case, files)

    @classmethod
    def tearDownClass(cls):
        cls.vehicle.__exit__(None, None, None)

    def each(self):
        return list(self.exports.values())

    def test_wpl_loads_in_pymavlink_as_takeoff_speed_waypoints_end(self):
        for case, files in self.each():
            with self.subTest(case=case[0]):
                _, _, _, vehicle, speed, end, yaw, _, _ = case
                os.makedirs(os.path.join(ROOT, "target", "missions"), exist_ok=True)
                path = os.path.join(ROOT, "target", "missions", f"{case[0]}.waypoints")
                with open(path, "w") as f:
                    f.write(files["wpl"])
                loader = mavwp.MAVWPLoader()
                n = loader.load(path)
                items = [loader.wp(i) for i in range(n)]
                cmds = [w.command for w in items]
                self.assertEqual(cmds[0], NAV_WAYPOINT, "row 0 is home")
                self.assertEqual(cmds[1:3], [TAKEOFF, CHANGE_SPEED])
                ending = {"land": [LAND], "rtl": [NAV_WAYPOINT, RTL], "loiter": [LOITER_UNLIM]}[end]
                self.assertEqual(cmds[-len(ending):], ending)
                self.assertTrue(all(c in (NAV_WAYPOINT, CHANGE_SPEED) for c in cmds[3:n - len(ending)]))
                # Speed changes sit between waypoints, never two in a row, each a new speed
                # on the vehicle's kind of speed, at most the cruise speed and above 0.
                changes = [w for w in items if w.command == CHANGE_SPEED]
                for a, b in zip(cmds, cmds[1:]):
                    self.assertFalse(a == b == CHANGE_SPEED)
                for a, b in zip(changes, changes[1:]):
                    self.assertNotEqual(a.param2, b.param2)
                for w in changes:
                    self.assertEqual(w.param1, 1.0 if vehicle == "multirotor" else 0.0)
                    self.assertTrue(0 < w.param2 <= speed, w.param2)
                    if vehicle == "fixed_wing":
                        self.assertGreaterEqual(w.param2, 9.0, "above the stall margin")
                m = files["map"]
                frame = LocalFrame(m["origin"])
                sx, sy = frame.to_local(items[1].x, items[1].y)
                self.assertLess(math.hypot(sx - m["start"][0], sy - m["start"][1]), 0.01)
                if end != "rtl":
                    gx, gy = frame.to_local(items[-1].x, items[-1].y)
                    self.assertLess(math.hypot(gx - m["goal"][0], gy - m["goal"][1]), 0.01)
                altitude = m.get("altitude", 30.0)
                self.assertEqual(items[1].z, altitude)
                for w in items[3:]:
                    if w.command == NAV_WAYPOINT:
                        self.assertEqual((w.frame, w.z), (3, altitude))
                        self.assertGreaterEqual(w.param2, 1.0, "acceptance radius")
                        if yaw == "unchanged":
                            self.assertTrue(math.isnan(w.param4))
                        else:
                            self.assertTrue(0 <= w.param4 < 360)

    def test_plan_imports_in_mavsdk_with_the_same_items_as_the_wpl(self):
        for case, files in self.each():
            with self.subTest(case=case[0]):
                _, _, _, vehicle, speed, end, yaw, budget, turn = case
                plan = json.loads(files["plan"])
                mi = plan["mission"]
                self.assertEqual(mi["vehicleType"], 2 if vehicle == "multirotor" else 1)
                self.assertEqual(mi["hoverSpeed" if vehicle == "multirotor" else "cruiseSpeed"], speed)
                self.assertEqual(mi["globalPlanAltitudeMode"], 1)
                data = self.vehicle.mission_raw.import_qgroundcontrol_mission_from_string(files["plan"])
                qgc = data.mission_items
                self.assertEqual(len(qgc), len(mi["items"]))
                wpl = self.vehicle.mission_raw.import_mission_planner_mission_from_string(files["wpl"]).mission_items
                self.assertEqual(len(wpl), len(qgc) + 1, "the WPL has home on row 0")
                for a, b in zip(qgc, wpl[1:]):
                    self.assertEqual((a.command, a.frame), (b.command, b.frame))
                    self.assertLessEqual(abs(a.x - b.x), 1)
                    self.assertLessEqual(abs(a.y - b.y), 1)
                    self.assertAlmostEqual(a.z, b.z, places=3)
                    self.assertTrue(yaw_equal(a.param4, b.param4), (a, b))
                    self.assertAlmostEqual(a.param2, b.param2, places=4)
                if end == "loiter" and vehicle == "fixed_wing":
                    self.assertAlmostEqual(qgc[-1].param3, speed / turn, places=6)
                fence = data.geofence_items
                self.assertLessEqual(len(fence), budget)
                self.assertEqual(len(fence), plan["bppt"]["fence"]["vertices"])
                self.assertTrue(all(f.command == FENCE_POLYGON_VERTEX_EXCLUSION for f in fence))
                self.assertEqual(sum(len(p["polygon"]) for p in plan["geoFence"]["polygons"]), len(fence))

    def test_fence_holds_every_kept_footprint_clockwise_and_clear_of_the_path(self):
        for case, files in self.each():
            with self.subTest(case=case[0]):
                plan = json.loads(files["plan"])
                m = files["map"]
                frame = LocalFrame(m["origin"])
                polys = [Polygon([(lon, lat) for lat, lon in p["polygon"]]) for p in plan["geoFence"]["polygons"]]
                self.assertTrue(polys, "a fence is written")
                track = [(it["params"][5], it["params"][4]) for it in plan["mission"]["items"] if it["frame"] == 3]
                line = LineString(track)
                for p in polys:
                    self.assertTrue(p.is_valid)
                    self.assertFalse(p.exterior.is_ccw, "clockwise")
                    self.assertFalse(p.intersects(line), "the path does not enter the fence")
                alt = m.get("altitude", 30.0)
                covered = 0
                for o in m["obstacles"]:
                    if o.get("height") is not None and o["height"] < alt:
                        continue
                    corners = [frame.to_geo(x, y) for x, y in
                               [(o["x"], o["y"]), (o["x"] + o["w"], o["y"]),
                                (o["x"] + o["w"], o["y"] + o["h"]), (o["x"], o["y"] + o["h"])]]
                    footprint = Polygon([(lon, lat) for lat, lon in corners])
                    if any(p.buffer(1e-9).covers(footprint) for p in polys):
                        covered += 1
                meta = plan["bppt"]["fence"]
                self.assertGreaterEqual(covered, meta["obstacles_near"] - meta["dropped_for_budget"] - meta["dropped_on_flown_line"])

    def test_geojson_is_the_missions_path_and_the_csv_flight_ends_at_the_goal(self):
        for case, files in self.each():
            with self.subTest(case=case[0]):
                _, _, _, vehicle, speed, end, _, _, _ = case
                plan = json.loads(files["plan"])
                gj = json.loads(files["geojson"])
                coords = gj["features"][0]["geometry"]["coordinates"]
                nav = [it for it in plan["mission"]["items"] if it["frame"] == 3]
                self.assertEqual(len(coords), len(nav))
                for (lon, lat), it in zip(coords, nav):
                    self.assertAlmostEqual(lon, it["params"][5], places=7)
                    self.assertAlmostEqual(lat, it["params"][4], places=7)
                rows = list(csv.DictReader(io.StringIO(files["csv"])))
                t = [float(r["t"]) for r in rows]
                self.assertTrue(all(b > a for a, b in zip(t, t[1:])), "time strictly increases")
                m = files["map"]
                last = rows[-1]
                self.assertLess(math.hypot(float(last["x"]) - m["goal"][0], float(last["y"]) - m["goal"][1]), 0.05)
                # Flown along the plan's speed profile: never above cruise, and a multirotor
                # starts from a hover and ends in one.
                xy = [(float(r["x"]), float(r["y"])) for r in rows]
                v = [math.dist(a, b) / (tb - ta) for a, b, ta, tb in zip(xy, xy[1:], t, t[1:])]
                self.assertLess(max(v), speed * 1.01)
                self.assertGreater(max(v), speed * 0.9)
                if vehicle == "multirotor":
                    self.assertLess(v[0], 0.5 * speed)
                    self.assertLess(v[-1], 0.5 * speed)


# A 40 m block across a 260 m line flown at 20 m: the default multirotor climbs over it.
OVER = {"version": 1, "width": 300, "height": 300, "start": [20, 150], "goal": [280, 150],
        "altitude": 20, "origin": [60.17, 24.94],
        "obstacles": [{"x": 120, "y": 20, "w": 60, "h": 260, "height": 40}]}


class MissionsOverABuilding(unittest.TestCase):
    """A plan that climbs over a building: both readers see each waypoint's own altitude, and
    the straight 3D legs between them (checked here from the files alone) clear the roof."""

    @classmethod
    def setUpClass(cls):
        cls.vehicle = Vehicle().__enter__()
        os.makedirs(os.path.join(ROOT, "target", "missions"), exist_ok=True)
        cls.map_path = os.path.join(ROOT, "target", "missions", "over.json")
        with open(cls.map_path, "w") as f:
            json.dump(OVER, f)
        cls.plan, cls.notes = export(cls.map_path, "plan", [])
        cls.wpl, _ = export(cls.map_path, "wpl", [])

    @classmethod
    def tearDownClass(cls):
        cls.vehicle.__exit__(None, None, None)

    def test_pymavlink_and_mavsdk_read_the_climb_and_every_leg_clears_the_roof(self):
        path = os.path.join(ROOT, "target", "missions", "over.waypoints")
        with open(path, "w") as f:
            f.write(self.wpl)
        loader = mavwp.MAVWPLoader()
        items = [loader.wp(i) for i in range(loader.load(path))]
        self.assertEqual(items[1].command, TAKEOFF)
        self.assertEqual(items[1].z, 20.0, "takeoff to the map's altitude")
        self.assertEqual(items[-1].command, LAND)
        nav = [w for w in items[1:] if w.command in (TAKEOFF, NAV_WAYPOINT, LAND)]
        frame = LocalFrame({"lat": 60.17, "lon": 24.94})
        # The landing item's altitude is the ground: the leg into it is flown at the last
        # waypoint's altitude, then the vehicle descends over the goal.
        track = [(*frame.to_local(w.x, w.y), w.z) for w in nav[:-1]]
        track.append((*frame.to_local(nav[-1].x, nav[-1].y), track[-1][2]))
        self.assertGreaterEqual(max(z for _, _, z in track), 45.0)
        self.assertLessEqual(max(z for _, _, z in track), 120.0)
        plan = json.loads(self.plan)
        reach = plan["bppt"]["deviation_bound_m"] - plan["bppt"]["chord_error_m"] + 2.0
        o = OVER["obstacles"][0]
        least = math.inf
        for (xa, ya, za), (xb, yb, zb) in zip(track, track[1:]):
            for k in range(1001):
                u = k / 1000
                x, y, z = xa + u * (xb - xa), ya + u * (yb - ya), za + u * (zb - za)
                dx = max(o["x"] - x, x - (o["x"] + o["w"]), 0.0)
                dy = max(o["y"] - y, y - (o["y"] + o["h"]), 0.0)
                if math.hypot(dx, dy) <= reach - 0.05:
                    least = min(least, z - (o["height"] + 5.0))
        self.assertGreaterEqual(least, -1e-6, "a leg passes below the roof + 5 m")
        self.assertLess(least, math.inf, "the path passes over the block")
        # MAVSDK reads the same altitudes from the .plan and the WPL.
        qgc = self.vehicle.mission_raw.import_qgroundcontrol_mission_from_string(self.plan)
        wpl = self.vehicle.mission_raw.import_mission_planner_mission_from_string(self.wpl)
        za, zb = [a.z for a in qgc.mission_items], [b.z for b in wpl.mission_items[1:]]
        self.assertEqual(len(za), len(zb))
        for a, b in zip(za, zb):
            self.assertAlmostEqual(a, b, delta=2e-3)  # the WPL writes millimetres
        self.assertEqual(plan["bppt"]["altitude"]["overflown"], [0])
        self.assertEqual(plan["bppt"]["altitude"]["ceiling_m"], 120.0)
        # The block is flown over, so it is not a no-fly polygon.
        self.assertEqual(plan["geoFence"]["polygons"], [])
        self.assertIn("Climbs over 1 building(s)", self.notes)


if __name__ == "__main__":
    result = unittest.main(exit=False, verbosity=2).result
    failed = len(result.failures) + len(result.errors)
    print(f"{result.testsRun - failed} passed, {failed} failed")
    sys.exit(1 if failed or not result.testsRun else 0)
