//! Agreement of two aligned signals: the squared correlation r^2 (the seed paper's eq. 8),
//! the RMS and the largest magnitude of their difference, and their means.
//!
//! All functions take two slices of equal length, sample `i` of one paired with sample `i` of
//! the other (see [`super::align`] for putting two traces on common times). Differences are
//! `b - a`.

/// Arithmetic mean; `None` for an empty slice.
pub fn mean(x: &[f64]) -> Option<f64> {
    if x.is_empty() {
        return None;
    }
    Some(x.iter().sum::<f64>() / x.len() as f64)
}

/// True when the values of `x` do not vary beyond rounding: their spread (max - min) is at
/// most a few units in the last place of their magnitude. An empty slice counts as constant.
pub fn is_constant(x: &[f64]) -> bool {
    let (lo, hi) = x
        .iter()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), &v| {
            (lo.min(v), hi.max(v))
        });
    if x.is_empty() {
        return true;
    }
    hi - lo <= 8.0 * f64::EPSILON * lo.abs().max(hi.abs())
}

/// Squared correlation coefficient of paired samples (the seed paper's eq. 8):
///
/// r^2 = (sum (x_i - xbar)(y_i - ybar))^2 / (sum (x_i - xbar)^2 * sum (y_i - ybar)^2)
///
/// 1 when `y` is an affine function `a x + b` of `x` (any `a != 0`), near 0 for unrelated
/// signals. `None` (undefined) when there are fewer than 2 pairs, the lengths differ, or either
/// signal is constant (zero variance, see [`is_constant`]). The result is clamped to [0, 1]
/// against rounding.
pub fn r_squared(x: &[f64], y: &[f64]) -> Option<f64> {
    if x.len() != y.len() || x.len() < 2 || is_constant(x) || is_constant(y) {
        return None;
    }
    let (xbar, ybar) = (mean(x)?, mean(y)?);
    let (mut sxy, mut sxx, mut syy) = (0.0, 0.0, 0.0);
    for (&xi, &yi) in x.iter().zip(y) {
        let (dx, dy) = (xi - xbar, yi - ybar);
        sxy += dx * dy;
        sxx += dx * dx;
        syy += dy * dy;
    }
    let den = sxx * syy;
    if den <= 0.0 || !den.is_finite() {
        return None;
    }
    Some((sxy * sxy / den).clamp(0.0, 1.0))
}

/// Root mean square of the differences `b_i - a_i`; `None` when empty or the lengths differ.
pub fn rms_diff(a: &[f64], b: &[f64]) -> Option<f64> {
    if a.len() != b.len() || a.is_empty() {
        return None;
    }
    let sum_sq: f64 = a
        .iter()
        .zip(b)
        .map(|(&ai, &bi)| (bi - ai) * (bi - ai))
        .sum();
    Some((sum_sq / a.len() as f64).sqrt())
}

/// The largest `|b_i - a_i|` and the first index where it occurs; `None` when empty or the
/// lengths differ.
pub fn max_abs_diff(a: &[f64], b: &[f64]) -> Option<(usize, f64)> {
    if a.len() != b.len() || a.is_empty() {
        return None;
    }
    let mut best = (0, (b[0] - a[0]).abs());
    for (i, (&ai, &bi)) in a.iter().zip(b).enumerate().skip(1) {
        let d = (bi - ai).abs();
        if d > best.1 {
            best = (i, d);
        }
    }
    Some(best)
}

/// Everything [`channel_stats`] measures of one pair of signals.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ChannelStats {
    /// Number of paired samples.
    pub n: usize,
    /// Squared correlation (eq. 8); `None` when undefined (a constant signal).
    pub r2: Option<f64>,
    /// RMS of `b - a`.
    pub rms_diff: f64,
    /// Largest `|b - a|`.
    pub max_abs_diff: f64,
    /// Index of the first sample where `max_abs_diff` occurs.
    pub max_abs_diff_index: usize,
    /// Mean of `a`.
    pub mean_a: f64,
    /// Mean of `b`.
    pub mean_b: f64,
}

