//! Overturning moment Mx and rolling-resistance moment My.
//!
//! - Mx, all versions: the MF 6.1 form mfeval validated against TNO (Besselink's draft of the
//!   2010 paper, its eq. 49), which contains the PAC2002 / MF 5.2 form (Pacejka 2nd ed. eq.
//!   4.E69 with Adams' QSX4-QSX11) as the special case QSX12 = QSX13 = QSX14 = PPMX1 = 0:
//!
//!   ```text
//!   Mx = R0 Fz LMX [QSX1 LVMX - QSX2 gamma (1 + PPMX1 dpi) - QSX12 gamma |gamma|
//!        + QSX3 Fy/Fz0 + QSX4 cos(QSX5 atan((QSX6 Fz/Fz0)^2)) sin(QSX7 gamma + QSX8 atan(QSX9 Fy/Fz0))
//!        + QSX10 atan(QSX11 Fz/Fz0) gamma] + R0 Fy LMX (QSX13 + QSX14 |gamma|)
//!   ```
//!
//!   QSX12-QSX14 and PPMX1 are read for MF 6.x only.
//! - My, PAC2002 / MF 5.2 (MF-Tyre 5.2 equation manual):
//!   `My = -R0 Fz LMY (QSY1 + QSY2 Fx/Fz0 + QSY3 |Vx/V0| + QSY4 (Vx/V0)^4)`.
//! - My, MF 6.1 / 6.2 (Besselink et al. 2010 eq. A48, book 3rd ed. eq. 4.E70 corrected):
//!   `My = -R0 Fz0 LMY (QSY1 + QSY2 Fx/Fz0 + QSY3 |Vx/V0| + QSY4 (Vx/V0)^4
//!   + (QSY5 + QSY6 Fz/Fz0) gamma^2) (Fz/Fz0)^QSY7 (p/p0)^QSY8`.
//!
//! Fz0 here is the unscaled FNOMIN and V0 is LONGVL. My changes sign with the rolling
//! direction, fading linearly to zero below VXLOW ([`crate::slip::rolling_direction`]).

use super::params::{coefficients, Family, General, Load};
use crate::slip::rolling_direction;
use crate::tir::TirFile;
use crate::TireError;

/// Speeds beyond this (m/s) are held here in the speed terms of My (they would overflow).
const MAX_SPEED_MPS: f64 = 1.0e3;

coefficients! {
    /// The overturning and rolling-resistance coefficients of a property file.
    struct MomentCoefficients {
        qsx1: "QSX1" = 0.0,
        qsx2: "QSX2" = 0.0,
        qsx3: "QSX3" = 0.0,
        qsx4: "QSX4" = 0.0,
        qsx5: "QSX5" = 0.0,
        qsx6: "QSX6" = 0.0,
        qsx7: "QSX7" = 0.0,
        qsx8: "QSX8" = 0.0,
        qsx9: "QSX9" = 0.0,
        qsx10: "QSX10" = 0.0,
        qsx11: "QSX11" = 0.0,
        qsx12: "QSX12" = 0.0,
        qsx13: "QSX13" = 0.0,
        qsx14: "QSX14" = 0.0,
        ppmx1: "PPMX1" = 0.0,
        qsy1: "QSY1" = 0.0,
        qsy2: "QSY2" = 0.0,
        qsy3: "QSY3" = 0.0,
        qsy4: "QSY4" = 0.0,
        qsy5: "QSY5" = 0.0,
        qsy6: "QSY6" = 0.0,
        qsy7: "QSY7" = 0.0,
        qsy8: "QSY8" = 0.0,
        lvmx: "LVMX" = 1.0,
        lmx: "LMX" = 1.0,
        lmy: "LMY" = 1.0,
    }
}

/// The Mx and My part of the model.
#[derive(Clone, Debug, PartialEq)]
pub(crate) struct OverturningRolling {
    k: MomentCoefficients,
    family: Family,
    /// (1 + PPMX1 dpi).
    mx_pressure: f64,
    /// (p / p0)^QSY8 (MF 6.x).
    my_pressure: f64,
}

impl OverturningRolling {
    /// Read the coefficients for a family of equations.
    pub(crate) fn read(file: &TirFile, family: Family) -> Result<Self, TireError> {
        let mut k = MomentCoefficients::read(file)?;
        if family == Family::Mf52 {
            // Not part of MF 5.2 / PAC2002.
            k.qsx12 = 0.0;
            k.qsx13 = 0.0;
            k.qsx14 = 0.0;
            k.ppmx1 = 0.0;
        }
        Ok(Self {
            k,
            family,
            mx_pressure: 1.0,
            my_pressure: 1.0,
        })
    }

    /// Recompute the pressure factors.
    pub(crate) fn set_pressure(&mut self, general: &General) {
        self.mx_pressure = 1.0 + self.k.ppmx1 * general.dpi;
        self.my_pressure = if self.k.qsy8 == 0.0 {
            1.0
        } else {
            general.pressure_ratio.powf(self.k.qsy8)
        };
    }

    /// Overturning moment Mx, N m, for a lateral force `fy` (N) and camber `gamma` (rad).
    #[inline]
    pub(crate) fn mx(&self, general: &General, load: &Load, fy: f64, gamma: f64) -> f64 {
        let k = &self.k;
        let fz_r = load.fz / general.fnomin;
        let fy_r = fy / general.fnomin;
        let mut bracket = k.qsx1 * k.lvmx - k.qsx2 * gamma * self.mx_pressure + k.qsx3 * fy_r;
        if k.qsx4 != 0.0 {
            let a = (k.qsx6 * fz_r).powi(2).atan();
            bracket += k.qsx4
                * (k.qsx5 * a).cos()
                * (k.qsx7 * gamma + k.qsx8 * (k.qsx9 * fy_r).atan()).sin();
        }
        if k.qsx10 != 0.0 {
            bracket += k.qsx10 * (k.qsx11 * fz_r).atan() * gamma;
        }
        bracket -= k.qsx12 * gamma * gamma.abs();
        general.r0 * load.fz * k.lmx * bracket
            + general.r0 * fy * k.lmx * (k.qsx13 + k.qsx14 * gamma.abs())
    }

    /// Rolling-resistance moment My, N m, for a longitudinal force `fx` (N), camber `gamma`
    /// (rad) and forward speed `vx` (m/s).
    #[inline]
    pub(crate) fn my(&self, general: &General, load: &Load, fx: f64, gamma: f64, vx: f64) -> f64 {
        let k = &self.k;
        let direction = rolling_direction(vx, general.vxlow);
        if direction == 0.0 {
            return 0.0;
        }
        let v = (vx.abs() / general.v0).min(MAX_SPEED_MPS / general.v0);
        let v4 = (v * v) * (v * v);
        let base = k.qsy1 + k.qsy2 * fx / general.fnomin + k.qsy3 * v + k.qsy4 * v4;
        let magnitude = match self.family {
            Family::Mf52 => general.r0 * load.fz * k.lmy * base,
            Family::Mf6 => {
                let fz_r = load.fz / general.fnomin;
                let load_term = if k.qsy7 == 0.0 {
                    1.0
                } else {
                    fz_r.powf(k.qsy7)
                };
                general.r0
                    * general.fnomin
                    * k.lmy
                    * (base + (k.qsy5 + k.qsy6 * fz_r) * gamma * gamma)
                    * load_term
                    * self.my_pressure
            }
        };
        -magnitude * direction
    }
}
