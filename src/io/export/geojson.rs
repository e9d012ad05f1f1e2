//! The path as a GeoJSON `LineString` (RFC 7946: `[longitude, latitude]`) when the map is
//! geo-referenced, else in local metres.

use crate::geometry::point::Point;
use crate::io::geo::LocalFrame;
use crate::world::map::Map;
use serde_json::{Value, json};

/// A FeatureCollection with the path as one `LineString` feature.
///
/// With `map.origin`, coordinates are WGS84 `[lon, lat]` as RFC 7946 requires. Without it
/// they are metres east and north of the map's corner, and the feature's `coordinates`
/// property says so (a reader expecting degrees must not take them as such).
pub fn path_geojson(map: &Map, path: &[Point]) -> String {
    let (coords, units): (Vec<Value>, &str) = match map.origin {
        Some(origin) => {
            let frame = LocalFrame::new(origin);
            (
                path.iter()
                    .map(|&p| frame.to_geo(p))
                    .map(|g| json!([g.lon, g.lat]))
                    .collect(),
                "WGS84 lon/lat",
            )
        }
        None => (
            path.iter().map(|p| json!([p.x, p.y])).collect(),
            "local metres east, north of the map corner",
        ),
    };
    let length: f64 = path.windows(2).map(|w| w[0].distance(w[1])).sum();
    let mut properties = json!({"name": map.name, "coordinates": units, "length_m": length, "waypoints": path.len()});
    if let Some(a) = map.altitude {
        properties["altitude_m"] = json!(a);
    }
    if let Some(a) = &map.attribution {
        properties["attribution"] = json!(a);
    }
    let doc = json!({
        "type": "FeatureCollection",
        "features": [{"type": "Feature", "properties": properties, "geometry": {"type": "LineString", "coordinates": coords}}],
    });
    serde_json::to_string_pretty(&doc).expect("JSON values serialise")
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::world::map::GeoOrigin;

    fn map_with(origin: Option<GeoOrigin>) -> Map {
        let mut m = Map::new(100.0, 100.0, Point::new(1.0, 1.0), Point::new(99.0, 99.0));
        m.origin = origin;
        m
    }

    #[test]
    fn geo_referenced_paths_parse_back_as_lon_lat() {
        let origin = GeoOrigin::new(60.1641551, 24.9351846);
        let path = [
            Point::new(0.0, 0.0),
            Point::new(100.0, 0.0),
            Point::new(100.0, 50.0),
        ];
        let text = path_geojson(&map_with(Some(origin)), &path);
        let gj: geojson::GeoJson = text.parse().expect("a real GeoJSON parser reads it");
        let geojson::GeoJson::FeatureCollection(fc) = gj else {
            panic!("not a FeatureCollection")
        };
        let geom = fc.features[0].geometry.as_ref().unwrap();
        let geojson::GeometryValue::LineString { coordinates } = &geom.value else {
            panic!("not a LineString")
        };
        assert_eq!(coordinates.len(), 3);
        assert_eq!(
            (coordinates[0][0], coordinates[0][1]),
            (origin.lon, origin.lat)
        );
        // 100 m east at 60°N is about 0.0018° of longitude, latitude unchanged.
        assert!(
            (coordinates[1][0] - origin.lon - 0.0018).abs() < 1e-4
                && coordinates[1][1] == origin.lat
        );
        assert!(coordinates[2][1] > origin.lat);
    }

    #[test]
    fn local_paths_say_they_are_metres() {
        let text = path_geojson(
            &map_with(None),
            &[Point::new(1.0, 2.0), Point::new(3.0, 4.0)],
        );
        let v: Value = serde_json::from_str(&text).unwrap();
        assert_eq!(
            v["features"][0]["geometry"]["coordinates"],
            json!([[1.0, 2.0], [3.0, 4.0]])
        );
        assert!(
            v["features"][0]["properties"]["coordinates"]
                .as_str()
                .unwrap()
                .contains("metres")
        );
    }
}
