//! Magic Formula tire models: PAC2002 / MF 5.2 (PROPERTY_FILE_FORMAT 'PAC2002', 'MF_05',
//! or 'USER' with FITTYP 5, 6, 21, 52) and MF 6.1 / 6.2 (FITTYP 61, 62).
//!
//! Steady-state Fx, Fy, Mz for pure and combined slip, plus Mx and My, with every scaling
//! factor of the file, the load and camber dependencies and, for MF 6.x, the inflation
//! pressure (INFLPRES / NOMPRES, [`MagicFormula::with_inflation_pressure`]).
//!
//! # Equations
//!
//! - PAC2002 and MF 5.2: Pacejka, *Tire and Vehicle Dynamics*, 2nd ed. (2006), eqs.
//!   4.E1-4.E78, with Adams' camber scaling LGAX / LGAY / LGAZ and MF-Tyre 5.2's My, Mx and
//!   relaxation lengths (PTX1-3, PTY1-2, LSGKP, LSGAL). The two share one set of equations.
//! - MF 6.1 and MF 6.2: Pacejka 3rd ed. (2012) and Besselink, Schmeitz & Pacejka (2010), as
//!   corrected by mfeval (M. Furlan) to match TNO's solver: PKY4 / PKY5, the camber stiffness
//!   Kyg0 (PKY6, PKY7), pressure terms PPX*, PPY*, PPZ*, PPMX1, QSY8, PFZ1, PCFX3, PCFY3, Mx
//!   with QSX1-QSX14, My with QSY1-QSY8, Mzr with QDZ10 / QDZ11 and LKZC, relaxation lengths
//!   from the carcass stiffness. MF 6.2 differs from 6.1 in its vertical (loaded radius)
//!   model, which is not part of this force model: both use the same equations here.
//!
//! See the submodules for the equations of each part and what differs between versions.
//! Turn slip is not modelled (TURNSLIP_COEFFICIENTS are read past; USE_MODE 5 is treated as
//! 4). Slips are used as given (no alpha* = tan(alpha), gamma* = sin(gamma), as MF-Tyre).
//!
//! # Sign conventions
//!
//! Everything is ISO-W, as in TNO / MF-Tyre and Adams property files, and as
//! [`TireInput`] is: the slip angle is ISO's, `tan(alpha) = V_cy / |V_cx|`, so a real tire's
//! cornering stiffness Kya is negative (Fy opposes the slip). No conversion is needed; a file
//! whose cornering stiffness at the nominal load is positive is refused (it is not in ISO-W
//! axes). [`TireModel::slip_stiffness`] reports `-Kya`, the positive magnitude.
//!
//! # Side
//!
//! TYRESIDE is the side the file was measured on ('UNKNOWN' or absent: left). Mounted on the
//! other side ([`MagicFormula::mounted_on`]), or with a negative USE_MODE, the tire is
//! mirrored: it evaluates `input.mirrored()` and returns `forces.mirrored()` (Fy, Mx, Mz
//! change sign, Fx and My do not).
//!
//! # Road friction
//!
//! `TireInput::mu` multiplies LMUX and LMUY (lambda*_mu of eq. 4.E7) wherever they appear:
//! peak forces, Bt and Br of the aligning moment, Dr. For MF 6.x the vertical shifts use the
//! digressive `lambda' = A_mu lambda* / (1 + (A_mu - 1) lambda*)` with A_mu = 10 (eq. 4.E8;
//! mfeval uses A_mu = 1, which equals it at lambda* = 1); for MF 5.2 `lambda' = lambda*`.
//! Below mu = 1e-6 the friction forces and Mz are 0 (Mx and My are still computed).
//!
//! # Low speed
//!
//! Below VXLOW (1 m/s when absent) the slip-independent offsets SHx, SVx, SHy, SVy, SVyk,
//! the pneumatic trail and the residual moment Mzr fade with
//! [`crate::slip::low_speed_factor`], as mfeval's reduction does; My follows
//! [`crate::slip::rolling_direction`]. Rolling backwards flips the trail and Mzr (cos(alpha')).
//!
//! # Robustness
//!
//! Loads <= 0 give all-zero forces; loads above 10 Fz0' are evaluated at 10 Fz0'; |kappa| is
//! held at 1e6, |alpha| and |gamma| at pi/2, mu at 10; every denominator is kept away from
//! zero, so finite inputs give finite outputs. Evaluation allocates nothing.
//!
//! # Missing coefficients
//!
//! FNOMIN, UNLOADED_RADIUS, PCX1, PDX1, PKX1, PCY1, PDY1, PKY1, PKY2, QBZ1, QCZ1, QDZ1 (and
//! NOMPRES for MF 6.x when a PP* coefficient is nonzero) are required ([`TireError::Missing`]).
//! Any other coefficient defaults to 0 and scaling factors to 1, except PKY4 = 2, Q_RE0 = 1,
//! LONGVL = 16.7 m/s, VXLOW = 1 m/s.

