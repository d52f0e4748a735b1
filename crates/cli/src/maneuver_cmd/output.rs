//! The files a run writes into its output folder, each by its own [`OutputWriter`].
//!
//! [`writers`] gives the list, in writing order: `trace.csv`, then `summary.json` last (so
//! a folder with a summary has all the other files of its run). A new output, such as the
//! rerun recording (`recording.rrd`, to come behind a cargo feature), is one more
//! [`OutputWriter`] pushed into that list before the summary; the summary lists what the
//! writers wrote, so nothing else needs to change.

use std::fs::File;
use std::io::{BufWriter, Write};
use std::path::Path;

use anyhow::Context;
use yawlab_sim::{Maneuver, RunResult};
use yawlab_vehicle::Vehicle;

use yawlab_bench::summary::Summary;

/// What a writer can draw on: the run and what it was run with.
pub struct Run<'a> {
    /// The maneuver (its course: cones, boundaries, path).
    pub maneuver: &'a dyn Maneuver,
    /// The vehicle (its geometry).
    pub vehicle: &'a Vehicle,
    /// Trace, report, ending and timing.
    pub result: &'a RunResult,
}

/// One file of the output folder.
pub trait OutputWriter {
    /// File name inside the folder.
    fn file_name(&self) -> &'static str;

    /// What the file will hold, in a few words, for the summary.
    fn contents(&self, run: &Run) -> String;

    /// Write the file at `path`. Errors name the file.
    fn write(&self, run: &Run, summary: &Summary, path: &Path) -> anyhow::Result<()>;
}

/// The writers, in writing order (the JSON summary last).
pub fn writers() -> Vec<Box<dyn OutputWriter>> {
    let mut list: Vec<Box<dyn OutputWriter>> = vec![Box::new(TraceCsv)];
    if cfg!(feature = "rerun") {
        list.push(Box::new(RecordingRrd));
    }
    list.push(Box::new(SummaryJson));
    list
}

/// `recording.rrd`: the Rerun recording (course, trajectory, outline, signals), written
/// when the binary is built with the `rerun` feature (the default).
pub struct RecordingRrd;

impl OutputWriter for RecordingRrd {
    fn file_name(&self) -> &'static str {
        "recording.rrd"
    }

    fn contents(&self, _run: &Run) -> String {
        format!(
            "Rerun {} recording: open with `rerun recording.rrd`",
            yawlab_record::RERUN_VERSION
        )
    }

    fn write(&self, run: &Run, _summary: &Summary, path: &Path) -> anyhow::Result<()> {
        let g = &run.vehicle.params().geometry;
        yawlab_record::write_rrd(
            path,
            run.maneuver.name(),
            &run.result.trace,
            &run.maneuver.course(),
            yawlab_record::BodyOutline {
                length_m: g.body_length_m,
                width_m: g.body_width_m,
            },
        )?;
        Ok(())
    }
}

/// Write every file into `folder` (which exists), in order; stops at the first error.
pub fn write_all(
    writers: &[Box<dyn OutputWriter>],
    run: &Run,
    summary: &Summary,
    folder: &Path,
) -> anyhow::Result<()> {
    for w in writers {
        w.write(run, summary, &folder.join(w.file_name()))?;
    }
    Ok(())
}

/// Create a file for writing, buffered; the error names it.
fn create(path: &Path) -> anyhow::Result<BufWriter<File>> {
    let file = File::create(path)
        .with_context(|| format!("{}: cannot create the file", path.display()))?;
    Ok(BufWriter::new(file))
}

/// `trace.csv`: every channel at every recorded sample.
pub struct TraceCsv;

impl OutputWriter for TraceCsv {
    fn file_name(&self) -> &'static str {
        "trace.csv"
    }

    fn contents(&self, run: &Run) -> String {
        let trace = &run.result.trace;
        format!("{} samples x {} channels", trace.len(), trace.names().len())
    }

    fn write(&self, run: &Run, _summary: &Summary, path: &Path) -> anyhow::Result<()> {
        let mut out = create(path)?;
        run.result
            .trace
            .write_csv(&mut out)
            .and_then(|()| out.flush().map_err(csv::Error::from))
            .with_context(|| format!("{}: cannot write the trace", path.display()))
    }
}

/// `summary.json`: the [`Summary`].
pub struct SummaryJson;

impl OutputWriter for SummaryJson {
    fn file_name(&self) -> &'static str {
        "summary.json"
    }

    fn contents(&self, _run: &Run) -> String {
        "options, metrics, verdict, ending, timing, files".to_string()
    }

    fn write(&self, _run: &Run, summary: &Summary, path: &Path) -> anyhow::Result<()> {
        let mut out = create(path)?;
        serde_json::to_writer_pretty(&mut out, summary)
            .map_err(anyhow::Error::from)
            .and_then(|()| {
                writeln!(out)?;
                out.flush()?;
                Ok(())
            })
            .with_context(|| format!("{}: cannot write the summary", path.display()))
    }
}
