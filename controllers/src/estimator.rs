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
//!   m l_f a_y / (L C_r)` (`C_r` the axle's stiffness with the suspension kinematics folded
//!   in, which is what relates the axle's force to `beta - l_r r / v_x`). No drift, but
//!   wrong once the rear tires saturate.
//!
//! The estimate integrates the kinematics and is pulled toward the model with the time
//! constant `tau = tau_0 / w`, `w = exp(-(|a_y| / a_lin)^2)`, `a_lin` = 0.5 mu g: in
//! near-straight, gentle driving (w -> 1) it follows the model within tau_0 = 0.3 s; near
//! the friction limit (w -> 0) it integrates the kinematics alone. Below 3 m/s it is 0.
//! (The structure is the classical kinematic/model blend of ESC sideslip estimation; see
//! van Zanten, *Bosch ESP Systems: 5 Years of Experience*, SAE 2000-01-1633, and Rajamani,
//! *Vehicle Dynamics and Control*, 2nd ed., sec. 8.)
//!
//! The kinematics are exact in the ground plane: `beta = v_y / v_x`, so
//! `beta' = a_y / v_x - r - beta a_x / v_x`. Production accelerometers sit on the body, which rolls and
//! pitches: they read `a_y + g sin(phi)` and `a_x - g sin(theta)` ([`yawlab_sim::sensors`]),
//! and at 4 deg of roll the gravity term alone is 0.7 m/s^2, enough to drift the
//! integration by 2 deg/s at 20 m/s. The estimator takes it out with the car's
//! steady-state roll and pitch gradients (`phi = G_phi a_y`, `theta = -G_theta a_x`, so
//! `a_y = f_y / (1 + g G_phi)` and `a_x = f_x / (1 + g G_theta)`). Ideal sensors report the
//! ground-plane values, which are used as they are.
//!
//! With ideal sensors ([`Sensors::true_sideslip_rad`] given) the true sideslip is used.
//!
//! # Road friction
//!
//! Configured (`mu`, the largest the controller assumes) or, with `estimate_mu`, estimated
//! from how much of its tires' grip the car uses. At the estimated slip angles of the axles
//! (`alpha_f = beta + l_f r / v_x - delta - s_f`, `alpha_r = beta - l_r r / v_x - s_r`, with
//! `s_f`, `s_r` the suspension kinematics' steady steer at the measured `a_y`,
//! [`Car::kinematic_steer_rad`]) and the
//! estimated wheel loads, the car's own tire model gives the lateral force the four tires
//! would make on a road of friction `mu`, `F(mu)`; the measured `m a_y` is what they make.
//! In the linear range `F` does not depend on `mu` (the cornering stiffness is the same on
//! every road), so the measurement says nothing of the friction; near the limit it does:
//! where `dF/dmu` is at least [`MIN_SENSITIVITY_G`] of the weight, the estimate takes a
//! Newton step toward the friction that explains the measured force, through a filter of
//! [`MU_TIME_CONSTANT_S`]. Elsewhere it recovers toward the configured value at
//! [`MU_RECOVERY_PER_S`], and it never falls below the friction in use, `sqrt(a_x^2 +
//! a_y^2) / g`. (This is the tire-utilisation, or slip-slope, family of friction
//! estimators: Gustafsson, "Slip-based tire-road friction estimation", *Automatica* 33(6),
//! 1997; Rajamani, *Vehicle Dynamics and Control*, sec. 14.)

use yawlab_sim::Sensors;
use yawlab_tire::{SlipMode, TireInput, TireModel};
use yawlab_vehicle::GRAVITY_MPS2;

use crate::car::Car;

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
    /// Lateral acceleration in the ground plane (the reading less gravity's share of the
    /// roll), m/s^2.
    pub ay_mps2: f64,
    /// Longitudinal acceleration in the ground plane, m/s^2.
    pub ax_mps2: f64,
}

/// Time constant of the pull toward the model estimate in the linear range, s.
pub const MODEL_TIME_CONSTANT_S: f64 = 0.3;
/// Speed below which the sideslip estimate is 0, m/s.
pub const MIN_SPEED_MPS: f64 = 3.0;
/// Lowest friction the estimator assumes, dimensionless (or the configured `mu`, when that
/// is lower).
pub const MIN_MU: f64 = 0.1;
/// Recovery rate of the friction estimate toward the configured value, 1/s.
pub const MU_RECOVERY_PER_S: f64 = 0.2;
/// Time constant of the friction estimate's filter where the tires tell the friction, s.
pub const MU_TIME_CONSTANT_S: f64 = 0.1;
/// Least sensitivity `dF/dmu` of the tires' lateral force to the friction at which the
/// measured force tells the friction, as a share of the car's weight.
pub const MIN_SENSITIVITY_G: f64 = 0.25;

