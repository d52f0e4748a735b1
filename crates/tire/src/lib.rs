//! Magic Formula tire models for yawlab.
//!
//! - [`tir`]: the `.tir` property-file reader (sections, comments, `[UNITS]`).
//! - [`Tire`]: any supported model, built from a file with [`Tire::from_file`]:
//!   [`Pac89`] (Adams PAC89) and [`MagicFormula`] (PAC2002 / MF 5.2, MF 6.1, MF 6.2).
//! - [`TireModel`]: the one interface the vehicle calls; evaluation allocates nothing.
//! - [`slip`]: slip kinematics (seed eqs. 3-4) and the low-speed fade.
//! - [`transient`]: first-order relaxation of the slips.
//! - [`combined`]: the friction-ellipse combination (seed eq. 5).
//! - [`elementary`]: `atan`, `sin`, `cos`, `tan`, `exp` and the Magic Formula over lanes
//!   (AVX2), within a few 1e-16 of libm.
//! - [`lanes`]: numbers for formulas written once for one tire (`f64`) and four ([`lanes::F4`]).
//!
//! Axes ISO-W (x forward, y left, z up at the contact point), SI units, angles in radians.
//! Turn slip (MF 6.x TURNSLIP_COEFFICIENTS) is not modelled yet: those coefficients are
//! read past and the model behaves as with turn slip off.
#![warn(missing_docs)]
// TireError carries the file, line, key and value of what went wrong; it is only built while
// reading a file, never on the evaluation path, so its size costs nothing that matters.
#![allow(clippy::result_large_err)]

pub mod combined;
pub mod elementary;
mod error;
pub mod lanes;
pub mod mf;
mod model;
pub mod pac89;
pub mod slip;
mod switches;
pub mod tir;
mod tire;
pub mod transient;

pub use error::TireError;
pub use mf::{MagicFormula, MfVersion};
pub use model::{
    PeakFriction, RelaxationLengths, Side, SlipMode, SlipStiffness, TireDescription, TireForces,
    TireInput, TireModel,
};
pub use pac89::{Pac89, Pac89Four};
pub use tire::{detect_format, FourTires, Tire, TireFormat};
