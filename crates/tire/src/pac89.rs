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
#[cfg(target_arch = "x86_64")]
use crate::lanes::Avx2;
use crate::lanes::{Libm, Math, Real, F4, M4};
use crate::mf::sin_2atan_of;
use crate::model::{
    PeakFriction, RelaxationLengths, Side, SlipMode, SlipStiffness, TireDescription, TireForces,
    TireInput, TireModel,
};
use crate::slip::{low_speed_factor_of, rolling_direction_of};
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
    /// What the formulas use.
    k: Coefficients<f64>,
    vertical_stiffness_n_per_m: f64,
    /// Lateral carcass stiffness for the Mz deflection term and sigma_alpha, N/m.
    lateral_stiffness_n_per_m: Option<f64>,
    /// Longitudinal carcass stiffness for sigma_kappa, N/m.
    longitudinal_stiffness_n_per_m: Option<f64>,
    nominal_load_n: f64,
    measured_side: Side,
    mounted_side: Side,
    default_mode: SlipMode,
    /// A negative USE_MODE: the characteristics are mirrored as well.
    mirrored_characteristics: bool,
    notes: Vec<String>,
}

/// What the formulas need of a tire (native units, see the module doc), for one tire
/// (`T = f64`) or four at once ([`F4`], tire w in lane w).
#[derive(Clone, Debug, PartialEq)]
struct Coefficients<T: Real> {
    /// Lateral coefficients A0..A13.
    a: [T; 14],
    /// Longitudinal coefficients B0..B10.
    b: [T; 11],
    /// Aligning coefficients C0..C17.
    c: [T; 18],
    /// UNLOADED_RADIUS, m.
    unloaded_radius_m: T,
    /// ROLLING_RESISTANCE (0 when absent).
    rolling_resistance: T,
    /// FZMAX, N.
    max_load_n: T,
    /// VXLOW, m/s.
    vx_low_mps: T,
    /// LATERAL_STIFFNESS, N/m (1 where absent, and then unused).
    lateral_stiffness_n_per_m: T,
    /// Whether LATERAL_STIFFNESS is given (the contact-patch deflection terms are added).
    has_lateral_stiffness: T::Mask,
    /// LONGITUDINAL_STIFFNESS, N/m (1 where absent, and then unused).
    longitudinal_stiffness_n_per_m: T,
    /// Whether LONGITUDINAL_STIFFNESS is given (else sigma_kappa = 0.5 R0).
    has_longitudinal_stiffness: T::Mask,
}

impl Coefficients<F4> {
    /// Four tires' coefficients, tire w in lane w.
    fn lanes(k: [&Coefficients<f64>; 4]) -> Self {
        let lanes = |f: &dyn Fn(&Coefficients<f64>) -> f64| F4::from_fn(|w| f(k[w]));
        Coefficients {
            a: std::array::from_fn(|i| lanes(&|k| k.a[i])),
            b: std::array::from_fn(|i| lanes(&|k| k.b[i])),
            c: std::array::from_fn(|i| lanes(&|k| k.c[i])),
            unloaded_radius_m: lanes(&|k| k.unloaded_radius_m),
            rolling_resistance: lanes(&|k| k.rolling_resistance),
            max_load_n: lanes(&|k| k.max_load_n),
            vx_low_mps: lanes(&|k| k.vx_low_mps),
            lateral_stiffness_n_per_m: lanes(&|k| k.lateral_stiffness_n_per_m),
            has_lateral_stiffness: M4::from_bools(k.map(|k| k.has_lateral_stiffness)),
            longitudinal_stiffness_n_per_m: lanes(&|k| k.longitudinal_stiffness_n_per_m),
            has_longitudinal_stiffness: M4::from_bools(k.map(|k| k.has_longitudinal_stiffness)),
        }
    }
}

