//! What a benchmark runs: controllers x maneuvers x vehicles x roads x speeds, each
//! combination one [`Cell`]; from the command line's lists or a saved TOML grid.
//!
//! A grid file (`--grid FILE.toml`) names what to run, every key optional (the default
//! grid's value when left out):
//!
//! ```toml
//! controllers = ["none", "pid"]          # registry names, or tables:
//! [[controller]]                         # a configured controller
//! label = "pid_soft"                     # its name in the report
//! kind = "pid"                           # the registry's controller
//! config = "configs/pid_soft.toml"       # its parameters (relative to the grid file)
//! maneuvers = ["lane_change", "sine_with_dwell"]
//! vehicles = ["seed_car", "sedan"]       # presets or vehicle files
//! roads = ["dry", "wet", "snow", "split_mu"]
//! speeds = ["nominal", "near_limit"]
//! samples = 20                           # Monte Carlo: 20 runs per cell (default: one
//!                                        # nominal run)
//! seed = 0                               # the draws' seed
//! [variation]                            # the draws' ranges, [min, max] (see
//! controller_mu = [-0.2, 0.2]            # yawlab_bench::variation::Variation)
//! ```
//!
//! Without `samples` each cell is one nominal run: production sensors with seed 0, the
//! controller built for the plant's car and told its configured friction. With `samples =
//! N` each cell runs N times, sample `i` with its [`Draw`] (its own sensor seed, model
//! mismatch and plant variation; [`crate::variation`]), its id the cell's with `/s<i>`.

use std::path::{Path, PathBuf};

use serde::{Deserialize, Serialize};
use yawlab_maneuvers::ManeuverOptions;

use crate::variation::{Draw, Variation};

/// A road condition of the grid.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum RoadCondition {
    /// Dry asphalt, mu 1.0.
    Dry,
    /// Wet asphalt, mu 0.6.
    Wet,
    /// Packed snow, mu 0.3.
    Snow,
    /// Split friction: mu 1.0 on the left, 0.3 on the right.
    SplitMu,
}

impl RoadCondition {
    /// Every road condition, in report order.
    pub const ALL: [RoadCondition; 4] = [Self::Dry, Self::Wet, Self::Snow, Self::SplitMu];

    /// Its name, as on the command line and in the report.
    pub fn name(self) -> &'static str {
        match self {
            Self::Dry => "dry",
            Self::Wet => "wet",
            Self::Snow => "snow",
            Self::SplitMu => "split_mu",
        }
    }

    /// The condition of a name.
    pub fn parse(name: &str) -> Option<Self> {
        Self::ALL.into_iter().find(|r| r.name() == name)
    }

    /// Its friction: (left, right) of the car's path (the same for a uniform road).
    pub fn mu(self) -> (f64, f64) {
        match self {
            Self::Dry => (1.0, 1.0),
            Self::Wet => (0.6, 0.6),
            Self::Snow => (0.3, 0.3),
            Self::SplitMu => (1.0, 0.3),
        }
    }

    /// Its lower friction (a controller's yaw-rate reference is limited by it).
    pub fn lowest_mu(self) -> f64 {
        let (l, r) = self.mu();
        l.min(r)
    }

    /// Set the maneuver options' road.
    pub fn apply(self, options: &mut ManeuverOptions) {
        match (self, self.mu()) {
            (Self::SplitMu, split) => options.split_mu = Some(split),
            (_, (mu, _)) => options.mu = Some(mu),
        }
    }
}

/// A speed condition of the grid.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum SpeedCondition {
    /// The standard's speed.
    Nominal,
    /// [`NEAR_LIMIT_FACTOR`] times the standard's speed.
    NearLimit,
}

/// The near-the-limit speed, times the standard's.
pub const NEAR_LIMIT_FACTOR: f64 = 1.25;

impl SpeedCondition {
    /// Every speed condition, in report order.
    pub const ALL: [SpeedCondition; 2] = [Self::Nominal, Self::NearLimit];

