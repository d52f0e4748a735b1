//! Vehicle parameter files (TOML) and the shipped presets.
//!
//! A vehicle is named either by a preset (`seed_car`, `sedan`, `ev_awd`, `bmw_320i`) or by the path of a
//! `.toml` file in the schema of [`VehicleParams`]. The tire files it names in `tires.front`
//! / `tires.rear` are looked for, in this order:
//!
//! 1. relative to the folder of the TOML file (or as given, when absolute);
//! 2. among the shipped property files of `data/tir/` (by bare file name, e.g.
//!    `seed_car_pac89.tir`), which are compiled into the crate.
//!
//! The presets' TOML texts and all shipped tire files are embedded with `include_str!`, so
//! presets work in an installed binary with no data folder around; a preset's tires are
//! taken from the embedded files only.

use std::path::{Path, PathBuf};

use yawlab_tire::tir::TirFile;
use yawlab_tire::Tire;

use crate::params::VehicleParams;
use crate::validate::validate;
use crate::{Vehicle, VehicleError};

/// The presets: name and TOML text.
const PRESETS: &[(&str, &str)] = &[
    ("seed_car", include_str!("../presets/seed_car.toml")),
    ("sedan", include_str!("../presets/sedan.toml")),
    ("ev_awd", include_str!("../presets/ev_awd.toml")),
    ("bmw_320i", include_str!("../presets/bmw_320i.toml")),
];

/// The preset names, in the order of [`PRESETS`] (a unit test keeps the two in step).
const PRESET_NAMES: &[&str] = &["seed_car", "sedan", "ev_awd", "bmw_320i"];

/// Embeds the shipped tire files of `data/tir/` by file name.
macro_rules! shipped_tires {
    ($($name:literal),* $(,)?) => {
        &[$((
            $name,
            include_str!(concat!(env!("CARGO_MANIFEST_DIR"), "/../../data/tir/", $name)),
        )),*]
    };
}

/// Every shipped tire property file: file name and text.
const SHIPPED_TIRES: &[(&str, &str)] = shipped_tires![
    "335_65R22_5_G275MSA_70psi.tir",
    "Generic_Pac02Tire.tir",
    "HMMWV_Pac02Tire.tir",
    "MagicFormula52_Paramerters.tir",
    "MagicFormula61_Paramerters.tir",
    "MagicFormula62_Paramerters.tir",
    "PacejkaBook_Defaults.tir",
    "Sedan_Pac02Tire.tir",
    "bmw_320i_commonroad.tir",
    "mf_185_80R14.tir",
    "seed_car_pac89.tir",
];

/// Names of the shipped vehicle presets (`seed_car`, `sedan`, `ev_awd`, `bmw_320i`), usable with
/// [`load_vehicle`].
pub fn preset_names() -> &'static [&'static str] {
    PRESET_NAMES
}

/// The TOML text of a preset, or `None` when `name` is not one (see [`preset_names`]).
pub fn preset_toml(name: &str) -> Option<&'static str> {
    PRESETS.iter().find(|(n, _)| *n == name).map(|(_, t)| *t)
}

/// Names of the tire property files compiled into the crate (the files of `data/tir/`),
/// which `tires.front` / `tires.rear` may name without a path.
pub fn shipped_tire_names() -> impl Iterator<Item = &'static str> {
    SHIPPED_TIRES.iter().map(|(n, _)| *n)
}

/// The text of a shipped tire property file, by bare file name (e.g. `seed_car_pac89.tir`),
/// or `None` when there is no such shipped file.
pub fn shipped_tire_text(name: &str) -> Option<&'static str> {
    SHIPPED_TIRES
        .iter()
        .find(|(n, _)| *n == name)
        .map(|(_, t)| *t)
}

