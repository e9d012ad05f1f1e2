//! The classical fourth-order Runge–Kutta step that integrates the UAV models of
//! [`crate::uav::models`] at a fixed `dt`.
//!
//! The models are autonomous once the command is held over the step (zero-order hold, the way
//! an autopilot receives a command per guidance cycle), so the right-hand side takes the state
//! only. The state is a nalgebra `SVector<f64, N>`: sums and scalings read as the formula, and
//! each component is computed in the same order as the formula written out by hand.

use nalgebra::SVector;

/// One RK4 step of `y' = f(y)` from `y` over `h`.
///
/// ```text
/// k1 = f(y)            k2 = f(y + h/2 k1)
/// k3 = f(y + h/2 k2)   k4 = f(y + h k3)
/// y(h) ≈ y + h/6 (k1 + 2 k2 + 2 k3 + k4)      local error O(h^5), global O(h^4)
/// ```
pub fn rk4_step<const N: usize>(
    f: impl Fn(&SVector<f64, N>) -> SVector<f64, N>,
    y: &SVector<f64, N>,
    h: f64,
) -> SVector<f64, N> {
    let k1 = f(y);
    let k2 = f(&(y + k1 * (0.5 * h)));
    let k3 = f(&(y + k2 * (0.5 * h)));
    let k4 = f(&(y + k3 * h));
    y + (k1 + k2 * 2.0 + k3 * 2.0 + k4) * (h / 6.0)
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::{Vector1, Vector2};

    /// Integrates `y' = f(y)` from `y0` over `[0, t]` in `n` steps.
    fn integrate<const N: usize>(
        f: impl Fn(&SVector<f64, N>) -> SVector<f64, N> + Copy,
        y0: SVector<f64, N>,
        t: f64,
        n: usize,
    ) -> SVector<f64, N> {
        (0..n).fold(y0, |y, _| rk4_step(f, &y, t / n as f64))
    }

    #[test]
    fn exponential_growth_error_shrinks_with_order_four() {
        let exact = 1f64.exp();
        let err =
            |n| (integrate(|y: &Vector1<f64>| *y, Vector1::new(1.0), 1.0, n)[0] - exact).abs();
        for n in [16, 32, 64] {
            let ratio = err(n) / err(2 * n);
            assert!((ratio - 16.0).abs() < 0.5, "n={n}: ratio {ratio}");
        }
    }

    #[test]
    fn harmonic_oscillator_matches_cos_and_sin() {
        // x'' = -x with x(0) = 1, x'(0) = 0: x = cos t, x' = -sin t.
        let y = integrate(
            |y: &Vector2<f64>| Vector2::new(y[1], -y[0]),
            Vector2::new(1.0, 0.0),
            2.0,
            2000,
        );
        assert!(
            (y[0] - 2f64.cos()).abs() < 1e-12 && (y[1] + 2f64.sin()).abs() < 1e-12,
            "{y:?}"
        );
    }

    #[test]
    fn polynomials_up_to_degree_four_are_exact() {
        // y' = 4 t^3 with t carried as a state: y = t^4, which RK4 integrates exactly.
        let y = integrate(
            |y: &Vector2<f64>| Vector2::new(1.0, 4.0 * y[0].powi(3)),
            Vector2::zeros(),
            2.0,
            3,
        );
        assert!((y[1] - 16.0).abs() < 1e-12, "{y:?}");
    }
}
