//! The stability-controller interface: what a controller reads and what it may command.

use serde::{Deserialize, Serialize};

use crate::maneuver::Metric;

/// What the vehicle's sensors report to a controller (body frame at the CG, ISO 8855).
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct Sensors {
    /// Time, s.
    pub time_s: f64,
    /// Forward speed, m/s.
    pub speed_mps: f64,
    /// Yaw rate, rad/s.
    pub yaw_rate_radps: f64,
    /// Longitudinal acceleration at the CG, m/s^2.
    pub ax_mps2: f64,
    /// Lateral acceleration at the CG, m/s^2.
    pub ay_mps2: f64,
    /// Steering-wheel angle the driver applies, rad.
    pub steering_wheel_angle_rad: f64,
    /// Wheel spin rates, rad/s (FL, FR, RL, RR).
    pub wheel_speed_radps: [f64; 4],
    /// The plant's true sideslip angle at the CG, rad: given only by ideal sensors
    /// ([`crate::SensorModel::Ideal`]); `None` from production sensors, where a controller
    /// has to estimate it.
    pub true_sideslip_rad: Option<f64>,
}

/// What the driver asks the car for, before any controller acts.
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct DriverRequest {
    /// Steering-wheel angle, rad.
    pub steering_wheel_angle_rad: f64,
    /// Drive torque per wheel, N*m.
    pub drive_torque_nm: [f64; 4],
    /// Brake torque per wheel, N*m.
    pub brake_torque_nm: [f64; 4],
    /// The speed the driver aims for, m/s (`None`: open-loop throttle or coasting).
    pub target_speed_mps: Option<f64>,
}

/// What a controller commands: changes to the driver's request.
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct ActuatorCommand {
    /// Drive torque added per wheel, N*m (may be negative).
    pub drive_torque_delta_nm: [f64; 4],
    /// Brake torque added per wheel, N*m (the total is clamped at 0).
    pub brake_torque_delta_nm: [f64; 4],
    /// Road-wheel steering angle added to the driver's, rad.
    pub steer_addition_rad: f64,
}

/// What a controller reports about its last call, for traces, recordings and summaries.
/// Every field is 0 for a controller that does not have the quantity.
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct ControllerTelemetry {
    /// The controller's yaw-rate reference, rad/s.
    pub yaw_rate_reference_radps: f64,
    /// The sideslip the controller used (its estimate, or the true one with ideal
    /// sensors), rad.
    pub sideslip_estimate_rad: f64,
    /// Road friction the controller assumed, dimensionless.
    pub mu_estimate: f64,
    /// Yaw moment the control law asked for, N*m (positive turns left).
    pub yaw_moment_request_nm: f64,
    /// Deceleration it asked for beyond the driver's (understeer intervention), m/s^2.
    pub deceleration_request_mps2: f64,
    /// Yaw moment of the per-wheel commands it applied (about the CG, from the commanded
    /// longitudinal force changes), N*m.
    pub yaw_moment_applied_nm: f64,
    /// Solver status of an optimising controller: 0 no solver, 1 solved, 2 almost
    /// solved, 3 not solved (a fallback was applied).
    pub solver_status: f64,
    /// Solver iterations of the last call.
    pub solver_iterations: f64,
    /// Solver time of the last call, s (wall clock: not bit-reproducible).
    pub solver_time_s: f64,
}

/// A stability controller. It runs at its own rate ([`Controller::rate_hz`]); between
/// calls its last command is held. The runner measures how long each call takes.
pub trait Controller {
    /// Name, as chosen on the command line.
    fn name(&self) -> &str;

    /// Back to the initial state (called before every run).
    fn reset(&mut self);

    /// Update rate, Hz (default 100).
    fn rate_hz(&self) -> f64 {
        100.0
    }

    /// One control step.
    fn update(&mut self, sensors: &Sensors, driver: &DriverRequest) -> ActuatorCommand;

    /// What the last call did (default: nothing to report).
    fn telemetry(&self) -> ControllerTelemetry {
        ControllerTelemetry::default()
    }

    /// Counts and figures since the last [`Controller::reset`] (activations, solver
    /// statuses, fallbacks, ...), for the summary (default: none).
    fn statistics(&self) -> Vec<Metric> {
        Vec::new()
    }
}

/// The passive car: no controller (`--controller none`).
#[derive(Clone, Copy, Debug, Default)]
pub struct Passive;

impl Controller for Passive {
    fn name(&self) -> &str {
        "none"
    }

    fn reset(&mut self) {}

    fn update(&mut self, _sensors: &Sensors, _driver: &DriverRequest) -> ActuatorCommand {
        ActuatorCommand::default()
    }
}
