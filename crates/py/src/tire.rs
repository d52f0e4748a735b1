//! `yawlab._core.Tire`: a tire property file's model, evaluated over numpy arrays.

use std::path::PathBuf;

use numpy::{PyArray1, PyReadonlyArray1};
use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;
use pyo3::types::PyDict;
use yawlab_tire::{Side, SlipMode, TireInput, TireModel};

use crate::errors::TireFileError;

/// A tire model built from a `.tir` property file (PAC89, PAC2002, MF 5.2, 6.1, 6.2).
#[pyclass(frozen, module = "yawlab._core")]
pub struct Tire {
    inner: yawlab_tire::Tire,
}

/// Names of the inputs of [`Tire::evaluate_arrays`], in order.
const INPUTS: [&str; 6] = ["fz", "kappa", "alpha", "gamma", "vx", "mu"];

impl Tire {
    /// A model as a Python object.
    pub(crate) fn wrap(inner: yawlab_tire::Tire) -> Self {
        Self { inner }
    }
}

#[pymethods]
impl Tire {
    /// Read a property file. Raises `TireFileError` naming the file, line, key and value of
    /// what is wrong.
    #[staticmethod]
    fn from_tir(path: PathBuf) -> PyResult<Self> {
        yawlab_tire::Tire::from_file(&path)
            .map(|inner| Self { inner })
            .map_err(|e| TireFileError::new_err(e.to_string()))
    }

    /// The model's name (e.g. "PAC89", "MF 6.1").
    #[getter]
    fn model(&self) -> String {
        self.inner.describe().model
    }

    /// Nominal load FNOMIN, N.
    #[getter]
    fn nominal_load_n(&self) -> f64 {
        self.inner.nominal_load_n()
    }

    /// Unloaded radius, m.
    #[getter]
    fn unloaded_radius_m(&self) -> f64 {
        self.inner.unloaded_radius_m()
    }

    /// The same tire mounted on `side` ("left" or "right"), mirrored when the file was
    /// measured on the other.
    fn mounted_on(&self, side: &str) -> PyResult<Self> {
        let side = match side {
            "left" => Side::Left,
            "right" => Side::Right,
            other => {
                return Err(PyValueError::new_err(format!(
                    "side must be 'left' or 'right', not {other:?}"
                )))
            }
        };
        Ok(Self {
            inner: self.inner.clone().mounted_on(side),
        })
    }

    /// Forces and moments (ISO-W, N and N*m) at the inputs, one-dimensional float64 arrays
    /// of one length: load fz (N), longitudinal slip kappa, slip angle alpha (rad), camber
    /// gamma (rad), wheel-centre speed vx (m/s), road friction multiplier mu; combined or
    /// pure slip. Returns a dict of new arrays: fx_n, fy_n, fz_n, mx_nm, my_nm, mz_nm.
    /// (`yawlab.Tire.evaluate` broadcasts and calls this.)
    #[allow(clippy::too_many_arguments)]
    fn evaluate_arrays<'py>(
        &self,
        py: Python<'py>,
        fz: PyReadonlyArray1<'py, f64>,
        kappa: PyReadonlyArray1<'py, f64>,
        alpha: PyReadonlyArray1<'py, f64>,
        gamma: PyReadonlyArray1<'py, f64>,
        vx: PyReadonlyArray1<'py, f64>,
        mu: PyReadonlyArray1<'py, f64>,
        combined: bool,
    ) -> PyResult<Bound<'py, PyDict>> {
        let arrays = [&fz, &kappa, &alpha, &gamma, &vx, &mu];
        let columns: Vec<&[f64]> = arrays
            .iter()
            .map(|a| a.as_slice())
            .collect::<Result<_, _>>()
            .map_err(|e| PyValueError::new_err(format!("inputs must be contiguous: {e}")))?;
        let n = columns[0].len();
        for (name, c) in INPUTS.iter().zip(&columns) {
            if c.len() != n {
                return Err(PyValueError::new_err(format!(
                    "{name} has {} values, fz has {n}",
                    c.len()
                )));
            }
            if let Some(i) = c.iter().position(|v| !v.is_finite()) {
                return Err(PyValueError::new_err(format!(
                    "{name}[{i}] is {}: the inputs must be finite",
                    c[i]
                )));
            }
        }
        let mode = if combined {
            SlipMode::Combined
        } else {
            SlipMode::Pure
        };
        let tire = &self.inner;
        let out: [Vec<f64>; 6] = py.detach(|| {
            let mut out: [Vec<f64>; 6] = Default::default();
            for o in &mut out {
                o.reserve_exact(n);
            }
            for (i, &fz_n) in columns[0].iter().enumerate() {
                let f = tire.evaluate(
                    &TireInput {
                        fz_n,
                        kappa: columns[1][i],
                        alpha_rad: columns[2][i],
                        gamma_rad: columns[3][i],
                        vx_mps: columns[4][i],
                        mu: columns[5][i],
                    },
                    mode,
                );
                for (o, v) in out
                    .iter_mut()
                    .zip([f.fx_n, f.fy_n, f.fz_n, f.mx_nm, f.my_nm, f.mz_nm])
                {
                    o.push(v);
                }
            }
            out
        });
        let dict = PyDict::new(py);
        for (name, values) in ["fx_n", "fy_n", "fz_n", "mx_nm", "my_nm", "mz_nm"]
            .iter()
            .zip(out)
        {
            dict.set_item(name, PyArray1::from_vec(py, values))?;
        }
        Ok(dict)
    }

    fn __repr__(&self) -> String {
        format!(
            "Tire(model={:?}, nominal_load_n={})",
            self.model(),
            self.nominal_load_n()
        )
    }
}
