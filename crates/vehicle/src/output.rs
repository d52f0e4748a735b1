//! What the plant reports: the signals a controller, a sensor model or a report needs.

use serde::{Deserialize, Serialize};

/// Per-wheel signals, arrays ordered FL, FR, RL, RR. Forces are in each wheel's ISO-W axes
/// (x along the wheel heading, y to its left).
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct WheelOutputs {
    /// Road-wheel steering angle, rad (positive turns left).
    pub steer_angle_rad: [f64; 4],
    /// Wheel spin rate, rad/s.
    pub speed_radps: [f64; 4],
    /// Longitudinal slip the tire is evaluated with (transient or steady), dimensionless.
    pub kappa: [f64; 4],
    /// Slip angle the tire is evaluated with, rad (ISO: Fy opposes it).
    pub alpha_rad: [f64; 4],
    /// Normal load, N.
    pub fz_n: [f64; 4],
    /// Longitudinal tire force, N.
    pub fx_n: [f64; 4],
    /// Lateral tire force, N.
    pub fy_n: [f64; 4],
    /// Aligning moment, N*m.
    pub mz_nm: [f64; 4],
    /// Road friction multiplier under the wheel, dimensionless.
    pub mu: [f64; 4],
    /// Drive torque at the wheel, N*m.
    pub drive_torque_nm: [f64; 4],
    /// Brake torque acting on the wheel (signed: it opposes the spin), N*m.
    pub brake_torque_nm: [f64; 4],
}

/// Signals of the vehicle at one instant.
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct VehicleOutputs {
    /// Simulated time, s.
    pub time_s: f64,
    /// World x of the CG, m.
    pub x_m: f64,
    /// World y of the CG, m.
    pub y_m: f64,
    /// Heading, rad.
    pub yaw_rad: f64,
    /// Forward velocity at the CG (body frame), m/s.
    pub vx_mps: f64,
    /// Lateral velocity at the CG (body frame), m/s.
    pub vy_mps: f64,
    /// Speed over the ground, m/s.
    pub speed_mps: f64,
    /// Yaw rate, rad/s.
    pub yaw_rate_radps: f64,
    /// Yaw acceleration, rad/s^2.
    pub yaw_acceleration_radps2: f64,
    /// Sideslip angle at the CG, rad.
    pub sideslip_rad: f64,
    /// Longitudinal acceleration at the CG in the body frame, as an accelerometer on the
    /// (unrolled) body measures it without gravity: dv_x/dt - r v_y, m/s^2.
    pub ax_mps2: f64,
    /// Lateral acceleration at the CG in the body frame: dv_y/dt + r v_x, m/s^2.
    pub ay_mps2: f64,
    /// Roll angle, rad.
    pub roll_rad: f64,
    /// Pitch angle, rad.
    pub pitch_rad: f64,
    /// Mean front road-wheel angle (driver plus controller addition), rad.
    pub road_wheel_angle_rad: f64,
    /// Aerodynamic drag force, N (>= 0, opposing the motion).
    pub drag_n: f64,
    /// Per-wheel signals.
    pub wheels: WheelOutputs,
}