/// Parse vehicle parameters from TOML text. `file` names the text in error messages.
///
/// Only the schema is checked here (unknown, missing or mistyped keys give
/// [`VehicleError::Toml`] with toml's line, column and key); the physical ranges are checked
/// by [`load_vehicle`], [`load_vehicle_parts`] and `Vehicle::new`.
pub fn vehicle_params_from_toml(text: &str, file: &str) -> Result<VehicleParams, VehicleError> {
    toml::from_str(text).map_err(|e| VehicleError::Toml {
        file: file.to_string(),
        message: e.to_string().trim_end().to_string(),
    })
}

/// Load a vehicle: `spec` is a preset name (see [`preset_names`]; a preset wins over a file
/// of the same name) or the path of a `.toml` parameter file. Parses and validates the
/// parameters, finds and reads the two tire files (see the module documentation for where
/// they are looked for) and builds the [`Vehicle`].
///
/// Errors: [`VehicleError::UnknownPreset`] for a bare name that is neither a preset nor an
/// existing file, [`VehicleError::Io`] for an unreadable file, [`VehicleError::Toml`],
/// [`VehicleError::Invalid`], [`VehicleError::TireNotFound`] (listing the paths tried) and
/// [`VehicleError::Tire`] (a tire file that does not read).
pub fn load_vehicle(spec: &str) -> Result<Vehicle, VehicleError> {
    let (params, front, rear) = load_vehicle_parts(spec)?;
    Vehicle::new(params, front, rear)
}

/// Everything [`load_vehicle`] does except building the [`Vehicle`]: the validated
/// parameters and the front and rear tires (as read, not yet mounted on a side).
pub fn load_vehicle_parts(spec: &str) -> Result<(VehicleParams, Tire, Tire), VehicleError> {
    let (text, file, folder) = vehicle_text(spec)?;
    parts_from_text(&text, &file, folder.as_deref())
}

/// The TOML text `spec` names, the name errors give it, and the folder its tire files are
/// looked for in first (`None` for a preset).
fn vehicle_text(spec: &str) -> Result<(String, String, Option<PathBuf>), VehicleError> {
    if let Some(text) = preset_toml(spec) {
        return Ok((text.to_string(), format!("preset '{spec}'"), None));
    }
    let path = Path::new(spec);
    let looks_like_path = path
        .extension()
        .is_some_and(|e| e.eq_ignore_ascii_case("toml"))
        || spec.contains('/')
        || spec.contains(std::path::MAIN_SEPARATOR);
    if !looks_like_path && !path.exists() {
        return Err(VehicleError::UnknownPreset {
            name: spec.to_string(),
            known: PRESET_NAMES.join(", "),
        });
    }
    let text = std::fs::read_to_string(path).map_err(|source| VehicleError::Io {
        file: path.to_path_buf(),
        source,
    })?;
    let folder = path
        .parent()
        .filter(|p| !p.as_os_str().is_empty())
        .map_or_else(|| PathBuf::from("."), Path::to_path_buf);
    Ok((text, spec.to_string(), Some(folder)))
}

/// Parse, validate and read the tires. `folder`: where relative tire paths start (`None`
/// for a preset: shipped tires only).
fn parts_from_text(
    text: &str,
    file: &str,
    folder: Option<&Path>,
) -> Result<(VehicleParams, Tire, Tire), VehicleError> {
    let params = vehicle_params_from_toml(text, file)?;
    validate(&params, file)?;
    let front = resolve_tire(&params.tires.front, "tires.front", file, folder)?;
    let rear = if params.tires.rear == params.tires.front {
        front.clone()
    } else {
        resolve_tire(&params.tires.rear, "tires.rear", file, folder)?
    };
    Ok((params, front, rear))
}

/// A vehicle's files as [`load_vehicle`] finds them: what it takes to rebuild the same
/// vehicle elsewhere (an FMU's resources, say).
#[derive(Clone, Debug, PartialEq)]
pub struct VehicleFiles {
    /// The validated parameters.
    pub params: VehicleParams,
    /// The front tire property file's bytes, as read (property files may carry Latin-1).
    pub front_tire: Vec<u8>,
    /// The rear tire property file's bytes.
    pub rear_tire: Vec<u8>,
}

