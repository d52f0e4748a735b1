//! Monte Carlo draws: what changes from one sample of a cell to the next.
//!
//! A sampled grid (`samples = N`) runs each cell N times. Sample `i` of a cell runs with its
//! own [`Draw`]: the production sensors' seed (noise, offsets, drift), the controller's model
//! mismatch (the car it is built for differs from the plant in mass, yaw inertia, CG position
//! and tire cornering stiffness, and it is told a friction off the road's) and the plant's
//! own variation (its mass and its tires' cornering stiffness off the nominal car's). Each
//! quantity is uniform over its [`Range`] of [`Variation`].
//!
//! A draw is a pure function of the grid's seed, the cell's condition (maneuver, vehicle,
//! road, speed: not the controller, so that every controller of a condition meets the same
//! cars and sensors, and their samples compare pairwise) and the sample's index: results do
//! not depend on the number of threads, the order of the cells or the engine that runs them.

use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use serde::{Deserialize, Serialize};
use yawlab_tire::Tire;
use yawlab_vehicle::{Vehicle, VehicleParams};

/// A closed interval `[min, max]` a quantity is drawn from, uniformly.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(from = "[f64; 2]", into = "[f64; 2]")]
pub struct Range {
    /// Lower end.
    pub min: f64,
    /// Upper end.
    pub max: f64,
}

impl From<[f64; 2]> for Range {
    fn from([min, max]: [f64; 2]) -> Self {
        Self { min, max }
    }
}

impl From<Range> for [f64; 2] {
    fn from(r: Range) -> Self {
        [r.min, r.max]
    }
}

impl Range {
    /// `[-half, half]`.
    pub const fn symmetric(half: f64) -> Self {
        Self {
            min: -half,
            max: half,
        }
    }

    /// A value from the range: `min` + u (`max` - `min`), u uniform in [0, 1).
    fn draw(self, rng: &mut ChaCha8Rng) -> f64 {
        let u: f64 = rng.random();
        self.min + u * (self.max - self.min)
    }
}

/// The ranges of a sampled grid's draws (the `[variation]` table of a grid file, every key
/// optional). Shares are fractions of the nominal value (0.1 = 10 %).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct Variation {
    /// The controller's car: its mass off the plant's, share (default +-10 %).
    pub controller_mass_share: Range,
    /// Its yaw inertia off the plant's, share (default +-15 %).
    pub controller_yaw_inertia_share: Range,
    /// Its CG off the plant's, forward, m (default +-5 cm).
    pub controller_cg_forward_m: Range,
    /// Its tires' cornering stiffness off the plant's, share, through the tires' scaling
    /// (LKY of the Magic Formulas, A3 of PAC89; default +-15 %).
    pub controller_cornering_stiffness_share: Range,
    /// The friction the controller is told (its `mu`: the largest it assumes) off the road's
    /// highest, dimensionless (default +-0.2; the result kept within the parameter's range,
    /// 0.05-2).
    pub controller_mu: Range,
    /// The plant's mass off the nominal car's (load), share, its inertias scaled with it
    /// (default +-5 %).
    pub plant_mass_share: Range,
    /// The plant's tires' cornering stiffness off the nominal, share (default +-5 %).
    pub plant_cornering_stiffness_share: Range,
}

impl Default for Variation {
    fn default() -> Self {
        Self {
            controller_mass_share: Range::symmetric(0.10),
            controller_yaw_inertia_share: Range::symmetric(0.15),
            controller_cg_forward_m: Range::symmetric(0.05),
            controller_cornering_stiffness_share: Range::symmetric(0.15),
            controller_mu: Range::symmetric(0.2),
            plant_mass_share: Range::symmetric(0.05),
            plant_cornering_stiffness_share: Range::symmetric(0.05),
        }
    }
}