mod aligning;
mod lateral;
mod longitudinal;
mod magic;
mod overturning_rolling;
mod params;
mod relaxation;
mod rolling_radius;

use self::aligning::{Aligning, AligningInput, TrailAngles, TrailStage};
use self::lateral::Lateral;
use self::lateral::PureLateral;
use self::longitudinal::Longitudinal;
use self::longitudinal::PureLongitudinal;
pub(crate) use self::magic::{magic_cosine, magic_sine, sin_2atan_of};
use self::magic::{sgn1, CurvePoint};
use self::overturning_rolling::OverturningRolling;
use self::params::{any_nonzero, Family, General, Load};
use self::relaxation::Relaxation;
use self::rolling_radius::RollingRadius;
use crate::combined::{friction_ellipse, PureSlipForces};
use crate::model::{
    PeakFriction, RelaxationLengths, Side, SlipMode, SlipStiffness, TireDescription, TireForces,
    TireInput, TireModel,
};
use crate::slip::low_speed_factor;
use crate::switches::{friction_ellipse_asked, measured_side, Outputs, UseMode};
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

impl MfVersion {
    /// The name used in reports and error messages: "PAC2002", "MF 5.2", "MF 6.1", "MF 6.2".
    pub fn name(self) -> &'static str {
        match self {
            MfVersion::Pac2002 => "PAC2002",
            MfVersion::Mf52 => "MF 5.2",
            MfVersion::Mf61 => "MF 6.1",
            MfVersion::Mf62 => "MF 6.2",
        }
    }

    fn family(self) -> Family {
        match self {
            MfVersion::Pac2002 | MfVersion::Mf52 => Family::Mf52,
            MfVersion::Mf61 | MfVersion::Mf62 => Family::Mf6,
        }
    }
}

/// Coefficients the model cannot do without: (section, key).
const REQUIRED: [(&str, &str); 10] = [
    ("LONGITUDINAL_COEFFICIENTS", "PCX1"),
    ("LONGITUDINAL_COEFFICIENTS", "PDX1"),
    ("LONGITUDINAL_COEFFICIENTS", "PKX1"),
    ("LATERAL_COEFFICIENTS", "PCY1"),
    ("LATERAL_COEFFICIENTS", "PDY1"),
    ("LATERAL_COEFFICIENTS", "PKY1"),
    ("LATERAL_COEFFICIENTS", "PKY2"),
    ("ALIGNING_COEFFICIENTS", "QBZ1"),
    ("ALIGNING_COEFFICIENTS", "QCZ1"),
    ("ALIGNING_COEFFICIENTS", "QDZ1"),
];

/// Pressure coefficients a PAC2002 / MF 5.2 file may carry; this model ignores them.
const PRESSURE_KEYS_52: [&str; 13] = [
    "PPX1", "PPX2", "PPX3", "PPX4", "PPY1", "PPY2", "PPY3", "PPY4", "PPZ1", "PPZ2", "QPZ1", "QPZ2",
    "QPX1",
];

/// |kappa| beyond this is held here (the formulas saturate long before).
const MAX_KAPPA: f64 = 1.0e6;
/// Road friction multipliers beyond this are held here.
const MAX_MU: f64 = 10.0;
/// Below this road friction multiplier the friction forces are 0.
const MIN_MU: f64 = 1.0e-6;

