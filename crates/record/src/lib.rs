//! Rerun recordings of yawlab runs: a run's course, trajectory and signals as an `.rrd` file
//! for the [Rerun viewer](https://rerun.io) (`rerun run.rrd`).
//!
//! [`write_rrd`] writes one file per run. The Rerun SDK is behind this crate's `rerun` cargo
//! feature (off by default here; the `maneuver` binary turns it on). Without the feature the
//! crate still builds and [`write_rrd`] returns [`RecordError::NoRerunSupport`], so callers
//! need no `cfg`; [`SUPPORTED`] says which build this is.
//!
//! # What the file holds
//!
//! One timeline, [`TIMELINE`] (`"time"`, the trace's simulated time in seconds), and the
//! entities of [`ENTITY_PATHS`]:
//!
//! - `world/…`: the top-down 2D view. The course (cones, lane boundaries, reference path) and
//!   the car's whole trajectory are static; the car's outline at its heading is logged on the
//!   timeline (at most [`BODY_RATE_HZ`]), so scrubbing the time moves the car.
//! - `signals/…`: time series at every sample of the trace, in display units (degrees, km/h,
//!   ms), including what the controller did: its yaw-rate reference and sideslip estimate
//!   (beside the vehicle's), the yaw moment it asked for and applied, its friction estimate,
//!   solver status, iterations and time, and per wheel the drive and brake torque changes it
//!   commanded (beside the torques acting at the wheels). For the passive car these are 0.
//!
//! Rerun's 2D views draw y downwards, so 2D positions are logged as `(x_m, -y_m)`: the view
//! then shows the ground as seen from above with the ISO axes (x right, y up, a left turn
//! turns left on screen). A hovered point's y reads with the opposite sign.
//!
//! The file also carries a default layout (a Rerun blueprint): the 2D view beside tabs of
//! plots: "vehicle" (steering, speed, yaw rate with the references, sideslip with the
//! controller's estimate, lateral acceleration, distance from the path), "controller" (yaw
//! moment requested and applied, the commanded drive and brake torque changes of the four
//! wheels, the friction estimate), "solver" (status, iterations, time), and "wheel torques",
//! "tire forces" and "tire slips" (one plot per wheel quantity with the four wheels). The
//! viewer's own layout changes override it.
#![warn(missing_docs)]

use std::path::{Path, PathBuf};

use yawlab_sim::{Course, Trace};

#[cfg(feature = "rerun")]
mod rrd;

/// True when this build can write `.rrd` files (the crate's `rerun` feature is on).
pub const SUPPORTED: bool = cfg!(feature = "rerun");

/// Version of the Rerun SDK the files are written with; open them with a viewer and CLI of
/// the same version (`pip install rerun-sdk==0.36.3`).
pub const RERUN_VERSION: &str = "0.36.3";

/// Name of the timeline: the trace's time, s.
pub const TIMELINE: &str = "time";

/// Highest rate at which the car's outline is logged, Hz (the trace's samples are thinned to
/// it; signals are logged at every sample).
pub const BODY_RATE_HZ: f64 = 100.0;

/// Rerun application id of the recordings.
pub const APPLICATION_ID: &str = "yawlab";

/// The car's body as a rectangle centred on the CG, for the outline in the 2D view.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct BodyOutline {
    /// Overall length, m (e.g. `params.geometry.body_length_m`).
    pub length_m: f64,
    /// Overall width, m (e.g. `params.geometry.body_width_m`).
    pub width_m: f64,
}

impl BodyOutline {
    /// The four corners in world (x, y), m, for the CG at (`x_m`, `y_m`) and heading
    /// `yaw_rad`: front left, front right, rear right, rear left.
    pub fn corners(&self, x_m: f64, y_m: f64, yaw_rad: f64) -> [(f64, f64); 4] {
        let (s, c) = yaw_rad.sin_cos();
        let (hl, hw) = (0.5 * self.length_m, 0.5 * self.width_m);
        [(hl, hw), (hl, -hw), (-hl, -hw), (-hl, hw)]
            .map(|(bx, by)| (x_m + c * bx - s * by, y_m + s * bx + c * by))
    }

