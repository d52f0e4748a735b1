//! yawlab's controller benchmarks, and the run summary they share with the `maneuver`
//! command.
//!
//! - [`summary`]: the [`summary::Summary`] of one run (what the `maneuver` command writes as
//!   `summary.json` and prints as a table), and [`summary::run_full`], a run with its
//!   maneuver's whole procedure.
//! - [`grid`]: what a benchmark runs, controllers x maneuvers x vehicles x roads x speeds.
//! - [`variation`]: a sampled grid's Monte Carlo draws (sensor seeds, model mismatch, plant
//!   variation).
//! - [`runner`]: the grid's cells run in parallel, each a [`runner::RunRecord`] (an error
//!   or a panic is a record too).
//! - [`plot_data`]: what a run's report section plots, kept from its trace.
//! - [`results`]: `results.json`, versioned, read back for baselines.
//! - [`baseline`]: what changed against an earlier benchmark, regressions first.
//! - [`harm`]: do no harm, each controlled run against the passive car's.
//! - [`stats`]: a sampled grid's statistics per cell (pass rate with its Wilson interval,
//!   median and worst criteria, the worst and the median sample).
//! - [`matrix`]: verdicts, the summary matrix and the ranking, for the reports.
//! - [`markdown`]: the Markdown report, `report.md`.
//! - [`html`]: the page, `index.html`, with [`svg`] plots.
//! - [`report`]: the report folder, all of the above written at once.
//! - [`sweep`]: the random robustness sweep, whole scenarios drawn at random.
#![warn(missing_docs)]

pub mod baseline;
pub mod grid;
pub mod harm;
pub mod html;
pub mod markdown;
pub mod matrix;
pub mod plot_data;
pub mod report;
pub mod results;
pub mod runner;
pub mod stats;
pub mod summary;
pub mod svg;
pub mod sweep;
pub mod variation;
