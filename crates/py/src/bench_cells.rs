//! A benchmark grid one chunk of cells at a time, for an executor outside this process
//! (Ray, `yawlab.bench(..., executor="ray")`): the plan (the grid as JSON), a chunk of cells
//! run with the GIL released (their records as JSON), error records for a chunk whose task
//! failed, the cells of the second pass, and the report from all the records. The cells go
//! through the same runner functions as a local grid ([`run_pass`], [`plotted_again`]), so
//! the records, and `results.json` apart from timing, are the same.

use std::collections::BTreeMap;
use std::path::PathBuf;
use std::sync::Arc;

use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;
use pyo3::types::PyDict;
use serde::{Deserialize, Serialize};
use yawlab_bench::grid::Grid;
use yawlab_bench::plot_data::Plot;
use yawlab_bench::results::Results;
use yawlab_bench::runner::{
    load_vehicles, plotted_again, registry_controller, run_pass, Outcome, RunRecord,
};

use crate::errors::YawlabError;

/// One cell's output of a chunk.
#[derive(Serialize, Deserialize)]
struct CellOutput {
    index: usize,
    record: RunRecord,
    plot: Option<Plot>,
}

fn parse_grid(grid: &str) -> PyResult<Grid> {
    let g: Grid = serde_json::from_str(grid)
        .map_err(|e| PyValueError::new_err(format!("not a grid plan: {e}")))?;
    g.check()
        .map_err(|e| PyValueError::new_err(e.to_string()))?;
    Ok(g)
}

fn check_indices(indices: &[usize], n: usize) -> PyResult<()> {
    match indices.iter().find(|i| **i >= n) {
        Some(i) => Err(PyValueError::new_err(format!(
            "cell {i} is not in the grid (it has {n})"
        ))),
        None => Ok(()),
    }
}

fn to_json(outputs: &[CellOutput]) -> String {
    serde_json::to_string(outputs).expect("records serialise")
}

/// The grid `bench` would run with these arguments, as JSON, and its number of cells.
/// Registry controllers only: a Python policy runs in this process.
#[pyfunction]
#[pyo3(signature = (controllers, *, maneuvers = None, vehicles = None, roads = None,
    speeds = None, quick = false, samples = None, seed = 0))]
#[allow(clippy::too_many_arguments)]
pub(crate) fn bench_plan(
    controllers: &Bound<'_, PyDict>,
    maneuvers: Option<Vec<String>>,
    vehicles: Option<Vec<String>>,
    roads: Option<Vec<String>>,
    speeds: Option<Vec<String>>,
    quick: bool,
    samples: Option<i64>,
    seed: u64,
) -> PyResult<(String, usize)> {
    let (grid, policies) = crate::bench::grid_of(
        controllers,
        maneuvers,
        vehicles,
        roads,
        speeds,
        quick,
        samples,
        seed,
    )?;
    if let Some(label) = policies.keys().next() {
        return Err(PyValueError::new_err(format!(
            "controllers[{label:?}] is a Python policy: it runs in this process, so \
             executor='ray' takes registry controllers only (run policies with the local \
             executor)"
        )));
    }
    let n = grid.cells().len();
    Ok((serde_json::to_string(&grid).expect("a grid serialises"), n))
}

/// Run cells `indices` of the plan `grid` (one after the other, the GIL released), their
/// traces into `out` (None: nowhere); `first_pass` as the local runner's. Returns their
/// records as JSON.
#[pyfunction]
#[pyo3(signature = (grid, indices, out, first_pass))]
pub(crate) fn bench_run_cells(
    py: Python<'_>,
    grid: &str,
    indices: Vec<usize>,
    out: Option<String>,
    first_pass: bool,
) -> PyResult<String> {
    let grid = parse_grid(grid)?;
    let cells = grid.cells();
    check_indices(&indices, cells.len())?;
    let folder = out.map(PathBuf::from);
    let outputs = py.detach(|| {
        let vehicles = load_vehicles(&grid);
        indices
            .iter()
            .map(|&i| {
                let mut record = run_pass(
                    &grid,
                    &cells[i],
                    &vehicles,
                    &registry_controller,
                    folder.as_deref(),
                    first_pass,
                );
                let plot = record.plot.take().map(|p| (*p).clone());
                CellOutput {
                    index: i,
                    record,
                    plot,
                }
            })
            .collect::<Vec<_>>()
    });
    Ok(to_json(&outputs))
}

