//! Tests of `geojson.rs`.

use super::*;
use crate::world::collision::World;

/// An L-shaped building of 20 x 20 m with a 10 x 10 m notch, near Helsinki.
fn l_building() -> String {
    let frame = LocalFrame::new(GeoOrigin::new(60.0, 25.0));
    let ring: Vec<[f64; 2]> = [
        (0.0, 0.0),
        (20.0, 0.0),
        (20.0, 10.0),
        (10.0, 10.0),
        (10.0, 20.0),
        (0.0, 20.0),
        (0.0, 0.0),
    ]
    .iter()
    .map(|&(x, y)| {
        let g = frame.to_geo(Point::new(x + 30.0, y + 30.0));
        [g.lon, g.lat]
    })
    .collect();
    let corner = frame.to_geo(Point::new(100.0, 80.0));
    let tiny = [
        [corner.lon, corner.lat],
        [corner.lon + 1e-5, corner.lat],
        [corner.lon, corner.lat + 1e-5],
        [corner.lon, corner.lat],
    ];
    let origin_tiny = [
        [25.0, 60.0],
        [25.00001, 60.0],
        [25.0, 60.00001],
        [25.0, 60.0],
    ];
    serde_json::json!({"type": "FeatureCollection", "features": [
        {"type": "Feature", "properties": {"levels": "4", "name": "L"}, "geometry": {"type": "Polygon", "coordinates": [ring]}},
        {"type": "Feature", "properties": {"height": "12.5 m"}, "geometry": {"type": "MultiPolygon", "coordinates": [[tiny], [origin_tiny]]}},
        {"type": "Feature", "properties": {}, "geometry": {"type": "Point", "coordinates": [25.0, 60.0]}},
    ]})
    .to_string()
}

#[test]
fn bbox_cover_takes_one_rectangle_per_polygon_with_heights() {
    let map = import_geojson(&l_building(), &GeoJsonOptions::default()).unwrap();
    assert_eq!(map.obstacles.len(), 3);
    let l = &map.obstacles[0];
    assert!(
        (l.x - 30.0).abs() < 0.01 && (l.w - 20.0).abs() < 0.01 && (l.h - 20.0).abs() < 0.01,
        "{l:?}"
    );
    assert_eq!(l.height, Some(12.0));
    assert_eq!(l.label.as_deref(), Some("L"));
    assert_eq!(map.obstacles[1].height, Some(12.5));
    let o = map.origin.unwrap();
    assert!((o.lat - 60.0).abs() < 1e-12 && (o.lon - 25.0).abs() < 1e-12);
    assert!(
        (map.width - 100.55).abs() < 0.1 && (map.height - 81.1).abs() < 0.1,
        "{} {}",
        map.width,
        map.height
    );
}

#[test]
fn cell_cover_leaves_the_notch_free() {
    let options = GeoJsonOptions {
        cover: Cover::Cells,
        cell: 1.0,
        ..GeoJsonOptions::default()
    };
    let map = import_geojson(&l_building(), &options).unwrap();
    let l: Vec<&Obstacle> = map
        .obstacles
        .iter()
        .filter(|o| o.label.as_deref() == Some("L"))
        .collect();
    assert!(l.len() >= 2 && l.len() <= 4, "{}", l.len());
    let area: f64 = l.iter().map(|o| o.w * o.h).sum();
    // 300 m² of building; the cover may add up to a cell along each edge.
    assert!((299.0..390.0).contains(&area), "{area}");
    let world = World::new(&map);
    assert!(
        world.point_free(Point::new(45.0, 45.0)),
        "the notch is open"
    );
    assert!(!world.point_free(Point::new(35.0, 45.0)) && !world.point_free(Point::new(45.0, 35.0)));
}

#[test]
fn projected_utm_data_uses_the_extent_and_finds_the_origin() {
    let text = r#"{"type": "FeatureCollection", "crs": {"type": "name", "properties": {"name": "urn:ogc:def:crs:EPSG::32616"}},
        "features": [{"type": "Feature", "properties": {"osm_id": 7}, "geometry": {"type": "Polygon",
        "coordinates": [[[733700, 3724800], [733720, 3724800], [733720, 3724830], [733700, 3724800]]]}}]}"#;
    let extent = ProjectedExtent {
        west: 733_601.0,
        south: 3_724_689.0,
        width: 450.0,
        height: 450.0,
    };
    let map = import_geojson(
        text,
        &GeoJsonOptions {
            extent: Some(extent),
            ..GeoJsonOptions::default()
        },
    )
    .unwrap();
    assert_eq!((map.width, map.height), (450.0, 450.0));
    let o = &map.obstacles[0];
    assert_eq!((o.x, o.y, o.w, o.h), (99.0, 111.0, 20.0, 30.0));
    assert_eq!(o.label.as_deref(), Some("osm 7"));
    let g = map.origin.unwrap();
    // The Atlanta tile's corner, west of Atlanta: about 33.6 N, 84.5 W.
    assert!(
        (g.lat - 33.64).abs() < 0.05 && (g.lon + 84.49).abs() < 0.05,
        "{g:?}"
    );
}

