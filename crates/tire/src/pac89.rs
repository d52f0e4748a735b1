//! Adams PAC89: the 1989 Magic Formula (Bakker, Nyborg, Pacejka, SAE 890087), as the Adams
//! PAC89 property file describes it (coefficients A0-A13, B0-B10, C0-C17), the model of the
//! seed paper.
//!
//! The coefficients keep their native units and axes inside the formulas: load in kN, slip
//! angle and camber in degrees, longitudinal slip in percent, forces in N and moments in N*m,
//! in Adams' "modified SAE" axes, where the formulas give Fy and Mz with the opposite sign of
//! ISO-W for the same ISO slip angle and camber (the example set's a3 > 0 makes Fy rise with
//! alpha). The boundary converts once: the formulas see `Fz/1000`, `alpha*180/pi`,
//! `gamma*180/pi`, `100*kappa`, and `Fy = -Fy_formula`, `Mz = -Mz_formula` come out (as
//! Project Chrono's ChPac89Tire does). Then a positive ISO slip angle gives a negative Fy,
//! and a positive camber (top of the wheel to the right) pushes to the right, as real tires do.
//!
//! Pure slip (Magic Formula `y = D sin(C atan(B x - E (B x - atan(B x)))) + Sv`, `x = X + Sh`):
//!
//! | | C | D | BCD | E | Sh | Sv |
//! |---|---|---|---|---|---|---|
//! | Fy | a0 | (a1 Fz + a2) Fz | a3 sin(2 atan(Fz/a4)) (1 - a5 abs(g)) | a6 Fz + a7 | a8 g + a9 Fz + a10 | a11 Fz g + a12 Fz + a13 |
//! | Fx | b0 | (b1 Fz + b2) Fz | (b3 Fz^2 + b4 Fz) exp(-b5 Fz) | b6 Fz^2 + b7 Fz + b8 | b9 Fz + b10 | 0 |
//! | Mz | c0 | c1 Fz^2 + c2 Fz | (c3 Fz^2 + c4 Fz)(1 - c6 abs(g)) exp(-c5 Fz) | (c7 Fz^2 + c8 Fz + c9)(1 - c10 abs(g)) | c11 g + c12 Fz + c13 | (c14 Fz^2 + c15 Fz) g + c16 Fz + c17 |
//!
//! with `B = BCD / (C D)`. Road friction `mu` multiplies D (and Sv of Fy) of all three, the
//! stiffness BCD is kept, as LMUX / LMUY do in the later Magic Formulas.
//!
//! Combined slip (USE_MODE 4, the default): friction ellipse ([`crate::combined`], seed eq. 5)
//! on Fx and Fy; the slip-driven part of Mz is reduced with Fy's factor, and the moments get
//! the contribution of the laterally deflected contact patch (seed eqs. 6-7): the patch moves
//! by `deflection = Fy / LATERAL_STIFFNESS` along y, so Fx acting there adds
//! `Mz = -Fx * deflection` and Fz adds `Mx = Fz * deflection` (ISO-W, moment = r x F). The
//! seed writes `Mz + Fx * deflection` in Adams' axes; in ISO-W the sign follows from the
//! geometry: braking (Fx < 0) raises the aligning moment towards positive values and driving
//! increases its magnitude, as measured tires do (Pacejka, *Tire and Vehicle Dynamics*, sec.
//! 4.3.2). Without LATERAL_STIFFNESS neither term is added. Rolling resistance:
//! `My = -ROLLING_RESISTANCE * Fz * R0` times the smooth rolling direction.
//!
//! Keys the Adams PAC89 file leaves out, and what is taken instead (each listed by
//! [`TireModel::describe`] when used): FNOMIN (the nominal load, used only for reporting and
//! relaxation) 4000 N; VXLOW 1 m/s; relaxation lengths from `K / LATERAL_STIFFNESS` and
//! `K / LONGITUDINAL_STIFFNESS`, else `sigma_alpha = R0`, `sigma_kappa = 0.5 R0`. Above FZMAX
//! (default 4 FNOMIN) the coefficients are evaluated at FZMAX and the forces scaled by
//! `Fz / FZMAX`, so a spurious load peak cannot turn `a1 Fz + a2` negative.

