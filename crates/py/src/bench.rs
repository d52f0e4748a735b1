//! `yawlab._core.bench`: the benchmark grid of the `bench` command ([`yawlab_bench`]) with
//! Python policies among its controllers, writing the same report. A policy runs as a
//! controller at the control rate: it gets the environments' observation (float64, 11, see
//! `OBSERVATION`) and returns their action (four values in [-1, 1]). The grid runs on a
//! rayon pool with the GIL released; each policy call takes the GIL (Python calls one at a
//! time; the registry's controllers run in parallel beside them). One policy serves all of
//! its runs, interleaved: it must be a function of the observation alone (a trained
//! network's deterministic prediction is) for the results not to depend on `jobs`.

use std::collections::HashMap;
use std::path::PathBuf;
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::Arc;

use numpy::PyArray1;
use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyString};
use yawlab_bench::baseline::ChangeKind;
use yawlab_bench::grid::{parse_roads, parse_speeds, Cell, ControllerEntry, Grid};
use yawlab_bench::matrix::{count, Verdict};
use yawlab_bench::results::Results;
use yawlab_bench::runner::{registry_controller, run_grid_with, RunOptions};
use yawlab_sim::{ActuatorCommand, Controller, DriverRequest, Sensors};
use yawlab_vehicle::Vehicle;

use crate::agent::AgentIo;
use crate::errors::YawlabError;

/// The Python policies of a grid, by label, each with the registry controller it is a
/// residual of (its `base_controller` attribute), if any.
pub(crate) type Policies = HashMap<String, (Arc<Py<PyAny>>, Option<String>)>;

/// The grid's kind of a Python policy.
const PYTHON: &str = "python";

/// A Python policy as a stability controller.
struct PyPolicy {
    name: String,
    policy: Arc<Py<PyAny>>,
    rate_hz: f64,
    io: AgentIo,
    /// The controller whose command the action is added to, if any.
    base: Option<Box<dyn Controller + Send>>,
}

impl Controller for PyPolicy {
    fn name(&self) -> &str {
        &self.name
    }

    fn reset(&mut self) {
        self.io.reset();
        if let Some(b) = self.base.as_mut() {
            b.reset();
        }
    }

    fn rate_hz(&self) -> f64 {
        self.rate_hz
    }

    fn update(&mut self, sensors: &Sensors, driver: &DriverRequest) -> ActuatorCommand {
        let base = self.base.as_mut().map(|b| b.update(sensors, driver));
        self.io.update(sensors);
        let obs = self.io.observation(sensors);
        let action = Python::attach(|py| -> Result<Vec<f64>, String> {
            let out = self
                .policy
                .call1(py, (PyArray1::from_slice(py, &obs),))
                .map_err(|e| e.to_string())?;
            let a: Vec<f64> = out
                .extract(py)
                .map_err(|e| format!("its action is not a sequence of 4 numbers: {e}"))?;
            Ok(a.into_iter()
                .map(|v| if v.is_finite() { v.clamp(-1.0, 1.0) } else { v })
                .collect())
        })
        .and_then(|a| AgentIo::check_action(&a).map(|()| a));
        match action {
            Ok(a) => self.io.command_over(&base.unwrap_or_default(), &a),
            // The runner turns a panic into the run's error cell, with this message.
            Err(e) => panic!("the Python controller '{}': {e}", self.name),
        }
    }
}

