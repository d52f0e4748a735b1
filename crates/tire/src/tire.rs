//! [`Tire`]: any supported model, chosen from what a property file says it is.

use std::path::Path;

use crate::mf::{MagicFormula, MfVersion};
use crate::model::{
    PeakFriction, RelaxationLengths, Side, SlipMode, SlipStiffness, TireDescription, TireForces,
    TireInput, TireModel,
};
use crate::pac89::{Pac89, Pac89Four};
use crate::tir::TirFile;
use crate::TireError;

/// Supported property-file formats, as the error message lists them.
const SUPPORTED: &str = "PROPERTY_FILE_FORMAT 'PAC89', 'PAC2002', 'MF_05', 'MF_52', 'MF_61', \
'MF_62', or 'USER' with FITTYP 5, 6, 21, 52, 61 or 62";

/// A tire model of any supported kind. An enum rather than a trait object, so the plant
/// calls it without indirection or allocation.
// Both variants hold their coefficients inline: boxing would add an indirection per call.
#[allow(clippy::large_enum_variant)]
#[derive(Clone, Debug)]
pub enum Tire {
    /// Adams PAC89 (Bakker, Nyborg, Pacejka 1989).
    Pac89(Pac89),
    /// Magic Formula 5.2 (PAC2002, MF_05), 6.1 or 6.2.
    MagicFormula(MagicFormula),
}

/// Which model a file holds.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum TireFormat {
    /// PAC89.
    Pac89,
    /// A Magic Formula version.
    MagicFormula(MfVersion),
}

impl Tire {
    /// The same tire with its cornering stiffness scaled by `factor` (> 0, dimensionless;
    /// 1.15 = 15 % stiffer): LKY of a Magic Formula, A3 of PAC89 (see
    /// [`Pac89::scale_cornering_stiffness`], [`MagicFormula::scale_cornering_stiffness`]).
    pub fn with_cornering_stiffness_scaled(mut self, factor: f64) -> Self {
        match &mut self {
            Self::Pac89(t) => t.scale_cornering_stiffness(factor),
            Self::MagicFormula(t) => t.scale_cornering_stiffness(factor),
        }
        self
    }

    /// Read a `.tir` file and build the model it describes.
    pub fn from_file(path: impl AsRef<Path>) -> Result<Self, TireError> {
        Self::from_tir(&TirFile::read(path)?)
    }

    /// Build the model a parsed file describes.
    pub fn from_tir(file: &TirFile) -> Result<Self, TireError> {
        Ok(match detect_format(file)? {
            TireFormat::Pac89 => Tire::Pac89(Pac89::from_tir(file)?),
            TireFormat::MagicFormula(v) => Tire::MagicFormula(MagicFormula::from_tir(file, v)?),
        })
    }

    /// The same tire mounted on `side` (mirrored if the file was measured on the other).
    pub fn mounted_on(self, side: Side) -> Self {
        match self {
            Tire::Pac89(t) => Tire::Pac89(t.mounted_on(side)),
            Tire::MagicFormula(t) => Tire::MagicFormula(t.mounted_on(side)),
        }
    }

    fn inner(&self) -> &dyn TireModel {
        match self {
            Tire::Pac89(t) => t,
            Tire::MagicFormula(t) => t,
        }
    }
}

/// Four tires, the wheels of a car (FL, FR, RL, RR: index 0..4), kept ready to be evaluated
/// at once: the same forces as four [`TireModel::evaluate`] calls (to the few 1e-16
/// relative by which the lane functions of [`crate::elementary`] differ from libm). Four
/// PAC89 tires are evaluated as the four lanes of one formula ([`Pac89Four`]); four Magic
/// Formula tires with their curves as lanes ([`MagicFormula::evaluate_four`]); a mix one by
/// one.
#[derive(Clone, Debug)]
pub struct FourTires {
    tires: [Tire; 4],
    /// The four as lanes, when all are PAC89.
    pac89: Option<Pac89Four>,
}

