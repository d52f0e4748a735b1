//! Errors of the vehicle crate: each names the file and the key, with the value and what
//! is allowed.

use std::path::PathBuf;

use yawlab_tire::TireError;

/// Why a vehicle could not be built.
#[derive(Debug, thiserror::Error)]
pub enum VehicleError {
    /// The parameter file could not be read.
    #[error("{file}: cannot read the file: {source}")]
    Io {
        /// File that was asked for.
        file: PathBuf,
        /// What the operating system said.
        source: std::io::Error,
    },
    /// The TOML does not parse or does not match the parameter schema (unknown key, missing
    /// key, wrong type); `message` carries toml's line and column.
    #[error("{file}: {message}")]
    Toml {
        /// File (or preset name) being read.
        file: String,
        /// The parser's message, with line, column and key.
        message: String,
    },
    /// A parameter outside its allowed range.
    #[error("{file}: {key} = {value}: {allowed}")]
    Invalid {
        /// File (or preset name) being read.
        file: String,
        /// Dotted key, e.g. `mass.mass_kg`.
        key: String,
        /// The value given.
        value: String,
        /// The allowed range or rule.
        allowed: String,
    },
    /// A tire property file named by the parameters could not be found.
    #[error("{file}: {key} = '{value}': no such tire file (looked for {tried})")]
    TireNotFound {
        /// Parameter file being read.
        file: String,
        /// `tires.front` or `tires.rear`.
        key: String,
        /// The name given.
        value: String,
        /// The paths that were tried, comma separated.
        tried: String,
    },
    /// A tire property file was found but is not usable.
    #[error("{file}: {key}: {source}")]
    Tire {
        /// Parameter file being read.
        file: String,
        /// `tires.front` or `tires.rear`.
        key: String,
        /// The tire file's own error (names its file, line and key).
        source: TireError,
    },
    /// `--vehicle NAME` names no preset.
    #[error("unknown vehicle preset '{name}' (presets: {known}; or give a .toml file)")]
    UnknownPreset {
        /// The name given.
        name: String,
        /// The presets there are.
        known: String,
    },
}
