//! The maneuver interface: the driver's inputs, the road, the start, the course and the
//! maneuver's own metrics and pass criteria.

use serde::{Deserialize, Serialize};
use yawlab_vehicle::{Road, Vehicle, VehicleOutputs};

use crate::controller::Controller;
use crate::driver::Driver;
use crate::path::Path;
use crate::runner::RunSettings;
use crate::trace::Trace;

/// How a run starts: the car driving straight at a speed from a pose.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct Start {
    /// Entry speed, m/s.
    pub speed_mps: f64,
    /// World x of the CG, m.
    pub x_m: f64,
    /// World y of the CG, m.
    pub y_m: f64,
    /// Heading, rad.
    pub yaw_rad: f64,
}

impl Start {
    /// Driving straight along world x from the origin at `speed_mps`, m/s.
    pub fn at_origin(speed_mps: f64) -> Self {
        Self {
            speed_mps,
            x_m: 0.0,
            y_m: 0.0,
            yaw_rad: 0.0,
        }
    }
}

/// A cone of a course, at world (x, y), m.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct Cone {
    /// World x, m.
    pub x_m: f64,
    /// World y, m.
    pub y_m: f64,
}

/// What is laid out on the ground, for checks, recordings and plots.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct Course {
    /// Cones.
    pub cones: Vec<Cone>,
    /// Lane boundary lines (each a polyline of world points), m.
    pub boundaries: Vec<Vec<(f64, f64)>>,
    /// The reference path the driver follows, if any.
    pub path: Option<Path>,
}

/// One number a maneuver reports, with its unit and, where the standard has one, its limit
/// and verdict.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Metric {
    /// Name, e.g. "peak lateral acceleration".
    pub name: String,
    /// Value, in `unit`.
    pub value: f64,
    /// Unit, e.g. "m/s^2".
    pub unit: String,
    /// The criterion, in words (e.g. "<= 0.35 of the first peak"), if there is one.
    pub criterion: Option<String>,
    /// Whether the criterion is met (`None`: no criterion).
    pub pass: Option<bool>,
}

impl Metric {
    /// A metric without a criterion.
    pub fn info(name: &str, value: f64, unit: &str) -> Self {
        Self {
            name: name.into(),
            value,
            unit: unit.into(),
            criterion: None,
            pass: None,
        }
    }

    /// The failing "run completed" check a maneuver adds when a run ended early;
    /// `criterion` says what completing means for it.
    pub fn incomplete(criterion: &str) -> Self {
        Self::check("run completed", 0.0, "", criterion, false)
    }

    /// A metric with a criterion and its verdict.
    pub fn check(name: &str, value: f64, unit: &str, criterion: &str, pass: bool) -> Self {
        Self {
            name: name.into(),
            value,
            unit: unit.into(),
            criterion: Some(criterion.into()),
            pass: Some(pass),
        }
    }
}

/// A maneuver's verdict on one run.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct Report {
    /// The metrics, in the order the standard lists them.
    pub metrics: Vec<Metric>,
}

impl Report {
    /// Passed when every metric with a criterion passed (`None` when there is none).
    pub fn passed(&self) -> Option<bool> {
        let verdicts: Vec<bool> = self.metrics.iter().filter_map(|m| m.pass).collect();
        if verdicts.is_empty() {
            None
        } else {
            Some(verdicts.iter().all(|p| *p))
        }
    }
}

/// Why a run ended.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub enum Ending {
    /// It ran for the maneuver's duration.
    Completed,
    /// The car spun (sideslip beyond the runner's limit).
    Spun,
    /// The car left the course (the maneuver said so).
    LeftCourse,
    /// The maneuver ended itself early (e.g. the car stopped).
    Finished,
}

/// What the runner knows of a plant step's state besides the vehicle's signals, for
/// [`Maneuver::check_end`] (computed once, shared with the trace).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct SampleContext {
    /// Signed distance of the CG from the course's path ([`Course::path`]), m (positive: left
    /// of it); `None` when the course has no path.
    pub path_lateral_m: Option<f64>,
}

/// A standard maneuver.
pub trait Maneuver: Send + Sync {
    /// Name, as chosen on the command line.
    fn name(&self) -> &str;
    /// One line on what it is (standard and variant).
    fn description(&self) -> String;
    /// The road it runs on.
    fn road(&self) -> Road;
    /// How the run starts.
    fn start(&self) -> Start;
    /// Longest duration, s.
    fn duration_s(&self) -> f64;
    /// A driver for this maneuver in `vehicle`.
    fn driver(&self, vehicle: &Vehicle) -> Box<dyn Driver>;
    /// What is laid out on the ground.
    fn course(&self) -> Course {
        Course::default()
    }
    /// Ends the run early when this returns an ending (called at every plant step, with the
    /// signals at the step's state and what the runner found of it).
    fn check_end(&self, _outputs: &VehicleOutputs, _sample: &SampleContext) -> Option<Ending> {
        None
    }
    /// The maneuver's metrics and verdict on a run's trace.
    fn evaluate(&self, vehicle: &Vehicle, trace: &Trace, ending: Ending) -> Report;
    /// The maneuver's full multi-run procedure (a calibration, an amplitude or speed
    /// series), if it has one: the report of the whole procedure, whose verdict is the
    /// standard's. `None` (the default) for single-run maneuvers.
    fn series_report(
        &self,
        _vehicle: &Vehicle,
        _controller: &mut dyn Controller,
        _settings: &RunSettings,
    ) -> Option<Report> {
        None
    }
}
