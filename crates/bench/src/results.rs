//! `results.json`: every run of a benchmark with every metric, in a stable schema with a
//! version ([`SCHEMA_VERSION`]); read back for `--baseline`.

use std::path::Path;

use serde::{Deserialize, Serialize};

use crate::grid::Grid;
use crate::runner::RunRecord;

/// The schema's version: raised when a field changes meaning or goes away. 2: sampled
/// grids (the grid's `samples`, `seed` and `variation`, each cell's `draw`, run ids with
/// `/s<i>`); a version 1 file reads as a nominal grid.
pub const SCHEMA_VERSION: u32 = 2;

/// The oldest schema version this yawlab reads.
pub const OLDEST_SCHEMA_VERSION: u32 = 1;

/// A benchmark's results.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Results {
    /// [`SCHEMA_VERSION`] of the writer.
    pub schema_version: u32,
    /// Version of yawlab that ran it.
    pub yawlab_version: String,
    /// The grid.
    pub grid: Grid,
    /// Wall-clock time of the whole grid, s (timing: differs from run to run).
    pub wall_s: f64,
    /// Threads it ran on (timing).
    pub jobs: usize,
    /// The runs, in the grid's order.
    pub runs: Vec<RunRecord>,
}

/// Why results cannot be read.
#[derive(Debug, thiserror::Error)]
pub enum ResultsError {
    /// The file cannot be read.
    #[error("{path}: cannot read: {source}")]
    Read {
        /// The file.
        path: String,
        /// The cause.
        source: std::io::Error,
    },
    /// The file is not a results file of this schema.
    #[error("{path}: not a yawlab results file: {message}")]
    Parse {
        /// The file.
        path: String,
        /// What is wrong (line and column).
        message: String,
    },
    /// Another schema version.
    #[error(
        "{path}: schema version {found}, this yawlab reads versions {OLDEST_SCHEMA_VERSION} to {SCHEMA_VERSION}"
    )]
    Version {
        /// The file.
        path: String,
        /// Its version.
        found: u32,
    },
}

impl Results {
    /// The results of `runs` on `grid`.
    pub fn new(grid: Grid, runs: Vec<RunRecord>, wall_s: f64, jobs: usize) -> Self {
        Self {
            schema_version: SCHEMA_VERSION,
            yawlab_version: env!("CARGO_PKG_VERSION").to_string(),
            grid,
            wall_s,
            jobs,
            runs,
        }
    }

    /// As pretty JSON.
    pub fn to_json(&self) -> String {
        serde_json::to_string_pretty(self).expect("results serialise")
    }

    /// Read a results file, checking its schema version.
    pub fn read(path: &Path) -> Result<Self, ResultsError> {
        let name = path.display().to_string();
        let text = std::fs::read_to_string(path).map_err(|source| ResultsError::Read {
            path: name.clone(),
            source,
        })?;
        let value: serde_json::Value =
            serde_json::from_str(&text).map_err(|e| ResultsError::Parse {
                path: name.clone(),
                message: e.to_string(),
            })?;
        let found = value
            .get("schema_version")
            .and_then(|v| v.as_u64())
            .ok_or_else(|| ResultsError::Parse {
                path: name.clone(),
                message: "no schema_version".into(),
            })? as u32;
        if !(OLDEST_SCHEMA_VERSION..=SCHEMA_VERSION).contains(&found) {
            return Err(ResultsError::Version { path: name, found });
        }
        serde_json::from_value(value).map_err(|e| ResultsError::Parse {
            path: name,
            message: e.to_string(),
        })
    }

    /// The same results with every wall-clock figure zeroed (whole-grid time, threads, each
    /// run's wall time, real-time factor, controller call times and solver times), for
    /// comparing two runs of a grid.
    pub fn without_timing(&self) -> Self {
        let mut r = self.clone();
        r.wall_s = 0.0;
        r.jobs = 0;
        for run in &mut r.runs {
            if let crate::runner::Outcome::Ran { summary } = &mut run.outcome {
                summary.timing.wall_s = 0.0;
                summary.timing.realtime_factor = None;
                summary.timing.controller = Default::default();
                for m in summary
                    .controller
                    .statistics
                    .iter_mut()
                    .chain(summary.metrics.iter_mut())
                {
                    if is_timing(&m.name, &m.unit) {
                        m.value = 0.0;
                    }
                }
            }
        }
        r
    }
}

/// Whether a metric is a wall-clock figure (a time per call, a solver time, a count of
/// solves that overran their period), by its name.
pub fn is_timing(name: &str, _unit: &str) -> bool {
    let name = name.to_ascii_lowercase();
    [
        "solve time",
        "solver time",
        "per call",
        "call time",
        "longer than the control period",
    ]
    .iter()
    .any(|w| name.contains(w))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::runner::{Outcome, RunRecord};

    #[test]
    fn version_1_files_still_read_and_unknown_versions_do_not() {
        let grid = Grid::quick();
        let cell = grid.cells()[0].clone();
        let results = Results::new(
            grid,
            vec![RunRecord {
                id: cell.id(),
                cell,
                outcome: Outcome::Error {
                    message: "x".into(),
                },
                plot: None,
            }],
            1.0,
            1,
        );
        let mut v: serde_json::Value = serde_json::from_str(&results.to_json()).unwrap();
        // What a version 1 writer wrote: no samples, seed, variation or draws.
        v["schema_version"] = 1.into();
        let g = v["grid"].as_object_mut().unwrap();
        g.remove("seed");
        g.remove("variation");
        let dir = std::env::temp_dir().join(format!("yawlab-results-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let path = dir.join("results.json");
        std::fs::write(&path, v.to_string()).unwrap();
        let read = Results::read(&path).unwrap();
        assert_eq!(read.schema_version, 1);
        assert_eq!(read.grid.samples, None);
        assert_eq!(read.runs, results.runs);
        v["schema_version"] = 3.into();
        std::fs::write(&path, v.to_string()).unwrap();
        let e = Results::read(&path).unwrap_err().to_string();
        assert!(
            e.contains("schema version 3") && e.contains("1 to 2"),
            "{e}"
        );
        std::fs::remove_dir_all(&dir).ok();
    }
}
