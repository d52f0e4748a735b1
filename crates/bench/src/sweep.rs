//! The random robustness sweep (`bench --random N`): whole scenarios drawn at random, each
//! run once, to show that nothing the harness accepts makes it panic, produce a NaN or end
//! a run in a way its metrics contradict.
//!
//! Scenario `i` of a sweep with seed `s` is a pure function of `(s, i)`: a preset vehicle, a
//! catalogue maneuver (its single trace run) and a registry controller, each uniform; an
//! entry speed uniform in (0, 60] m/s; the mirror image or not; a road, a third each
//! uniform (friction 0.05-1.5), split (each side 0.05-1.5) or patchy (a base friction and
//! one to four rectangles of other friction, 2-60 m long, full width or 1-6 m wide bands);
//! and a sample's [`Draw`] (sensor seed, the controller's model mismatch, the plant's
//! variation) with the default [`Variation`]. Each run is checked with
//! [`yawlab_sim::RunResult::contradiction`]; a panic is caught and reported.

use std::collections::BTreeMap;
use std::panic::{catch_unwind, AssertUnwindSafe};

use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use rayon::prelude::*;
use serde::{Deserialize, Serialize};
use yawlab_maneuvers::ManeuverOptions;
use yawlab_sim::{RunSettings, SensorModel};
use yawlab_vehicle::{Friction, FrictionPatch, Road};

use crate::runner::{panic_message, GridVehicle};
use crate::summary::{ending_name, run_full};
use crate::variation::{Draw, Variation};

/// Highest entry speed of the sweep, m/s.
pub const MAX_SPEED_MPS: f64 = 60.0;

/// Friction range of the sweep's roads.
pub const MU_RANGE: (f64, f64) = (0.05, 1.5);

/// One drawn scenario.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Scenario {
    /// Its index in the sweep.
    pub index: u32,
    /// A preset vehicle.
    pub vehicle: String,
    /// A catalogue maneuver.
    pub maneuver: String,
    /// A registry controller.
    pub controller: String,
    /// Entry speed, m/s.
    pub speed_mps: f64,
    /// The mirror image of the maneuver.
    pub mirrored: bool,
    /// The road.
    pub road: Road,
    /// Sensor seed, model mismatch and plant variation.
    pub draw: Draw,
}

fn uniform(rng: &mut ChaCha8Rng, (lo, hi): (f64, f64)) -> f64 {
    lo + rng.random::<f64>() * (hi - lo)
}

fn pick<T: Clone>(rng: &mut ChaCha8Rng, items: &[T]) -> T {
    items[rng.random_range(0..items.len())].clone()
}

impl Scenario {
    /// Scenario `index` of the sweep with seed `seed`.
    pub fn of(seed: u64, index: u32) -> Self {
        let mut key = [0u8; 32];
        key[..8].copy_from_slice(&seed.to_le_bytes());
        key[8..12].copy_from_slice(&index.to_le_bytes());
        key[12..18].copy_from_slice(b"random");
        let mut rng = ChaCha8Rng::from_seed(key);
        let vehicle = pick(&mut rng, yawlab_vehicle::preset_names()).to_string();
        let maneuver = pick(&mut rng, &yawlab_maneuvers::names()).to_string();
        let controller = pick(&mut rng, &yawlab_controllers::names()).to_string();
        // (0, 60]: never 0, which no maneuver takes.
        let speed_mps = MAX_SPEED_MPS * (1.0 - rng.random::<f64>());
        let mirrored = rng.random::<bool>();
        let road = match rng.random_range(0..3) {
            0 => Road::uniform(uniform(&mut rng, MU_RANGE)),
            1 => Road::split_mu(uniform(&mut rng, MU_RANGE), uniform(&mut rng, MU_RANGE)),
            _ => {
                let base_mu = uniform(&mut rng, MU_RANGE);
                let patches = (0..rng.random_range(1..=4))
                    .map(|_| {
                        let x = uniform(&mut rng, (0.0, 250.0));
                        let length = uniform(&mut rng, (2.0, 60.0));
                        // Full width: 100 m either side (finite, so results.json reads
                        // back; JSON has no infinity).
                        let (y_min_m, y_max_m) = if rng.random::<bool>() {
                            (-100.0, 100.0)
                        } else {
                            let y = uniform(&mut rng, (-6.0, 4.0));
                            (y, y + uniform(&mut rng, (1.0, 6.0)))
                        };
                        FrictionPatch {
                            x_min_m: x,
                            x_max_m: x + length,
                            y_min_m,
                            y_max_m,
                            mu: uniform(&mut rng, MU_RANGE),
                        }
                    })
                    .collect();
                Road {
                    friction: Friction::Patches { base_mu, patches },
                    grade_rad: 0.0,
                }
            }
        };
        let draw = Draw::of(
            seed,
            &format!("random/{index}"),
            index,
            &Variation::default(),
        );
        Self {
            index,
            vehicle,
            maneuver,
            controller,
            speed_mps,
            mirrored,
            road,
            draw,
        }
    }