    fn check(&self) -> Result<(), RecordError> {
        let ok = |v: f64| v.is_finite() && v > 0.0;
        if ok(self.length_m) && ok(self.width_m) {
            Ok(())
        } else {
            Err(RecordError::InvalidOutline {
                length_m: self.length_m,
                width_m: self.width_m,
            })
        }
    }
}

/// Why a recording could not be written.
#[derive(Debug, thiserror::Error)]
pub enum RecordError {
    /// This build has no Rerun SDK (the `rerun` feature of `yawlab-record` is off).
    #[error(
        "cannot write {path}: this build has no Rerun support (rebuild with the `rerun` \
         cargo feature of yawlab-record)"
    )]
    NoRerunSupport {
        /// The file that was asked for.
        path: PathBuf,
    },
    /// The body outline's dimensions are not finite and positive.
    #[error("invalid body outline: length {length_m} m, width {width_m} m (both must be > 0)")]
    InvalidOutline {
        /// Length, m.
        length_m: f64,
        /// Width, m.
        width_m: f64,
    },
    /// The trace lacks a channel the recording needs.
    #[error("the trace has no channel `{0}`")]
    MissingChannel(String),
    /// The Rerun SDK failed (creating the file, encoding or flushing).
    #[error("Rerun could not {action} {path}: {message}")]
    Rerun {
        /// What was being done, e.g. "create".
        action: &'static str,
        /// The file.
        path: PathBuf,
        /// The SDK's message.
        message: String,
    },
}

/// A time series: an entity under `signals/`, the trace channel it shows and the factor from
/// the channel's unit to the displayed one.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Signal {
    /// Entity path.
    pub path: &'static str,
    /// Trace channel (see `yawlab_sim::channel_names`).
    pub channel: &'static str,
    /// Displayed value = channel value * `scale`.
    pub scale: f64,
    /// Legend name in the plots.
    pub label: &'static str,
}

const DEG: f64 = 180.0 / std::f64::consts::PI;
const KMH: f64 = 3.6;

macro_rules! wheel_signals {
    ($w:literal, $W:literal) => {
        [
            Signal {
                path: concat!("signals/wheels/", $w, "/fz_n"),
                channel: concat!("fz_", $w, "_n"),
                scale: 1.0,
                label: concat!($W, " Fz"),
            },
            Signal {
                path: concat!("signals/wheels/", $w, "/fx_n"),
                channel: concat!("fx_", $w, "_n"),
                scale: 1.0,
                label: concat!($W, " Fx"),
            },
            Signal {
                path: concat!("signals/wheels/", $w, "/fy_n"),
                channel: concat!("fy_", $w, "_n"),
                scale: 1.0,
                label: concat!($W, " Fy"),
            },
            Signal {
                path: concat!("signals/wheels/", $w, "/kappa"),
                channel: concat!("kappa_", $w),
                scale: 1.0,
                label: concat!($W, " kappa"),
            },
            Signal {
                path: concat!("signals/wheels/", $w, "/alpha_deg"),
                channel: concat!("alpha_", $w, "_rad"),
                scale: DEG,
                label: concat!($W, " alpha"),
            },
            Signal {
                path: concat!("signals/wheels/", $w, "/drive_torque_nm"),
                channel: concat!("drive_torque_", $w, "_nm"),
                scale: 1.0,
                label: concat!($W, " drive torque"),
            },
            Signal {
                path: concat!("signals/wheels/", $w, "/brake_torque_nm"),
                channel: concat!("brake_torque_", $w, "_nm"),
                scale: 1.0,
                label: concat!($W, " brake torque"),
            },
            Signal {
                path: concat!("signals/wheels/", $w, "/drive_delta_nm"),
                channel: concat!("drive_delta_", $w, "_nm"),
                scale: 1.0,
                label: concat!($W, " drive-torque change"),
            },
            Signal {
                path: concat!("signals/wheels/", $w, "/brake_delta_nm"),
                channel: concat!("brake_delta_", $w, "_nm"),
                scale: 1.0,
                label: concat!($W, " brake-torque change"),
            },
        ]
    };
}

/// Signals of each wheel (one [`wheel_signals!`] row).
const WHEEL_SIGNAL_COUNT: usize = 9;

