//! Self-aligning moment Mz: pneumatic trail t times a lateral force, the residual moment
//! Mzr, and for combined slip the moment arm s of Fx.
//!
//! Pacejka, *Tire and Vehicle Dynamics*, eqs. 4.E31-4.E49 (pure slip) and 4.E71-4.E78
//! (combined), with the corrections mfeval found to match TNO's solver: the trail and the
//! residual moment use Besselink et al. (2010) eqs. A58 (Bt with QBZ4 gamma + QBZ5 |gamma|),
//! A60 (Dt with QDZ3 gamma, no absolute value), A54-A55 (equivalent slip angles with
//! `atan(sqrt(tan^2 alpha + (Kxk/Kya)^2 kappa^2))`), A56 (s with the unscaled FNOMIN), and the
//! trail is multiplied by LFZO as TNO's dteval does. The versions differ in:
//!
//! - PAC2002 / MF 5.2: camber gamma_z = gamma LGAZ; Dr = Fz R0 ((QDZ6 + QDZ7 dfz) LRES +
//!   (QDZ8 + QDZ9 dfz) gamma_z) LMUY cos(alpha); the trail multiplies the lateral force with
//!   camber, `Mz = -t (Fy - SVyk) + Mzr + s Fx` (MF-Tyre 5.2 equation manual).
//! - MF 6.1 / 6.2: pressure terms PPZ1 (trail) and PPZ2 (residual moment); QDZ10, QDZ11
//!   (camber squared in Dr) with LKZC; the trail multiplies the lateral force at zero
//!   camber, `Mz = -t Fy'(gamma = 0) + Mzr + s Fx` (eqs. 4.E71-4.E74): camber acts through Mzr.
//!
//! The trail and the residual moment fade at low speed (mfeval's reduction) and change sign
//! when rolling backwards (cos(alpha') = sgn(Vx) cos(alpha), eq. 4.E6).

use super::magic::{cos_atan, magic_cosine, nonzero, sgn0, sgn1, EPS};
use super::params::{coefficients, Family, General, Load};
use crate::tir::TirFile;
use crate::TireError;

coefficients! {
    /// The aligning-moment coefficients of a property file.
    struct AligningCoefficients {
        qbz1: "QBZ1" = 0.0,
        qbz2: "QBZ2" = 0.0,
        qbz3: "QBZ3" = 0.0,
        qbz4: "QBZ4" = 0.0,
        qbz5: "QBZ5" = 0.0,
        qbz9: "QBZ9" = 0.0,
        qbz10: "QBZ10" = 0.0,
        qcz1: "QCZ1" = 0.0,
        qdz1: "QDZ1" = 0.0,
        qdz2: "QDZ2" = 0.0,
        qdz3: "QDZ3" = 0.0,
        qdz4: "QDZ4" = 0.0,
        qdz6: "QDZ6" = 0.0,
        qdz7: "QDZ7" = 0.0,
        qdz8: "QDZ8" = 0.0,
        qdz9: "QDZ9" = 0.0,
        qdz10: "QDZ10" = 0.0,
        qdz11: "QDZ11" = 0.0,
        qez1: "QEZ1" = 0.0,
        qez2: "QEZ2" = 0.0,
        qez3: "QEZ3" = 0.0,
        qez4: "QEZ4" = 0.0,
        qez5: "QEZ5" = 0.0,
        qhz1: "QHZ1" = 0.0,
        qhz2: "QHZ2" = 0.0,
        qhz3: "QHZ3" = 0.0,
        qhz4: "QHZ4" = 0.0,
        ppz1: "PPZ1" = 0.0,
        ppz2: "PPZ2" = 0.0,
        ssz1: "SSZ1" = 0.0,
        ssz2: "SSZ2" = 0.0,
        ssz3: "SSZ3" = 0.0,
        ssz4: "SSZ4" = 0.0,
        ltr: "LTR" = 1.0,
        lres: "LRES" = 1.0,
        lgaz: "LGAZ" = 1.0,
        lkzc: "LKZC" = 1.0,
        ls: "LS" = 1.0,
    }
}

/// The aligning-moment part of the model.
#[derive(Clone, Debug, PartialEq)]
pub(crate) struct Aligning {
    k: AligningCoefficients,
    /// Camber scale: LGAZ for MF 5.2, 1 for MF 6.x.
    lgaz: f64,
    /// (1 - PPZ1 dpi), eq. A60.
    trail_pressure: f64,
    /// (1 + PPZ2 dpi), eq. 4.E47.
    residual_pressure: f64,
}