/// All the figures for one pair of signals; `None` when empty or the lengths differ.
pub fn channel_stats(a: &[f64], b: &[f64]) -> Option<ChannelStats> {
    let (max_abs_diff_index, max_abs_diff) = max_abs_diff(a, b)?;
    Some(ChannelStats {
        n: a.len(),
        r2: r_squared(a, b),
        rms_diff: rms_diff(a, b)?,
        max_abs_diff,
        max_abs_diff_index,
        mean_a: mean(a)?,
        mean_b: mean(b)?,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Deterministic uniform noise in [-1, 1) (xorshift64*), so the tests need no dependency.
    fn noise(seed: u64, n: usize) -> Vec<f64> {
        let mut s = seed.max(1);
        (0..n)
            .map(|_| {
                s ^= s >> 12;
                s ^= s << 25;
                s ^= s >> 27;
                let r = s.wrapping_mul(0x2545_F491_4F6C_DD1D) >> 11;
                r as f64 / (1u64 << 52) as f64 - 1.0
            })
            .collect()
    }

    fn ramp(n: usize) -> Vec<f64> {
        (0..n)
            .map(|i| (i as f64 * 0.37).sin() * 3.0 + i as f64 * 0.01)
            .collect()
    }

    #[test]
    fn r2_of_an_affine_function_is_one() {
        let x = ramp(500);
        for a in [1.0f64, -1.0, 2.5, -1e-3, 1e6, -7.0e-9] {
            for b in [0.0f64, 1.0, -300.0, 1e5] {
                // Skip offsets so large that y's variation is lost in its rounding.
                if b.abs() * 1e-6 > a.abs() {
                    continue;
                }
                let y: Vec<f64> = x.iter().map(|v| a * v + b).collect();
                let r2 = r_squared(&x, &y).unwrap();
                assert!((r2 - 1.0).abs() < 1e-12, "a {a} b {b}: r2 {r2}");
            }
        }
    }

    #[test]
    fn r2_of_a_signal_with_itself_is_exactly_one() {
        let x = ramp(1000);
        assert_eq!(r_squared(&x, &x), Some(1.0));
    }

    #[test]
    fn r2_of_independent_noise_is_near_zero() {
        let n = 20_000;
        let (x, y) = (noise(1, n), noise(2, n));
        let r2 = r_squared(&x, &y).unwrap();
        // For independent samples n * r^2 is about chi-square with one degree of freedom.
        assert!(r2 < 10.0 / n as f64, "r2 {r2}");
    }

    #[test]
    fn r2_matches_eq_8_on_a_small_example() {
        // x = 1..5, y = 2, 4, 5, 4, 5: sxy = 6, sxx = 10, syy = 6 -> r^2 = 36 / 60.
        let x = [1.0, 2.0, 3.0, 4.0, 5.0];
        let y = [2.0, 4.0, 5.0, 4.0, 5.0];
        let r2 = r_squared(&x, &y).unwrap();
        assert!((r2 - 0.6).abs() < 1e-15, "{r2}");
        // Symmetric.
        assert_eq!(r_squared(&y, &x), Some(r2));
    }

    #[test]
    fn r2_is_undefined_for_constant_or_too_short_signals() {
        let x = ramp(10);
        let c = vec![0.1; 10];
        assert_eq!(r_squared(&x, &c), None);
        assert_eq!(r_squared(&c, &x), None);
        assert_eq!(r_squared(&c, &c), None);
        assert_eq!(r_squared(&[0.0; 10], &x), None);
        assert_eq!(r_squared(&[1.0], &[2.0]), None);
        assert_eq!(r_squared(&[], &[]), None);
        assert_eq!(r_squared(&x, &x[..9]), None);
        // A constant whose sum does not divide back exactly is still constant.
        let c3 = vec![0.1 + 0.2; 7];
        assert!(is_constant(&c3));
        assert!(!is_constant(&[1.0, 1.0 + 1e-9]));
    }

    #[test]
    fn rms_and_max_of_known_differences() {
        let a = [0.0, 1.0, 2.0, 3.0];
        let b = [1.0, 0.0, 2.0, 6.0]; // differences 1, -1, 0, 3
        assert!((rms_diff(&a, &b).unwrap() - (11.0f64 / 4.0).sqrt()).abs() < 1e-15);
        assert_eq!(max_abs_diff(&a, &b), Some((3, 3.0)));
        // A constant offset: RMS and max equal the offset, r^2 stays 1.
        let x = ramp(100);
        let y: Vec<f64> = x.iter().map(|v| v + 0.25).collect();
        let s = channel_stats(&x, &y).unwrap();
        assert!((s.rms_diff - 0.25).abs() < 1e-14);
        assert!((s.max_abs_diff - 0.25).abs() < 1e-14);
        assert!((s.mean_b - s.mean_a - 0.25).abs() < 1e-14);
        assert!((s.r2.unwrap() - 1.0).abs() < 1e-14);
        assert_eq!(s.n, 100);
        // A sinusoid of amplitude A over whole periods has RMS A / sqrt(2).
        let n = 1000;
        let d: Vec<f64> = (0..n)
            .map(|i| 0.02 * (2.0 * std::f64::consts::PI * 5.0 * i as f64 / n as f64).sin())
            .collect();
        let zero = vec![0.0; n];
        let rms = rms_diff(&zero, &d).unwrap();
        assert!((rms - 0.02 / 2f64.sqrt()).abs() < 1e-12, "{rms}");
        let (i, m) = max_abs_diff(&zero, &d).unwrap();
        assert!((m - 0.02).abs() < 1e-12 && i == 50, "{i} {m}");
    }

    #[test]
    fn the_first_largest_difference_is_reported() {
        assert_eq!(
            max_abs_diff(&[0.0, 0.0, 0.0], &[-2.0, 2.0, 1.0]),
            Some((0, 2.0))
        );
        assert_eq!(max_abs_diff(&[], &[]), None);
        assert_eq!(rms_diff(&[1.0], &[]), None);
        assert_eq!(channel_stats(&[], &[]), None);
    }
}
