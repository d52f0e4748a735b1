//! The record of a run: every channel at every recorded sample, as columns.

use std::io::Write;
use std::sync::OnceLock;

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

/// Per-wheel channels: each name has `{w}` replaced by fl, fr, rl, rr. `drive_torque` and
/// `brake_torque` act at the wheel (after the actuators' lags and limits); `drive_delta` and
/// `brake_delta` are the controller's changes; `drive_command` and `brake_command` are what
/// the plant was asked for at that step (the driver's request with the controller's change,
/// the brake's clamped at 0: with the steering channels, the plant's whole input, so a run
/// can be replayed on the plant alone, as the FMU tests do).
pub const WHEEL_CHANNELS: [&str; 13] = [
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
    "drive_command_{w}_nm",
    "brake_command_{w}_nm",
];

/// Channels of a trace: the vehicle's, the controller's, and each wheel's.
pub const CHANNELS: usize =
    VEHICLE_CHANNELS.len() + CONTROLLER_CHANNELS.len() + 4 * WHEEL_CHANNELS.len();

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
///
/// The columns share one block of memory, column k at `k * capacity`; it grows by doubling.
/// A sample is first staged as a row, and every [`BLOCK`] samples the staged rows move into
/// the columns together: a column store per channel and sample touches as many pages as
/// there are channels, a block's move touches them once for [`BLOCK`] samples. A read while
/// rows are staged copies the columns with them once (until the next push); a finished run
/// ([`Trace::flush`]) reads the columns directly.
#[derive(Clone, Debug)]
pub struct Trace {
    names: Vec<String>,
    /// Column k in `data[k * capacity..k * capacity + flushed]`.
    data: Vec<f64>,
    /// Samples each column has room for.
    capacity: usize,
    /// Samples in the columns.
    flushed: usize,
    /// Up to [`BLOCK`] samples not yet in the columns, row after row.
    staged: Vec<f64>,
    /// Samples staged.
    staged_len: usize,
    /// The columns with the staged samples, column k at `k * len`: made by a read while
    /// samples are staged, dropped by the next push.
    view: OnceLock<Vec<f64>>,
}

impl PartialEq for Trace {
    /// The same channels with the same samples (whatever room either has).
    fn eq(&self, other: &Self) -> bool {
        self.names == other.names
            && self.len() == other.len()
            && (0..self.names.len()).all(|k| self.column_at(k) == other.column_at(k))
    }
}

/// Samples a trace that grows makes room for at least.
const MIN_GROWTH: usize = 1024;

