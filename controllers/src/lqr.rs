//! `lqr`: linear-quadratic yaw control on the single-track model, gain-scheduled with speed.
//!
//! The plant model is [`yawlab_vehicle::bicycle::SingleTrack`] discretised at the control
//! period (zero-order hold), with the state written as `x = [beta (rad), r (rad/s)]` and one
//! input, the yaw moment `u = M_z` in kN*m (the driver's steering is a disturbance). At
//! every speed of a grid (2.5 m/s apart from 5 to 70 m/s) the discrete algebraic Riccati
//! equation
//!
//! ```text
//! P = Q + A' P A - A' P B (R + B' P B)^-1 B' P A,   K = (R + B' P B)^-1 B' P A
//! ```
//!
//! with `Q = diag(q_sideslip, q_yaw_rate)` and `R = r_moment` is solved once, when the
//! controller is built, by iterating it to a fixed point ([`dare`]); the gain at the
//! current speed is interpolated linearly between grid speeds (held beyond the grid).
//!
//! The law acts on the error from the reference state: `r_ref` (the shared yaw-rate
//! reference) and `beta_ref`, the reference model's sideslip
//! ([`crate::core::Core::sideslip_reference_rad`]) bounded by `atan(0.02 mu g)`, so that a car
//! in its linear range, which has about these, gets no moment. Each error passes a deadband
//! (the shared yaw-rate deadband of [`crate::core::Reference`], `sideslip_deadband_rad`);
//! then `M_z = -K [beta - beta_ref, r - r_ref]`, bounded by `max_yaw_moment_nm` and
//! allocated as the PID's is. Sideslip: the shared
//! estimator's; friction: configured `mu`, lowered by the estimator when `estimate_mu`.

use nalgebra::{Matrix2, RowVector2, Vector2};
use yawlab_sim::{
    ActuatorCommand, Controller, ControllerTelemetry, DriverRequest, Metric, Sensors,
};
use yawlab_vehicle::bicycle::SingleTrack;

use crate::config::{ParamSpec, Params};
use crate::core::Core;

/// The LQR's own parameters (after [`crate::core::COMMON_PARAMS`]).
pub const PARAMS: [ParamSpec; 5] = [
    ParamSpec::number(
        "q_yaw_rate",
        "1/(rad/s)^2",
        400.0,
        0.0,
        1e9,
        "weight on the yaw-rate error",
    ),
    ParamSpec::number(
        "q_sideslip",
        "1/rad^2",
        400.0,
        0.0,
        1e9,
        "weight on the sideslip error",
    ),
    ParamSpec::number(
        "r_moment",
        "1/(kN*m)^2",
        0.2,
        1e-9,
        1e9,
        "weight on the yaw moment",
    ),
    ParamSpec::number(
        "sideslip_deadband_rad",
        "rad",
        0.02,
        0.0,
        0.5,
        "sideslip error the controller ignores",
    ),
    ParamSpec::number(
        "max_yaw_moment_nm",
        "N*m",
        10000.0,
        0.0,
        1e5,
        "largest yaw moment asked of the allocation",
    ),
];

/// Speeds of the gain schedule, m/s: 5 to 70 every 2.5.
pub fn schedule_speeds_mps() -> Vec<f64> {
    (0..=26).map(|k| 5.0 + 2.5 * k as f64).collect()
}

/// The stabilising solution `P` of the discrete algebraic Riccati equation of `(a, b, q,
/// r)` (one input) and its gain `K`, by fixed-point iteration from `P = Q`; `None` when it
/// does not converge to 1e-12 (relative) in 100 000 iterations or is not finite.
pub fn dare(
    a: &Matrix2<f64>,
    b: &Vector2<f64>,
    q: &Matrix2<f64>,
    r: f64,
) -> Option<(Matrix2<f64>, RowVector2<f64>)> {
    let mut p = *q;
    for _ in 0..100_000 {
        let pb = p * b;
        let s = r + (b.transpose() * pb)[0];
        let k = (pb.transpose() * a) / s;
        let next = q + a.transpose() * p * a - a.transpose() * pb * k;
        let change = (next - p).norm();
        p = next;
        if !p.iter().all(|v| v.is_finite()) {
            return None;
        }
        if change <= 1e-12 * p.norm().max(1e-300) {
            let s = r + (b.transpose() * p * b)[0];
            let k = (b.transpose() * p * a) / s;
            return Some((p, k));
        }
    }
    None
}