use crate::combined::{friction_ellipse, PureSlipForces};
use crate::elementary;
use crate::mf::{magic_sine, sin_2atan};
use crate::model::{
    PeakFriction, RelaxationLengths, Side, SlipMode, SlipStiffness, TireDescription, TireForces,
    TireInput, TireModel,
};
use crate::slip::{low_speed_factor, rolling_direction};
use crate::switches::{measured_side, Outputs, UseMode};
use crate::tir::TirFile;
use crate::TireError;

const DEG_PER_RAD: f64 = 180.0 / std::f64::consts::PI;
const MODEL: &str = "PAC89";
/// Nominal load taken when the file has no FNOMIN, N.
const DEFAULT_NOMINAL_LOAD_N: f64 = 4000.0;

/// An Adams PAC89 tire (see the module documentation for the formulas).
#[derive(Clone, Debug, PartialEq)]
pub struct Pac89 {
    /// Lateral coefficients A0..A13, native units.
    a: [f64; 14],
    /// Longitudinal coefficients B0..B10, native units.
    b: [f64; 11],
    /// Aligning coefficients C0..C17, native units.
    c: [f64; 18],
    unloaded_radius_m: f64,
    vertical_stiffness_n_per_m: f64,
    /// Lateral carcass stiffness for the Mz deflection term and sigma_alpha, N/m.
    lateral_stiffness_n_per_m: Option<f64>,
    /// Longitudinal carcass stiffness for sigma_kappa, N/m.
    longitudinal_stiffness_n_per_m: Option<f64>,
    rolling_resistance: f64,
    nominal_load_n: f64,
    max_load_n: f64,
    vx_low_mps: f64,
    measured_side: Side,
    mounted_side: Side,
    default_mode: SlipMode,
    /// A negative USE_MODE: the characteristics are mirrored as well.
    mirrored_characteristics: bool,
    notes: Vec<String>,
}

/// The three Magic Formula factors and the shifts of one curve, native units.
#[derive(Clone, Copy, Debug)]
struct Curve {
    b: f64,
    c: f64,
    d: f64,
    e: f64,
    sh: f64,
    sv: f64,
}

impl Curve {
    /// `D sin(C atan(B x - E (B x - atan(B x)))) + Sv` at `x = slip + Sh`.
    #[inline]
    fn at(&self, slip: f64) -> f64 {
        magic_sine(self.d, self.c, self.b, self.e, slip + self.sh) + self.sv
    }
}

/// Curves an evaluation needs: Fx0, Fy0, Mz0 at the slips, and the three at zero slip (the
/// residuals the friction ellipse keeps).
const CURVES: usize = 6;

/// An evaluation before its curves are evaluated.
enum Prepared {
    /// No load or no friction: the result needs no curve.
    Done(TireForces),
    /// The curves and what the result needs besides them.
    Curves(CurveSet),
}

/// The three curves of an evaluation, at its load, camber and friction.
struct CurveSet {
    /// Longitudinal, lateral, aligning (formula units and axes).
    curves: [Curve; 3],
    /// Longitudinal slip, %, and slip angle, deg.
    slips: [f64; 2],
    /// The load the coefficients were evaluated at, N.
    fz_eval_n: f64,
    /// Rolling resistance moment, N*m.
    my_nm: f64,
}

impl CurveSet {
    /// Each curve value the evaluation needs: the curve and the slip it is evaluated at
    /// (Fx0, Fy0, Mz0, then the three at zero slip).
    #[inline]
    fn lanes(&self) -> [(Curve, f64); CURVES] {
        let [lon, lat, ali] = self.curves;
        let [kappa_pct, alpha_deg] = self.slips;
        [
            (lon, kappa_pct),
            (lat, alpha_deg),
            (ali, alpha_deg),
            (lon, 0.0),
            (lat, 0.0),
            (ali, 0.0),
        ]
    }

    /// The curve values, one after another.
    #[inline]
    fn curve_values(&self) -> [f64; CURVES] {
        self.lanes().map(|(curve, slip)| curve.at(slip))
    }

    /// Only the three pure-slip values (the zero-slip ones are not used in pure slip).
    #[inline]
    fn curve_values_pure(&self) -> [f64; CURVES] {
        let l = self.lanes();
        [
            l[0].0.at(l[0].1),
            l[1].0.at(l[1].1),
            l[2].0.at(l[2].1),
            0.0,
            0.0,
            0.0,
        ]
    }
}

