//! Lateral force: pure slip Fy0(alpha) and the combined-slip weighting Gyk(kappa) with the
//! kappa-induced side force SVyk.
//!
//! Pacejka, *Tire and Vehicle Dynamics*, eqs. 4.E19-4.E30 (pure) and 4.E58-4.E67
//! (combined); MF 6.1 pressure terms from Besselink, Schmeitz & Pacejka (2010). The versions
//! differ in the pure-slip part:
//!
//! - PAC2002 / MF 5.2 (2nd ed.): camber gamma_y = gamma LGAY; cornering stiffness
//!   `Kya = PKY1 Fz0' sin(2 atan(Fz / (PKY2 Fz0'))) (1 - PKY3 |gamma_y|) LKY`; camber enters
//!   as a horizontal shift `PHY3 gamma_y` and a vertical shift `Fz (PVY3 + PVY4 dfz)
//!   gamma_y LMUY`; curvature `Ey = (PEY1 + PEY2 dfz)(1 - (PEY3 + PEY4 gamma_y) sgn(alpha_y))`.
//! - MF 6.1 / 6.2 (3rd ed., eqs. 4.E25-4.E30): `Kya = PKY1 Fz0' (1 + PPY1 dpi)
//!   (1 - PKY3 |gamma|) sin(PKY4 atan((Fz/Fz0') / ((PKY2 + PKY5 gamma^2)(1 + PPY2 dpi))))
//!   LKY`; camber stiffness `Kyg0 = Fz (PKY6 + PKY7 dfz)(1 + PPY5 dpi) LKYC` enters the
//!   horizontal shift as `(Kyg0 gamma - SVyg) / Kya`; PEY5 in Ey; PPY3-4 in muy; the
//!   digressive lambda'_muy (A_mu = 10) in the vertical shifts.

use super::magic::{cos_atan, digressive, magic_cosine, nonzero, sgn1, sin_2atan, CurvePoint, EPS};
use super::params::{coefficients, Family, General, Load};
use crate::tir::TirFile;
use crate::TireError;

coefficients! {
    /// The lateral coefficients of a property file.
    struct LateralCoefficients {
        pcy1: "PCY1" = 0.0,
        pdy1: "PDY1" = 0.0,
        pdy2: "PDY2" = 0.0,
        pdy3: "PDY3" = 0.0,
        pey1: "PEY1" = 0.0,
        pey2: "PEY2" = 0.0,
        pey3: "PEY3" = 0.0,
        pey4: "PEY4" = 0.0,
        pey5: "PEY5" = 0.0,
        pky1: "PKY1" = 0.0,
        pky2: "PKY2" = 0.0,
        pky3: "PKY3" = 0.0,
        // MF-Tyre's default: PKY4 = 2 gives the MF 5.2 shape sin(2 atan(..)).
        pky4: "PKY4" = 2.0,
        pky5: "PKY5" = 0.0,
        pky6: "PKY6" = 0.0,
        pky7: "PKY7" = 0.0,
        phy1: "PHY1" = 0.0,
        phy2: "PHY2" = 0.0,
        phy3: "PHY3" = 0.0,
        pvy1: "PVY1" = 0.0,
        pvy2: "PVY2" = 0.0,
        pvy3: "PVY3" = 0.0,
        pvy4: "PVY4" = 0.0,
        ppy1: "PPY1" = 0.0,
        ppy2: "PPY2" = 0.0,
        ppy3: "PPY3" = 0.0,
        ppy4: "PPY4" = 0.0,
        ppy5: "PPY5" = 0.0,
        rby1: "RBY1" = 0.0,
        rby2: "RBY2" = 0.0,
        rby3: "RBY3" = 0.0,
        rby4: "RBY4" = 0.0,
        rcy1: "RCY1" = 0.0,
        rey1: "REY1" = 0.0,
        rey2: "REY2" = 0.0,
        rhy1: "RHY1" = 0.0,
        rhy2: "RHY2" = 0.0,
        rvy1: "RVY1" = 0.0,
        rvy2: "RVY2" = 0.0,
        rvy3: "RVY3" = 0.0,
        rvy4: "RVY4" = 0.0,
        rvy5: "RVY5" = 0.0,
        rvy6: "RVY6" = 0.0,
        lcy: "LCY" = 1.0,
        lmuy: "LMUY" = 1.0,
        ley: "LEY" = 1.0,
        lky: "LKY" = 1.0,
        lhy: "LHY" = 1.0,
        lvy: "LVY" = 1.0,
        lgay: "LGAY" = 1.0,
        lkyc: "LKYC" = 1.0,
        lyka: "LYKA" = 1.0,
        lvyka: "LVYKA" = 1.0,
    }
}

