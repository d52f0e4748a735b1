//! The naming convention between the harness and a controller FMU: the FMU's inputs named
//! as the [`Sensors`] and [`DriverRequest`] fields it wants, its outputs as the
//! [`ActuatorCommand`] and [`ControllerTelemetry`] fields it gives (per-wheel names with
//! `fl`, `fr`, `rl`, `rr`, as the trace's channels). A mapping (the `[inputs]` and
//! `[outputs]` tables of the controller's configuration) renames an FMU's own variables to
//! these names.
//!
//! | FMU input | what the harness feeds |
//! |---|---|
//! | `time_s` | the sensors' time stamp, s |
//! | `speed_mps`, `yaw_rate_radps`, `ax_mps2`, `ay_mps2` | the sensors' speed, yaw rate, accelerations |
//! | `steering_wheel_angle_rad` | the steering-wheel angle the sensors read, rad |
//! | `wheel_speed_{w}_radps` | the wheel-speed sensors, rad/s |
//! | `true_sideslip_rad`, `true_sideslip_valid` | the true sideslip (ideal sensors only: valid 1, else 0 and 0 rad) |
//! | `driver_steering_wheel_angle_rad` | the driver's steering-wheel angle, rad |
//! | `driver_drive_torque_{w}_nm`, `driver_brake_torque_{w}_nm` | the driver's torque requests, N*m |
//! | `driver_target_speed_mps`, `driver_target_speed_valid` | the speed the driver aims for (valid 1; else 0 and 0 m/s) |
//!
//! | FMU output | what the harness reads |
//! |---|---|
//! | `drive_delta_{w}_nm`, `brake_delta_{w}_nm` | drive and brake torque added per wheel, N*m |
//! | `steer_addition_rad` | road-wheel angle added to the driver's, rad |
//! | `yaw_rate_reference_radps`, `sideslip_estimate_rad`, `mu_estimate`, `yaw_moment_request_nm`, `deceleration_request_mps2`, `yaw_moment_applied_nm` | telemetry for the trace (optional) |

use yawlab_sim::{ActuatorCommand, ControllerTelemetry, DriverRequest, Sensors};

/// Wheel names, in the harness's order.
pub const WHEELS: [&str; 4] = ["fl", "fr", "rl", "rr"];

/// A signal the harness feeds an FMU input.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Signal {
    /// `time_s`.
    Time,
    /// `speed_mps`.
    Speed,
    /// `yaw_rate_radps`.
    YawRate,
    /// `ax_mps2`.
    Ax,
    /// `ay_mps2`.
    Ay,
    /// `steering_wheel_angle_rad`.
    SteeringWheel,
    /// `wheel_speed_{w}_radps`.
    WheelSpeed(usize),
    /// `true_sideslip_rad`.
    TrueSideslip,
    /// `true_sideslip_valid`.
    TrueSideslipValid,
    /// `driver_steering_wheel_angle_rad`.
    DriverSteeringWheel,
    /// `driver_drive_torque_{w}_nm`.
    DriverDrive(usize),
    /// `driver_brake_torque_{w}_nm`.
    DriverBrake(usize),
    /// `driver_target_speed_mps`.
    DriverTargetSpeed,
    /// `driver_target_speed_valid`.
    DriverTargetSpeedValid,
}

/// Every input signal with its name (built once).
pub fn signals() -> &'static [(String, Signal)] {
    static TABLE: std::sync::OnceLock<Vec<(String, Signal)>> = std::sync::OnceLock::new();
    TABLE.get_or_init(build_signals)
}

