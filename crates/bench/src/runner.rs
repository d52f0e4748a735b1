//! Running a grid: each cell one closed-loop run (with its maneuver's whole procedure) in
//! parallel on a rayon pool of `jobs` threads. A cell that cannot be built (a broken file, a
//! bad parameter) or that panics (a controller's bug) becomes an error record with its
//! message; the rest of the grid goes on. Every run is deterministic (production sensors
//! with seed 0, or a sample's [`crate::variation::Draw`]: its sensor seed, its plant and
//! the car its controller is built for), so the records do not depend on `jobs` but for
//! wall-clock timing.

use std::collections::HashMap;
use std::panic::{catch_unwind, AssertUnwindSafe};
use std::path::{Path, PathBuf};
use std::sync::Arc;

use rayon::prelude::*;
use serde::{Deserialize, Serialize};
use yawlab_maneuvers::ManeuverOptions;
use yawlab_sim::{Controller, RunSettings, SensorModel};
use yawlab_tire::Tire;
use yawlab_vehicle::{load_vehicle_parts, Vehicle, VehicleParams};

use crate::grid::{Cell, Grid};
use crate::plot_data::Plot;
use crate::summary::{run_full, summarise, RunContext, Summary};

/// How a grid is run.
#[derive(Clone, Debug)]
pub struct RunOptions {
    /// Threads (0: one per core).
    pub jobs: usize,
    /// Where each run's `trace.csv` goes (`<folder>/runs/<cell id>/trace.csv`); `None`:
    /// nowhere.
    pub folder: Option<PathBuf>,
    /// Set from outside to stop the grid: the cells not yet started are recorded as
    /// cancelled instead of run.
    pub cancel: Option<Arc<std::sync::atomic::AtomicBool>>,
}

/// The message of a cell a cancelled grid did not run.
pub const CANCELLED: &str = "cancelled before it ran";

/// How one cell went.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(tag = "status", rename_all = "snake_case")]
pub enum Outcome {
    /// It was simulated (whatever its verdict).
    Ran {
        /// Its summary.
        summary: Box<Summary>,
    },
    /// It could not be built or simulated.
    Error {
        /// Why.
        message: String,
    },
}

/// One cell's record.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct RunRecord {
    /// `controller/maneuver/vehicle/road/speed`.
    pub id: String,
    /// What was run.
    pub cell: Cell,
    /// How it went.
    pub outcome: Outcome,
    /// The trace run's signals for the report's plots (not in `results.json`).
    #[serde(skip)]
    pub plot: Option<Arc<Plot>>,
}

impl RunRecord {
    /// The summary, if the cell ran.
    pub fn summary(&self) -> Option<&Summary> {
        match &self.outcome {
            Outcome::Ran { summary } => Some(summary),
            Outcome::Error { .. } => None,
        }
    }
}

/// Builds a cell's controller for its vehicle: the registry's ([`registry_controller`]), or
/// the caller's own (Python policies).
pub type ControllerFactory = dyn Fn(&Cell, &Vehicle) -> Result<Box<dyn Controller>, String> + Sync;

/// A loaded vehicle of a grid: the nominal car and the parts it was built from (its
/// parameters and its tires as read), which a sample varies.
pub struct GridVehicle {
    /// The nominal car.
    pub nominal: Vehicle,
    /// Its parameters and front and rear tires, unmounted.
    pub parts: (VehicleParams, Tire, Tire),
}

impl GridVehicle {
    /// Load a preset or a vehicle file.
    pub fn load(spec: &str) -> Result<Self, String> {
        let parts = load_vehicle_parts(spec).map_err(|e| e.to_string())?;
        let nominal = Vehicle::new(parts.0.clone(), parts.1.clone(), parts.2.clone())
            .map_err(|e| e.to_string())?;
        Ok(Self { nominal, parts })
    }
}

/// A registry controller with its parameter file, if any (errors name the file). For a
/// sample, the friction it is told (`mu`) is the sample's, over the file's.
pub fn registry_controller(cell: &Cell, vehicle: &Vehicle) -> Result<Box<dyn Controller>, String> {
    let c = &cell.controller;
    let mut config = match &c.config {
        Some(path) => {
            let text = std::fs::read_to_string(path)
                .map_err(|e| format!("{}: cannot read: {e}", path.display()))?;
            text.parse::<toml::Table>()
                .map_err(|e| format!("{}: {e}", path.display()))?
        }
        None => toml::Table::new(),
    };
    if let Some(draw) = &cell.draw {
        let told =
            yawlab_controllers::params(&c.kind).is_some_and(|p| p.iter().any(|s| s.key == "mu"));
        if told {
            let road_mu = cell.road.mu();
            config.insert(
                "mu".into(),
                toml::Value::Float(draw.controller_mu(road_mu.0.max(road_mu.1))),
            );
        }
    }
    match yawlab_controllers::build(&c.kind, vehicle, &config) {
        Ok(controller) => Ok(controller),
        Err(e) => Err(match &c.config {
            Some(path) => format!("{}: {e}", path.display()),
            None => e.to_string(),
        }),
    }
}

