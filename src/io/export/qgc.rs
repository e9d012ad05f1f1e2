//! QGroundControl missions: the `.plan` JSON file and the plain `QGC WPL 110` waypoint list.
//!
//! Field names and values follow QGroundControl's "Plan File Format" documentation and
//! MAVLink: waypoints are `MAV_CMD_NAV_WAYPOINT` (16) in `MAV_FRAME_GLOBAL_RELATIVE_ALT` (3),
//! at the map's flight altitude above home; obstacles become exclusion geofence polygons.

use super::ExportError;
use crate::geometry::point::Point;
use crate::io::geo::LocalFrame;
use crate::world::map::{GeoOrigin, Map};
use serde_json::{Value, json};
use std::fmt::Write;

/// `MAV_CMD_NAV_WAYPOINT`.
pub const MAV_CMD_NAV_WAYPOINT: u32 = 16;
/// `MAV_FRAME_GLOBAL` (home row of a WPL file).
pub const MAV_FRAME_GLOBAL: u32 = 0;
/// `MAV_FRAME_GLOBAL_RELATIVE_ALT`.
pub const MAV_FRAME_GLOBAL_RELATIVE_ALT: u32 = 3;
/// `MAV_AUTOPILOT_PX4`.
pub const MAV_AUTOPILOT_PX4: u32 = 12;
/// `MAV_TYPE_QUADROTOR`.
pub const MAV_TYPE_QUADROTOR: u32 = 2;
/// QGroundControl's `AltitudeMode` "relative to launch".
const QGC_ALTITUDE_MODE_RELATIVE: u32 = 1;
/// Flight altitude when neither the options nor the map give one, metres above home.
pub const DEFAULT_MISSION_ALTITUDE: f64 = 30.0;

/// Vehicle settings written into a mission.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct MissionOptions {
    /// Altitude above home, metres (default: the map's `altitude`, else [`DEFAULT_MISSION_ALTITUDE`]).
    pub altitude: Option<f64>,
    /// Fixed-wing cruise speed, m/s.
    pub cruise_speed: f64,
    /// Multirotor speed, m/s.
    pub hover_speed: f64,
    /// MAVLink `MAV_AUTOPILOT` of the vehicle.
    pub firmware_type: u32,
    /// MAVLink `MAV_TYPE` of the vehicle.
    pub vehicle_type: u32,
}

impl Default for MissionOptions {
    fn default() -> Self {
        MissionOptions {
            altitude: None,
            cruise_speed: 15.0,
            hover_speed: 5.0,
            firmware_type: MAV_AUTOPILOT_PX4,
            vehicle_type: MAV_TYPE_QUADROTOR,
        }
    }
}

impl MissionOptions {
    /// The altitude the waypoints are flown at.
    pub fn altitude_for(&self, map: &Map) -> f64 {
        self.altitude
            .or(map.altitude)
            .unwrap_or(DEFAULT_MISSION_ALTITUDE)
    }
}

fn geo_points(
    map: &Map,
    path: &[Point],
    format: &'static str,
) -> Result<(LocalFrame, Vec<GeoOrigin>), ExportError> {
    let origin = map.origin.ok_or(ExportError::NotGeoReferenced(format))?;
    if path.is_empty() {
        return Err(ExportError::NoWaypoints);
    }
    let frame = LocalFrame::new(origin);
    Ok((frame, path.iter().map(|&p| frame.to_geo(p)).collect()))
}