    /// Its name, as on the command line and in the report.
    pub fn name(self) -> &'static str {
        match self {
            Self::Nominal => "nominal",
            Self::NearLimit => "near_limit",
        }
    }

    /// The condition of a name.
    pub fn parse(name: &str) -> Option<Self> {
        Self::ALL.into_iter().find(|s| s.name() == name)
    }

    /// The entry speed, km/h, for a maneuver whose standard speed is `nominal_kmh` (`None`:
    /// the standard's).
    pub fn speed_kmh(self, nominal_kmh: f64) -> Option<f64> {
        match self {
            Self::Nominal => None,
            Self::NearLimit => Some(NEAR_LIMIT_FACTOR * nominal_kmh),
        }
    }
}

/// A controller of the grid: a registry controller with its parameters.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct ControllerEntry {
    /// Its name in the report (unique in the grid).
    pub label: String,
    /// The registry's controller (`none`, `pid`, `lqr`, `mpc`, or `fmu:PATH`, a path
    /// relative to the grid file).
    pub kind: String,
    /// Its parameter file, if any.
    #[serde(default)]
    pub config: Option<PathBuf>,
}

impl ControllerEntry {
    /// A registry controller with its default parameters, labelled by its name (an FMU
    /// `fmu:PATH` by `fmu-` and the file's stem).
    pub fn named(kind: &str) -> Self {
        let label = match kind.strip_prefix(yawlab_controllers::fmu::PREFIX) {
            Some(path) => format!(
                "fmu-{}",
                Path::new(path)
                    .file_stem()
                    .map_or_else(|| "controller".into(), |s| s.to_string_lossy())
            ),
            None => kind.to_string(),
        };
        Self {
            label,
            kind: kind.to_string(),
            config: None,
        }
    }
}

/// A benchmark grid.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Grid {
    /// The controllers.
    pub controllers: Vec<ControllerEntry>,
    /// The maneuvers, by catalogue name.
    pub maneuvers: Vec<String>,
    /// The vehicles: presets or vehicle files.
    pub vehicles: Vec<String>,
    /// The road conditions.
    pub roads: Vec<RoadCondition>,
    /// The speed conditions.
    pub speeds: Vec<SpeedCondition>,
    /// Monte Carlo samples per cell (`None`: one nominal run per cell).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub samples: Option<u32>,
    /// Seed of the samples' draws.
    #[serde(default)]
    pub seed: u64,
    /// Ranges of the samples' draws.
    #[serde(default)]
    pub variation: Variation,
}

/// Largest `samples` of a grid.
pub const MAX_SAMPLES: u32 = 100_000;

/// One run of a grid.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Cell {
    /// The controller.
    pub controller: ControllerEntry,
    /// The maneuver's catalogue name.
    pub maneuver: String,
    /// The vehicle preset or file.
    pub vehicle: String,
    /// The road.
    pub road: RoadCondition,
    /// The speed.
    pub speed: SpeedCondition,
    /// The Monte Carlo sample's draw (`None`: the nominal run).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub draw: Option<Draw>,
}

impl Cell {
    /// Its identifier: `controller/maneuver/vehicle/road/speed` (a vehicle file by its stem),
    /// also its folder in the report.
    pub fn id(&self) -> String {
        match &self.draw {
            Some(d) => format!("{}/s{}", self.group_id(), d.sample),
            None => self.group_id(),
        }
    }

    /// The id of the cell its samples share: `controller/maneuver/vehicle/road/speed`
    /// (a vehicle file by its stem); the id itself for a nominal run.
    pub fn group_id(&self) -> String {
        format!("{}/{}", self.controller.label, self.condition_key())
    }

    /// What its draws are a function of (with the grid's seed and the sample's index):
    /// `maneuver/vehicle/road/speed`, the same for every controller.
    pub fn condition_key(&self) -> String {
        let vehicle = Path::new(&self.vehicle)
            .file_stem()
            .map(|s| s.to_string_lossy().into_owned())
            .unwrap_or_else(|| self.vehicle.clone());
        format!(
            "{}/{}/{}/{}",
            self.maneuver,
            vehicle,
            self.road.name(),
            self.speed.name()
        )
    }

