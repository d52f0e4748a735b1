//! The record of a run: every channel at every recorded sample, as columns.

use std::io::Write;

use yawlab_vehicle::{Corner, VehicleInput, VehicleOutputs};

use crate::controller::{ActuatorCommand, ControllerTelemetry};
use crate::maneuver::Metric;

/// Names of the vehicle-level channels, in column order (after them come the
/// [`CONTROLLER_CHANNELS`], then the per-wheel channels of [`WHEEL_CHANNELS`] for fl, fr,
/// rl, rr).
pub const VEHICLE_CHANNELS: [&str; 18] = [
    "time_s",
    "x_m",
    "y_m",
    "yaw_rad",
    "vx_mps",
    "vy_mps",
    "speed_mps",
    "yaw_rate_radps",
    "yaw_rate_reference_radps",
    "sideslip_rad",
    "ax_mps2",
    "ay_mps2",
    "roll_rad",
    "pitch_rad",
    "steering_wheel_angle_rad",
    "road_wheel_angle_rad",
    "steer_addition_rad",
    "lateral_error_m",
];

/// What the controller reported at its last call ([`ControllerTelemetry`], held between
/// calls), in column order.
pub const CONTROLLER_CHANNELS: [&str; 9] = [
    "controller_yaw_rate_reference_radps",
    "controller_sideslip_estimate_rad",
    "controller_mu_estimate",
    "yaw_moment_request_nm",
    "yaw_moment_applied_nm",
    "deceleration_request_mps2",
    "solver_status",
    "solver_iterations",
    "solver_time_s",
];

/// Per-wheel channels: each name has `{w}` replaced by fl, fr, rl, rr.
pub const WHEEL_CHANNELS: [&str; 11] = [
    "fz_{w}_n",
    "fx_{w}_n",
    "fy_{w}_n",
    "kappa_{w}",
    "alpha_{w}_rad",
    "wheel_speed_{w}_radps",
    "drive_torque_{w}_nm",
    "brake_torque_{w}_nm",
    "mu_{w}",
    "drive_delta_{w}_nm",
    "brake_delta_{w}_nm",
];

/// All channel names, in column order.
pub fn channel_names() -> Vec<String> {
    let mut names: Vec<String> = VEHICLE_CHANNELS
        .iter()
        .chain(CONTROLLER_CHANNELS.iter())
        .map(|s| s.to_string())
        .collect();
    for c in Corner::ALL {
        for w in WHEEL_CHANNELS {
            names.push(w.replace("{w}", c.short_name()));
        }
    }
    names
}

/// Values the runner adds to the vehicle's outputs for one sample.
#[derive(Clone, Copy, Debug, Default)]
pub struct SampleExtras {
    /// Yaw-rate reference of the single-track model, rad/s.
    pub yaw_rate_reference_radps: f64,
    /// Distance from the maneuver's path, m (0 without a path).
    pub lateral_error_m: f64,
    /// What the controller reported at its last call.
    pub telemetry: ControllerTelemetry,
}

/// A run's channels as columns of equal length.
#[derive(Clone, Debug, PartialEq)]
pub struct Trace {
    names: Vec<String>,
    columns: Vec<Vec<f64>>,
}

impl Default for Trace {
    fn default() -> Self {
        Self::new()
    }
}

impl Trace {
    /// An empty trace with the standard channels.
    pub fn new() -> Self {
        Self::with_capacity(0)
    }

    /// An empty trace with room for `samples` samples in every channel (a run that knows its
    /// length pushes without reallocating).
    pub fn with_capacity(samples: usize) -> Self {
        let names = channel_names();
        let columns = (0..names.len())
            .map(|_| Vec::with_capacity(samples))
            .collect();
        Self { names, columns }
    }

    /// Channel names.
    pub fn names(&self) -> &[String] {
        &self.names
    }

    /// Number of samples.
    pub fn len(&self) -> usize {
        self.columns[0].len()
    }

    /// True when there is no sample.
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    /// A channel by name.
    pub fn column(&self, name: &str) -> Option<&[f64]> {
        self.names
            .iter()
            .position(|n| n == name)
            .map(|i| self.columns[i].as_slice())
    }

    /// A channel by name; panics with the name if it does not exist (for the standard
    /// channels, which always do).
    pub fn channel(&self, name: &str) -> &[f64] {
        self.column(name)
            .unwrap_or_else(|| panic!("no channel {name} in the trace"))
    }

