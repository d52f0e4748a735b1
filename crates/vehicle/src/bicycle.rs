//! The linear single-track ("bicycle") model of a vehicle: lateral velocity and yaw rate at
//! constant forward speed, with linear axle cornering stiffnesses taken from the tire model
//! at the static wheel loads.
//!
//! Axes ISO 8855 (x forward, y left, z up), SI units, angles in radians. The slip angles
//! follow the ISO convention of the tire crate (tan alpha = V_cy / |V_cx|, Fy = -C alpha),
//! linearised for small angles:
//!
//! ```text
//! alpha_f = (v_y + l_f r) / v_x - delta    Fy_f = -C_f alpha_f = C_f (delta - (v_y + l_f r) / v_x)
//! alpha_r = (v_y - l_r r) / v_x            Fy_r = -C_r alpha_r = -C_r (v_y - l_r r) / v_x
//! m (v_y' + v_x r) = Fy_f + Fy_r
//! I_z r'           = l_f Fy_f - l_r Fy_r + M_z
//! ```
//!
//! with `delta` the (mean) front road-wheel angle, `M_z` an external yaw moment (e.g. from
//! differential braking or torque vectoring) and `C_f`, `C_r` the cornering stiffnesses of
//! the two tires of an axle together. The steady state (`v_y' = r' = 0`) gives the classical
//! results (Gillespie, *Fundamentals of Vehicle Dynamics*, 1992, ch. 6; Rajamani, *Vehicle
//! Dynamics and Control*, 2nd ed., 2012, sec. 3.5):
//!
//! ```text
//! U      = (m / L) (l_r / C_f - l_f / C_r)          understeer gradient, rad / (m/s^2)
//! r_ss   = v_x delta / (L + U v_x^2)
//! beta_ss = v_y / v_x = delta (l_r - m l_f v_x^2 / (C_r L)) / (L + U v_x^2)
//! ```
//!
//! (`beta_ss`: the moment balance gives `Fy_r = m v_x r l_f / L`, the rear tire's law then
//! `v_y = l_r r - m v_x^2 l_f r / (C_r L)`, divided by `v_x` with `r = r_ss`.)

use nalgebra::{Matrix2, SMatrix, Vector2};
use yawlab_tire::{Tire, TireModel};

use crate::params::VehicleParams;
use crate::plant::GRAVITY_MPS2;
use crate::Vehicle;

/// Share of the friction-limited yaw rate `mu g / v_x` that
/// [`SingleTrack::yaw_rate_reference_radps`] allows, dimensionless.
pub const YAW_RATE_BOUND_FACTOR: f64 = 0.85;

/// The linear single-track model of a vehicle (see the module documentation).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SingleTrack {
    /// Total vehicle mass m, kg.
    pub mass_kg: f64,
    /// Yaw moment of inertia about the vertical axis through the CG I_z, kg*m^2.
    pub yaw_inertia_kgm2: f64,
    /// Distance from the CG to the front axle l_f, m.
    pub lf_m: f64,
    /// Distance from the CG to the rear axle l_r, m.
    pub lr_m: f64,
    /// Cornering stiffness of the front axle (both tires) C_f, N/rad (positive).
    pub cf_n_per_rad: f64,
    /// Cornering stiffness of the rear axle (both tires) C_r, N/rad (positive).
    pub cr_n_per_rad: f64,
    /// Steering ratio, steering-wheel angle / road-wheel angle, dimensionless (for turning
    /// road-wheel angles into steering-wheel angles; the model itself uses road-wheel angles).
    pub steering_ratio: f64,
}

