//! Small signal helpers the maneuvers' metrics share: peaks, interpolation, crossings.

/// Largest absolute value of a signal (0 for an empty one).
pub fn peak_abs(x: &[f64]) -> f64 {
    x.iter().fold(0.0, |m, v| m.max(v.abs()))
}

/// Index and value of the largest absolute value (None for an empty signal).
pub fn argmax_abs(x: &[f64]) -> Option<(usize, f64)> {
    x.iter()
        .enumerate()
        .fold(None, |best: Option<(usize, f64)>, (i, v)| match best {
            Some((_, b)) if b.abs() >= v.abs() => best,
            _ => Some((i, *v)),
        })
}

/// Linear interpolation of samples (t, x) at time `at` (clamped to the ends).
pub fn interpolate(t: &[f64], x: &[f64], at: f64) -> f64 {
    if t.is_empty() {
        return f64::NAN;
    }
    if at <= t[0] {
        return x[0];
    }
    let last = t.len() - 1;
    if at >= t[last] {
        return x[last];
    }
    let i = t.partition_point(|v| *v <= at) - 1;
    let f = (at - t[i]) / (t[i + 1] - t[i]);
    x[i] + f * (x[i + 1] - x[i])
}

/// First time at which `x` reaches `level` (crossing from below for level > 0, from above
/// for level < 0), interpolated between samples.
pub fn first_crossing(t: &[f64], x: &[f64], level: f64) -> Option<f64> {
    let reached = |v: f64| if level >= 0.0 { v >= level } else { v <= level };
    for i in 1..x.len() {
        if reached(x[i]) && !reached(x[i - 1]) {
            let f = (level - x[i - 1]) / (x[i] - x[i - 1]);
            return Some(t[i - 1] + f * (t[i] - t[i - 1]));
        }
    }
    if !x.is_empty() && reached(x[0]) {
        return t.first().copied();
    }
    None
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn helpers() {
        let t = [0.0, 1.0, 2.0, 3.0];
        let x = [0.0, 2.0, -3.0, 1.0];
        assert_eq!(peak_abs(&x), 3.0);
        assert_eq!(argmax_abs(&x), Some((2, -3.0)));
        assert_eq!(interpolate(&t, &x, 0.5), 1.0);
        assert_eq!(first_crossing(&t, &x, 1.0), Some(0.5));
        assert_eq!(first_crossing(&t, &x, -1.0), Some(1.0 + 3.0 / 5.0));
    }
}
