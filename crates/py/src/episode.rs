//! `yawlab._core.Episode`: a catalogue maneuver run by the closed loop, stepped one control
//! period at a time from Python ([`yawlab_sim::Episode`]), the agent's action as per-wheel
//! torque changes.

use numpy::{PyArray1, PyReadonlyArray1};
use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;
use pyo3::types::PyDict;
use std::sync::Arc;
use yawlab_bench::summary::ending_name;
use yawlab_maneuvers::lane_change::cones_hit;
use yawlab_maneuvers::random_steer::RandomSteer;
use yawlab_maneuvers::sine_with_dwell::SineWithDwell;
use yawlab_maneuvers::ManeuverOptions;
use yawlab_sim::{Controller, ControllerTelemetry, Maneuver, Metric, RunSettings, SensorModel};

use yawlab_vehicle::Vehicle;

use crate::agent::AgentIo;
use crate::errors::VehicleFileError;

pub use crate::agent::OBSERVATION;

/// A maneuver in progress with a vehicle, stepped by an agent (the Rust side of
/// [`Episode`] and of each episode of [`crate::batch::EpisodeBatch`]).
///
/// The action is four numbers in [-1, 1], one per wheel (FL, FR, RL, RR): a negative value
/// brakes that wheel with that share of its brake's largest torque; a positive one drives it
/// with that share of its motor's largest torque (nothing on a wheel without a motor). They
/// are added to the driver's torques, as a stability controller's are.
pub(crate) struct AgentEpisode {
    inner: yawlab_sim::Episode<Arc<Vehicle>, Box<dyn Maneuver>>,
    /// The observation and the action's mapping (its sideslip estimate updated at every
    /// control instant).
    io: AgentIo,
    /// Body length and width, m.
    vehicle_geometry: (f64, f64),
    /// With `track_cones`: per cone of the course, whether the car's outline has passed over
    /// it (checked from each control instant's pose to the next's, interpolated).
    cones_hit: Option<Vec<bool>>,
    /// Where the path projection of [`AgentEpisode::path_view`] last found the car.
    path_hint: usize,
    /// The controller whose command the action is added to (a residual policy), if any.
    base: Option<Box<dyn Controller + Send>>,
}

/// How an episode is set up (see [`Episode`]'s constructor).
#[derive(Clone, Debug)]
pub(crate) struct EpisodeSpec {
    pub maneuver: String,
    pub speed_kmh: Option<f64>,
    pub mu: Option<f64>,
    pub split_mu: Option<(f64, f64)>,
    pub mirrored: bool,
    pub duration_s: Option<f64>,
    pub sensors: String,
    pub seed: u64,
    pub control_rate_hz: f64,
    /// The sine with dwell's or the random steering's amplitude, times A (FMVSS 126's A; its
    /// series: 1.5 to 6.5); `None`: the maneuver's own (6.5, 3).
    pub amplitude_factor: Option<f64>,
    /// Record every n-th plant step in the trace; 0: once per control period.
    pub record_every: usize,
    /// Count the cones the car's outline passes over (the lane changes' cones).
    pub track_cones: bool,
    /// A registry controller (with its default parameters) whose command the action is
    /// added to ([`AgentIo::command_over`]); `None`: the action alone.
    pub base_controller: Option<String>,
}

/// A catalogue maneuver in progress, stepped by an agent's per-wheel torque changes.
///
/// The action is four numbers in [-1, 1], one per wheel (FL, FR, RL, RR): a negative value
/// brakes that wheel with that share of its brake's largest torque; a positive one drives it
/// with that share of its motor's largest torque (nothing on a wheel without a motor). They
/// are added to the driver's torques, as a stability controller's are.
#[pyclass(unsendable, module = "yawlab._core")]
pub struct Episode {
    inner: AgentEpisode,
}