impl SingleTrack {
    /// The single-track model of a vehicle with these parameters and tires: mass, yaw
    /// inertia, axle positions and steering ratio from `params`, and the axle cornering
    /// stiffnesses `C = 2 * tire.slip_stiffness(Fz).cornering_n_per_rad` at the static wheel
    /// loads (front `m g l_r / L / 2`, rear `m g l_f / L / 2`, g =
    /// [`GRAVITY_MPS2`]).
    pub fn new(params: &VehicleParams, front: &Tire, rear: &Tire) -> Self {
        let l = params.geometry.wheelbase_m;
        let lr = params.geometry.cg_to_rear_axle_m;
        let weight_n = params.mass.mass_kg * GRAVITY_MPS2;
        let front_wheel_load_n = weight_n * lr / l / 2.0;
        let rear_wheel_load_n = weight_n * (l - lr) / l / 2.0;
        Self::with_wheel_loads(params, front, rear, front_wheel_load_n, rear_wheel_load_n)
    }

    /// As [`SingleTrack::new`], with the cornering stiffnesses taken at given wheel loads
    /// (N, one front wheel and one rear wheel).
    pub fn with_wheel_loads(
        params: &VehicleParams,
        front: &Tire,
        rear: &Tire,
        front_wheel_load_n: f64,
        rear_wheel_load_n: f64,
    ) -> Self {
        let l = params.geometry.wheelbase_m;
        let lr = params.geometry.cg_to_rear_axle_m;
        Self {
            mass_kg: params.mass.mass_kg,
            yaw_inertia_kgm2: params.mass.yaw_inertia_kgm2,
            lf_m: l - lr,
            lr_m: lr,
            cf_n_per_rad: 2.0 * front.slip_stiffness(front_wheel_load_n).cornering_n_per_rad,
            cr_n_per_rad: 2.0 * rear.slip_stiffness(rear_wheel_load_n).cornering_n_per_rad,
            steering_ratio: params.steering.ratio,
        }
    }

    /// The single-track model of a built vehicle: its parameters, its front-left and
    /// rear-left tires, at its static wheel loads (`Vehicle::static_loads_n`), with its
    /// suspension kinematics and compliance folded into the axles' cornering stiffnesses:
    /// `C / (1 - C lambda)` with `lambda` the axle's equivalent steer per newton of its force
    /// ([`Vehicle::steady_kinematic_steer_rad_per_n`]; exact in steady cornering, the
    /// understeer-gradient budget of Gillespie, *Fundamentals of Vehicle Dynamics*, 1992,
    /// ch. 6: roll steer, camber thrust, lateral-force compliance steer). Without kinematics
    /// it is [`SingleTrack::with_wheel_loads`]'s model, bit for bit.
    pub fn from_vehicle(vehicle: &Vehicle) -> Self {
        let loads = vehicle.static_loads_n();
        let mut st = Self::with_wheel_loads(
            vehicle.params(),
            vehicle.tire(0),
            vehicle.tire(2),
            0.5 * (loads[0] + loads[1]),
            0.5 * (loads[2] + loads[3]),
        );
        // lambda = 0 leaves C as it is, to the bit (C / 1).
        let [front, rear] = vehicle.steady_kinematic_steer_rad_per_n();
        st.cf_n_per_rad /= 1.0 - st.cf_n_per_rad * front;
        st.cr_n_per_rad /= 1.0 - st.cr_n_per_rad * rear;
        st
    }

    /// Wheelbase L = l_f + l_r, m.
    pub fn wheelbase_m(&self) -> f64 {
        self.lf_m + self.lr_m
    }

    /// Understeer gradient U = (m / L) (l_r / C_f - l_f / C_r), rad of road-wheel angle per
    /// m/s^2 of lateral acceleration: positive understeer, negative oversteer, 0 neutral.
    pub fn understeer_gradient_rad_per_mps2(&self) -> f64 {
        self.mass_kg / self.wheelbase_m()
            * (self.lr_m / self.cf_n_per_rad - self.lf_m / self.cr_n_per_rad)
    }