/// What the aligning moment needs from the pure-slip curves and the inputs.
#[derive(Clone, Copy, Debug)]
pub(crate) struct AligningInput<'a> {
    /// Load state.
    pub(crate) load: &'a Load,
    /// Slip angle in the file's convention, rad.
    pub(crate) alpha: f64,
    /// Longitudinal slip.
    pub(crate) kappa: f64,
    /// Camber, rad.
    pub(crate) gamma: f64,
    /// Road friction multiplier (> 0).
    pub(crate) mu: f64,
    /// Cornering stiffness Kya at the actual camber, N/rad.
    pub(crate) kya: f64,
    /// Horizontal and vertical shifts of Fy0 at the actual camber (rad, N).
    pub(crate) shy: f64,
    /// Vertical shift of Fy0, N.
    pub(crate) svy: f64,
    /// By Cy of Fy0 at the actual camber (for Br, eq. 4.E45).
    pub(crate) by_cy: f64,
    /// Combined slip: Kxk, for the equivalent slip angles; `None` for pure slip (Mz0 of eq.
    /// 4.E31).
    pub(crate) kxk: Option<f64>,
}

/// The aligning moment's terms before its transcendental functions: what
/// [`Aligning::stage`] computes, and what the functions of its angles
/// ([`TrailAngles`]) and [`Aligning::moment`] complete.
#[derive(Clone, Copy, Debug, Default)]
pub(crate) struct TrailStage {
    /// Slip angles of the residual moment and of the trail, rad (eqs. 4.E37, 4.E38).
    pub(crate) alpha_r: f64,
    pub(crate) alpha_t: f64,
    /// Trail factors Bt, Ct, Dt.
    pub(crate) bt: f64,
    pub(crate) ct: f64,
    dt: f64,
    /// Et = min(e0 (1 + e1 atan(Bt Ct alpha_t)), 1) (eq. 4.E44).
    e0: f64,
    e1: f64,
    /// Residual moment factors Br, and Dr without cos(alpha').
    br: f64,
    dr: f64,
    /// Combined slip: (Kxk kappa / Kya')^2 of the equivalent slip angles (eqs. A54, A55).
    pub(crate) r2: Option<f64>,
    /// Moment arm of Fx: s = s0 + s1 Fy, m (eq. A56).
    s0: f64,
    s1: f64,
}

impl TrailStage {
    /// Et from `atan(Bt Ct alpha_t)`.
    #[inline]
    pub(crate) fn et(&self, atan_bct: f64) -> f64 {
        (self.e0 * (1.0 + self.e1 * atan_bct)).min(1.0)
    }

    /// Combined slip: the arguments `sqrt(tan^2(alpha) + r2)` whose atan (signed as alpha)
    /// are the equivalent slip angles, from `tan(alpha_r)`, `tan(alpha_t)`.
    #[inline]
    pub(crate) fn equivalent_arguments(&self, tan_r: f64, tan_t: f64) -> Option<(f64, f64)> {
        self.r2
            .map(|r2| ((tan_r * tan_r + r2).sqrt(), (tan_t * tan_t + r2).sqrt()))
    }

    /// The equivalent slip angles from the atan of [`TrailStage::equivalent_arguments`]
    /// (the slip angles themselves in pure slip).
    #[inline]
    pub(crate) fn equivalent(&self, atans: Option<(f64, f64)>) -> (f64, f64) {
        match atans {
            Some((r, t)) => (r * sgn0(self.alpha_r), t * sgn0(self.alpha_t)),
            None => (self.alpha_r, self.alpha_t),
        }
    }

    /// The angles one after another with libm (one evaluation).
    #[inline]
    pub(crate) fn angles(&self) -> TrailAngles {
        let et = self.et((self.bt * self.ct * self.alpha_t).atan());
        let args = self.equivalent_arguments(self.alpha_r.tan(), self.alpha_t.tan());
        let (alpha_r_eq, alpha_t_eq) = self.equivalent(args.map(|(r, t)| (r.atan(), t.atan())));
        TrailAngles {
            alpha_r_eq,
            trail_cosine: magic_cosine(self.ct, self.bt, et, alpha_t_eq),
        }
    }
}

/// The transcendental values of the aligning moment.
#[derive(Clone, Copy, Debug, Default)]
pub(crate) struct TrailAngles {
    /// Equivalent slip angle of the residual moment, rad.
    pub(crate) alpha_r_eq: f64,
    /// `cos(Ct atan(Bt at - Et (Bt at - atan(Bt at))))` at the equivalent trail slip angle.
    pub(crate) trail_cosine: f64,
}