    /// The condition: `vehicle, road, speed`.
    pub fn condition(&self) -> String {
        format!(
            "{}, {}, {}",
            self.vehicle,
            self.road.name(),
            self.speed.name()
        )
    }
}

/// Why a grid cannot be used.
#[derive(Debug, thiserror::Error)]
pub enum GridError {
    /// The grid file cannot be read.
    #[error("{path}: cannot read the grid file: {source}")]
    Read {
        /// The file.
        path: PathBuf,
        /// The cause.
        source: std::io::Error,
    },
    /// The grid file is not a valid grid.
    #[error("{path}: {message}")]
    Parse {
        /// The file.
        path: PathBuf,
        /// What is wrong, with the line and key.
        message: String,
    },
    /// A name that is not in its list.
    #[error("unknown {what} '{name}'; the {what}s are: {known}")]
    Unknown {
        /// Which list.
        what: &'static str,
        /// The name given.
        name: String,
        /// The valid names.
        known: String,
    },
    /// A list is empty, or a controller label is used twice.
    #[error("{0}")]
    Invalid(String),
}

/// The grid file's form (every key optional).
#[derive(Debug, Default, Deserialize)]
#[serde(deny_unknown_fields)]
struct GridFile {
    controllers: Option<Vec<String>>,
    controller: Option<Vec<ControllerEntry>>,
    maneuvers: Option<Vec<String>>,
    vehicles: Option<Vec<String>>,
    roads: Option<Vec<String>>,
    speeds: Option<Vec<String>>,
    samples: Option<i64>,
    seed: Option<u64>,
    variation: Option<Variation>,
}

impl Grid {
    /// The default grid: every controller of the registry on every maneuver of the catalogue,
    /// for each preset vehicle, on the dry, wet and snow roads, at the standard's speed.
    pub fn full() -> Self {
        Self {
            controllers: yawlab_controllers::names()
                .into_iter()
                .map(ControllerEntry::named)
                .collect(),
            maneuvers: yawlab_maneuvers::names()
                .into_iter()
                .map(String::from)
                .collect(),
            vehicles: yawlab_vehicle::preset_names()
                .iter()
                .map(|s| s.to_string())
                .collect(),
            roads: vec![RoadCondition::Dry, RoadCondition::Wet, RoadCondition::Snow],
            speeds: vec![SpeedCondition::Nominal],
            samples: None,
            seed: 0,
            variation: Variation::default(),
        }
    }

    /// A small grid for a first look (`--quick`): the passive car and the PID ESC on the
    /// lane change and the sine with dwell, seed car, dry and wet.
    pub fn quick() -> Self {
        Self {
            controllers: vec![
                ControllerEntry::named("none"),
                ControllerEntry::named("pid"),
            ],
            maneuvers: vec!["lane_change".into(), "sine_with_dwell".into()],
            vehicles: vec!["seed_car".into()],
            roads: vec![RoadCondition::Dry, RoadCondition::Wet],
            speeds: vec![SpeedCondition::Nominal],
            samples: None,
            seed: 0,
            variation: Variation::default(),
        }
    }