    /// Characteristic speed sqrt(L / U), m/s: the speed of the largest yaw-rate gain of an
    /// understeering vehicle (where it needs twice the Ackermann steer). `None` unless
    /// U > 0.
    pub fn characteristic_speed_mps(&self) -> Option<f64> {
        let u = self.understeer_gradient_rad_per_mps2();
        (u > 0.0).then(|| (self.wheelbase_m() / u).sqrt())
    }

    /// Critical speed sqrt(-L / U), m/s: above it an oversteering vehicle is unstable.
    /// `None` unless U < 0.
    pub fn critical_speed_mps(&self) -> Option<f64> {
        let u = self.understeer_gradient_rad_per_mps2();
        (u < 0.0).then(|| (-self.wheelbase_m() / u).sqrt())
    }

    /// Steady-state yaw-rate gain r / delta = v_x / (L + U v_x^2), (rad/s) per rad of
    /// road-wheel angle, at forward speed `vx_mps` (m/s, >= 0).
    pub fn yaw_rate_gain(&self, vx_mps: f64) -> f64 {
        vx_mps / (self.wheelbase_m() + self.understeer_gradient_rad_per_mps2() * vx_mps * vx_mps)
    }

    /// Steady-state lateral-acceleration gain a_y / delta = v_x^2 / (L + U v_x^2),
    /// (m/s^2) per rad of road-wheel angle, at forward speed `vx_mps` (m/s, >= 0).
    pub fn lateral_acceleration_gain(&self, vx_mps: f64) -> f64 {
        vx_mps * self.yaw_rate_gain(vx_mps)
    }

    /// Steady-state yaw rate r = v_x delta / (L + U v_x^2), rad/s, at forward speed
    /// `vx_mps` (m/s, >= 0) and road-wheel angle `road_wheel_angle_rad` (rad, positive to
    /// the left). Meaningless above the critical speed of an oversteering vehicle.
    pub fn steady_state_yaw_rate_radps(&self, vx_mps: f64, road_wheel_angle_rad: f64) -> f64 {
        self.yaw_rate_gain(vx_mps) * road_wheel_angle_rad
    }

    /// Steady-state sideslip angle at the CG, beta = v_y / v_x, rad, at forward speed
    /// `vx_mps` (m/s, >= 0) and road-wheel angle `road_wheel_angle_rad` (rad):
    /// `beta = delta (l_r - m l_f v_x^2 / (C_r L)) / (L + U v_x^2)` (derived in the module
    /// documentation; Rajamani, *Vehicle Dynamics and Control*, 2nd ed., sec. 3.5). It is
    /// positive (same sign as delta) at low speed and changes sign at
    /// `v_x = sqrt(l_r C_r L / (m l_f))`.
    pub fn steady_state_sideslip_rad(&self, vx_mps: f64, road_wheel_angle_rad: f64) -> f64 {
        let l = self.wheelbase_m();
        let v2 = vx_mps * vx_mps;
        road_wheel_angle_rad * (self.lr_m - self.mass_kg * self.lf_m * v2 / (self.cr_n_per_rad * l))
            / (l + self.understeer_gradient_rad_per_mps2() * v2)
    }

    /// Reference yaw rate for a stability controller, rad/s: the steady-state yaw rate
    /// [`Self::steady_state_yaw_rate_radps`] at `vx_mps` (m/s) and road-wheel angle
    /// `road_wheel_angle_rad` (rad), bounded to `|r| <= 0.85 mu g / v_x` (the yaw rate that
    /// the lateral acceleration `mu g` allows at speed `v_x`, with a margin) on a road of
    /// friction `mu` (dimensionless). This bound is common ESC practice (Rajamani, *Vehicle
    /// Dynamics and Control*, 2nd ed., sec. 8.5). At `v_x = 0` the result is 0.
    pub fn yaw_rate_reference_radps(&self, vx_mps: f64, road_wheel_angle_rad: f64, mu: f64) -> f64 {
        let r = self.steady_state_yaw_rate_radps(vx_mps, road_wheel_angle_rad);
        let speed = vx_mps.abs();
        if speed == 0.0 {
            return 0.0;
        }
        let bound = YAW_RATE_BOUND_FACTOR * mu.max(0.0) * GRAVITY_MPS2 / speed;
        r.clamp(-bound, bound)
    }

