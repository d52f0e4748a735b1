//! What the harness's tests share: a small maneuver.

use yawlab_sim::{Driver, Ending, Longitudinal, Maneuver, Metric, OpenLoop, Report, Start, Trace};
use yawlab_vehicle::{Road, Vehicle};

/// A steering sine at 0.5 Hz with the speed held: enough to exercise every channel.
pub struct Weave {
    /// Steering-wheel amplitude, rad.
    pub amplitude_rad: f64,
    /// Road friction.
    pub mu: f64,
}

impl Maneuver for Weave {
    fn name(&self) -> &str {
        "weave"
    }
    fn description(&self) -> String {
        "test weave".into()
    }
    fn road(&self) -> Road {
        Road::uniform(self.mu)
    }
    fn start(&self) -> Start {
        Start::at_origin(20.0)
    }
    fn duration_s(&self) -> f64 {
        3.0
    }
    fn driver(&self, vehicle: &Vehicle) -> Box<dyn Driver> {
        let a = self.amplitude_rad;
        Box::new(OpenLoop::new(
            vehicle,
            move |t| a * (std::f64::consts::PI * t).sin(),
            Longitudinal::HoldSpeed(20.0),
        ))
    }
    fn evaluate(&self, _vehicle: &Vehicle, trace: &Trace, _ending: Ending) -> Report {
        let peak = yawlab_sim::signal::peak_abs(trace.channel("ay_mps2"));
        Report {
            metrics: vec![Metric::info("peak a_y", peak, "m/s^2")],
        }
    }
}
