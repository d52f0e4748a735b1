//! The Magic Formula's elementary functions over lanes of f64 (four per AVX2 vector), for
//! evaluating several curves (the four wheels' forces, their zero-slip residuals) at once.
//!
//! One combined-slip evaluation of a tire calls `atan` a dozen times and `sin` half as often,
//! in chains (`sin(C atan(B x - E (B x - atan(B x))))`); with libm these calls were half of a
//! plant step, and one after another they cannot overlap. Evaluated as lanes, independent
//! curves share the instructions. Method (Muller, *Elementary Functions: Algorithms and
//! Implementation*, 3rd ed., ch. 11): reduce the argument to a short interval around zero,
//! then one near-minimax polynomial. The coefficients are Chebyshev fits computed for this
//! crate with mpmath at 60 digits (`mpmath.chebyfit`), of these functions of `z = u^2`:
//!
//! - `atan(u) = u + u z A(z)` on `|u| <= tan(pi/8)` (11 coefficients, fit error 3e-17), after
//!   `atan(x) = pi/4 + atan((x - 1)/(x + 1))` for `tan(pi/8) < x <= tan(3 pi/8)` and
//!   `atan(x) = pi/2 + atan(-1/x)` above (x >= 0; odd);
//! - `sin(r) = r + r z S(z)`, `cos(r) = 1 - z/2 + z^2 C(z)` on `|r| <= pi/4` (6 coefficients
//!   each, fit errors 2e-17 and 1e-18), after `r = x - n pi/2` with `pi/2` split in three
//!   parts (Cody and Waite), so `n pi/2` is exact to 119 bits for `|n| < 2^17`. A vector with
//!   a lane beyond [`REDUCTION_LIMIT`] (or infinite) is handed to libm; `tan = sin / cos`;
//! - the Magic Formula in its sine form ([`magic_sine`]) and cosine form ([`magic_cosine`])
//!   from these.
//!
//! The vector code runs where the CPU has AVX2 and FMA (checked at run time, once per call);
//! elsewhere every lane calls libm. Accuracy, measured by the dense-grid test
//! `tests/elementary.rs` over every input range the models use and beyond (all finite inputs
//! for `atan`, |x| <= 1e5 for `sin`, `cos`, `tan`, the multiples of pi/2 included): within a
//! few 1e-16 relative of libm (the bound for the tire results not to move is 1e-12). NaN gives NaN,
//! `atan(+-inf) = +-pi/2`.

use std::f64::consts::{FRAC_2_PI, FRAC_PI_2, FRAC_PI_4};

/// Lanes per vector; the lane counts of the functions here are multiples of it.
pub const LANES: usize = 4;

/// Largest |x| (rad) that [`sin`] reduces itself; beyond it libm is called.
pub const REDUCTION_LIMIT: f64 = 1e5;

/// `tan(pi/8)` and `tan(3 pi/8)`: `atan`'s argument reductions apply above them.
const TAN_PI_8: f64 = 0.414_213_562_373_095_03;
const TAN_3PI_8: f64 = 2.414_213_562_373_095;
/// The rounding error of `FRAC_PI_4` (pi/4 - FRAC_PI_4).
const FRAC_PI_4_LO: f64 = 3.061_616_997_868_383e-17;
/// The rounding error of `FRAC_PI_2`.
const FRAC_PI_2_LO: f64 = 6.123_233_995_736_766e-17;
/// pi/2 in three parts: 33 bits, 33 bits, 53 bits (the sum is pi/2 to 1e-37).
const PIO2_1: f64 = 1.570_796_326_734_125_6;
const PIO2_2: f64 = 6.077_100_506_303_966e-11;
const PIO2_3: f64 = 2.022_266_248_795_950_6e-21;

