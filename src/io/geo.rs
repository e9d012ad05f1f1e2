//! Geographic coordinates: a local tangent plane around a map origin, and UTM (WGS84).
//!
//! Maps are flat, in metres east (`x`) and north (`y`) of their `(0, 0)` corner. A map with a
//! [`GeoOrigin`] is tied to the Earth by [`LocalFrame`], an equirectangular projection scaled
//! by the ellipsoid's radii of curvature at the origin. Its error grows with the square of the
//! distance: 0.48 m at the far corner of the 1.0 x 1.7 km Helsinki map, against PROJ's
//! azimuthal equidistant projection about the same origin; fine for city block maps.
//!
//! UTM is there because imagery comes in it (the Atlanta tile is EPSG:32616): [`utm_to_geo`]
//! and [`geo_to_utm`] are Krüger's series to third order in `n` (Karney 2011, as given in
//! "Transverse Mercator projection", eqs. for `α`, `β`, `δ`), accurate to a few millimetres
//! within a zone.

use crate::geometry::point::Point;
use crate::world::map::GeoOrigin;

/// WGS84 semi-major axis, metres.
pub const WGS84_A: f64 = 6_378_137.0;
/// WGS84 flattening.
pub const WGS84_F: f64 = 1.0 / 298.257_223_563;
/// UTM scale on the central meridian.
pub const UTM_K0: f64 = 0.9996;
/// UTM false easting, metres.
pub const UTM_FALSE_EASTING: f64 = 500_000.0;
/// UTM false northing in the southern hemisphere, metres.
pub const UTM_FALSE_NORTHING_SOUTH: f64 = 10_000_000.0;

/// A UTM zone: number `1..=60` and hemisphere.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct UtmZone {
    /// Zone number, `1..=60`.
    pub number: u8,
    /// Northern hemisphere (EPSG 326xx) rather than southern (327xx).
    pub north: bool,
}

impl UtmZone {
    /// The zone of an EPSG code `326xx` or `327xx` (WGS84 / UTM), `None` for any other code.
    pub fn from_epsg(code: u32) -> Option<UtmZone> {
        let (north, number) = match code {
            32601..=32660 => (true, code - 32600),
            32701..=32760 => (false, code - 32700),
            _ => return None,
        };
        Some(UtmZone {
            number: number as u8,
            north,
        })
    }

    /// Longitude of the zone's central meridian, degrees.
    pub fn central_meridian(self) -> f64 {
        f64::from(self.number) * 6.0 - 183.0
    }

    fn false_northing(self) -> f64 {
        if self.north {
            0.0
        } else {
            UTM_FALSE_NORTHING_SOUTH
        }
    }
}

/// Krüger series constants of WGS84: `n`, the rectifying radius `A`, and `α`, `β`, `δ`.
struct Kruger {
    a: f64,
    alpha: [f64; 3],
    beta: [f64; 3],
    delta: [f64; 3],
    n: f64,
}

fn kruger() -> Kruger {
    let n = WGS84_F / (2.0 - WGS84_F);
    let (n2, n3) = (n * n, n * n * n);
    Kruger {
        a: WGS84_A / (1.0 + n) * (1.0 + n2 / 4.0 + n2 * n2 / 64.0),
        alpha: [
            n / 2.0 - 2.0 / 3.0 * n2 + 5.0 / 16.0 * n3,
            13.0 / 48.0 * n2 - 3.0 / 5.0 * n3,
            61.0 / 240.0 * n3,
        ],
        beta: [
            n / 2.0 - 2.0 / 3.0 * n2 + 37.0 / 96.0 * n3,
            n2 / 48.0 + n3 / 15.0,
            17.0 / 480.0 * n3,
        ],
        delta: [
            2.0 * n - 2.0 / 3.0 * n2 - 2.0 * n3,
            7.0 / 3.0 * n2 - 8.0 / 5.0 * n3,
            56.0 / 15.0 * n3,
        ],
        n,
    }
}

/// Latitude and longitude (degrees) of a UTM position.
pub fn utm_to_geo(zone: UtmZone, easting: f64, northing: f64) -> GeoOrigin {
    let k = kruger();
    let xi = (northing - zone.false_northing()) / (UTM_K0 * k.a);
    let eta = (easting - UTM_FALSE_EASTING) / (UTM_K0 * k.a);
    let (mut xi1, mut eta1) = (xi, eta);
    for (j, b) in (1..=3).zip(k.beta) {
        let m = 2.0 * f64::from(j);
        xi1 -= b * (m * xi).sin() * (m * eta).cosh();
        eta1 -= b * (m * xi).cos() * (m * eta).sinh();
    }
    let chi = (xi1.sin() / eta1.cosh()).asin();
    let lat = chi
        + (1..=3)
            .zip(k.delta)
            .map(|(j, d)| d * (2.0 * f64::from(j) * chi).sin())
            .sum::<f64>();
    let lon = zone.central_meridian().to_radians() + eta1.sinh().atan2(xi1.cos());
    GeoOrigin::new(lat.to_degrees(), lon.to_degrees())
}

