//! yawlab's closed-loop harness.
//!
//! - [`Controller`]: the stability-controller interface ([`Sensors`] in,
//!   [`ActuatorCommand`] out, at its own rate); [`Passive`] is the car without one.
//! - [`Driver`]s: [`PathFollower`] (pure pursuit with a speed-dependent look-ahead and a PI
//!   speed controller) and [`OpenLoop`] steering-wheel profiles.
//! - [`Maneuver`]: the driver's inputs, road, start, course, duration and the maneuver's
//!   own metrics ([`Report`]).
//! - [`SensorModel`]: what the controller measures: production sensors (noise, offsets,
//!   drift, quantisation, delay, body-frame accelerations, the speed estimated from the
//!   wheels; seeded) or ideal ones (with the true sideslip).
//! - [`Episode`]: the closed loop in progress, advanced one control period at a time with a
//!   command from outside (an environment's agent); records a [`Trace`] of every channel and
//!   stops early on a spin or when the maneuver says the car left the course.
//! - [`run`]: a whole run with a [`Controller`], a loop over an [`Episode`]; deterministic.
#![warn(missing_docs)]

mod controller;
mod driver;
mod episode;
mod maneuver;
pub mod pacing;
mod path;
pub mod reference_speed;
mod runner;
pub mod sensors;
pub mod signal;
mod trace;

pub use controller::{
    ActuatorCommand, Controller, ControllerTelemetry, DriverRequest, Passive, Sensors,
};
pub use driver::{Driver, Longitudinal, OpenLoop, PathFollower, SpeedController};
pub use episode::{Episode, ManeuverRef, Observation};
pub use maneuver::{Cone, Course, Ending, Maneuver, Metric, Report, SampleContext, Start};
pub use pacing::PacingReport;
pub use path::{Path, PathHint, Projection, LOCAL_SEARCH_RADIUS_M, LOCAL_SEARCH_SLACK};
pub use runner::{run, ControllerTiming, RunResult, RunSettings};
pub use sensors::{SensorModel, SensorSpec};
pub use trace::{
    channel_names, SampleExtras, Trace, CONTROLLER_CHANNELS, VEHICLE_CHANNELS, WHEEL_CHANNELS,
};