fn build_signals() -> Vec<(String, Signal)> {
    let mut v: Vec<(String, Signal)> = [
        ("time_s", Signal::Time),
        ("speed_mps", Signal::Speed),
        ("yaw_rate_radps", Signal::YawRate),
        ("ax_mps2", Signal::Ax),
        ("ay_mps2", Signal::Ay),
        ("steering_wheel_angle_rad", Signal::SteeringWheel),
        ("true_sideslip_rad", Signal::TrueSideslip),
        ("true_sideslip_valid", Signal::TrueSideslipValid),
        (
            "driver_steering_wheel_angle_rad",
            Signal::DriverSteeringWheel,
        ),
        ("driver_target_speed_mps", Signal::DriverTargetSpeed),
        ("driver_target_speed_valid", Signal::DriverTargetSpeedValid),
    ]
    .into_iter()
    .map(|(n, s)| (n.to_string(), s))
    .collect();
    for (i, w) in WHEELS.iter().enumerate() {
        v.push((format!("wheel_speed_{w}_radps"), Signal::WheelSpeed(i)));
        v.push((
            format!("driver_drive_torque_{w}_nm"),
            Signal::DriverDrive(i),
        ));
        v.push((
            format!("driver_brake_torque_{w}_nm"),
            Signal::DriverBrake(i),
        ));
    }
    v
}

impl Signal {
    /// The value the harness feeds.
    pub fn value(self, s: &Sensors, d: &DriverRequest) -> f64 {
        match self {
            Signal::Time => s.time_s,
            Signal::Speed => s.speed_mps,
            Signal::YawRate => s.yaw_rate_radps,
            Signal::Ax => s.ax_mps2,
            Signal::Ay => s.ay_mps2,
            Signal::SteeringWheel => s.steering_wheel_angle_rad,
            Signal::WheelSpeed(i) => s.wheel_speed_radps[i],
            Signal::TrueSideslip => s.true_sideslip_rad.unwrap_or(0.0),
            Signal::TrueSideslipValid => f64::from(u8::from(s.true_sideslip_rad.is_some())),
            Signal::DriverSteeringWheel => d.steering_wheel_angle_rad,
            Signal::DriverDrive(i) => d.drive_torque_nm[i],
            Signal::DriverBrake(i) => d.brake_torque_nm[i],
            Signal::DriverTargetSpeed => d.target_speed_mps.unwrap_or(0.0),
            Signal::DriverTargetSpeedValid => f64::from(u8::from(d.target_speed_mps.is_some())),
        }
    }
}

/// Rebuild [`Sensors`] and [`DriverRequest`] from the values of every signal of
/// [`signals`] (in that order): what a controller FMU does with its inputs.
pub fn from_values(values: &[f64]) -> (Sensors, DriverRequest) {
    let mut s = Sensors::default();
    let mut d = DriverRequest::default();
    let (mut sideslip, mut sideslip_valid) = (0.0, false);
    let (mut target, mut target_valid) = (0.0, false);
    for ((_, signal), &x) in signals().iter().zip(values) {
        match *signal {
            Signal::Time => s.time_s = x,
            Signal::Speed => s.speed_mps = x,
            Signal::YawRate => s.yaw_rate_radps = x,
            Signal::Ax => s.ax_mps2 = x,
            Signal::Ay => s.ay_mps2 = x,
            Signal::SteeringWheel => s.steering_wheel_angle_rad = x,
            Signal::WheelSpeed(i) => s.wheel_speed_radps[i] = x,
            Signal::TrueSideslip => sideslip = x,
            Signal::TrueSideslipValid => sideslip_valid = x != 0.0,
            Signal::DriverSteeringWheel => d.steering_wheel_angle_rad = x,
            Signal::DriverDrive(i) => d.drive_torque_nm[i] = x,
            Signal::DriverBrake(i) => d.brake_torque_nm[i] = x,
            Signal::DriverTargetSpeed => target = x,
            Signal::DriverTargetSpeedValid => target_valid = x != 0.0,
        }
    }
    s.true_sideslip_rad = sideslip_valid.then_some(sideslip);
    d.target_speed_mps = target_valid.then_some(target);
    (s, d)
}

/// Something the harness reads from an FMU output.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Output {
    /// `drive_delta_{w}_nm`.
    DriveDelta(usize),
    /// `brake_delta_{w}_nm`.
    BrakeDelta(usize),
    /// `steer_addition_rad`.
    SteerAddition,
    /// A telemetry field, by its index in [`TELEMETRY`].
    Telemetry(usize),
}

