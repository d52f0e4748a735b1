//! The MPC's prediction model: the single-track motion with each wheel's lateral force
//! linearised at combined slip, and the actuators' first-order lags.
//!
//! # Wheel forces at combined slip
//!
//! A braked (or driven) tire makes less side force: its longitudinal slip uses some of its
//! grip. So each wheel's lateral force is linearised where the wheel is, at its slip angle
//! and its current longitudinal force: the longitudinal slip `kappa` at which the car's
//! own tire model, in combined slip (as the plant evaluates it), makes that force is
//! found by bracketed false position within the slip limiter's range `|kappa| <=
//! kappa_max` (beyond it the limiter holds the wheel), and at it
//!
//! ```text
//! Fy(alpha, Fx) = Fy0 + C_alpha (alpha - alpha0) + C_x (Fx - Fx0)
//! C_alpha = dFy/dalpha at constant Fx = Fy_alpha - Fy_kappa Fx_alpha / Fx_kappa   (<= 0)
//! C_x     = dFy/dFx at constant alpha = Fy_kappa / Fx_kappa
//! ```
//!
//! from central differences of the tire model (the implicit function theorem: the brake
//! and drive torques set `Fx`, the slip follows). `|C_x|` is kept within
//! [`MAX_FORCE_COUPLING`]: near the peak of `Fx(kappa)` the ratio grows without bound. A
//! wheel asked for more force than it makes within the limiter's range (a wheel in ABS)
//! is held at that slip by the limiter: a small change of its command changes nothing
//! there, and its coupling is taken as 0.
//!
//! # The model
//!
//! State `x = [beta (rad), r (rad/s), f_1 .. f_4 (kN)]`, `f_i` the longitudinal force
//! change the actuators of wheel i apply now (after their lag); input `u_i` (kN), the change
//! commanded. With the wheel positions `(x_i, y_i)`, the front road-wheel angle `delta`
//! (the rear wheels straight), `Fx_i = Fx_driver,i + 1000 f_i` (about the force the tire
//! actually makes: a wheel the limiter holds makes less than its driver asks):
//!
//! ```text
//! alpha_i = beta + x_i r / v_x - delta_i - s_i
//! beta'   = sum_i (Fy_i cos(delta_i) + Fx_i sin(delta_i)) / (m v_x) - r
//! r'      = sum_i (Fy_i (x_i cos(delta_i) + y_i sin(delta_i)) + Fx_i (x_i sin(delta_i) - y_i cos(delta_i))) / I_z
//! f_i'    = (u_i + d_i - f_i) / tau_i
//! ```
//!
//! with `s_i` the suspension kinematics' steady steer of wheel i's axle at the lateral
//! acceleration of the operating point ([`Car::kinematic_steer_rad`]) and, about it, each
//! wheel's slopes `C_alpha`, `C_x` scaled by `1 / (1 + 2 lambda C_alpha)`
//! ([`Car::kinematic_force_share`]): the kinematics steer the axle by `lambda` per N of its
//! force, so of a slip change the tire makes that share (the single-track model's
//! `C / (1 - C lambda)`, ISO signs); `tau_i` the brake's time constant, or the motor's at a
//! wheel whose own motor the controller uses, and `d_i` a known force change added to the command (the understeer
//! braking). The driver's road-wheel angle over the horizon enters as a known
//! disturbance. The model is discretised by the zero-order hold (the exponential of the
//! augmented matrix).

use nalgebra::{SMatrix, SVector};
use yawlab_tire::{SlipMode, Tire, TireInput, TireModel};

use crate::car::Car;

/// Number of states: sideslip, yaw rate and the four applied force changes.
pub const NX: usize = 6;
/// Number of wheel inputs.
pub const NW: usize = 4;
/// Largest |dFy/dFx| the linearisation keeps, dimensionless.
pub const MAX_FORCE_COUPLING: f64 = 3.0;
/// The slip-angle change over which the steering input's slope is taken, rad (2 deg).
pub const STEER_SECANT_RAD: f64 = 0.035;
/// Shortest actuator time constant the model uses, s (a lag-free actuator is modelled as
/// this fast).
pub const MIN_TIME_CONSTANT_S: f64 = 1e-4;