/// Run every cell of `grid` with the registry's controllers, calling `progress` after each
/// (from the worker threads) with the record and the number done; the records come back in
/// the grid's order.
pub fn run_grid(
    grid: &Grid,
    options: &RunOptions,
    progress: &(dyn Fn(&RunRecord, usize) + Sync),
) -> Result<Vec<RunRecord>, String> {
    run_grid_with(grid, options, &registry_controller, progress)
}

/// The vehicles of a grid, each loaded once (a broken file is each of its cells' error).
pub type Vehicles = HashMap<String, Result<Arc<GridVehicle>, String>>;

/// Load the vehicles of `grid`.
pub fn load_vehicles(grid: &Grid) -> Vehicles {
    grid.vehicles
        .iter()
        .map(|v| (v.clone(), GridVehicle::load(v).map(Arc::new)))
        .collect()
}

/// One cell of `grid` as a pass of the grid runs it: the whole run with its trace written
/// into `folder` and its plots kept; except a sample of a sampled grid on the first pass
/// (`first_pass`), which keeps its summary only (its trace and plots are made on the
/// second pass, [`plotted_again`], if it is its cell's worst or median sample). Every
/// executor runs cells through this, so their records are the same.
pub fn run_pass(
    grid: &Grid,
    cell: &Cell,
    vehicles: &Vehicles,
    factory: &ControllerFactory,
    folder: Option<&Path>,
    first_pass: bool,
) -> RunRecord {
    let vehicle = &vehicles[&cell.vehicle];
    if grid.samples.is_some() && first_pass {
        let mut r = run_cell(cell, vehicle, factory, None);
        r.plot = None;
        r
    } else {
        run_cell(cell, vehicle, factory, folder)
    }
}

/// The cells (indices into `records`, the first pass's records in the grid's order) to run
/// again for their traces and plots: each cell's worst and median sample in a sampled grid
/// (a run is a pure function of its cell); none in a nominal one.
pub fn plotted_again(grid: &Grid, records: &[RunRecord]) -> Vec<usize> {
    if grid.samples.is_none() {
        return Vec::new();
    }
    let ids: std::collections::HashSet<String> = crate::stats::by_cell(records)
        .iter()
        .flat_map(|s| [s.worst.id.clone(), s.median.id.clone()])
        .collect();
    (0..records.len())
        .filter(|i| ids.contains(&records[*i].id) && records[*i].summary().is_some())
        .collect()
}

/// [`run_grid`] with controllers built by `factory`.
pub fn run_grid_with(
    grid: &Grid,
    options: &RunOptions,
    factory: &ControllerFactory,
    progress: &(dyn Fn(&RunRecord, usize) + Sync),
) -> Result<Vec<RunRecord>, String> {
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(options.jobs)
        .build()
        .map_err(|e| format!("cannot start {} threads: {e}", options.jobs))?;
    let vehicles = load_vehicles(grid);
    let cells = grid.cells();
    let done = std::sync::atomic::AtomicUsize::new(0);
    let folder = options.folder.as_deref();
    let mut records = pool.install(|| {
        cells
            .par_iter()
            .map(|cell| {
                let cancelled = options
                    .cancel
                    .as_ref()
                    .is_some_and(|c| c.load(std::sync::atomic::Ordering::Relaxed));
                let record = if cancelled {
                    RunRecord {
                        id: cell.id(),
                        cell: cell.clone(),
                        outcome: Outcome::Error {
                            message: CANCELLED.into(),
                        },
                        plot: None,
                    }
                } else {
                    run_pass(grid, cell, &vehicles, factory, folder, true)
                };
                let n = done.fetch_add(1, std::sync::atomic::Ordering::Relaxed) + 1;
                progress(&record, n);
                record
            })
            .collect::<Vec<RunRecord>>()
    });
    let again = plotted_again(grid, &records);
    let plots: Vec<(usize, RunRecord)> = pool.install(|| {
        again
            .par_iter()
            .map(|&i| {
                (
                    i,
                    run_pass(grid, &cells[i], &vehicles, factory, folder, false),
                )
            })
            .collect()
    });
    for (i, r) in plots {
        records[i].plot = r.plot;
    }
    Ok(records)
}

/// The message of a caught panic (a `String` or `&str` payload), or "(no message)".
pub fn panic_message(panic: &(dyn std::any::Any + Send)) -> String {
    panic
        .downcast_ref::<String>()
        .cloned()
        .or_else(|| panic.downcast_ref::<&str>().map(|s| s.to_string()))
        .unwrap_or_else(|| "(no message)".into())
}