impl AgentEpisode {
    /// Start the episode `spec` describes with `vehicle`.
    /// The maneuver and run settings `spec` describes (checked), for `vehicle`.
    pub(crate) fn maneuver_and_settings(
        vehicle: &Vehicle,
        spec: &EpisodeSpec,
    ) -> PyResult<(Box<dyn Maneuver>, RunSettings)> {
        let positive = |name: &str, v: Option<f64>| match v {
            Some(x) if !(x.is_finite() && x > 0.0) => Err(PyValueError::new_err(format!(
                "{name} must be a finite number > 0, not {x}"
            ))),
            _ => Ok(()),
        };
        positive("speed_kmh", spec.speed_kmh)?;
        positive("mu", spec.mu)?;
        positive("duration_s", spec.duration_s)?;
        positive("control_rate_hz", Some(spec.control_rate_hz))?;
        positive("amplitude_factor", spec.amplitude_factor)?;
        if let Some((l, r)) = spec.split_mu {
            positive("split_mu[0]", Some(l))?;
            positive("split_mu[1]", Some(r))?;
        }
        let sensor_model = match spec.sensors.as_str() {
            "production" => SensorModel::production(spec.seed),
            "ideal" => SensorModel::Ideal,
            other => {
                return Err(PyValueError::new_err(format!(
                    "sensors must be 'production' or 'ideal', not {other:?}"
                )))
            }
        };
        let p = vehicle.params();
        let options = ManeuverOptions {
            speed_kmh: spec.speed_kmh,
            mu: spec.mu,
            split_mu: spec.split_mu,
            mirrored: spec.mirrored,
            duration_s: spec.duration_s,
            body_width_m: Some(p.geometry.body_width_m),
            road: None,
        };
        options.check().map_err(PyValueError::new_err)?;
        let m: Box<dyn Maneuver> = match (spec.maneuver.as_str(), spec.amplitude_factor) {
            ("sine_with_dwell", Some(amplitude_factor)) => {
                let mut swd = SineWithDwell::new(&options);
                swd.amplitude_factor = amplitude_factor;
                Box::new(swd)
            }
            // The episode's seed draws the steering too.
            ("random_steer", amplitude_factor) => {
                let mut random = RandomSteer::new(&options).with_seed(spec.seed);
                if let Some(f) = amplitude_factor {
                    random.amplitude_factor = f;
                }
                Box::new(random)
            }
            (_, Some(_)) => {
                return Err(PyValueError::new_err(format!(
                    "amplitude_factor is the sine with dwell's and the random steering's; {:?} takes none",
                    spec.maneuver
                )))
            }
            (name, None) => yawlab_maneuvers::build(name, &options).ok_or_else(|| {
                PyValueError::new_err(format!(
                    "unknown maneuver {name:?}; the maneuvers are {}",
                    yawlab_maneuvers::names().join(", ")
                ))
            })?,
        };
        let dt_s = RunSettings::default().dt_s;
        let record_every = match spec.record_every {
            0 => ((1.0 / (spec.control_rate_hz * dt_s)).round() as usize).max(1),
            n => n,
        };
        let settings = RunSettings {
            sensors: sensor_model,
            record_every,
            ..RunSettings::default()
        };
        Ok((m, settings))
    }

    /// Start the episode `spec` describes with `vehicle`.
    pub(crate) fn new(vehicle: Arc<Vehicle>, spec: &EpisodeSpec) -> PyResult<Self> {
        let (m, settings) = Self::maneuver_and_settings(&vehicle, spec)?;
        let ideal = matches!(settings.sensors, SensorModel::Ideal);
        let p = vehicle.params();
        let road_mu = match spec.split_mu {
            Some((l, r)) => l.min(r),
            None => spec.mu.unwrap_or(1.0),
        };
        let base = base_controller(
            &vehicle,
            spec.base_controller.as_deref(),
            spec.control_rate_hz,
        )?;
        let mut episode = Self {
            io: AgentIo::new(&vehicle, road_mu, ideal),
            vehicle_geometry: (p.geometry.body_length_m, p.geometry.body_width_m),
            cones_hit: None,
            path_hint: 0,
            base,
            inner: yawlab_sim::Episode::new(vehicle, m, spec.control_rate_hz, settings),
        };
        if spec.track_cones {
            episode.cones_hit = Some(vec![false; episode.inner.course().cones.len()]);
        }
        episode.estimate();
        Ok(episode)
    }

