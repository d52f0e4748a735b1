//! `yawlab._core.EpisodeBatch`: many episodes stepped in one call, in parallel on a rayon
//! pool of a given size, with the GIL released (the native half of the vector environment).
//! Each episode steps on its own, so the results do not depend on the number of threads.

use std::sync::Arc;

use numpy::{PyArray1, PyArray2, PyArrayMethods, PyReadonlyArray2, PyUntypedArrayMethods};
use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;
use pyo3::types::PyDict;
use rayon::prelude::*;
use yawlab_vehicle::Vehicle;

use crate::episode::{self, load_vehicle, AgentEpisode, EpisodeSpec};

/// Columns of [`EpisodeBatch::packed`].
const PACKED: usize = 15;

/// `n` episodes of one vehicle, each (re)started with its own maneuver, speed, road and seed,
/// stepped together.
#[pyclass(unsendable, module = "yawlab._core")]
pub struct EpisodeBatch {
    vehicle: Arc<Vehicle>,
    sensors: String,
    control_rate_hz: f64,
    record_every: usize,
    base_controller: Option<String>,
    episodes: Vec<Option<AgentEpisode>>,
    pool: rayon::ThreadPool,
}

#[pymethods]
impl EpisodeBatch {
    /// `n` episode slots for the vehicle preset or TOML file `vehicle`, with `sensors`
    /// ("production" or "ideal") at `control_rate_hz`, stepped by `threads` threads (0: one
    /// per core), each episode's trace recording every `record_every`-th plant step (0, the
    /// default: once per control period), each action added to `base_controller`'s command
    /// when one is named (as `Episode`'s).
    #[new]
    #[pyo3(signature = (n, vehicle = "seed_car", *, sensors = "production",
        control_rate_hz = 100.0, threads = 0, record_every = 0, base_controller = None))]
    fn new(
        n: usize,
        vehicle: &str,
        sensors: &str,
        control_rate_hz: f64,
        threads: usize,
        record_every: usize,
        base_controller: Option<String>,
    ) -> PyResult<Self> {
        if n == 0 {
            return Err(PyValueError::new_err("n must be at least 1"));
        }
        let pool = rayon::ThreadPoolBuilder::new()
            .num_threads(threads)
            .build()
            .map_err(|e| PyValueError::new_err(format!("cannot start {threads} threads: {e}")))?;
        let vehicle = Arc::new(load_vehicle(vehicle)?);
        // A base controller that cannot be built is refused here, not at the first reset.
        episode::base_controller(&vehicle, base_controller.as_deref(), control_rate_hz)?;
        Ok(Self {
            vehicle,
            sensors: sensors.to_string(),
            control_rate_hz,
            record_every,
            base_controller,
            episodes: (0..n).map(|_| None).collect(),
            pool,
        })
    }

    /// Number of episode slots.
    fn __len__(&self) -> usize {
        self.episodes.len()
    }

    /// (Re)start slot `i` with `maneuver` at `speed_kmh` on a road of friction `mu`, its
    /// sensors seeded by `seed` (and the sine with dwell's `amplitude_factor`), or its mirror
    /// image with `mirrored` (the steering, and a split road, left for right); with
    /// `split_mu` (left, right) the road is split along the course instead of `mu` all over.
    #[pyo3(signature = (i, maneuver, speed_kmh, mu, seed, amplitude_factor = None,
        mirrored = false, split_mu = None))]
    #[allow(clippy::too_many_arguments)]
    fn reset(
        &mut self,
        i: usize,
        maneuver: &str,
        speed_kmh: f64,
        mu: f64,
        seed: u64,
        amplitude_factor: Option<f64>,
        mirrored: bool,
        split_mu: Option<(f64, f64)>,
    ) -> PyResult<()> {
        let n = self.episodes.len();
        let slot = self
            .episodes
            .get_mut(i)
            .ok_or_else(|| PyValueError::new_err(format!("slot {i} of {n}")))?;
        let spec = EpisodeSpec {
            maneuver: maneuver.to_string(),
            speed_kmh: Some(speed_kmh),
            mu: if split_mu.is_some() { None } else { Some(mu) },
            split_mu,
            mirrored,
            duration_s: None,
            sensors: self.sensors.clone(),
            seed,
            control_rate_hz: self.control_rate_hz,
            amplitude_factor,
            record_every: self.record_every,
            track_cones: false,
            base_controller: self.base_controller.clone(),
        };
        *slot = Some(AgentEpisode::new(self.vehicle.clone(), &spec)?);
        Ok(())
    }

    /// Step every slot whose `step[i]` is true (every slot when `step` is None) with its row
    /// of `actions` (n x 4, each value finite and in [-1, 1]) for one control period, in
    /// parallel, and return the slots' state as `packed()` does. Raises ValueError for a bad
    /// action (naming its row) or a slot not started.
    #[pyo3(signature = (actions, step = None))]
    fn step<'py>(
        &mut self,
        py: Python<'py>,
        actions: PyReadonlyArray2<'_, f64>,
        step: Option<Vec<bool>>,
    ) -> PyResult<Bound<'py, PyArray2<f64>>> {
        let n = self.episodes.len();
        let step = step.unwrap_or_else(|| vec![true; n]);
        let shape = actions.shape();
        if shape != [n, 4] || step.len() != n {
            return Err(PyValueError::new_err(format!(
                "actions must be {n} x 4 and step {n} flags, not {shape:?} and {}",
                step.len()
            )));
        }
        let a = actions
            .as_slice()
            .map_err(|e| PyValueError::new_err(format!("actions must be contiguous: {e}")))?;
        for (i, row) in a.chunks_exact(4).enumerate() {
            if step[i] {
                AgentEpisode::check_action(row)
                    .map_err(|e| PyValueError::new_err(format!("row {i}: {e}")))?;
                if self.episodes[i].is_none() {
                    return Err(PyValueError::new_err(format!("slot {i} was never reset")));
                }
            }
        }
        let episodes = &mut self.episodes;
        let pool = &self.pool;
        py.detach(|| {
            pool.install(|| {
                episodes
                    .par_iter_mut()
                    .zip(a.par_chunks_exact(4))
                    .zip(step.par_iter())
                    .for_each(|((e, row), &go)| {
                        if let (true, Some(e)) = (go, e.as_mut()) {
                            e.step(row);
                        }
                    })
            })
        });
        self.packed(py)
    }

    /// The slots' state packed in one n x 15 float64 array, per row: the observation (11,
    /// as `Episode.observation`), the true yaw rate (rad/s) and sideslip (rad), the time left
    /// of the run's duration (s), and how it ended: 0 running, 1 completed, 2 finished,
    /// 3 spun, 4 left the course (a slot never reset: a row of zeros).
    fn packed<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyArray2<f64>>> {
        let n = self.episodes.len();
        let mut out = vec![0.0; n * PACKED];
        for (row, e) in out.chunks_exact_mut(PACKED).zip(&self.episodes) {
            let Some(e) = e else { continue };
            row[..11].copy_from_slice(&e.observation());
            (row[11], row[12]) = e.truth();
            row[13] = e.duration_s() - e.time_s();
            row[14] = match e.ending() {
                None => 0.0,
                Some("completed") => 1.0,
                Some("finished") => 2.0,
                Some("spun") => 3.0,
                Some(_) => 4.0,
            };
        }
        PyArray1::from_vec(py, out).reshape([n, PACKED])
    }

    /// Slot `i`'s maneuver metrics (as `Episode.report`).
    fn report<'py>(&self, py: Python<'py>, i: usize) -> PyResult<Vec<Bound<'py, PyDict>>> {
        match self.episodes.get(i) {
            Some(Some(e)) => e.report(py),
            _ => Err(PyValueError::new_err(format!("slot {i} was never reset"))),
        }
    }
}
