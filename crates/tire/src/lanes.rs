//! Numbers in lanes: a tire formula written once over [`Real`] evaluates one tire (`f64`)
//! or four tires at once ([`F4`], the four wheels of a car, one per lane).
//!
//! Branches of the scalar formulas become selects ([`Real::select`]): both sides are
//! computed and each lane keeps its own. For `f64` every operation is the plain `f64` one
//! (the same result, bit for bit, as the formula written with `if`), and [`Math`] is libm;
//! for [`F4`] the operations are loops over the four lanes that the compiler turns into
//! vector instructions, and the elementary functions come from [`crate::elementary`]
//! (AVX2 and FMA where the CPU has them, checked once per evaluation; libm per lane
//! elsewhere).

// The lane loops index several arrays by one lane number: the form the vectoriser turns
// into single instructions.
#![allow(clippy::needless_range_loop)]

use std::ops::{Add, BitAnd, BitOr, Div, Mul, Neg, Not, Sub};

/// Lanes of an [`F4`].
pub const WIDTH: usize = 4;

/// A number the formulas compute with: `f64` (one tire) or [`F4`] (four).
pub trait Real:
    Copy
    + Add<Output = Self>
    + Sub<Output = Self>
    + Mul<Output = Self>
    + Div<Output = Self>
    + Neg<Output = Self>
{
    /// The result of a comparison: `bool`, or one per lane.
    type Mask: Copy
        + BitAnd<Output = Self::Mask>
        + BitOr<Output = Self::Mask>
        + Not<Output = Self::Mask>;
    /// Every lane `v`.
    fn splat(v: f64) -> Self;
    /// `f64::abs` of every lane.
    fn abs(self) -> Self;
    /// `f64::min` of every lane (a NaN lane takes the other operand).
    fn min(self, other: Self) -> Self;
    /// `f64::max` of every lane.
    fn max(self, other: Self) -> Self;
    /// `f64::clamp` of every lane (`lo <= hi`).
    fn clamp(self, lo: Self, hi: Self) -> Self;
    /// `f64::sqrt` of every lane.
    fn sqrt(self) -> Self;
    /// `self > other` per lane (false for NaN).
    fn gt(self, other: Self) -> Self::Mask;
    /// `self >= other` per lane (false for NaN).
    fn ge(self, other: Self) -> Self::Mask;
    /// `self == other` per lane (false for NaN).
    fn eq(self, other: Self) -> Self::Mask;
    /// `f64::is_finite` per lane.
    fn is_finite(self) -> Self::Mask;
    /// `a` where `mask` is set, else `b`, per lane.
    fn select(mask: Self::Mask, a: Self, b: Self) -> Self;
}

impl Real for f64 {
    type Mask = bool;
    #[inline(always)]
    fn splat(v: f64) -> Self {
        v
    }
    #[inline(always)]
    fn abs(self) -> Self {
        f64::abs(self)
    }
    #[inline(always)]
    fn min(self, other: Self) -> Self {
        f64::min(self, other)
    }
    #[inline(always)]
    fn max(self, other: Self) -> Self {
        f64::max(self, other)
    }
    #[inline(always)]
    fn clamp(self, lo: Self, hi: Self) -> Self {
        f64::clamp(self, lo, hi)
    }
    #[inline(always)]
    fn sqrt(self) -> Self {
        f64::sqrt(self)
    }
    #[inline(always)]
    fn gt(self, other: Self) -> bool {
        self > other
    }
    #[inline(always)]
    fn ge(self, other: Self) -> bool {
        self >= other
    }
    #[inline(always)]
    fn eq(self, other: Self) -> bool {
        self == other
    }
    #[inline(always)]
    fn is_finite(self) -> bool {
        f64::is_finite(self)
    }
    #[inline(always)]
    fn select(mask: bool, a: Self, b: Self) -> Self {
        if mask {
            a
        } else {
            b
        }
    }
}

/// Four f64 lanes.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
#[repr(transparent)]
pub struct F4(pub [f64; WIDTH]);

/// Four lane flags: all bits set (true) or none (false), as vector compares give them.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
#[repr(transparent)]
pub struct M4(pub [u64; WIDTH]);

impl M4 {
    /// Flags from booleans.
    #[inline(always)]
    pub fn from_bools(b: [bool; WIDTH]) -> Self {
        M4(b.map(|b| if b { u64::MAX } else { 0 }))
    }

    /// Lane `i`'s flag.
    #[inline(always)]
    pub fn lane(self, i: usize) -> bool {
        self.0[i] != 0
    }
}

