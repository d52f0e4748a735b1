//! The TYDEX / Adams property-file (`.tir`) reader.

mod reader;
mod units;

pub use self::reader::{TirEntry, TirFile, TirValue};