/// Below this load, kN (1 % of the 4000 N nominal load a PAC89 file is reported at), the
/// load-independent vertical shifts a13 and c17 fade linearly to zero: a tire with no load
/// makes no force, and a constant offset would otherwise exceed the friction the load
/// carries (seen by the property tests at loads of a few newtons). Above it the formulas are
/// the published ones, unchanged.
pub const LOW_LOAD_KN: f64 = 0.04;

/// The fade of the load-independent shifts at load `fz` (kN): `min(1, fz / LOW_LOAD_KN)`.
#[inline]
fn low_load(fz: f64) -> f64 {
    (fz / LOW_LOAD_KN).min(1.0)
}

/// `BCD / (C D)`, 0 where C D is 0 (then the curve is flat: D = 0 gives no force anyway).
#[inline]
fn stiffness_factor(bcd: f64, c: f64, d: f64) -> f64 {
    let cd = c * d;
    if cd != 0.0 {
        bcd / cd
    } else {
        0.0
    }
}

impl Pac89 {
    /// Build from a parsed PAC89 property file.
    pub fn from_tir(file: &TirFile) -> Result<Self, TireError> {
        let mut notes = Vec::new();
        let coefficients = |prefix: &str, section: &str, out: &mut [f64]| {
            for (i, v) in out.iter_mut().enumerate() {
                *v = file.require(section, &format!("{prefix}{i}"), MODEL)?;
            }
            Ok::<(), TireError>(())
        };
        let mut a = [0.0; 14];
        let mut b = [0.0; 11];
        let mut c = [0.0; 18];
        coefficients("A", "LATERAL_COEFFICIENTS", &mut a)?;
        coefficients("B", "LONGITUDINAL_COEFFICIENTS", &mut b)?;
        coefficients("C", "ALIGNING_COEFFICIENTS", &mut c)?;

        let positive = |section: &str, key: &str| -> Result<f64, TireError> {
            let v = file.require(section, key, MODEL)?;
            if v > 0.0 {
                Ok(v)
            } else {
                let e = file.entry(key).expect("present: require succeeded");
                Err(file.bad_value(e, "must be > 0"))
            }
        };
        let optional_positive = |key: &str| -> Result<Option<f64>, TireError> {
            match file.number(key)? {
                None => Ok(None),
                Some(v) if v > 0.0 => Ok(Some(v)),
                Some(_) => Err(file.bad_value(file.entry(key).expect("present"), "must be > 0")),
            }
        };
        let unloaded_radius_m = positive("DIMENSION", "UNLOADED_RADIUS")?;
        let vertical_stiffness_n_per_m = positive("PARAMETER", "VERTICAL_STIFFNESS")?;
        let lateral_stiffness_n_per_m = optional_positive("LATERAL_STIFFNESS")?;
        let longitudinal_stiffness_n_per_m = optional_positive("LONGITUDINAL_STIFFNESS")?;
        if lateral_stiffness_n_per_m.is_none() {
            notes.push(
                "LATERAL_STIFFNESS absent: no Fx*deflection term in Mz, sigma_alpha = R0".into(),
            );
        }
        if longitudinal_stiffness_n_per_m.is_none() {
            notes.push("LONGITUDINAL_STIFFNESS absent: sigma_kappa = 0.5 R0".into());
        }
        let rolling_resistance = match file.number("ROLLING_RESISTANCE")? {
            Some(v) if v >= 0.0 => v,
            Some(_) => {
                let e = file.entry("ROLLING_RESISTANCE").expect("present");
                return Err(file.bad_value(e, "must be >= 0"));
            }
            None => {
                notes.push("ROLLING_RESISTANCE absent: no rolling resistance".into());
                0.0
            }
        };
        let nominal_load_n = match optional_positive("FNOMIN")? {
            Some(v) => v,
            None => {
                notes.push(format!(
                    "FNOMIN absent: nominal load {DEFAULT_NOMINAL_LOAD_N} N (reporting only)"
                ));
                DEFAULT_NOMINAL_LOAD_N
            }
        };
        let max_load_n = optional_positive("FZMAX")?.unwrap_or(4.0 * nominal_load_n);
        let vx_low_mps = match file.number("VXLOW")? {
            Some(v) if v >= 0.0 => v,
            Some(_) => {
                return Err(file.bad_value(file.entry("VXLOW").expect("present"), "must be >= 0"))
            }
            None => {
                notes.push("VXLOW absent: 1 m/s".into());
                1.0
            }
        };
        let (measured_side, side_given) = measured_side(file)?;
        if !side_given {
            notes.push("TYRESIDE absent or 'UNKNOWN': measured on the left".into());
        }
        let use_mode = UseMode::read(file)?;
        if use_mode.outputs != Outputs::All {
            let e = file.entry("USE_MODE").expect("USE_MODE was read");
            return Err(file.bad_value(e, "PAC89 supports USE_MODE 3 (uncombined) or 4 (combined)"));
        }
        let default_mode = use_mode.default_mode;
        Ok(Self {
            a,
            b,
            c,
            unloaded_radius_m,
            vertical_stiffness_n_per_m,
            lateral_stiffness_n_per_m,
            longitudinal_stiffness_n_per_m,
            rolling_resistance,
            nominal_load_n,
            max_load_n,
            vx_low_mps,
            measured_side,
            mounted_side: measured_side,
            mirrored_characteristics: use_mode.mirrored,
            default_mode,
            notes,
        })
    }