/// The inputs of an evaluation on the measured side (SI units, as [`TireInput`]).
struct Inputs<T> {
    fz_n: T,
    kappa: T,
    alpha_rad: T,
    /// `tan(alpha_rad)` when the caller has it (the slip angle came from its tangent).
    tan_alpha: Option<T>,
    gamma_rad: T,
    vx_mps: T,
    mu: T,
}

/// The forces and moments of an evaluation, ISO-W (as [`TireForces`]).
struct Forces<T> {
    fx_n: T,
    fy_n: T,
    fz_n: T,
    mx_nm: T,
    my_nm: T,
    mz_nm: T,
}

/// The three Magic Formula factors and the shifts of one curve, native units.
#[derive(Clone, Copy, Debug)]
struct Curve<T> {
    b: T,
    c: T,
    d: T,
    e: T,
    sh: T,
    sv: T,
}

/// Below this load, kN (1 % of the 4000 N nominal load a PAC89 file is reported at), the
/// load-independent vertical shifts a13 and c17 fade linearly to zero: a tire with no load
/// makes no force, and a constant offset would otherwise exceed the friction the load
/// carries (seen by the property tests at loads of a few newtons). Above it the formulas are
/// the published ones, unchanged.
pub const LOW_LOAD_KN: f64 = 0.04;

/// The fade of the load-independent shifts at load `fz` (kN): `min(1, fz / LOW_LOAD_KN)`.
#[inline(always)]
fn low_load<T: Real>(fz: T) -> T {
    (fz / T::splat(LOW_LOAD_KN)).min(T::splat(1.0))
}

/// `BCD / (C D)`, 0 where C D is 0 (then the curve is flat: D = 0 gives no force anyway).
#[inline(always)]
fn stiffness_factor<T: Real>(bcd: T, c: T, d: T) -> T {
    let cd = c * d;
    let zero = T::splat(0.0);
    T::select(!cd.eq(zero), bcd / cd, zero)
}

/// Lateral force curve at load `fz` (kN), camber `g` (deg), friction `mu`, fade `fade`.
/// The load-independent vertical shift (a13) fades out below [`LOW_LOAD_KN`].
#[inline(always)]
fn lateral<T: Real>(k: &Coefficients<T>, fz: T, g: T, mu: T, fade: T) -> Curve<T> {
    let a = &k.a;
    let one = T::splat(1.0);
    let c = a[0];
    let d = mu * (a[1] * fz + a[2]) * fz;
    // sin(2 atan(x)) = 2 x / (1 + x^2), without the two transcendental calls.
    let bcd = a[3] * sin_2atan_of(fz / a[4]) * (one - a[5] * g.abs());
    Curve {
        b: stiffness_factor(bcd, c, d),
        c,
        d,
        e: a[6] * fz + a[7],
        sh: fade * (a[8] * g + a[9] * fz + a[10]),
        sv: fade * mu * (a[11] * fz * g + a[12] * fz + a[13] * low_load(fz)),
    }
}

/// Longitudinal force curve at load `fz` (kN), friction `mu`, fade `fade`; `decay` is
/// `exp(-b5 fz)`.
#[inline(always)]
fn longitudinal<T: Real>(k: &Coefficients<T>, fz: T, mu: T, fade: T, decay: T) -> Curve<T> {
    let b = &k.b;
    let c = b[0];
    let d = mu * (b[1] * fz + b[2]) * fz;
    let bcd = (b[3] * fz * fz + b[4] * fz) * decay;
    Curve {
        b: stiffness_factor(bcd, c, d),
        c,
        d,
        e: b[6] * fz * fz + b[7] * fz + b[8],
        sh: fade * (b[9] * fz + b[10]),
        sv: T::splat(0.0),
    }
}

