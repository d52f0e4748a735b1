//! Reading the coefficients of a property file, and the quantities every part shares:
//! nominal load, free radius, reference speed, low-speed threshold, inflation pressure.
//!
//! Absent coefficients take 0 and absent scaling factors 1, as MF-Tyre does; the few
//! exceptions (VXLOW 1 m/s, LONGVL 16.7 m/s, Q_RE0 1, PKY4 2) are given where they are read
//! and listed in the notes of [`crate::TireModel::describe`].

use crate::tir::TirFile;
use crate::TireError;

/// Declares a struct of `f64` coefficients, each read from a key of the property file with a
/// default for when the key is absent.
macro_rules! coefficients {
    ($(#[$meta:meta])* struct $name:ident { $($field:ident: $key:literal = $default:expr),* $(,)? }) => {
        $(#[$meta])*
        #[derive(Clone, Copy, Debug, PartialEq)]
        pub(crate) struct $name {
            $(pub(crate) $field: f64,)*
        }

        impl $name {
            /// Read from a property file; absent keys take their default.
            pub(crate) fn read(file: &$crate::tir::TirFile) -> Result<Self, $crate::TireError> {
                Ok(Self {
                    $($field: file.number_or($key, $default)?,)*
                })
            }
        }
    };
}
pub(crate) use coefficients;

/// Default reference speed LONGVL, m/s, when the file has none (MF-Tyre's default).
pub(crate) const DEFAULT_LONGVL_MPS: f64 = 16.7;
/// Default low-speed threshold VXLOW, m/s, when the file has none.
pub(crate) const DEFAULT_VXLOW_MPS: f64 = 1.0;
/// Loads are capped at this multiple of the scaled nominal load before the formulas see them
/// (their load polynomials mean nothing far beyond and could overflow).
pub(crate) const MAX_LOAD_FACTOR: f64 = 10.0;

/// The MF 6.x inflation-pressure coefficients (PP*): when any is nonzero, NOMPRES is needed.
pub(crate) const PRESSURE_KEYS: [&str; 12] = [
    "PPX1", "PPX2", "PPX3", "PPX4", "PPY1", "PPY2", "PPY3", "PPY4", "PPY5", "PPZ1", "PPZ2", "PPMX1",
];

/// The two families of equations.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) enum Family {
    /// PAC2002 / MF 5.2 (Pacejka 2nd ed., eqs. 4.E1-4.E78; MF-Tyre 5.2 equation manual).
    Mf52,
    /// MF 6.1 / 6.2 (Pacejka 3rd ed.; Besselink, Schmeitz, Pacejka 2010).
    Mf6,
}

/// The quantities shared by all parts of the model.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct General {
    /// Which equations.
    pub(crate) family: Family,
    /// FNOMIN, N (unscaled: mfeval and MF-Tyre use it in Mx, My, s, sigma_kappa, R_e).
    pub(crate) fnomin: f64,
    /// Scale factor of the nominal load LFZO.
    pub(crate) lfzo: f64,
    /// Scaled nominal load Fz0' = FNOMIN LFZO, N (eq. 4.E1).
    pub(crate) fz0: f64,
    /// Free radius R0, m.
    pub(crate) r0: f64,
    /// Reference speed LONGVL (V0), m/s.
    pub(crate) v0: f64,
    /// Low-speed threshold VXLOW, m/s.
    pub(crate) vxlow: f64,
    /// NOMPRES, Pa (MF 6.x; `None` when the file has none).
    pub(crate) nominal_pressure: Option<f64>,
    /// Inflation pressure in use, Pa (INFLPRES, or NOMPRES when absent, or as set).
    pub(crate) pressure: Option<f64>,
    /// Normalised pressure change dpi = (p - p0) / p0 (eq. 4.E2b); 0 for MF 5.2.
    pub(crate) dpi: f64,
    /// Pressure ratio p / p0 (1 for MF 5.2 or without NOMPRES).
    pub(crate) pressure_ratio: f64,
}

/// The load of one evaluation and what follows from it.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct Load {
    /// Normal load Fz, N (> 0, capped at [`MAX_LOAD_FACTOR`] Fz0').
    pub(crate) fz: f64,
    /// Normalised load change dfz = (Fz - Fz0') / Fz0' (eq. 4.E2a).
    pub(crate) dfz: f64,
}