impl FourTires {
    /// The four tires, mounted on their sides.
    pub fn new(tires: [Tire; 4]) -> Self {
        let pac89 = match &tires {
            [Tire::Pac89(a), Tire::Pac89(b), Tire::Pac89(c), Tire::Pac89(d)] => {
                Some(Pac89Four::new([a, b, c, d]))
            }
            _ => None,
        };
        Self { tires, pac89 }
    }

    /// The four tires.
    pub fn tires(&self) -> &[Tire; 4] {
        &self.tires
    }

    /// The forces of the four at their inputs (tire w at `inputs[w]`).
    #[inline]
    pub fn evaluate(&self, inputs: &[TireInput; 4], mode: SlipMode) -> [TireForces; 4] {
        if let Some(four) = &self.pac89 {
            let mut forces = [TireForces::ZERO; 4];
            four.evaluate(&mut inputs.clone(), None, mode, &mut forces);
            return forces;
        }
        self.evaluate_others(inputs, mode)
    }

    /// [`FourTires::evaluate`] for slip angles given by their tangents (the states of
    /// transient slip, [`crate::transient::TransientSlip::tan_alpha`]): the slip angles
    /// `atan(tan_alpha[w])` are written into the inputs' `alpha_rad`, then the forces into
    /// `forces` (written in place: the plant's inner loop copies nothing). Four PAC89 tires
    /// take the atan as lanes, and the tangent as it is.
    #[inline]
    pub fn evaluate_at_slip_tangents(
        &self,
        inputs: &mut [TireInput; 4],
        tan_alpha: &[f64; 4],
        mode: SlipMode,
        forces: &mut [TireForces; 4],
    ) {
        if let Some(four) = &self.pac89 {
            return four.evaluate(inputs, Some(tan_alpha), mode, forces);
        }
        for (input, t) in inputs.iter_mut().zip(tan_alpha) {
            input.alpha_rad = t.atan();
        }
        *forces = self.evaluate_others(inputs, mode);
    }

    /// The four tires' relaxation lengths at their loads `fz_n` (N), as
    /// [`TireModel::relaxation_lengths`] gives them (four PAC89 tires as lanes).
    #[inline]
    pub fn relaxation_lengths(&self, fz_n: &[f64; 4]) -> [RelaxationLengths; 4] {
        match &self.pac89 {
            Some(four) => four.relaxation_lengths(fz_n),
            None => std::array::from_fn(|w| self.tires[w].relaxation_lengths(fz_n[w])),
        }
    }

    /// Four tires that are not all PAC89.
    fn evaluate_others(&self, inputs: &[TireInput; 4], mode: SlipMode) -> [TireForces; 4] {
        match &self.tires {
            [Tire::MagicFormula(a), Tire::MagicFormula(b), Tire::MagicFormula(c), Tire::MagicFormula(d)] => {
                MagicFormula::evaluate_four([a, b, c, d], inputs, mode)
            }
            tires => std::array::from_fn(|w| tires[w].evaluate(&inputs[w], mode)),
        }
    }
}

impl std::ops::Index<usize> for FourTires {
    type Output = Tire;
    fn index(&self, w: usize) -> &Tire {
        &self.tires[w]
    }
}

