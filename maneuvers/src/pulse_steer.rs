//! PLACEHOLDER: being written.
use yawlab_sim::{Driver, Ending, Maneuver, OpenLoop, Longitudinal, Report, Start, Trace};
use yawlab_vehicle::{Road, Vehicle};
use crate::ManeuverOptions;
/// Placeholder.
pub struct PulseSteer { speed_mps: f64 }
impl PulseSteer {
    /// Placeholder.
    pub fn new(options: &ManeuverOptions) -> Self { Self { speed_mps: options.speed_mps(80.0) } }
}
impl Maneuver for PulseSteer {
    fn name(&self) -> &str { "pulse_steer" }
    fn description(&self) -> String { String::new() }
    fn road(&self) -> Road { Road::uniform(1.0) }
    fn start(&self) -> Start { Start { speed_mps: self.speed_mps, x_m: 0.0, y_m: 0.0, yaw_rad: 0.0 } }
    fn duration_s(&self) -> f64 { 1.0 }
    fn driver(&self, vehicle: &Vehicle) -> Box<dyn Driver> { Box::new(OpenLoop::new(vehicle, |_| 0.0, Longitudinal::Coast)) }
    fn evaluate(&self, _v: &Vehicle, _t: &Trace, _e: Ending) -> Report { Report::default() }
}
