//! What drives the plant: the driver's steering and the actuator commands.

use serde::{Deserialize, Serialize};

use crate::corner::mirror_wheels;

/// Inputs of one plant step. Torque commands are per wheel (FL, FR, RL, RR); the
/// powertrain and brake limits and lags decide what reaches the wheels.
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct VehicleInput {
    /// Steering-wheel angle, rad (positive turns left).
    pub steering_wheel_angle_rad: f64,
    /// Road-wheel angle a controller adds to the driver's (active front steering), rad.
    pub steer_addition_rad: f64,
    /// Drive torque command per wheel, N*m (positive drives forward; negative is
    /// regeneration). Ignored for wheels the powertrain does not drive.
    pub drive_torque_nm: [f64; 4],
    /// Brake torque command per wheel, N*m (>= 0; it opposes the wheel's rotation).
    pub brake_torque_nm: [f64; 4],
}

impl VehicleInput {
    /// The same inputs for the mirror-image maneuver (left <-> right).
    pub fn mirrored(&self) -> Self {
        Self {
            steering_wheel_angle_rad: -self.steering_wheel_angle_rad,
            steer_addition_rad: -self.steer_addition_rad,
            drive_torque_nm: mirror_wheels(self.drive_torque_nm),
            brake_torque_nm: mirror_wheels(self.brake_torque_nm),
        }
    }

    /// True when every number is finite.
    pub fn is_finite(&self) -> bool {
        self.steering_wheel_angle_rad.is_finite()
            && self.steer_addition_rad.is_finite()
            && self.drive_torque_nm.iter().all(|v| v.is_finite())
            && self.brake_torque_nm.iter().all(|v| v.is_finite())
    }
}
