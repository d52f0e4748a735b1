//! The runner: a whole run of a maneuver with a controller, as a loop over an [`Episode`].

use std::time::{Duration, Instant};

use serde::{Deserialize, Serialize};
use yawlab_vehicle::{Road, Vehicle, DEFAULT_STEP_S};

use crate::controller::Controller;
use crate::episode::{Episode, Observation};
use crate::maneuver::{Ending, Maneuver, Metric, Report};
use crate::pacing::PacingReport;
use crate::sensors::SensorModel;
use crate::trace::Trace;

/// How to run.
#[derive(Clone, Debug, PartialEq)]
pub struct RunSettings {
    /// Plant step, s (default 1 ms).
    pub dt_s: f64,
    /// Record every n-th plant step (default 1: every step).
    pub record_every: usize,
    /// A run ends as spun when |sideslip| exceeds this, rad (default 1.0, ~57 deg).
    pub spin_sideslip_rad: f64,
    /// Run on this road instead of the maneuver's.
    pub road: Option<Road>,
    /// Run for this long instead of the maneuver's duration, s.
    pub duration_s: Option<f64>,
    /// What the controller's sensors report (default: production sensors, seed 0).
    pub sensors: SensorModel,
    /// Pace the plant steps to the wall clock at this many times real time (1: real
    /// time; finite, > 0), for software in the loop ([`crate::pacing`]); `None` (the
    /// default): as fast as the machine runs.
    pub pace: Option<f64>,
}

impl Default for RunSettings {
    fn default() -> Self {
        Self {
            dt_s: DEFAULT_STEP_S,
            record_every: 1,
            spin_sideslip_rad: 1.0,
            road: None,
            duration_s: None,
            sensors: SensorModel::default(),
            pace: None,
        }
    }
}

/// How long the controller took.
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct ControllerTiming {
    /// Number of calls.
    pub calls: u64,
    /// Mean time per call, s.
    pub mean_s: f64,
    /// Longest call, s.
    pub max_s: f64,
    /// Median call, s.
    #[serde(default)]
    pub median_s: f64,
    /// 99th percentile of the calls (nearest rank), s.
    #[serde(default)]
    pub p99_s: f64,
}

/// Everything a run produces.
#[derive(Clone, Debug)]
pub struct RunResult {
    /// The recorded channels.
    pub trace: Trace,
    /// The maneuver's metrics and verdict.
    pub report: Report,
    /// Why the run ended.
    pub ending: Ending,
    /// Simulated time, s.
    pub simulated_s: f64,
    /// The run's planned duration, s (the settings' or the maneuver's).
    pub duration_s: f64,
    /// The plant step, s.
    pub dt_s: f64,
    /// Wall-clock time of the run, s.
    pub wall_s: f64,
    /// Controller timing.
    pub controller: ControllerTiming,
    /// The controller's own figures over the run ([`Controller::statistics`]), followed, when
    /// it has any, by what its trace channels show ([`Trace::controller_figures`]).
    pub controller_statistics: Vec<Metric>,
    /// How a paced run ([`RunSettings::pace`]) kept to the wall clock; `None` unpaced.
    pub pacing: Option<PacingReport>,
}

impl RunResult {
    /// What in this run contradicts itself, in words (`None`: nothing): it simulated no
    /// time; it ended `Completed` (its duration ran out) more than a step before its
    /// duration, or `Finished` (the maneuver's own end) after it; it spun or left the course
    /// and still passed; a metric, a controller statistic or a trace sample is not finite.
    pub fn contradiction(&self) -> Option<String> {
        if !(self.simulated_s.is_finite() && self.simulated_s > 0.0) {
            return Some(format!("it simulated {} s", self.simulated_s));
        }
        let step = self.dt_s.max(1e-9);
        match self.ending {
            Ending::Completed if self.simulated_s < self.duration_s - 1.5 * step => {
                return Some(format!(
                    "it ended completed after {} s of its {} s",
                    self.simulated_s, self.duration_s
                ));
            }
            Ending::Finished if self.simulated_s > self.duration_s + 1.5 * step => {
                return Some(format!(
                    "it finished after {} s, beyond its {} s",
                    self.simulated_s, self.duration_s
                ));
            }
            Ending::Spun | Ending::LeftCourse if self.report.passed() == Some(true) => {
                return Some(format!("it ended {:?} and passed", self.ending));
            }
            _ => {}
        }
        if let Some(m) = self
            .report
            .metrics
            .iter()
            .chain(&self.controller_statistics)
            .find(|m| !m.value.is_finite())
        {
            return Some(format!("'{}' is {}", m.name, m.value));
        }
        for name in self.trace.names() {
            if let Some(i) = self.trace.channel(name).iter().position(|v| !v.is_finite()) {
                return Some(format!(
                    "trace channel {name} is {} at sample {i}",
                    self.trace.channel(name)[i]
                ));
            }
        }
        None
    }

    /// Simulated time over wall-clock time.
    pub fn realtime_factor(&self) -> f64 {
        if self.wall_s > 0.0 {
            self.simulated_s / self.wall_s
        } else {
            f64::INFINITY
        }
    }
}

/// Run a maneuver with a controller. Deterministic: the same vehicle, maneuver, controller
/// and settings give bit-identical traces (timing is measured but never fed back). A loop
/// over an [`Episode`], the controller called at each control instant.
pub fn run(
    vehicle: &Vehicle,
    maneuver: &dyn Maneuver,
    controller: &mut dyn Controller,
    settings: &RunSettings,
) -> RunResult {
    controller.reset();
    let mut timing = ControllerTiming::default();
    let mut controller_time = Duration::ZERO;
    let wall = Instant::now();
    let mut episode = Episode::new(vehicle, maneuver, controller.rate_hz(), settings.clone());
    // Every call's time, for the median and p99 (room for the run's calls made up front).
    let expected = (episode.duration_s() * controller.rate_hz()).ceil() as usize + 1;
    let mut calls_s: Vec<f64> = Vec::with_capacity(expected);
    while !episode.done() {
        let Observation { reading, request } = episode.observation();
        let t0 = Instant::now();
        let command = controller.update(&reading, &request);
        let took = t0.elapsed();
        controller_time += took;
        timing.calls += 1;
        timing.max_s = timing.max_s.max(took.as_secs_f64());
        calls_s.push(took.as_secs_f64());
        episode.step(command, controller.telemetry());
    }
    let wall_s = wall.elapsed().as_secs_f64();
    if timing.calls > 0 {
        timing.mean_s = controller_time.as_secs_f64() / timing.calls as f64;
        calls_s.sort_by(f64::total_cmp);
        let rank = |q: f64| {
            calls_s[((q * calls_s.len() as f64).ceil() as usize).clamp(1, calls_s.len()) - 1]
        };
        timing.median_s = rank(0.5);
        timing.p99_s = rank(0.99);
    }
    let duration_s = episode.duration_s();
    let pacing = episode.pacing();
    let (trace, ending, simulated_s) = episode.finish();
    let report = maneuver.evaluate(vehicle, &trace, ending);
    let mut controller_statistics = controller.statistics();
    if !controller_statistics.is_empty() {
        controller_statistics.extend(trace.controller_figures());
    }
    RunResult {
        simulated_s,
        duration_s,
        dt_s: settings.dt_s,
        trace,
        report,
        ending,
        wall_s,
        controller: timing,
        controller_statistics,
        pacing,
    }
}