/// A wheel's lateral force and its slopes at its operating point.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct WheelLateral {
    /// Lateral force, N.
    pub fy_n: f64,
    /// dFy/dalpha at constant Fx, N/rad (<= 0).
    pub dfy_dalpha_n_per_rad: f64,
    /// dFy/dFx at constant alpha, dimensionless.
    pub dfy_dfx: f64,
    /// The longitudinal slip found for the wheel's force, dimensionless.
    pub kappa: f64,
    /// The longitudinal force the tire makes there, N (the force asked for, or, for a wheel
    /// held by the slip limiter, what it makes at the limiter's slip).
    pub fx_n: f64,
    /// True when the wheel is asked for more than it makes within the limiter's range: the
    /// limiter holds it, and a small change of its command changes none of its forces.
    pub held: bool,
    /// The slope over a finite slip-angle change of [`STEER_SECANT_RAD`] (the smaller of
    /// the two one-sided secants at constant slip), N/rad (<= 0, no steeper than the
    /// tangent): what a steering addition of that size gets from a tire near its limit.
    pub secant_n_per_rad: f64,
}

/// Where one tire works: load, slip angle, longitudinal force, speed and friction.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct WheelPoint {
    /// Normal load, N.
    pub fz_n: f64,
    /// Slip angle, rad.
    pub alpha_rad: f64,
    /// Longitudinal force, N.
    pub fx_n: f64,
    /// Forward speed of the wheel, m/s.
    pub vx_mps: f64,
    /// Road friction, dimensionless.
    pub mu: f64,
    /// Largest |kappa| (the slip limiter's), dimensionless.
    pub kappa_max: f64,
}

fn forces(tire: &Tire, p: &WheelPoint, kappa: f64, alpha: f64) -> (f64, f64) {
    let f = tire.evaluate(
        &TireInput {
            fz_n: p.fz_n,
            kappa,
            alpha_rad: alpha,
            gamma_rad: 0.0,
            vx_mps: p.vx_mps,
            mu: p.mu,
        },
        SlipMode::Combined,
    );
    (f.fx_n, f.fy_n)
}

/// The slip at which `tire` makes the longitudinal force `p.fx_n` at `p.alpha_rad`
/// (within `+-p.kappa_max`; the nearer end when the force is beyond what it makes there).
pub fn slip_for_force(tire: &Tire, p: &WheelPoint) -> f64 {
    let (mut lo, mut hi) = (-p.kappa_max, p.kappa_max);
    let mut f_lo = forces(tire, p, lo, p.alpha_rad).0 - p.fx_n;
    let mut f_hi = forces(tire, p, hi, p.alpha_rad).0 - p.fx_n;
    if f_lo >= 0.0 {
        return lo;
    }
    if f_hi <= 0.0 {
        return hi;
    }
    // Illinois false position: converges superlinearly and keeps the bracket.
    let mut side = 0;
    let mut k = 0.0;
    for _ in 0..40 {
        k = (lo * f_hi - hi * f_lo) / (f_hi - f_lo);
        let f = forces(tire, p, k, p.alpha_rad).0 - p.fx_n;
        if f.abs() < 1e-3 || hi - lo < 1e-9 {
            break;
        }
        if f < 0.0 {
            lo = k;
            f_lo = f;
            if side == -1 {
                f_hi *= 0.5;
            }
            side = -1;
        } else {
            hi = k;
            f_hi = f;
            if side == 1 {
                f_lo *= 0.5;
            }
            side = 1;
        }
    }
    k
}

/// The lateral force of `tire` at `p` and its slopes (see the module documentation).
pub fn wheel_lateral(tire: &Tire, p: &WheelPoint) -> WheelLateral {
    if p.fz_n <= 0.0 {
        return WheelLateral::default();
    }
    let kappa = slip_for_force(tire, p);
    let a = p.alpha_rad;
    let (hk, ha) = (1e-4, 1e-4);
    let (fx0, fy0) = forces(tire, p, kappa, a);
    let (fx_kp, fy_kp) = forces(tire, p, kappa + hk, a);
    let (fx_km, fy_km) = forces(tire, p, kappa - hk, a);
    let (fx_ap, fy_ap) = forces(tire, p, kappa, a + ha);
    let (fx_am, fy_am) = forces(tire, p, kappa, a - ha);
    let fx_k = (fx_kp - fx_km) / (2.0 * hk);
    let fy_k = (fy_kp - fy_km) / (2.0 * hk);
    let fx_a = (fx_ap - fx_am) / (2.0 * ha);
    let fy_a = (fy_ap - fy_am) / (2.0 * ha);
    // A wheel asked for more than it makes within the slip limiter's range is held there
    // by the limiter: a small change of its torque changes neither its slip nor its forces,
    // so no coupling; likewise beyond the peak of Fx(kappa). The slope in alpha is then at
    // constant slip.
    let held = kappa.abs() >= p.kappa_max - 1e-9;
    let (c_alpha, c_x) = if !held && fx_k > 1e-6 * p.fz_n {
        let c_x = (fy_k / fx_k).clamp(-MAX_FORCE_COUPLING, MAX_FORCE_COUPLING);
        (fy_a - c_x * fx_a, c_x)
    } else {
        (fy_a, 0.0)
    };
    let c_alpha = c_alpha.min(0.0);
    let h = STEER_SECANT_RAD;
    let up = (forces(tire, p, kappa, a + h).1 - fy0) / h;
    let down = (fy0 - forces(tire, p, kappa, a - h).1) / h;
    let secant = up.max(down).min(0.0).max(c_alpha);
    WheelLateral {
        fy_n: fy0,
        dfy_dalpha_n_per_rad: c_alpha,
        secant_n_per_rad: secant,
        dfy_dfx: c_x,
        kappa,
        fx_n: fx0,
        held,
    }
}