impl General {
    /// Read and check FNOMIN, UNLOADED_RADIUS, LFZO, LONGVL, VXLOW and the pressures.
    pub(crate) fn read(
        file: &TirFile,
        family: Family,
        model: &str,
        notes: &mut Vec<String>,
    ) -> Result<Self, TireError> {
        let fnomin = file.require("VERTICAL", "FNOMIN", model)?;
        positive(file, "FNOMIN", fnomin, "the nominal load must be > 0 N")?;
        let r0 = file.require("DIMENSION", "UNLOADED_RADIUS", model)?;
        positive(file, "UNLOADED_RADIUS", r0, "the free radius must be > 0 m")?;
        let lfzo = file.number_or("LFZO", 1.0)?;
        positive(
            file,
            "LFZO",
            lfzo,
            "the nominal-load scale factor must be > 0",
        )?;
        let v0 = match file.number("LONGVL")? {
            Some(v) => {
                positive(file, "LONGVL", v, "the reference speed must be > 0 m/s")?;
                v
            }
            None => {
                notes.push(format!(
                    "LONGVL absent: reference speed {DEFAULT_LONGVL_MPS} m/s"
                ));
                DEFAULT_LONGVL_MPS
            }
        };
        let vxlow = match file.number("VXLOW")? {
            Some(v) => {
                if v < 0.0 {
                    let e = file.entry("VXLOW").expect("present");
                    return Err(file.bad_value(e, "the low-speed threshold must be >= 0 m/s"));
                }
                v
            }
            None => {
                notes.push(format!(
                    "VXLOW absent: low-speed threshold {DEFAULT_VXLOW_MPS} m/s"
                ));
                DEFAULT_VXLOW_MPS
            }
        };
        let (nominal_pressure, pressure) = match family {
            Family::Mf52 => (None, None),
            Family::Mf6 => {
                let nom = if any_nonzero(file, &PRESSURE_KEYS)? {
                    Some(file.require("OPERATING_CONDITIONS", "NOMPRES", model)?)
                } else {
                    file.number("NOMPRES")?
                };
                if let Some(p) = nom {
                    positive(file, "NOMPRES", p, "the nominal pressure must be > 0 Pa")?;
                }
                let infl = file.number("INFLPRES")?;
                if let Some(p) = infl {
                    positive(file, "INFLPRES", p, "the inflation pressure must be > 0 Pa")?;
                }
                if nom.is_none() {
                    notes.push(
                        "NOMPRES absent: the tire is evaluated at its nominal pressure \
                         (no PP* term is nonzero), with_inflation_pressure has no effect"
                            .to_string(),
                    );
                }
                (nom, infl.or(nom))
            }
        };
        let mut general = Self {
            family,
            fnomin,
            lfzo,
            fz0: fnomin * lfzo,
            r0,
            v0,
            vxlow,
            nominal_pressure,
            pressure,
            dpi: 0.0,
            pressure_ratio: 1.0,
        };
        general.update_pressure();
        Ok(general)
    }

    /// Recompute dpi and p / p0 from the pressures (MF 6.x; MF 5.2 keeps 0 and 1).
    pub(crate) fn update_pressure(&mut self) {
        (self.dpi, self.pressure_ratio) = match (self.family, self.nominal_pressure, self.pressure)
        {
            (Family::Mf6, Some(p0), Some(p)) => ((p - p0) / p0, p / p0),
            _ => (0.0, 1.0),
        };
    }

    /// The load state of an evaluation (`fz` > 0; capped).
    #[inline]
    pub(crate) fn load(&self, fz: f64) -> Load {
        let fz = fz.min(MAX_LOAD_FACTOR * self.fz0);
        Load {
            fz,
            dfz: (fz - self.fz0) / self.fz0,
        }
    }
}

/// `BadValue` unless `value > 0`.
fn positive(file: &TirFile, key: &str, value: f64, reason: &str) -> Result<(), TireError> {
    if value > 0.0 {
        return Ok(());
    }
    let e = file.entry(key).expect("the key was just read");
    Err(file.bad_value(e, reason))
}

/// True when any of `keys` is present with a nonzero number.
pub(crate) fn any_nonzero(file: &TirFile, keys: &[&str]) -> Result<bool, TireError> {
    for key in keys {
        if file.number(key)?.is_some_and(|v| v != 0.0) {
            return Ok(true);
        }
    }
    Ok(false)
}
