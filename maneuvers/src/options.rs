//! Options every maneuver takes: speed, road friction, direction.

use serde::{Deserialize, Serialize};
use yawlab_vehicle::Road;

/// How to configure a maneuver (each field `None` / false: the standard's value).
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct ManeuverOptions {
    /// Entry speed, km/h (the standard's when `None`).
    pub speed_kmh: Option<f64>,
    /// Uniform road friction multiplier (1.0 when `None`).
    pub mu: Option<f64>,
    /// Split-mu road (left, right) friction, overriding `mu`.
    pub split_mu: Option<(f64, f64)>,
    /// Run the mirror image (right-hand version of a left-hand maneuver).
    pub mirrored: bool,
    /// Duration, s (the maneuver's own when `None`).
    pub duration_s: Option<f64>,
    /// Body width of the vehicle b, m, for courses sized from it (ISO 3888 gates); `None`:
    /// the lane change's default width until the maneuver sees the vehicle.
    #[serde(default)]
    pub body_width_m: Option<f64>,
}

impl ManeuverOptions {
    /// Entry speed, m/s, with the standard's `default_kmh` when none is given.
    pub fn speed_mps(&self, default_kmh: f64) -> f64 {
        self.speed_kmh.unwrap_or(default_kmh) / 3.6
    }

    /// The road: split-mu if asked, else uniform `mu` (1.0), mirrored with the maneuver.
    pub fn road(&self) -> Road {
        let road = match self.split_mu {
            Some((l, r)) => Road::split_mu(l, r),
            None => Road::uniform(self.mu.unwrap_or(1.0)),
        };
        if self.mirrored {
            road.mirrored()
        } else {
            road
        }
    }

    /// +1, or -1 for the mirrored maneuver: multiply lateral offsets and steering by it.
    pub fn side(&self) -> f64 {
        if self.mirrored {
            -1.0
        } else {
            1.0
        }
    }
}