    /// The road's highest friction (what the controller is told, give or take its draw).
    fn highest_mu(&self) -> f64 {
        match &self.road.friction {
            Friction::Uniform { mu } => *mu,
            Friction::SplitMu {
                mu_left, mu_right, ..
            } => mu_left.max(*mu_right),
            Friction::Patches { base_mu, patches } => {
                patches.iter().map(|p| p.mu).fold(*base_mu, f64::max)
            }
        }
    }
}

/// How one scenario went.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct SweepRecord {
    /// What was run.
    pub scenario: Scenario,
    /// Its ending (`completed`, `spun`, `left_course`, `finished`), or `refused` (the
    /// options or the controller were refused with a reason), `panicked`.
    pub ending: String,
    /// Its verdict, when it ran and has criteria.
    pub passed: Option<bool>,
    /// Simulated time, s.
    pub simulated_s: f64,
    /// What went wrong: the refusal's reason, the panic's message, or the contradiction
    /// between the run's ending and its metrics.
    pub problem: Option<String>,
}

fn run_scenario(s: &Scenario, vehicles: &BTreeMap<String, GridVehicle>) -> SweepRecord {
    let record = |ending: &str, passed, simulated_s, problem| SweepRecord {
        scenario: s.clone(),
        ending: ending.into(),
        passed,
        simulated_s,
        problem,
    };
    let loaded = &vehicles[&s.vehicle];
    let attempt = catch_unwind(AssertUnwindSafe(|| -> Result<SweepRecord, String> {
        let plant = s.draw.plant(&loaded.parts)?;
        let model = s.draw.controller_car(&loaded.parts)?;
        let mut config = toml::Table::new();
        if yawlab_controllers::params(&s.controller)
            .is_some_and(|p| p.iter().any(|x| x.key == "mu"))
        {
            config.insert(
                "mu".into(),
                toml::Value::Float(s.draw.controller_mu(s.highest_mu())),
            );
        }
        let mut controller =
            yawlab_controllers::build(&s.controller, &model, &config).map_err(|e| e.to_string())?;
        let options = ManeuverOptions {
            speed_kmh: Some(s.speed_mps * 3.6),
            mirrored: s.mirrored,
            body_width_m: Some(plant.params().geometry.body_width_m),
            road: Some(s.road.clone()),
            ..ManeuverOptions::default()
        };
        options.check()?;
        let maneuver = yawlab_maneuvers::build(&s.maneuver, &options)
            .ok_or_else(|| format!("no maneuver {}", s.maneuver))?;
        let settings = RunSettings {
            sensors: SensorModel::production(s.draw.sensor_seed),
            ..RunSettings::default()
        };
        let r = run_full(&plant, &*maneuver, &mut *controller, &settings, true);
        Ok(record(
            ending_name(r.ending),
            r.report.passed(),
            r.simulated_s,
            r.contradiction(),
        ))
    }));
    match attempt {
        Ok(Ok(r)) => r,
        Ok(Err(reason)) => record("refused", None, 0.0, Some(reason)),
        Err(panic) => record("panicked", None, 0.0, Some(panic_message(&*panic))),
    }
}

