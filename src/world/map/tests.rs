//! Tests of `map.rs`.

use super::*;

const GOOD: &str = r#"{"version": 1, "width": 200, "height": 150, "start": [10, 10],
    "goal": [190, 140], "obstacles": [{"x": 50, "y": 40, "w": 30, "h": 20, "height": 12}]}"#;

fn error_of(text: &str) -> String {
    Map::from_json_str(text).unwrap_err().to_string()
}

fn with(key: &str, value: &str) -> String {
    let mut v: Value = serde_json::from_str(GOOD).unwrap();
    v[key] = serde_json::from_str(value).unwrap();
    v.to_string()
}

#[test]
fn loads_a_good_map() {
    let m = Map::from_json_str(GOOD).unwrap();
    assert_eq!(m.obstacles.len(), 1);
    assert_eq!(m.obstacles[0].height, Some(12.0));
    assert_eq!(m.start, Point::new(10.0, 10.0));
}

#[test]
fn round_trips_through_json() {
    let m = Map::from_json_str(GOOD).unwrap();
    assert_eq!(Map::from_json_str(&m.to_json_string()).unwrap(), m);
}

#[test]
fn names_the_bad_obstacle_field_and_value() {
    let text = with(
        "obstacles",
        r#"[{"x":1,"y":1,"w":1,"h":1},{"x":1,"y":1,"w":1,"h":1},
        {"x":1,"y":1,"w":1,"h":1},{"x":1,"y":1,"w":-2,"h":1}]"#,
    );
    assert_eq!(error_of(&text), "obstacles[3].w must be > 0, got -2");
    let text = with("obstacles", r#"[{"x":1,"y":1,"w":1}]"#);
    assert_eq!(error_of(&text), "obstacles[0].h is missing");
}

#[test]
fn start_outside_the_area_is_refused() {
    assert_eq!(
        error_of(&with("start", "[250, 10]")),
        "start [250, 10] lies outside the 200 x 150 m area"
    );
}

#[test]
fn refuses_unknown_versions_missing_fields_and_bad_types() {
    assert!(error_of(&with("version", "7")).starts_with("version 7 is not supported"));
    assert_eq!(error_of(r#"{"version":1}"#), "width is missing");
    assert_eq!(
        error_of(&with("goal", "[1]")),
        "goal must be an [x, y] pair of numbers"
    );
    assert_eq!(
        error_of(&with("width", "\"wide\"")),
        "width must be a number"
    );
    assert_eq!(
        error_of(&with("clearance", "-1")),
        "clearance must be >= 0, got -1"
    );
    assert!(error_of("{not json").starts_with("not a valid map file"));
    assert_eq!(error_of("[1, 2]"), "map must be an object");
}

#[test]
fn origin_rotation_is_optional_and_round_trips() {
    let m = Map::from_json_str(&with(
        "origin",
        r#"{"lat": 33.6, "lon": -84.5, "rotation": 1.4}"#,
    ))
    .unwrap();
    assert_eq!(
        m.origin,
        Some(GeoOrigin {
            rotation: 1.4,
            ..GeoOrigin::new(33.6, -84.5)
        })
    );
    assert_eq!(Map::from_json_str(&m.to_json_string()).unwrap(), m);
    let plain = Map::from_json_str(&with("origin", r#"{"lat": 60, "lon": 25}"#)).unwrap();
    assert_eq!(plain.origin, Some(GeoOrigin::new(60.0, 25.0)));
    assert!(!plain.to_json_string().contains("rotation"));
    let bad = with("origin", r#"{"lat": 60, "lon": 25, "rotation": 400}"#);
    assert_eq!(
        error_of(&bad),
        "origin.rotation must be an angle in [-180, 180] degrees"
    );
}

#[test]
fn non_finite_numbers_are_refused() {
    // JSON has no NaN; a huge literal is refused by the parser, naming where it is.
    assert!(
        error_of(r#"{"version": 1, "width": 1e999}"#).contains("number out of range at line 1")
    );
    let mut m = Map::from_json_str(GOOD).unwrap();
    m.obstacles[0].x = f64::NAN;
    assert_eq!(
        m.validate().unwrap_err().to_string(),
        "obstacles[0].x must be a finite number"
    );
}