/// A Magic Formula tire (PAC2002 / MF 5.2, MF 6.1, MF 6.2) built from a property file.
///
/// See the [module documentation](self) for equations, conventions and defaults.
#[derive(Clone, Debug)]
pub struct MagicFormula {
    version: MfVersion,
    general: General,
    longitudinal: Longitudinal,
    lateral: Lateral,
    aligning: Aligning,
    moments: OverturningRolling,
    radius: RollingRadius,
    relaxation: Relaxation,
    use_mode: UseMode,
    measured_side: Side,
    mounted_side: Side,
    /// Evaluate mirrored: mounted on the other side XOR negative USE_MODE.
    mirrored: bool,
    /// FE_METHOD = 'YES'.
    fe_method: bool,
    /// Combined Fx by the friction ellipse (FE_METHOD or no RBX1 / RCX1).
    fx_ellipse: bool,
    /// Combined Fy by the friction ellipse (FE_METHOD or no RBY1 / RCY1).
    fy_ellipse: bool,
    /// What was assumed while reading the file.
    notes: Vec<String>,
}

impl MagicFormula {
    /// Build from a parsed file holding the given version (see [`crate::detect_format`]).
    ///
    /// The tire is mounted on the side it was measured on (TYRESIDE) until
    /// [`MagicFormula::mounted_on`] says otherwise, at the file's INFLPRES (MF 6.x).
    pub fn from_tir(file: &TirFile, version: MfVersion) -> Result<Self, TireError> {
        let family = version.family();
        let model = version.name();
        let mut notes = Vec::new();
        let general = General::read(file, family, model, &mut notes)?;
        for (section, key) in REQUIRED {
            file.require(section, key, model)?;
        }
        let use_mode = UseMode::read(file)?;
        let (measured, side_given) = measured_side(file)?;
        let fe_method = friction_ellipse_asked(file)?;
        let longitudinal = Longitudinal::read(file, family)?;
        let lateral = Lateral::read(file, family)?;
        let aligning = Aligning::read(file, family)?;
        let moments = OverturningRolling::read(file, family)?;
        let radius = RollingRadius::read(file, family, &mut notes)?;
        let relaxation = Relaxation::read(file, family, &mut notes)?;

        if !side_given {
            notes.push("TYRESIDE absent or 'UNKNOWN': measured on the left".to_string());
        }
        notes.push(use_mode.describe());
        notes.push("turn slip is not modelled (TURNSLIP_COEFFICIENTS are ignored)".to_string());
        match family {
            Family::Mf52 => {
                if any_nonzero(file, &PRESSURE_KEYS_52)? {
                    notes.push(format!(
                        "{model}: inflation-pressure coefficients are ignored (pressure \
                         dependence is modelled for MF 6.x only)"
                    ));
                }
            }
            Family::Mf6 => {
                if file.entry("PKY4").is_none() {
                    notes.push("PKY4 absent: taken as 2".to_string());
                }
                if version == MfVersion::Mf62 {
                    notes.push(
                        "MF 6.2: forces and moments by the MF 6.1 equations (6.2 differs in \
                         the vertical model)"
                            .to_string(),
                    );
                }
            }
        }

        let mut tire = Self {
            version,
            general,
            fx_ellipse: fe_method || !longitudinal.has_combined_coefficients(),
            fy_ellipse: fe_method || !lateral.has_combined_coefficients(),
            longitudinal,
            lateral,
            aligning,
            moments,
            radius,
            relaxation,
            use_mode,
            measured_side: measured,
            mounted_side: measured,
            mirrored: use_mode.mirrored,
            fe_method,
            notes,
        };
        tire.apply_pressure();

        // ISO-W: Fy opposes the slip angle, Kya < 0. A positive one means other axes.
        let nominal = tire.general.load(tire.general.fz0);
        let kya0 = tire
            .lateral
            .cornering_stiffness(&tire.general, &nominal, 0.0);
        if kya0.is_nan() || kya0 >= 0.0 {
            let reason = format!(
                "the cornering stiffness at FNOMIN is {kya0:.1} N/rad; in ISO-W axes Fy opposes \
                 the slip angle (Kya < 0): is the file in SAE axes?"
            );
            return Err(match file.entry("PKY1") {
                Some(e) => file.bad_value(e, reason),
                None => TireError::Missing {
                    file: file.name().to_string(),
                    section: "LATERAL_COEFFICIENTS".into(),
                    key: "PKY1".into(),
                    model: version.name().into(),
                },
            });
        }
        Ok(tire)
    }