/// Run scenarios `0..n` of the sweep with seed `seed` on `jobs` threads (0: one per core),
/// calling `progress` with each record and the number done; the records in index order.
pub fn run_sweep(
    n: u32,
    seed: u64,
    jobs: usize,
    progress: &(dyn Fn(&SweepRecord, usize) + Sync),
) -> Result<Vec<SweepRecord>, String> {
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(jobs)
        .build()
        .map_err(|e| format!("cannot start {jobs} threads: {e}"))?;
    let mut vehicles = BTreeMap::new();
    for name in yawlab_vehicle::preset_names() {
        vehicles.insert(name.to_string(), GridVehicle::load(name)?);
    }
    let done = std::sync::atomic::AtomicUsize::new(0);
    Ok(pool.install(|| {
        (0..n)
            .into_par_iter()
            .map(|i| {
                let r = run_scenario(&Scenario::of(seed, i), &vehicles);
                let k = done.fetch_add(1, std::sync::atomic::Ordering::Relaxed) + 1;
                progress(&r, k);
                r
            })
            .collect()
    }))
}

/// The sweep's report: the count of each ending, and every run with a problem.
pub fn markdown(records: &[SweepRecord], seed: u64, wall_s: f64) -> String {
    use std::fmt::Write;
    let mut endings: BTreeMap<&str, usize> = BTreeMap::new();
    for r in records {
        *endings.entry(r.ending.as_str()).or_default() += 1;
    }
    let problems: Vec<&SweepRecord> = records.iter().filter(|r| r.problem.is_some()).collect();
    let mut md = String::new();
    let _ = writeln!(
        md,
        "# yawlab random robustness sweep\n\n{} scenarios, seed {seed}, in {wall_s:.0} s \
         (single runs; preset, maneuver, controller, speed 0-60 m/s, friction {}-{} uniform, \
         split or patchy, mirrored or not, sensor seed, model mismatch and plant variation \
         drawn for each).\n\n| ending | runs |\n|---|---|",
        records.len(),
        MU_RANGE.0,
        MU_RANGE.1
    );
    for (e, n) in &endings {
        let _ = writeln!(md, "| {e} | {n} |");
    }
    let passed = records.iter().filter(|r| r.passed == Some(true)).count();
    let failed = records.iter().filter(|r| r.passed == Some(false)).count();
    let _ = writeln!(
        md,
        "\n{passed} passed their maneuver's criteria, {failed} failed them, the rest have \
         none.\n\n## Problems\n\n{} runs with a problem (a refusal, a panic, or an ending its \
         metrics contradict).\n",
        problems.len()
    );
    if !problems.is_empty() {
        let _ = writeln!(md, "| scenario | vehicle | maneuver | controller | speed (m/s) | ending | problem |\n|---|---|---|---|---|---|---|");
        for r in problems {
            let s = &r.scenario;
            let _ = writeln!(
                md,
                "| {} | {} | {} | {} | {:.2} | {} | {} |",
                s.index,
                s.vehicle,
                s.maneuver,
                s.controller,
                s.speed_mps,
                r.ending,
                r.problem
                    .as_deref()
                    .unwrap_or("")
                    .replace('|', "\\|")
                    .replace('\n', " ")
            );
        }
    }
    md
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn scenarios_are_functions_of_seed_and_index_and_cover_the_ranges() {
        assert_eq!(Scenario::of(3, 17), Scenario::of(3, 17));
        assert_ne!(Scenario::of(3, 17), Scenario::of(4, 17));
        let all: Vec<Scenario> = (0..600).map(|i| Scenario::of(0, i)).collect();
        assert!(all
            .iter()
            .all(|s| s.speed_mps > 0.0 && s.speed_mps <= MAX_SPEED_MPS));
        for name in yawlab_maneuvers::names() {
            assert!(all.iter().any(|s| s.maneuver == name), "{name}");
        }
        for kind in ["uniform", "split", "patches"] {
            assert!(
                all.iter().any(|s| matches!(
                    (&s.road.friction, kind),
                    (Friction::Uniform { .. }, "uniform")
                        | (Friction::SplitMu { .. }, "split")
                        | (Friction::Patches { .. }, "patches")
                )),
                "{kind}"
            );
        }
        assert!(all.iter().any(|s| s.mirrored) && all.iter().any(|s| !s.mirrored));
    }

    #[test]
    fn a_small_sweep_runs_without_problems() {
        let records = run_sweep(24, 1, 0, &|_, _| {}).unwrap();
        assert_eq!(records.len(), 24);
        let problems: Vec<_> = records.iter().filter(|r| r.problem.is_some()).collect();
        assert!(problems.is_empty(), "{problems:#?}");
        let md = markdown(&records, 1, 1.0);
        assert!(md.contains("24 scenarios, seed 1"), "{md}");
    }
}