impl Variation {
    /// The ranges by key, in the order they are drawn.
    fn ranges(&self) -> [(&'static str, Range); 7] {
        [
            ("controller_mass_share", self.controller_mass_share),
            (
                "controller_yaw_inertia_share",
                self.controller_yaw_inertia_share,
            ),
            ("controller_cg_forward_m", self.controller_cg_forward_m),
            (
                "controller_cornering_stiffness_share",
                self.controller_cornering_stiffness_share,
            ),
            ("controller_mu", self.controller_mu),
            ("plant_mass_share", self.plant_mass_share),
            (
                "plant_cornering_stiffness_share",
                self.plant_cornering_stiffness_share,
            ),
        ]
    }

    /// Check every range: finite ends, `min <= max`, and shares above -1 (a mass, an
    /// inertia or a stiffness must stay positive); the error names the key
    /// (`variation.KEY`) and its values.
    pub fn check(&self) -> Result<(), String> {
        for (key, r) in self.ranges() {
            if !r.min.is_finite() || !r.max.is_finite() {
                return Err(format!(
                    "variation.{key} = [{}, {}]: both ends must be finite numbers",
                    r.min, r.max
                ));
            }
            if r.min > r.max {
                return Err(format!(
                    "variation.{key} = [{}, {}]: min is greater than max",
                    r.min, r.max
                ));
            }
            if key.ends_with("_share") && r.min <= -1.0 {
                return Err(format!(
                    "variation.{key} = [{}, {}]: a share must stay above -1 (the quantity \
                     must stay positive)",
                    r.min, r.max
                ));
            }
        }
        Ok(())
    }
}

/// One sample's draw (kept in `results.json` with its run).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Draw {
    /// The sample's index in its cell (0-based).
    pub sample: u32,
    /// Seed of the production sensors' noise.
    pub sensor_seed: u64,
    /// The controller's car off the plant: mass, share.
    pub controller_mass_share: f64,
    /// Yaw inertia, share.
    pub controller_yaw_inertia_share: f64,
    /// CG forward, m.
    pub controller_cg_forward_m: f64,
    /// Tire cornering stiffness, share.
    pub controller_cornering_stiffness_share: f64,
    /// The friction the controller is told, off the road's highest.
    pub controller_mu_offset: f64,
    /// The plant off the nominal car: mass (and inertias), share.
    pub plant_mass_share: f64,
    /// Tire cornering stiffness, share.
    pub plant_cornering_stiffness_share: f64,
}

/// FNV-1a, 64 bit: a hash of the condition that is the same on every platform and build.
fn fnv1a(text: &str) -> u64 {
    text.bytes().fold(0xcbf2_9ce4_8422_2325, |h, b| {
        (h ^ u64::from(b)).wrapping_mul(0x0100_0000_01b3)
    })
}

impl Draw {
    /// The draw of sample `sample` of the cell whose condition is `condition` (the cell's
    /// maneuver, vehicle, road and speed, e.g. `lane_change/seed_car/dry/nominal`) in a grid
    /// of seed `seed`.
    pub fn of(seed: u64, condition: &str, sample: u32, variation: &Variation) -> Self {
        let mut key = [0u8; 32];
        key[..8].copy_from_slice(&seed.to_le_bytes());
        key[8..16].copy_from_slice(&fnv1a(condition).to_le_bytes());
        key[16..20].copy_from_slice(&sample.to_le_bytes());
        let mut rng = ChaCha8Rng::from_seed(key);
        let sensor_seed: u64 = rng.random();
        let [m, i, cg, cs, mu, pm, pcs] = variation.ranges().map(|(_, r)| r.draw(&mut rng));
        Self {
            sample,
            sensor_seed,
            controller_mass_share: m,
            controller_yaw_inertia_share: i,
            controller_cg_forward_m: cg,
            controller_cornering_stiffness_share: cs,
            controller_mu_offset: mu,
            plant_mass_share: pm,
            plant_cornering_stiffness_share: pcs,
        }
    }

    /// The plant of this sample, from the nominal car's parts (its parameters and its front
    /// and rear tires as read): mass and the three inertias scaled by `1 +
    /// plant_mass_share`, the tires' cornering stiffness by `1 +
    /// plant_cornering_stiffness_share`.
    pub fn plant(&self, parts: &(VehicleParams, Tire, Tire)) -> Result<Vehicle, String> {
        let (p, front, rear) = parts;
        let mut p = p.clone();
        let k = 1.0 + self.plant_mass_share;
        p.mass.mass_kg *= k;
        p.mass.yaw_inertia_kgm2 *= k;
        p.mass.roll_inertia_kgm2 *= k;
        p.mass.pitch_inertia_kgm2 *= k;
        let c = 1.0 + self.plant_cornering_stiffness_share;
        Vehicle::new(
            p,
            front.clone().with_cornering_stiffness_scaled(c),
            rear.clone().with_cornering_stiffness_scaled(c),
        )
        .map_err(|e| format!("the sample's plant: {e}"))
    }

    /// The car the controller is built for: this sample's plant with the controller's
    /// mismatch on top (mass, yaw inertia, CG forward, tire cornering stiffness).
    pub fn controller_car(&self, parts: &(VehicleParams, Tire, Tire)) -> Result<Vehicle, String> {
        let (p, front, rear) = parts;
        let mut p = p.clone();
        let k = 1.0 + self.plant_mass_share;
        p.mass.mass_kg *= k * (1.0 + self.controller_mass_share);
        p.mass.yaw_inertia_kgm2 *= k * (1.0 + self.controller_yaw_inertia_share);
        p.mass.roll_inertia_kgm2 *= k;
        p.mass.pitch_inertia_kgm2 *= k;
        // Forward: farther from the rear axle.
        p.geometry.cg_to_rear_axle_m += self.controller_cg_forward_m;
        let c = (1.0 + self.plant_cornering_stiffness_share)
            * (1.0 + self.controller_cornering_stiffness_share);
        Vehicle::new(
            p,
            front.clone().with_cornering_stiffness_scaled(c),
            rear.clone().with_cornering_stiffness_scaled(c),
        )
        .map_err(|e| format!("the sample's controller model: {e}"))
    }