/// UTM easting and northing of a latitude and longitude (degrees) in the given zone.
pub fn geo_to_utm(zone: UtmZone, lat: f64, lon: f64) -> (f64, f64) {
    let k = kruger();
    let phi = lat.to_radians();
    let dlon = (lon - zone.central_meridian()).to_radians();
    let c = 2.0 * k.n.sqrt() / (1.0 + k.n);
    let t = (phi.sin().atanh() - c * (c * phi.sin()).atanh()).sinh();
    let xi1 = t.atan2(dlon.cos());
    let eta1 = (dlon.sin() / (1.0 + t * t).sqrt()).atanh();
    let (mut xi, mut eta) = (xi1, eta1);
    for (j, a) in (1..=3).zip(k.alpha) {
        let m = 2.0 * f64::from(j);
        xi += a * (m * xi1).sin() * (m * eta1).cosh();
        eta += a * (m * xi1).cos() * (m * eta1).sinh();
    }
    (
        UTM_FALSE_EASTING + UTM_K0 * k.a * eta,
        zone.false_northing() + UTM_K0 * k.a * xi,
    )
}

/// The bearing of UTM grid north at a position: degrees east of (clockwise from) true north.
///
/// Maps built on a UTM grid have `+y` along grid north, not true north; this is the rotation
/// a geo-referenced export would have to apply.
pub fn utm_grid_convergence(zone: UtmZone, easting: f64, northing: f64) -> f64 {
    const PROBE: f64 = 100.0; // metres north along the grid
    let a = utm_to_geo(zone, easting, northing);
    let b = utm_to_geo(zone, easting, northing + PROBE);
    let frame = LocalFrame::new(a);
    let d = frame.to_local(b.lat, b.lon);
    d.x.atan2(d.y).to_degrees()
}

/// Map metres around a geographic origin: equirectangular on the ellipsoid, turned by the
/// origin's `rotation` (the bearing of the map's `+y` axis).
///
/// ```text
/// east  = x cos γ + y sin γ        x = east cos γ - north sin γ
/// north = y cos γ - x sin γ        y = east sin γ + north cos γ
/// ```
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct LocalFrame {
    origin: GeoOrigin,
    /// `sin γ`, `cos γ` of the rotation.
    sin: f64,
    cos: f64,
    /// Metres per radian of longitude at the origin: `N cos φ0`.
    east_radius: f64,
    /// Metres per radian of latitude at the origin: the meridian radius `M`.
    north_radius: f64,
}

impl LocalFrame {
    /// The frame whose `(0, 0)` is `origin`.
    pub fn new(origin: GeoOrigin) -> Self {
        let e2 = WGS84_F * (2.0 - WGS84_F);
        let s = origin.lat.to_radians().sin();
        let w = (1.0 - e2 * s * s).sqrt();
        let prime_vertical = WGS84_A / w;
        let (sin, cos) = origin.rotation.to_radians().sin_cos();
        LocalFrame {
            origin,
            sin,
            cos,
            east_radius: prime_vertical * origin.lat.to_radians().cos(),
            north_radius: WGS84_A * (1.0 - e2) / (w * w * w),
        }
    }

    /// The origin.
    pub fn origin(&self) -> GeoOrigin {
        self.origin
    }

    /// Map metres of a latitude and longitude (degrees).
    pub fn to_local(&self, lat: f64, lon: f64) -> Point {
        let east = (lon - self.origin.lon).to_radians() * self.east_radius;
        let north = (lat - self.origin.lat).to_radians() * self.north_radius;
        Point::new(
            east * self.cos - north * self.sin,
            east * self.sin + north * self.cos,
        )
    }