impl F4 {
    /// The lanes from a function of the lane index.
    #[inline(always)]
    pub fn from_fn(f: impl FnMut(usize) -> f64) -> Self {
        F4(std::array::from_fn(f))
    }

    /// `f` of every lane.
    #[inline(always)]
    pub fn map(self, f: impl FnMut(f64) -> f64) -> Self {
        F4(self.0.map(f))
    }

    #[inline(always)]
    fn zip(self, o: Self, f: impl Fn(f64, f64) -> f64) -> Self {
        let mut r = [0.0; WIDTH];
        for i in 0..WIDTH {
            r[i] = f(self.0[i], o.0[i]);
        }
        F4(r)
    }

    #[inline(always)]
    fn compare(self, o: Self, f: impl Fn(f64, f64) -> bool) -> M4 {
        let mut r = [0; WIDTH];
        for i in 0..WIDTH {
            r[i] = if f(self.0[i], o.0[i]) { u64::MAX } else { 0 };
        }
        M4(r)
    }
}

macro_rules! lane_op {
    ($trait:ident, $method:ident, $op:tt) => {
        impl $trait for F4 {
            type Output = F4;
            #[inline(always)]
            fn $method(self, o: F4) -> F4 {
                self.zip(o, |a, b| a $op b)
            }
        }
    };
}
lane_op!(Add, add, +);
lane_op!(Sub, sub, -);
lane_op!(Mul, mul, *);
lane_op!(Div, div, /);

impl Neg for F4 {
    type Output = F4;
    #[inline(always)]
    fn neg(self) -> F4 {
        self.map(|a| -a)
    }
}

impl BitAnd for M4 {
    type Output = M4;
    #[inline(always)]
    fn bitand(self, o: M4) -> M4 {
        let mut r = self.0;
        for i in 0..WIDTH {
            r[i] &= o.0[i];
        }
        M4(r)
    }
}

impl BitOr for M4 {
    type Output = M4;
    #[inline(always)]
    fn bitor(self, o: M4) -> M4 {
        let mut r = self.0;
        for i in 0..WIDTH {
            r[i] |= o.0[i];
        }
        M4(r)
    }
}

impl Not for M4 {
    type Output = M4;
    #[inline(always)]
    fn not(self) -> M4 {
        M4(self.0.map(|m| !m))
    }
}

impl Real for F4 {
    type Mask = M4;
    #[inline(always)]
    fn splat(v: f64) -> Self {
        F4([v; WIDTH])
    }
    #[inline(always)]
    fn abs(self) -> Self {
        self.map(f64::abs)
    }
    #[inline(always)]
    fn min(self, other: Self) -> Self {
        self.zip(other, f64::min)
    }
    #[inline(always)]
    fn max(self, other: Self) -> Self {
        self.zip(other, f64::max)
    }
    #[inline(always)]
    fn clamp(self, lo: Self, hi: Self) -> Self {
        // f64::clamp's result (NaN stays NaN) without its check that lo <= hi.
        let mut r = self.0;
        for i in 0..WIDTH {
            let x = r[i];
            r[i] = if x < lo.0[i] {
                lo.0[i]
            } else if x > hi.0[i] {
                hi.0[i]
            } else {
                x
            };
        }
        F4(r)
    }
    #[inline(always)]
    fn sqrt(self) -> Self {
        self.map(f64::sqrt)
    }
    #[inline(always)]
    fn gt(self, other: Self) -> M4 {
        self.compare(other, |a, b| a > b)
    }
    #[inline(always)]
    fn ge(self, other: Self) -> M4 {
        self.compare(other, |a, b| a >= b)
    }
    #[inline(always)]
    fn eq(self, other: Self) -> M4 {
        self.compare(other, |a, b| a == b)
    }
    #[inline(always)]
    fn is_finite(self) -> M4 {
        // |x| < inf is false for NaN and the infinities.
        self.abs().compare(F4::splat(f64::INFINITY), |a, b| a < b)
    }
    #[inline(always)]
    fn select(mask: M4, a: Self, b: Self) -> Self {
        let mut r = [0.0; WIDTH];
        for i in 0..WIDTH {
            let m = mask.0[i];
            r[i] = f64::from_bits((a.0[i].to_bits() & m) | (b.0[i].to_bits() & !m));
        }
        F4(r)
    }
}