/// Aligning moment curve at load `fz` (kN), camber `g` (deg), friction `mu`, fade `fade`;
/// `decay` is `exp(-c5 fz)`. The load-independent vertical shift (c17) fades out below
/// [`LOW_LOAD_KN`].
#[inline(always)]
fn aligning<T: Real>(k: &Coefficients<T>, fz: T, g: T, mu: T, fade: T, decay: T) -> Curve<T> {
    let k = &k.c;
    let one = T::splat(1.0);
    let c = k[0];
    let d = mu * (k[1] * fz * fz + k[2] * fz);
    let bcd = (k[3] * fz * fz + k[4] * fz) * (one - k[6] * g.abs()) * decay;
    Curve {
        b: stiffness_factor(bcd, c, d),
        c,
        d,
        e: (k[7] * fz * fz + k[8] * fz + k[9]) * (one - k[10] * g.abs()),
        sh: fade * (k[11] * g + k[12] * fz + k[13]),
        sv: fade * mu * ((k[14] * fz * fz + k[15] * fz) * g + k[16] * fz + k[17] * low_load(fz)),
    }
}

/// The slip stiffnesses at load `fz_n` (N): longitudinal, N per unit slip, and cornering,
/// N/rad (`BCD` of Fx and Fy at no camber, full friction).
#[inline(always)]
fn slip_stiffness_of<T: Real, M: Math<T>>(k: &Coefficients<T>, fz_n: T) -> (T, T) {
    let (zero, one) = (T::splat(0.0), T::splat(1.0));
    let fz = fz_n.max(zero) / T::splat(1000.0);
    let lat = lateral(k, fz, zero, one, one);
    let lon = longitudinal(k, fz, one, one, M::exp(-k.b[5] * fz));
    // N/% -> N per unit slip; N/deg -> N/rad.
    (
        lon.b * lon.c * lon.d * T::splat(100.0),
        lat.b * lat.c * lat.d * T::splat(DEG_PER_RAD),
    )
}

/// The relaxation lengths at load `fz_n` (N), m: longitudinal and lateral, the slip
/// stiffnesses over the carcass stiffnesses, else 0.5 R0 and R0 (module doc).
#[inline(always)]
fn relaxation_lengths_of<T: Real, M: Math<T>>(k: &Coefficients<T>, fz_n: T) -> (T, T) {
    let (kx, ky) = slip_stiffness_of::<T, M>(k, fz_n);
    let r0 = k.unloaded_radius_m;
    (
        T::select(
            k.has_longitudinal_stiffness,
            kx / k.longitudinal_stiffness_n_per_m,
            T::splat(0.5) * r0,
        ),
        T::select(
            k.has_lateral_stiffness,
            ky / k.lateral_stiffness_n_per_m,
            r0,
        ),
    )
}