/// The parameters and the tire files' bytes of the vehicle `spec` names (as
/// [`load_vehicle`] takes it), each tire found where [`load_vehicle`] finds it; the same
/// errors.
pub fn load_vehicle_files(spec: &str) -> Result<VehicleFiles, VehicleError> {
    let (text, file, folder) = vehicle_text(spec)?;
    let params = vehicle_params_from_toml(&text, &file)?;
    validate(&params, &file)?;
    let bytes = |name: &str, key: &str| -> Result<Vec<u8>, VehicleError> {
        match locate_tire(name, key, &file, folder.as_deref())? {
            TireSource::File(path) => std::fs::read(&path).map_err(|source| VehicleError::Io {
                file: path.clone(),
                source,
            }),
            TireSource::Shipped(text) => Ok(text.as_bytes().to_vec()),
        }
    };
    let front_tire = bytes(&params.tires.front, "tires.front")?;
    let rear_tire = bytes(&params.tires.rear, "tires.rear")?;
    Ok(VehicleFiles {
        params,
        front_tire,
        rear_tire,
    })
}

/// Where a tire property file was found.
enum TireSource {
    /// A file beside the vehicle's TOML file.
    File(PathBuf),
    /// A shipped file's text.
    Shipped(&'static str),
}

fn resolve_tire(
    name: &str,
    key: &str,
    file: &str,
    folder: Option<&Path>,
) -> Result<Tire, VehicleError> {
    let tire_error = |source| VehicleError::Tire {
        file: file.to_string(),
        key: key.to_string(),
        source,
    };
    match locate_tire(name, key, file, folder)? {
        TireSource::File(path) => Tire::from_file(&path).map_err(tire_error),
        TireSource::Shipped(text) => {
            let tir = TirFile::parse(text, &format!("{name} (shipped)")).map_err(tire_error)?;
            Tire::from_tir(&tir).map_err(tire_error)
        }
    }
}

/// Find the tire file `name` (the value of `key` in `file`): beside the TOML file first,
/// then among the shipped files.
fn locate_tire(
    name: &str,
    key: &str,
    file: &str,
    folder: Option<&Path>,
) -> Result<TireSource, VehicleError> {
    let mut tried = Vec::new();
    if let Some(folder) = folder {
        let candidate = folder.join(name);
        if candidate.is_file() {
            return Ok(TireSource::File(candidate));
        }
        tried.push(candidate.display().to_string());
    }
    if let Some(text) = shipped_tire_text(name) {
        return Ok(TireSource::Shipped(text));
    }
    tried.push(format!(
        "the shipped tire files ({})",
        shipped_tire_names().collect::<Vec<_>>().join(", ")
    ));
    Err(VehicleError::TireNotFound {
        file: file.to_string(),
        key: key.to_string(),
        value: name.to_string(),
        tried: tried.join(", "),
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn preset_names_follow_the_presets() {
        let names: Vec<&str> = PRESETS.iter().map(|(n, _)| *n).collect();
        assert_eq!(names, PRESET_NAMES);
    }

    #[test]
    fn a_vehicles_files_rebuild_it_from_toml_written_back() {
        for name in PRESET_NAMES {
            let files = load_vehicle_files(name).unwrap();
            let (params, _, _) = load_vehicle_parts(name).unwrap();
            assert_eq!(files.params, params);
            let shipped = |n: &str| shipped_tire_text(n).unwrap().as_bytes().to_vec();
            assert_eq!(files.front_tire, shipped(&params.tires.front));
            assert_eq!(files.rear_tire, shipped(&params.tires.rear));
            // The parameters written as TOML read back equal, bit for bit.
            let text = toml::to_string(&files.params).unwrap();
            assert_eq!(vehicle_params_from_toml(&text, "written").unwrap(), params);
        }
        assert!(matches!(
            load_vehicle_files("no_such_car"),
            Err(VehicleError::UnknownPreset { .. })
        ));
    }
}
