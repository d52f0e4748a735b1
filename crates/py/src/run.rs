//! `yawlab._core.run_maneuver`: a whole catalogue maneuver with a Rust controller by name
//! (the runner's loop, as the `maneuver` command runs it), and the trace of an episode.

use std::sync::Arc;

use numpy::PyArray1;
use pyo3::exceptions::{PyTypeError, PyValueError};
use pyo3::prelude::*;
use pyo3::types::{PyBool, PyDict, PyFloat, PyInt, PyString};
use yawlab_sim::{run, Trace};

use crate::episode::{load_vehicle, AgentEpisode, EpisodeSpec};
use crate::errors::YawlabError;

/// The trace's channels as a dict of new float64 arrays.
pub(crate) fn trace_dict<'py>(py: Python<'py>, trace: &Trace) -> PyResult<Bound<'py, PyDict>> {
    let d = PyDict::new(py);
    for name in trace.names() {
        let column = trace.column(name).unwrap_or_default();
        d.set_item(name, PyArray1::from_slice(py, column))?;
    }
    Ok(d)
}

/// A Python dict of parameters as a TOML table (numbers, booleans and strings).
fn toml_table(config: Option<&Bound<'_, PyDict>>) -> PyResult<toml::Table> {
    let mut table = toml::Table::new();
    let Some(config) = config else {
        return Ok(table);
    };
    for (k, v) in config.iter() {
        let key: String = k.extract()?;
        let value = toml_value(&key, &v)?;
        table.insert(key, value);
    }
    Ok(table)
}

/// A parameter's value: a number, bool or str, or a dict of them (a TOML table such as the
/// MPC's `fallback_pid` or an FMU controller's `inputs` and `outputs`).
fn toml_value(key: &str, v: &Bound<'_, PyAny>) -> PyResult<toml::Value> {
    Ok(if v.is_instance_of::<PyBool>() {
        toml::Value::Boolean(v.extract()?)
    } else if v.is_instance_of::<PyInt>() {
        toml::Value::Integer(v.extract()?)
    } else if v.is_instance_of::<PyFloat>() {
        toml::Value::Float(v.extract()?)
    } else if v.is_instance_of::<PyString>() {
        toml::Value::String(v.extract()?)
    } else if let Ok(d) = v.cast::<PyDict>() {
        let mut table = toml::Table::new();
        for (k, x) in d.iter() {
            let sub: String = k.extract()?;
            let value = toml_value(&format!("{key}.{sub}"), &x)?;
            table.insert(sub, value);
        }
        toml::Value::Table(table)
    } else {
        return Err(PyTypeError::new_err(format!(
            "controller parameter {key:?}: a number, bool, str or dict, not {}",
            v.get_type().name()?
        )));
    })
}

/// Run `maneuver` with the Rust controller `controller` ("none", "pid", "lqr", "mpc") and
/// its parameters `config` (a dict; see `maneuver --list` and controllers/PARAMETERS.md) on
/// `vehicle`, with the options of `Episode` (`amplitude_factor` too). Returns a dict: `ending`, `metrics` (as
/// `Episode.report`), `trace` (a dict of channel arrays), `simulated_s`,
/// `realtime_factor`, `controller_calls`. A panic in the run is a `YawlabError`.
#[pyfunction]
#[pyo3(signature = (maneuver, controller = "none", vehicle = "seed_car", *, config = None,
    speed_kmh = None, mu = None, split_mu = None, mirrored = false, duration_s = None,
    sensors = "production", seed = 0, amplitude_factor = None))]
#[allow(clippy::too_many_arguments)]
pub(crate) fn run_maneuver<'py>(
    py: Python<'py>,
    maneuver: &str,
    controller: &str,
    vehicle: &str,
    config: Option<&Bound<'py, PyDict>>,
    speed_kmh: Option<f64>,
    mu: Option<f64>,
    split_mu: Option<(f64, f64)>,
    mirrored: bool,
    duration_s: Option<f64>,
    sensors: &str,
    seed: u64,
    amplitude_factor: Option<f64>,
) -> PyResult<Bound<'py, PyDict>> {
    let car = Arc::new(load_vehicle(vehicle)?);
    let table = toml_table(config)?;
    let mut ctrl = yawlab_controllers::build(controller, &car, &table)
        .map_err(|e| PyValueError::new_err(e.to_string()))?;
    let spec = EpisodeSpec {
        maneuver: maneuver.to_string(),
        speed_kmh,
        mu,
        split_mu,
        mirrored,
        duration_s,
        sensors: sensors.to_string(),
        seed,
        control_rate_hz: ctrl.rate_hz(),
        amplitude_factor,
        record_every: 1,
        track_cones: false,
        base_controller: None,
    };
    // The same checks and maneuver as an episode's.
    let (m, settings) = AgentEpisode::maneuver_and_settings(&car, &spec)?;
    // (The run holds the GIL.)
    let result = std::panic::catch_unwind(std::panic::AssertUnwindSafe(|| {
        run(&car, m.as_ref(), ctrl.as_mut(), &settings)
    }));
    let result = result.map_err(|_| {
        YawlabError::new_err(format!("the run of {maneuver} with {controller} panicked"))
    })?;
    let d = PyDict::new(py);
    d.set_item("ending", yawlab_bench::summary::ending_name(result.ending))?;
    let metrics: PyResult<Vec<_>> = result
        .report
        .metrics
        .iter()
        .map(|m| crate::episode::metric_dict(py, m))
        .collect();
    d.set_item("metrics", metrics?)?;
    let statistics: PyResult<Vec<_>> = result
        .controller_statistics
        .iter()
        .map(|m| crate::episode::metric_dict(py, m))
        .collect();
    d.set_item("controller_statistics", statistics?)?;
    d.set_item("trace", trace_dict(py, &result.trace)?)?;
    d.set_item("simulated_s", result.simulated_s)?;
    d.set_item("realtime_factor", result.realtime_factor())?;
    d.set_item("controller_calls", result.controller.calls)?;
    Ok(d)
}
