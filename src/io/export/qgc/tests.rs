use super::*;
use crate::curve::bspline::BSpline;
use crate::geometry::point::Point;
use crate::io::export::mission::*;
use crate::world::map::{GeoOrigin, Map, Obstacle};

fn atlanta_like() -> Map {
    let mut m = Map::new(
        450.0,
        450.0,
        Point::new(10.0, 10.0),
        Point::new(440.0, 440.0),
    );
    m.origin = Some(GeoOrigin::new(33.6416, -84.4887));
    m.altitude = Some(25.0);
    m.clearance = 2.0;
    m.obstacles.push(Obstacle::new(150.0, 70.0, 20.0, 10.0));
    m.obstacles.push(Obstacle {
        height: Some(8.0),
        ..Obstacle::new(200.0, 200.0, 10.0, 10.0)
    });
    m
}

fn curve() -> BSpline {
    let cps = [(10.0, 10.0), (200.0, 60.0), (300.0, 300.0), (440.0, 440.0)]
        .map(|(x, y)| Point::new(x, y));
    BSpline::clamped_uniform(cps.to_vec(), 3).unwrap()
}

fn mission(o: MissionOptions) -> Mission {
    build_mission(&atlanta_like(), &curve(), None, &o, "test").unwrap()
}

fn frame() -> LocalFrame {
    LocalFrame::new(atlanta_like().origin.unwrap())
}

#[test]
fn plan_is_takeoff_speed_waypoints_land_with_the_documented_fields() {
    let m = mission(MissionOptions::default());
    let v: Value = serde_json::from_str(&qgc_plan(&m, &frame())).unwrap();
    assert_eq!(
        (v["fileType"].as_str(), v["version"].as_u64()),
        (Some("Plan"), Some(1))
    );
    let mi = &v["mission"];
    assert_eq!(
        (mi["firmwareType"].as_u64(), mi["vehicleType"].as_u64()),
        (Some(12), Some(2))
    );
    assert_eq!(
        (mi["hoverSpeed"].as_f64(), mi["cruiseSpeed"].as_f64()),
        (Some(5.0), Some(5.0))
    );
    assert_eq!(mi["globalPlanAltitudeMode"], 1);
    assert_eq!(mi["plannedHomePosition"][2], 0.0);
    let items = mi["items"].as_array().unwrap();
    let cmds: Vec<u64> = items
        .iter()
        .map(|i| i["command"].as_u64().unwrap())
        .collect();
    assert_eq!(cmds[0], 22);
    assert_eq!(cmds[1], 178);
    assert_eq!(*cmds.last().unwrap(), 21);
    assert!(cmds[2..cmds.len() - 1].iter().all(|&c| c == 16));
    assert_eq!(
        items.len(),
        m.path.len() + 1,
        "takeoff at the start, land at the goal"
    );
    assert_eq!(
        items[1]["params"],
        json!([1.0, 5.0, -1.0, 0.0, 0.0, 0.0, 0.0])
    );
    assert_eq!(items[0]["params"][6], 25.0);
    let land = &items[items.len() - 1]["params"];
    assert_eq!(land[6], 0.0);
    let back = frame().to_local(land[4].as_f64().unwrap(), land[5].as_f64().unwrap());
    assert!((back - Point::new(440.0, 440.0)).length() < 1e-6);
    for (i, it) in items.iter().enumerate() {
        assert_eq!(it["doJumpId"], i + 1);
        if it["frame"] == 3 {
            assert!(it["params"][3].is_null(), "yaw unchanged by default");
        }
    }
    // Only the tall building blocks 25 m; it is fenced, clockwise.
    let polys = v["geoFence"]["polygons"].as_array().unwrap();
    assert_eq!(polys.len(), 1);
    let ring: Vec<Point> = polys[0]["polygon"]
        .as_array()
        .unwrap()
        .iter()
        .map(|p| Point::new(p[1].as_f64().unwrap(), p[0].as_f64().unwrap()))
        .collect();
    assert!(
        super::super::fence::outline::signed_area2(&ring) < 0.0,
        "clockwise in lon/lat"
    );
    assert!(v["bppt"]["notes"].as_array().unwrap().len() >= 6);
}