/// One cell: built, run, its trace written; an error or a panic is its record's message.
pub fn run_cell(
    cell: &Cell,
    vehicle: &Result<Arc<GridVehicle>, String>,
    factory: &ControllerFactory,
    folder: Option<&Path>,
) -> RunRecord {
    let id = cell.id();
    let attempt = catch_unwind(AssertUnwindSafe(|| {
        simulate_cell(cell, vehicle, factory, folder, &id)
    }));
    let (outcome, plot) = match attempt {
        Ok(Ok((summary, plot))) => (
            Outcome::Ran {
                summary: Box::new(summary),
            },
            Some(Arc::new(plot)),
        ),
        Ok(Err(message)) => (Outcome::Error { message }, None),
        Err(panic) => (
            Outcome::Error {
                message: format!("the run panicked: {}", panic_message(&*panic)),
            },
            None,
        ),
    };
    RunRecord {
        id,
        cell: cell.clone(),
        outcome,
        plot,
    }
}

fn simulate_cell(
    cell: &Cell,
    vehicle: &Result<Arc<GridVehicle>, String>,
    factory: &ControllerFactory,
    folder: Option<&Path>,
    id: &str,
) -> Result<(Summary, Plot), String> {
    let loaded = vehicle.as_ref().map_err(|e| e.clone())?;
    let c = &cell.controller;
    // A sample's plant and the car its controller is built for; else the nominal car for
    // both.
    let (sample_plant, sample_model) = match &cell.draw {
        Some(d) => (
            Some(d.plant(&loaded.parts)?),
            Some(d.controller_car(&loaded.parts)?),
        ),
        None => (None, None),
    };
    let vehicle = sample_plant.as_ref().unwrap_or(&loaded.nominal);
    let model = sample_model.as_ref().unwrap_or(&loaded.nominal);
    let mut controller = factory(cell, model)?;
    let mut options = ManeuverOptions {
        body_width_m: Some(vehicle.params().geometry.body_width_m),
        ..ManeuverOptions::default()
    };
    cell.road.apply(&mut options);
    let unknown = || format!("unknown maneuver '{}'", cell.maneuver);
    let nominal = yawlab_maneuvers::build(&cell.maneuver, &ManeuverOptions::default())
        .ok_or_else(unknown)?
        .start()
        .speed_mps
        * 3.6;
    options.speed_kmh = cell.speed.speed_kmh(nominal);
    let maneuver = yawlab_maneuvers::build(&cell.maneuver, &options).ok_or_else(unknown)?;
    let settings = RunSettings {
        sensors: SensorModel::production(cell.draw.as_ref().map_or(0, |d| d.sensor_seed)),
        ..RunSettings::default()
    };
    let result = run_full(vehicle, &*maneuver, &mut *controller, &settings, false);
    let run_folder = folder.map(|f| f.join("runs").join(id));
    if let Some(dir) = &run_folder {
        std::fs::create_dir_all(dir)
            .map_err(|e| format!("{}: cannot create: {e}", dir.display()))?;
        let path = dir.join("trace.csv");
        let file = std::fs::File::create(&path)
            .map_err(|e| format!("{}: cannot create: {e}", path.display()))?;
        result
            .trace
            .write_csv(std::io::BufWriter::new(file))
            .map_err(|e| format!("{}: cannot write: {e}", path.display()))?;
    }
    let p = vehicle.params();
    let summary = summarise(&RunContext {
        name: &cell.maneuver,
        options: &options,
        settings: &settings,
        maneuver: &*maneuver,
        vehicle,
        vehicle_spec: &cell.vehicle,
        tires: (p.tires.front.clone(), p.tires.rear.clone()),
        tire_override: false,
        controller: &*controller,
        controller_config: c.config.as_ref().map(|p| p.display().to_string()),
        result: &result,
        // The run's folder inside the report (the same wherever the report is).
        folder: &Path::new("runs").join(id),
    });
    let mut summary = summary;
    drop_non_finite(&mut summary);
    let mut plot = Plot::of(&result.trace, &maneuver.course(), vehicle);
    if cell.maneuver == "pulse_steer" {
        let pulse = yawlab_maneuvers::pulse_steer::PulseSteer::new(&options);
        if let Some(r) = pulse.response(&result.trace) {
            plot.frequency_response = r.points;
        }
    }
    Ok((summary, plot))
}

/// Leave out (with a note) any metric whose value is not finite, so that `results.json`
/// stays valid JSON that reads back (the maneuvers already leave out what they cannot
/// measure; this guards the controllers' statistics too).
fn drop_non_finite(summary: &mut Summary) {
    let mut dropped = Vec::new();
    for list in [&mut summary.metrics, &mut summary.controller.statistics] {
        list.retain(|m| {
            let keep = m.value.is_finite();
            if !keep {
                dropped.push(m.name.clone());
            }
            keep
        });
    }
    for name in dropped {
        summary
            .notes
            .push(format!("'{name}' was not a finite number and is left out"));
    }
    let t = &mut summary.timing;
    for v in [
        &mut t.simulated_s,
        &mut t.wall_s,
        &mut t.controller.mean_s,
        &mut t.controller.max_s,
        &mut t.controller.median_s,
        &mut t.controller.p99_s,
    ] {
        if !v.is_finite() {
            *v = 0.0;
        }
    }
}
