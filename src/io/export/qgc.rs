//! QGroundControl missions: the `.plan` JSON file and the plain `QGC WPL 110` waypoint list,
//! both written from one [`Mission`], so they hold the same items in the same order.
//!
//! Field names and values follow QGroundControl's "Plan File Format" documentation and
//! MAVLink: positions in `MAV_FRAME_GLOBAL_RELATIVE_ALT` (3), items without one in
//! `MAV_FRAME_MISSION` (2); yaw "unchanged" is NaN (JSON `null` in `.plan`, `nan` in WPL, as
//! QGroundControl and MAVSDK read them); the fence is exclusion polygons, clockwise.

use super::mission::{
    MAV_AUTOPILOT_PX4, MAV_FRAME_GLOBAL, MAV_FRAME_GLOBAL_RELATIVE_ALT, Mission, MissionItem,
};
use crate::io::geo::LocalFrame;
use serde_json::{Value, json};
use std::fmt::Write;

/// QGroundControl's `AltitudeMode` and `globalPlanAltitudeMode` "relative to launch".
const QGC_ALTITUDE_MODE_RELATIVE: u32 = 1;

fn param(v: f64) -> Value {
    if v.is_nan() { Value::Null } else { json!(v) }
}

fn plan_item(i: usize, item: &MissionItem) -> Value {
    let (lat, lon, alt) = item
        .position
        .map_or((0.0, 0.0, 0.0), |(g, a)| (g.lat, g.lon, a));
    let p = item.params;
    let mut v = json!({
        "autoContinue": true,
        "command": item.command,
        "doJumpId": i + 1,
        "frame": item.frame,
        "params": [param(p[0]), param(p[1]), param(p[2]), param(p[3]), lat, lon, alt],
        "type": "SimpleItem",
    });
    if item.frame == MAV_FRAME_GLOBAL_RELATIVE_ALT {
        v["AMSLAltAboveTerrain"] = Value::Null;
        v["Altitude"] = json!(alt);
        v["AltitudeMode"] = json!(QGC_ALTITUDE_MODE_RELATIVE);
    }
    v
}

/// A QGroundControl `.plan` file of the mission; what the autopilot will do is under `bppt`.
pub fn qgc_plan(m: &Mission, frame: &LocalFrame) -> String {
    let items: Vec<Value> = m
        .items
        .iter()
        .enumerate()
        .map(|(i, it)| plan_item(i, it))
        .collect();
    let polygons: Vec<Value> = m
        .fence
        .polygons
        .iter()
        .map(|p| {
            let ring: Vec<Value> = p
                .vertices
                .iter()
                .map(|&c| frame.to_geo(c))
                .map(|g| json!([g.lat, g.lon]))
                .collect();
            json!({"inclusion": false, "polygon": ring, "version": 1})
        })
        .collect();
    let o = &m.options;
    let doc = json!({
        "fileType": "Plan",
        "version": 1,
        "groundStation": "QGroundControl",
        "mission": {
            "version": 2,
            "firmwareType": MAV_AUTOPILOT_PX4,
            "vehicleType": o.airframe.mav_type(),
            // Each vehicle type reads one of these; both carry the speed so neither misleads.
            "cruiseSpeed": o.vehicle.speed,
            "hoverSpeed": o.vehicle.speed,
            "globalPlanAltitudeMode": QGC_ALTITUDE_MODE_RELATIVE,
            "plannedHomePosition": [m.home.lat, m.home.lon, m.home_altitude],
            "items": items,
        },
        "geoFence": {"version": 2, "polygons": polygons, "circles": []},
        "rallyPoints": {"version": 2, "points": []},
        "bppt": {
            "vehicle": o.airframe.name(),
            "end": o.end.name(),
            "yaw": o.yaw.name(),
            "speed_mps": o.vehicle.speed,
            "chord_error_m": m.chord_error,
            "deviation_bound_m": m.deviation_bound,
            "altitude": {
                "takeoff_m": m.altitude,
                "top_m": m.altitudes.iter().copied().fold(m.altitude, f64::max),
                "ceiling_m": m.ceiling,
                "overflown": m.overflown,
            },
            "fence": {
                "max_vertices": o.fence.max_vertices,
                "vertices": m.fence.vertices(),
                "obstacles_near": m.fence.near,
                "dropped_for_budget": m.fence.dropped_for_budget,
                "dropped_on_flown_line": m.fence.dropped_on_line,
            },
            "notes": m.notes,
        },
    });
    serde_json::to_string_pretty(&doc).expect("JSON values serialise")
}

fn wpl_number(v: f64) -> String {
    if v.is_nan() {
        "nan".into()
    } else {
        format!("{v}")
    }
}

/// A `QGC WPL 110` file of the mission: a header line, the planned home on row 0, then the
/// items. Each row has 12 tab-separated fields: index, current, frame, command, params 1 to
/// 4, latitude, longitude, altitude, autocontinue. It holds no fence (the format has none).
pub fn qgc_wpl(m: &Mission) -> String {
    let mut out = String::from("QGC WPL 110\n");
    let _ = writeln!(
        out,
        "0\t1\t{MAV_FRAME_GLOBAL}\t16\t0\t0\t0\t0\t{:.8}\t{:.8}\t{:.3}\t1",
        m.home.lat, m.home.lon, m.home_altitude
    );
    for (i, item) in m.items.iter().enumerate() {
        let (lat, lon, alt) = item
            .position
            .map_or((0.0, 0.0, 0.0), |(g, a)| (g.lat, g.lon, a));
        let p: Vec<String> = item.params.iter().map(|&v| wpl_number(v)).collect();
        let _ = writeln!(
            out,
            "{}\t0\t{}\t{}\t{}\t{lat:.8}\t{lon:.8}\t{alt:.3}\t1",
            i + 1,
            item.frame,
            item.command,
            p.join("\t")
        );
    }
    out
}

#[cfg(test)]
mod tests;