#[test]
fn wpl_holds_the_same_items_with_nan_yaw_and_home_first() {
    let m = mission(MissionOptions::default());
    let text = qgc_wpl(&m);
    let mut lines = text.lines();
    assert_eq!(lines.next(), Some("QGC WPL 110"));
    let rows: Vec<Vec<&str>> = lines.map(|l| l.split('\t').collect()).collect();
    assert_eq!(rows.len(), m.items.len() + 1);
    for (i, r) in rows.iter().enumerate() {
        assert_eq!(r.len(), 12);
        assert_eq!(r[0].parse::<usize>().unwrap(), i);
        if i > 0 {
            assert_eq!(r[3].parse::<u16>().unwrap(), m.items[i - 1].command);
            if m.items[i - 1].frame == MAV_FRAME_GLOBAL_RELATIVE_ALT {
                assert_eq!(r[7], "nan");
            }
        }
    }
    assert_eq!((rows[0][1], rows[0][2], rows[0][3]), ("1", "0", "16"));
    assert_eq!(rows[1][3], "22");
    assert_eq!(rows[2][3], "178");
    assert_eq!(rows.last().unwrap()[3], "21");
}

#[test]
fn each_vehicle_reads_its_speed_and_each_end_its_item() {
    let fw = mission(MissionOptions {
        airframe: Airframe::FixedWing,
        vehicle: crate::vehicle::Vehicle::new(14.0, 0.5).unwrap(),
        end: MissionEnd::Loiter,
        yaw: Yaw::Heading,
        ..MissionOptions::default()
    });
    let v: Value = serde_json::from_str(&qgc_plan(&fw, &frame())).unwrap();
    let mi = &v["mission"];
    assert_eq!(
        (mi["vehicleType"].as_u64(), mi["cruiseSpeed"].as_f64()),
        (Some(1), Some(14.0))
    );
    let items = mi["items"].as_array().unwrap();
    assert_eq!(items[0]["params"][0], FIXED_WING_TAKEOFF_PITCH_DEG);
    assert_eq!(items[1]["params"][0], 0.0, "airspeed");
    let last = &items[items.len() - 1];
    assert_eq!(last["command"], 17);
    assert_eq!(last["params"][2], 28.0, "turn radius 14 / 0.5");
    // The curve heads north-east at the goal, about 45° (the map is drawn north up).
    let yaw = last["params"][3].as_f64().unwrap();
    assert!((yaw - 45.0).abs() < 5.0, "{yaw}");
    let rtl = mission(MissionOptions {
        end: MissionEnd::Rtl,
        ..MissionOptions::default()
    });
    let cmds: Vec<u16> = rtl.items.iter().map(|i| i.command).collect();
    assert_eq!(&cmds[cmds.len() - 2..], &[16, 20]);
    assert_eq!(rtl.items.len(), rtl.path.len() + 2);
    assert!(rtl.items.last().unwrap().position.is_none());
}

#[test]
fn bad_options_are_named_and_missions_need_a_geo_referenced_map() {
    let mut map = atlanta_like();
    let o = MissionOptions {
        vehicle: crate::vehicle::Vehicle {
            speed: -1.0,
            ..Default::default()
        },
        ..MissionOptions::default()
    };
    let e = build_mission(&map, &curve(), None, &o, "QGroundControl plan").unwrap_err();
    assert_eq!(
        e.to_string(),
        "mission: speed must be a speed in [0.01, 1000] m/s, got -1"
    );
    let o = MissionOptions {
        home_altitude: f64::NAN,
        ..MissionOptions::default()
    };
    assert!(
        build_mission(&map, &curve(), None, &o, "x")
            .unwrap_err()
            .to_string()
            .starts_with("home_altitude")
    );
    map.origin = None;
    let e = build_mission(
        &map,
        &curve(),
        None,
        &MissionOptions::default(),
        "QGroundControl plan",
    )
    .unwrap_err();
    assert_eq!(
        e.to_string(),
        "a QGroundControl plan needs latitude and longitude, but the map has no \"origin\""
    );
}