const VEHICLE_SIGNALS: [Signal; 11] = [
    Signal {
        path: "signals/steering/steering_wheel_angle_deg",
        channel: "steering_wheel_angle_rad",
        scale: DEG,
        label: "steering-wheel angle",
    },
    Signal {
        path: "signals/steering/road_wheel_angle_deg",
        channel: "road_wheel_angle_rad",
        scale: DEG,
        label: "road-wheel angle",
    },
    Signal {
        path: "signals/steering/steer_addition_deg",
        channel: "steer_addition_rad",
        scale: DEG,
        label: "controller steer addition",
    },
    Signal {
        path: "signals/speed/speed_kmh",
        channel: "speed_mps",
        scale: KMH,
        label: "speed",
    },
    Signal {
        path: "signals/yaw_rate/measured_degps",
        channel: "yaw_rate_radps",
        scale: DEG,
        label: "yaw rate",
    },
    Signal {
        path: "signals/yaw_rate/reference_degps",
        channel: "yaw_rate_reference_radps",
        scale: DEG,
        label: "yaw-rate reference",
    },
    Signal {
        path: "signals/yaw_rate/controller_reference_degps",
        channel: "controller_yaw_rate_reference_radps",
        scale: DEG,
        label: "controller's yaw-rate reference",
    },
    Signal {
        path: "signals/sideslip/true_deg",
        channel: "sideslip_rad",
        scale: DEG,
        label: "sideslip",
    },
    Signal {
        path: "signals/sideslip/estimate_deg",
        channel: "controller_sideslip_estimate_rad",
        scale: DEG,
        label: "controller's sideslip estimate",
    },
    Signal {
        path: "signals/lateral_acceleration_mps2",
        channel: "ay_mps2",
        scale: 1.0,
        label: "lateral acceleration",
    },
    Signal {
        path: "signals/lateral_error_m",
        channel: "lateral_error_m",
        scale: 1.0,
        label: "distance from the path",
    },
];

/// What the controller reported (`yawlab_sim::CONTROLLER_CHANNELS`); its per-wheel torque
/// changes are among the wheel signals. All zero for the passive car.
const CONTROLLER_SIGNALS: [Signal; 7] = [
    Signal {
        path: "signals/yaw_moment/requested_nm",
        channel: "yaw_moment_request_nm",
        scale: 1.0,
        label: "requested yaw moment",
    },
    Signal {
        path: "signals/yaw_moment/applied_nm",
        channel: "yaw_moment_applied_nm",
        scale: 1.0,
        label: "applied yaw moment",
    },
    Signal {
        path: "signals/controller/mu_estimate",
        channel: "controller_mu_estimate",
        scale: 1.0,
        label: "controller's friction estimate",
    },
    Signal {
        path: "signals/controller/deceleration_request_mps2",
        channel: "deceleration_request_mps2",
        scale: 1.0,
        label: "understeer deceleration asked",
    },
    Signal {
        path: "signals/controller/solver_status",
        channel: "solver_status",
        scale: 1.0,
        label: "solver status",
    },
    Signal {
        path: "signals/controller/solver_iterations",
        channel: "solver_iterations",
        scale: 1.0,
        label: "solver iterations",
    },
    Signal {
        path: "signals/controller/solver_time_ms",
        channel: "solver_time_s",
        scale: 1000.0,
        label: "solver time",
    },
];

const WHEEL_SIGNALS: [[Signal; WHEEL_SIGNAL_COUNT]; 4] = [
    wheel_signals!("fl", "FL"),
    wheel_signals!("fr", "FR"),
    wheel_signals!("rl", "RL"),
    wheel_signals!("rr", "RR"),
];

/// Every time series of a recording, in the order of [`ENTITY_PATHS`].
pub fn signals() -> impl Iterator<Item = &'static Signal> {
    VEHICLE_SIGNALS
        .iter()
        .chain(CONTROLLER_SIGNALS.iter())
        .chain(WHEEL_SIGNALS.iter().flatten())
}

