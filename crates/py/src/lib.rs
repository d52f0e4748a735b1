//! `yawlab._core`, the native half of the `yawlab` Python package (python/): tires and the
//! closed loop (an episode of a catalogue maneuver) from Rust, with numpy arrays in and out. Errors become Python exceptions
//! ([`errors`]); a Rust panic becomes a `pyo3_runtime.PanicException`, never an abort.

mod agent;
mod batch;
mod bench;
mod bench_cells;
mod episode;
mod errors;
mod run;
mod tire;
mod vehicle;

use pyo3::prelude::*;

/// The native module.
#[pymodule]
fn _core(m: &Bound<'_, PyModule>) -> PyResult<()> {
    errors::register(m)?;
    m.add_class::<tire::Tire>()?;
    m.add_class::<vehicle::Vehicle>()?;
    m.add_class::<episode::Episode>()?;
    m.add_class::<batch::EpisodeBatch>()?;
    m.add_function(wrap_pyfunction!(run::run_maneuver, m)?)?;
    m.add_function(wrap_pyfunction!(bench::bench, m)?)?;
    m.add_function(wrap_pyfunction!(bench_cells::bench_plan, m)?)?;
    m.add_function(wrap_pyfunction!(bench_cells::bench_run_cells, m)?)?;
    m.add_function(wrap_pyfunction!(bench_cells::bench_error_cells, m)?)?;
    m.add_function(wrap_pyfunction!(bench_cells::bench_plotted_again, m)?)?;
    m.add_function(wrap_pyfunction!(bench_cells::bench_report, m)?)?;
    m.add("OBSERVATION", episode::OBSERVATION.to_vec())?;
    m.add("__version__", env!("CARGO_PKG_VERSION"))?;
    Ok(())
}