#[test]
fn compass_heading_turns_with_the_maps_rotation() {
    let east =
        BSpline::clamped_uniform(vec![Point::new(0.0, 0.0), Point::new(10.0, 0.0)], 1).unwrap();
    assert!((compass_heading(&east, 0.5, 0.0) - 90.0).abs() < 1e-9);
    // A map whose +y points 10° east of north: its +x points 100°.
    assert!((compass_heading(&east, 0.5, 10.0) - 100.0).abs() < 1e-9);
    let south =
        BSpline::clamped_uniform(vec![Point::new(0.0, 10.0), Point::new(0.0, 0.0)], 1).unwrap();
    assert!((compass_heading(&south, 0.5, 0.0) - 180.0).abs() < 1e-9);
}

#[test]
fn a_tight_corner_is_flown_slower_by_speed_changes_at_the_waypoints_before_it() {
    // Along the bottom, a turn of a few metres' radius at (300, 10), then straight up.
    let cps = [
        (10.0, 10.0),
        (290.0, 10.0),
        (300.0, 10.0),
        (300.0, 20.0),
        (300.0, 440.0),
    ]
    .map(|(x, y)| Point::new(x, y));
    let spline = BSpline::clamped_uniform(cps.to_vec(), 3).unwrap();
    let o = MissionOptions {
        waypoints: crate::io::export::Waypoints::Spacing(5.0),
        ..MissionOptions::default()
    };
    let m = build_mission(&atlanta_like(), &spline, None, &o, "test").unwrap();
    let legs = &m.speeds.legs;
    assert_eq!(legs.len(), m.path.len() - 1);
    assert!(m.speeds.least() < 3.0, "least {}", m.speeds.least());
    assert_eq!((legs[0], legs[legs.len() - 1]), (5.0, 5.0));
    // Replay the items as an autopilot does: each NAV item is flown at the speed last set.
    let (mut speed, mut flown, mut changes) = (f64::NAN, Vec::new(), 0);
    for it in &m.items {
        match it.command {
            MAV_CMD_DO_CHANGE_SPEED => {
                speed = it.params[1];
                changes += 1;
            }
            MAV_CMD_NAV_WAYPOINT | MAV_CMD_NAV_LAND => flown.push(speed),
            _ => {}
        }
    }
    assert_eq!(&flown, legs, "each leg at its commanded speed");
    let distinct = 1 + legs.windows(2).filter(|w| w[0] != w[1]).count();
    assert_eq!(changes, distinct, "a change only where the speed changes");
    // The .plan and the WPL carry them too, and the notes say where it slows.
    let plan: Value = serde_json::from_str(&qgc_plan(&m, &frame())).unwrap();
    let n = plan["mission"]["items"]
        .as_array()
        .unwrap()
        .iter()
        .filter(|i| i["command"] == 178)
        .count();
    assert_eq!(n, changes);
    assert_eq!(
        qgc_wpl(&m)
            .lines()
            .filter(|l| l.split('\t').nth(3) == Some("178"))
            .count(),
        changes
    );
    assert!(
        m.notes
            .iter()
            .any(|s| s.starts_with("Slows where the plan does")),
        "{:?}",
        m.notes
    );
    // A fixed wing cannot take that corner above its stall margin: the export says so.
    let fw = MissionOptions {
        vehicle: crate::vehicle::VehicleKind::FixedWing.vehicle(),
        airframe: Airframe::FixedWing,
        ..o
    };
    let e = build_mission(&atlanta_like(), &spline, None, &fw, "test").unwrap_err();
    assert!(
        e.to_string().starts_with("speed: the curve is too tight"),
        "{e}"
    );
}