    /// Read a grid file; keys left out keep `base`'s lists. Controller config paths are
    /// taken relative to the file.
    pub fn from_file(path: &Path, base: Grid) -> Result<Self, GridError> {
        let text = std::fs::read_to_string(path).map_err(|source| GridError::Read {
            path: path.to_path_buf(),
            source,
        })?;
        let file: GridFile = toml::from_str(&text).map_err(|e| GridError::Parse {
            path: path.to_path_buf(),
            message: e.to_string(),
        })?;
        let mut grid = base;
        let dir = path.parent().unwrap_or(Path::new(""));
        if file.controllers.is_some() || file.controller.is_some() {
            let mut list: Vec<ControllerEntry> = file
                .controllers
                .unwrap_or_default()
                .iter()
                .map(|n| ControllerEntry::named(n))
                .collect();
            for mut entry in file.controller.unwrap_or_default() {
                entry.config = entry.config.map(|c| dir.join(c));
                if let Some(fmu) = entry.kind.strip_prefix(yawlab_controllers::fmu::PREFIX) {
                    entry.kind = format!(
                        "{}{}",
                        yawlab_controllers::fmu::PREFIX,
                        dir.join(fmu).display()
                    );
                }
                list.push(entry);
            }
            grid.controllers = list;
        }
        if let Some(m) = file.maneuvers {
            grid.maneuvers = m;
        }
        if let Some(v) = file.vehicles {
            grid.vehicles = v;
        }
        if let Some(r) = file.roads {
            grid.roads = parse_roads(&r)?;
        }
        if let Some(s) = file.speeds {
            grid.speeds = parse_speeds(&s)?;
        }
        if let Some(n) = file.samples {
            grid.samples = Some(parse_samples(n).map_err(|message| GridError::Parse {
                path: path.to_path_buf(),
                message,
            })?);
        }
        if let Some(seed) = file.seed {
            grid.seed = seed;
        }
        if let Some(v) = file.variation {
            v.check().map_err(|message| GridError::Parse {
                path: path.to_path_buf(),
                message,
            })?;
            grid.variation = v;
        }
        grid.check()?;
        Ok(grid)
    }

    /// Check the names (controllers, maneuvers, vehicle presets; a vehicle that is not a
    /// preset is taken as a file, checked when it is loaded) and that no list is empty.
    pub fn check(&self) -> Result<(), GridError> {
        self.check_with(&[])
    }

    /// [`Grid::check`], taking the controller kinds in `extra` too (controllers the caller
    /// builds itself, such as Python policies).
    pub fn check_with(&self, extra: &[&str]) -> Result<(), GridError> {
        let lists = [
            ("controllers", self.controllers.is_empty()),
            ("maneuvers", self.maneuvers.is_empty()),
            ("vehicles", self.vehicles.is_empty()),
            ("roads", self.roads.is_empty()),
            ("speeds", self.speeds.is_empty()),
        ];
        if let Some((what, _)) = lists.iter().find(|(_, empty)| *empty) {
            return Err(GridError::Invalid(format!("the grid has no {what}")));
        }
        if let Some(n) = self.samples {
            parse_samples(i64::from(n)).map_err(GridError::Invalid)?;
        }
        self.variation.check().map_err(GridError::Invalid)?;
        for c in &self.controllers {
            // Labels name folders and page anchors: plain names only.
            let plain = !c.label.is_empty()
                && c.label != "."
                && c.label != ".."
                && c.label
                    .chars()
                    .all(|ch| ch.is_ascii_alphanumeric() || "_.-".contains(ch));
            if !plain {
                return Err(GridError::Invalid(format!(
                    "the controller label '{}' must be letters, digits, '_', '.' or '-'",
                    c.label
                )));
            }
            if !yawlab_controllers::is_known(&c.kind) && !extra.contains(&c.kind.as_str()) {
                return Err(GridError::Unknown {
                    what: "controller",
                    name: c.kind.clone(),
                    known: yawlab_controllers::known_names(),
                });
            }
            if self
                .controllers
                .iter()
                .filter(|d| d.label == c.label)
                .count()
                > 1
            {
                return Err(GridError::Invalid(format!(
                    "the controller label '{}' is used twice",
                    c.label
                )));
            }
        }
        for m in &self.maneuvers {
            if !yawlab_maneuvers::names().contains(&m.as_str()) {
                return Err(GridError::Unknown {
                    what: "maneuver",
                    name: m.clone(),
                    known: yawlab_maneuvers::names().join(", "),
                });
            }
        }
        for v in &self.vehicles {
            let is_file = v.ends_with(".toml") || v.contains('/');
            if !is_file && !yawlab_vehicle::preset_names().contains(&v.as_str()) {
                return Err(GridError::Unknown {
                    what: "vehicle",
                    name: v.clone(),
                    known: format!(
                        "{} (or a vehicle file, .toml)",
                        yawlab_vehicle::preset_names().join(", ")
                    ),
                });
            }
        }
        self.check_unique()
    }

