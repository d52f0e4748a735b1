//! Relaxation lengths of the first-order transient slip model, at zero camber.
//!
//! - PAC2002 / MF 5.2 (MF-Tyre 5.2 equation manual, Pacejka 2nd ed. sec. 4.3.2):
//!   `sigma_kappa = (PTX1 + PTX2 dfz) exp(-PTX3 dfz) LSGKP R0 Fz / Fz0` and
//!   `sigma_alpha = PTY1 sin(2 atan(Fz / (PTY2 Fz0'))) R0 LFZO LSGAL`.
//! - MF 6.1 / 6.2 (Besselink, Schmeitz & Pacejka 2010, eqs. 17-19): the slip stiffness over
//!   the carcass stiffness, `sigma_kappa = |Kxk / Cx|`, `sigma_alpha = |Kya / Cy|` with
//!   `Cx = LONGITUDINAL_STIFFNESS (1 + PCFX1 dfz + PCFX2 dfz^2)(1 + PCFX3 dpi)` and
//!   `Cy = LATERAL_STIFFNESS (1 + PCFY1 dfz + PCFY2 dfz^2)(1 + PCFY3 dpi)`.
//!
//! Default when a file lacks those coefficients (PTX1 = PTX2 = 0, PTY1 = 0 or PTY2 = 0, or no
//! carcass stiffness for 6.x): the slip stiffness over the carcass stiffness when the file
//! has LONGITUDINAL_STIFFNESS / LATERAL_STIFFNESS, else sigma_kappa = 0.5 R0 and
//! sigma_alpha = R0 (typical car-tire values; noted by `describe`).

use super::params::{coefficients, Family, General, Load};
use crate::model::RelaxationLengths;
use crate::tir::TirFile;
use crate::TireError;

coefficients! {
    /// The relaxation and carcass-stiffness coefficients of a property file.
    struct RelaxationCoefficients {
        ptx1: "PTX1" = 0.0,
        ptx2: "PTX2" = 0.0,
        ptx3: "PTX3" = 0.0,
        pty1: "PTY1" = 0.0,
        pty2: "PTY2" = 0.0,
        lsgkp: "LSGKP" = 1.0,
        lsgal: "LSGAL" = 1.0,
        longitudinal_stiffness: "LONGITUDINAL_STIFFNESS" = 0.0,
        lateral_stiffness: "LATERAL_STIFFNESS" = 0.0,
        pcfx1: "PCFX1" = 0.0,
        pcfx2: "PCFX2" = 0.0,
        pcfx3: "PCFX3" = 0.0,
        pcfy1: "PCFY1" = 0.0,
        pcfy2: "PCFY2" = 0.0,
        pcfy3: "PCFY3" = 0.0,
    }
}

/// How one relaxation length is obtained.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum Source {
    /// The version's own formula (PTX / PTY for 5.2, K / C for 6.x).
    Formula,
    /// Slip stiffness over the carcass stiffness (a 5.2 file without PTX / PTY).
    Carcass,
    /// A fixed multiple of R0.
    Radius,
}

/// The relaxation-length part of the model.
#[derive(Clone, Debug, PartialEq)]
pub(crate) struct Relaxation {
    k: RelaxationCoefficients,
    family: Family,
    longitudinal: Source,
    lateral: Source,
    /// (1 + PCFX3 dpi) and (1 + PCFY3 dpi).
    cx_pressure: f64,
    cy_pressure: f64,
}

impl Relaxation {
    /// Read the coefficients; `notes` gets the defaults taken.
    pub(crate) fn read(
        file: &TirFile,
        family: Family,
        notes: &mut Vec<String>,
    ) -> Result<Self, TireError> {
        let mut k = RelaxationCoefficients::read(file)?;
        if family == Family::Mf52 {
            k.pcfx1 = 0.0;
            k.pcfx2 = 0.0;
            k.pcfx3 = 0.0;
            k.pcfy1 = 0.0;
            k.pcfy2 = 0.0;
            k.pcfy3 = 0.0;
        }
        let carcass_x = k.longitudinal_stiffness > 0.0;
        let carcass_y = k.lateral_stiffness > 0.0;
        let (own_x, own_y) = match family {
            Family::Mf52 => (
                k.ptx1 != 0.0 || k.ptx2 != 0.0,
                k.pty1 != 0.0 && k.pty2 != 0.0,
            ),
            Family::Mf6 => (carcass_x, carcass_y),
        };
        let pick = |own: bool, carcass: bool, what: &str, fallback: &str| {
            if own {
                (Source::Formula, None)
            } else if carcass {
                (
                    Source::Carcass,
                    Some(format!("{what}: slip stiffness / carcass stiffness")),
                )
            } else {
                (Source::Radius, Some(format!("{what}: {fallback}")))
            }
        };
        let (longitudinal, nx) = pick(
            own_x,
            carcass_x,
            "longitudinal relaxation length (no PTX1/PTX2 or LONGITUDINAL_STIFFNESS)",
            "0.5 R0",
        );
        let (lateral, ny) = pick(
            own_y,
            carcass_y,
            "lateral relaxation length (no PTY1/PTY2 or LATERAL_STIFFNESS)",
            "R0",
        );
        notes.extend(nx);
        notes.extend(ny);
        Ok(Self {
            k,
            family,
            longitudinal,
            lateral,
            cx_pressure: 1.0,
            cy_pressure: 1.0,
        })
    }

    /// Recompute the pressure factors for a normalised pressure change `dpi`.
    pub(crate) fn set_pressure(&mut self, dpi: f64) {
        self.cx_pressure = 1.0 + self.k.pcfx3 * dpi;
        self.cy_pressure = 1.0 + self.k.pcfy3 * dpi;
    }

    /// Relaxation lengths at a load (`fz` >= 0 N) with slip stiffnesses `kxk` (N) and `kya`
    /// (N/rad) at zero camber.
    pub(crate) fn lengths(
        &self,
        general: &General,
        load: &Load,
        kxk: f64,
        kya: f64,
    ) -> RelaxationLengths {
        let k = &self.k;
        let dfz = load.dfz;
        let over = |stiffness: f64, carcass: f64| {
            if carcass > 0.0 {
                (stiffness / carcass).abs()
            } else {
                0.0
            }
        };
        let cx = k.longitudinal_stiffness
            * (1.0 + k.pcfx1 * dfz + k.pcfx2 * dfz * dfz)
            * self.cx_pressure;
        let cy =
            k.lateral_stiffness * (1.0 + k.pcfy1 * dfz + k.pcfy2 * dfz * dfz) * self.cy_pressure;
        let longitudinal_m = match (self.longitudinal, self.family) {
            (Source::Formula, Family::Mf52) => {
                ((k.ptx1 + k.ptx2 * dfz) * (-k.ptx3 * dfz).exp() * k.lsgkp * general.r0 * load.fz
                    / general.fnomin)
                    .max(0.0)
            }
            (Source::Formula, Family::Mf6) | (Source::Carcass, _) => over(kxk, cx),
            (Source::Radius, _) => 0.5 * general.r0,
        };
        let lateral_m = match (self.lateral, self.family) {
            (Source::Formula, Family::Mf52) => {
                let x = load.fz / (k.pty2 * general.fz0);
                (k.pty1 * (2.0 * x.atan()).sin() * general.r0 * general.lfzo * k.lsgal).max(0.0)
            }
            (Source::Formula, Family::Mf6) | (Source::Carcass, _) => over(kya, cy),
            (Source::Radius, _) => general.r0,
        };
        RelaxationLengths {
            longitudinal_m,
            lateral_m,
        }
    }
}
