//! Signal processing the maneuvers' metrics share: a Butterworth low-pass (cascaded
//! biquads, causal or zero-phase), a direct Fourier transform at any frequency, cumulative
//! trapezoid integration, a least-squares line, means over a time window and sample-rate
//! helpers.
//!
//! Everything works on plain slices of samples; times are in s and frequencies in Hz.

use std::f64::consts::PI;

/// One second-order section `H(z) = (b0 + b1 z^-1 + b2 z^-2) / (1 + a1 z^-1 + a2 z^-2)`,
/// run in transposed direct form II.
#[derive(Clone, Copy, Debug, PartialEq)]
struct Biquad {
    b: [f64; 3],
    a: [f64; 2],
}

impl Biquad {
    /// Filter `x` in place, starting from the steady state of a constant input `x[0]`.
    fn run(&self, x: &mut [f64]) {
        let Some(&u) = x.first() else { return };
        let [b0, b1, b2] = self.b;
        let [a1, a2] = self.a;
        // Steady state for the constant input u (each section has unity DC gain, y = u):
        // z2 = (b2 - a2) u, z1 = (b1 - a1) u + z2.
        let mut z2 = (b2 - a2) * u;
        let mut z1 = (b1 - a1) * u + z2;
        for v in x.iter_mut() {
            let input = *v;
            let y = b0 * input + z1;
            z1 = b1 * input - a1 * y + z2;
            z2 = b2 * input - a2 * y;
            *v = y;
        }
    }
}

/// A digital Butterworth low-pass filter of any order, designed by the bilinear transform
/// with the cut-off pre-warped (so the gain at the cut-off is exactly 1/sqrt(2), -3 dB),
/// realised as cascaded second-order sections (plus one first-order section for an odd
/// order).
///
/// The analog prototype `1 / B_n(s)` has its poles on the unit circle at angles
/// `(2k + n - 1) pi / (2n)`, k = 1..n (Butterworth, 1930); a conjugate pair gives the
/// section `1 / (s^2 + 2 sin((2k - 1) pi / (2n)) s + 1)`. With `K = tan(pi f_c / f_s)` and
/// `s = (1/K) (z - 1) / (z + 1)` the section becomes
/// `K^2 (1 + 2 z^-1 + z^-2) / ((1 + 2 zeta K + K^2) + 2 (K^2 - 1) z^-1 + (1 - 2 zeta K + K^2) z^-2)`.
#[derive(Clone, Debug, PartialEq)]
pub struct Butterworth {
    sections: Vec<Biquad>,
    order: usize,
    cutoff_hz: f64,
    sample_rate_hz: f64,
}

impl Butterworth {
    /// A low-pass of `order` poles (>= 1) with its -3 dB point at `cutoff_hz`, for samples
    /// taken at `sample_rate_hz`.
    ///
    /// # Panics
    /// If `order` is 0 or the cut-off is not between 0 and the Nyquist frequency.
    pub fn low_pass(order: usize, cutoff_hz: f64, sample_rate_hz: f64) -> Self {
        assert!(order >= 1, "a Butterworth filter needs at least one pole");
        assert!(
            cutoff_hz > 0.0 && cutoff_hz < 0.5 * sample_rate_hz,
            "the cut-off {cutoff_hz} Hz must lie between 0 and the Nyquist frequency {} Hz",
            0.5 * sample_rate_hz
        );
        let k = (PI * cutoff_hz / sample_rate_hz).tan();
        let k2 = k * k;
        let mut sections = Vec::with_capacity(order.div_ceil(2));
        for j in 1..=order / 2 {
            let zeta = ((2 * j - 1) as f64 * PI / (2 * order) as f64).sin();
            let d = 1.0 + 2.0 * zeta * k + k2;
            sections.push(Biquad {
                b: [k2 / d, 2.0 * k2 / d, k2 / d],
                a: [2.0 * (k2 - 1.0) / d, (1.0 - 2.0 * zeta * k + k2) / d],
            });
        }
        if order % 2 == 1 {
            // First-order section 1 / (s + 1): K (1 + z^-1) / ((1 + K) + (K - 1) z^-1).
            let d = 1.0 + k;
            sections.push(Biquad {
                b: [k / d, k / d, 0.0],
                a: [(k - 1.0) / d, 0.0],
            });
        }
        Self {
            sections,
            order,
            cutoff_hz,
            sample_rate_hz,
        }
    }

    /// Number of poles.
    pub fn order(&self) -> usize {
        self.order
    }

    /// Cut-off (-3 dB) frequency, Hz.
    pub fn cutoff_hz(&self) -> f64 {
        self.cutoff_hz
    }

