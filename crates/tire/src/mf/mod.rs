//! Magic Formula 5.2 (PAC2002, MF_05), 6.1 and 6.2. PLACEHOLDER: being written.

use crate::model::*;
use crate::tir::TirFile;
use crate::TireError;

/// Which Magic Formula a file holds.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum MfVersion {
    /// Adams PAC2002 (PROPERTY_FILE_FORMAT 'PAC2002').
    Pac2002,
    /// MF 5.2 (MF_05, or USER with FITTYP 5/6/21/52).
    Mf52,
    /// MF 6.1 (FITTYP 61).
    Mf61,
    /// MF 6.2 (FITTYP 62).
    Mf62,
}

/// A Magic Formula tire.
#[derive(Clone, Debug)]
pub struct MagicFormula {
    version: MfVersion,
}

impl MagicFormula {
    /// Build from a parsed file.
    pub fn from_tir(_file: &TirFile, version: MfVersion) -> Result<Self, TireError> {
        Ok(Self { version })
    }
    /// Mounted on a side.
    pub fn mounted_on(self, _side: Side) -> Self {
        self
    }
}

impl TireModel for MagicFormula {
    fn evaluate(&self, _input: &TireInput, _mode: SlipMode) -> TireForces {
        TireForces::default()
    }
    fn default_mode(&self) -> SlipMode {
        SlipMode::Combined
    }
    fn nominal_load_n(&self) -> f64 {
        0.0
    }
    fn unloaded_radius_m(&self) -> f64 {
        0.0
    }
    fn low_speed_threshold_mps(&self) -> f64 {
        1.0
    }
    fn vertical_stiffness_n_per_m(&self) -> f64 {
        0.0
    }
    fn effective_rolling_radius_m(&self, _fz_n: f64, _omega_radps: f64) -> f64 {
        0.0
    }
    fn slip_stiffness(&self, _fz_n: f64) -> SlipStiffness {
        SlipStiffness {
            longitudinal_n: 0.0,
            cornering_n_per_rad: 0.0,
        }
    }
    fn peak_friction(&self, _fz_n: f64) -> PeakFriction {
        PeakFriction {
            mu_x: 0.0,
            mu_y: 0.0,
        }
    }
    fn relaxation_lengths(&self, _fz_n: f64) -> RelaxationLengths {
        RelaxationLengths {
            longitudinal_m: 0.0,
            lateral_m: 0.0,
        }
    }
    fn describe(&self) -> TireDescription {
        TireDescription {
            model: format!("{:?}", self.version),
            combined_slip: String::new(),
            measured_side: Side::Left,
            mounted_side: Side::Left,
            default_mode: SlipMode::Combined,
            notes: vec![],
        }
    }
}