/// The lateral part of the model, with its load-independent constants.
#[derive(Clone, Debug, PartialEq)]
pub(crate) struct Lateral {
    k: LateralCoefficients,
    family: Family,
    /// Shape factor Cy = PCY1 LCY (eq. 4.E21).
    cy: f64,
    /// A_mu of the digressive friction scaling (10 for MF 6.x, 1 = none for MF 5.2).
    a_mu: f64,
    /// (1 + PPY1 dpi), eq. 4.E25.
    ky_pressure: f64,
    /// (1 + PPY2 dpi), eq. 4.E25.
    ky_load_pressure: f64,
    /// (1 + PPY3 dpi + PPY4 dpi^2), eq. 4.E23.
    muy_pressure: f64,
    /// (1 + PPY5 dpi), eq. 4.E30.
    kyg_pressure: f64,
}

/// Pure lateral slip at one load, camber and friction: everything but the slip angle.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct PureLateral {
    /// Peak factor Dy = muy Fz, N (eq. 4.E22), signed as the file has it.
    pub(crate) d: f64,
    /// Shape factor Cy.
    pub(crate) c: f64,
    /// Stiffness factor By = Kya / (Cy Dy) (eq. 4.E26).
    pub(crate) b: f64,
    /// Ey = min(e_a (e_b - e_c sgn(alpha_y)), 1) (eq. 4.E24).
    e_a: f64,
    e_b: f64,
    e_c: f64,
    /// Horizontal shift SHy (faded at low speed), rad (eq. 4.E27).
    pub(crate) sh: f64,
    /// Vertical shift SVy (faded at low speed), N (eq. 4.E29).
    pub(crate) sv: f64,
    /// Cornering stiffness Kya, N/rad (eq. 4.E25), in the file's slip-angle convention.
    pub(crate) kya: f64,
    /// Friction coefficient muy (eq. 4.E23), signed as the file has it.
    pub(crate) mu: f64,
}

impl PureLateral {
    /// The curve point of Fy0(alpha), N (eq. 4.E19), alpha in the file's convention.
    #[inline]
    pub(crate) fn point(&self, alpha: f64) -> CurvePoint {
        let ay = alpha + self.sh;
        CurvePoint {
            d: self.d,
            c: self.c,
            b: self.b,
            e: (self.e_a * (self.e_b - self.e_c * sgn1(ay))).min(1.0),
            x: ay,
            sv: self.sv,
        }
    }
}

impl Lateral {
    /// Read the coefficients for a family of equations.
    pub(crate) fn read(file: &TirFile, family: Family) -> Result<Self, TireError> {
        let mut k = LateralCoefficients::read(file)?;
        let a_mu = match family {
            Family::Mf52 => {
                // Not part of MF 5.2 / PAC2002.
                k.pey5 = 0.0;
                k.rby4 = 0.0;
                1.0
            }
            Family::Mf6 => {
                // PHY3 and LGAY are MF 5.2 only; 6.x has the camber stiffness PKY6-7.
                k.phy3 = 0.0;
                k.lgay = 1.0;
                10.0
            }
        };
        Ok(Self {
            k,
            family,
            cy: k.pcy1 * k.lcy,
            a_mu,
            ky_pressure: 1.0,
            ky_load_pressure: 1.0,
            muy_pressure: 1.0,
            kyg_pressure: 1.0,
        })
    }

    /// Recompute the pressure factors for a normalised pressure change `dpi`.
    pub(crate) fn set_pressure(&mut self, dpi: f64) {
        let k = &self.k;
        self.ky_pressure = 1.0 + k.ppy1 * dpi;
        self.ky_load_pressure = 1.0 + k.ppy2 * dpi;
        self.muy_pressure = 1.0 + k.ppy3 * dpi + k.ppy4 * dpi * dpi;
        self.kyg_pressure = 1.0 + k.ppy5 * dpi;
    }

    /// True when the file has the combined-slip coefficients RBY1 and RCY1 (nonzero).
    pub(crate) fn has_combined_coefficients(&self) -> bool {
        self.k.rby1 != 0.0 && self.k.rcy1 != 0.0
    }

    /// Friction coefficient muy (eq. 4.E23), signed as the file has it.
    #[inline]
    pub(crate) fn friction(&self, load: &Load, gamma: f64, mu: f64) -> f64 {
        let k = &self.k;
        let gy = gamma * k.lgay;
        (k.pdy1 + k.pdy2 * load.dfz) * self.muy_pressure * (1.0 - k.pdy3 * gy * gy) * k.lmuy * mu
    }

