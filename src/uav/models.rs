//! The UAV models of paper §3: the six-variable autopilot model (eq. 8), its constant-speed,
//! constant-height reduction (eq. 9) and the path generator (eq. 10), each stepped by RK4.
//!
//! The states are nalgebra vectors when integrated (`Vector3` for eqs. 9 and 10, `Vector6` for
//! eq. 8) and named fields everywhere else.
//!
//! Angles are radians, counter-clockwise from the x (east) axis; headings are not wrapped, so
//! a flown heading is a continuous function of time.

use crate::geometry::point::Point;
use crate::uav::rk4::rk4_step;
use nalgebra::{Vector3, Vector6};
use serde::{Deserialize, Serialize};

/// Standard gravity, m/s².
pub const GRAVITY: f64 = 9.806_65;

/// The bank angle that sets the default turn-rate limit, degrees (a small helicopter).
pub const DEFAULT_BANK_ANGLE_DEG: f64 = 30.0;

/// The turn rate of a coordinated turn at `bank` radians and `speed` m/s: `u = g tan(φ) / v`.
pub fn bank_limited_turn_rate(speed: f64, bank: f64) -> f64 {
    GRAVITY * bank.tan() / speed
}

/// The positive constants `α_*` of eqs. (8) and (9), 1/s (`alpha_h` is 1/s²).
///
/// The paper leaves them to the autopilot. The defaults give a heading time constant of
/// 0.5 s, a speed time constant of 1 s, and a critically damped height loop
/// (`α_ḣ² = 4 α_h`) with a 1 s time constant.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct AutopilotGains {
    /// `α_ψ`: heading response to the course command.
    pub alpha_psi: f64,
    /// `α_v`: speed response to the speed command.
    pub alpha_v: f64,
    /// `α_h`: height stiffness.
    pub alpha_h: f64,
    /// `α_ḣ`: climb-rate damping.
    pub alpha_h_dot: f64,
}

impl AutopilotGains {
    /// The defaults.
    pub const DEFAULT: AutopilotGains = AutopilotGains {
        alpha_psi: 2.0,
        alpha_v: 1.0,
        alpha_h: 1.0,
        alpha_h_dot: 2.0,
    };
}

impl Default for AutopilotGains {
    fn default() -> Self {
        AutopilotGains::DEFAULT
    }
}

/// Position and heading in the plane: the state of eqs. (9) and (10).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Pose {
    /// East position `z_x` (or `x_r`), metres.
    pub x: f64,
    /// North position `z_y` (or `y_r`), metres.
    pub y: f64,
    /// Heading `ψ`, radians.
    pub psi: f64,
}

impl Pose {
    /// A pose from position and heading.
    pub const fn new(x: f64, y: f64, psi: f64) -> Self {
        Pose { x, y, psi }
    }

    /// The position.
    pub const fn position(self) -> Point {
        Point::new(self.x, self.y)
    }

    /// `[x, y, ψ]`, the state RK4 integrates.
    pub fn to_vector(self) -> Vector3<f64> {
        Vector3::new(self.x, self.y, self.psi)
    }

    /// The pose of the state `[x, y, ψ]`.
    pub fn from_vector(v: &Vector3<f64>) -> Self {
        Pose::new(v.x, v.y, v.z)
    }
}

/// Eq. (10), the path generator: a point at constant speed whose turn rate is the input.
///
/// ```text
/// x_r' = v^c cos ψ_r
/// y_r' = v^c sin ψ_r
/// ψ_r' = u
/// ```
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PathGenerator {
    /// `v^c`, m/s.
    pub speed: f64,
}

impl PathGenerator {
    /// The right-hand side of eq. (10) under turn rate `u`.
    pub fn rates(&self, pose: Pose, u: f64) -> Vector3<f64> {
        Vector3::new(self.speed * pose.psi.cos(), self.speed * pose.psi.sin(), u)
    }

    /// The pose `dt` later, `u` held over the step (RK4).
    pub fn step(&self, pose: Pose, u: f64, dt: f64) -> Pose {
        Pose::from_vector(&rk4_step(
            |y| self.rates(Pose::from_vector(y), u),
            &pose.to_vector(),
            dt,
        ))
    }
}

/// Eq. (9), the constant-speed, constant-height autopilot: the heading follows the course
/// command `ψ^c` as a first-order lag.
///
/// ```text
/// z_x' = v cos ψ
/// z_y' = v sin ψ
/// ψ'   = α_ψ (ψ^c - ψ)
/// ```
/// `ψ^c` is taken as given, not wrapped: a guidance law sends it within half a turn of `ψ`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct CourseModel {
    /// `v = v^c`, m/s.
    pub speed: f64,
    /// `α_ψ`, 1/s.
    pub alpha_psi: f64,
}

