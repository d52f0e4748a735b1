//! Slip kinematics (seed eqs. 3-4): longitudinal slip and slip angle from the velocity of
//! the wheel centre, the wheel spin and the effective rolling radius, and the low-speed fade.
//!
//! ISO 8855 / ISO-W conventions, as MF-Tyre and the seed paper use them:
//! slip velocity `V_sx = V_cx - Omega * R_e`, `V_sy = V_cy` (no turn slip);
//! `kappa = -V_sx / |V_cx|` (seed eq. 4, with `|V_cx|` so reversing works),
//! `tan(alpha) = V_sy / |V_cx|` (seed eq. 3). A tire's Fy opposes alpha (negative
//! cornering stiffness in these axes).
//!
//! Below the file's VXLOW the denominator `|V_cx|` is held at VXLOW, so slips (and forces)
//! stay finite and continuous through zero speed, and a parked wheel (no slip velocity) has
//! zero slip.

use serde::{Deserialize, Serialize};

use crate::lanes::{Math, Real};

/// Velocity state of one wheel, in the wheel's own axes (ISO-W, x along the wheel heading).
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct WheelVelocity {
    /// Forward velocity of the wheel centre along the wheel heading V_cx, m/s.
    pub vx_mps: f64,
    /// Lateral velocity of the wheel centre V_cy, m/s (positive to the left).
    pub vy_mps: f64,
    /// Wheel spin rate Omega, rad/s (positive rolling forward).
    pub omega_radps: f64,
}

/// Slips of one wheel and the slip velocities they come from.
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct Slip {
    /// Longitudinal slip kappa, dimensionless.
    pub kappa: f64,
    /// Slip angle alpha, rad.
    pub alpha_rad: f64,
    /// Longitudinal slip velocity V_sx = V_cx - Omega * R_e, m/s.
    pub vsx_mps: f64,
    /// Lateral slip velocity V_sy = V_cy, m/s.
    pub vsy_mps: f64,
}

/// Smallest low-speed threshold used, m/s, whatever a file says (keeps denominators > 0).
pub const MIN_LOW_SPEED_MPS: f64 = 1e-3;

/// The slip denominator `|V_cx|` held at the low-speed threshold `vx_low_mps` below it, m/s.
pub fn slip_denominator_mps(vx_mps: f64, vx_low_mps: f64) -> f64 {
    vx_mps.abs().max(vx_low_mps.max(MIN_LOW_SPEED_MPS))
}

/// Steady-state slips (seed eqs. 3-4) of a wheel with effective rolling radius `re_m`.
pub fn steady_slip(v: &WheelVelocity, re_m: f64, vx_low_mps: f64) -> Slip {
    let vsx = v.vx_mps - v.omega_radps * re_m;
    let vsy = v.vy_mps;
    let den = slip_denominator_mps(v.vx_mps, vx_low_mps);
    Slip {
        kappa: -vsx / den,
        alpha_rad: (vsy / den).atan(),
        vsx_mps: vsx,
        vsy_mps: vsy,
    }
}

/// Fade factor for slip-independent offsets (shifts, residual moments) at low speed:
/// 0 at standstill, rising smoothly (half cosine) to 1 at `vx_low_mps` and above, so a parked
/// tire makes no force that would creep the car. Same shape as MF-Tyre's low-speed reduction.
pub fn low_speed_factor(vx_mps: f64, vx_low_mps: f64) -> f64 {
    let v_low = vx_low_mps.max(MIN_LOW_SPEED_MPS);
    let v = vx_mps.abs();
    if v >= v_low {
        1.0
    } else {
        0.5 * (1.0 - (std::f64::consts::PI * v / v_low).cos())
    }
}

/// [`low_speed_factor`] of every lane (the same formula, its branch a select).
#[inline(always)]
pub(crate) fn low_speed_factor_of<T: Real, M: Math<T>>(vx_mps: T, vx_low_mps: T) -> T {
    let v_low = vx_low_mps.max(T::splat(MIN_LOW_SPEED_MPS));
    let v = vx_mps.abs();
    let one = T::splat(1.0);
    let faded = T::splat(0.5) * (one - M::cos(T::splat(std::f64::consts::PI) * v / v_low));
    T::select(v.ge(v_low), one, faded)
}

/// Smooth sign of the rolling direction for rolling resistance: -1..1, linear below
/// `vx_low_mps`, so a parked wheel has no rolling-resistance moment.
pub fn rolling_direction(vx_mps: f64, vx_low_mps: f64) -> f64 {
    rolling_direction_of(vx_mps, vx_low_mps)
}

/// [`rolling_direction`] of every lane.
#[inline(always)]
pub(crate) fn rolling_direction_of<T: Real>(vx_mps: T, vx_low_mps: T) -> T {
    let one = T::splat(1.0);
    (vx_mps / vx_low_mps.max(T::splat(MIN_LOW_SPEED_MPS))).clamp(-one, one)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn free_rolling_has_no_slip() {
        let v = WheelVelocity {
            vx_mps: 20.0,
            vy_mps: 0.0,
            omega_radps: 20.0 / 0.3,
        };
        let s = steady_slip(&v, 0.3, 1.0);
        assert!(s.kappa.abs() < 1e-12 && s.alpha_rad.abs() < 1e-12);
    }

    #[test]
    fn signs_follow_iso() {
        // Driving: the wheel turns faster than it rolls -> kappa > 0.
        let v = WheelVelocity {
            vx_mps: 10.0,
            vy_mps: -1.0,
            omega_radps: 11.0 / 0.3,
        };
        let s = steady_slip(&v, 0.3, 1.0);
        assert!((s.kappa - 0.1).abs() < 1e-12);
        // Moving to the right (-y): negative alpha (and a leftward, positive Fy).
        assert!((s.alpha_rad + 0.1f64.atan()).abs() < 1e-12);
        // Reversing with the wheel spinning backwards faster: kappa < 0 pushes backwards.
        let v = WheelVelocity {
            vx_mps: -10.0,
            vy_mps: 0.0,
            omega_radps: -11.0 / 0.3,
        };
        assert!((steady_slip(&v, 0.3, 1.0).kappa + 0.1).abs() < 1e-12);
    }

    #[test]
    fn low_speed_is_finite_and_continuous() {
        let at = |vx: f64| {
            steady_slip(
                &WheelVelocity {
                    vx_mps: vx,
                    vy_mps: 0.2,
                    omega_radps: 1.0,
                },
                0.3,
                1.0,
            )
        };
        let (a, b) = (at(1.0 - 1e-9), at(1.0 + 1e-9));
        assert!((a.kappa - b.kappa).abs() < 1e-6 && (a.alpha_rad - b.alpha_rad).abs() < 1e-6);
        let z = at(0.0);
        assert!(z.kappa.is_finite() && z.alpha_rad.is_finite());
        assert_eq!(low_speed_factor(0.0, 1.0), 0.0);
        assert_eq!(low_speed_factor(1.0, 1.0), 1.0);
        assert!((low_speed_factor(0.5, 1.0) - 0.5).abs() < 1e-12);
    }
}
