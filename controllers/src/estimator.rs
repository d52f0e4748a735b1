//! The state estimator every controller shares: sideslip angle, road friction and wheel
//! loads from what a production ESC measures.
//!
//! # Sideslip
//!
//! Two estimates, blended by how far the car is from its linear range:
//!
//! - kinematic: `beta' = a_y / v_x - r` (the body-frame lateral kinematics with a
//!   constant forward speed), integrated. Exact at any slip, but the sensor biases make it
//!   drift (0.1 m/s^2 at 20 m/s: 0.3 deg/s).
//! - model: the rear axle of the single-track model in quasi-steady state, `Fy_r = m a_y
//!   l_f / L = -C_r alpha_r` with `alpha_r = beta - l_r r / v_x`, so `beta = l_r r / v_x -
//!   m l_f a_y / (L C_r)`. No drift, but wrong once the rear tires saturate.
//!
//! The estimate integrates the kinematics and is pulled toward the model with the time
//! constant `tau = tau_0 / w`, `w = exp(-(|a_y| / a_lin)^2)`, `a_lin` = 0.5 mu g: in
//! near-straight, gentle driving (w -> 1) it follows the model within tau_0 = 0.3 s; near
//! the friction limit (w -> 0) it integrates the kinematics alone. Below 3 m/s it is 0.
//! (The structure is the classical kinematic/model blend of ESC sideslip estimation; see
//! van Zanten, *Bosch ESP Systems: 5 Years of Experience*, SAE 2000-01-1633, and Rajamani,
//! *Vehicle Dynamics and Control*, 2nd ed., sec. 8.)
//!
//! With ideal sensors ([`Sensors::true_sideslip_rad`] given) the true sideslip is used.
//!
//! # Road friction
//!
//! Configured (`mu`, the largest the controller assumes) or, with `estimate_mu`, lowered
//! to what the car is seen to get when it is at its limit: when the measured lateral
//! acceleration falls short of what the driver's steering asks of the linear model (the
//! steady-state `v_x r_ss(delta)`, asked) as `|asked| > 1.5 |a_y| + 1 m/s^2` while the used
//! friction `sqrt(a_x^2 + a_y^2) / g` has stopped rising (it rises by less than 1 per
//! second), for at least 0.3 s (so neither the lag of the car's response to a steering input
//! nor the model's own error at high lateral acceleration is taken for saturation), the
//! tires are saturated and the friction is the used friction. Between such moments the
//! estimate recovers toward the configured value at 0.2 per second, and it never falls below
//! the friction in use.

use yawlab_sim::Sensors;
use yawlab_vehicle::GRAVITY_MPS2;

use crate::car::Car;

/// Time constant of the pull toward the model estimate in the linear range, s.
pub const MODEL_TIME_CONSTANT_S: f64 = 0.3;
/// Speed below which the sideslip estimate is 0, m/s.
pub const MIN_SPEED_MPS: f64 = 3.0;
/// Lowest friction the estimator assumes, dimensionless.
pub const MIN_MU: f64 = 0.1;
/// Recovery rate of the friction estimate toward the configured value, 1/s.
pub const MU_RECOVERY_PER_S: f64 = 0.2;

/// One estimate of the car's state.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Estimate {
    /// Forward speed, m/s (the measured reference speed).
    pub vx_mps: f64,
    /// Sideslip at the CG, rad.
    pub sideslip_rad: f64,
    /// Road friction, dimensionless.
    pub mu: f64,
    /// Wheel loads, N.
    pub wheel_load_n: [f64; 4],
    /// Mean front road-wheel angle of the driver, rad.
    pub road_wheel_angle_rad: f64,
    /// Measured lateral acceleration, m/s^2.
    pub ay_mps2: f64,
}

/// The sideslip and friction estimator (see the module documentation).
#[derive(Clone, Debug)]
pub struct Estimator {
    car: Car,
    mu_max: f64,
    estimate_mu: bool,
    beta: f64,
    mu: f64,
    last_time_s: Option<f64>,
    used_filtered: f64,
    saturated_s: f64,
}

impl Estimator {
    /// An estimator for `car`, assuming at most friction `mu_max`, lowering it from the
    /// measurements when `estimate_mu`.
    pub fn new(car: &Car, mu_max: f64, estimate_mu: bool) -> Self {
        Self {
            car: car.clone(),
            mu_max,
            estimate_mu,
            beta: 0.0,
            mu: mu_max,
            last_time_s: None,
            used_filtered: 0.0,
            saturated_s: 0.0,
        }
    }

    /// Back to the start of a run.
    pub fn reset(&mut self) {
        self.beta = 0.0;
        self.mu = self.mu_max;
        self.last_time_s = None;
        self.used_filtered = 0.0;
        self.saturated_s = 0.0;
    }

    /// Update with one reading.
    pub fn update(&mut self, s: &Sensors) -> Estimate {
        let dt = self
            .last_time_s
            .map_or(0.0, |t| (s.time_s - t).clamp(0.0, 0.1));
        self.last_time_s = Some(s.time_s);
        let car = &self.car;
        let delta = car.road_wheel_angle_rad(s.steering_wheel_angle_rad);
        let vx = s.speed_mps;

        // Friction first: the sideslip blend uses it.
        let used = s.ax_mps2.hypot(s.ay_mps2) / GRAVITY_MPS2;
        // The used friction through a 50 ms filter, and its rate of change.
        let previous = self.used_filtered;
        if dt > 0.0 {
            self.used_filtered += (dt / (0.05 + dt)) * (used - self.used_filtered);
        } else {
            self.used_filtered = used;
        }
        let rising = dt > 0.0 && (self.used_filtered - previous) / dt > 1.0;
        if self.estimate_mu {
            let asked = vx * car.single_track.steady_state_yaw_rate_radps(vx, delta);
            let short = vx > MIN_SPEED_MPS
                && asked.abs() > 1.5 * s.ay_mps2.abs() + 1.0
                && asked.signum() == s.ay_mps2.signum()
                && !rising;
            self.saturated_s = if short { self.saturated_s + dt } else { 0.0 };
            if self.saturated_s >= 0.3 {
                self.mu = used;
            } else {
                self.mu += MU_RECOVERY_PER_S * dt;
            }
            self.mu = self.mu.max(used).clamp(MIN_MU, self.mu_max);
        } else {
            self.mu = self.mu_max;
        }

        if vx < MIN_SPEED_MPS {
            self.beta = 0.0;
        } else if let Some(beta) = s.true_sideslip_rad {
            self.beta = beta;
        } else {
            let st = &car.single_track;
            let model = st.lr_m * s.yaw_rate_radps / vx
                - st.mass_kg * st.lf_m * s.ay_mps2 / (st.wheelbase_m() * st.cr_n_per_rad);
            let a_lin = 0.5 * self.mu * GRAVITY_MPS2;
            let w = (-(s.ay_mps2 / a_lin).powi(2)).exp();
            let pull = (w * dt / MODEL_TIME_CONSTANT_S).min(1.0);
            self.beta += dt * (s.ay_mps2 / vx - s.yaw_rate_radps);
            self.beta += pull * (model - self.beta);
            self.beta = self.beta.clamp(-1.0, 1.0);
        }
        Estimate {
            vx_mps: vx,
            sideslip_rad: self.beta,
            mu: self.mu,
            wheel_load_n: car.wheel_loads_n(s.ax_mps2, s.ay_mps2),
            road_wheel_angle_rad: delta,
            ay_mps2: s.ay_mps2,
        }
    }
}