macro_rules! wheel_entities {
    ($w:literal, $W:literal) => {
        [
            (
                concat!("signals/wheels/", $w, "/fz_n"),
                concat!("Scalars: ", $W, " normal load, N (", "fz_", $w, "_n)"),
            ),
            (
                concat!("signals/wheels/", $w, "/fx_n"),
                concat!(
                    "Scalars: ",
                    $W,
                    " longitudinal tire force, N (",
                    "fx_",
                    $w,
                    "_n)"
                ),
            ),
            (
                concat!("signals/wheels/", $w, "/fy_n"),
                concat!(
                    "Scalars: ",
                    $W,
                    " lateral tire force, N (",
                    "fy_",
                    $w,
                    "_n)"
                ),
            ),
            (
                concat!("signals/wheels/", $w, "/kappa"),
                concat!(
                    "Scalars: ",
                    $W,
                    " longitudinal slip, - (",
                    "kappa_",
                    $w,
                    ")"
                ),
            ),
            (
                concat!("signals/wheels/", $w, "/alpha_deg"),
                concat!("Scalars: ", $W, " slip angle, deg (", "alpha_", $w, "_rad)"),
            ),
            (
                concat!("signals/wheels/", $w, "/drive_torque_nm"),
                concat!(
                    "Scalars: ",
                    $W,
                    " drive torque acting at the wheel, N*m (",
                    "drive_torque_",
                    $w,
                    "_nm)"
                ),
            ),
            (
                concat!("signals/wheels/", $w, "/brake_torque_nm"),
                concat!(
                    "Scalars: ",
                    $W,
                    " brake torque acting at the wheel, N*m (",
                    "brake_torque_",
                    $w,
                    "_nm)"
                ),
            ),
            (
                concat!("signals/wheels/", $w, "/drive_delta_nm"),
                concat!(
                    "Scalars: ",
                    $W,
                    " drive-torque change the controller commands, N*m (",
                    "drive_delta_",
                    $w,
                    "_nm)"
                ),
            ),
            (
                concat!("signals/wheels/", $w, "/brake_delta_nm"),
                concat!(
                    "Scalars: ",
                    $W,
                    " brake-torque change the controller commands, N*m (",
                    "brake_delta_",
                    $w,
                    "_nm)"
                ),
            ),
        ]
    };
}

const WORLD_ENTITIES: [(&str, &str); 5] = [
    (
        "world/course/cones",
        "Points2D, static: the course's cones at (x, -y), m (only when the course has cones)",
    ),
    (
        "world/course/boundaries",
        "LineStrips2D, static: the lane boundary lines (only when the course has some)",
    ),
    (
        "world/course/path",
        "LineStrips2D, static: the reference path the driver follows (only when there is one)",
    ),
    (
        "world/car/trajectory",
        "LineStrips2D, static: the CG's whole path over the run, thinned to at most 100 Hz",
    ),
    (
        "world/car/body",
        "LineStrips2D on `time` (at most 100 Hz): the body outline (rectangle of the body's \
         length and width centred on the CG, at the heading) and a line from the CG to the \
         front",
    ),
];

const VEHICLE_ENTITIES: [(&str, &str); VEHICLE_SIGNALS.len()] = [
    (
        "signals/steering/steering_wheel_angle_deg",
        "Scalars: the driver's steering-wheel angle, deg (steering_wheel_angle_rad)",
    ),
    (
        "signals/steering/road_wheel_angle_deg",
        "Scalars: mean front road-wheel angle with the controller's addition, deg \
         (road_wheel_angle_rad)",
    ),
    (
        "signals/steering/steer_addition_deg",
        "Scalars: road-wheel angle the controller adds, deg (steer_addition_rad)",
    ),
    (
        "signals/speed/speed_kmh",
        "Scalars: speed over the ground, km/h (speed_mps)",
    ),
    (
        "signals/yaw_rate/measured_degps",
        "Scalars: yaw rate, deg/s (yaw_rate_radps)",
    ),
    (
        "signals/yaw_rate/reference_degps",
        "Scalars: the single-track model's yaw-rate reference, deg/s (yaw_rate_reference_radps)",
    ),
    (
        "signals/yaw_rate/controller_reference_degps",
        "Scalars: the yaw-rate reference the controller used, deg/s \
         (controller_yaw_rate_reference_radps; 0 for the passive car)",
    ),
    (
        "signals/sideslip/true_deg",
        "Scalars: sideslip angle at the CG, deg (sideslip_rad)",
    ),
    (
        "signals/sideslip/estimate_deg",
        "Scalars: the sideslip the controller used (its estimate, or the true one with ideal \
         sensors), deg (controller_sideslip_estimate_rad; 0 for the passive car)",
    ),
    (
        "signals/lateral_acceleration_mps2",
        "Scalars: lateral acceleration at the CG, body frame, m/s^2 (ay_mps2)",
    ),
    (
        "signals/lateral_error_m",
        "Scalars: distance from the maneuver's path, m, positive left (lateral_error_m)",
    ),
];