/// Error records for cells `indices` of the plan `grid` (a task that failed), with the
/// reason.
#[pyfunction]
pub(crate) fn bench_error_cells(
    grid: &str,
    indices: Vec<usize>,
    message: &str,
) -> PyResult<String> {
    let grid = parse_grid(grid)?;
    let cells = grid.cells();
    check_indices(&indices, cells.len())?;
    let outputs: Vec<CellOutput> = indices
        .iter()
        .map(|&i| CellOutput {
            index: i,
            record: RunRecord {
                id: cells[i].id(),
                cell: cells[i].clone(),
                outcome: Outcome::Error {
                    message: message.to_string(),
                },
                plot: None,
            },
            plot: None,
        })
        .collect();
    Ok(to_json(&outputs))
}

/// The records of chunk outputs, by cell index (a later output of a cell brings its plot).
fn assemble(grid: &Grid, outputs: &[String]) -> PyResult<Vec<RunRecord>> {
    let n = grid.cells().len();
    let mut records: BTreeMap<usize, RunRecord> = BTreeMap::new();
    for chunk in outputs {
        let chunk: Vec<CellOutput> = serde_json::from_str(chunk)
            .map_err(|e| PyValueError::new_err(format!("not the records of a chunk: {e}")))?;
        for c in chunk {
            check_indices(&[c.index], n)?;
            match records.get_mut(&c.index) {
                Some(r) => {
                    if let Some(p) = c.plot {
                        r.plot = Some(Arc::new(p));
                    }
                }
                None => {
                    let mut r = c.record;
                    r.plot = c.plot.map(Arc::new);
                    records.insert(c.index, r);
                }
            }
        }
    }
    if records.len() != n {
        let missing = (0..n).find(|i| !records.contains_key(i)).unwrap_or(0);
        return Err(PyValueError::new_err(format!(
            "{} of the grid's {n} cells have no record (cell {missing} is missing)",
            n - records.len()
        )));
    }
    Ok(records.into_values().collect())
}

/// The cells to run again for their traces and plots (a sampled grid's worst and median
/// samples), given the first pass's outputs.
#[pyfunction]
pub(crate) fn bench_plotted_again(grid: &str, outputs: Vec<String>) -> PyResult<Vec<usize>> {
    let grid = parse_grid(grid)?;
    let records = assemble(&grid, &outputs)?;
    Ok(plotted_again(&grid, &records))
}

/// Write the report of the plan `grid` from all its chunks' outputs into `out` (compared with
/// `baseline` if given) and return `bench`'s dict.
#[pyfunction]
#[pyo3(signature = (grid, outputs, out, baseline, wall_s, jobs))]
pub(crate) fn bench_report<'py>(
    py: Python<'py>,
    grid: &str,
    outputs: Vec<String>,
    out: &str,
    baseline: Option<PathBuf>,
    wall_s: f64,
    jobs: usize,
) -> PyResult<Bound<'py, PyDict>> {
    let grid = parse_grid(grid)?;
    let records = assemble(&grid, &outputs)?;
    let baseline = match baseline {
        Some(path) => Some(Results::read(&path).map_err(|e| YawlabError::new_err(e.to_string()))?),
        None => None,
    };
    let out = PathBuf::from(out);
    std::fs::create_dir_all(&out).map_err(|e| {
        YawlabError::new_err(format!(
            "{}: cannot create the output folder: {e}",
            out.display()
        ))
    })?;
    let results = Results::new(grid, records, wall_s, jobs);
    crate::bench::report_dict(py, &out, &results, baseline.as_ref())
}
