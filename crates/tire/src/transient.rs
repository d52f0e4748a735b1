//! Transient slip: first-order relaxation of kappa and alpha over the relaxation lengths.
//!
//! Pacejka, *Tire and Vehicle Dynamics*, 3rd ed., sec. 7.2 (single-contact-point transient
//! model, its eqs. 7.9-7.10 written with the slip velocities as inputs):
//!
//! ```text
//! sigma_kappa * d(kappa')/dt      + |V_cx| * kappa'      = -V_sx
//! sigma_alpha * d(tan alpha')/dt  + |V_cx| * tan alpha'  =  V_sy
//! ```
//!
//! In steady state `kappa' = -V_sx / |V_cx|`, `tan alpha' = V_sy / |V_cx|`, the slip of [`crate::slip::steady_slip`]. At
//! standstill the states integrate the slip displacement, so the forces act as the carcass
//! spring (`K / sigma`) instead of dividing by a vanishing speed. Nothing here divides by the
//! speed. The model can be switched off ([`SlipDynamics::SteadyState`]).

use serde::{Deserialize, Serialize};

use crate::model::RelaxationLengths;
use crate::slip::{slip_denominator_mps, Slip};

/// Shortest relaxation length used, m (a lifted wheel would otherwise relax infinitely fast).
pub const MIN_RELAXATION_LENGTH_M: f64 = 1e-3;

/// Whether slips follow the wheel velocities at once or relax towards them.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
pub enum SlipDynamics {
    /// Slips are the steady-state slips of the current velocities.
    SteadyState,
    /// Slips lag behind with the relaxation lengths of the tire (the default).
    #[default]
    Relaxation,
}

/// The two transient slip states of one tire.
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct TransientSlip {
    /// Transient longitudinal slip kappa', dimensionless.
    pub kappa: f64,
    /// Tangent of the transient slip angle tan(alpha'), dimensionless.
    pub tan_alpha: f64,
}

impl TransientSlip {
    /// State equal to the steady-state slip of `slip` (start of a run).
    pub fn from_steady(slip: &Slip) -> Self {
        Self {
            kappa: slip.kappa,
            tan_alpha: slip.alpha_rad.tan(),
        }
    }

    /// Time derivative of the states, 1/s, for a given slip velocity and forward speed.
    pub fn derivative(&self, slip: &Slip, vx_mps: f64, lengths: &RelaxationLengths) -> Self {
        self.derivative_with_speed(slip.vsx_mps, slip.vsy_mps, vx_mps.abs(), lengths)
    }

    /// Time derivative of the states, 1/s, with the relaxation speed (normally `|V_cx|`)
    /// given explicitly, m/s.
    #[inline]
    pub fn derivative_with_speed(
        &self,
        vsx_mps: f64,
        vsy_mps: f64,
        relaxation_speed_mps: f64,
        lengths: &RelaxationLengths,
    ) -> Self {
        let v = relaxation_speed_mps;
        let sk = lengths.longitudinal_m.max(MIN_RELAXATION_LENGTH_M);
        let sa = lengths.lateral_m.max(MIN_RELAXATION_LENGTH_M);
        Self {
            kappa: (-vsx_mps - v * self.kappa) / sk,
            tan_alpha: (vsy_mps - v * self.tan_alpha) / sa,
        }
    }

    /// Advance by `dt_s` holding the inputs constant, with the exact solution of the linear
    /// equations (stable for any step and any speed).
    pub fn advance(&mut self, slip: &Slip, vx_mps: f64, lengths: &RelaxationLengths, dt_s: f64) {
        let v = vx_mps.abs();
        let sk = lengths.longitudinal_m.max(MIN_RELAXATION_LENGTH_M);
        let sa = lengths.lateral_m.max(MIN_RELAXATION_LENGTH_M);
        self.kappa = relax(self.kappa, -slip.vsx_mps / sk, v / sk, dt_s);
        self.tan_alpha = relax(self.tan_alpha, slip.vsy_mps / sa, v / sa, dt_s);
    }

    /// The slips to evaluate the tire with: kappa' and alpha', rad.
    pub fn slip(&self) -> (f64, f64) {
        (self.kappa, self.tan_alpha.atan())
    }

