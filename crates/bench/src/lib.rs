//! yawlab's controller benchmarks, and the run summary they share with the `maneuver`
//! command.
//!
//! - [`summary`]: the [`summary::Summary`] of one run (what the `maneuver` command writes as
//!   `summary.json` and prints as a table), and [`summary::run_full`], a run with its
//!   maneuver's whole procedure.
//! - [`grid`]: what a benchmark runs, controllers x maneuvers x vehicles x roads x speeds.
#![warn(missing_docs)]

pub mod grid;
pub mod summary;
