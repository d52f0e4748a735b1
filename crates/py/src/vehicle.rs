//! `yawlab._core.Vehicle`: a vehicle preset or TOML file, its parameters and tires.

use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;

use crate::episode::load_vehicle;
use crate::tire::Tire;

/// A vehicle: parameters (SI units, ISO 8855) and four tires mounted on their sides.
#[pyclass(frozen, module = "yawlab._core")]
pub struct Vehicle {
    inner: yawlab_vehicle::Vehicle,
}

#[pymethods]
impl Vehicle {
    /// A preset by name (see `presets()`) or a TOML file by path. Raises `VehicleFileError`
    /// naming what is wrong.
    #[staticmethod]
    fn load(spec: &str) -> PyResult<Self> {
        Ok(Self {
            inner: load_vehicle(spec)?,
        })
    }

    /// The preset names.
    #[staticmethod]
    fn presets() -> Vec<&'static str> {
        yawlab_vehicle::preset_names().to_vec()
    }

    /// The parameters as JSON (the TOML file's tables and keys; `yawlab.Vehicle.params`
    /// gives them as a dict).
    fn params_json(&self) -> PyResult<String> {
        serde_json::to_string(self.inner.params())
            .map_err(|e| PyValueError::new_err(format!("cannot write the parameters: {e}")))
    }

    /// Static normal loads on a flat road at rest, N (FL, FR, RL, RR).
    #[getter]
    fn static_loads_n(&self) -> [f64; 4] {
        self.inner.static_loads_n()
    }

    /// Wheel positions relative to the CG, (x, y) in m (FL, FR, RL, RR).
    #[getter]
    fn wheel_positions_m(&self) -> [(f64, f64); 4] {
        self.inner.wheel_positions_m()
    }

    /// The tire of a corner (0 FL, 1 FR, 2 RL, 3 RR), mounted on its side.
    fn tire(&self, corner: usize) -> PyResult<Tire> {
        if corner > 3 {
            return Err(PyValueError::new_err(format!(
                "corner is 0 (FL), 1 (FR), 2 (RL) or 3 (RR), not {corner}"
            )));
        }
        Ok(Tire::wrap(self.inner.tire(corner).clone()))
    }

    fn __repr__(&self) -> String {
        format!("Vehicle({:?})", self.inner.params().name)
    }
}