    /// The same tire mounted on `side`: mirrored when the coefficients were measured on the
    /// other side.
    pub fn mounted_on(mut self, side: Side) -> Self {
        self.mounted_side = side;
        self
    }

    /// Lateral force curve at load `fz` (kN), camber `g` (deg), friction `mu`, fade `fade`.
    /// The load-independent vertical shift (a13) fades out below [`LOW_LOAD_KN`].
    #[inline]
    fn lateral(&self, fz: f64, g: f64, mu: f64, fade: f64) -> Curve {
        let a = &self.a;
        let c = a[0];
        let d = mu * (a[1] * fz + a[2]) * fz;
        // sin(2 atan(x)) = 2 x / (1 + x^2), without the two transcendental calls.
        let bcd = a[3] * sin_2atan(fz / a[4]) * (1.0 - a[5] * g.abs());
        Curve {
            b: stiffness_factor(bcd, c, d),
            c,
            d,
            e: a[6] * fz + a[7],
            sh: fade * (a[8] * g + a[9] * fz + a[10]),
            sv: fade * mu * (a[11] * fz * g + a[12] * fz + a[13] * low_load(fz)),
        }
    }

    /// Longitudinal force curve at load `fz` (kN), friction `mu`, fade `fade`.
    #[inline]
    fn longitudinal(&self, fz: f64, mu: f64, fade: f64) -> Curve {
        let b = &self.b;
        let c = b[0];
        let d = mu * (b[1] * fz + b[2]) * fz;
        let bcd = (b[3] * fz * fz + b[4] * fz) * (-b[5] * fz).exp();
        Curve {
            b: stiffness_factor(bcd, c, d),
            c,
            d,
            e: b[6] * fz * fz + b[7] * fz + b[8],
            sh: fade * (b[9] * fz + b[10]),
            sv: 0.0,
        }
    }

    /// Aligning moment curve at load `fz` (kN), camber `g` (deg), friction `mu`, fade `fade`.
    /// The load-independent vertical shift (c17) fades out below [`LOW_LOAD_KN`].
    #[inline]
    fn aligning(&self, fz: f64, g: f64, mu: f64, fade: f64) -> Curve {
        let k = &self.c;
        let c = k[0];
        let d = mu * (k[1] * fz * fz + k[2] * fz);
        let bcd = (k[3] * fz * fz + k[4] * fz) * (1.0 - k[6] * g.abs()) * (-k[5] * fz).exp();
        Curve {
            b: stiffness_factor(bcd, c, d),
            c,
            d,
            e: (k[7] * fz * fz + k[8] * fz + k[9]) * (1.0 - k[10] * g.abs()),
            sh: fade * (k[11] * g + k[12] * fz + k[13]),
            sv: fade
                * mu
                * ((k[14] * fz * fz + k[15] * fz) * g + k[16] * fz + k[17] * low_load(fz)),
        }
    }

    /// Evaluation on the measured side (no mirroring).
    fn evaluate_measured(&self, input: &TireInput, mode: SlipMode) -> TireForces {
        match self.prepare(input) {
            Prepared::Done(forces) => forces,
            Prepared::Curves(p) => {
                let values = match mode {
                    SlipMode::Pure => p.curve_values_pure(),
                    SlipMode::Combined => p.curve_values(),
                };
                self.finish(&p, &values, input, mode)
            }
        }
    }