impl CourseModel {
    /// The heading rate `α_ψ (ψ^c - ψ)`.
    pub fn turn_rate(&self, psi: f64, course: f64) -> f64 {
        self.alpha_psi * (course - psi)
    }

    /// The right-hand side of eq. (9) under course command `course`.
    pub fn rates(&self, pose: Pose, course: f64) -> Vector3<f64> {
        Vector3::new(
            self.speed * pose.psi.cos(),
            self.speed * pose.psi.sin(),
            self.turn_rate(pose.psi, course),
        )
    }

    /// The pose `dt` later, `course` held over the step (RK4).
    pub fn step(&self, pose: Pose, course: f64, dt: f64) -> Pose {
        Pose::from_vector(&rk4_step(
            |y| self.rates(Pose::from_vector(y), course),
            &pose.to_vector(),
            dt,
        ))
    }
}

/// The state of eq. (8).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct SixState {
    /// East position `z_x`, metres.
    pub x: f64,
    /// North position `z_y`, metres.
    pub y: f64,
    /// Heading `ψ`, radians.
    pub psi: f64,
    /// Speed `v`, m/s.
    pub v: f64,
    /// Height `h`, metres.
    pub h: f64,
    /// Climb rate `ḣ`, m/s.
    pub h_dot: f64,
}

impl SixState {
    /// `[x, y, ψ, v, h, ḣ]`, the state RK4 integrates.
    pub fn to_vector(self) -> Vector6<f64> {
        Vector6::new(self.x, self.y, self.psi, self.v, self.h, self.h_dot)
    }

    /// The state of the vector `[x, y, ψ, v, h, ḣ]`.
    pub fn from_vector(s: &Vector6<f64>) -> Self {
        SixState {
            x: s[0],
            y: s[1],
            psi: s[2],
            v: s[3],
            h: s[4],
            h_dot: s[5],
        }
    }

    /// The planar part.
    pub const fn pose(self) -> Pose {
        Pose::new(self.x, self.y, self.psi)
    }
}

/// The commands `ψ^c`, `v^c`, `h^c` passed to the autopilot of eq. (8).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct AutopilotCommand {
    /// `ψ^c`, radians.
    pub course: f64,
    /// `v^c`, m/s.
    pub speed: f64,
    /// `h^c`, metres.
    pub height: f64,
}

/// Eq. (8), the six-variable model of a UAV with an autopilot holding course, speed and height.
///
/// ```text
/// z_x' = v cos ψ
/// z_y' = v sin ψ
/// ψ'   = α_ψ (ψ^c - ψ)
/// v'   = α_v (v^c - v)
/// h''  = -α_ḣ ḣ + α_h (h^c - h)
/// ```
/// With `v = v^c`, `h = h^c` and `ḣ = 0` it is eq. (9).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct SixStateModel {
    /// The constants `α_*`.
    pub gains: AutopilotGains,
}

impl SixStateModel {
    /// The right-hand side of eq. (8), as `[z_x', z_y', ψ', v', ḣ, ḧ]`.
    pub fn rates(&self, s: SixState, c: AutopilotCommand) -> Vector6<f64> {
        let g = &self.gains;
        Vector6::new(
            s.v * s.psi.cos(),
            s.v * s.psi.sin(),
            g.alpha_psi * (c.course - s.psi),
            g.alpha_v * (c.speed - s.v),
            s.h_dot,
            -g.alpha_h_dot * s.h_dot + g.alpha_h * (c.height - s.h),
        )
    }