const CONTROLLER_ENTITIES: [(&str, &str); CONTROLLER_SIGNALS.len()] = [
    (
        "signals/yaw_moment/requested_nm",
        "Scalars: yaw moment the control law asked for, N*m, positive left \
         (yaw_moment_request_nm)",
    ),
    (
        "signals/yaw_moment/applied_nm",
        "Scalars: yaw moment of the per-wheel commands applied, about the CG, N*m \
         (yaw_moment_applied_nm)",
    ),
    (
        "signals/controller/mu_estimate",
        "Scalars: road friction the controller assumed, - (controller_mu_estimate)",
    ),
    (
        "signals/controller/deceleration_request_mps2",
        "Scalars: deceleration the controller's understeer intervention asked for, m/s^2 \
         (deceleration_request_mps2)",
    ),
    (
        "signals/controller/solver_status",
        "Scalars: solver status: 0 no solver, 1 solved, 2 almost solved, 3 not solved \
         (fallback applied) (solver_status)",
    ),
    (
        "signals/controller/solver_iterations",
        "Scalars: solver iterations of the controller's last call (solver_iterations)",
    ),
    (
        "signals/controller/solver_time_ms",
        "Scalars: solver time of the controller's last call, ms, wall clock (solver_time_s)",
    ),
];

const ENTITY_COUNT: usize = WORLD_ENTITIES.len()
    + VEHICLE_ENTITIES.len()
    + CONTROLLER_ENTITIES.len()
    + 4 * WHEEL_SIGNAL_COUNT;

const fn entity_table() -> [(&'static str, &'static str); ENTITY_COUNT] {
    let wheels: [[(&str, &str); WHEEL_SIGNAL_COUNT]; 4] = [
        wheel_entities!("fl", "FL"),
        wheel_entities!("fr", "FR"),
        wheel_entities!("rl", "RL"),
        wheel_entities!("rr", "RR"),
    ];
    let mut out = [("", ""); ENTITY_COUNT];
    let mut k = 0;
    let mut i = 0;
    while i < WORLD_ENTITIES.len() {
        out[k] = WORLD_ENTITIES[i];
        k += 1;
        i += 1;
    }
    i = 0;
    while i < VEHICLE_ENTITIES.len() {
        out[k] = VEHICLE_ENTITIES[i];
        k += 1;
        i += 1;
    }
    i = 0;
    while i < CONTROLLER_ENTITIES.len() {
        out[k] = CONTROLLER_ENTITIES[i];
        k += 1;
        i += 1;
    }
    let mut w = 0;
    while w < 4 {
        i = 0;
        while i < WHEEL_SIGNAL_COUNT {
            out[k] = wheels[w][i];
            k += 1;
            i += 1;
        }
        w += 1;
    }
    out
}

const ENTITY_TABLE: [(&str, &str); ENTITY_COUNT] = entity_table();

/// Every entity path a recording can hold, with what it holds (archetype, static or on the
/// `time` timeline, unit and source channel). The course entities appear only when the
/// course has them; all others are always written for a non-empty trace.
pub const ENTITY_PATHS: &[(&str, &str)] = &ENTITY_TABLE;