/// The sideslip and friction estimator (see the module documentation).
#[derive(Clone, Debug)]
pub struct Estimator {
    car: Car,
    mu_max: f64,
    estimate_mu: bool,
    beta: f64,
    mu: f64,
    last_time_s: Option<f64>,
}

impl Estimator {
    /// An estimator for `car`, assuming at most friction `mu_max`, estimating it below that
    /// from the tires' use when `estimate_mu`.
    pub fn new(car: &Car, mu_max: f64, estimate_mu: bool) -> Self {
        Self {
            car: car.clone(),
            mu_max,
            estimate_mu,
            beta: 0.0,
            mu: mu_max,
            last_time_s: None,
        }
    }

    /// The lowest friction the estimate takes: [`MIN_MU`], or the configured friction when
    /// that is lower (a controller told 0.05 never assumes more).
    fn floor(&self) -> f64 {
        MIN_MU.min(self.mu_max)
    }

    /// Back to the start of a run.
    pub fn reset(&mut self) {
        self.beta = 0.0;
        self.mu = self.mu_max;
        self.last_time_s = None;
    }

    /// The lateral force of the four tires at the axles' slip angles (rad), the wheel loads
    /// (N) and a friction, N (body y, the front axle's through `cos(delta)`).
    fn lateral_force_n(
        &self,
        alpha: [f64; 2],
        loads: &[f64; 4],
        delta: f64,
        vx: f64,
        mu: f64,
    ) -> f64 {
        (0..4)
            .map(|w| {
                let f = self.car.tires[w]
                    .evaluate(
                        &TireInput {
                            fz_n: loads[w],
                            kappa: 0.0,
                            alpha_rad: alpha[w / 2],
                            gamma_rad: 0.0,
                            vx_mps: vx,
                            mu,
                        },
                        SlipMode::Pure,
                    )
                    .fy_n;
                if w < 2 {
                    f * delta.cos()
                } else {
                    f
                }
            })
            .sum()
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
        let g = GRAVITY_MPS2;
        // Gravity's share of the body's roll and pitch out of production readings.
        let (ax, ay) = if s.true_sideslip_rad.is_some() {
            (s.ax_mps2, s.ay_mps2)
        } else {
            (
                s.ax_mps2 / (1.0 + g * car.pitch_gradient_rad_per_mps2),
                s.ay_mps2 / (1.0 + g * car.roll_gradient_rad_per_mps2),
            )
        };
        let loads = car.wheel_loads_n(ax, ay);
        let used = ax.hypot(ay) / g;

        // Friction first (at the last sideslip estimate): the sideslip blend uses it.
        if self.estimate_mu && vx > MIN_SPEED_MPS {
            let st = &car.single_track;
            let r = s.yaw_rate_radps;
            let [steer_f, steer_r] = car.kinematic_steer_rad(ay);
            let alpha = [
                self.beta + st.lf_m * r / vx - delta - steer_f,
                self.beta - st.lr_m * r / vx - steer_r,
            ];
            let h = 0.05;
            let mu0 = self.mu.max(MIN_MU + h);
            let f0 = self.lateral_force_n(alpha, &loads, delta, vx, mu0);
            let f1 = self.lateral_force_n(alpha, &loads, delta, vx, mu0 - h);
            // Signed along the measured force: both grow with the friction near the limit.
            let side = ay.signum();
            let sensitivity = side * (f0 - f1) / h;
            let weight = car.mass_kg * g;
            if sensitivity > MIN_SENSITIVITY_G * weight && side * f0 > 0.0 {
                let target = mu0 + (car.mass_kg * ay.abs() - side * f0) / sensitivity;
                let target = target.clamp(self.floor(), self.mu_max);
                self.mu += (dt / (MU_TIME_CONSTANT_S + dt)) * (target - self.mu);
            } else {
                self.mu += MU_RECOVERY_PER_S * dt;
            }
            self.mu = self.mu.max(used).clamp(self.floor(), self.mu_max);
        } else if self.estimate_mu {
            self.mu = (self.mu + MU_RECOVERY_PER_S * dt)
                .max(used)
                .clamp(self.floor(), self.mu_max);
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
                - st.mass_kg * st.lf_m * ay / (st.wheelbase_m() * st.cr_n_per_rad);
            let a_lin = 0.5 * self.mu * g;
            let w = (-(ay / a_lin).powi(2)).exp();
            let pull = (w * dt / MODEL_TIME_CONSTANT_S).min(1.0);
            self.beta += dt * (ay / vx - s.yaw_rate_radps - self.beta * ax / vx);
            self.beta += pull * (model - self.beta);
            self.beta = self.beta.clamp(-1.0, 1.0);
        }
        Estimate {
            vx_mps: vx,
            sideslip_rad: self.beta,
            mu: self.mu,
            wheel_load_n: loads,
            road_wheel_angle_rad: delta,
            ay_mps2: ay,
            ax_mps2: ax,
        }
    }
}
