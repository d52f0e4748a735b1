//! Combined slip by the friction ellipse (seed eq. 5), for PAC89 and for Magic Formula files
//! that ask for it (FE_METHOD = 'YES') or carry no combined-slip coefficients.
//!
//! The pure-slip forces `Fx0(kappa)`, `Fy0(alpha)` are reduced by factors `c_x, c_y` in
//! [0, 1] that put the resultant on the ellipse of the peak forces `D_x, D_y` in the direction
//! of the sliding velocity `(kappa, tan(alpha))`:
//!
//! ```text
//! c_x = |kappa| D_y / hypot(kappa D_y, dFx0 tan(alpha))
//! c_y = |tan(alpha)| D_x / hypot(tan(alpha) D_x, dFy0 kappa)
//! ```
//!
//! which is `mu_x = 1 / sqrt(1/mu_x0^2 + tan^2(beta)/mu_y,max^2)` with `tan(beta) =
//! |tan(alpha)| / |kappa|` (and likewise for y), the friction-ellipse rule of Project
//! Chrono's PAC89 tire and of MF-Tyre's FE method, written without divisions that fail at zero
//! slip. `dF0 = F0 - F0(slip = 0)`: the reduction acts on the slip-driven part of the force,
//! the zero-slip residual (ply steer, conicity, rolling offsets) is kept, so the result is
//! continuous at zero slip. With `alpha = 0` it gives `Fx = Fx0(kappa)` exactly, with
//! `kappa = 0` it gives `Fy = Fy0(alpha)` exactly, and `|F| <= max(|F0|, |F0(0)|)` always.

use crate::lanes::Real;

/// The pure-slip values the ellipse combines (for one tire, or four in lanes).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PureSlipForces<T = f64> {
    /// Pure longitudinal force Fx0(kappa), N.
    pub fx0_n: T,
    /// Pure lateral force Fy0(alpha), N.
    pub fy0_n: T,
    /// Fx0 at kappa = 0 (the residual), N.
    pub fx0_at_zero_n: T,
    /// Fy0 at alpha = 0 (the residual), N.
    pub fy0_at_zero_n: T,
    /// Longitudinal peak force D_x > 0, N.
    pub peak_x_n: T,
    /// Lateral peak force D_y > 0, N.
    pub peak_y_n: T,
}

/// Combined forces and the reduction factors that made them.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct CombinedForces<T = f64> {
    /// Combined longitudinal force, N.
    pub fx_n: T,
    /// Combined lateral force, N.
    pub fy_n: T,
    /// Reduction of the slip-driven part of Fx, in [0, 1].
    pub factor_x: T,
    /// Reduction of the slip-driven part of Fy, in [0, 1] (also used for Mz).
    pub factor_y: T,
}

/// Combine pure-slip forces by the friction ellipse (see the module doc).
#[inline(always)]
pub fn friction_ellipse<T: Real>(
    kappa: T,
    tan_alpha: T,
    p: &PureSlipForces<T>,
) -> CombinedForces<T> {
    let dfx = p.fx0_n - p.fx0_at_zero_n;
    let dfy = p.fy0_n - p.fy0_at_zero_n;
    let factor_x = reduction(kappa, p.peak_y_n, tan_alpha, dfx);
    let factor_y = reduction(tan_alpha, p.peak_x_n, kappa, dfy);
    CombinedForces {
        fx_n: p.fx0_at_zero_n + factor_x * dfx,
        fy_n: p.fy0_at_zero_n + factor_y * dfy,
        factor_x,
        factor_y,
    }
}

/// The reduction of one force: `|own_slip| D_other / hypot(own_slip D_other, dF0 other_slip)`
/// in [0, 1] (module doc).
#[inline(always)]
fn reduction<T: Real>(own_slip: T, own_peak_other: T, other_slip: T, d_force: T) -> T {
    let (zero, one) = (T::splat(0.0), T::splat(1.0));
    let num = own_slip.abs() * own_peak_other;
    // sqrt of the sum of squares rather than hypot (4x faster; the products stay far below
    // overflow: slips and forces of a tire).
    let (a, b) = (own_slip * own_peak_other, d_force * other_slip);
    let den = (a * a + b * b).sqrt();
    // No sliding (den = 0): the other slip alone decides whether this force stays.
    T::select(
        den.gt(zero) & den.is_finite(),
        (num / den).clamp(zero, one),
        T::select(other_slip.eq(zero), one, zero),
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    fn pure(fx0: f64, fy0: f64) -> PureSlipForces {
        PureSlipForces {
            fx0_n: fx0,
            fy0_n: fy0,
            fx0_at_zero_n: -40.0,
            fy0_at_zero_n: 100.0,
            peak_x_n: 5000.0,
            peak_y_n: 4500.0,
        }
    }

    #[test]
    fn reduces_to_pure_slip() {
        let c = friction_ellipse(0.1, 0.0, &pure(4000.0, 100.0));
        assert_eq!(c.fx_n, 4000.0);
        assert_eq!(c.fy_n, 100.0);
        let c = friction_ellipse(0.0, 0.1, &pure(-40.0, 3500.0));
        assert_eq!(c.fy_n, 3500.0);
        assert_eq!(c.fx_n, -40.0);
        let c = friction_ellipse(0.0, 0.0, &pure(-40.0, 100.0));
        assert_eq!((c.fx_n, c.fy_n), (-40.0, 100.0));
    }

    #[test]
    fn locked_wheel_force_points_along_the_sliding() {
        // kappa = -1 (locked), tan(alpha) = 0.1: the resultant is close to the sliding
        // direction (-1, -0.1) scaled... its lateral/longitudinal ratio is ~0.1.
        let c = friction_ellipse(-1.0, 0.1, &pure(-4500.0, 4000.0));
        let ratio = (c.fy_n - 100.0) / (c.fx_n + 40.0);
        assert!(ratio.abs() < 0.15 && c.fx_n < -4000.0, "{c:?}");
        assert!(c.factor_x <= 1.0 && c.factor_y <= 1.0);
    }
}