    /// The same tire mounted on `side`: mirrored when `side` is not the side it was measured
    /// on (TYRESIDE), and again when USE_MODE is negative.
    pub fn mounted_on(mut self, side: Side) -> Self {
        self.mounted_side = side;
        self.mirrored = (side != self.measured_side) != self.use_mode.mirrored;
        self
    }

    /// The same tire at inflation pressure `pa`, Pa (MF 6.x: replaces INFLPRES and changes
    /// every pressure term; MF 5.2 / PAC2002 and files without NOMPRES: no effect on the
    /// forces). A value that is not finite and > 0 is ignored.
    pub fn with_inflation_pressure(mut self, pa: f64) -> Self {
        if pa.is_finite() && pa > 0.0 {
            self.general.pressure = Some(pa);
            self.apply_pressure();
        }
        self
    }

    /// Inflation pressure in use, Pa (MF 6.x; `None` for MF 5.2 or when the file has neither
    /// INFLPRES nor NOMPRES and none was set).
    pub fn inflation_pressure_pa(&self) -> Option<f64> {
        match self.general.family {
            Family::Mf52 => None,
            Family::Mf6 => self.general.pressure,
        }
    }

    /// True when USE_MODE asks for relaxation behaviour (its tens digit is not 0, e.g. 14,
    /// 114, 124). The steady-state model does not relax by itself; the caller applies
    /// [`crate::transient`] with [`TireModel::relaxation_lengths`].
    pub fn wants_relaxation(&self) -> bool {
        self.use_mode.relaxation
    }

    /// The same tire with its cornering stiffness scaled by `factor` (> 0, dimensionless):
    /// the scaling factor LKY multiplied, as a user scales a property file for wear,
    /// temperature or a model that does not know the tire exactly (the aligning moment's
    /// stiffness, which LKY also scales, follows).
    pub fn scale_cornering_stiffness(&mut self, factor: f64) {
        self.lateral.scale_lky(factor);
    }

    /// The version the model was built as.
    pub fn version(&self) -> MfVersion {
        self.version
    }

    fn apply_pressure(&mut self) {
        self.general.update_pressure();
        let dpi = self.general.dpi;
        self.longitudinal.set_pressure(dpi);
        self.lateral.set_pressure(dpi);
        self.aligning.set_pressure(dpi);
        self.moments.set_pressure(&self.general);
        self.radius.set_pressure(dpi);
        self.relaxation.set_pressure(dpi);
    }

    /// Forces on the side the file was measured on.
    #[inline]
    fn evaluate_measured(&self, input: &TireInput, mode: SlipMode) -> TireForces {
        match self.prepare(input, mode) {
            Prepared::Done(forces) => forces,
            Prepared::Slips(stage) => {
                let (values, angles) = match &stage.pure {
                    Some(p) => (
                        std::array::from_fn(|j| {
                            if p.needed[j] {
                                p.points[j].value()
                            } else {
                                0.0
                            }
                        }),
                        Angles {
                            tan_alpha: stage.alpha.tan(),
                            cos_alpha: stage.alpha.cos(),
                            trail: p.trail.angles(),
                        },
                    ),
                    None => ([0.0; PURE_CURVES], Angles::default()),
                };
                self.finish(&stage, &values, &angles, mode)
            }
        }
    }