    /// Sample rate the filter was designed for, Hz.
    pub fn sample_rate_hz(&self) -> f64 {
        self.sample_rate_hz
    }

    /// Causal filtering, starting from the steady state of a constant input equal to the
    /// first sample (no start-up transient for a signal that starts flat).
    pub fn filter(&self, x: &[f64]) -> Vec<f64> {
        let mut y = x.to_vec();
        for s in &self.sections {
            s.run(&mut y);
        }
        y
    }

    /// Zero-phase ("phaseless") filtering: the filter run forward, then backward over the
    /// result (the forward-backward scheme of MATLAB's and SciPy's `filtfilt`). The
    /// magnitude response is squared (twice the poles, -6 dB at the cut-off) and the phase is
    /// zero. Each end is extended by an odd reflection about the end sample (one period of
    /// the cut-off long, at most the signal's length minus one), then held constant until
    /// the slowest pole has decayed by `e^-25`, and each pass starts from its steady state:
    /// both passes then start at rest, so the result is the zero-phase filtering of the
    /// extended signal without start-up transients (a symmetric signal stays symmetric), and
    /// a signal that is flat or straight at its ends shows no edge effect.
    pub fn filtfilt(&self, x: &[f64]) -> Vec<f64> {
        let n = x.len();
        if n < 2 {
            return x.to_vec();
        }
        let reflect = ((self.sample_rate_hz / self.cutoff_hz).ceil() as usize).min(n - 1);
        // Slowest decay rate of the prototype's poles: zeta_min * w_c, zeta_min =
        // sin(pi / (2 n)).
        let decay_per_s = (PI / (2 * self.order) as f64).sin() * 2.0 * PI * self.cutoff_hz;
        let hold = (25.0 / decay_per_s * self.sample_rate_hz).ceil() as usize;
        let (first, last) = (x[0], x[n - 1]);
        let head = 2.0 * first - x[reflect];
        let tail = 2.0 * last - x[n - 1 - reflect];
        let pad = reflect + hold;
        let mut padded = Vec::with_capacity(n + 2 * pad);
        padded.extend(std::iter::repeat_n(head, hold));
        padded.extend((1..=reflect).rev().map(|i| 2.0 * first - x[i]));
        padded.extend_from_slice(x);
        padded.extend((1..=reflect).map(|i| 2.0 * last - x[n - 1 - i]));
        padded.extend(std::iter::repeat_n(tail, hold));
        let mut y = self.filter(&padded);
        y.reverse();
        let mut y = self.filter(&y);
        y.reverse();
        y[pad..pad + n].to_vec()
    }
}

/// The mean sample rate of sample times `t`, Hz (`None` for fewer than two samples or a
/// span that is not positive).
pub fn sample_rate_hz(t: &[f64]) -> Option<f64> {
    let n = t.len();
    if n < 2 {
        return None;
    }
    let span = t[n - 1] - t[0];
    (span > 0.0).then(|| (n - 1) as f64 / span)
}

/// `Butterworth::low_pass(order, cutoff_hz, rate).filtfilt(x)` with the sample rate read from
/// `t`; the signal unchanged when there are too few samples, or when the cut-off is not
/// below the Nyquist frequency (nothing to remove).
pub fn zero_phase_low_pass(t: &[f64], x: &[f64], order: usize, cutoff_hz: f64) -> Vec<f64> {
    match sample_rate_hz(t) {
        Some(rate) if cutoff_hz < 0.5 * rate => {
            Butterworth::low_pass(order, cutoff_hz, rate).filtfilt(x)
        }
        _ => x.to_vec(),
    }
}

/// The Fourier transform of samples `x` at times `t` evaluated at one frequency,
/// `X(f) = sum_k x_k exp(-j 2 pi f t_k) dt_k` (a direct sum with trapezoid weights `dt_k`:
/// half the span to the neighbouring samples), returned as (real, imaginary). For a signal that
/// is zero outside the samples this approximates the continuous transform at any `f`, so
/// ratios of two such transforms give a frequency response without binning or windowing.
pub fn fourier_at(t: &[f64], x: &[f64], f_hz: f64) -> (f64, f64) {
    let n = t.len().min(x.len());
    if n == 0 {
        return (0.0, 0.0);
    }
    let w = 2.0 * PI * f_hz;
    let (mut re, mut im) = (0.0, 0.0);
    for k in 0..n {
        let dt = match (k.checked_sub(1), t.get(k + 1)) {
            (Some(p), Some(&next)) => 0.5 * (next - t[p]),
            (None, Some(&next)) => 0.5 * (next - t[k]),
            (Some(p), None) => 0.5 * (t[k] - t[p]),
            (None, None) => 1.0,
        };
        let (s, c) = (w * t[k]).sin_cos();
        re += x[k] * c * dt;
        im -= x[k] * s * dt;
    }
    (re, im)
}