/// `(atan(u) / u - 1) / u^2` as a polynomial in `u^2` on [0, tan^2(pi/8)].
const ATAN: [f64; 11] = [
    -0.333_333_333_333_333_3,
    0.199_999_999_999_955_2,
    -0.142_857_142_846_665_42,
    0.111_111_110_152_563_61,
    -0.090_909_045_781_239_03,
    0.076_921_831_908_260_87,
    -0.066_645_114_473_819_48,
    0.058_581_489_128_022_1,
    -0.050_854_497_379_402_6,
    0.039_231_658_295_587_19,
    -0.019_176_887_119_062_26,
];

/// `(sin(r) / r - 1) / r^2` as a polynomial in `r^2` on [0, (pi/4)^2].
const SIN: [f64; 6] = [
    -0.166_666_666_666_666_66,
    0.008_333_333_333_330_948,
    -0.000_198_412_698_367_585_74,
    2.755_731_610_255_244e-6,
    -2.505_113_184_500_362_4e-8,
    1.591_812_929_486_660_8e-10,
];

/// `(cos(r) - 1 + r^2/2) / r^4` as a polynomial in `r^2` on [0, (pi/4)^2].
const COS: [f64; 6] = [
    0.041_666_666_666_666_664,
    -0.001_388_888_888_888_739_8,
    2.480_158_729_876_569e-5,
    -2.755_731_727_172_979_3e-7,
    2.087_614_626_840_32e-9,
    -1.138_263_242_552_171_7e-11,
];

/// `1 / k!` for k = 0..=13: `exp(r)`'s Taylor polynomial, whose truncation error on
/// `|r| <= ln(2)/2` is below 5e-18 relative.
const EXP: [f64; 14] = [
    1.0,
    1.0,
    0.5,
    0.166_666_666_666_666_66,
    0.041_666_666_666_666_664,
    0.008_333_333_333_333_333,
    0.001_388_888_888_888_889,
    1.984_126_984_126_984e-4,
    2.480_158_730_158_73e-5,
    2.755_731_922_398_589e-6,
    2.755_731_922_398_589e-7,
    2.505_210_838_544_172e-8,
    2.087_675_698_786_81e-9,
    1.605_904_383_682_161_5e-10,
];

/// ln(2) in two parts: 32 bits (so `n ln2_hi` is exact for |n| < 2^21) and the rest.
const LN2_HI: f64 = 0.693_147_180_369_123_8;
const LN2_LO: f64 = 1.908_214_929_270_587_7e-10;

/// Largest |x| [`exp`] reduces itself (the result and 2^n stay normal); beyond it, and for
/// NaN, libm is called.
pub const EXP_LIMIT: f64 = 708.0;

/// `exp` of every lane.
pub fn exp<const N: usize>(x: &[f64; N]) -> [f64; N] {
    const { assert!(N.is_multiple_of(LANES)) };
    #[cfg(target_arch = "x86_64")]
    if avx2_fma() {
        // SAFETY: as in `atan`.
        return unsafe { avx2::exp(x) };
    }
    x.map(f64::exp)
}

/// `atan` of every lane, rad.
pub fn atan<const N: usize>(x: &[f64; N]) -> [f64; N] {
    const { assert!(N.is_multiple_of(LANES)) };
    #[cfg(target_arch = "x86_64")]
    if avx2_fma() {
        // SAFETY: the CPU has AVX2 and FMA (checked just above).
        return unsafe { avx2::atan(x) };
    }
    x.map(f64::atan)
}

/// `sin` of every lane, argument in rad.
pub fn sin<const N: usize>(x: &[f64; N]) -> [f64; N] {
    trig::<N, SIN_OF>(x)
}

/// `cos` of every lane, argument in rad.
pub fn cos<const N: usize>(x: &[f64; N]) -> [f64; N] {
    trig::<N, COS_OF>(x)
}

/// `tan` of every lane, argument in rad.
pub fn tan<const N: usize>(x: &[f64; N]) -> [f64; N] {
    trig::<N, TAN_OF>(x)
}

/// Which trigonometric function [`trig`] computes.
pub(crate) const SIN_OF: u8 = 0;
pub(crate) const COS_OF: u8 = 1;
pub(crate) const TAN_OF: u8 = 2;