    /// Latitude and longitude (degrees) of a map point.
    pub fn to_geo(&self, p: Point) -> GeoOrigin {
        let east = p.x * self.cos + p.y * self.sin;
        let north = p.y * self.cos - p.x * self.sin;
        GeoOrigin::new(
            self.origin.lat + (north / self.north_radius).to_degrees(),
            self.origin.lon + (east / self.east_radius).to_degrees(),
        )
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const ZONE_17N: UtmZone = UtmZone {
        number: 17,
        north: true,
    };

    #[test]
    fn cn_tower_matches_the_published_utm_position() {
        // Wikipedia, "Universal Transverse Mercator coordinate system": the CN Tower at
        // 43°38′33.24″N 79°23′13.7″W is 630084 m E, 4833438 m N in zone 17.
        let lat = 43.0 + 38.0 / 60.0 + 33.24 / 3600.0;
        let lon = -(79.0 + 23.0 / 60.0 + 13.7 / 3600.0);
        let (e, n) = geo_to_utm(ZONE_17N, lat, lon);
        assert!(
            (e - 630_084.0).abs() < 1.5 && (n - 4_833_438.0).abs() < 1.5,
            "{e} {n}"
        );
        let g = utm_to_geo(ZONE_17N, 630_084.0, 4_833_438.0);
        let back = LocalFrame::new(GeoOrigin::new(lat, lon)).to_local(g.lat, g.lon);
        assert!(back.x.abs() < 1.5 && back.y.abs() < 1.5, "{back:?}");
    }

    #[test]
    fn atlanta_tile_corner_matches_proj() {
        // PROJ 9 via pyproj: EPSG:32616 (733601, 3724689) -> EPSG:4326, and its meridian
        // convergence there (pyproj Proj.get_factors).
        let zone = UtmZone::from_epsg(32616).unwrap();
        let g = utm_to_geo(zone, 733_601.0, 3_724_689.0);
        let d = LocalFrame::new(GeoOrigin::new(
            33.636_418_038_931_47,
            -84.481_419_243_056_75,
        ))
        .to_local(g.lat, g.lon);
        assert!(d.to_vec2().length() < 0.005, "{d:?}");
        let gamma = utm_grid_convergence(zone, 733_601.0, 3_724_689.0);
        assert!((gamma - 1.395_736).abs() < 1e-3, "{gamma}");
    }

    #[test]
    fn a_frame_turned_by_the_grid_convergence_follows_the_utm_grid() {
        // PROJ: the tile's north-east corner, UTM (734051, 3725139), is at these lon/lat.
        let zone = UtmZone::from_epsg(32616).unwrap();
        let corner = utm_to_geo(zone, 733_601.0, 3_724_689.0);
        let rotation = utm_grid_convergence(zone, 733_601.0, 3_724_689.0);
        let ne_by_proj = GeoOrigin::new(33.640_373_952_840_52, -84.476_453_301_811_96);
        let miss = |frame: LocalFrame| {
            let g = frame.to_geo(Point::new(450.0, 450.0));
            LocalFrame::new(ne_by_proj)
                .to_local(g.lat, g.lon)
                .to_vec2()
                .length()
        };
        // Within the UTM scale error (k = 1.00027 here, 0.17 m over 636 m), and 15 m without the turn.
        assert!(miss(LocalFrame::new(GeoOrigin { rotation, ..corner })) < 0.3);
        assert!(miss(LocalFrame::new(corner)) > 10.0);
        let frame = LocalFrame::new(GeoOrigin { rotation, ..corner });
        let p = Point::new(123.0, -45.0);
        let g = frame.to_geo(p);
        assert!((frame.to_local(g.lat, g.lon) - p).length() < 1e-9);
    }

    #[test]
    fn inverse_undoes_forward_to_a_millimetre() {
        let zone = UtmZone::from_epsg(32616).unwrap();
        for (lat, lon) in [(33.65, -84.48), (0.5, -87.0), (60.0, -90.5), (10.0, -85.0)] {
            let (e, n) = geo_to_utm(zone, lat, lon);
            let g = utm_to_geo(zone, e, n);
            let d = LocalFrame::new(GeoOrigin::new(lat, lon)).to_local(g.lat, g.lon);
            assert!(d.x.abs() < 1e-3 && d.y.abs() < 1e-3, "{lat} {lon}: {d:?}");
        }
    }

    #[test]
    fn central_meridian_and_equator_are_the_false_origin() {
        let zone = UtmZone::from_epsg(32616).unwrap();
        assert_eq!(zone.central_meridian(), -87.0);
        let g = utm_to_geo(zone, UTM_FALSE_EASTING, 0.0);
        assert!(g.lat.abs() < 1e-12 && (g.lon + 87.0).abs() < 1e-12);
        // One degree of latitude along the meridian is 110574.4 m at the equator (times k0).
        let (_, n) = geo_to_utm(zone, 1.0, -87.0);
        assert!((n - 110_574.4 * UTM_K0).abs() < 0.5, "{n}");
        assert_eq!(
            UtmZone::from_epsg(32733),
            Some(UtmZone {
                number: 33,
                north: false
            })
        );
        assert_eq!(UtmZone::from_epsg(4326), None);
    }

    #[test]
    fn grid_convergence_is_dlon_sin_lat_to_first_order() {
        let zone = UtmZone::from_epsg(32616).unwrap();
        let (e, n) = geo_to_utm(zone, 33.6, -84.5);
        let gamma = utm_grid_convergence(zone, e, n);
        let first_order = 2.5 * 33.6_f64.to_radians().sin();
        assert!(
            (gamma - first_order).abs() < 0.01,
            "{gamma} vs {first_order}"
        );
    }

    #[test]
    fn local_frame_round_trips_and_scales() {
        let frame = LocalFrame::new(GeoOrigin::new(60.17, 24.94));
        let p = Point::new(812.5, -1234.0);
        let g = frame.to_geo(p);
        let q = frame.to_local(g.lat, g.lon);
        assert!((p - q).length() < 1e-9);
        // A degree of latitude near 60°N is about 111.4 km; of longitude, about 55.5 km (`N cos φ`).
        let north = frame.to_local(61.17, 24.94).y;
        let east = frame.to_local(60.17, 25.94).x;
        assert!(
            (north - 111_415.0).abs() < 5.0 && (east - 55_513.0).abs() < 5.0,
            "{north} {east}"
        );
    }
}