    /// Sample times, s.
    pub fn time(&self) -> &[f64] {
        &self.columns[0]
    }

    /// Append one sample.
    pub fn push(
        &mut self,
        o: &VehicleOutputs,
        input: &VehicleInput,
        command: &ActuatorCommand,
        extras: &SampleExtras,
    ) {
        let vehicle = [
            o.time_s,
            o.x_m,
            o.y_m,
            o.yaw_rad,
            o.vx_mps,
            o.vy_mps,
            o.speed_mps,
            o.yaw_rate_radps,
            extras.yaw_rate_reference_radps,
            o.sideslip_rad,
            o.ax_mps2,
            o.ay_mps2,
            o.roll_rad,
            o.pitch_rad,
            input.steering_wheel_angle_rad,
            o.road_wheel_angle_rad,
            command.steer_addition_rad,
            extras.lateral_error_m,
        ];
        let t = &extras.telemetry;
        let controller = [
            t.yaw_rate_reference_radps,
            t.sideslip_estimate_rad,
            t.mu_estimate,
            t.yaw_moment_request_nm,
            t.yaw_moment_applied_nm,
            t.deceleration_request_mps2,
            t.solver_status,
            t.solver_iterations,
            t.solver_time_s,
        ];
        let mut k = 0;
        for v in vehicle.into_iter().chain(controller) {
            self.columns[k].push(v);
            k += 1;
        }
        let w = &o.wheels;
        for i in 0..4 {
            for v in [
                w.fz_n[i],
                w.fx_n[i],
                w.fy_n[i],
                w.kappa[i],
                w.alpha_rad[i],
                w.speed_radps[i],
                w.drive_torque_nm[i],
                w.brake_torque_nm[i],
                w.mu[i],
                command.drive_torque_delta_nm[i],
                command.brake_torque_delta_nm[i],
            ] {
                self.columns[k].push(v);
                k += 1;
            }
        }
    }

    /// What the controller did over the trace, from its channels: peak yaw moments asked
    /// and applied, the largest per-wheel brake and drive changes, and the error of the
    /// sideslip it used against the true one (RMS and peak over the samples above 5 m/s).
    pub fn controller_figures(&self) -> Vec<Metric> {
        let peak = |name: &str| crate::signal::peak_abs(self.channel(name));
        let wheels = |pattern: &str| {
            ["fl", "fr", "rl", "rr"]
                .iter()
                .map(|w| peak(&pattern.replace("{w}", w)))
                .fold(0.0, f64::max)
        };
        let truth = self.channel("sideslip_rad");
        let estimate = self.channel("controller_sideslip_estimate_rad");
        let speed = self.channel("speed_mps");
        let (mut sum, mut worst, mut n) = (0.0, 0.0f64, 0usize);
        for k in 0..truth.len() {
            if speed[k] > 5.0 {
                let e = estimate[k] - truth[k];
                sum += e * e;
                worst = worst.max(e.abs());
                n += 1;
            }
        }
        let rms = if n > 0 { (sum / n as f64).sqrt() } else { 0.0 };
        vec![
            Metric::info(
                "peak |yaw moment requested|",
                peak("yaw_moment_request_nm"),
                "N*m",
            ),
            Metric::info(
                "peak |yaw moment applied| (trace)",
                peak("yaw_moment_applied_nm"),
                "N*m",
            ),
            Metric::info(
                "largest brake-torque change",
                wheels("brake_delta_{w}_nm"),
                "N*m",
            ),
            Metric::info(
                "largest drive-torque change",
                wheels("drive_delta_{w}_nm"),
                "N*m",
            ),
            Metric::info("sideslip used - true, RMS", rms.to_degrees(), "deg"),
            Metric::info("sideslip used - true, peak", worst.to_degrees(), "deg"),
        ]
    }

    /// Write as CSV: a header of channel names, then one row per sample.
    pub fn write_csv(&self, out: impl Write) -> Result<(), csv::Error> {
        let mut w = csv::Writer::from_writer(out);
        w.write_record(&self.names)?;
        let mut row: Vec<String> = Vec::with_capacity(self.names.len());
        for j in 0..self.len() {
            row.clear();
            row.extend(self.columns.iter().map(|c| c[j].to_string()));
            w.write_record(&row)?;
        }
        w.flush()?;
        Ok(())
    }
}
