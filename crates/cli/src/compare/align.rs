//! Putting two traces on common times: B is interpolated linearly at those of A's sample
//! times that lie inside B's time range (no extrapolation), optionally within a window.
//!
//! Time vectors must be finite and strictly increasing (the CSV reader checks this).

/// Where one A sample falls in B: between B's samples `lo` and `lo + 1`, at fraction `w`
/// in [0, 1) of the way (`w == 0` is B's sample `lo` itself, also when `lo` is B's last).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Point {
    /// Index of B's sample at or before the time.
    pub lo: usize,
    /// Fraction of the way from sample `lo` to `lo + 1`.
    pub w: f64,
}

impl Point {
    /// The value of B's signal `y` (sampled at B's times) at this point. Exact at B's own
    /// samples and on constant stretches.
    pub fn sample(&self, y: &[f64]) -> f64 {
        let y0 = y[self.lo];
        if self.w == 0.0 {
            y0
        } else {
            y0 + (y[self.lo + 1] - y0) * self.w
        }
    }
}

/// A's samples that are compared and where each falls in B.
#[derive(Clone, Debug, PartialEq)]
pub struct Alignment {
    /// Index in A of the first compared sample; the compared samples are
    /// `first .. first + points.len()` (contiguous, as time increases).
    pub first: usize,
    /// One point in B per compared A sample.
    pub points: Vec<Point>,
}

impl Alignment {
    /// Number of compared samples.
    pub fn len(&self) -> usize {
        self.points.len()
    }

    /// True when no sample is compared.
    pub fn is_empty(&self) -> bool {
        self.points.is_empty()
    }

    /// The compared part of one of A's signals (sampled at A's times).
    pub fn a_part<'a>(&self, a: &'a [f64]) -> &'a [f64] {
        &a[self.first..self.first + self.points.len()]
    }

    /// One of B's signals (sampled at B's times) at the compared A times.
    pub fn b_resampled(&self, b: &[f64]) -> Vec<f64> {
        self.points.iter().map(|p| p.sample(b)).collect()
    }
}

/// Align A's times `ta` with B's times `tb`: every A time `t` with
/// `max(ta[0], tb[0], from) <= t <= min(tb[last], to)` is compared, B interpolated there.
/// `from` and `to` are inclusive and optional. Both time vectors must increase strictly.
pub fn align(ta: &[f64], tb: &[f64], from: Option<f64>, to: Option<f64>) -> Alignment {
    let (Some(&b_start), Some(&b_end)) = (tb.first(), tb.last()) else {
        return Alignment {
            first: 0,
            points: Vec::new(),
        };
    };
    let start = from.map_or(b_start, |f| f.max(b_start));
    let end = to.map_or(b_end, |t| t.min(b_end));
    let first = ta.partition_point(|&t| t < start);
    let mut points = Vec::new();
    let mut lo = 0;
    for &t in ta[first..].iter().take_while(|&&t| t <= end) {
        // Advance to the last B sample at or before t (t >= tb[0] here).
        while lo + 1 < tb.len() && tb[lo + 1] <= t {
            lo += 1;
        }
        let w = if tb[lo] == t || lo + 1 == tb.len() {
            0.0
        } else {
            ((t - tb[lo]) / (tb[lo + 1] - tb[lo])).clamp(0.0, 1.0)
        };
        points.push(Point { lo, w });
    }
    Alignment { first, points }
}

/// B's signal `y` (sampled at the increasing times `tb`) at time `t`, linearly interpolated;
/// `None` outside `[tb[0], tb[last]]` or when the lengths differ.
pub fn interpolate(tb: &[f64], y: &[f64], t: f64) -> Option<f64> {
    if tb.len() != y.len() || tb.is_empty() || !(tb[0] <= t && t <= tb[tb.len() - 1]) {
        return None;
    }
    let lo = tb.partition_point(|&s| s <= t) - 1;
    let w = if tb[lo] == t {
        0.0
    } else {
        (t - tb[lo]) / (tb[lo + 1] - tb[lo])
    };
    Some(Point { lo, w }.sample(y))
}

#[cfg(test)]
mod tests {
    use super::*;

    fn times(start: f64, step: f64, n: usize) -> Vec<f64> {
        (0..n).map(|i| start + step * i as f64).collect()
    }