/// libm's function for `F`.
fn libm_trig<const F: u8>(x: f64) -> f64 {
    match F {
        SIN_OF => x.sin(),
        COS_OF => x.cos(),
        _ => x.tan(),
    }
}

fn trig<const N: usize, const F: u8>(x: &[f64; N]) -> [f64; N] {
    const { assert!(N.is_multiple_of(LANES)) };
    #[cfg(target_arch = "x86_64")]
    if avx2_fma() {
        // SAFETY: as in `atan`.
        return unsafe { avx2::trig::<N, F>(x) };
    }
    x.map(libm_trig::<F>)
}

/// The Magic Formula `d sin(c atan(b x - e (b x - atan(b x))))` of every lane (Pacejka,
/// *Tire and Vehicle Dynamics*, eq. 4.E9).
pub fn magic_sine<const N: usize>(
    d: &[f64; N],
    c: &[f64; N],
    b: &[f64; N],
    e: &[f64; N],
    x: &[f64; N],
) -> [f64; N] {
    const { assert!(N.is_multiple_of(LANES)) };
    #[cfg(target_arch = "x86_64")]
    if avx2_fma() {
        // SAFETY: as in `atan`.
        return unsafe { avx2::magic::<N, SIN_OF>(d, c, b, e, x) };
    }
    std::array::from_fn(|l| crate::mf::magic_sine(d[l], c[l], b[l], e[l], x[l]))
}

/// The Magic Formula's cosine form `cos(c atan(b x - e (b x - atan(b x))))` of every lane
/// (the combined-slip weights and the pneumatic trail, Pacejka eqs. 4.E33, 4.E51).
pub fn magic_cosine<const N: usize>(
    c: &[f64; N],
    b: &[f64; N],
    e: &[f64; N],
    x: &[f64; N],
) -> [f64; N] {
    const { assert!(N.is_multiple_of(LANES)) };
    #[cfg(target_arch = "x86_64")]
    if avx2_fma() {
        // SAFETY: as in `atan`.
        return unsafe { avx2::magic::<N, COS_OF>(&[1.0; N], c, b, e, x) };
    }
    std::array::from_fn(|l| crate::mf::magic_cosine(c[l], b[l], e[l], x[l]))
}

/// Does the CPU have AVX2 and FMA (std caches the answer).
#[cfg(target_arch = "x86_64")]
#[inline]
pub(crate) fn avx2_fma() -> bool {
    is_x86_feature_detected!("avx2") && is_x86_feature_detected!("fma")
}

#[cfg(target_arch = "x86_64")]
pub(crate) mod avx2 {
    use std::arch::x86_64::*;

    use super::*;

    /// atan of each lane.
    #[inline]
    #[target_feature(enable = "avx2,fma")]
    pub(crate) fn atan<const N: usize>(x: &[f64; N]) -> [f64; N] {
        map_vectors(x, |v| atan_v(v))
    }

    /// exp of each lane.
    #[inline]
    #[target_feature(enable = "avx2,fma")]
    pub(crate) fn exp<const N: usize>(x: &[f64; N]) -> [f64; N] {
        map_vectors(x, |v| exp_or_libm(v))
    }

    /// sin, cos or tan (`F`) of each lane.
    #[inline]
    #[target_feature(enable = "avx2,fma")]
    pub(crate) fn trig<const N: usize, const F: u8>(x: &[f64; N]) -> [f64; N] {
        map_vectors(x, |v| trig_or_libm::<F>(v))
    }

    /// `f` of each vector of four lanes.
    #[inline]
    #[target_feature(enable = "avx2,fma")]
    fn map_vectors<const N: usize>(x: &[f64; N], f: impl Fn(__m256d) -> __m256d) -> [f64; N] {
        let mut out = [0.0; N];
        for (o, v) in out.chunks_exact_mut(LANES).zip(x.chunks_exact(LANES)) {
            // SAFETY: both chunks hold four f64.
            unsafe { _mm256_storeu_pd(o.as_mut_ptr(), f(_mm256_loadu_pd(v.as_ptr()))) };
        }
        out
    }