    /// Update the sideslip estimate with the reading of this control instant.
    fn estimate(&mut self) {
        self.io.update(&self.inner.observation().reading);
    }

    /// The observation (see [`Episode::observation`]).
    pub(crate) fn observation(&self) -> [f64; 11] {
        self.io.observation(&self.inner.observation().reading)
    }

    /// The true yaw rate (rad/s) and sideslip (rad) now.
    pub(crate) fn truth(&self) -> (f64, f64) {
        let (s, _) = self.inner.state();
        (s.yaw_rate_radps, s.sideslip_rad())
    }

    /// Check an action (four finite values in [-1, 1]).
    pub(crate) fn check_action(a: &[f64]) -> PyResult<()> {
        AgentIo::check_action(a).map_err(PyValueError::new_err)
    }

    /// One control period with a checked action (added to the base controller's command
    /// for this instant, with a base controller).
    pub(crate) fn step(&mut self, a: &[f64]) {
        let (command, telemetry) = match self.base.as_mut() {
            Some(base) => {
                let o = self.inner.observation();
                let command = base.update(&o.reading, &o.request);
                (self.io.command_over(&command, a), base.telemetry())
            }
            None => (self.io.command(a), ControllerTelemetry::default()),
        };
        let before = self.pose();
        self.inner.step(command, telemetry);
        self.estimate();
        if let Some(hit) = self.cones_hit.as_mut() {
            let (s, _) = self.inner.state();
            let (length, width) = self.vehicle_geometry;
            let check = cones_hit(
                &[before.0, s.x_m],
                &[before.1, s.y_m],
                &[before.2, s.yaw_rad],
                length,
                width,
                0.0,
                &self.inner.course().cones,
            );
            for (h, now) in hit.iter_mut().zip(check.hit) {
                *h |= now;
            }
        }
    }

    /// The CG's world x, y (m) and the heading (rad) now.
    fn pose(&self) -> (f64, f64, f64) {
        let (s, _) = self.inner.state();
        (s.x_m, s.y_m, s.yaw_rad)
    }

    /// Turn the steering wheel toward `angle_rad` at most at `rate_limit_radps` from now on
    /// ([`yawlab_sim::Episode::steer`]).
    pub(crate) fn steer(&mut self, angle_rad: f64, rate_limit_radps: f64) {
        self.inner.steer(angle_rad, rate_limit_radps);
    }

    /// Cones hit so far (`None` without `track_cones`).
    pub(crate) fn cones_hit(&self) -> Option<usize> {
        self.cones_hit
            .as_ref()
            .map(|h| h.iter().filter(|x| **x).count())
    }

    /// What a driver sees of the course's path from the car (see [`Episode::path_view`]);
    /// `None` when the course has no path.
    pub(crate) fn path_view(&mut self, distances_m: &[f64]) -> Option<Vec<f64>> {
        let (x, y, yaw) = self.pose();
        let path = self.inner.course().path.as_ref()?;
        let here = path.project_near(x, y, self.path_hint);
        self.path_hint = here.segment;
        let heading_error = wrap_angle(path.heading_at(here.station_m) - yaw);
        let (sin, cos) = yaw.sin_cos();
        let mut out = Vec::with_capacity(4 + distances_m.len());
        out.extend([
            here.station_m,
            path.length_m(),
            here.lateral_m,
            heading_error,
        ]);
        out.extend(distances_m.iter().map(|d| {
            let (px, py) = path.point_at(here.station_m + d);
            -sin * (px - x) + cos * (py - y)
        }));
        Some(out)
    }