    /// Bound both states to `[-max_slip, max_slip]` (a plant may use this to keep the
    /// standstill spring from winding up without limit).
    pub fn clamp(&mut self, max_slip: f64) {
        self.kappa = self.kappa.clamp(-max_slip, max_slip);
        self.tan_alpha = self.tan_alpha.clamp(-max_slip, max_slip);
    }
}

/// Exact solution over `dt` of `dx/dt = b - a x` with constant `a >= 0`, `b`.
fn relax(x: f64, b: f64, a: f64, dt: f64) -> f64 {
    let h = a * dt;
    // phi(h) = (1 - e^-h) / h, -> 1 as h -> 0.
    let phi = if h > 1e-9 {
        -(-h).exp_m1() / h
    } else {
        1.0 - 0.5 * h
    };
    x * (-h).exp() + b * dt * phi
}

/// Slips to evaluate a tire with: steady or transient, as `dynamics` says.
pub fn effective_slip(dynamics: SlipDynamics, steady: &Slip, state: &TransientSlip) -> (f64, f64) {
    match dynamics {
        SlipDynamics::SteadyState => (steady.kappa, steady.alpha_rad),
        SlipDynamics::Relaxation => state.slip(),
    }
}

/// The steady-state value the transient states relax to at `vx_mps` (floored at `vx_low`).
pub fn steady_target(slip: &Slip, vx_mps: f64, vx_low_mps: f64) -> TransientSlip {
    let den = slip_denominator_mps(vx_mps, vx_low_mps);
    TransientSlip {
        kappa: -slip.vsx_mps / den,
        tan_alpha: slip.vsy_mps / den,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const L: RelaxationLengths = RelaxationLengths {
        longitudinal_m: 0.2,
        lateral_m: 0.5,
    };

    fn slip(vsx: f64, vsy: f64) -> Slip {
        Slip {
            kappa: 0.0,
            alpha_rad: 0.0,
            vsx_mps: vsx,
            vsy_mps: vsy,
        }
    }

    #[test]
    fn relaxes_to_steady_slip_with_the_relaxation_length() {
        // V = 20 m/s, sigma_alpha = 0.5 m: time constant 25 ms. After one time constant
        // the state has covered 1 - 1/e of the way.
        let s = slip(-2.0, -1.0);
        let mut x = TransientSlip::default();
        let tau = L.lateral_m / 20.0;
        x.advance(&s, 20.0, &L, tau);
        let target = steady_target(&s, 20.0, 1.0);
        let expected = target.tan_alpha * (1.0 - (-1.0f64).exp());
        assert!((x.tan_alpha - expected).abs() < 1e-12);
        for _ in 0..100 {
            x.advance(&s, 20.0, &L, 0.01);
        }
        assert!((x.kappa - 0.1).abs() < 1e-9 && (x.tan_alpha + 0.05).abs() < 1e-9);
    }

    #[test]
    fn exact_step_matches_fine_integration_of_the_derivative() {
        let s = slip(0.5, -0.3);
        let mut exact = TransientSlip::default();
        exact.advance(&s, 3.0, &L, 0.05);
        let mut euler = TransientSlip::default();
        let n = 50_000;
        for _ in 0..n {
            let d = euler.derivative(&s, 3.0, &L);
            euler.kappa += d.kappa * 0.05 / n as f64;
            euler.tan_alpha += d.tan_alpha * 0.05 / n as f64;
        }
        assert!((exact.kappa - euler.kappa).abs() < 1e-5);
        assert!((exact.tan_alpha - euler.tan_alpha).abs() < 1e-5);
    }

    #[test]
    fn standstill_integrates_the_slip_displacement() {
        // At V = 0 the state is the slip displacement over sigma: 1 mm / 0.2 m.
        let mut x = TransientSlip::default();
        x.advance(&slip(-0.01, 0.0), 0.0, &L, 0.1);
        assert!((x.kappa - 0.001 / 0.2).abs() < 1e-12);
        let mut parked = TransientSlip::default();
        parked.advance(&slip(0.0, 0.0), 0.0, &L, 10.0);
        assert_eq!(parked, TransientSlip::default());
    }
}