/// Running integral of `x` over `t` by the trapezoid rule, starting at 0 at the first
/// sample.
pub fn cumulative_trapezoid(t: &[f64], x: &[f64]) -> Vec<f64> {
    let n = t.len().min(x.len());
    let mut out = Vec::with_capacity(n);
    let mut sum = 0.0;
    for k in 0..n {
        if k > 0 {
            sum += 0.5 * (x[k] + x[k - 1]) * (t[k] - t[k - 1]);
        }
        out.push(sum);
    }
    out
}

/// Least-squares line `y = slope x + intercept` through points, as (slope, intercept);
/// `None` for fewer than two points or when all x are equal.
pub fn linear_fit(x: &[f64], y: &[f64]) -> Option<(f64, f64)> {
    let n = x.len().min(y.len());
    if n < 2 {
        return None;
    }
    let mx = x[..n].iter().sum::<f64>() / n as f64;
    let my = y[..n].iter().sum::<f64>() / n as f64;
    let (mut sxx, mut sxy) = (0.0, 0.0);
    for k in 0..n {
        sxx += (x[k] - mx) * (x[k] - mx);
        sxy += (x[k] - mx) * (y[k] - my);
    }
    (sxx > 0.0).then(|| {
        let slope = sxy / sxx;
        (slope, my - slope * mx)
    })
}

/// Mean of the samples of `x` whose times lie in `[from_s, to_s]` (NaN when there is none).
pub fn mean_between(t: &[f64], x: &[f64], from_s: f64, to_s: f64) -> f64 {
    let (sum, count) = t
        .iter()
        .zip(x)
        .filter(|(ti, _)| **ti >= from_s && **ti <= to_s)
        .fold((0.0, 0usize), |(s, c), (_, v)| (s + v, c + 1));
    if count == 0 {
        f64::NAN
    } else {
        sum / count as f64
    }
}

/// The first local maximum of `x` at or after index `from` whose value is above `floor`,
/// refined by the vertex of the parabola through it and its two neighbours, as
/// (time, value); when the signal only rises until its end, its last sample.
pub fn first_local_max(t: &[f64], x: &[f64], from: usize, floor: f64) -> Option<(f64, f64)> {
    let n = t.len().min(x.len());
    if from >= n {
        return None;
    }
    for i in from.max(1)..n.saturating_sub(1) {
        if x[i] > floor && x[i] >= x[i - 1] && x[i] > x[i + 1] {
            return Some(parabolic_vertex(
                (t[i - 1], x[i - 1]),
                (t[i], x[i]),
                (t[i + 1], x[i + 1]),
            ));
        }
    }
    (x[n - 1] > floor).then(|| (t[n - 1], x[n - 1]))
}

/// Vertex of the parabola through three points (the middle one when they are collinear).
fn parabolic_vertex(p0: (f64, f64), p1: (f64, f64), p2: (f64, f64)) -> (f64, f64) {
    let (t0, t1, t2) = (p0.0, p1.0, p2.0);
    let (y0, y1, y2) = (p0.1, p1.1, p2.1);
    let d01 = (y1 - y0) / (t1 - t0);
    let d12 = (y2 - y1) / (t2 - t1);
    let curvature = (d12 - d01) / (t2 - t0);
    if curvature == 0.0 || !curvature.is_finite() {
        return p1;
    }
    // y = y1 + d (t - t1) + c (t - t1)^2 with d the slope at t1 of the parabola.
    let d = d01 + curvature * (t1 - t0);
    let dt = -d / (2.0 * curvature);
    // Stay between the neighbours (it always does for a true local maximum).
    let dt = dt.clamp(t0 - t1, t2 - t1);
    (t1 + dt, y1 + d * dt + curvature * dt * dt)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn parabola_vertex_is_exact_for_a_parabola() {
        let f = |t: f64| 2.0 - 3.0 * (t - 0.37).powi(2);
        let (t, y) = parabolic_vertex((0.3, f(0.3)), (0.35, f(0.35)), (0.4, f(0.4)));
        assert!((t - 0.37).abs() < 1e-12 && (y - 2.0).abs() < 1e-12);
    }

    #[test]
    fn line_fit_and_integration() {
        let x = [0.0, 1.0, 2.0, 3.0];
        let y = [1.0, 3.0, 5.0, 7.0];
        assert_eq!(linear_fit(&x, &y), Some((2.0, 1.0)));
        assert_eq!(cumulative_trapezoid(&x, &y), vec![0.0, 2.0, 6.0, 12.0]);
        assert_eq!(mean_between(&x, &y, 0.5, 3.0), 5.0);
    }
}