impl Aligning {
    /// Read the coefficients for a family of equations.
    pub(crate) fn read(file: &TirFile, family: Family) -> Result<Self, TireError> {
        let mut k = AligningCoefficients::read(file)?;
        let lgaz = match family {
            Family::Mf52 => {
                // Not part of MF 5.2 / PAC2002.
                k.qdz10 = 0.0;
                k.qdz11 = 0.0;
                k.lkzc = 1.0;
                k.lgaz
            }
            Family::Mf6 => 1.0,
        };
        Ok(Self {
            k,
            lgaz,
            trail_pressure: 1.0,
            residual_pressure: 1.0,
        })
    }

    /// Recompute the pressure factors for a normalised pressure change `dpi`.
    pub(crate) fn set_pressure(&mut self, dpi: f64) {
        self.trail_pressure = 1.0 - self.k.ppz1 * dpi;
        self.residual_pressure = 1.0 + self.k.ppz2 * dpi;
    }

    /// The moment's terms before its transcendental functions.
    #[inline]
    pub(crate) fn stage(
        &self,
        general: &General,
        lmuy: f64,
        lky: f64,
        i: &AligningInput,
    ) -> TrailStage {
        let k = &self.k;
        let fz = i.load.fz;
        let dfz = i.load.dfz;
        let gz = i.gamma * self.lgaz;
        let lmuy_star = nonzero(lmuy * i.mu, EPS);
        // Shifts (eqs. 4.E34-4.E38).
        let sht = k.qhz1 + k.qhz2 * dfz + (k.qhz3 + k.qhz4 * dfz) * gz;
        let kya_prime = nonzero(i.kya + EPS * sgn1(i.kya), EPS);
        // Trail (eqs. A58, 4.E41, A60, 4.E44).
        let bt = (k.qbz1 + k.qbz2 * dfz + k.qbz3 * dfz * dfz)
            * (1.0 + k.qbz4 * gz + k.qbz5 * gz.abs())
            * lky
            / lmuy_star;
        let dt = (k.qdz1 + k.qdz2 * dfz)
            * self.trail_pressure
            * (1.0 + k.qdz3 * gz + k.qdz4 * gz * gz)
            * fz
            * (general.r0 / general.fz0)
            * k.ltr;
        // Residual moment (eqs. 4.E45-4.E47).
        let br = k.qbz9 * lky / lmuy_star + k.qbz10 * i.by_cy;
        let dr = fz
            * general.r0
            * ((k.qdz6 + k.qdz7 * dfz) * k.lres
                + ((k.qdz8 + k.qdz9 * dfz) * self.residual_pressure
                    + (k.qdz10 + k.qdz11 * dfz) * gz.abs())
                    * gz
                    * k.lkzc)
            * lmuy_star;
        let s_scale = general.r0 * k.ls;
        TrailStage {
            alpha_r: i.alpha + i.shy + i.svy / kya_prime,
            alpha_t: i.alpha + sht,
            bt,
            ct: k.qcz1,
            dt,
            e0: k.qez1 + k.qez2 * dfz + k.qez3 * dfz * dfz,
            e1: (k.qez4 + k.qez5 * gz) * std::f64::consts::FRAC_2_PI,
            br,
            dr,
            r2: i.kxk.map(|kxk| {
                let ratio = kxk / kya_prime * i.kappa;
                ratio * ratio
            }),
            s0: s_scale * (k.ssz1 + (k.ssz3 + k.ssz4 * dfz) * gz),
            s1: s_scale * k.ssz2 / general.fnomin,
        }
    }

    /// Self-aligning moment Mz, N m (in the file's convention; ISO-W for TNO files), from
    /// the stage, its angles, cos(alpha') = sgn(Vx) cos(alpha) (eq. 4.E6), the low-speed
    /// fade `w`, the lateral force the pneumatic trail multiplies, N, and in combined slip
    /// (Fx, Fy), N (for s Fx).
    #[inline]
    #[allow(clippy::too_many_arguments)]
    pub(crate) fn moment(
        &self,
        general: &General,
        st: &TrailStage,
        angles: &TrailAngles,
        cos_alpha_prime: f64,
        w: f64,
        fy_trail: f64,
        combined: Option<(f64, f64)>,
    ) -> f64 {
        let s_fx = combined.map_or(0.0, |(fx, fy)| (st.s0 + st.s1 * fy) * fx);
        // cos(atan(x)) = 1 / sqrt(1 + x^2), without the two transcendental calls.
        let mzr = st.dr * cos_alpha_prime * cos_atan(st.br * angles.alpha_r_eq) * w;
        let t = st.dt * angles.trail_cosine * cos_alpha_prime * general.lfzo * w;
        -t * fy_trail + mzr + s_fx
    }
}