    pub(crate) fn ending(&self) -> Option<&'static str> {
        self.inner.ending().map(ending_name)
    }

    pub(crate) fn time_s(&self) -> f64 {
        self.inner.simulated_s()
    }

    pub(crate) fn duration_s(&self) -> f64 {
        self.inner.duration_s()
    }

    /// The maneuver's metrics so far, as dicts.
    pub(crate) fn report<'py>(&self, py: Python<'py>) -> PyResult<Vec<Bound<'py, PyDict>>> {
        self.inner
            .report()
            .metrics
            .into_iter()
            .map(|m| metric_dict(py, &m))
            .collect()
    }

    /// The trace so far.
    pub(crate) fn trace(&self) -> &yawlab_sim::Trace {
        self.inner.trace()
    }
}

/// The base controller `name`, built for `vehicle` with its default parameters and reset;
/// it must run at the episode's control rate `control_rate_hz`.
pub(crate) fn base_controller(
    vehicle: &Vehicle,
    name: Option<&str>,
    control_rate_hz: f64,
) -> PyResult<Option<Box<dyn Controller + Send>>> {
    let Some(name) = name else {
        return Ok(None);
    };
    let mut c = yawlab_controllers::build(name, vehicle, &toml::Table::new())
        .map_err(|e| PyValueError::new_err(format!("base_controller: {e}")))?;
    if (c.rate_hz() - control_rate_hz).abs() > 1e-9 * control_rate_hz {
        return Err(PyValueError::new_err(format!(
            "base_controller {name:?} runs at {} Hz: control_rate_hz must be the same, not {}",
            c.rate_hz(),
            control_rate_hz
        )));
    }
    c.reset();
    Ok(Some(c))
}

/// `angle` wrapped into [-pi, pi), rad.
fn wrap_angle(angle: f64) -> f64 {
    (angle + std::f64::consts::PI).rem_euclid(std::f64::consts::TAU) - std::f64::consts::PI
}

/// A metric as a dict: name, value, unit, criterion (or None), passed (or None).
pub(crate) fn metric_dict<'py>(py: Python<'py>, m: &Metric) -> PyResult<Bound<'py, PyDict>> {
    let d = PyDict::new(py);
    d.set_item("name", &m.name)?;
    d.set_item("value", m.value)?;
    d.set_item("unit", &m.unit)?;
    d.set_item("criterion", &m.criterion)?;
    d.set_item("passed", m.pass)?;
    Ok(d)
}