/// Where the car is, for the linearisation.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct OperatingPoint {
    /// Forward speed, m/s (> 0).
    pub vx_mps: f64,
    /// Sideslip, rad.
    pub sideslip_rad: f64,
    /// Yaw rate, rad/s.
    pub yaw_rate_radps: f64,
    /// Front road-wheel angle, rad.
    pub road_wheel_angle_rad: f64,
    /// Wheel loads, N.
    pub wheel_load_n: [f64; 4],
    /// Road friction, dimensionless.
    pub mu: f64,
    /// The driver's longitudinal force per wheel, N.
    pub driver_force_n: [f64; 4],
    /// The applied force changes now (the lag states), kN.
    pub applied_kn: [f64; 4],
    /// Known force changes added to the command over the horizon, kN.
    pub known_kn: [f64; 4],
    /// Actuator time constant per wheel, s.
    pub time_constant_s: [f64; 4],
    /// Largest |kappa| (the slip limiter's), dimensionless.
    pub kappa_max: f64,
    /// Lateral acceleration in the ground plane, m/s^2: sets the suspension kinematics'
    /// steer of the axles ([`Car::kinematic_steer_rad`]; no effect without kinematics).
    pub lateral_acceleration_mps2: f64,
}

/// The continuous affine model `x' = A x + B u + b_delta (delta - delta0) + c`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Continuous {
    /// State matrix.
    pub a: SMatrix<f64, NX, NX>,
    /// Input matrix (u in kN).
    pub b: SMatrix<f64, NX, NW>,
    /// Steering column, per rad of road-wheel angle.
    pub b_delta: SVector<f64, NX>,
    /// The steering addition's column, per rad: as `b_delta` with the front tires' secant
    /// slopes over [`STEER_SECANT_RAD`] (a tire near its limit gives a steering addition
    /// less than its tangent promises).
    pub b_steer: SVector<f64, NX>,
    /// Constant term.
    pub c: SVector<f64, NX>,
    /// Each wheel's tire linearisation (the tire's own slopes; the model's carry the
    /// suspension kinematics' share, [`Car::kinematic_force_share`]).
    pub wheels: [WheelLateral; 4],
}