/// The discrete single-track model at `vx_mps` with period `dt_s` in the state `[beta,
/// r]`, input `M_z` in kN*m: `(A, B)`.
pub fn sideslip_model(st: &SingleTrack, vx_mps: f64, dt_s: f64) -> (Matrix2<f64>, Vector2<f64>) {
    let (ad, bd) = st.discrete(vx_mps, dt_s);
    // x_beta = T x_vy with T = diag(1 / v_x, 1).
    let t = Matrix2::new(1.0 / vx_mps, 0.0, 0.0, 1.0);
    let t_inv = Matrix2::new(vx_mps, 0.0, 0.0, 1.0);
    let a = t * ad * t_inv;
    let b = t * bd.column(1) * 1000.0;
    (a, b)
}

/// The gain-scheduled LQR yaw controller.
#[derive(Clone, Debug)]
pub struct Lqr {
    core: Core,
    speeds_mps: Vec<f64>,
    gains: Vec<RowVector2<f64>>,
    sideslip_deadband_rad: f64,
    max_yaw_moment_nm: f64,
}

impl Lqr {
    /// An LQR for the car of `core`, its gains solved over the speed grid. Errors when the
    /// Riccati equation has no solution at some speed (e.g. all weights zero).
    pub fn new(core: Core, p: &Params) -> Result<Self, String> {
        let q = Matrix2::new(p.number("q_sideslip"), 0.0, 0.0, p.number("q_yaw_rate"));
        let r = p.number("r_moment");
        let speeds = schedule_speeds_mps();
        let mut gains = Vec::with_capacity(speeds.len());
        for v in &speeds {
            let (a, b) = sideslip_model(&core.car.single_track, *v, core.dt_s);
            let (_, k) = dare(&a, &b, &q, r)
                .ok_or_else(|| format!("the Riccati equation has no solution at {v} m/s"))?;
            gains.push(k);
        }
        Ok(Self {
            core,
            speeds_mps: speeds,
            gains,
            sideslip_deadband_rad: p.number("sideslip_deadband_rad"),
            max_yaw_moment_nm: p.number("max_yaw_moment_nm"),
        })
    }

    /// The gain at a speed, kN*m per [rad, rad/s], interpolated on the grid.
    pub fn gain(&self, vx_mps: f64) -> RowVector2<f64> {
        let v = &self.speeds_mps;
        if vx_mps <= v[0] {
            return self.gains[0];
        }
        if vx_mps >= v[v.len() - 1] {
            return self.gains[v.len() - 1];
        }
        let i = v.partition_point(|s| *s <= vx_mps) - 1;
        let t = (vx_mps - v[i]) / (v[i + 1] - v[i]);
        self.gains[i] * (1.0 - t) + self.gains[i + 1] * t
    }
}

fn shrink(x: f64, band: f64) -> f64 {
    x.signum() * (x.abs() - band).max(0.0)
}

impl Controller for Lqr {
    fn name(&self) -> &str {
        "lqr"
    }

    fn reset(&mut self) {
        self.core.reset();
    }

    fn update(&mut self, s: &Sensors, driver: &DriverRequest) -> ActuatorCommand {
        if !self.core.usable(s, driver) {
            return ActuatorCommand::default();
        }
        let (e, r) = self.core.observe(s);
        if !self.core.active_speed(&e) {
            return ActuatorCommand::default();
        }
        let beta_ref = self.core.sideslip_reference_rad(&e, &r);
        let error = Vector2::new(
            shrink(e.sideslip_rad - beta_ref, self.sideslip_deadband_rad),
            shrink(s.yaw_rate_radps - r.yaw_rate_radps, r.deadband_radps),
        );
        let mz = (-(self.gain(e.vx_mps) * error)[0] * 1000.0)
            .clamp(-self.max_yaw_moment_nm, self.max_yaw_moment_nm);
        self.core.allocate(mz, s, driver, &e, &r).command
    }

