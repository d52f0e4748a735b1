//! The switches of a property file, shared by all models: USE_MODE, TYRESIDE and FE_METHOD.
//!
//! USE_MODE (Adams / MF-Tyre), read from the magnitude of its digits:
//!
//! | ones digit | outputs | default slip mode |
//! |---|---|---|
//! | 0 | Fz only (all forces and moments 0) | pure |
//! | 1 | Fx, My only | pure |
//! | 2 | Fy, Mx, Mz only | pure |
//! | 3 | all, uncombined | [`SlipMode::Pure`] |
//! | 4 | all, combined | [`SlipMode::Combined`] |
//! | 5 | all, combined + turn slip (MF 6.x): turn slip is not modelled, treated as 4 | combined |
//!
//! The tens digit asks for relaxation behaviour when it is not 0 (PAC2002 `+10`; MF 6.x
//! three-digit modes such as 114 / 124, whose tens digit is the transient model and whose
//! hundreds digit, the contact model, is ignored). A negative USE_MODE mirrors the tire's
//! characteristics (as mounting it on the other side does). Absent: 4.

use crate::model::{Side, SlipMode};
use crate::tir::TirFile;
use crate::TireError;

/// Which outputs a USE_MODE asks for.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) enum Outputs {
    /// No forces or moments (Fz only).
    FzOnly,
    /// Fx and My.
    Longitudinal,
    /// Fy, Mx and Mz.
    Lateral,
    /// All of them.
    All,
}

/// What USE_MODE says.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) struct UseMode {
    /// The number as written (None when absent).
    pub(crate) raw: Option<i64>,
    /// Outputs computed.
    pub(crate) outputs: Outputs,
    /// Slip mode of `TireModel::forces`.
    pub(crate) default_mode: SlipMode,
    /// Relaxation behaviour wanted (tens digit nonzero).
    pub(crate) relaxation: bool,
    /// Mirrored characteristics (negative USE_MODE).
    pub(crate) mirrored: bool,
    /// Turn slip was asked for (ones digit 5) but is not modelled.
    pub(crate) turn_slip: bool,
}

impl UseMode {
    /// Read USE_MODE (4 when absent).
    pub(crate) fn read(file: &TirFile) -> Result<Self, TireError> {
        let Some(value) = file.number("USE_MODE")? else {
            return Ok(Self {
                raw: None,
                outputs: Outputs::All,
                default_mode: SlipMode::Combined,
                relaxation: false,
                mirrored: false,
                turn_slip: false,
            });
        };
        let bad = |reason: &str| {
            let e = file.entry("USE_MODE").expect("read above");
            file.bad_value(e, reason)
        };
        if value.fract() != 0.0 || value.abs() > 1e6 {
            return Err(bad("USE_MODE must be a whole number"));
        }
        let raw = value as i64;
        let magnitude = raw.unsigned_abs();
        let (outputs, default_mode, turn_slip) = match magnitude % 10 {
            0 => (Outputs::FzOnly, SlipMode::Pure, false),
            1 => (Outputs::Longitudinal, SlipMode::Pure, false),
            2 => (Outputs::Lateral, SlipMode::Pure, false),
            3 => (Outputs::All, SlipMode::Pure, false),
            4 => (Outputs::All, SlipMode::Combined, false),
            5 => (Outputs::All, SlipMode::Combined, true),
            _ => {
                return Err(bad(
                    "the last digit of USE_MODE must be 0 (Fz only), 1 (Fx, My), 2 (Fy, Mx, \
                     Mz), 3 (uncombined), 4 (combined) or 5 (combined with turn slip)",
                ))
            }
        };
        Ok(Self {
            raw: Some(raw),
            outputs,
            default_mode,
            relaxation: !(magnitude / 10).is_multiple_of(10),
            mirrored: raw < 0,
            turn_slip,
        })
    }

    /// A one-line description for the notes.
    pub(crate) fn describe(&self) -> String {
        let Some(raw) = self.raw else {
            return "USE_MODE absent: combined slip, all outputs".to_string();
        };
        let outputs = match self.outputs {
            Outputs::FzOnly => "Fz only (all forces and moments are 0)",
            Outputs::Longitudinal => "Fx and My only",
            Outputs::Lateral => "Fy, Mx and Mz only",
            Outputs::All => match self.default_mode {
                SlipMode::Pure => "uncombined slip",
                SlipMode::Combined => "combined slip",
            },
        };
        let mut s = format!("USE_MODE = {raw}: {outputs}");
        if self.turn_slip {
            s.push_str(", turn slip asked for but not modelled");
        }
        if self.relaxation {
            s.push_str(", relaxation wanted");
        }
        if self.mirrored {
            s.push_str(", mirrored characteristics");
        }
        s
    }
}

/// TYRESIDE: the side the tire was measured on. 'UNKNOWN' or absent: left.
pub(crate) fn measured_side(file: &TirFile) -> Result<(Side, bool), TireError> {
    let Some(text) = file.text("TYRESIDE") else {
        return Ok((Side::Left, false));
    };
    match text.trim().to_ascii_uppercase().as_str() {
        "LEFT" => Ok((Side::Left, true)),
        "RIGHT" => Ok((Side::Right, true)),
        "UNKNOWN" | "" => Ok((Side::Left, false)),
        _ => {
            let e = file.entry("TYRESIDE").expect("read above");
            Err(file.bad_value(e, "TYRESIDE must be 'LEFT', 'RIGHT' or 'UNKNOWN'"))
        }
    }
}

/// FE_METHOD: 'YES' asks for the friction ellipse for combined slip.
pub(crate) fn friction_ellipse_asked(file: &TirFile) -> Result<bool, TireError> {
    let Some(text) = file.text("FE_METHOD") else {
        return Ok(false);
    };
    match text.trim().to_ascii_uppercase().as_str() {
        "YES" | "Y" | "TRUE" | "1" => Ok(true),
        "NO" | "N" | "FALSE" | "0" | "" => Ok(false),
        _ => {
            let e = file.entry("FE_METHOD").expect("read above");
            Err(file.bad_value(e, "FE_METHOD must be 'YES' or 'NO'"))
        }
    }
}
