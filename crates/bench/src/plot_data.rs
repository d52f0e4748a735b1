//! What a run's report section plots, kept from its trace: a few channels at most
//! [`MAX_POINTS`] samples (every n-th sample of the trace), the course, the car's size.

use yawlab_maneuvers::pulse_steer::FrequencyPoint;
use yawlab_sim::{Course, Trace};
use yawlab_vehicle::Vehicle;

/// Most samples kept per channel.
pub const MAX_POINTS: usize = 250;

/// The plotted signals of one run (SI units, as in the trace).
#[derive(Clone, Debug, Default, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Plot {
    /// Time, s.
    pub time_s: Vec<f64>,
    /// CG position, world m.
    pub x_m: Vec<f64>,
    /// CG position, world m.
    pub y_m: Vec<f64>,
    /// Heading, rad.
    pub yaw_rad: Vec<f64>,
    /// Yaw rate, rad/s.
    pub yaw_rate_radps: Vec<f64>,
    /// The single-track yaw-rate reference, rad/s.
    pub yaw_rate_reference_radps: Vec<f64>,
    /// Sideslip at the CG, rad.
    pub sideslip_rad: Vec<f64>,
    /// The friction under the car, for the sideslip bound.
    pub mu: Vec<f64>,
    /// Steering-wheel angle, rad.
    pub steering_wheel_angle_rad: Vec<f64>,
    /// Per wheel (FL, FR, RL, RR): drive minus brake torque, N*m.
    pub wheel_torque_nm: [Vec<f64>; 4],
    /// Per wheel: friction use, |(Fx, Fy)| / (mu Fz).
    pub friction_use: [Vec<f64>; 4],
    /// The course (cones, lane edges, path).
    pub course: Course,
    /// Body length and width, m.
    pub body_m: (f64, f64),
    /// The pulse steer's measured frequency response (empty for other maneuvers).
    pub frequency_response: Vec<FrequencyPoint>,
}

const WHEELS: [&str; 4] = ["fl", "fr", "rl", "rr"];

impl Plot {
    /// The plotted signals of `trace` (of a run on `course` with `vehicle`).
    pub fn of(trace: &Trace, course: &Course, vehicle: &Vehicle) -> Self {
        let n = trace.len();
        let stride = n.div_ceil(MAX_POINTS).max(1);
        let pick = |name: &str| -> Vec<f64> {
            trace
                .column(name)
                .map(|c| c.iter().step_by(stride).copied().collect())
                .unwrap_or_default()
        };
        let wheel = |w: &str, name: &str| trace.column(&name.replace("{w}", w));
        let wheel_torque_nm = WHEELS.map(|w| {
            match (
                wheel(w, "drive_torque_{w}_nm"),
                wheel(w, "brake_torque_{w}_nm"),
            ) {
                (Some(d), Some(b)) => d
                    .iter()
                    .zip(b)
                    .step_by(stride)
                    .map(|(d, b)| d - b)
                    .collect(),
                _ => Vec::new(),
            }
        });
        let friction_use = WHEELS.map(|w| {
            match (
                wheel(w, "fx_{w}_n"),
                wheel(w, "fy_{w}_n"),
                wheel(w, "fz_{w}_n"),
                wheel(w, "mu_{w}"),
            ) {
                (Some(fx), Some(fy), Some(fz), Some(mu)) => (0..n)
                    .step_by(stride)
                    .map(|i| {
                        let capacity = mu[i] * fz[i];
                        if capacity > 1.0 {
                            fx[i].hypot(fy[i]) / capacity
                        } else {
                            0.0
                        }
                    })
                    .collect(),
                _ => Vec::new(),
            }
        });
        let g = &vehicle.params().geometry;
        Self {
            time_s: pick("time_s"),
            x_m: pick("x_m"),
            y_m: pick("y_m"),
            yaw_rad: pick("yaw_rad"),
            yaw_rate_radps: pick("yaw_rate_radps"),
            yaw_rate_reference_radps: pick("yaw_rate_reference_radps"),
            sideslip_rad: pick("sideslip_rad"),
            mu: wheel("fl", "mu_{w}")
                .map(|c| c.iter().step_by(stride).copied().collect())
                .unwrap_or_default(),
            steering_wheel_angle_rad: pick("steering_wheel_angle_rad"),
            wheel_torque_nm,
            friction_use,
            course: course.clone(),
            body_m: (g.body_length_m, g.body_width_m),
            frequency_response: Vec::new(),
        }
    }
}
