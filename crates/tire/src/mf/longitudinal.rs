//! Longitudinal force: pure slip Fx0(kappa) and the combined-slip weighting Gxa(alpha).
//!
//! Pacejka, *Tire and Vehicle Dynamics*, 2nd ed. (MF 5.2) and 3rd ed. (MF 6.1), eqs.
//! 4.E9-4.E18 (pure) and 4.E50-4.E57 (combined); pressure terms PPX1-4 from Besselink,
//! Schmeitz & Pacejka (2010), eqs. A4-A9. Differences between the versions:
//!
//! - PAC2002 / MF 5.2 scales camber by LGAX (gamma_x = gamma LGAX, 2nd ed. eq. 4.E11) and
//!   has no pressure terms and no RBX3;
//! - MF 6.x has PPX1-4 (slip stiffness and friction vs. pressure), RBX3 (camber in Bxa) and
//!   uses the digressive lambda'_mux (A_mu = 10) in the vertical shift SVx.

use super::magic::{cos_atan, digressive, magic_cosine, nonzero, sgn0, sgn1, CurvePoint, EPS};
use super::params::{coefficients, Family, Load};
use crate::tir::TirFile;
use crate::TireError;

coefficients! {
    /// The longitudinal coefficients of a property file.
    struct LongitudinalCoefficients {
        pcx1: "PCX1" = 0.0,
        pdx1: "PDX1" = 0.0,
        pdx2: "PDX2" = 0.0,
        pdx3: "PDX3" = 0.0,
        pex1: "PEX1" = 0.0,
        pex2: "PEX2" = 0.0,
        pex3: "PEX3" = 0.0,
        pex4: "PEX4" = 0.0,
        pkx1: "PKX1" = 0.0,
        pkx2: "PKX2" = 0.0,
        pkx3: "PKX3" = 0.0,
        phx1: "PHX1" = 0.0,
        phx2: "PHX2" = 0.0,
        pvx1: "PVX1" = 0.0,
        pvx2: "PVX2" = 0.0,
        ppx1: "PPX1" = 0.0,
        ppx2: "PPX2" = 0.0,
        ppx3: "PPX3" = 0.0,
        ppx4: "PPX4" = 0.0,
        rbx1: "RBX1" = 0.0,
        rbx2: "RBX2" = 0.0,
        rbx3: "RBX3" = 0.0,
        rcx1: "RCX1" = 0.0,
        rex1: "REX1" = 0.0,
        rex2: "REX2" = 0.0,
        rhx1: "RHX1" = 0.0,
        lcx: "LCX" = 1.0,
        lmux: "LMUX" = 1.0,
        lex: "LEX" = 1.0,
        lkx: "LKX" = 1.0,
        lhx: "LHX" = 1.0,
        lvx: "LVX" = 1.0,
        lgax: "LGAX" = 1.0,
        lxal: "LXAL" = 1.0,
    }
}

/// The longitudinal part of the model, with its load-independent constants.
#[derive(Clone, Debug, PartialEq)]
pub(crate) struct Longitudinal {
    k: LongitudinalCoefficients,
    /// Shape factor Cx = PCX1 LCX (eq. 4.E11).
    cx: f64,
    /// Camber scale: LGAX for MF 5.2, 1 for MF 6.x.
    lgax: f64,
    /// A_mu of the digressive friction scaling (10 for MF 6.x, 1 = none for MF 5.2).
    a_mu: f64,
    /// (1 + PPX1 dpi + PPX2 dpi^2), eq. 4.E15.
    kx_pressure: f64,
    /// (1 + PPX3 dpi + PPX4 dpi^2), eq. 4.E13.
    mux_pressure: f64,
}

/// Pure longitudinal slip at one load, camber and friction: everything but the slip.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct PureLongitudinal {
    /// Peak factor Dx = mux Fz, N (eq. 4.E12).
    pub(crate) d: f64,
    c: f64,
    b: f64,
    /// Curvature before its sign term: (PEX1 + PEX2 dfz + PEX3 dfz^2) LEX.
    e_base: f64,
    pex4: f64,
    /// Horizontal shift SHx (faded at low speed), eq. 4.E17.
    sh: f64,
    /// Vertical shift SVx (faded at low speed), N, eq. 4.E18.
    sv: f64,
    /// Slip stiffness Kxk = Bx Cx Dx, N, eq. 4.E15.
    pub(crate) kxk: f64,
}