/// The elementary functions a formula calls, for numbers of type `T`.
pub trait Math<T> {
    /// `exp` of every lane.
    fn exp(x: T) -> T;
    /// `cos` of every lane (rad).
    fn cos(x: T) -> T;
    /// `tan` of every lane (rad).
    fn tan(x: T) -> T;
    /// `atan` of every lane (rad).
    fn atan(x: T) -> T;
    /// The Magic Formula `d sin(c atan(b x - e (b x - atan(b x))))` of six curves.
    fn magic_sine6(d: &[T; 6], c: &[T; 6], b: &[T; 6], e: &[T; 6], x: &[T; 6]) -> [T; 6];
}

/// libm, lane by lane.
pub struct Libm;

impl Math<f64> for Libm {
    #[inline(always)]
    fn exp(x: f64) -> f64 {
        x.exp()
    }
    #[inline(always)]
    fn cos(x: f64) -> f64 {
        x.cos()
    }
    #[inline(always)]
    fn tan(x: f64) -> f64 {
        x.tan()
    }
    #[inline(always)]
    fn atan(x: f64) -> f64 {
        x.atan()
    }
    #[inline(always)]
    fn magic_sine6(
        d: &[f64; 6],
        c: &[f64; 6],
        b: &[f64; 6],
        e: &[f64; 6],
        x: &[f64; 6],
    ) -> [f64; 6] {
        std::array::from_fn(|j| crate::mf::magic_sine(d[j], c[j], b[j], e[j], x[j]))
    }
}

impl Math<F4> for Libm {
    #[inline(always)]
    fn exp(x: F4) -> F4 {
        x.map(f64::exp)
    }
    #[inline(always)]
    fn cos(x: F4) -> F4 {
        x.map(f64::cos)
    }
    #[inline(always)]
    fn tan(x: F4) -> F4 {
        x.map(f64::tan)
    }
    #[inline(always)]
    fn atan(x: F4) -> F4 {
        x.map(f64::atan)
    }
    #[inline(always)]
    fn magic_sine6(d: &[F4; 6], c: &[F4; 6], b: &[F4; 6], e: &[F4; 6], x: &[F4; 6]) -> [F4; 6] {
        std::array::from_fn(|j| {
            F4::from_fn(|l| {
                crate::mf::magic_sine(d[j].0[l], c[j].0[l], b[j].0[l], e[j].0[l], x[j].0[l])
            })
        })
    }
}

/// The AVX2 + FMA lane functions of [`crate::elementary`], inlined: only for code that runs
/// in a function compiled with those features, after checking the CPU has them
/// ([`crate::elementary::avx2_fma`]); a value of this type is that proof.
#[cfg(target_arch = "x86_64")]
pub(crate) struct Avx2(());

#[cfg(target_arch = "x86_64")]
impl Avx2 {
    /// The proof, when the CPU has AVX2 and FMA.
    #[inline(always)]
    pub(crate) fn detect() -> Option<Self> {
        crate::elementary::avx2_fma().then_some(Avx2(()))
    }
}

#[cfg(target_arch = "x86_64")]
impl Math<F4> for Avx2 {
    #[inline(always)]
    fn exp(x: F4) -> F4 {
        // SAFETY: an `Avx2` exists only where the CPU has AVX2 and FMA.
        F4(unsafe { crate::elementary::avx2::exp(&x.0) })
    }
    #[inline(always)]
    fn cos(x: F4) -> F4 {
        // SAFETY: as in `exp`.
        F4(unsafe { crate::elementary::avx2::trig::<WIDTH, { crate::elementary::COS_OF }>(&x.0) })
    }
    #[inline(always)]
    fn tan(x: F4) -> F4 {
        // SAFETY: as in `exp`.
        F4(unsafe { crate::elementary::avx2::trig::<WIDTH, { crate::elementary::TAN_OF }>(&x.0) })
    }
    #[inline(always)]
    fn atan(x: F4) -> F4 {
        // SAFETY: as in `exp`.
        F4(unsafe { crate::elementary::avx2::atan(&x.0) })
    }
    #[inline(always)]
    fn magic_sine6(d: &[F4; 6], c: &[F4; 6], b: &[F4; 6], e: &[F4; 6], x: &[F4; 6]) -> [F4; 6] {
        let flat =
            |v: &[F4; 6]| -> [f64; 24] { std::array::from_fn(|k| v[k / WIDTH].0[k % WIDTH]) };
        // SAFETY: as in `exp`.
        let y = unsafe {
            crate::elementary::avx2::magic::<24, { crate::elementary::SIN_OF }>(
                &flat(d),
                &flat(c),
                &flat(b),
                &flat(e),
                &flat(x),
            )
        };
        std::array::from_fn(|j| F4::from_fn(|l| y[j * WIDTH + l]))
    }
}