    /// An evaluation on the measured side up to its pure-slip curves, or its result when it
    /// needs none (no load, USE_MODE 0).
    #[inline]
    fn prepare(&self, input: &TireInput, mode: SlipMode) -> Prepared {
        let outputs = self.use_mode.outputs;
        let given_fz = input.fz_n;
        if given_fz.is_nan() || given_fz <= 0.0 || outputs == Outputs::FzOnly {
            return Prepared::Done(TireForces {
                fz_n: given_fz.max(0.0),
                ..TireForces::default()
            });
        }
        let half_pi = std::f64::consts::FRAC_PI_2;
        let mut kappa = input.kappa.clamp(-MAX_KAPPA, MAX_KAPPA);
        let mut alpha = input.alpha_rad.clamp(-half_pi, half_pi);
        match outputs {
            Outputs::Longitudinal => alpha = 0.0,
            Outputs::Lateral => kappa = 0.0,
            _ => {}
        }
        let gamma = input.gamma_rad.clamp(-half_pi, half_pi);
        let vx = input.vx_mps;
        let mu = if input.mu > MIN_MU {
            input.mu.min(MAX_MU)
        } else {
            0.0
        };
        let g = &self.general;
        let load = g.load(given_fz);
        let w = low_speed_factor(vx, g.vxlow);
        let pure = (mu > 0.0).then(|| {
            let px = self.longitudinal.pure(&load, gamma, mu, w);
            let py = self.lateral.pure(g, &load, gamma, mu, w);
            let ellipse = mode == SlipMode::Combined && (self.fx_ellipse || self.fy_ellipse);
            // MF 6.x's trail multiplies Fy0 at zero camber (see `friction_forces`).
            let flat = g.family == Family::Mf6 && gamma != 0.0;
            let flat_point = if flat {
                self.lateral.pure(g, &load, 0.0, mu, w).point(alpha)
            } else {
                CurvePoint::default()
            };
            let (lmuy, lky) = self.lateral.lmuy_lky();
            let trail = self.aligning.stage(
                g,
                lmuy,
                lky,
                &AligningInput {
                    load: &load,
                    alpha,
                    kappa,
                    gamma,
                    mu,
                    kya: py.kya,
                    shy: py.sh,
                    svy: py.sv,
                    by_cy: py.b * py.c,
                    kxk: (mode == SlipMode::Combined).then_some(px.kxk),
                },
            );
            PureSlip {
                trail,
                points: [
                    px.point(kappa),
                    py.point(alpha),
                    px.point(0.0),
                    py.point(0.0),
                    flat_point,
                ],
                needed: [true, true, ellipse, ellipse, flat],
                px,
                py,
            }
        });
        Prepared::Slips(SlipStage {
            given_fz,
            load,
            kappa,
            alpha,
            gamma,
            vx,
            w,
            pure,
        })
    }

    /// The forces from the pure-slip curves' values (in the order of [`PureSlip::points`];
    /// those not needed are not read).
    #[inline]
    fn finish(
        &self,
        st: &SlipStage,
        values: &[f64; PURE_CURVES],
        angles: &Angles,
        mode: SlipMode,
    ) -> TireForces {
        let (fx, fy, mz) = match &st.pure {
            Some(pure) => self.friction_forces(st, pure, values, angles, mode),
            None => (0.0, 0.0, 0.0),
        };
        let mut forces = TireForces {
            fx_n: fx,
            fy_n: fy,
            fz_n: st.given_fz,
            mx_nm: self.moments.mx(&self.general, &st.load, fy, st.gamma),
            my_nm: self
                .moments
                .my(&self.general, &st.load, fx, st.gamma, st.vx),
            mz_nm: mz,
        };
        match self.use_mode.outputs {
            Outputs::Longitudinal => {
                forces.fy_n = 0.0;
                forces.mx_nm = 0.0;
                forces.mz_nm = 0.0;
            }
            Outputs::Lateral => {
                forces.fx_n = 0.0;
                forces.my_nm = 0.0;
            }
            _ => {}
        }
        forces
    }