/// Decide the model from PROPERTY_FILE_FORMAT and FITTYP.
pub fn detect_format(file: &TirFile) -> Result<TireFormat, TireError> {
    let unknown = |key: &str| {
        let e = file.entry(key);
        TireError::UnknownFormat {
            file: file.name().to_string(),
            line: e.map_or(0, |e| e.line),
            key: key.to_string(),
            value: e.map_or_else(|| "(absent)".to_string(), |e| e.raw.clone()),
            supported: SUPPORTED.to_string(),
        }
    };
    let fittyp = || -> Result<Option<MfVersion>, TireError> {
        let Some(v) = file.number("FITTYP")? else {
            return Ok(None);
        };
        match v as i64 {
            _ if v.fract() != 0.0 => Err(unknown("FITTYP")),
            5 | 6 | 21 | 52 => Ok(Some(MfVersion::Mf52)),
            61 => Ok(Some(MfVersion::Mf61)),
            62 => Ok(Some(MfVersion::Mf62)),
            _ => Err(unknown("FITTYP")),
        }
    };
    let format = file
        .text("PROPERTY_FILE_FORMAT")
        .map(|s| s.trim().to_ascii_uppercase());
    Ok(match format.as_deref() {
        Some("PAC89") => TireFormat::Pac89,
        Some("PAC2002") | Some("PAC02") => TireFormat::MagicFormula(MfVersion::Pac2002),
        Some("MF_05") | Some("MF_52") | Some("MF52") => TireFormat::MagicFormula(MfVersion::Mf52),
        Some("MF_61") | Some("MF61") => TireFormat::MagicFormula(MfVersion::Mf61),
        Some("MF_62") | Some("MF62") => TireFormat::MagicFormula(MfVersion::Mf62),
        Some("USER") | None => match fittyp()? {
            Some(v) => TireFormat::MagicFormula(v),
            None if format.is_none() => return Err(unknown("PROPERTY_FILE_FORMAT")),
            None => return Err(unknown("FITTYP")),
        },
        Some(_) => return Err(unknown("PROPERTY_FILE_FORMAT")),
    })
}

impl TireModel for Tire {
    #[inline]
    fn evaluate(&self, input: &TireInput, mode: SlipMode) -> TireForces {
        match self {
            Tire::Pac89(t) => t.evaluate(input, mode),
            Tire::MagicFormula(t) => t.evaluate(input, mode),
        }
    }
    #[inline]
    fn default_mode(&self) -> SlipMode {
        match self {
            Tire::Pac89(t) => t.default_mode(),
            Tire::MagicFormula(t) => t.default_mode(),
        }
    }
    #[inline]
    fn nominal_load_n(&self) -> f64 {
        match self {
            Tire::Pac89(t) => t.nominal_load_n(),
            Tire::MagicFormula(t) => t.nominal_load_n(),
        }
    }
    #[inline]
    fn unloaded_radius_m(&self) -> f64 {
        match self {
            Tire::Pac89(t) => t.unloaded_radius_m(),
            Tire::MagicFormula(t) => t.unloaded_radius_m(),
        }
    }
    #[inline]
    fn low_speed_threshold_mps(&self) -> f64 {
        match self {
            Tire::Pac89(t) => t.low_speed_threshold_mps(),
            Tire::MagicFormula(t) => t.low_speed_threshold_mps(),
        }
    }
    #[inline]
    fn vertical_stiffness_n_per_m(&self) -> f64 {
        match self {
            Tire::Pac89(t) => t.vertical_stiffness_n_per_m(),
            Tire::MagicFormula(t) => t.vertical_stiffness_n_per_m(),
        }
    }
    #[inline]
    fn effective_rolling_radius_m(&self, fz_n: f64, omega_radps: f64) -> f64 {
        match self {
            Tire::Pac89(t) => t.effective_rolling_radius_m(fz_n, omega_radps),
            Tire::MagicFormula(t) => t.effective_rolling_radius_m(fz_n, omega_radps),
        }
    }
    #[inline]
    fn slip_stiffness(&self, fz_n: f64) -> SlipStiffness {
        match self {
            Tire::Pac89(t) => t.slip_stiffness(fz_n),
            Tire::MagicFormula(t) => t.slip_stiffness(fz_n),
        }
    }
    #[inline]
    fn peak_friction(&self, fz_n: f64) -> PeakFriction {
        match self {
            Tire::Pac89(t) => t.peak_friction(fz_n),
            Tire::MagicFormula(t) => t.peak_friction(fz_n),
        }
    }
    #[inline]
    fn relaxation_lengths(&self, fz_n: f64) -> RelaxationLengths {
        match self {
            Tire::Pac89(t) => t.relaxation_lengths(fz_n),
            Tire::MagicFormula(t) => t.relaxation_lengths(fz_n),
        }
    }
    fn describe(&self) -> TireDescription {
        self.inner().describe()
    }
}
