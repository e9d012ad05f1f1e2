//! The mission options as a front end gives them (the command line's `export` options, the
//! page's export options object): each left out takes [`MissionOptions::default`]'s value. The
//! one mapping of both onto [`MissionOptions`].

use super::{Airframe, MissionEnd, MissionOptions, Yaw};
use crate::io::export::ExportError;
use crate::io::export::fence::FenceOptions;
use crate::io::export::waypoints::Waypoints;
use crate::vehicle::Vehicle;
use serde::Deserialize;

/// The options of a mission export as given; `None` is the default.
#[derive(Clone, Copy, Debug, Default, PartialEq, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct MissionChoices {
    /// Waypoints every this many metres of arc length (not with `tolerance`).
    pub spacing: Option<f64>,
    /// Waypoints as few as keep every chord within this many metres of the curve.
    pub tolerance: Option<f64>,
    /// The vehicle's speed, m/s.
    pub speed: Option<f64>,
    /// The vehicle's largest turn rate, rad/s.
    pub max_turn_rate: Option<f64>,
    /// The vehicle's least speed, m/s.
    pub min_speed: Option<f64>,
    /// The vehicle's acceleration and braking limit, m/s².
    pub max_accel: Option<f64>,
    /// The vehicle's lateral acceleration limit, m/s².
    pub max_lateral_accel: Option<f64>,
    /// The vehicle's largest climb rate, m/s.
    pub max_climb_rate: Option<f64>,
    /// The vehicle's largest descent rate, m/s.
    pub max_descent_rate: Option<f64>,
    /// The vehicle's largest vertical acceleration, m/s².
    pub max_vertical_accel: Option<f64>,
    /// The vehicle's altitude band's floor, metres above the ground.
    pub min_altitude: Option<f64>,
    /// The vehicle's altitude band's ceiling, metres above the ground.
    pub max_altitude: Option<f64>,
    /// The height the vehicle keeps above roofs, metres.
    pub roof_clearance: Option<f64>,
    /// The kind of vehicle (`multirotor`, `fixed_wing`).
    pub vehicle: Option<Airframe>,
    /// How the mission ends.
    pub end: Option<MissionEnd>,
    /// Yaw at each item.
    pub yaw: Option<Yaw>,
    /// Most vertices of the geofence (0: no fence).
    pub fence_vertices: Option<usize>,
    /// How far the fence reaches past the path, metres.
    pub fence_reach: Option<f64>,
    /// The home position's altitude above mean sea level, metres.
    pub home_altitude: Option<f64>,
}

impl MissionChoices {
    /// The mission options these choices give (checked later by [`MissionOptions::validate`]);
    /// an error when both `spacing` and `tolerance` are given.
    pub fn options(&self) -> Result<MissionOptions, ExportError> {
        let d = MissionOptions::default();
        let waypoints = match (self.spacing, self.tolerance) {
            (Some(_), Some(_)) => {
                return Err(ExportError::BadOption {
                    option: "give",
                    message: "spacing or tolerance, not both".into(),
                });
            }
            (Some(s), None) => Waypoints::Spacing(s),
            (None, Some(t)) => Waypoints::Tolerance(t),
            (None, None) => d.waypoints,
        };
        Ok(MissionOptions {
            vehicle: Vehicle {
                speed: self.speed.unwrap_or(d.vehicle.speed),
                max_turn_rate: self.max_turn_rate.unwrap_or(d.vehicle.max_turn_rate),
                min_speed: self.min_speed.unwrap_or(d.vehicle.min_speed),
                max_accel: self.max_accel.unwrap_or(d.vehicle.max_accel),
                max_lateral_accel: self
                    .max_lateral_accel
                    .unwrap_or(d.vehicle.max_lateral_accel),
                max_climb_rate: self.max_climb_rate.unwrap_or(d.vehicle.max_climb_rate),
                max_descent_rate: self.max_descent_rate.unwrap_or(d.vehicle.max_descent_rate),
                max_vertical_accel: self
                    .max_vertical_accel
                    .unwrap_or(d.vehicle.max_vertical_accel),
                min_altitude: self.min_altitude.unwrap_or(d.vehicle.min_altitude),
                max_altitude: self.max_altitude.unwrap_or(d.vehicle.max_altitude),
                roof_clearance: self.roof_clearance.unwrap_or(d.vehicle.roof_clearance),
            },
            airframe: self.vehicle.unwrap_or(d.airframe),
            end: self.end.unwrap_or(d.end),
            yaw: self.yaw.unwrap_or(d.yaw),
            waypoints,
            fence: FenceOptions {
                max_vertices: self.fence_vertices.unwrap_or(d.fence.max_vertices),
                reach: self.fence_reach.unwrap_or(d.fence.reach),
            },
            home_altitude: self.home_altitude.unwrap_or(d.home_altitude),
            ..d
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn nothing_chosen_is_the_default_mission_and_each_choice_lands_in_its_option() {
        assert_eq!(
            MissionChoices::default().options(),
            Ok(MissionOptions::default())
        );
        let c: MissionChoices = serde_json::from_str(
            r#"{"spacing": 4, "speed": 9, "vehicle": "fixed_wing", "end": "rtl",
                "fence_vertices": 0, "home_altitude": 120}"#,
        )
        .unwrap();
        let o = c.options().unwrap();
        assert_eq!(o.waypoints, Waypoints::Spacing(4.0));
        assert_eq!(o.vehicle, Vehicle::new(9.0, 1.0).unwrap());
        assert_eq!((o.airframe, o.end), (Airframe::FixedWing, MissionEnd::Rtl));
        assert_eq!((o.fence.max_vertices, o.home_altitude), (0, 120.0));
        assert_eq!(o.yaw, MissionOptions::default().yaw);
    }

    #[test]
    fn spacing_and_tolerance_together_are_refused() {
        let c = MissionChoices {
            spacing: Some(2.0),
            tolerance: Some(0.1),
            ..MissionChoices::default()
        };
        assert_eq!(
            c.options().unwrap_err().to_string(),
            "give spacing or tolerance, not both"
        );
    }
}
