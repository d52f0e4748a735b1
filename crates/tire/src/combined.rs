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

/// The pure-slip values the ellipse combines.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PureSlipForces {
    /// Pure longitudinal force Fx0(kappa), N.
    pub fx0_n: f64,
    /// Pure lateral force Fy0(alpha), N.
    pub fy0_n: f64,
    /// Fx0 at kappa = 0 (the residual), N.
    pub fx0_at_zero_n: f64,
    /// Fy0 at alpha = 0 (the residual), N.
    pub fy0_at_zero_n: f64,
    /// Longitudinal peak force D_x > 0, N.
    pub peak_x_n: f64,
    /// Lateral peak force D_y > 0, N.
    pub peak_y_n: f64,
}

/// Combined forces and the reduction factors that made them.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct CombinedForces {
    /// Combined longitudinal force, N.
    pub fx_n: f64,
    /// Combined lateral force, N.
    pub fy_n: f64,
    /// Reduction of the slip-driven part of Fx, in [0, 1].
    pub factor_x: f64,
    /// Reduction of the slip-driven part of Fy, in [0, 1] (also used for Mz).
    pub factor_y: f64,
}

/// Combine pure-slip forces by the friction ellipse (see the module doc).
pub fn friction_ellipse(kappa: f64, tan_alpha: f64, p: &PureSlipForces) -> CombinedForces {
    let dfx = p.fx0_n - p.fx0_at_zero_n;
    let dfy = p.fy0_n - p.fy0_at_zero_n;
    let factor = |own_slip: f64, own_peak_other: f64, other_slip: f64, d_force: f64| {
        let num = own_slip.abs() * own_peak_other;
        // sqrt of the sum of squares rather than hypot (4x faster; the products stay far
        // below overflow: slips and forces of a tire).
        let (a, b) = (own_slip * own_peak_other, d_force * other_slip);
        let den = (a * a + b * b).sqrt();
        if den > 0.0 && den.is_finite() {
            (num / den).clamp(0.0, 1.0)
        } else if other_slip == 0.0 {
            1.0
        } else {
            0.0
        }
    };
    let factor_x = factor(kappa, p.peak_y_n, tan_alpha, dfx);
    let factor_y = factor(tan_alpha, p.peak_x_n, kappa, dfy);
    CombinedForces {
        fx_n: p.fx0_at_zero_n + factor_x * dfx,
        fy_n: p.fy0_at_zero_n + factor_y * dfy,
        factor_x,
        factor_y,
    }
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