    /// The curves of an evaluation on the measured side, or its result when it needs none
    /// (no load, no friction).
    #[inline]
    fn prepare(&self, input: &TireInput) -> Prepared {
        let fz_n = input.fz_n;
        if fz_n.is_nan() || fz_n <= 0.0 {
            return Prepared::Done(TireForces::default());
        }
        let roll = rolling_direction(input.vx_mps, self.vx_low_mps);
        let my_nm = -self.rolling_resistance * fz_n * self.unloaded_radius_m * roll;
        let mu = input.mu;
        if mu.is_nan() || mu <= 0.0 {
            return Prepared::Done(TireForces {
                fz_n,
                my_nm,
                ..TireForces::default()
            });
        }
        // Coefficients at min(Fz, FZMAX), forces scaled beyond it (see module doc).
        let fz_eval_n = fz_n.min(self.max_load_n);
        let fz = fz_eval_n / 1000.0;
        let g = input.gamma_rad * DEG_PER_RAD;
        let fade = low_speed_factor(input.vx_mps, self.vx_low_mps);
        Prepared::Curves(CurveSet {
            curves: [
                self.longitudinal(fz, mu, fade),
                self.lateral(fz, g, mu, fade),
                self.aligning(fz, g, mu, fade),
            ],
            slips: [input.kappa * 100.0, input.alpha_rad * DEG_PER_RAD],
            fz_eval_n,
            my_nm,
        })
    }

    /// The forces from the curves' values ([`CurveSet::curve_values`]).
    #[inline]
    fn finish(
        &self,
        p: &CurveSet,
        values: &[f64; CURVES],
        input: &TireInput,
        mode: SlipMode,
    ) -> TireForces {
        let [lon, lat, _] = &p.curves;
        let [fx0, fy, mz, fx_zero, fy_zero, mz_zero] = *values;
        // Modified SAE -> ISO-W: Fy and Mz change sign (module doc).
        let (fy0, mz0) = (-fy, -mz);
        let (fx, fy, mz, mx) = match mode {
            SlipMode::Pure => (fx0, fy0, mz0, 0.0),
            SlipMode::Combined => {
                let pure = PureSlipForces {
                    fx0_n: fx0,
                    fy0_n: fy0,
                    fx0_at_zero_n: fx_zero,
                    fy0_at_zero_n: -fy_zero,
                    peak_x_n: lon.d.abs(),
                    peak_y_n: lat.d.abs(),
                };
                let comb = friction_ellipse(input.kappa, input.alpha_rad.tan(), &pure);
                let mz_zero = -mz_zero;
                let mut mz = mz_zero + comb.factor_y * (mz0 - mz_zero);
                let mut mx = 0.0;
                if let Some(k) = self.lateral_stiffness_n_per_m {
                    let deflection_m = comb.fy_n / k;
                    mz -= comb.fx_n * deflection_m;
                    mx = p.fz_eval_n * deflection_m;
                }
                (comb.fx_n, comb.fy_n, mz, mx)
            }
        };
        let load_scale = input.fz_n / p.fz_eval_n;
        TireForces {
            fx_n: fx * load_scale,
            fy_n: fy * load_scale,
            fz_n: input.fz_n,
            mx_nm: mx * load_scale,
            my_nm: p.my_nm,
            mz_nm: mz * load_scale,
        }
    }

    /// Evaluate four tires at once (the four wheels of a car), their curves as the lanes of
    /// [`elementary::magic_sine`]: the same forces as four [`TireModel::evaluate`] calls, to
    /// the few 1e-16 relative the lane functions differ from libm.
    pub fn evaluate_four(
        tires: [&Pac89; 4],
        inputs: &[TireInput; 4],
        mode: SlipMode,
    ) -> [TireForces; 4] {
        let mut measured = *inputs;
        let mut prepared = [const { Prepared::Done(TireForces::ZERO) }; 4];
        // Lane w * CURVES + j: curve j of wheel w (a wheel with no curves: a flat zero curve).
        let mut d = [0.0; 4 * CURVES];
        let mut c = [0.0; 4 * CURVES];
        let mut b = [0.0; 4 * CURVES];
        let mut e = [0.0; 4 * CURVES];
        let mut x = [0.0; 4 * CURVES];
        let mut sv = [0.0; 4 * CURVES];
        for w in 0..4 {
            if tires[w].mirrored() {
                measured[w] = inputs[w].mirrored();
            }
            prepared[w] = tires[w].prepare(&measured[w]);
            if let Prepared::Curves(p) = &prepared[w] {
                for (j, (curve, slip)) in p.lanes().into_iter().enumerate() {
                    let l = w * CURVES + j;
                    (d[l], c[l], b[l], e[l], sv[l]) =
                        (curve.d, curve.c, curve.b, curve.e, curve.sv);
                    x[l] = slip + curve.sh;
                }
            }
        }
        let y = elementary::magic_sine(&d, &c, &b, &e, &x);
        let mut out = [TireForces::ZERO; 4];
        for w in 0..4 {
            out[w] = match &prepared[w] {
                Prepared::Done(f) => *f,
                Prepared::Curves(p) => {
                    let mut values = [0.0; CURVES];
                    for j in 0..CURVES {
                        values[j] = y[w * CURVES + j] + sv[w * CURVES + j];
                    }
                    tires[w].finish(p, &values, &measured[w], mode)
                }
            };
            if tires[w].mirrored() {
                out[w] = out[w].mirrored();
            }
        }
        out
    }