/// The linearisation at an operating point (see the module documentation).
pub fn continuous(car: &Car, op: &OperatingPoint) -> Continuous {
    let (m, iz) = (car.mass_kg, car.yaw_inertia_kgm2);
    let v = op.vx_mps.max(1.0);
    let (beta, r, delta) = (op.sideslip_rad, op.yaw_rate_radps, op.road_wheel_angle_rad);
    let mut a = SMatrix::<f64, NX, NX>::zeros();
    let mut b = SMatrix::<f64, NX, NW>::zeros();
    let mut b_delta = SVector::<f64, NX>::zeros();
    let mut b_steer = SVector::<f64, NX>::zeros();
    let mut c = SVector::<f64, NX>::zeros();
    a[(0, 1)] = -1.0;
    let mut wheels = [WheelLateral::default(); 4];
    let kinematic_steer = car.kinematic_steer_rad(op.lateral_acceleration_mps2);
    for i in 0..NW {
        let (x, y) = car.wheel_position_m[i];
        let d = if i < 2 { delta } else { 0.0 };
        let (sd, cd) = d.sin_cos();
        let alpha0 = beta + x * r / v - d;
        let fx0 = op.driver_force_n[i] + 1000.0 * op.applied_kn[i];
        let w = wheel_lateral(
            &car.tires[i],
            &WheelPoint {
                fz_n: op.wheel_load_n[i],
                alpha_rad: alpha0 - kinematic_steer[i / 2],
                fx_n: fx0,
                vx_mps: v,
                mu: op.mu,
                kappa_max: op.kappa_max,
            },
        );
        wheels[i] = w;
        // The suspension kinematics steer the axle with its force: of a slip-angle (or
        // longitudinal-force) change the tire makes this share of the force change.
        let share = car.kinematic_force_share(i / 2, w.dfy_dalpha_n_per_rad);
        let (ca, cx) = (share * w.dfy_dalpha_n_per_rad, share * w.dfy_dfx);
        let secant = car.kinematic_force_share(i / 2, w.secant_n_per_rad) * w.secant_n_per_rad;
        // Fx = kx + 1000 f and Fy = ky + ca (beta + x r / v) + cx 1000 f about the wheel's
        // actual forces (a wheel in ABS makes less than its driver asks).
        // A held wheel's force does not follow its command (until the command falls below
        // what the wheel makes).
        let gain = if w.held { 0.0 } else { 1000.0 };
        let f0 = gain * op.applied_kn[i];
        let kx = w.fx_n - f0;
        let ky = w.fy_n - ca * (alpha0 + d) - cx * f0;
        let lat = cd; // body-y share of Fy
        let arm_fy = x * cd + y * sd;
        let arm_fx = x * sd - y * cd;
        a[(0, 0)] += lat * ca / (m * v);
        a[(0, 1)] += lat * ca * x / (m * v * v);
        a[(0, 2 + i)] = (lat * cx + sd) * gain / (m * v);
        a[(1, 0)] += arm_fy * ca / iz;
        a[(1, 1)] += arm_fy * ca * x / (v * iz);
        a[(1, 2 + i)] = (arm_fy * cx + arm_fx) * gain / iz;
        c[0] += (lat * ky + sd * kx) / (m * v);
        c[1] += (arm_fy * ky + arm_fx * kx) / iz;
        if i < 2 {
            b_delta[0] -= lat * ca / (m * v);
            b_delta[1] -= arm_fy * ca / iz;
            b_steer[0] -= lat * secant / (m * v);
            b_steer[1] -= arm_fy * secant / iz;
        }
        let tau = op.time_constant_s[i].max(MIN_TIME_CONSTANT_S);
        a[(2 + i, 2 + i)] = -1.0 / tau;
        b[(2 + i, i)] = 1.0 / tau;
        c[2 + i] = op.known_kn[i] / tau;
    }
    Continuous {
        a,
        b,
        b_delta,
        b_steer,
        c,
        wheels,
    }
}

/// The discrete affine model `x+ = Ad x + Bd u + bd_delta (delta - delta0) + cd` over one
/// control period.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Discrete {
    /// State matrix.
    pub ad: SMatrix<f64, NX, NX>,
    /// Input matrix (u in kN).
    pub bd: SMatrix<f64, NX, NW>,
    /// Steering column (per rad of road-wheel angle change).
    pub bd_delta: SVector<f64, NX>,
    /// The steering addition's column (per rad).
    pub bd_steer: SVector<f64, NX>,
    /// Constant term.
    pub cd: SVector<f64, NX>,
}

/// Augmented size: states, inputs, steering, steering addition, constant.
const NA: usize = NX + NW + 3;

/// The zero-order-hold discretisation of `m` over `dt_s` (s).
pub fn discretise(m: &Continuous, dt_s: f64) -> Discrete {
    let mut big = SMatrix::<f64, NA, NA>::zeros();
    big.fixed_view_mut::<NX, NX>(0, 0).copy_from(&m.a);
    big.fixed_view_mut::<NX, NW>(0, NX).copy_from(&m.b);
    big.fixed_view_mut::<NX, 1>(0, NX + NW)
        .copy_from(&m.b_delta);
    big.fixed_view_mut::<NX, 1>(0, NX + NW + 1)
        .copy_from(&m.b_steer);
    big.fixed_view_mut::<NX, 1>(0, NX + NW + 2).copy_from(&m.c);
    let ex = (big * dt_s).exp();
    Discrete {
        ad: ex.fixed_view::<NX, NX>(0, 0).into_owned(),
        bd: ex.fixed_view::<NX, NW>(0, NX).into_owned(),
        bd_delta: ex.fixed_view::<NX, 1>(0, NX + NW).into_owned(),
        bd_steer: ex.fixed_view::<NX, 1>(0, NX + NW + 1).into_owned(),
        cd: ex.fixed_view::<NX, 1>(0, NX + NW + 2).into_owned(),
    }
}