    /// The state `dt` later, the command held over the step (RK4).
    pub fn step(&self, s: SixState, c: AutopilotCommand, dt: f64) -> SixState {
        SixState::from_vector(&rk4_step(
            |y| self.rates(SixState::from_vector(y), c),
            &s.to_vector(),
            dt,
        ))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::f64::consts::{FRAC_PI_2, PI};

    const V: f64 = 10.0;

    fn fly_generator(u: f64, t: f64, dt: f64) -> Pose {
        let m = PathGenerator { speed: V };
        let n = (t / dt).round() as usize;
        (0..n).fold(Pose::new(1.0, 2.0, 0.3), |p, _| m.step(p, u, dt))
    }

    /// Eq. (10) under constant `u` from (1, 2) heading 0.3: a circle of radius `v / u`.
    fn circle(u: f64, t: f64) -> Pose {
        let (r, psi) = (V / u, 0.3 + u * t);
        Pose::new(
            1.0 + r * (psi.sin() - 0.3f64.sin()),
            2.0 - r * (psi.cos() - 0.3f64.cos()),
            psi,
        )
    }

    #[test]
    fn straight_flight_covers_v_t() {
        let p = fly_generator(0.0, 7.0, 0.1);
        let d = p.position().distance(Point::new(1.0, 2.0));
        assert!((d - V * 7.0).abs() < 1e-10, "{d}");
        assert!((p.y - 2.0 - (p.x - 1.0) * 0.3f64.tan()).abs() < 1e-10);
    }

    #[test]
    fn constant_turn_rate_flies_a_circle_of_radius_v_over_u() {
        let u = 0.4;
        let r = V / u;
        let centre = Point::new(1.0 - r * 0.3f64.sin(), 2.0 + r * 0.3f64.cos());
        let m = PathGenerator { speed: V };
        let mut p = Pose::new(1.0, 2.0, 0.3);
        for _ in 0..400 {
            p = m.step(p, u, 0.05);
            assert!((p.position().distance(centre) - r).abs() < 1e-6);
        }
        assert!(p.position().distance(circle(u, 20.0).position()) < 1e-6);
    }

    #[test]
    fn rk4_error_on_the_circle_shrinks_with_order_four() {
        let (u, t) = (0.5, 8.0);
        let err = |dt| {
            fly_generator(u, t, dt)
                .position()
                .distance(circle(u, t).position())
        };
        for dt in [0.4, 0.2, 0.1] {
            let ratio = err(dt) / err(dt / 2.0);
            assert!((ratio - 16.0).abs() < 1.0, "dt={dt}: ratio {ratio}");
        }
    }

    #[test]
    fn eq9_heading_converges_to_the_course_at_rate_alpha_psi() {
        // ψ(t) = ψ^c + (ψ0 - ψ^c) e^(-α_ψ t).
        let m = CourseModel {
            speed: V,
            alpha_psi: 1.5,
        };
        let (course, psi0, dt) = (FRAC_PI_2, -0.5, 0.01);
        let mut p = Pose::new(0.0, 0.0, psi0);
        for i in 1..=500 {
            p = m.step(p, course, dt);
            let expected = course + (psi0 - course) * (-1.5 * dt * i as f64).exp();
            // RK4's local error here is (α_ψ dt)^5 / 120 of the gap, about 1e-11 rad a step.
            assert!(
                (p.psi - expected).abs() < 1e-8,
                "step {i}: {} vs {expected}",
                p.psi
            );
        }
        // Once on course it flies straight at v along ψ^c.
        let q = (0..100).fold(Pose::new(0.0, 0.0, course), |q, _| m.step(q, course, dt));
        assert!(q.x.abs() < 1e-12 && (q.y - V).abs() < 1e-10);
    }

    #[test]
    fn eq8_speed_and_height_follow_their_closed_forms() {
        // v = v^c + (v0 - v^c) e^(-α_v t); critically damped height with α_ḣ = 2, α_h = 1:
        // h = h^c + (h0 - h^c)(1 + t) e^(-t) from rest.
        let m = SixStateModel::default();
        let c = AutopilotCommand {
            course: 0.0,
            speed: 12.0,
            height: 30.0,
        };
        let mut s = SixState {
            v: 8.0,
            h: 20.0,
            ..SixState::default()
        };
        let dt = 0.01;
        for i in 1..=600 {
            s = m.step(s, c, dt);
            let t = dt * i as f64;
            assert!((s.v - (12.0 - 4.0 * (-t).exp())).abs() < 1e-9, "t={t}");
            assert!(
                (s.h - (30.0 - 10.0 * (1.0 + t) * (-t).exp())).abs() < 1e-9,
                "t={t}"
            );
        }
    }

    #[test]
    fn eq8_at_commanded_speed_and_height_is_eq9() {
        let gains = AutopilotGains {
            alpha_psi: 0.8,
            ..AutopilotGains::DEFAULT
        };
        let six = SixStateModel { gains };
        let four = CourseModel {
            speed: V,
            alpha_psi: 0.8,
        };
        let c = AutopilotCommand {
            course: PI,
            speed: V,
            height: 20.0,
        };
        let mut s = SixState {
            v: V,
            h: 20.0,
            ..SixState::default()
        };
        let mut p = s.pose();
        for _ in 0..300 {
            s = six.step(s, c, 0.02);
            p = four.step(p, c.course, 0.02);
        }
        assert!(
            s.pose().position().distance(p.position()) < 1e-12 && (s.psi - p.psi).abs() < 1e-12
        );
        assert_eq!((s.v, s.h, s.h_dot), (V, 20.0, 0.0));
    }

    #[test]
    fn thirty_degree_bank_at_ten_metres_per_second() {
        let u = bank_limited_turn_rate(10.0, DEFAULT_BANK_ANGLE_DEG.to_radians());
        assert!((u - 9.806_65 / 3f64.sqrt() / 10.0).abs() < 1e-12);
    }
}