#[pymethods]
impl Episode {
    /// Start `maneuver` (a catalogue name, e.g. "lane_change", "sine_with_dwell") with the
    /// vehicle preset or TOML file `vehicle`, entry speed `speed_kmh` (the standard's when
    /// None), road friction `mu` or `split_mu` (left, right), the mirror image, a duration
    /// (s), `sensors` "production" (noisy, seeded by `seed`) or "ideal" (true signals and the
    /// true sideslip), the agent's rate `control_rate_hz`, and for the sine with dwell its
    /// amplitude as a multiple of its A (`amplitude_factor`, FMVSS 126: 1.5 to 6.5; 6.5
    /// when None). The trace records every `record_every`-th plant step (0: once per control
    /// period, which bounds a long episode's memory; the metrics then come from that trace).
    /// With `track_cones` the episode counts the cones of the course the car's outline
    /// (body length x width about the CG) passes over (`cones_hit`). With `base_controller`
    /// (a Rust controller's name: "pid", "lqr", "mpc", with its default parameters, run at
    /// `control_rate_hz`) the action is added to that controller's command at every step,
    /// as a residual policy's is: per wheel, a negative value adds braking to the base's,
    /// a positive one takes back the braking the base adds (not its release of the driver's
    /// brake) and drives a wheel with a motor; zeros give the base controller's command.
    #[new]
    #[pyo3(signature = (maneuver, vehicle = "seed_car", *, speed_kmh = None, mu = None,
        split_mu = None, mirrored = false, duration_s = None, sensors = "production", seed = 0,
        control_rate_hz = 100.0, amplitude_factor = None, record_every = 1,
        track_cones = false, base_controller = None))]
    #[allow(clippy::too_many_arguments)]
    fn new(
        maneuver: &str,
        vehicle: &str,
        speed_kmh: Option<f64>,
        mu: Option<f64>,
        split_mu: Option<(f64, f64)>,
        mirrored: bool,
        duration_s: Option<f64>,
        sensors: &str,
        seed: u64,
        control_rate_hz: f64,
        amplitude_factor: Option<f64>,
        record_every: usize,
        track_cones: bool,
        base_controller: Option<String>,
    ) -> PyResult<Self> {
        let car = load_vehicle(vehicle)?;
        let spec = EpisodeSpec {
            maneuver: maneuver.to_string(),
            speed_kmh,
            mu,
            split_mu,
            mirrored,
            duration_s,
            sensors: sensors.to_string(),
            seed,
            control_rate_hz,
            amplitude_factor,
            record_every,
            track_cones,
            base_controller,
        };
        Ok(Self {
            inner: AgentEpisode::new(Arc::new(car), &spec)?,
        })
    }

    /// What the sensors report at this control instant, float64, in the order of
    /// `OBSERVATION`: speed (m/s), yaw rate (rad/s), the single-track model's yaw-rate
    /// reference for the driver's steering at this speed, limited by the road's friction
    /// (rad/s), a_x, a_y (m/s^2), steering-wheel angle (rad), the four wheel speeds (rad/s),
    /// and the sideslip (rad): the true one with ideal sensors, else the controllers'
    /// estimate (a kinematic integration blended with the single-track model's).
    fn observation<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        PyArray1::from_vec(py, self.inner.observation().to_vec())
    }

    /// The plant's true state now: a dict of time_s, speed_mps, yaw_rate_radps,
    /// sideslip_rad, x_m, y_m, yaw_rad (for rewards; an agent should not observe it).
    fn truth<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let (s, _) = self.inner.inner.state();
        let d = PyDict::new(py);
        d.set_item("time_s", s.time_s)?;
        d.set_item("speed_mps", s.speed_mps())?;
        d.set_item("yaw_rate_radps", s.yaw_rate_radps)?;
        d.set_item("sideslip_rad", s.sideslip_rad())?;
        d.set_item("x_m", s.x_m)?;
        d.set_item("y_m", s.y_m)?;
        d.set_item("yaw_rad", s.yaw_rad)?;
        Ok(d)
    }

    /// Apply the action (four finite numbers in [-1, 1], see the class doc) for one control
    /// period. Raises ValueError for a wrong length or a value that is not finite or is
    /// outside [-1, 1].
    fn step(&mut self, action: PyReadonlyArray1<'_, f64>) -> PyResult<()> {
        let a = action
            .as_slice()
            .map_err(|e| PyValueError::new_err(format!("the action must be contiguous: {e}")))?;
        AgentEpisode::check_action(a)?;
        self.inner.step(a);
        Ok(())
    }

    /// Take the steering wheel from the maneuver's driver (who keeps the pedals) for the rest
    /// of the run: from now on it turns toward `steering_wheel_angle_rad` (rad) at most at
    /// `rate_limit_radps` (rad/s), as a steering robot does. Call it before each `step` with
    /// a new target. Raises ValueError for a value that is not finite (or a rate <= 0).
    fn steer(&mut self, steering_wheel_angle_rad: f64, rate_limit_radps: f64) -> PyResult<()> {
        if !steering_wheel_angle_rad.is_finite() {
            return Err(PyValueError::new_err(format!(
                "the steering-wheel angle must be finite, not {steering_wheel_angle_rad}"
            )));
        }
        if !(rate_limit_radps.is_finite() && rate_limit_radps > 0.0) {
            return Err(PyValueError::new_err(format!(
                "the steering rate limit must be finite and > 0 rad/s, not {rate_limit_radps}"
            )));
        }
        self.inner.steer(steering_wheel_angle_rad, rate_limit_radps);
        Ok(())
    }

    /// Cones of the course the car's outline has passed over so far (each counted once);
    /// None unless the episode was made with `track_cones=True`.
    #[getter]
    fn cones_hit(&self) -> Option<usize> {
        self.inner.cones_hit()
    }

    /// What a driver sees of the course's reference path from the car now, float64: the
    /// car's station along the path (m), the path's length (m), the CG's lateral offset from
    /// it (m, positive: left of it), the heading error (the path's heading minus the car's,
    /// rad, in [-pi, pi)), then for each of `distances_m` the lateral position (m, in the
    /// car's axes, positive: left) of the path's point that far ahead of the car's station.
    /// Raises ValueError when the maneuver has no path.
    fn path_view<'py>(
        &mut self,
        py: Python<'py>,
        distances_m: Vec<f64>,
    ) -> PyResult<Bound<'py, PyArray1<f64>>> {
        if let Some(d) = distances_m.iter().find(|d| !d.is_finite()) {
            return Err(PyValueError::new_err(format!(
                "distances must be finite, not {d}"
            )));
        }
        let view = self
            .inner
            .path_view(&distances_m)
            .ok_or_else(|| PyValueError::new_err("the maneuver's course has no path"))?;
        Ok(PyArray1::from_vec(py, view))
    }

    /// True once the run has ended.
    #[getter]
    fn done(&self) -> bool {
        self.inner.inner.done()
    }

    /// How the run ended: "completed" (its duration), "finished" (the maneuver ended it),
    /// "spun", "left_course"; None while it runs.
    #[getter]
    fn ending(&self) -> Option<&'static str> {
        self.inner.ending()
    }

    /// Simulated time, s.
    #[getter]
    fn time_s(&self) -> f64 {
        self.inner.time_s()
    }

    /// The run's longest duration, s (it may end earlier: see `ending`).
    #[getter]
    fn duration_s(&self) -> f64 {
        self.inner.duration_s()
    }

    /// Whether the sensors are ideal (the observation carries the true sideslip).
    #[getter]
    fn ideal_sensors(&self) -> bool {
        !self.inner.io.estimates_sideslip()
    }

    /// The maneuver's metrics on the run so far: a list of dicts with name, value, unit,
    /// criterion (or None) and passed (or None).
    fn report<'py>(&self, py: Python<'py>) -> PyResult<Vec<Bound<'py, PyDict>>> {
        self.inner.report(py)
    }

    /// What is laid out on the ground and the car's size, for drawing: a dict of `cones`
    /// (list of (x, y), m), `boundaries` (list of polylines of (x, y)), `path` (list of (x,
    /// y), or None), `body_length_m`, `body_width_m`.
    fn course<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let c = self.inner.inner.course();
        let d = PyDict::new(py);
        let cones: Vec<(f64, f64)> = c.cones.iter().map(|k| (k.x_m, k.y_m)).collect();
        d.set_item("cones", cones)?;
        d.set_item("boundaries", c.boundaries.clone())?;
        d.set_item("path", c.path.as_ref().map(|p| p.points().to_vec()))?;
        let g = &self.inner.vehicle_geometry;
        d.set_item("body_length_m", g.0)?;
        d.set_item("body_width_m", g.1)?;
        Ok(d)
    }

    /// The trace so far: a dict of channel name -> float64 array (new arrays), one value per
    /// plant step.
    fn trace<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        crate::run::trace_dict(py, self.inner.trace())
    }
}

/// A vehicle preset or TOML file; `VehicleFileError` when it cannot be loaded.
pub(crate) fn load_vehicle(spec: &str) -> PyResult<Vehicle> {
    yawlab_vehicle::load_vehicle(spec).map_err(|e| VehicleFileError::new_err(e.to_string()))
}