impl PureLongitudinal {
    /// The curve point of Fx0(kappa), N (eq. 4.E9, with Ex <= 1 of eq. 4.E14).
    #[inline]
    pub(crate) fn point(&self, kappa: f64) -> CurvePoint {
        let kx = kappa + self.sh;
        CurvePoint {
            d: self.d,
            c: self.c,
            b: self.b,
            e: (self.e_base * (1.0 - self.pex4 * sgn0(kx))).min(1.0),
            x: kx,
            sv: self.sv,
        }
    }
}

impl Longitudinal {
    /// Read the coefficients for a family of equations.
    pub(crate) fn read(file: &TirFile, family: Family) -> Result<Self, TireError> {
        let mut k = LongitudinalCoefficients::read(file)?;
        let (lgax, a_mu) = match family {
            Family::Mf52 => {
                // Not part of MF 5.2 / PAC2002.
                k.rbx3 = 0.0;
                (k.lgax, 1.0)
            }
            Family::Mf6 => (1.0, 10.0),
        };
        Ok(Self {
            k,
            cx: k.pcx1 * k.lcx,
            lgax,
            a_mu,
            kx_pressure: 1.0,
            mux_pressure: 1.0,
        })
    }

    /// Recompute the pressure factors for a normalised pressure change `dpi`.
    pub(crate) fn set_pressure(&mut self, dpi: f64) {
        let k = &self.k;
        self.kx_pressure = 1.0 + k.ppx1 * dpi + k.ppx2 * dpi * dpi;
        self.mux_pressure = 1.0 + k.ppx3 * dpi + k.ppx4 * dpi * dpi;
    }

    /// True when the file has the combined-slip coefficients RBX1 and RCX1 (nonzero).
    pub(crate) fn has_combined_coefficients(&self) -> bool {
        self.k.rbx1 != 0.0 && self.k.rcx1 != 0.0
    }

    /// Friction coefficient mux (eq. 4.E13), signed as the file has it.
    #[inline]
    pub(crate) fn friction(&self, load: &Load, gamma: f64, mu: f64) -> f64 {
        let k = &self.k;
        let gx = gamma * self.lgax;
        (k.pdx1 + k.pdx2 * load.dfz) * self.mux_pressure * (1.0 - k.pdx3 * gx * gx) * k.lmux * mu
    }

    /// Slip stiffness Kxk, N (eq. 4.E15; no camber or friction dependence).
    #[inline]
    pub(crate) fn slip_stiffness(&self, load: &Load) -> f64 {
        let k = &self.k;
        load.fz
            * (k.pkx1 + k.pkx2 * load.dfz)
            * (k.pkx3 * load.dfz).exp()
            * self.kx_pressure
            * k.lkx
    }

    /// Pure-slip constants at a load, camber, road friction `mu` (> 0) and low-speed fade `w`.
    #[inline]
    pub(crate) fn pure(&self, load: &Load, gamma: f64, mu: f64, w: f64) -> PureLongitudinal {
        let k = &self.k;
        let dfz = load.dfz;
        let d = self.friction(load, gamma, mu) * load.fz;
        let kxk = self.slip_stiffness(load);
        let b = kxk / nonzero(self.cx * d + EPS * sgn1(d), EPS);
        let lmux_prime = digressive(k.lmux * mu, self.a_mu);
        PureLongitudinal {
            d,
            c: self.cx,
            b,
            e_base: (k.pex1 + k.pex2 * dfz + k.pex3 * dfz * dfz) * k.lex,
            pex4: k.pex4,
            sh: (k.phx1 + k.phx2 * dfz) * k.lhx * w,
            sv: load.fz * (k.pvx1 + k.pvx2 * dfz) * k.lvx * lmux_prime * w,
            kxk,
        }
    }

    /// Combined-slip weighting Gxa(alpha) (eqs. 4.E51-4.E57): Fx = Gxa Fx0.
    #[inline]
    pub(crate) fn weight(&self, load: &Load, kappa: f64, alpha: f64, gamma: f64) -> f64 {
        let k = &self.k;
        let cxa = k.rcx1;
        let exa = (k.rex1 + k.rex2 * load.dfz).min(1.0);
        let shxa = k.rhx1;
        let bxa = (k.rbx1 + k.rbx3 * gamma * gamma) * cos_atan(k.rbx2 * kappa) * k.lxal;
        let g0 = magic_cosine(cxa, bxa, exa, shxa);
        magic_cosine(cxa, bxa, exa, alpha + shxa) / nonzero(g0, EPS)
    }
}