    /// The Magic Formula of each lane: `d sin(...)` (`F` = SIN_OF) or `d cos(...)` (COS_OF).
    #[inline]
    #[target_feature(enable = "avx2,fma")]
    pub(crate) fn magic<const N: usize, const F: u8>(
        d: &[f64; N],
        c: &[f64; N],
        b: &[f64; N],
        e: &[f64; N],
        x: &[f64; N],
    ) -> [f64; N] {
        let mut out = [0.0; N];
        // Up to ROUND vectors per round, phase by phase: each curve is a chain of dependent
        // steps, and several chains in flight keep the FMA units busy.
        const ROUND: usize = 6;
        let mut k = 0;
        while k < N {
            let m = ((N - k) / LANES).min(ROUND);
            // The lanes of this round: vector v starts at lane at[v] (a round with fewer than
            // ROUND vectors repeats its last one, and stores it once).
            let mut at = [0; ROUND];
            for (v, a) in at.iter_mut().enumerate() {
                *a = k + v.min(m - 1) * LANES;
            }
            // SAFETY (every load and store): at[v] + 4 <= N for every array.
            let mut bx = [_mm256_setzero_pd(); ROUND];
            for v in 0..ROUND {
                let (bv, xv) = unsafe {
                    (
                        _mm256_loadu_pd(b.as_ptr().add(at[v])),
                        _mm256_loadu_pd(x.as_ptr().add(at[v])),
                    )
                };
                bx[v] = _mm256_mul_pd(bv, xv);
            }
            let mut y = [_mm256_setzero_pd(); ROUND];
            for v in 0..ROUND {
                let ev = unsafe { _mm256_loadu_pd(e.as_ptr().add(at[v])) };
                y[v] = _mm256_fnmadd_pd(ev, _mm256_sub_pd(bx[v], atan_v(bx[v])), bx[v]);
            }
            for v in 0..ROUND {
                let cv = unsafe { _mm256_loadu_pd(c.as_ptr().add(at[v])) };
                y[v] = _mm256_mul_pd(cv, atan_v(y[v]));
            }
            for v in 0..m {
                unsafe {
                    let dv = _mm256_loadu_pd(d.as_ptr().add(at[v]));
                    let s = _mm256_mul_pd(dv, trig_or_libm::<F>(y[v]));
                    _mm256_storeu_pd(out.as_mut_ptr().add(at[v]), s);
                }
            }
            k += m * LANES;
        }
        out
    }

    /// sin, cos or tan (`F`) of four lanes; libm for all four when one is beyond the
    /// reduction limit.
    #[inline]
    #[target_feature(enable = "avx2,fma")]
    fn trig_or_libm<const F: u8>(x: __m256d) -> __m256d {
        let abs = _mm256_andnot_pd(_mm256_set1_pd(-0.0), x);
        let far = _mm256_cmp_pd::<_CMP_GT_OQ>(abs, _mm256_set1_pd(REDUCTION_LIMIT));
        if _mm256_movemask_pd(far) != 0 {
            return per_lane(x, libm_trig::<F>);
        }
        trig_v::<F>(x)
    }

    /// `f` (libm's) of each of four lanes, one by one.
    #[inline]
    #[target_feature(enable = "avx2,fma")]
    fn per_lane(x: __m256d, f: fn(f64) -> f64) -> __m256d {
        let mut v = [0.0; LANES];
        // SAFETY: v holds four f64.
        unsafe { _mm256_storeu_pd(v.as_mut_ptr(), x) };
        let v = v.map(f);
        // SAFETY: as above.
        unsafe { _mm256_loadu_pd(v.as_ptr()) }
    }