/// An evaluation on the measured side (module doc), for one tire or four in lanes: every
/// branch of the formulas is a select, so each lane gets what a scalar evaluation gives.
#[inline(always)]
fn forces_of<T: Real, M: Math<T>>(k: &Coefficients<T>, i: &Inputs<T>, mode: SlipMode) -> Forces<T> {
    let (zero, one) = (T::splat(0.0), T::splat(1.0));
    let fz_n = i.fz_n;
    // No load (or NaN): no force at all; no friction (or NaN): only the load and rolling
    // resistance. Such lanes compute the curves at FZMAX and friction 1, and keep nothing
    // of them.
    let loaded = fz_n.gt(zero);
    let gripping = loaded & i.mu.gt(zero);
    let roll = rolling_direction_of(i.vx_mps, k.vx_low_mps);
    let my_nm = -k.rolling_resistance * fz_n * k.unloaded_radius_m * roll;
    // Coefficients at min(Fz, FZMAX), forces scaled beyond it (see module doc).
    let fz_eval_n = T::select(gripping, fz_n.min(k.max_load_n), k.max_load_n);
    let mu = T::select(gripping, i.mu, one);
    let fz = fz_eval_n / T::splat(1000.0);
    let g = i.gamma_rad * T::splat(DEG_PER_RAD);
    let fade = low_speed_factor_of::<T, M>(i.vx_mps, k.vx_low_mps);
    let lon = longitudinal(k, fz, mu, fade, M::exp(-k.b[5] * fz));
    let lat = lateral(k, fz, g, mu, fade);
    let ali = aligning(k, fz, g, mu, fade, M::exp(-k.c[5] * fz));

    // Fx0, Fy0, Mz0 at the slips (%, deg), then the three at zero slip (the residuals the
    // friction ellipse keeps).
    let (kappa_pct, alpha_deg) = (
        i.kappa * T::splat(100.0),
        i.alpha_rad * T::splat(DEG_PER_RAD),
    );
    let lanes = [
        (lon, kappa_pct),
        (lat, alpha_deg),
        (ali, alpha_deg),
        (lon, zero),
        (lat, zero),
        (ali, zero),
    ];
    let y = M::magic_sine6(
        &lanes.map(|(curve, _)| curve.d),
        &lanes.map(|(curve, _)| curve.c),
        &lanes.map(|(curve, _)| curve.b),
        &lanes.map(|(curve, _)| curve.e),
        &lanes.map(|(curve, slip)| slip + curve.sh),
    );
    let [fx0, fy, mz, fx_zero, fy_zero, mz_zero] = std::array::from_fn(|j| y[j] + lanes[j].0.sv);
    // Modified SAE -> ISO-W: Fy and Mz change sign (module doc).
    let (fy0, mz0) = (-fy, -mz);
    let (fx, fy, mz, mx) = match mode {
        SlipMode::Pure => (fx0, fy0, mz0, zero),
        SlipMode::Combined => {
            let pure = PureSlipForces {
                fx0_n: fx0,
                fy0_n: fy0,
                fx0_at_zero_n: fx_zero,
                fy0_at_zero_n: -fy_zero,
                peak_x_n: lon.d.abs(),
                peak_y_n: lat.d.abs(),
            };
            let tan_alpha = i.tan_alpha.unwrap_or_else(|| M::tan(i.alpha_rad));
            let comb = friction_ellipse(i.kappa, tan_alpha, &pure);
            let mz_zero = -mz_zero;
            let mz = mz_zero + comb.factor_y * (mz0 - mz_zero);
            let deflection_m = comb.fy_n / k.lateral_stiffness_n_per_m;
            let has_k = k.has_lateral_stiffness;
            (
                comb.fx_n,
                comb.fy_n,
                T::select(has_k, mz - comb.fx_n * deflection_m, mz),
                T::select(has_k, fz_eval_n * deflection_m, zero),
            )
        }
    };
    let load_scale = fz_n / fz_eval_n;
    let kept = |v: T| T::select(gripping, v * load_scale, zero);
    Forces {
        fx_n: kept(fx),
        fy_n: kept(fy),
        fz_n: T::select(loaded, fz_n, zero),
        mx_nm: kept(mx),
        my_nm: T::select(loaded, my_nm, zero),
        mz_nm: kept(mz),
    }
}

/// Four PAC89 tires (the four wheels of a car) evaluated at once, tire w in lane w of
/// [`F4`]: the same formulas as [`Pac89`]'s evaluation, the elementary functions from
/// [`elementary`] (AVX2 and FMA where the CPU has them), so the forces are those of four
/// [`TireModel::evaluate`] calls to the few 1e-16 relative the lane functions differ from
/// libm.
#[derive(Clone, Debug, PartialEq)]
pub struct Pac89Four {
    k: Coefficients<F4>,
    /// Lanes whose tire is mirrored (mounted on the side it was not measured on).
    mirrored: M4,
}

impl Pac89Four {
    /// The four tires, tire w in lane w.
    pub fn new(tires: [&Pac89; 4]) -> Self {
        Self {
            k: Coefficients::lanes(tires.map(|t| &t.k)),
            mirrored: M4::from_bools(tires.map(Pac89::mirrored)),
        }
    }

