//! What an agent sees and does, in one place for the environments' episodes and for Python
//! policies run as controllers ([`crate::bench`]): the observation built from a sensor
//! reading, and the per-wheel action turned into an actuator command.

use yawlab_controllers::car::Car;
use yawlab_controllers::estimator::Estimator;
use yawlab_sim::{ActuatorCommand, Sensors};
use yawlab_vehicle::bicycle::SingleTrack;
use yawlab_vehicle::Vehicle;

/// Entries of [`AgentIo::observation`], in order.
pub const OBSERVATION: [&str; 11] = [
    "speed_mps",
    "yaw_rate_radps",
    "yaw_rate_reference_radps",
    "ax_mps2",
    "ay_mps2",
    "steering_wheel_angle_rad",
    "wheel_speed_fl_radps",
    "wheel_speed_fr_radps",
    "wheel_speed_rl_radps",
    "wheel_speed_rr_radps",
    "sideslip_rad",
];

/// The observation and action mapping of one vehicle on a road.
///
/// The action is four numbers in [-1, 1], one per wheel (FL, FR, RL, RR): a negative value
/// brakes that wheel with that share of its brake's largest torque; a positive one drives it
/// with that share of its motor's largest torque (nothing on a wheel without a motor).
pub(crate) struct AgentIo {
    single_track: SingleTrack,
    steering_ratio: f64,
    /// Largest brake and drive torque changes per wheel, N*m.
    brake_max_nm: [f64; 4],
    drive_max_nm: [f64; 4],
    /// The road friction the yaw-rate reference is limited by.
    mu: f64,
    /// The controllers' sideslip estimator (production sensors; none with ideal ones, whose
    /// reading has the true sideslip), and its last sideslip, rad.
    estimator: Option<Estimator>,
    car: Car,
    sideslip_estimate_rad: f64,
}

impl AgentIo {
    /// For `vehicle` on a road of friction `mu`, with the sideslip estimated unless
    /// `ideal_sensors`.
    pub(crate) fn new(vehicle: &Vehicle, mu: f64, ideal_sensors: bool) -> Self {
        let p = vehicle.params();
        let driven = p.powertrain.driven.wheels();
        let t = p.powertrain.max_wheel_torque_nm;
        let (bf, br) = (p.brakes.max_torque_front_nm, p.brakes.max_torque_rear_nm);
        let car = Car::of(vehicle);
        Self {
            single_track: SingleTrack::from_vehicle(vehicle),
            steering_ratio: p.steering.ratio,
            brake_max_nm: [bf, bf, br, br],
            drive_max_nm: driven.map(|d| if d { t } else { 0.0 }),
            mu,
            estimator: (!ideal_sensors).then(|| Estimator::new(&car, mu, false)),
            car,
            sideslip_estimate_rad: 0.0,
        }
    }

    /// Back to the start of a run.
    pub(crate) fn reset(&mut self) {
        if self.estimator.is_some() {
            self.estimator = Some(Estimator::new(&self.car, self.mu, false));
        }
        self.sideslip_estimate_rad = 0.0;
    }

    /// Whether the sideslip is estimated (production sensors).
    pub(crate) fn estimates_sideslip(&self) -> bool {
        self.estimator.is_some()
    }

    /// Update the sideslip estimate with a control instant's reading.
    pub(crate) fn update(&mut self, reading: &Sensors) {
        if let Some(e) = self.estimator.as_mut() {
            self.sideslip_estimate_rad = e.update(reading).sideslip_rad;
        }
    }

    /// The observation of a reading, in the order of [`OBSERVATION`]: speed (m/s), yaw rate
    /// (rad/s), the single-track yaw-rate reference for the steering at this speed limited
    /// by the road's friction (rad/s), a_x, a_y (m/s^2), steering-wheel angle (rad), the four
    /// wheel speeds (rad/s), and the sideslip (rad): the true one with ideal sensors, else
    /// the estimate.
    pub(crate) fn observation(&self, r: &Sensors) -> [f64; 11] {
        let road_wheel = r.steering_wheel_angle_rad / self.steering_ratio;
        let reference = if r.speed_mps > 1.0 {
            self.single_track
                .yaw_rate_reference_radps(r.speed_mps, road_wheel, self.mu)
        } else {
            0.0
        };
        let w = r.wheel_speed_radps;
        [
            r.speed_mps,
            r.yaw_rate_radps,
            reference,
            r.ax_mps2,
            r.ay_mps2,
            r.steering_wheel_angle_rad,
            w[0],
            w[1],
            w[2],
            w[3],
            r.true_sideslip_rad.unwrap_or(self.sideslip_estimate_rad),
        ]
    }

    /// Check an action: four finite values in [-1, 1].
    pub(crate) fn check_action(a: &[f64]) -> Result<(), String> {
        if a.len() != 4 {
            return Err(format!(
                "the action has {} values, not 4 (one per wheel: FL, FR, RL, RR)",
                a.len()
            ));
        }
        if let Some(i) = a.iter().position(|v| !(v.is_finite() && v.abs() <= 1.0)) {
            return Err(format!(
                "action[{i}] is {}: each value must be finite and within [-1, 1]",
                a[i]
            ));
        }
        Ok(())
    }

    /// The actuator command of a checked action added to a base controller's command
    /// (a residual policy): per wheel, a negative value adds braking (its share of the
    /// brake's largest torque) to the base's brake torque change, and a positive one takes
    /// back as much of the braking the base adds (never its release of the driver's brake,
    /// a negative change) and drives a wheel with a motor (its share of the motor's largest
    /// torque, added to the base's drive torque change); the base's steering addition is
    /// kept. An action of zeros gives the base's command; with no base command this is
    /// [`AgentIo::command`].
    pub(crate) fn command_over(&self, base: &ActuatorCommand, a: &[f64]) -> ActuatorCommand {
        let mut command = *base;
        for (i, &ai) in a.iter().enumerate() {
            let brake = base.brake_torque_delta_nm[i];
            command.brake_torque_delta_nm[i] = if ai < 0.0 {
                brake - ai * self.brake_max_nm[i]
            } else {
                brake - (ai * self.brake_max_nm[i]).min(brake.max(0.0))
            };
            command.drive_torque_delta_nm[i] =
                base.drive_torque_delta_nm[i] + ai.max(0.0) * self.drive_max_nm[i];
        }
        command
    }

    /// The actuator command of a checked action (over no base command: the same values,
    /// bit for bit, as each share of a wheel's brake or motor alone).
    pub(crate) fn command(&self, a: &[f64]) -> ActuatorCommand {
        self.command_over(&ActuatorCommand::default(), a)
    }
}