    fn telemetry(&self) -> ControllerTelemetry {
        self.core.telemetry
    }

    fn statistics(&self) -> Vec<Metric> {
        self.core.statistics()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The scalar discrete Riccati equation `b^2 P^2 + (r (1 - a^2) - q b^2) P - q r = 0`,
    /// its positive root.
    fn scalar_dare(a: f64, b: f64, q: f64, r: f64) -> f64 {
        let c1 = r * (1.0 - a * a) - q * b * b;
        (-c1 + (c1 * c1 + 4.0 * b * b * q * r).sqrt()) / (2.0 * b * b)
    }

    #[test]
    fn riccati_matches_the_scalar_closed_form() {
        for (a, b, q, r) in [
            (0.95, 0.1, 2.0, 0.5),
            (1.2, 0.5, 1.0, 1.0),
            (0.3, 2.0, 10.0, 0.01),
        ] {
            // A decoupled second state (no input, stable) leaves the first one scalar.
            let am = Matrix2::new(a, 0.0, 0.0, 0.5);
            let bm = Vector2::new(b, 0.0);
            let qm = Matrix2::new(q, 0.0, 0.0, 1.0);
            let (p, k) = dare(&am, &bm, &qm, r).unwrap();
            let p11 = scalar_dare(a, b, q, r);
            assert!(
                (p[(0, 0)] / p11 - 1.0).abs() < 1e-9,
                "{a} {b}: {} vs {p11}",
                p[(0, 0)]
            );
            // The uncontrolled state's cost is the Lyapunov sum q / (1 - 0.25).
            assert!((p[(1, 1)] - 1.0 / 0.75).abs() < 1e-9);
            let k11 = a * b * p11 / (r + b * b * p11);
            assert!((k[0] - k11).abs() < 1e-9 * k11.abs());
            assert!((a - b * k[0]).abs() < 1.0, "closed loop stable");
        }
    }

    #[test]
    fn the_vehicle_gains_solve_the_riccati_equation_and_stabilise() {
        let vehicle = yawlab_vehicle::load_vehicle("sedan").unwrap();
        let st = SingleTrack::from_vehicle(&vehicle);
        let q = Matrix2::new(400.0, 0.0, 0.0, 400.0);
        for v in [5.0, 20.0, 45.0, 70.0] {
            let (a, b) = sideslip_model(&st, v, 0.01);
            let (p, k) = dare(&a, &b, &q, 0.2).unwrap();
            let s = 0.2 + (b.transpose() * p * b)[0];
            let residual =
                q + a.transpose() * p * a - a.transpose() * p * b * (b.transpose() * p * a) / s - p;
            assert!(residual.norm() < 1e-8 * p.norm(), "{v}: {residual}");
            let closed = a - b * k;
            let rho = closed
                .complex_eigenvalues()
                .iter()
                .map(|e| e.norm())
                .fold(0.0, f64::max);
            assert!(rho < 1.0, "{v}: {rho}");
            // The optimal cost from a yaw-rate disturbance is below the cost of doing
            // nothing (the open loop's Lyapunov sum of x' Q x).
            let mut open = Matrix2::<f64>::zeros();
            let mut ak = Matrix2::<f64>::identity();
            for _ in 0..20_000 {
                open += ak.transpose() * q * ak;
                ak *= a;
            }
            let x0 = Vector2::new(0.0, 0.1);
            let (optimal, passive) = (
                (x0.transpose() * p * x0)[0],
                (x0.transpose() * open * x0)[0],
            );
            assert!(optimal < passive, "{v}: {optimal} vs {passive}");
            // More yaw rate than wanted gives a negative moment.
            assert!(k[1] > 0.0, "{v}: {k}");
        }
    }
}