    /// The forces of the four tires at their inputs. With `tan_alpha` the slip angles are
    /// `atan(tan_alpha)` (lanes), written into the inputs' `alpha_rad` (which is not read).
    pub fn evaluate(
        &self,
        inputs: &mut [TireInput; 4],
        tan_alpha: Option<&[f64; 4]>,
        mode: SlipMode,
        forces: &mut [TireForces; 4],
    ) {
        #[cfg(target_arch = "x86_64")]
        if let Some(avx2) = Avx2::detect() {
            #[target_feature(enable = "avx2,fma")]
            fn run(
                four: &Pac89Four,
                inputs: &mut [TireInput; 4],
                tan_alpha: Option<&[f64; 4]>,
                mode: SlipMode,
                forces: &mut [TireForces; 4],
            ) {
                four.evaluate_with::<Avx2>(inputs, tan_alpha, mode, forces)
            }
            let _proof = avx2;
            // SAFETY: `Avx2::detect` found AVX2 and FMA on this CPU.
            return unsafe { run(self, inputs, tan_alpha, mode, forces) };
        }
        self.evaluate_with::<Libm>(inputs, tan_alpha, mode, forces)
    }

    /// The four tires' relaxation lengths at their loads `fz_n` (N).
    pub fn relaxation_lengths(&self, fz_n: &[f64; 4]) -> [RelaxationLengths; 4] {
        #[inline(always)]
        fn with<M: Math<F4>>(four: &Pac89Four, fz_n: &[f64; 4]) -> [RelaxationLengths; 4] {
            let (x, y) = relaxation_lengths_of::<F4, M>(&four.k, F4(*fz_n));
            std::array::from_fn(|w| RelaxationLengths {
                longitudinal_m: x.0[w],
                lateral_m: y.0[w],
            })
        }
        #[cfg(target_arch = "x86_64")]
        if let Some(avx2) = Avx2::detect() {
            #[target_feature(enable = "avx2,fma")]
            fn run(four: &Pac89Four, fz_n: &[f64; 4]) -> [RelaxationLengths; 4] {
                with::<Avx2>(four, fz_n)
            }
            let _proof = avx2;
            // SAFETY: `Avx2::detect` found AVX2 and FMA on this CPU.
            return unsafe { run(self, fz_n) };
        }
        with::<Libm>(self, fz_n)
    }