/// The telemetry fields an FMU may give.
pub const TELEMETRY: [&str; 6] = [
    "yaw_rate_reference_radps",
    "sideslip_estimate_rad",
    "mu_estimate",
    "yaw_moment_request_nm",
    "deceleration_request_mps2",
    "yaw_moment_applied_nm",
];

/// Every output with its name (built once).
pub fn outputs() -> &'static [(String, Output)] {
    static TABLE: std::sync::OnceLock<Vec<(String, Output)>> = std::sync::OnceLock::new();
    TABLE.get_or_init(build_outputs)
}

fn build_outputs() -> Vec<(String, Output)> {
    let mut v = Vec::new();
    for (i, w) in WHEELS.iter().enumerate() {
        v.push((format!("drive_delta_{w}_nm"), Output::DriveDelta(i)));
        v.push((format!("brake_delta_{w}_nm"), Output::BrakeDelta(i)));
    }
    v.push(("steer_addition_rad".into(), Output::SteerAddition));
    for (i, n) in TELEMETRY.iter().enumerate() {
        v.push((n.to_string(), Output::Telemetry(i)));
    }
    v
}

impl Output {
    /// Write `x` where this output goes.
    pub fn apply(self, x: f64, c: &mut ActuatorCommand, t: &mut ControllerTelemetry) {
        match self {
            Output::DriveDelta(i) => c.drive_torque_delta_nm[i] = x,
            Output::BrakeDelta(i) => c.brake_torque_delta_nm[i] = x,
            Output::SteerAddition => c.steer_addition_rad = x,
            Output::Telemetry(0) => t.yaw_rate_reference_radps = x,
            Output::Telemetry(1) => t.sideslip_estimate_rad = x,
            Output::Telemetry(2) => t.mu_estimate = x,
            Output::Telemetry(3) => t.yaw_moment_request_nm = x,
            Output::Telemetry(4) => t.deceleration_request_mps2 = x,
            Output::Telemetry(_) => t.yaw_moment_applied_nm = x,
        }
    }

    /// The value of this output in a command and telemetry (the inverse of
    /// [`Output::apply`]): what a controller FMU reports.
    pub fn value(self, c: &ActuatorCommand, t: &ControllerTelemetry) -> f64 {
        match self {
            Output::DriveDelta(i) => c.drive_torque_delta_nm[i],
            Output::BrakeDelta(i) => c.brake_torque_delta_nm[i],
            Output::SteerAddition => c.steer_addition_rad,
            Output::Telemetry(0) => t.yaw_rate_reference_radps,
            Output::Telemetry(1) => t.sideslip_estimate_rad,
            Output::Telemetry(2) => t.mu_estimate,
            Output::Telemetry(3) => t.yaw_moment_request_nm,
            Output::Telemetry(4) => t.deceleration_request_mps2,
            Output::Telemetry(_) => t.yaw_moment_applied_nm,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn signals_round_trip_through_values() {
        let s = Sensors {
            time_s: 1.5,
            speed_mps: 20.0,
            yaw_rate_radps: 0.3,
            ax_mps2: -1.0,
            ay_mps2: 4.0,
            steering_wheel_angle_rad: 0.7,
            wheel_speed_radps: [60.0, 61.0, 62.0, 63.0],
            true_sideslip_rad: Some(-0.02),
        };
        let d = DriverRequest {
            steering_wheel_angle_rad: 0.7,
            drive_torque_nm: [1.0, 2.0, 3.0, 4.0],
            brake_torque_nm: [5.0, 6.0, 7.0, 8.0],
            target_speed_mps: None,
        };
        let values: Vec<f64> = signals().iter().map(|(_, g)| g.value(&s, &d)).collect();
        assert_eq!(from_values(&values), (s, d));
        let names: Vec<&String> = signals().iter().map(|(n, _)| n).collect();
        let mut unique = names.clone();
        unique.sort();
        unique.dedup();
        assert_eq!(unique.len(), names.len());
    }
}