/// The grid of `bench`'s arguments, and its Python policies by label.
#[allow(clippy::too_many_arguments)]
pub(crate) fn grid_of(
    controllers: &Bound<'_, PyDict>,
    maneuvers: Option<Vec<String>>,
    vehicles: Option<Vec<String>>,
    roads: Option<Vec<String>>,
    speeds: Option<Vec<String>>,
    quick: bool,
    samples: Option<i64>,
    seed: u64,
) -> PyResult<(Grid, Policies)> {
    let mut grid = if quick { Grid::quick() } else { Grid::full() };
    let mut policies: Policies = HashMap::new();
    grid.controllers.clear();
    for (label, value) in controllers.iter() {
        let label: String = label
            .extract()
            .map_err(|_| PyValueError::new_err("controllers: the labels must be str"))?;
        if value.is_instance_of::<PyString>() {
            grid.controllers.push(ControllerEntry {
                label,
                kind: value.extract()?,
                config: None,
            });
        } else if value.is_callable() {
            let base: Option<String> = match value.getattr("base_controller") {
                Ok(b) if !b.is_none() => Some(b.extract().map_err(|_| {
                    PyValueError::new_err(format!(
                        "controllers[{label:?}].base_controller: a registry controller's name"
                    ))
                })?),
                _ => None,
            };
            policies.insert(label.clone(), (Arc::new(value.clone().unbind()), base));
            grid.controllers.push(ControllerEntry {
                label,
                kind: PYTHON.into(),
                config: None,
            });
        } else {
            return Err(PyValueError::new_err(format!(
                "controllers[{label:?}]: a registry controller's name or a callable policy, not {}",
                value.get_type().name()?
            )));
        }
    }
    let invalid = |e: yawlab_bench::grid::GridError| PyValueError::new_err(e.to_string());
    if let Some(m) = maneuvers {
        grid.maneuvers = m;
    }
    if let Some(v) = vehicles {
        grid.vehicles = v;
    }
    if let Some(r) = roads {
        grid.roads = parse_roads(&r).map_err(invalid)?;
    }
    if let Some(s) = speeds {
        grid.speeds = parse_speeds(&s).map_err(invalid)?;
    }
    if let Some(n) = samples {
        grid.samples = Some(
            yawlab_bench::grid::parse_samples(n)
                .map_err(|e| PyValueError::new_err(e.replace("samples = ", "samples=")))?,
        );
    }
    grid.seed = seed;
    grid.check_with(&[PYTHON]).map_err(invalid)?;
    Ok((grid, policies))
}

/// Run a benchmark grid with `controllers` (a dict: label -> a registry controller's name,
/// or a Python policy, a callable observation -> action) on `maneuvers`, `vehicles`,
/// `roads`, `speeds` (lists of names; None: the default grid's, or the quick grid's with
/// `quick`), writing the report (index.html, report.md, results.json, runs/<id>/trace.csv)
/// into `out`, on `jobs` threads (0: one per core), compared with `baseline` (a results.json)
/// if given; with `samples` each cell runs that many times with its own draws (seed
/// `seed`; see `bench --samples`). Returns a dict: runs, passed, failed, without_criterion,
/// errors, wall_s, regressions, worse (None without a baseline), folder.
#[pyfunction]
#[pyo3(signature = (controllers, *, maneuvers = None, vehicles = None, roads = None,
    speeds = None, out = "report", jobs = 0, baseline = None, quick = false,
    control_rate_hz = 100.0, samples = None, seed = 0))]