#[test]
fn web_mercator_is_taken_back_to_true_metres() {
    // A 20 m square near 60°N is about 40 x 40 EPSG:3857 "metres" (scale 1 / cos φ, about 2).
    let (x, y) = (2_775_000.0, 8_430_000.0);
    let square = serde_json::json!({"type": "Feature", "crs": {"type": "name", "properties": {"name": "EPSG:3857"}}, "properties": {},
        "geometry": {"type": "Polygon", "coordinates": [[[x, y], [x + 40.0, y], [x + 40.0, y + 40.0], [x, y + 40.0], [x, y]]]}});
    let map = import_geojson(&square.to_string(), &GeoJsonOptions::default());
    // One building filling the whole area leaves no room for a start: the message says so.
    assert_eq!(map, Err(ImportError::NoFreeSpace("start")));
    let fc = serde_json::json!({"type": "FeatureCollection", "crs": square["crs"], "features": [square,
        {"type": "Feature", "properties": {}, "geometry": {"type": "Point", "coordinates": [x, y]}},
        {"type": "Feature", "properties": {}, "geometry": {"type": "Polygon", "coordinates": [[[x + 400.0, y + 400.0], [x + 401.0, y + 400.0], [x + 401.0, y + 401.0], [x + 400.0, y + 400.0]]]}}]});
    let map = import_geojson(&fc.to_string(), &GeoJsonOptions::default()).unwrap();
    let o = &map.obstacles[0];
    let lat = (y / WEB_MERCATOR_RADIUS).sinh().atan();
    // 40 cos φ on the sphere; the ellipsoid's radii at 60°N are 0.1 to 0.3 % longer.
    let expect = 40.0 * lat.cos();
    assert!(
        (o.w / expect - 1.0).abs() < 0.004 && (o.h / expect - 1.0).abs() < 0.004,
        "{o:?} vs {expect}"
    );
    assert!((map.origin.unwrap().lat - lat.to_degrees()).abs() < 1e-9);
}

#[test]
fn bad_files_say_what_is_wrong() {
    let err = |t: &str| {
        import_geojson(t, &GeoJsonOptions::default())
            .unwrap_err()
            .to_string()
    };
    assert!(err("{oops").starts_with("not GeoJSON: "));
    assert_eq!(
        err(r#"{"type": "Topology"}"#),
        r#"not GeoJSON: type "Topology" is not a GeoJSON object type"#
    );
    assert_eq!(
        err(r#"{"type": "FeatureCollection", "features": []}"#),
        "the GeoJSON holds no Polygon or MultiPolygon footprints"
    );
    assert_eq!(
        err(
            r#"{"type": "Polygon", "coordinates": [[[733700, 3724800], [733720, 3724800], [733720, 3724830], [733700, 3724800]]]}"#
        ),
        "features[0]: coordinates [733700, 3724800] out of range (WGS84 longitude in [-180, 180], latitude in [-90, 90]; projected data needs a \"crs\" member)"
    );
    assert_eq!(
        err(r#"{"type": "Polygon", "coordinates": [[[1, 2], [3, 4]]]}"#),
        "features[0]: a ring needs at least 4 positions, got 2"
    );
    assert_eq!(
        err(r#"{"type": "Polygon", "coordinates": [[[1, 2], [3, "x"], [1, 1], [1, 2]]]}"#),
        r#"features[0]: position [3,"x"] must be [x, y] numbers"#
    );
    let huge = r#"{"type": "Polygon", "coordinates": [[[0, 0], [1, 0], [1, 1], [0, 0]]]}"#;
    let fine = GeoJsonOptions {
        cover: Cover::Cells,
        cell: 0.5,
        ..GeoJsonOptions::default()
    };
    assert!(
        import_geojson(huge, &fine)
            .unwrap_err()
            .to_string()
            .contains("use a larger cell")
    );
    let utm = r#"{"type": "Polygon", "crs": {"type": "name", "properties": {"name": "EPSG:32616"}}, "coordinates": [[[-5, 0], [10, 0], [10, 10], [-5, 0]]]}"#;
    assert_eq!(
        err(utm),
        "features[0]: coordinates [-5, 0] out of range (UTM easting in [0, 1000000] m, northing in [0, 10000000] m)"
    );
    let cell = GeoJsonOptions {
        cover: Cover::Cells,
        cell: -1.0,
        ..GeoJsonOptions::default()
    };
    assert!(
        import_geojson(&l_building(), &cell)
            .unwrap_err()
            .to_string()
            .starts_with("cell must be")
    );
}