/// Write a run as a Rerun recording at `path` (conventionally `*.rrd`), replacing the file.
///
/// `recording_name` names the recording in the viewer (e.g. the maneuver and controller).
/// Returns once the file is complete. Without the `rerun` feature it returns
/// [`RecordError::NoRerunSupport`] and writes nothing (after checking `body` and `trace`).
pub fn write_rrd(
    path: &Path,
    recording_name: &str,
    trace: &Trace,
    course: &Course,
    body: BodyOutline,
) -> Result<(), RecordError> {
    body.check()?;
    for name in ["x_m", "y_m", "yaw_rad"]
        .into_iter()
        .chain(signals().map(|s| s.channel))
    {
        if trace.column(name).is_none() {
            return Err(RecordError::MissingChannel(name.to_string()));
        }
    }
    #[cfg(feature = "rerun")]
    {
        rrd::write(path, recording_name, trace, course, body)
    }
    #[cfg(not(feature = "rerun"))]
    {
        let _ = (recording_name, course);
        Err(RecordError::NoRerunSupport {
            path: path.to_path_buf(),
        })
    }
}

/// Indices of the samples to draw at no more than `rate_hz`: the first, then each one at
/// least `1 / rate_hz` after the last kept, and always the last.
#[cfg_attr(not(feature = "rerun"), allow(dead_code))]
pub(crate) fn thin(time_s: &[f64], rate_hz: f64) -> Vec<usize> {
    let mut kept = Vec::new();
    let period = 1.0 / rate_hz;
    let mut last = f64::NEG_INFINITY;
    for (i, &t) in time_s.iter().enumerate() {
        // A small tolerance keeps exactly periodic samples (t = k / rate) from being skipped
        // by rounding.
        if t - last >= period * (1.0 - 1e-9) {
            kept.push(i);
            last = t;
        }
    }
    if let (Some(&k), Some(end)) = (kept.last(), time_s.len().checked_sub(1)) {
        if k != end {
            kept.push(end);
        }
    }
    kept
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn entity_table_lists_every_signal_once_and_in_order() {
        let world: Vec<&str> = WORLD_ENTITIES.iter().map(|e| e.0).collect();
        let listed: Vec<&str> = ENTITY_PATHS.iter().map(|e| e.0).collect();
        let expected: Vec<&str> = world
            .iter()
            .copied()
            .chain(signals().map(|s| s.path))
            .collect();
        assert_eq!(listed, expected);
        let mut unique = listed.clone();
        unique.sort();
        unique.dedup();
        assert_eq!(unique.len(), listed.len());
        for (path, what) in ENTITY_PATHS {
            assert!(!what.is_empty(), "{path}");
        }
    }

    #[test]
    fn signals_read_existing_channels_and_name_their_unit() {
        let names = yawlab_sim::channel_names();
        for s in signals() {
            assert!(names.iter().any(|n| n == s.channel), "{}", s.channel);
            let (path, what) = ENTITY_PATHS.iter().find(|e| e.0 == s.path).unwrap();
            assert!(what.contains(s.channel), "{path}: {what}");
        }
    }

    #[test]
    fn corners_follow_the_heading() {
        let body = BodyOutline {
            length_m: 4.0,
            width_m: 2.0,
        };
        let c = body.corners(10.0, 5.0, std::f64::consts::FRAC_PI_2);
        // Heading +y: the front is at y = 7, the front-left corner at x = 9.
        let expect = [(9.0, 7.0), (11.0, 7.0), (11.0, 3.0), (9.0, 3.0)];
        for (a, b) in c.iter().zip(expect) {
            assert!(
                (a.0 - b.0).abs() < 1e-12 && (a.1 - b.1).abs() < 1e-12,
                "{c:?}"
            );
        }
    }

    #[test]
    fn thin_keeps_first_last_and_the_rate() {
        let t: Vec<f64> = (0..=1000).map(|i| i as f64 * 1e-3).collect();
        let k = thin(&t, 100.0);
        assert_eq!(k.len(), 101);
        assert_eq!(k[0], 0);
        assert_eq!(k[1], 10);
        assert_eq!(*k.last().unwrap(), 1000);
        let t: Vec<f64> = (0..=1005).map(|i| i as f64 * 1e-3).collect();
        assert_eq!(*thin(&t, 100.0).last().unwrap(), 1005);
        assert!(thin(&[], 100.0).is_empty());
        assert_eq!(thin(&[0.0], 100.0), vec![0]);
    }

    #[test]
    fn invalid_outline_is_rejected() {
        let body = BodyOutline {
            length_m: 0.0,
            width_m: 1.8,
        };
        assert!(matches!(
            body.check(),
            Err(RecordError::InvalidOutline { .. })
        ));
    }
}