    /// exp of four lanes; libm for all four when one is beyond [`EXP_LIMIT`] or NaN.
    #[inline]
    #[target_feature(enable = "avx2,fma")]
    fn exp_or_libm(x: __m256d) -> __m256d {
        let abs = _mm256_andnot_pd(_mm256_set1_pd(-0.0), x);
        let near = _mm256_cmp_pd::<_CMP_LE_OQ>(abs, _mm256_set1_pd(EXP_LIMIT));
        if _mm256_movemask_pd(near) != 0b1111 {
            return per_lane(x, f64::exp);
        }
        // x = n ln2 + r, |r| <= ln2 / 2; exp(x) = 2^n exp(r).
        let n = _mm256_round_pd::<{ _MM_FROUND_TO_NEAREST_INT | _MM_FROUND_NO_EXC }>(
            _mm256_mul_pd(x, _mm256_set1_pd(std::f64::consts::LOG2_E)),
        );
        let r = _mm256_fnmadd_pd(n, _mm256_set1_pd(LN2_HI), x);
        let r = _mm256_fnmadd_pd(n, _mm256_set1_pd(LN2_LO), r);
        let c = |k: usize| _mm256_set1_pd(EXP[k]);
        let r2 = _mm256_mul_pd(r, r);
        let r4 = _mm256_mul_pd(r2, r2);
        let r8 = _mm256_mul_pd(r4, r4);
        let p01 = _mm256_fmadd_pd(c(1), r, c(0));
        let p23 = _mm256_fmadd_pd(c(3), r, c(2));
        let p45 = _mm256_fmadd_pd(c(5), r, c(4));
        let p67 = _mm256_fmadd_pd(c(7), r, c(6));
        let p89 = _mm256_fmadd_pd(c(9), r, c(8));
        let p1011 = _mm256_fmadd_pd(c(11), r, c(10));
        let p1213 = _mm256_fmadd_pd(c(13), r, c(12));
        let q0 = _mm256_fmadd_pd(p23, r2, p01);
        let q1 = _mm256_fmadd_pd(p67, r2, p45);
        let q2 = _mm256_fmadd_pd(p1011, r2, p89);
        let s1 = _mm256_fmadd_pd(p1213, r4, q2);
        let s0 = _mm256_fmadd_pd(q1, r4, q0);
        let p = _mm256_fmadd_pd(s1, r8, s0);
        // 2^n from its exponent bits (|n| <= 1022 here).
        let ni = _mm256_cvtepi32_epi64(_mm256_cvtpd_epi32(n));
        let scale = _mm256_castsi256_pd(_mm256_slli_epi64::<52>(_mm256_add_epi64(
            ni,
            _mm256_set1_epi64x(1023),
        )));
        _mm256_mul_pd(p, scale)
    }