#[allow(clippy::too_many_arguments)]
pub(crate) fn bench<'py>(
    py: Python<'py>,
    controllers: &Bound<'py, PyDict>,
    maneuvers: Option<Vec<String>>,
    vehicles: Option<Vec<String>>,
    roads: Option<Vec<String>>,
    speeds: Option<Vec<String>>,
    out: &str,
    jobs: usize,
    baseline: Option<PathBuf>,
    quick: bool,
    control_rate_hz: f64,
    samples: Option<i64>,
    seed: u64,
) -> PyResult<Bound<'py, PyDict>> {
    if !(control_rate_hz.is_finite() && control_rate_hz > 0.0) {
        return Err(PyValueError::new_err(format!(
            "control_rate_hz must be a finite number > 0, not {control_rate_hz}"
        )));
    }
    let (grid, policies) = grid_of(
        controllers,
        maneuvers,
        vehicles,
        roads,
        speeds,
        quick,
        samples,
        seed,
    )?;
    let out = PathBuf::from(out);
    let baseline = match baseline {
        Some(path) => Some(Results::read(&path).map_err(|e| YawlabError::new_err(e.to_string()))?),
        None => None,
    };
    std::fs::create_dir_all(&out).map_err(|e| {
        YawlabError::new_err(format!(
            "{}: cannot create the output folder: {e}",
            out.display()
        ))
    })?;
    let jobs = if jobs == 0 {
        std::thread::available_parallelism().map_or(1, |n| n.get())
    } else {
        jobs
    };
    let factory = move |cell: &Cell, vehicle: &Vehicle| -> Result<Box<dyn Controller>, String> {
        if cell.controller.kind != PYTHON {
            return registry_controller(cell, vehicle);
        }
        let (policy, base) = policies
            .get(&cell.controller.label)
            .ok_or_else(|| format!("no policy '{}'", cell.controller.label))?;
        let base = crate::episode::base_controller(vehicle, base.as_deref(), control_rate_hz)
            .map_err(|e| e.to_string())?;
        Ok(Box::new(PyPolicy {
            name: cell.controller.label.clone(),
            policy: policy.clone(),
            rate_hz: control_rate_hz,
            io: AgentIo::new(vehicle, cell.road.lowest_mu(), false),
            base,
        }))
    };
    let cancel = Arc::new(AtomicBool::new(false));
    let options = RunOptions {
        jobs,
        folder: Some(out.clone()),
        cancel: Some(cancel.clone()),
    };
    let started = std::time::Instant::now();
    // The grid on its own thread; this one looks at Python's signals every 50 ms, so that
    // Ctrl-C stops the grid (the cells not started are skipped) and raises here.
    let mut interrupted = None;
    let records = std::thread::scope(|scope| {
        let grid_run = scope.spawn(|| run_grid_with(&grid, &options, &factory, &|_, _| {}));
        while !grid_run.is_finished() {
            py.detach(|| std::thread::sleep(std::time::Duration::from_millis(50)));
            if interrupted.is_none() {
                if let Err(e) = py.check_signals() {
                    cancel.store(true, Ordering::Relaxed);
                    interrupted = Some(e);
                }
            }
        }
        grid_run.join()
    });
    if let Some(e) = interrupted {
        return Err(e);
    }
    let records = records
        .map_err(|_| YawlabError::new_err("the benchmark's thread panicked"))?
        .map_err(YawlabError::new_err)?;
    let results = Results::new(grid, records, started.elapsed().as_secs_f64(), jobs);
    report_dict(py, &out, &results, baseline.as_ref())
}

/// Write the report of `results` into `out` and return `bench`'s dict.
pub(crate) fn report_dict<'py>(
    py: Python<'py>,
    out: &std::path::Path,
    results: &Results,
    baseline: Option<&Results>,
) -> PyResult<Bound<'py, PyDict>> {
    let comparison =
        yawlab_bench::report::write(out, results, baseline).map_err(YawlabError::new_err)?;
    let count = |v: Verdict| count(results, v);
    let d = PyDict::new(py);
    d.set_item("runs", results.runs.len())?;
    d.set_item("passed", count(Verdict::Pass))?;
    d.set_item("failed", count(Verdict::Fail))?;
    d.set_item("without_criterion", count(Verdict::Info))?;
    d.set_item("errors", count(Verdict::Error))?;
    d.set_item("wall_s", results.wall_s)?;
    let kinds = |k: ChangeKind| {
        comparison
            .as_ref()
            .map(|(c, _)| c.iter().filter(|x| x.kind == k).count())
    };
    d.set_item("regressions", kinds(ChangeKind::Regression))?;
    d.set_item("worse", kinds(ChangeKind::Worse))?;
    d.set_item("folder", out.display().to_string())?;
    Ok(d)
}