    #[test]
    fn interpolation_is_exact_for_linear_signals() {
        let tb = [0.0, 0.3, 1.0, 1.1, 2.5];
        let f = |t: f64| 4.0 - 2.5 * t;
        let y: Vec<f64> = tb.iter().map(|&t| f(t)).collect();
        for i in 0..=250 {
            let t = i as f64 * 0.01;
            let v = interpolate(&tb, &y, t).unwrap();
            assert!((v - f(t)).abs() < 1e-13, "t {t}: {v} vs {}", f(t));
        }
        // At B's own samples the value is B's, bit for bit.
        for (t, v) in tb.iter().zip(&y) {
            assert_eq!(interpolate(&tb, &y, *t), Some(*v));
        }
        // No extrapolation.
        assert_eq!(interpolate(&tb, &y, -1e-9), None);
        assert_eq!(interpolate(&tb, &y, 2.5 + 1e-9), None);
        assert_eq!(interpolate(&tb, &y, f64::NAN), None);
        assert_eq!(interpolate(&[], &[], 0.0), None);
        assert_eq!(interpolate(&[1.0], &[7.0], 1.0), Some(7.0));
    }

    #[test]
    fn aligning_a_trace_with_itself_pairs_every_sample_exactly() {
        let t = times(0.0, 0.001, 2001);
        let y: Vec<f64> = t.iter().map(|t| (3.0 * t).sin()).collect();
        let al = align(&t, &t, None, None);
        assert_eq!(al.first, 0);
        assert_eq!(al.len(), t.len());
        assert!(al.points.iter().all(|p| p.w == 0.0));
        assert_eq!(al.b_resampled(&y), y);
        assert_eq!(al.a_part(&y), &y[..]);
    }

    #[test]
    fn b_at_twice_the_rate_with_an_offset_aligns_correctly() {
        // A at 100 Hz over [0, 2] s, B at 200 Hz over [0.0123, 2.0123] s.
        let ta = times(0.0, 0.01, 201);
        let tb = times(0.0123, 0.005, 401);
        let f = |t: f64| 1.5 * t - 0.2;
        let g = |t: f64| (2.0 * t).sin();
        let (yb_lin, yb_sin): (Vec<f64>, Vec<f64>) = tb.iter().map(|&t| (f(t), g(t))).unzip();
        let al = align(&ta, &tb, None, None);
        // Compared: A's samples from 0.02 s (the first at or after 0.0123) to 2.00 s.
        assert_eq!(al.first, 2);
        assert_eq!(al.len(), 199);
        let ta_used = al.a_part(&ta);
        assert!((ta_used[0] - 0.02).abs() < 1e-12);
        assert!((ta_used[ta_used.len() - 1] - 2.0).abs() < 1e-12);
        for (k, (&t, v)) in ta_used.iter().zip(al.b_resampled(&yb_lin)).enumerate() {
            assert!(
                (v - f(t)).abs() < 1e-12,
                "sample {k} at {t}: {v} vs {}",
                f(t)
            );
            // Two-pointer alignment agrees with the binary-search interpolation.
            assert_eq!(interpolate(&tb, &yb_lin, t), Some(v));
        }
        // A smooth signal: linear interpolation error within h^2/8 * max|y''| = 1.25e-5.
        for (&t, v) in ta_used.iter().zip(al.b_resampled(&yb_sin)) {
            assert!((v - g(t)).abs() <= 1.3e-5, "at {t}: {v} vs {}", g(t));
        }
        // The other way round: B (the coarse one) interpolated at the fine A times.
        let al = align(&tb, &ta, None, None);
        assert_eq!(al.first, 0);
        // tb up to 2.0123 but ta ends at 2.0: B's times up to 1.9973 + ... <= 2.0.
        let used = al.a_part(&tb);
        assert!(used[used.len() - 1] <= 2.0 && used[used.len() - 1] > 2.0 - 0.005);
        let ya: Vec<f64> = ta.iter().map(|&t| f(t)).collect();
        for (&t, v) in used.iter().zip(al.b_resampled(&ya)) {
            assert!((v - f(t)).abs() < 1e-12);
        }
    }

    #[test]
    fn the_window_limits_the_compared_samples() {
        let t = times(0.0, 0.1, 51); // 0 .. 5 s
        let al = align(&t, &t, Some(1.0), Some(2.0));
        let used = al.a_part(&t);
        assert_eq!(used.len(), 11);
        assert!((used[0] - 1.0).abs() < 1e-12 && (used[10] - 2.0).abs() < 1e-12);
        // A window outside the data, or a trace that does not overlap: nothing compared.
        assert!(align(&t, &t, Some(6.0), None).is_empty());
        assert!(align(&t, &times(10.0, 0.1, 5), None, None).is_empty());
        assert!(align(&t, &[], None, None).is_empty());
        assert!(align(&[], &t, None, None).is_empty());
        // Touching at one instant: one sample.
        let al = align(&t, &times(5.0, 0.1, 5), None, None);
        assert_eq!((al.first, al.len()), (50, 1));
    }
}
