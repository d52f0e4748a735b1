//! yawlab's plant as a Functional Mock-up Unit: FMI 2.0 and FMI 3.0 co-simulation from one
//! binary, for Simulink, OpenModelica, FMPy and every other FMI importer.
//!
//! - [`variables`]: the FMU's parameters (road friction, split line, grade, initial speed
//!   and pose), inputs (steering-wheel angle, steer addition, per-wheel drive and brake
//!   torque commands) and outputs (the motion, the signals a controller's sensors read, the
//!   tire forces), named as the trace's channels.
//! - [`plant`]: the model in safe Rust: a communication step is a whole number of the
//!   plant's 1 ms steps, the inputs held; the state can be saved, restored and serialized.
//! - [`description`]: `modelDescription.xml` for either version.
//! - [`fmi2`], [`fmi3`]: the C functions, every one guarded ([`instance::guard`]): a bad
//!   call is an FMI error status with the reason logged through the importer's logger, and a
//!   panic never unwinds into the importing process.
//! - [`export`]: the `.fmu` archive (the `fmu export` command).
#![warn(missing_docs)]

pub mod controller_model;
pub mod description;
pub mod export;
pub mod fmi2;
pub mod fmi3;
mod fmu_state;
pub mod instance;
pub mod model;
pub mod plant;
pub mod variables;

pub use description::FmiVersion;
pub use export::{export, ExportOptions, Exported};