    #[inline]
    #[target_feature(enable = "avx2,fma")]
    fn atan_v(x: __m256d) -> __m256d {
        let sign_mask = _mm256_set1_pd(-0.0);
        let a = _mm256_andnot_pd(sign_mask, x);
        let one = _mm256_set1_pd(1.0);
        // One division for either reduction: u = a, (a - 1)/(a + 1) or -1/a.
        let mid = _mm256_cmp_pd::<_CMP_GT_OQ>(a, _mm256_set1_pd(TAN_PI_8));
        let hi = _mm256_cmp_pd::<_CMP_GT_OQ>(a, _mm256_set1_pd(TAN_3PI_8));
        let num = _mm256_blendv_pd(a, _mm256_sub_pd(a, one), mid);
        let num = _mm256_blendv_pd(num, _mm256_set1_pd(-1.0), hi);
        let den = _mm256_blendv_pd(one, _mm256_add_pd(a, one), mid);
        let den = _mm256_blendv_pd(den, a, hi);
        let u = _mm256_div_pd(num, den);
        let z = _mm256_mul_pd(u, u);
        // The polynomial by Estrin's scheme (a shorter chain than Horner's).
        let c = |k: usize| _mm256_set1_pd(ATAN[k]);
        let z2 = _mm256_mul_pd(z, z);
        let z4 = _mm256_mul_pd(z2, z2);
        let z8 = _mm256_mul_pd(z4, z4);
        let p01 = _mm256_fmadd_pd(c(1), z, c(0));
        let p23 = _mm256_fmadd_pd(c(3), z, c(2));
        let p45 = _mm256_fmadd_pd(c(5), z, c(4));
        let p67 = _mm256_fmadd_pd(c(7), z, c(6));
        let p89 = _mm256_fmadd_pd(c(9), z, c(8));
        let q0 = _mm256_fmadd_pd(p23, z2, p01);
        let q1 = _mm256_fmadd_pd(p67, z2, p45);
        let q2 = _mm256_fmadd_pd(c(10), z2, p89);
        let p = _mm256_fmadd_pd(q2, z8, _mm256_fmadd_pd(q1, z4, q0));
        let inner = _mm256_fmadd_pd(_mm256_mul_pd(u, z), p, u);
        let pick = |lo: f64, high: f64| {
            _mm256_blendv_pd(
                _mm256_and_pd(mid, _mm256_set1_pd(lo)),
                _mm256_set1_pd(high),
                hi,
            )
        };
        let off = pick(FRAC_PI_4, FRAC_PI_2);
        let off_lo = pick(FRAC_PI_4_LO, FRAC_PI_2_LO);
        let r = _mm256_add_pd(off, _mm256_add_pd(inner, off_lo));
        _mm256_or_pd(r, _mm256_and_pd(x, sign_mask))
    }
    #[inline]
    #[target_feature(enable = "avx2,fma")]
    fn trig_v<const F: u8>(x: __m256d) -> __m256d {
        let n = _mm256_round_pd::<{ _MM_FROUND_TO_NEAREST_INT | _MM_FROUND_NO_EXC }>(
            _mm256_mul_pd(x, _mm256_set1_pd(FRAC_2_PI)),
        );
        let r = _mm256_fnmadd_pd(n, _mm256_set1_pd(PIO2_1), x);
        let r = _mm256_fnmadd_pd(n, _mm256_set1_pd(PIO2_2), r);
        let r = _mm256_fnmadd_pd(n, _mm256_set1_pd(PIO2_3), r);
        let z = _mm256_mul_pd(r, r);
        let mut ps = _mm256_set1_pd(SIN[5]);
        let mut pc = _mm256_set1_pd(COS[5]);
        for k in (0..5).rev() {
            ps = _mm256_fmadd_pd(ps, z, _mm256_set1_pd(SIN[k]));
            pc = _mm256_fmadd_pd(pc, z, _mm256_set1_pd(COS[k]));
        }
        let s = _mm256_fmadd_pd(_mm256_mul_pd(r, z), ps, r);
        let c = _mm256_fmadd_pd(
            _mm256_mul_pd(z, z),
            pc,
            _mm256_fnmadd_pd(_mm256_set1_pd(0.5), z, _mm256_set1_pd(1.0)),
        );
        // The quadrant n (cos(x) = sin(x + pi/2): quadrant n + 1).
        let ni = _mm256_cvtepi32_epi64(_mm256_cvtpd_epi32(n));
        let ni = if F == COS_OF {
            _mm256_add_epi64(ni, _mm256_set1_epi64x(1))
        } else {
            ni
        };
        let odd = _mm256_castsi256_pd(_mm256_cmpeq_epi64(
            _mm256_and_si256(ni, _mm256_set1_epi64x(1)),
            _mm256_set1_epi64x(1),
        ));
        if F == TAN_OF {
            // tan = s / c in even quadrants, -c / s in odd ones.
            let num = _mm256_blendv_pd(s, _mm256_xor_pd(c, _mm256_set1_pd(-0.0)), odd);
            let den = _mm256_blendv_pd(c, s, odd);
            return _mm256_div_pd(num, den);
        }
        let neg = _mm256_castsi256_pd(_mm256_slli_epi64::<62>(_mm256_and_si256(
            ni,
            _mm256_set1_epi64x(2),
        )));
        let v = _mm256_blendv_pd(s, c, odd);
        _mm256_xor_pd(v, neg)
    }
}