    /// Evaluate four tires at once (the four wheels of a car), their pure-slip curves as the
    /// lanes of [`crate::elementary::magic_sine`]: the same forces as four
    /// [`TireModel::evaluate`] calls, to the few 1e-16 relative the lane functions differ
    /// from libm.
    pub fn evaluate_four(
        tires: [&MagicFormula; 4],
        inputs: &[TireInput; 4],
        mode: SlipMode,
    ) -> [TireForces; 4] {
        // Whole vectors of the lane functions; lanes past 4 * PURE_CURVES stay flat zero curves.
        const N: usize = PADDED;
        let mut measured = *inputs;
        let mut prepared = [const { Prepared::Done(TireForces::ZERO) }; 4];
        // Lane w * PURE_CURVES + j: curve j of wheel w (unused lanes: flat zero curves).
        let (mut d, mut c, mut b, mut e, mut x) =
            ([0.0; N], [0.0; N], [0.0; N], [0.0; N], [0.0; N]);
        let mut sv = [0.0; N];
        for w in 0..4 {
            if tires[w].mirrored {
                measured[w] = inputs[w].mirrored();
            }
            prepared[w] = tires[w].prepare(&measured[w], mode);
            if let Prepared::Slips(SlipStage { pure: Some(p), .. }) = &prepared[w] {
                for (j, q) in p.points.iter().enumerate() {
                    let l = w * PURE_CURVES + j;
                    (d[l], c[l], b[l], e[l], x[l], sv[l]) = (q.d, q.c, q.b, q.e, q.x, q.sv);
                }
            }
        }
        let y = crate::elementary::magic_sine(&d, &c, &b, &e, &x);
        let angles = Self::angles_four(&prepared);
        let mut out = [TireForces::ZERO; 4];
        for w in 0..4 {
            out[w] = match &prepared[w] {
                Prepared::Done(f) => *f,
                Prepared::Slips(stage) => {
                    let mut values = [0.0; PURE_CURVES];
                    for j in 0..PURE_CURVES {
                        values[j] = y[w * PURE_CURVES + j] + sv[w * PURE_CURVES + j];
                    }
                    tires[w].finish(stage, &values, &angles[w], mode)
                }
            };
            if tires[w].mirrored {
                out[w] = out[w].mirrored();
            }
        }
        out
    }

    /// The [`Angles`] of four evaluations, their functions as lanes, in three rounds: tan of
    /// the slip angles, cos(alpha), atan(Bt Ct alpha_t); the equivalent slip angles' atan;
    /// the trail's cosine curve. (Wheels without friction get zeros, not read.)
    fn angles_four(prepared: &[Prepared; 4]) -> [Angles; 4] {
        use crate::elementary::{atan, cos, magic_cosine, tan};
        let stage = |w: usize| match &prepared[w] {
            Prepared::Slips(SlipStage {
                alpha,
                pure: Some(p),
                ..
            }) => Some((*alpha, &p.trail)),
            _ => None,
        };
        let mut slip = [0.0; 12];
        let mut alpha = [0.0; 4];
        let mut bct = [0.0; 4];
        for w in 0..4 {
            if let Some((a, t)) = stage(w) {
                (slip[w], slip[4 + w], slip[8 + w]) = (a, t.alpha_r, t.alpha_t);
                alpha[w] = a;
                bct[w] = t.bt * t.ct * t.alpha_t;
            }
        }
        let (tans, coss, atan_bct) = (tan(&slip), cos(&alpha), atan(&bct));
        let mut args = [0.0; 8];
        for w in 0..4 {
            if let Some((_, t)) = stage(w) {
                if let Some((r, tt)) = t.equivalent_arguments(tans[4 + w], tans[8 + w]) {
                    (args[w], args[4 + w]) = (r, tt);
                }
            }
        }
        let eq = atan(&args);
        let (mut ct, mut bt, mut et, mut at_eq) = ([0.0; 4], [0.0; 4], [0.0; 4], [0.0; 4]);
        let mut ar_eq = [0.0; 4];
        for w in 0..4 {
            if let Some((_, t)) = stage(w) {
                let atans = t.r2.map(|_| (eq[w], eq[4 + w]));
                (ar_eq[w], at_eq[w]) = t.equivalent(atans);
                (ct[w], bt[w], et[w]) = (t.ct, t.bt, t.et(atan_bct[w]));
            }
        }
        let trail = magic_cosine(&ct, &bt, &et, &at_eq);
        std::array::from_fn(|w| Angles {
            tan_alpha: tans[w],
            cos_alpha: coss[w],
            trail: TrailAngles {
                alpha_r_eq: ar_eq[w],
                trail_cosine: trail[w],
            },
        })
    }

