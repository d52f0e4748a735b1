//! PLACEHOLDER: being written.
use yawlab_sim::{Driver, Ending, Maneuver, OpenLoop, Longitudinal, Report, Start, Trace};
use yawlab_vehicle::{Road, Vehicle};
use crate::ManeuverOptions;
/// Placeholder.
pub struct LaneChange { speed_mps: f64 }
impl LaneChange {
    /// Placeholder.
    pub fn iso_3888_1(options: &ManeuverOptions) -> Self { Self { speed_mps: options.speed_mps(80.0) } }
    /// Placeholder.
    pub fn iso_3888_2(options: &ManeuverOptions) -> Self { Self { speed_mps: options.speed_mps(80.0) } }
}
impl Maneuver for LaneChange {
    fn name(&self) -> &str { "lane_change" }
    fn description(&self) -> String { String::new() }
    fn road(&self) -> Road { Road::uniform(1.0) }
    fn start(&self) -> Start { Start { speed_mps: self.speed_mps, x_m: 0.0, y_m: 0.0, yaw_rad: 0.0 } }
    fn duration_s(&self) -> f64 { 1.0 }
    fn driver(&self, vehicle: &Vehicle) -> Box<dyn Driver> { Box::new(OpenLoop::new(vehicle, |_| 0.0, Longitudinal::Coast)) }
    fn evaluate(&self, _v: &Vehicle, _t: &Trace, _e: Ending) -> Report { Report::default() }
}
