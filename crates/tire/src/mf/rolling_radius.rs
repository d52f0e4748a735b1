//! Vertical stiffness and effective rolling radius.
//!
//! MF-Tyre 5.2 / 6.1 (Besselink, Schmeitz & Pacejka 2010, eqs. 1, 5 and 7):
//!
//! ```text
//! R_Omega = R0 (Q_RE0 + Q_V1 (Omega R0 / V0)^2)          free radius grown by spin
//! Cz      = VERTICAL_STIFFNESS (1 + PFZ1 dpi)             (PFZ1: MF 6.x only)
//! R_e     = R_Omega - (Fz0 / Cz) (DREFF atan(BREFF Fz/Fz0) + FREFF Fz/Fz0)
//! ```
//!
//! with Fz0 = FNOMIN and V0 = LONGVL. Q_RE0 defaults to 1 (a ratio) when absent. A file
//! without BREFF, DREFF and FREFF gets the usual estimate `R_e = R_Omega - Fz / (3 Cz)`, and a
//! file without VERTICAL_STIFFNESS (or with 0) `R_e = R_Omega` (noted by `describe`).

use super::params::{coefficients, Family, General, MAX_LOAD_FACTOR};
use crate::tir::TirFile;
use crate::TireError;

/// Rim speeds beyond this (m/s) are held here in the spin growth of the radius.
const MAX_RIM_SPEED_MPS: f64 = 1.0e3;

coefficients! {
    /// The vertical coefficients of a property file.
    struct VerticalCoefficients {
        vertical_stiffness: "VERTICAL_STIFFNESS" = 0.0,
        breff: "BREFF" = 0.0,
        dreff: "DREFF" = 0.0,
        freff: "FREFF" = 0.0,
        q_re0: "Q_RE0" = 1.0,
        q_v1: "Q_V1" = 0.0,
        pfz1: "PFZ1" = 0.0,
    }
}

/// The vertical part of the model: stiffness and rolling radius.
#[derive(Clone, Debug, PartialEq)]
pub(crate) struct RollingRadius {
    k: VerticalCoefficients,
    /// True when BREFF, DREFF or FREFF is in the file.
    has_reff: bool,
    /// Vertical stiffness at the current pressure, N/m (0 when the file has none).
    cz: f64,
}

impl RollingRadius {
    /// Read the coefficients; `notes` gets what was assumed.
    pub(crate) fn read(
        file: &TirFile,
        family: Family,
        notes: &mut Vec<String>,
    ) -> Result<Self, TireError> {
        let mut k = VerticalCoefficients::read(file)?;
        if k.vertical_stiffness < 0.0 {
            let e = file.entry("VERTICAL_STIFFNESS").expect("read above");
            return Err(file.bad_value(e, "the vertical stiffness must be >= 0 N/m"));
        }
        if family == Family::Mf52 {
            k.pfz1 = 0.0;
        }
        let has_reff = ["BREFF", "DREFF", "FREFF"]
            .iter()
            .any(|key| file.entry(key).is_some());
        if k.vertical_stiffness == 0.0 {
            notes.push(
                "VERTICAL_STIFFNESS absent or 0: vertical stiffness reported as 0, the \
                 effective rolling radius ignores the load"
                    .to_string(),
            );
        } else if !has_reff {
            notes.push(
                "BREFF, DREFF, FREFF absent: effective rolling radius R_Omega - Fz/(3 Cz)"
                    .to_string(),
            );
        }
        if file.entry("Q_RE0").is_none() {
            notes.push("Q_RE0 absent: taken as 1".to_string());
        }
        Ok(Self {
            k,
            has_reff,
            cz: k.vertical_stiffness,
        })
    }

    /// Recompute the pressure-corrected vertical stiffness.
    pub(crate) fn set_pressure(&mut self, dpi: f64) {
        self.cz = (self.k.vertical_stiffness * (1.0 + self.k.pfz1 * dpi)).max(0.0);
    }

    /// Vertical stiffness Cz at the current pressure, N/m.
    pub(crate) fn vertical_stiffness(&self) -> f64 {
        self.cz
    }

    /// Effective rolling radius R_e, m, at load `fz_n` (N) and spin `omega_radps` (rad/s).
    pub(crate) fn effective_radius(&self, general: &General, fz_n: f64, omega_radps: f64) -> f64 {
        let k = &self.k;
        let rim_speed = (omega_radps * general.r0).clamp(-MAX_RIM_SPEED_MPS, MAX_RIM_SPEED_MPS);
        let v_ratio = rim_speed / general.v0;
        let r_omega = general.r0 * (k.q_re0 + k.q_v1 * v_ratio * v_ratio);
        let fz = fz_n.clamp(0.0, MAX_LOAD_FACTOR * general.fz0);
        if self.cz <= 0.0 || fz == 0.0 {
            return r_omega;
        }
        if !self.has_reff {
            return r_omega - fz / (3.0 * self.cz);
        }
        let fz_r = fz / general.fnomin;
        r_omega - (general.fnomin / self.cz) * (k.dreff * (k.breff * fz_r).atan() + k.freff * fz_r)
    }
}
