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
    /// A road of the caller's (patches of friction, say), overriding `mu` and `split_mu`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub road: Option<Road>,
}

/// Highest entry speed a maneuver takes, km/h (250 km/h, 69 m/s): the fastest yawlab's
/// tests cover (the bench's random sweep draws up to 60 m/s, the near-limit speeds of the
/// catalogue reach 150 km/h); the shipped tire files were measured at about 60 km/h (LONGVL
/// 15-16.7 m/s), and beyond this the plant's 1 ms explicit step meets tire relaxation times
/// (relaxation length over speed) of a few steps.
pub const MAX_SPEED_KMH: f64 = 250.0;

/// Highest road friction multiplier a maneuver takes (1.0 is the road the tire files were
/// measured on; 2 is beyond any road surface).
pub const MAX_MU: f64 = 2.0;

impl ManeuverOptions {
    /// Check the values (the error names the key and the limit): speed finite, > 0 and at
    /// most [`MAX_SPEED_KMH`]; frictions finite, >= 0 and at most [`MAX_MU`]; duration
    /// finite and > 0.
    pub fn check(&self) -> Result<(), String> {
        if let Some(v) = self.speed_kmh {
            if !(v.is_finite() && v > 0.0) {
                return Err(format!(
                    "speed_kmh = {v}: the entry speed must be a finite number > 0"
                ));
            }
            if v > MAX_SPEED_KMH {
                return Err(format!(
                    "speed_kmh = {v}: above {MAX_SPEED_KMH} km/h, the fastest entry speed the \
                     plant and its tire files are validated for"
                ));
            }
        }
        let mu = |key: &str, v: f64| {
            if !(v.is_finite() && (0.0..=MAX_MU).contains(&v)) {
                Err(format!(
                    "{key} = {v}: a road friction multiplier must be a finite number from 0 to \
                     {MAX_MU}"
                ))
            } else {
                Ok(())
            }
        };
        if let Some(v) = self.mu {
            mu("mu", v)?;
        }
        if let Some((l, r)) = self.split_mu {
            mu("split_mu (left)", l)?;
            mu("split_mu (right)", r)?;
        }
        if let Some(road) = &self.road {
            use yawlab_vehicle::Friction;
            match &road.friction {
                Friction::Uniform { mu: m } => mu("road mu", *m)?,
                Friction::SplitMu {
                    mu_left, mu_right, ..
                } => {
                    mu("road mu_left", *mu_left)?;
                    mu("road mu_right", *mu_right)?;
                }
                Friction::Patches { base_mu, patches } => {
                    mu("road base_mu", *base_mu)?;
                    for (i, p) in patches.iter().enumerate() {
                        mu(&format!("road patch {i} mu"), p.mu)?;
                        if !(p.x_min_m <= p.x_max_m && p.y_min_m <= p.y_max_m) {
                            return Err(format!(
                                "road patch {i}: x {}..{} m, y {}..{} m is not a rectangle",
                                p.x_min_m, p.x_max_m, p.y_min_m, p.y_max_m
                            ));
                        }
                    }
                }
            }
            if !road.grade_rad.is_finite() || road.grade_rad.abs() > 0.3 {
                return Err(format!(
                    "road grade_rad = {}: a grade must be finite and within 0.3 rad",
                    road.grade_rad
                ));
            }
        }
        if let Some(d) = self.duration_s {
            if !(d.is_finite() && d > 0.0) {
                return Err(format!(
                    "duration_s = {d}: the duration must be a finite number > 0"
                ));
            }
        }
        Ok(())
    }

    /// Entry speed, m/s, with the standard's `default_kmh` when none is given.
    pub fn speed_mps(&self, default_kmh: f64) -> f64 {
        self.speed_kmh.unwrap_or(default_kmh) / 3.6
    }

    /// The road: the caller's if given, else split-mu if asked, else uniform `mu` (1.0),
    /// mirrored with the maneuver.
    pub fn road(&self) -> Road {
        let road = match (&self.road, self.split_mu) {
            (Some(road), _) => road.clone(),
            (None, Some((l, r))) => Road::split_mu(l, r),
            (None, None) => Road::uniform(self.mu.unwrap_or(1.0)),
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

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn options_beyond_the_plant_are_refused_naming_the_limit() {
        let ok = ManeuverOptions {
            speed_kmh: Some(MAX_SPEED_KMH),
            mu: Some(MAX_MU),
            duration_s: Some(3.0),
            ..ManeuverOptions::default()
        };
        assert_eq!(ok.check(), Ok(()));
        for (o, key) in [
            (
                ManeuverOptions {
                    speed_kmh: Some(1e9),
                    ..ok.clone()
                },
                "250 km/h",
            ),
            (
                ManeuverOptions {
                    speed_kmh: Some(0.0),
                    ..ok.clone()
                },
                "speed_kmh = 0",
            ),
            (
                ManeuverOptions {
                    speed_kmh: Some(f64::NAN),
                    ..ok.clone()
                },
                "speed_kmh = NaN",
            ),
            (
                ManeuverOptions {
                    mu: Some(2.5),
                    ..ok.clone()
                },
                "mu = 2.5",
            ),
            (
                ManeuverOptions {
                    mu: Some(-0.1),
                    ..ok.clone()
                },
                "mu = -0.1",
            ),
            (
                ManeuverOptions {
                    split_mu: Some((1.0, f64::INFINITY)),
                    ..ok.clone()
                },
                "split_mu (right)",
            ),
            (
                ManeuverOptions {
                    duration_s: Some(0.0),
                    ..ok.clone()
                },
                "duration_s = 0",
            ),
        ] {
            let e = o.check().unwrap_err();
            assert!(e.contains(key), "{key}: {e}");
        }
    }
}