/// A QGroundControl `.plan` file: home at the path's start, one waypoint per path point.
pub fn qgc_plan(
    map: &Map,
    path: &[Point],
    options: &MissionOptions,
) -> Result<String, ExportError> {
    let (frame, points) = geo_points(map, path, "QGroundControl plan")?;
    let alt = options.altitude_for(map);
    let items: Vec<Value> = points
        .iter()
        .enumerate()
        .map(|(i, g)| {
            json!({
                "AMSLAltAboveTerrain": null,
                "Altitude": alt,
                "AltitudeMode": QGC_ALTITUDE_MODE_RELATIVE,
                "autoContinue": true,
                "command": MAV_CMD_NAV_WAYPOINT,
                "doJumpId": i + 1,
                "frame": MAV_FRAME_GLOBAL_RELATIVE_ALT,
                "params": [0, 0, 0, null, g.lat, g.lon, alt],
                "type": "SimpleItem",
            })
        })
        .collect();
    let home = points[0];
    let doc = json!({
        "fileType": "Plan",
        "version": 1,
        "groundStation": "QGroundControl",
        "mission": {
            "version": 2,
            "firmwareType": options.firmware_type,
            "vehicleType": options.vehicle_type,
            "cruiseSpeed": options.cruise_speed,
            "hoverSpeed": options.hover_speed,
            "plannedHomePosition": [home.lat, home.lon, 0.0],
            "items": items,
        },
        "geoFence": {"version": 2, "polygons": fence_polygons(map, &frame, alt), "circles": []},
        "rallyPoints": {"version": 2, "points": []},
    });
    Ok(serde_json::to_string_pretty(&doc).expect("JSON values serialise"))
}

/// Exclusion polygons `[[lat, lon], ...]` of the obstacles that block the flight altitude.
fn fence_polygons(map: &Map, frame: &LocalFrame, alt: f64) -> Vec<Value> {
    map.obstacles
        .iter()
        .filter(|o| o.height.is_none_or(|h| h >= alt))
        .map(|o| {
            let ring: Vec<Value> = o
                .rect()
                .corners()
                .iter()
                .map(|&c| frame.to_geo(c))
                .map(|g| json!([g.lat, g.lon]))
                .collect();
            json!({"inclusion": false, "polygon": ring, "version": 1})
        })
        .collect()
}