    /// The continuous-time state-space model `x' = A x + B u` at forward speed `vx_mps`
    /// (m/s, must be > 0: the model is singular at standstill), returned as `(A, B)`.
    ///
    /// State `x = [v_y (m/s), r (rad/s)]`, input `u = [delta (road-wheel angle, rad),
    /// M_z (external yaw moment, N*m)]`; ISO 8855 signs (see the module documentation).
    ///
    /// # Panics
    /// If `vx_mps` is not a finite number > 0.
    pub fn continuous(&self, vx_mps: f64) -> (Matrix2<f64>, Matrix2<f64>) {
        assert!(
            vx_mps.is_finite() && vx_mps > 0.0,
            "the single-track model needs a forward speed > 0 m/s, got {vx_mps}"
        );
        let (m, iz) = (self.mass_kg, self.yaw_inertia_kgm2);
        let (lf, lr) = (self.lf_m, self.lr_m);
        let (cf, cr) = (self.cf_n_per_rad, self.cr_n_per_rad);
        let v = vx_mps;
        #[rustfmt::skip]
        let a = Matrix2::new(
            -(cf + cr) / (m * v),           -(cf * lf - cr * lr) / (m * v) - v,
            -(cf * lf - cr * lr) / (iz * v), -(cf * lf * lf + cr * lr * lr) / (iz * v),
        );
        #[rustfmt::skip]
        let b = Matrix2::new(
            cf / m,       0.0,
            cf * lf / iz, 1.0 / iz,
        );
        (a, b)
    }

    /// The zero-order-hold discretisation `x[k+1] = Ad x[k] + Bd u[k]` of
    /// [`Self::continuous`] at forward speed `vx_mps` (m/s, > 0) with step `dt_s` (s, >= 0):
    /// `Ad = exp(A dt)`, `Bd = (integral from 0 to dt of exp(A s) ds) B`, both read from the
    /// matrix exponential of the augmented matrix `[[A, B], [0, 0]] dt`. Returned as
    /// `(Ad, Bd)`; same state and inputs as [`Self::continuous`].
    ///
    /// # Panics
    /// If `vx_mps` is not a finite number > 0, or `dt_s` is not a finite number >= 0.
    pub fn discrete(&self, vx_mps: f64, dt_s: f64) -> (Matrix2<f64>, Matrix2<f64>) {
        assert!(
            dt_s.is_finite() && dt_s >= 0.0,
            "the time step must be a finite number >= 0 s, got {dt_s}"
        );
        let (a, b) = self.continuous(vx_mps);
        let mut m = SMatrix::<f64, 4, 4>::zeros();
        m.fixed_view_mut::<2, 2>(0, 0).copy_from(&(a * dt_s));
        m.fixed_view_mut::<2, 2>(0, 2).copy_from(&(b * dt_s));
        let e = m.exp();
        (
            e.fixed_view::<2, 2>(0, 0).into_owned(),
            e.fixed_view::<2, 2>(0, 2).into_owned(),
        )
    }

    /// The steady state `[v_y (m/s), r (rad/s)]` of [`Self::continuous`] for a constant input
    /// `[delta (rad), M_z (N*m)]` at forward speed `vx_mps` (m/s, > 0): the solution of
    /// `A x + B u = 0`, or `None` when `A` is singular (an oversteering vehicle exactly at its
    /// critical speed).
    pub fn steady_state(&self, vx_mps: f64, input: Vector2<f64>) -> Option<Vector2<f64>> {
        let (a, b) = self.continuous(vx_mps);
        a.lu().solve(&(-(b * input)))
    }
}
