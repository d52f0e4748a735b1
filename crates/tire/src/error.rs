//! Errors of the tire crate: every one names the file, and where it can, the line, the key
//! and the offending value.

use std::path::PathBuf;

/// Why a tire property file could not be read or turned into a model.
#[derive(Debug, thiserror::Error)]
pub enum TireError {
    /// The file could not be read from disk.
    #[error("{file}: cannot read the file: {source}")]
    Io {
        /// File that was asked for.
        file: PathBuf,
        /// What the operating system said.
        source: std::io::Error,
    },
    /// A line is neither a section header, a `KEY = value` pair, a comment nor a table row.
    #[error("{file}:{line}: cannot read this line ({reason}): `{text}`")]
    Syntax {
        /// File the line is in.
        file: String,
        /// 1-based line number.
        line: usize,
        /// What is wrong with it.
        reason: String,
        /// The line as written.
        text: String,
    },
    /// A value that must be a number is not one.
    #[error("{file}:{line}: [{section}] {key} = {value}: not a number")]
    BadNumber {
        /// File the value is in.
        file: String,
        /// 1-based line number.
        line: usize,
        /// Section the key is in.
        section: String,
        /// Key, upper case.
        key: String,
        /// The value as written.
        value: String,
    },
    /// A unit name in `[UNITS]` that the reader does not know.
    #[error("{file}:{line}: [UNITS] {key} = '{value}': unknown unit (known: {known})")]
    UnknownUnit {
        /// File the unit is in.
        file: String,
        /// 1-based line number.
        line: usize,
        /// Quantity (LENGTH, FORCE, ANGLE, MASS, TIME).
        key: String,
        /// The unit as written.
        value: String,
        /// The units that are understood for this quantity.
        known: String,
    },
    /// The file does not say which Magic Formula it holds, or names one we do not support.
    #[error("{file}:{line}: {key} = {value}: unsupported tire model ({supported})")]
    UnknownFormat {
        /// File being read.
        file: String,
        /// 1-based line number of the key (0 when the key is absent).
        line: usize,
        /// Key that decides the format (PROPERTY_FILE_FORMAT or FITTYP).
        key: String,
        /// The value found.
        value: String,
        /// What is supported.
        supported: String,
    },
    /// A coefficient the model cannot do without is absent.
    #[error(
        "{file}: missing coefficient {key} (expected in [{section}]; needed by the {model} model)"
    )]
    Missing {
        /// File being read.
        file: String,
        /// Section where the key belongs.
        section: String,
        /// Key, upper case.
        key: String,
        /// Model that needs it.
        model: String,
    },
    /// A value is a number but outside what the model can use (a zero nominal load, ...).
    #[error("{file}:{line}: [{section}] {key} = {value}: {reason}")]
    BadValue {
        /// File being read.
        file: String,
        /// 1-based line number.
        line: usize,
        /// Section the key is in.
        section: String,
        /// Key, upper case.
        key: String,
        /// The value as written.
        value: String,
        /// What is wrong with it and what is allowed.
        reason: String,
    },
    /// The same key is written twice in one section.
    #[error("{file}:{line}: [{section}] {key} is given again (first at line {first_line})")]
    Duplicate {
        /// File being read.
        file: String,
        /// 1-based line of the second occurrence.
        line: usize,
        /// Section the key is in.
        section: String,
        /// Key, upper case.
        key: String,
        /// 1-based line of the first occurrence.
        first_line: usize,
    },
}