/// A `QGC WPL 110` file: a header line, home on row 0, then one waypoint per path point.
///
/// Each row has 12 tab-separated fields: index, current, frame, command, param 1 to 4,
/// latitude, longitude, altitude, autocontinue.
pub fn qgc_wpl(map: &Map, path: &[Point], options: &MissionOptions) -> Result<String, ExportError> {
    let (_, points) = geo_points(map, path, "QGC WPL file")?;
    let alt = options.altitude_for(map);
    let mut out = String::from("QGC WPL 110\n");
    let home = points[0];
    let row = |out: &mut String, i: usize, current: u8, frame: u32, g: GeoOrigin, alt: f64| {
        let _ = writeln!(
            out,
            "{i}\t{current}\t{frame}\t{MAV_CMD_NAV_WAYPOINT}\t0\t0\t0\t0\t{:.8}\t{:.8}\t{alt:.3}\t1",
            g.lat, g.lon
        );
    };
    row(&mut out, 0, 1, MAV_FRAME_GLOBAL, home, 0.0);
    for (i, &g) in points.iter().enumerate() {
        row(&mut out, i + 1, 0, MAV_FRAME_GLOBAL_RELATIVE_ALT, g, alt);
    }
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::world::map::Obstacle;

    fn atlanta_like() -> Map {
        let mut m = Map::new(
            450.0,
            450.0,
            Point::new(10.0, 10.0),
            Point::new(440.0, 440.0),
        );
        m.origin = Some(GeoOrigin::new(33.6416, -84.4887));
        m.altitude = Some(25.0);
        m.obstacles.push(Obstacle::new(100.0, 100.0, 20.0, 30.0));
        m.obstacles.push(Obstacle {
            height: Some(8.0),
            ..Obstacle::new(200.0, 200.0, 10.0, 10.0)
        });
        m
    }

    fn path() -> Vec<Point> {
        vec![
            Point::new(10.0, 10.0),
            Point::new(200.0, 90.0),
            Point::new(440.0, 440.0),
        ]
    }

    #[test]
    fn plan_file_has_qgroundcontrols_documented_fields() {
        let map = atlanta_like();
        let v: Value =
            serde_json::from_str(&qgc_plan(&map, &path(), &MissionOptions::default()).unwrap())
                .unwrap();
        assert_eq!(v["fileType"], "Plan");
        assert_eq!(v["version"], 1);
        assert_eq!(v["groundStation"], "QGroundControl");
        let m = &v["mission"];
        assert_eq!(m["version"], 2);
        assert_eq!(
            (m["firmwareType"].as_u64(), m["vehicleType"].as_u64()),
            (Some(12), Some(2))
        );
        assert!(
            m["cruiseSpeed"].as_f64().unwrap() > 0.0 && m["hoverSpeed"].as_f64().unwrap() > 0.0
        );
        let home = m["plannedHomePosition"].as_array().unwrap();
        assert_eq!(home.len(), 3);
        let items = m["items"].as_array().unwrap();
        assert_eq!(items.len(), 3);
        for (i, item) in items.iter().enumerate() {
            assert_eq!(item["type"], "SimpleItem");
            assert_eq!(item["command"], 16);
            assert_eq!(item["frame"], 3);
            assert_eq!(item["doJumpId"], i + 1);
            assert_eq!(item["autoContinue"], true);
            let p = item["params"].as_array().unwrap();
            assert_eq!(p.len(), 7);
            assert!(p[3].is_null());
            assert_eq!(p[6], 25.0);
        }
        let last = items[2]["params"].as_array().unwrap();
        let back = LocalFrame::new(map.origin.unwrap())
            .to_local(last[4].as_f64().unwrap(), last[5].as_f64().unwrap());
        assert!((back - Point::new(440.0, 440.0)).length() < 1e-6);
        // The 8 m building is flown over at 25 m: only the tall one is fenced.
        let fence = &v["geoFence"];
        assert_eq!(fence["version"], 2);
        assert_eq!(fence["circles"], json!([]));
        let polys = fence["polygons"].as_array().unwrap();
        assert_eq!(polys.len(), 1);
        assert_eq!(polys[0]["inclusion"], false);
        assert_eq!(polys[0]["polygon"].as_array().unwrap().len(), 4);
        assert_eq!(v["rallyPoints"], json!({"version": 2, "points": []}));
    }

    #[test]
    fn wpl_rows_have_twelve_tab_separated_fields_and_home_first() {
        let map = atlanta_like();
        let text = qgc_wpl(&map, &path(), &MissionOptions::default()).unwrap();
        let mut lines = text.lines();
        assert_eq!(lines.next(), Some("QGC WPL 110"));
        let rows: Vec<Vec<&str>> = lines.map(|l| l.split('\t').collect()).collect();
        assert_eq!(rows.len(), 4);
        for (i, r) in rows.iter().enumerate() {
            assert_eq!(r.len(), 12);
            assert_eq!(r[0].parse::<usize>().unwrap(), i);
            assert_eq!(r[3], "16");
            assert_eq!(r[11], "1");
            let lat: f64 = r[8].parse().unwrap();
            let lon: f64 = r[9].parse().unwrap();
            assert!((lat - 33.64).abs() < 0.01 && (lon + 84.49).abs() < 0.01);
        }
        assert_eq!((rows[0][1], rows[0][2]), ("1", "0"));
        assert_eq!((rows[1][1], rows[1][2], rows[1][10]), ("0", "3", "25.000"));
        assert_eq!(rows[0][8], rows[1][8]);
    }

    #[test]
    fn missions_need_a_geo_referenced_map() {
        let mut map = atlanta_like();
        map.origin = None;
        let e = qgc_plan(&map, &path(), &MissionOptions::default()).unwrap_err();
        assert_eq!(
            e.to_string(),
            "a QGroundControl plan needs latitude and longitude, but the map has no \"origin\""
        );
        assert_eq!(
            qgc_wpl(&atlanta_like(), &[], &MissionOptions::default()),
            Err(ExportError::NoWaypoints)
        );
    }
}