    /// Cornering stiffness Kya, N/rad (eq. 4.E25), in the file's slip-angle convention.
    #[inline]
    pub(crate) fn cornering_stiffness(&self, general: &General, load: &Load, gamma: f64) -> f64 {
        let k = &self.k;
        let fz0 = general.fz0;
        match self.family {
            Family::Mf52 => {
                let gy = gamma * k.lgay;
                let x = load.fz / nonzero(k.pky2 * fz0, EPS);
                k.pky1 * fz0 * sin_2atan(x) * (1.0 - k.pky3 * gy.abs()) * k.lky
            }
            Family::Mf6 => {
                let den = nonzero(
                    (k.pky2 + k.pky5 * gamma * gamma) * self.ky_load_pressure,
                    EPS,
                );
                k.pky1
                    * fz0
                    * self.ky_pressure
                    * (1.0 - k.pky3 * gamma.abs())
                    * (k.pky4 * (load.fz / fz0 / den).atan()).sin()
                    * k.lky
            }
        }
    }

    /// Pure-slip constants at a load, camber, road friction `mu` (> 0) and low-speed fade `w`.
    #[inline]
    pub(crate) fn pure(
        &self,
        general: &General,
        load: &Load,
        gamma: f64,
        mu: f64,
        w: f64,
    ) -> PureLateral {
        let k = &self.k;
        let fz = load.fz;
        let dfz = load.dfz;
        let muy = self.friction(load, gamma, mu);
        let d = muy * fz;
        let kya = self.cornering_stiffness(general, load, gamma);
        let lmuy_prime = digressive(k.lmuy * mu, self.a_mu);
        let (sh, sv, e_b, e_c) = match self.family {
            Family::Mf52 => {
                let gy = gamma * k.lgay;
                let sh = (k.phy1 + k.phy2 * dfz) * k.lhy + k.phy3 * gy;
                let sv = fz
                    * ((k.pvy1 + k.pvy2 * dfz) * k.lvy + (k.pvy3 + k.pvy4 * dfz) * gy)
                    * lmuy_prime;
                (sh, sv, 1.0, k.pey3 + k.pey4 * gy)
            }
            Family::Mf6 => {
                let kyg0 = fz * (k.pky6 + k.pky7 * dfz) * self.kyg_pressure * k.lkyc;
                let svyg = fz * (k.pvy3 + k.pvy4 * dfz) * gamma * k.lkyc * lmuy_prime;
                let sh = (k.phy1 + k.phy2 * dfz) * k.lhy
                    + (kyg0 * gamma - svyg) / nonzero(kya + EPS * sgn1(kya), EPS);
                let sv = fz * (k.pvy1 + k.pvy2 * dfz) * k.lvy * lmuy_prime + svyg;
                (
                    sh,
                    sv,
                    1.0 + k.pey5 * gamma * gamma,
                    k.pey3 + k.pey4 * gamma,
                )
            }
        };
        PureLateral {
            d,
            c: self.cy,
            b: kya / nonzero(self.cy * d + EPS * sgn1(d), EPS),
            e_a: (k.pey1 + k.pey2 * dfz) * k.ley,
            e_b,
            e_c,
            sh: sh * w,
            sv: sv * w,
            kya,
            mu: muy,
        }
    }

    /// Combined-slip weighting Gyk(kappa) and kappa-induced side force SVyk, N (faded at low
    /// speed by `w`), eqs. 4.E58-4.E67: Fy = Gyk Fy0 + SVyk.
    #[inline]
    pub(crate) fn weight(
        &self,
        load: &Load,
        pure: &PureLateral,
        kappa: f64,
        alpha: f64,
        gamma: f64,
        w: f64,
    ) -> (f64, f64) {
        let k = &self.k;
        let dfz = load.dfz;
        let dvyk =
            pure.mu * load.fz * (k.rvy1 + k.rvy2 * dfz + k.rvy3 * gamma) * cos_atan(k.rvy4 * alpha);
        let svyk = dvyk * (k.rvy5 * (k.rvy6 * kappa).atan()).sin() * k.lvyka * w;
        let shyk = k.rhy1 + k.rhy2 * dfz;
        let eyk = (k.rey1 + k.rey2 * dfz).min(1.0);
        let cyk = k.rcy1;
        let byk = (k.rby1 + k.rby4 * gamma * gamma) * cos_atan(k.rby2 * (alpha - k.rby3)) * k.lyka;
        let g0 = magic_cosine(cyk, byk, eyk, shyk);
        let gyk = magic_cosine(cyk, byk, eyk, kappa + shyk) / nonzero(g0, EPS);
        (gyk, svyk)
    }

    /// The file's LMUY and LKY (used by the aligning moment).
    pub(crate) fn lmuy_lky(&self) -> (f64, f64) {
        (self.k.lmuy, self.k.lky)
    }

    /// LKY multiplied by `factor`.
    pub(crate) fn scale_lky(&mut self, factor: f64) {
        self.k.lky *= factor;
    }
}