    #[inline(always)]
    fn evaluate_with<M: Math<F4>>(
        &self,
        inputs: &mut [TireInput; 4],
        tan_alpha: Option<&[f64; 4]>,
        mode: SlipMode,
        forces: &mut [TireForces; 4],
    ) {
        let mirrored = self.mirrored;
        let flip = |v: F4| F4::select(mirrored, -v, v);
        let tan_alpha = tan_alpha.map(|t| F4(*t));
        if let Some(t) = tan_alpha {
            let alpha = M::atan(t);
            for (input, a) in inputs.iter_mut().zip(alpha.0) {
                input.alpha_rad = a;
            }
        }
        let lane = |f: fn(&TireInput) -> f64| F4::from_fn(|w| f(&inputs[w]));
        let i = Inputs {
            fz_n: lane(|i| i.fz_n),
            kappa: lane(|i| i.kappa),
            alpha_rad: flip(lane(|i| i.alpha_rad)),
            tan_alpha: tan_alpha.map(flip),
            gamma_rad: flip(lane(|i| i.gamma_rad)),
            vx_mps: lane(|i| i.vx_mps),
            mu: lane(|i| i.mu),
        };
        let f = forces_of::<F4, M>(&self.k, &i, mode);
        let (fy, mx, mz) = (flip(f.fy_n), flip(f.mx_nm), flip(f.mz_nm));
        for (w, out) in forces.iter_mut().enumerate() {
            *out = TireForces {
                fx_n: f.fx_n.0[w],
                fy_n: fy.0[w],
                fz_n: f.fz_n.0[w],
                mx_nm: mx.0[w],
                my_nm: f.my_nm.0[w],
                mz_nm: mz.0[w],
            };
        }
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
            k: Coefficients {
                a,
                b,
                c,
                unloaded_radius_m,
                rolling_resistance,
                max_load_n,
                vx_low_mps,
                lateral_stiffness_n_per_m: lateral_stiffness_n_per_m.unwrap_or(1.0),
                has_lateral_stiffness: lateral_stiffness_n_per_m.is_some(),
                longitudinal_stiffness_n_per_m: longitudinal_stiffness_n_per_m.unwrap_or(1.0),
                has_longitudinal_stiffness: longitudinal_stiffness_n_per_m.is_some(),
            },
            vertical_stiffness_n_per_m,
            lateral_stiffness_n_per_m,
            longitudinal_stiffness_n_per_m,
            nominal_load_n,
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

    /// The same tire with its cornering stiffness `BCD` of Fy scaled by `factor` (> 0,
    /// dimensionless): A3, the stiffness's peak coefficient, multiplied; the peak force and
    /// the shape are kept, as the later Magic Formulas' LKY does. For a tire that wore or
    /// warmed, or a model that does not know the tire exactly.
    pub fn scale_cornering_stiffness(&mut self, factor: f64) {
        self.k.a[3] *= factor;
    }

    /// Evaluation on the measured side (no mirroring).
    fn evaluate_measured(&self, input: &TireInput, mode: SlipMode) -> TireForces {
        let i = Inputs {
            fz_n: input.fz_n,
            kappa: input.kappa,
            alpha_rad: input.alpha_rad,
            tan_alpha: None,
            gamma_rad: input.gamma_rad,
            vx_mps: input.vx_mps,
            mu: input.mu,
        };
        let f = forces_of::<f64, Libm>(&self.k, &i, mode);
        TireForces {
            fx_n: f.fx_n,
            fy_n: f.fy_n,
            fz_n: f.fz_n,
            mx_nm: f.mx_nm,
            my_nm: f.my_nm,
            mz_nm: f.mz_nm,
        }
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
        self.k.unloaded_radius_m
    }

    fn low_speed_threshold_mps(&self) -> f64 {
        self.k.vx_low_mps
    }

    fn vertical_stiffness_n_per_m(&self) -> f64 {
        self.vertical_stiffness_n_per_m
    }

    /// `R0 - deflection / 3`, the usual radial-tire approximation (loaded radius
    /// `R0 - Fz / k_z`, `R_e = (2 R0 + R_l) / 3`); PAC89 files carry no rolling-radius data.
    fn effective_rolling_radius_m(&self, fz_n: f64, _omega_radps: f64) -> f64 {
        let deflection = fz_n.max(0.0) / self.vertical_stiffness_n_per_m;
        (self.k.unloaded_radius_m - deflection / 3.0).max(0.5 * self.k.unloaded_radius_m)
    }

    fn slip_stiffness(&self, fz_n: f64) -> SlipStiffness {
        let (longitudinal_n, cornering_n_per_rad) = slip_stiffness_of::<f64, Libm>(&self.k, fz_n);
        SlipStiffness {
            longitudinal_n,
            cornering_n_per_rad,
        }
    }

    fn peak_friction(&self, fz_n: f64) -> PeakFriction {
        let fz = fz_n.max(1e-9) / 1000.0;
        PeakFriction {
            mu_x: (self.k.b[1] * fz + self.k.b[2]) / 1000.0,
            mu_y: (self.k.a[1] * fz + self.k.a[2]) / 1000.0,
        }
    }

    fn relaxation_lengths(&self, fz_n: f64) -> RelaxationLengths {
        let (longitudinal_m, lateral_m) = relaxation_lengths_of::<f64, Libm>(&self.k, fz_n);
        RelaxationLengths {
            longitudinal_m,
            lateral_m,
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
