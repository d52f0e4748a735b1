//! The plant's state: a plain struct of f64, ISO 8855 axes, SI units.

use serde::{Deserialize, Serialize};
use yawlab_tire::transient::TransientSlip;

use crate::corner::mirror_wheels;

/// Number of integrated states (the length of [`VehicleState::to_array`]).
pub const STATE_LEN: usize = 32;

/// State of the vehicle. World frame: x, y on the ground, z up. Body frame: x forward,
/// y left, z up, at the CG. Per-wheel arrays are ordered FL, FR, RL, RR.
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct VehicleState {
    /// Simulated time, s.
    pub time_s: f64,
    /// World x of the CG, m.
    pub x_m: f64,
    /// World y of the CG, m.
    pub y_m: f64,
    /// Heading (yaw angle) from world x, rad (positive turns left).
    pub yaw_rad: f64,
    /// Forward velocity of the CG in the body frame, m/s.
    pub vx_mps: f64,
    /// Lateral velocity of the CG in the body frame, m/s (positive to the left).
    pub vy_mps: f64,
    /// Yaw rate, rad/s (positive turning left).
    pub yaw_rate_radps: f64,
    /// Roll angle of the sprung mass, rad (positive: left side up, as in a left turn).
    pub roll_rad: f64,
    /// Roll rate, rad/s.
    pub roll_rate_radps: f64,
    /// Pitch angle of the sprung mass, rad (positive: nose down, as in braking).
    pub pitch_rad: f64,
    /// Pitch rate, rad/s.
    pub pitch_rate_radps: f64,
    /// Wheel spin rates, rad/s (positive rolling forward).
    pub wheel_speed_radps: [f64; 4],
    /// Transient slip states of the tires (kappa', tan alpha').
    pub tire_slip: [TransientSlip; 4],
    /// Drive torque reaching each wheel after the actuator lag, N*m.
    pub drive_torque_nm: [f64; 4],
    /// Brake torque available at each wheel after the actuator lag, N*m (>= 0).
    pub brake_torque_nm: [f64; 4],
    /// Longitudinal acceleration as seen by the load transfer (the CG acceleration through
    /// a first-order lag of [`crate::LOAD_TRANSFER_LAG_S`]), m/s^2.
    pub load_transfer_ax_mps2: f64,
    /// Lateral acceleration as seen by the load transfer, m/s^2.
    pub load_transfer_ay_mps2: f64,
}

impl VehicleState {
    /// The integrated states as an array (time excluded), in a fixed order.
    pub fn to_array(&self) -> [f64; STATE_LEN] {
        let mut a = [0.0; STATE_LEN];
        a[0] = self.x_m;
        a[1] = self.y_m;
        a[2] = self.yaw_rad;
        a[3] = self.vx_mps;
        a[4] = self.vy_mps;
        a[5] = self.yaw_rate_radps;
        a[6] = self.roll_rad;
        a[7] = self.roll_rate_radps;
        a[8] = self.pitch_rad;
        a[9] = self.pitch_rate_radps;
        for i in 0..4 {
            a[10 + i] = self.wheel_speed_radps[i];
            a[14 + i] = self.tire_slip[i].kappa;
            a[18 + i] = self.tire_slip[i].tan_alpha;
            a[22 + i] = self.drive_torque_nm[i];
            a[26 + i] = self.brake_torque_nm[i];
        }
        a[30] = self.load_transfer_ax_mps2;
        a[31] = self.load_transfer_ay_mps2;
        a
    }

    /// The inverse of [`Self::to_array`]; `time_s` is given separately.
    pub fn from_array(a: &[f64; STATE_LEN], time_s: f64) -> Self {
        let mut s = Self {
            time_s,
            x_m: a[0],
            y_m: a[1],
            yaw_rad: a[2],
            vx_mps: a[3],
            vy_mps: a[4],
            yaw_rate_radps: a[5],
            roll_rad: a[6],
            roll_rate_radps: a[7],
            pitch_rad: a[8],
            pitch_rate_radps: a[9],
            load_transfer_ax_mps2: a[30],
            load_transfer_ay_mps2: a[31],
            ..Self::default()
        };
        for i in 0..4 {
            s.wheel_speed_radps[i] = a[10 + i];
            s.tire_slip[i].kappa = a[14 + i];
            s.tire_slip[i].tan_alpha = a[18 + i];
            s.drive_torque_nm[i] = a[22 + i];
            s.brake_torque_nm[i] = a[26 + i];
        }
        s
    }

    /// Speed of the CG over the ground, m/s.
    pub fn speed_mps(&self) -> f64 {
        self.vx_mps.hypot(self.vy_mps)
    }

    /// Sideslip angle at the CG, beta = atan2(v_y, v_x), rad (0 at standstill).
    pub fn sideslip_rad(&self) -> f64 {
        if self.vx_mps == 0.0 && self.vy_mps == 0.0 {
            0.0
        } else {
            self.vy_mps.atan2(self.vx_mps.abs())
        }
    }

    /// True when every number is finite.
    pub fn is_finite(&self) -> bool {
        self.time_s.is_finite() && self.to_array().iter().all(|v| v.is_finite())
    }

    /// The mirror image about the world x axis (y -> -y): left and right swap.
    pub fn mirrored(&self) -> Self {
        let mut tire_slip = mirror_wheels(self.tire_slip);
        for t in &mut tire_slip {
            t.tan_alpha = -t.tan_alpha;
        }
        Self {
            y_m: -self.y_m,
            yaw_rad: -self.yaw_rad,
            vy_mps: -self.vy_mps,
            yaw_rate_radps: -self.yaw_rate_radps,
            roll_rad: -self.roll_rad,
            roll_rate_radps: -self.roll_rate_radps,
            wheel_speed_radps: mirror_wheels(self.wheel_speed_radps),
            tire_slip,
            drive_torque_nm: mirror_wheels(self.drive_torque_nm),
            brake_torque_nm: mirror_wheels(self.brake_torque_nm),
            load_transfer_ay_mps2: -self.load_transfer_ay_mps2,
            ..*self
        }
    }
}