    /// Fx, Fy, Mz (N, N, N m) for slips in the file's convention and `mu` > 0, from the
    /// pure-slip curves' values.
    #[inline]
    fn friction_forces(
        &self,
        st: &SlipStage,
        pure: &PureSlip,
        values: &[f64; PURE_CURVES],
        angles: &Angles,
        mode: SlipMode,
    ) -> (f64, f64, f64) {
        let g = &self.general;
        let SlipStage {
            load,
            kappa,
            alpha,
            gamma,
            vx,
            w,
            ..
        } = *st;
        let load = &load;
        let (px, py) = (&pure.px, &pure.py);
        let [fx0, fy0, fx0_at_zero, fy0_at_zero, fy0_flat] = *values;

        let (fx, fy, gyk, combined) = match mode {
            SlipMode::Pure => (fx0, fy0, 1.0, None),
            SlipMode::Combined => {
                let ellipse = if self.fx_ellipse || self.fy_ellipse {
                    Some(friction_ellipse(
                        kappa,
                        angles.tan_alpha,
                        &PureSlipForces {
                            fx0_n: fx0,
                            fy0_n: fy0,
                            fx0_at_zero_n: fx0_at_zero,
                            fy0_at_zero_n: fy0_at_zero,
                            peak_x_n: px.d.abs(),
                            peak_y_n: py.d.abs(),
                        },
                    ))
                } else {
                    None
                };
                let fx = match ellipse {
                    Some(e) if self.fx_ellipse => e.fx_n,
                    _ => self.longitudinal.weight(load, kappa, alpha, gamma) * fx0,
                };
                let (gyk, fy) = match ellipse {
                    Some(e) if self.fy_ellipse => (e.factor_y, e.fy_n),
                    _ => {
                        let (gyk, svyk) = self.lateral.weight(load, py, kappa, alpha, gamma, w);
                        (gyk, gyk * fy0 + svyk)
                    }
                };
                (fx, fy, gyk, Some((px.kxk, fx, fy)))
            }
        };

        // The lateral force the pneumatic trail multiplies (see `aligning`): MF 5.2
        // Fy - SVyk = Gyk Fy0 (mfeval takes SVyk with muy at zero camber here, which differs
        // only with camber); MF 6.x Gyk Fy0(gamma = 0). With the friction ellipse the
        // ellipse's Fy (5.2) or its reduction factor times Fy0(gamma = 0) (6.x).
        let fy_trail = match g.family {
            Family::Mf52 => {
                if combined.is_some() && self.fy_ellipse {
                    fy
                } else {
                    gyk * fy0
                }
            }
            Family::Mf6 => {
                let fy0_flat = if gamma == 0.0 { fy0 } else { fy0_flat };
                gyk * fy0_flat
            }
        };
        let mz = self.aligning.moment(
            g,
            &pure.trail,
            &angles.trail,
            sgn1(vx) * angles.cos_alpha,
            w,
            fy_trail,
            combined.map(|(_, fx, fy)| (fx, fy)),
        );
        (fx, fy, mz)
    }

    fn combined_slip_method(&self) -> String {
        let mf_x = "MF weighting function Gxa";
        let mf_y = "MF weighting functions Gyk, SVyk";
        match (self.fx_ellipse, self.fy_ellipse) {
            (false, false) => "MF weighting functions (Gxa, Gyk, SVyk)".to_string(),
            (true, true) if self.fe_method => "friction ellipse (FE_METHOD = 'YES')".to_string(),
            (true, true) => {
                "friction ellipse (the file has no RBX1/RCX1 and no RBY1/RCY1)".to_string()
            }
            (true, false) => format!("Fx: friction ellipse (no RBX1/RCX1); Fy: {mf_y}"),
            (false, true) => format!("Fx: {mf_x}; Fy: friction ellipse (no RBY1/RCY1)"),
        }
    }
}

/// Pure-slip curves of an evaluation: Fx0(kappa), Fy0(alpha), Fx0(0), Fy0(0) (the friction
/// ellipse's residuals) and Fy0(alpha) at zero camber (MF 6.x's trail).
const PURE_CURVES: usize = 5;

/// The lane count of [`MagicFormula::evaluate_four`], four wheels' curves rounded up to whole
/// vectors.
const PADDED: usize =
    (4 * PURE_CURVES).div_ceil(crate::elementary::LANES) * crate::elementary::LANES;

/// An evaluation before its pure-slip curves are evaluated.
// Lives on the stack for one evaluation; boxing the large variant would allocate in the
// plant's inner step.
#[allow(clippy::large_enum_variant)]
enum Prepared {
    /// No load, or USE_MODE 0: the result needs no curve.
    Done(TireForces),
    /// The clamped slips, the load and, with friction, the curves.
    Slips(SlipStage),
}