    /// Check that every cell has its own id (no list names a thing twice; two vehicle
    /// files of one name count as twice).
    fn check_unique(&self) -> Result<(), GridError> {
        let mut seen = std::collections::HashSet::new();
        for cell in self.cells() {
            let id = cell.id();
            if !seen.insert(id.clone()) {
                return Err(GridError::Invalid(format!(
                    "the grid has the run {id} twice: a list names something twice, or two \
                     vehicle files share a name"
                )));
            }
        }
        Ok(())
    }

    /// The cells, in report order: vehicle, road, speed, maneuver, controller.
    pub fn cells(&self) -> Vec<Cell> {
        let mut cells = Vec::new();
        for vehicle in &self.vehicles {
            for &road in &self.roads {
                for &speed in &self.speeds {
                    for maneuver in &self.maneuvers {
                        for controller in &self.controllers {
                            let cell = Cell {
                                controller: controller.clone(),
                                maneuver: maneuver.clone(),
                                vehicle: vehicle.clone(),
                                road,
                                speed,
                                draw: None,
                            };
                            match self.samples {
                                None => cells.push(cell),
                                Some(n) => {
                                    let key = cell.condition_key();
                                    for i in 0..n {
                                        cells.push(Cell {
                                            draw: Some(Draw::of(
                                                self.seed,
                                                &key,
                                                i,
                                                &self.variation,
                                            )),
                                            ..cell.clone()
                                        });
                                    }
                                }
                            }
                        }
                    }
                }
            }
        }
        cells
    }
}

/// A count of samples: 1 to [`MAX_SAMPLES`].
pub fn parse_samples(n: i64) -> Result<u32, String> {
    if (1..=i64::from(MAX_SAMPLES)).contains(&n) {
        Ok(n as u32)
    } else {
        Err(format!(
            "samples = {n}: the number of samples per cell must be 1 to {MAX_SAMPLES}"
        ))
    }
}

/// Road conditions by name.
pub fn parse_roads(names: &[String]) -> Result<Vec<RoadCondition>, GridError> {
    names
        .iter()
        .map(|n| {
            RoadCondition::parse(n).ok_or_else(|| GridError::Unknown {
                what: "road",
                name: n.clone(),
                known: RoadCondition::ALL.map(|r| r.name()).join(", "),
            })
        })
        .collect()
}