    /// The friction the controller is told on a road whose highest friction is `road_mu`,
    /// within the `mu` parameter's range (0.05-2).
    pub fn controller_mu(&self, road_mu: f64) -> f64 {
        (road_mu + self.controller_mu_offset).clamp(0.05, 2.0)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_draw_is_a_function_of_seed_condition_and_sample() {
        let v = Variation::default();
        let a = Draw::of(7, "lane_change/seed_car/dry/nominal", 3, &v);
        assert_eq!(a, Draw::of(7, "lane_change/seed_car/dry/nominal", 3, &v));
        assert_ne!(a, Draw::of(8, "lane_change/seed_car/dry/nominal", 3, &v));
        assert_ne!(a, Draw::of(7, "lane_change/seed_car/wet/nominal", 3, &v));
        assert_ne!(a, Draw::of(7, "lane_change/seed_car/dry/nominal", 4, &v));
        assert_eq!(a.sample, 3);
    }

    #[test]
    fn draws_fill_their_ranges_uniformly() {
        let v = Variation::default();
        let n = 4000;
        let draws: Vec<Draw> = (0..n).map(|i| Draw::of(0, "c", i, &v)).collect();
        let mass: Vec<f64> = draws.iter().map(|d| d.controller_mass_share).collect();
        assert!(mass.iter().all(|m| (-0.1..0.1).contains(m)));
        // Uniform on [-0.1, 0.1]: mean 0 (standard error 0.1 / sqrt(3 n) = 0.0009), a
        // quarter of the draws in each quarter of the range (+-3 standard errors).
        let mean = mass.iter().sum::<f64>() / n as f64;
        assert!(mean.abs() < 0.003, "{mean}");
        let lowest_quarter = mass.iter().filter(|m| **m < -0.05).count() as f64 / n as f64;
        assert!((lowest_quarter - 0.25).abs() < 0.021, "{lowest_quarter}");
        let mu: Vec<f64> = draws.iter().map(|d| d.controller_mu_offset).collect();
        assert!(mu.iter().all(|m| (-0.2..0.2).contains(m)));
        // The sensor seeds differ.
        let mut seeds: Vec<u64> = draws.iter().map(|d| d.sensor_seed).collect();
        seeds.sort_unstable();
        seeds.dedup();
        assert_eq!(seeds.len(), n as usize);
    }

    #[test]
    fn bad_ranges_are_refused_by_key() {
        let v = Variation {
            controller_mu: Range { min: 0.3, max: 0.1 },
            ..Variation::default()
        };
        let e = v.check().unwrap_err();
        assert!(
            e.contains("variation.controller_mu") && e.contains("min is greater"),
            "{e}"
        );
        let v = Variation {
            plant_mass_share: Range {
                min: f64::NAN,
                max: 0.1,
            },
            ..Variation::default()
        };
        assert!(v
            .check()
            .unwrap_err()
            .contains("variation.plant_mass_share"));
        let v = Variation {
            controller_mass_share: Range {
                min: -1.0,
                max: 0.0,
            },
            ..Variation::default()
        };
        assert!(v.check().unwrap_err().contains("above -1"));
        assert!(Variation::default().check().is_ok());
    }

    #[test]
    fn the_plant_and_the_controller_car_carry_the_draw() {
        let parts = yawlab_vehicle::load_vehicle_parts("sedan").unwrap();
        let nominal = Vehicle::new(parts.0.clone(), parts.1.clone(), parts.2.clone()).unwrap();
        let d = Draw {
            sample: 0,
            sensor_seed: 1,
            controller_mass_share: 0.1,
            controller_yaw_inertia_share: -0.15,
            controller_cg_forward_m: 0.05,
            controller_cornering_stiffness_share: 0.15,
            controller_mu_offset: -0.2,
            plant_mass_share: 0.05,
            plant_cornering_stiffness_share: 0.0,
        };
        let plant = d.plant(&parts).unwrap();
        let model = d.controller_car(&parts).unwrap();
        let m0 = nominal.params().mass.mass_kg;
        assert!((plant.params().mass.mass_kg / m0 - 1.05).abs() < 1e-12);
        assert!((model.params().mass.mass_kg / m0 - 1.05 * 1.1).abs() < 1e-12);
        let i0 = nominal.params().mass.yaw_inertia_kgm2;
        assert!((model.params().mass.yaw_inertia_kgm2 / i0 - 1.05 * 0.85).abs() < 1e-12);
        let b0 = nominal.params().geometry.cg_to_rear_axle_m;
        assert!((model.params().geometry.cg_to_rear_axle_m - b0 - 0.05).abs() < 1e-12);
        assert_eq!(plant.params().geometry.cg_to_rear_axle_m, b0);
        assert!((d.controller_mu(0.3) - 0.1).abs() < 1e-12);
        assert_eq!(d.controller_mu(0.1), 0.05);
    }
}