/// The inputs of an evaluation as the equations use them.
struct SlipStage {
    /// The load given, N (the equations use `load`, capped).
    given_fz: f64,
    load: Load,
    kappa: f64,
    alpha: f64,
    gamma: f64,
    vx: f64,
    /// Low-speed fade.
    w: f64,
    /// None when there is no friction.
    pure: Option<PureSlip>,
}

/// The transcendental values of an evaluation besides its curves: of the slip angle (the
/// friction ellipse's direction, cos(alpha')) and of the aligning moment.
#[derive(Clone, Copy, Debug, Default)]
struct Angles {
    tan_alpha: f64,
    cos_alpha: f64,
    trail: TrailAngles,
}

/// The pure-slip constants and the curve points of [`PURE_CURVES`].
struct PureSlip {
    /// The aligning moment before its transcendental functions.
    trail: TrailStage,
    px: PureLongitudinal,
    py: PureLateral,
    points: [CurvePoint; PURE_CURVES],
    /// Which points the evaluation reads (the others need not be evaluated).
    needed: [bool; PURE_CURVES],
}

impl TireModel for MagicFormula {
    #[inline]
    fn evaluate(&self, input: &TireInput, mode: SlipMode) -> TireForces {
        if self.mirrored {
            self.evaluate_measured(&input.mirrored(), mode).mirrored()
        } else {
            self.evaluate_measured(input, mode)
        }
    }

    fn default_mode(&self) -> SlipMode {
        self.use_mode.default_mode
    }

    fn nominal_load_n(&self) -> f64 {
        self.general.fz0
    }

    fn unloaded_radius_m(&self) -> f64 {
        self.general.r0
    }

    fn low_speed_threshold_mps(&self) -> f64 {
        self.general.vxlow
    }

    fn vertical_stiffness_n_per_m(&self) -> f64 {
        self.radius.vertical_stiffness()
    }

    fn effective_rolling_radius_m(&self, fz_n: f64, omega_radps: f64) -> f64 {
        self.radius
            .effective_radius(&self.general, fz_n, omega_radps)
    }

    /// Kxk (eq. 4.E15) and Kya (eq. 4.E25) at zero camber, the current pressure, mu = 1;
    /// the cornering stiffness as dFy/d(alpha_rad), i.e. positive for a sensible file.
    fn slip_stiffness(&self, fz_n: f64) -> SlipStiffness {
        if fz_n.is_nan() || fz_n <= 0.0 {
            return SlipStiffness {
                longitudinal_n: 0.0,
                cornering_n_per_rad: 0.0,
            };
        }
        let load = self.general.load(fz_n);
        SlipStiffness {
            longitudinal_n: self.longitudinal.slip_stiffness(&load),
            cornering_n_per_rad: -self.lateral.cornering_stiffness(&self.general, &load, 0.0),
        }
    }

    /// |Dx| / Fz and |Dy| / Fz (eqs. 4.E13, 4.E23) at zero camber, mu = 1.
    fn peak_friction(&self, fz_n: f64) -> PeakFriction {
        let load = self.general.load(fz_n.max(0.0));
        PeakFriction {
            mu_x: self.longitudinal.friction(&load, 0.0, 1.0).abs(),
            mu_y: self.lateral.friction(&load, 0.0, 1.0).abs(),
        }
    }

    fn relaxation_lengths(&self, fz_n: f64) -> RelaxationLengths {
        let load = self.general.load(fz_n.max(0.0));
        let kxk = self.longitudinal.slip_stiffness(&load);
        let kya = self.lateral.cornering_stiffness(&self.general, &load, 0.0);
        self.relaxation.lengths(&self.general, &load, kxk, kya)
    }

    fn describe(&self) -> TireDescription {
        let mut notes = self.notes.clone();
        if self.mounted_side != self.measured_side {
            notes.push(format!(
                "measured on the {:?} side, mounted on the {:?} side: mirrored",
                self.measured_side, self.mounted_side
            ));
        }
        TireDescription {
            model: self.version.name().to_string(),
            combined_slip: self.combined_slip_method(),
            measured_side: self.measured_side,
            mounted_side: self.mounted_side,
            default_mode: self.use_mode.default_mode,
            notes,
        }
    }
}