/// Speed conditions by name.
pub fn parse_speeds(names: &[String]) -> Result<Vec<SpeedCondition>, GridError> {
    names
        .iter()
        .map(|n| {
            SpeedCondition::parse(n).ok_or_else(|| GridError::Unknown {
                what: "speed",
                name: n.clone(),
                known: SpeedCondition::ALL.map(|s| s.name()).join(", "),
            })
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_full_grid_covers_the_registries() {
        let g = Grid::full();
        assert_eq!(g.controllers.len(), yawlab_controllers::names().len());
        assert_eq!(g.maneuvers.len(), yawlab_maneuvers::names().len());
        assert_eq!(
            g.cells().len(),
            g.controllers.len() * g.maneuvers.len() * g.vehicles.len() * 3
        );
        g.check().unwrap();
    }

    #[test]
    fn a_grid_file_overrides_what_it_names() {
        let dir = std::env::temp_dir().join(format!("yawlab-grid-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let path = dir.join("grid.toml");
        std::fs::write(
            &path,
            "controllers = [\"none\"]\nroads = [\"snow\", \"split_mu\"]\n\
             [[controller]]\nlabel = \"pid_soft\"\nkind = \"pid\"\nconfig = \"soft.toml\"\n",
        )
        .unwrap();
        let g = Grid::from_file(&path, Grid::quick()).unwrap();
        assert_eq!(g.controllers[0], ControllerEntry::named("none"));
        assert_eq!(g.controllers[1].label, "pid_soft");
        assert_eq!(g.controllers[1].config, Some(dir.join("soft.toml")));
        assert_eq!(g.roads, [RoadCondition::Snow, RoadCondition::SplitMu]);
        assert_eq!(g.maneuvers, Grid::quick().maneuvers);
        // Bad files name the file and what is wrong.
        std::fs::write(&path, "roads = [\"ice\"]\n").unwrap();
        let e = Grid::from_file(&path, Grid::quick())
            .unwrap_err()
            .to_string();
        assert!(
            e.contains("unknown road 'ice'") && e.contains("snow"),
            "{e}"
        );
        std::fs::write(&path, "rods = [\"dry\"]\n").unwrap();
        let e = Grid::from_file(&path, Grid::quick())
            .unwrap_err()
            .to_string();
        assert!(e.contains("grid.toml") && e.contains("rods"), "{e}");
        std::fs::remove_dir_all(&dir).unwrap();
    }

    #[test]
    fn labels_are_plain_names_and_ids_unique() {
        let mut g = Grid::quick();
        g.controllers[1].label = "../x".into();
        assert!(g
            .check()
            .unwrap_err()
            .to_string()
            .contains("letters, digits"));
        g.controllers[1].label = "pid soft".into();
        assert!(g.check().is_err());
        let mut g = Grid::quick();
        g.vehicles = vec!["seed_car".into(), "cars/seed_car.toml".into()];
        assert!(g.check().unwrap_err().to_string().contains("twice"));
        let mut g = Grid::quick();
        g.maneuvers.push("lane_change".into());
        assert!(g.check().unwrap_err().to_string().contains("twice"));
    }

    #[test]
    fn a_sampled_grid_has_a_cell_per_sample_with_shared_draws() {
        let dir = std::env::temp_dir().join(format!("yawlab-grid-s-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let path = dir.join("grid.toml");
        std::fs::write(
            &path,
            "samples = 3\nseed = 9\n[variation]\ncontroller_mu = [-0.1, 0.3]\n",
        )
        .unwrap();
        let g = Grid::from_file(&path, Grid::quick()).unwrap();
        assert_eq!((g.samples, g.seed), (Some(3), 9));
        assert_eq!(g.variation.controller_mu.max, 0.3);
        assert_eq!(
            g.variation.plant_mass_share,
            Variation::default().plant_mass_share
        );
        let cells = g.cells();
        assert_eq!(cells.len(), 3 * Grid::quick().cells().len());
        assert_eq!(cells[0].id(), "none/lane_change/seed_car/dry/nominal/s0");
        assert_eq!(cells[2].id(), "none/lane_change/seed_car/dry/nominal/s2");
        assert_eq!(cells[2].group_id(), "none/lane_change/seed_car/dry/nominal");
        // The passive car and the PID meet the same draws in a condition, whatever the
        // order of the lists.
        assert_eq!(cells[1].draw, cells[4].draw);
        assert_ne!(cells[0].draw, cells[1].draw);
        let mut reversed = g.clone();
        reversed.controllers.reverse();
        reversed.maneuvers.reverse();
        let again = reversed.cells();
        for c in &cells {
            let same = again.iter().find(|d| d.id() == c.id()).unwrap();
            assert_eq!(same.draw, c.draw, "{}", c.id());
        }
        // Bad counts and ranges are refused, naming the key.
        for (text, key) in [
            ("samples = 0\n", "samples = 0"),
            ("samples = -4\n", "samples = -4"),
            (
                "[variation]\nplant_mass_share = [0.1, -0.1]\n",
                "variation.plant_mass_share",
            ),
            (
                "[variation]\ncontroller_mass_share = [-1.5, 0.1]\n",
                "variation.controller_mass_share",
            ),
            ("[variation]\nmass = [0, 1]\n", "mass"),
        ] {
            std::fs::write(&path, text).unwrap();
            let e = Grid::from_file(&path, Grid::quick())
                .unwrap_err()
                .to_string();
            assert!(e.contains(key) && e.contains("grid.toml"), "{text}: {e}");
        }
        std::fs::remove_dir_all(&dir).ok();
    }

    #[test]
    fn cell_ids_are_paths_of_names() {
        let cell = &Grid::quick().cells()[1];
        assert_eq!(cell.id(), "pid/lane_change/seed_car/dry/nominal");
        assert_eq!(SpeedCondition::NearLimit.speed_kmh(80.0), Some(100.0));
    }
}