    fn mirrored(&self) -> bool {
        (self.mounted_side != self.measured_side) != self.mirrored_characteristics
    }
}

impl TireModel for Pac89 {
    fn evaluate(&self, input: &TireInput, mode: SlipMode) -> TireForces {
        if self.mirrored() {
            self.evaluate_measured(&input.mirrored(), mode).mirrored()
        } else {
            self.evaluate_measured(input, mode)
        }
    }

    fn default_mode(&self) -> SlipMode {
        self.default_mode
    }

    fn nominal_load_n(&self) -> f64 {
        self.nominal_load_n
    }

    fn unloaded_radius_m(&self) -> f64 {
        self.unloaded_radius_m
    }

    fn low_speed_threshold_mps(&self) -> f64 {
        self.vx_low_mps
    }

    fn vertical_stiffness_n_per_m(&self) -> f64 {
        self.vertical_stiffness_n_per_m
    }

    /// `R0 - deflection / 3`, the usual radial-tire approximation (loaded radius
    /// `R0 - Fz / k_z`, `R_e = (2 R0 + R_l) / 3`); PAC89 files carry no rolling-radius data.
    fn effective_rolling_radius_m(&self, fz_n: f64, _omega_radps: f64) -> f64 {
        let deflection = fz_n.max(0.0) / self.vertical_stiffness_n_per_m;
        (self.unloaded_radius_m - deflection / 3.0).max(0.5 * self.unloaded_radius_m)
    }

    fn slip_stiffness(&self, fz_n: f64) -> SlipStiffness {
        let fz = fz_n.max(0.0) / 1000.0;
        let lat = self.lateral(fz, 0.0, 1.0, 1.0);
        let lon = self.longitudinal(fz, 1.0, 1.0);
        SlipStiffness {
            // N/% -> N per unit slip; N/deg -> N/rad.
            longitudinal_n: lon.b * lon.c * lon.d * 100.0,
            cornering_n_per_rad: lat.b * lat.c * lat.d * DEG_PER_RAD,
        }
    }

    fn peak_friction(&self, fz_n: f64) -> PeakFriction {
        let fz = fz_n.max(1e-9) / 1000.0;
        PeakFriction {
            mu_x: (self.b[1] * fz + self.b[2]) / 1000.0,
            mu_y: (self.a[1] * fz + self.a[2]) / 1000.0,
        }
    }

    fn relaxation_lengths(&self, fz_n: f64) -> RelaxationLengths {
        let k = self.slip_stiffness(fz_n);
        let r0 = self.unloaded_radius_m;
        RelaxationLengths {
            longitudinal_m: self
                .longitudinal_stiffness_n_per_m
                .map_or(0.5 * r0, |c| k.longitudinal_n / c),
            lateral_m: self
                .lateral_stiffness_n_per_m
                .map_or(r0, |c| k.cornering_n_per_rad / c),
        }
    }

    fn describe(&self) -> TireDescription {
        TireDescription {
            model: MODEL.into(),
            combined_slip: "friction ellipse (seed eq. 5); contact-patch deflection Fy/LATERAL_STIFFNESS in Mz and Mx"
                .into(),
            measured_side: self.measured_side,
            mounted_side: self.mounted_side,
            default_mode: self.default_mode,
            notes: self.notes.clone(),
        }
    }
}