/// Samples staged as rows before they move into the columns.
pub const BLOCK: usize = 16;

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
        Self {
            data: vec![0.0; names.len() * samples],
            staged: vec![0.0; names.len() * BLOCK],
            names,
            capacity: samples,
            flushed: 0,
            staged_len: 0,
            view: OnceLock::new(),
        }
    }

    /// Column k.
    fn column_at(&self, k: usize) -> &[f64] {
        if self.staged_len == 0 {
            let start = k * self.capacity;
            return &self.data[start..start + self.flushed];
        }
        let len = self.len();
        let view = self.view.get_or_init(|| {
            let mut view = vec![0.0; self.names.len() * len];
            for (c, column) in view.chunks_exact_mut(len).enumerate() {
                let start = c * self.capacity;
                column[..self.flushed].copy_from_slice(&self.data[start..start + self.flushed]);
                self.unstage(c, &mut column[self.flushed..]);
            }
            view
        });
        &view[k * len..(k + 1) * len]
    }

    /// Room for at least one more block: twice as much (and at least [`MIN_GROWTH`]).
    fn grow(&mut self) {
        let capacity = (2 * self.capacity).max(MIN_GROWTH);
        let mut data = vec![0.0; self.names.len() * capacity];
        for k in 0..self.names.len() {
            let start = k * self.capacity;
            data[k * capacity..k * capacity + self.flushed]
                .copy_from_slice(&self.data[start..start + self.flushed]);
        }
        self.data = data;
        self.capacity = capacity;
    }

    /// Channel c of the staged samples, into `out` (one value per staged sample).
    fn unstage(&self, c: usize, out: &mut [f64]) {
        let channels = self.names.len();
        for (j, v) in out.iter_mut().enumerate() {
            *v = self.staged[j * channels + c];
        }
    }

    /// Move the staged samples into the columns (a run does this when it ends, so reading
    /// its trace copies nothing).
    pub fn flush(&mut self) {
        if self.staged_len == 0 {
            return;
        }
        while self.flushed + self.staged_len > self.capacity {
            self.grow();
        }
        let (at, n) = (self.flushed, self.staged_len);
        let mut data = std::mem::take(&mut self.data);
        for (c, column) in data.chunks_exact_mut(self.capacity).enumerate() {
            self.unstage(c, &mut column[at..at + n]);
        }
        self.data = data;
        self.flushed += n;
        self.staged_len = 0;
        self.view = OnceLock::new();
    }

    /// Channel names.
    pub fn names(&self) -> &[String] {
        &self.names
    }

    /// Number of samples.
    pub fn len(&self) -> usize {
        self.flushed + self.staged_len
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
            .map(|i| self.column_at(i))
    }

    /// A channel by name; panics with the name if it does not exist (for the standard
    /// channels, which always do).
    pub fn channel(&self, name: &str) -> &[f64] {
        self.column(name)
            .unwrap_or_else(|| panic!("no channel {name} in the trace"))
    }

    /// Sample times, s.
    pub fn time(&self) -> &[f64] {
        self.column_at(0)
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
        let w = &o.wheels;
        let wheel = |i: usize| {
            [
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
                input.drive_torque_nm[i],
                input.brake_torque_nm[i],
            ]
        };
        let mut row = [0.0; CHANNELS];
        let (head, wheels) = row.split_at_mut(VEHICLE_CHANNELS.len() + CONTROLLER_CHANNELS.len());
        head[..VEHICLE_CHANNELS.len()].copy_from_slice(&vehicle);
        head[VEHICLE_CHANNELS.len()..].copy_from_slice(&controller);
        for (i, values) in wheels.chunks_exact_mut(WHEEL_CHANNELS.len()).enumerate() {
            values.copy_from_slice(&wheel(i));
        }
        let at = self.staged_len * CHANNELS;
        self.staged[at..at + CHANNELS].copy_from_slice(&row);
        self.staged_len += 1;
        if self.view.get().is_some() {
            self.view = OnceLock::new();
        }
        if self.staged_len == BLOCK {
            self.flush();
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
            row.extend((0..self.names.len()).map(|k| self.column_at(k)[j].to_string()));
            w.write_record(&row)?;
        }
        w.flush()?;
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A trace that grows (from no room, past several doublings) holds what one sized for
    /// the run holds, channel by channel.
    #[test]
    fn a_growing_trace_keeps_every_sample() {
        let n = 3 * MIN_GROWTH + 17;
        let mut grown = Trace::new();
        let mut sized = Trace::with_capacity(n);
        for k in 0..n {
            let mut o = VehicleOutputs {
                time_s: k as f64 * 1e-3,
                x_m: 0.5 * k as f64,
                ..VehicleOutputs::default()
            };
            o.wheels.fz_n = [k as f64, 1.0, 2.0, -(k as f64)];
            let command = ActuatorCommand {
                brake_torque_delta_nm: [0.0, 0.0, 0.0, 3.0 * k as f64],
                ..ActuatorCommand::default()
            };
            let extras = SampleExtras {
                lateral_error_m: -(k as f64),
                ..SampleExtras::default()
            };
            grown.push(&o, &VehicleInput::default(), &command, &extras);
            sized.push(&o, &VehicleInput::default(), &command, &extras);
        }
        assert_eq!(grown, sized);
        assert_eq!(grown.len(), n);
        assert_eq!(grown.channel("x_m")[n - 1], 0.5 * (n - 1) as f64);
        assert_eq!(grown.channel("fz_rr_n")[7], -7.0);
        assert_eq!(grown.channel("brake_delta_rr_nm")[9], 27.0);
        assert_eq!(grown.channel("lateral_error_m")[n - 1], -((n - 1) as f64));
        assert_eq!(grown.time().len(), n);
    }

    /// Samples still staged as rows read as the columns' last samples; a push after a read
    /// is seen by the next read; flushing changes nothing that is read.
    #[test]
    fn staged_samples_read_like_the_others() {
        let mut t = Trace::new();
        let push = |t: &mut Trace, k: usize| {
            let o = VehicleOutputs {
                time_s: k as f64,
                yaw_rate_radps: -(k as f64),
                ..VehicleOutputs::default()
            };
            let input = VehicleInput {
                brake_torque_nm: [0.0, 0.0, 0.0, 2.0 * k as f64],
                ..VehicleInput::default()
            };
            t.push(
                &o,
                &input,
                &ActuatorCommand::default(),
                &SampleExtras::default(),
            );
        };
        let expect = |n: usize| -> Vec<f64> { (0..n).map(|k| k as f64).collect() };
        for k in 0..BLOCK + 3 {
            push(&mut t, k);
        }
        assert_eq!(t.time(), expect(BLOCK + 3));
        assert_eq!(
            t.channel("brake_command_rr_nm")[BLOCK + 2],
            2.0 * (BLOCK + 2) as f64
        );
        push(&mut t, BLOCK + 3);
        assert_eq!(t.time(), expect(BLOCK + 4));
        assert_eq!(
            t.channel("yaw_rate_radps")[BLOCK + 3],
            -((BLOCK + 3) as f64)
        );
        let before = t.clone();
        t.flush();
        assert_eq!(t, before);
        assert_eq!(t.time(), expect(BLOCK + 4));
        for k in BLOCK + 4..2 * BLOCK {
            push(&mut t, k);
        }
        assert_eq!(t.time(), expect(2 * BLOCK));
        assert_eq!(t.len(), 2 * BLOCK);
    }
}
