//! The Magic Formula itself and the small numeric guards every part of the model uses.

use crate::lanes::Real;

/// Small number that keeps denominators away from zero (Pacejka's epsilon, book eq. 4.E6a;
/// mfeval uses the same 1e-6 for eps_x, eps_y and eps_K).
pub(crate) const EPS: f64 = 1e-6;

/// `D sin(C atan(B x - E (B x - atan(B x))))`, the Magic Formula (book eqs. 4.E9, 4.E19).
#[inline]
pub(crate) fn magic_sine(d: f64, c: f64, b: f64, e: f64, x: f64) -> f64 {
    let bx = b * x;
    d * (c * (bx - e * (bx - bx.atan())).atan()).sin()
}

/// One point of a Magic Formula curve: `d sin(c atan(b x - e (b x - atan(b x)))) + sv`, the
/// factors and shifts evaluated, the slip shifted (so curves can be evaluated as lanes).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub(crate) struct CurvePoint {
    pub(crate) d: f64,
    pub(crate) c: f64,
    pub(crate) b: f64,
    pub(crate) e: f64,
    /// The shifted slip.
    pub(crate) x: f64,
    pub(crate) sv: f64,
}

impl CurvePoint {
    /// The curve's value there.
    #[inline]
    pub(crate) fn value(&self) -> f64 {
        magic_sine(self.d, self.c, self.b, self.e, self.x) + self.sv
    }
}

/// `cos(C atan(B x - E (B x - atan(B x))))`, the cosine version used by the combined-slip
/// weighting functions (eqs. 4.E51, 4.E59) and the pneumatic trail (eq. 4.E33).
#[inline]
pub(crate) fn magic_cosine(c: f64, b: f64, e: f64, x: f64) -> f64 {
    let bx = b * x;
    (c * (bx - e * (bx - bx.atan())).atan()).cos()
}

/// `cos(atan(x)) = 1 / sqrt(1 + x^2)`, without the two transcendental calls.
#[inline]
pub(crate) fn cos_atan(x: f64) -> f64 {
    1.0 / (1.0 + x * x).sqrt()
}

/// `sin(2 atan(x)) = 2 x / (1 + x^2)` (PAC2002 / MF 5.2 cornering stiffness, eq. 4.E25).
#[inline]
pub(crate) fn sin_2atan(x: f64) -> f64 {
    sin_2atan_of(x)
}

/// [`sin_2atan`] of every lane (0 beyond |x| = 1e150, where `x^2` would overflow).
#[inline(always)]
pub(crate) fn sin_2atan_of<T: Real>(x: T) -> T {
    let one = T::splat(1.0);
    T::select(
        x.abs().gt(T::splat(1e150)),
        T::splat(0.0),
        T::splat(2.0) * x / (one + x * x),
    )
}

/// Sign with `sgn(0) = 0` (MATLAB's `sign`, used where mfeval uses it raw).
#[inline]
pub(crate) fn sgn0(x: f64) -> f64 {
    if x > 0.0 {
        1.0
    } else if x < 0.0 {
        -1.0
    } else {
        0.0
    }
}

/// Sign with `sgn(0) = 1` (the "+ eps sgn(x)" guards of the book, p. 177).
#[inline]
pub(crate) fn sgn1(x: f64) -> f64 {
    if x < 0.0 {
        -1.0
    } else {
        1.0
    }
}

/// `x`, moved away from zero to at least `eps` in magnitude (keeping its sign; 0 -> +eps).
#[inline]
pub(crate) fn nonzero(x: f64, eps: f64) -> f64 {
    if x.abs() < eps {
        eps * sgn1(x)
    } else {
        x
    }
}

/// Digressive friction scaling for the shifts of MF 6.x (book 3rd ed. eq. 4.E8):
/// `lambda' = A lambda* / (1 + (A - 1) lambda*)`, with `lambda* >= 0`.
#[inline]
pub(crate) fn digressive(lambda_star: f64, a_mu: f64) -> f64 {
    a_mu * lambda_star / (1.0 + (a_mu - 1.0) * lambda_star)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn identities() {
        for x in [-3.0, -0.2, 0.0, 0.7, 12.0] {
            assert!((cos_atan(x) - f64::atan(x).cos()).abs() < 1e-15);
            assert!((sin_2atan(x) - (2.0 * f64::atan(x)).sin()).abs() < 1e-15);
        }
        assert_eq!(digressive(1.0, 10.0), 1.0);
        assert!(digressive(0.5, 10.0) > 0.5);
        assert_eq!(nonzero(0.0, 1e-6), 1e-6);
        assert_eq!(nonzero(-1e-9, 1e-6), -1e-6);
        assert_eq!(sgn0(0.0), 0.0);
        assert_eq!(sgn1(0.0), 1.0);
    }
}
