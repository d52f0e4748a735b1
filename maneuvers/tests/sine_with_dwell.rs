//! FMVSS 126 sine with dwell: the data processing and the criteria, checked by hand.
//!
//! Invariants:
//! - the Butterworth low-pass has unity gain at DC, -3 dB at its cut-off run once and
//!   -6 dB run forward and backward, and the forward-backward run is phaseless: a symmetric
//!   pulse stays symmetric about its centre (1e-12) with its peak there;
//! - on a synthetic trace whose yaw rate and lateral acceleration are known in closed form
//!   (Gaussian bumps far inside the filters' pass band, a 0.7 Hz sine), the yaw-rate ratios
//!   equal the closed-form ratios at COS + 1.00 s and COS + 1.75 s within 1e-6, and the
//!   lateral displacement the closed-form double integral within 1e-5 m (COS from the
//!   filtered steering by this file's own code);
//! - on a plant run, straightforward code of this file (filter with the tested Butterworth,
//!   its own search for BOS, reversal, COS and the first peak, its own integration) gives
//!   the same ratios and displacement within 1e-6;
//! - the amplitude plan follows FMVSS 126 S7.6, and a short series (calibration plus two
//!   amplitudes) runs to both sides with mirror-equal results.

use std::f64::consts::PI;

use yawlab_maneuvers::filters::Butterworth;
use yawlab_maneuvers::sine_with_dwell::{SeriesPlan, SineWithDwell};
use yawlab_maneuvers::ManeuverOptions;
use yawlab_sim::{
    run, ActuatorCommand, Ending, Maneuver, Passive, RunSettings, SampleExtras, Trace,
};
use yawlab_vehicle::{load_vehicle, VehicleInput, VehicleOutputs};

/// Amplitude of a filtered sine in the middle of a long record.
fn sine_gain(filter: impl Fn(&[f64]) -> Vec<f64>, f_hz: f64, rate_hz: f64) -> f64 {
    let n = (40.0 * rate_hz) as usize;
    let x: Vec<f64> = (0..n)
        .map(|k| (2.0 * PI * f_hz * k as f64 / rate_hz).sin())
        .collect();
    let y = filter(&x);
    y[n / 4..3 * n / 4]
        .iter()
        .fold(0.0, |m: f64, v| m.max(v.abs()))
}

#[test]
fn butterworth_gain_and_phase() {
    let rate = 1000.0;
    for order in [2, 5, 6] {
        let f = Butterworth::low_pass(order, 6.0, rate);
        // DC: a constant passes unchanged, and the impulse response sums to 1.
        let y = f.filtfilt(&[2.5; 500]);
        assert!(
            y.iter().all(|v| (v - 2.5).abs() < 1e-9),
            "order {order}: DC"
        );
        // (The impulse after one zero sample: `filter` starts at the first sample's steady
        // state.)
        let mut impulse = vec![0.0; 4000];
        impulse[1] = 1.0;
        let sum: f64 = f.filter(&impulse).iter().sum();
        assert!((sum - 1.0).abs() < 1e-9, "order {order}: DC gain {sum}");
        // -3 dB once, -6 dB forward and backward, at the cut-off.
        let once = sine_gain(|x| f.filter(x), 6.0, rate);
        let twice = sine_gain(|x| f.filtfilt(x), 6.0, rate);
        assert!(
            (once - 0.5_f64.sqrt()).abs() < 2e-3,
            "order {order}: {once}"
        );
        assert!((twice - 0.5).abs() < 2e-3, "order {order}: {twice}");
        // Everywhere the bilinear Butterworth's |H|^2 = 1 / (1 + (tan(pi f / fs) /
        // tan(pi fc / fs))^(2 n)), once squared again by the backward pass.
        for f_hz in [1.0, 3.0, 9.0, 24.0] {
            let x = ((PI * f_hz / rate).tan() / (PI * 6.0 / rate).tan()).powi(2 * order as i32);
            let expected = 1.0 / (1.0 + x);
            let measured = sine_gain(|s| f.filtfilt(s), f_hz, rate);
            assert!(
                (measured - expected).abs() < 2e-3,
                "order {order} at {f_hz} Hz: {measured} vs {expected}"
            );
        }
    }
    // Phaseless: a symmetric pulse stays symmetric, its peak where it was.
    let f = Butterworth::low_pass(6, 6.0, rate);
    let n = 2001;
    let pulse: Vec<f64> = (0..n)
        .map(|k| {
            let t = (k as f64 - 1000.0) / rate;
            if t.abs() <= 0.1 {
                1.0 - t.abs() / 0.1
            } else {
                0.0
            }
        })
        .collect();
    let y = f.filtfilt(&pulse);
    let peak = y.iter().cloned().fold(f64::MIN, f64::max);
    for k in 0..n {
        assert!(
            (y[k] - y[n - 1 - k]).abs() < 1e-12 * peak,
            "asymmetric at {k}"
        );
    }
    let at = y.iter().position(|v| *v == peak).unwrap();
    assert!((at as i64 - 1000).abs() <= 1, "peak moved to {at}");
    // The causal pass alone delays it.
    let causal = f.filter(&pulse);
    let late = causal
        .iter()
        .enumerate()
        .fold(
            (0, f64::MIN),
            |b, (i, v)| if *v > b.1 { (i, *v) } else { b },
        )
        .0;
    assert!(late > 1020, "causal peak at {late}");
}

/// This file's own processing of a trace: the tested Butterworth, zeroing over the 0.5 s
/// of samples before the first one past 0.1 deg of steer, signs by the first steer. Returns (t, steer, yaw, ay).
fn hand_process(trace: &Trace) -> (Vec<f64>, Vec<f64>, Vec<f64>, Vec<f64>) {
    let t = trace.time().to_vec();
    let rate = (t.len() - 1) as f64 / (t[t.len() - 1] - t[0]);
    let raw = trace.channel("steering_wheel_angle_rad");
    let mut start = 0;
    while raw[start].abs() <= 0.1_f64.to_radians() {
        start += 1;
    }
    let sign = raw[start].signum();
    let prepare = |name: &str, cutoff: f64| -> Vec<f64> {
        let y = Butterworth::low_pass(6, cutoff, rate).filtfilt(trace.channel(name));
        let window = (0.5 * rate).round() as usize;
        let first = start.saturating_sub(window);
        let offset = y[first..start].iter().sum::<f64>() / (start - first).max(1) as f64;
        y.iter().map(|v| sign * (v - offset)).collect()
    };
    (
        t.clone(),
        prepare("steering_wheel_angle_rad", 10.0),
        prepare("yaw_rate_radps", 6.0),
        prepare("ay_mps2", 6.0),
    )
}

fn lerp(t: &[f64], x: &[f64], at: f64) -> f64 {
    let mut i = 0;
    while t[i + 1] < at {
        i += 1;
    }
    x[i] + (x[i + 1] - x[i]) * (at - t[i]) / (t[i + 1] - t[i])
}

/// BOS, reversal index and COS by this file's own search.
fn hand_events(t: &[f64], steer: &[f64]) -> (f64, usize, f64) {
    let five = 5.0_f64.to_radians();
    let mut i = 1;
    while steer[i] < five {
        i += 1;
    }
    let bos = t[i - 1] + (five - steer[i - 1]) / (steer[i] - steer[i - 1]) * (t[i] - t[i - 1]);
    while steer[i] > 0.0 {
        i += 1;
    }
    let reversal = i;
    let mut lowest = i;
    for k in i..steer.len() {
        if steer[k] < steer[lowest] {
            lowest = k;
        }
    }
    let mut k = lowest;
    while steer[k] < 0.0 {
        k += 1;
    }
    let cos = t[k - 1] - steer[k - 1] / (steer[k] - steer[k - 1]) * (t[k] - t[k - 1]);
    (bos, reversal, cos)
}

fn push(trace: &mut Trace, t: f64, steer: f64, yaw: f64, ay: f64, y: f64) {
    let outputs = VehicleOutputs {
        time_s: t,
        vx_mps: 22.2,
        y_m: y,
        yaw_rate_radps: yaw,
        ay_mps2: ay,
        ..VehicleOutputs::default()
    };
    let input = VehicleInput {
        steering_wheel_angle_rad: steer,
        ..VehicleInput::default()
    };
    trace.push(
        &outputs,
        &input,
        &ActuatorCommand::default(),
        &SampleExtras::default(),
    );
}

#[test]
fn criteria_on_a_closed_form_trace() {
    let vehicle = load_vehicle("sedan").unwrap();
    let mut swd = SineWithDwell::new(&ManeuverOptions::default());
    swd.a_rad = Some(20.0_f64.to_radians());
    let amplitude = 120.0_f64.to_radians();
    let g = |t: f64, c: f64, w: f64| (-((t - c) / w).powi(2)).exp();
    let dg = |t: f64, c: f64, w: f64| -2.0 * (t - c) / (w * w) * g(t, c, w);
    // Yaw rate: left lobe, right lobe, slow right tail (rad/s).
    let yaw = |t: f64| 0.3 * g(t, 1.55, 0.35) - 0.5 * g(t, 2.45, 0.4) - 0.12 * g(t, 3.3, 1.2);
    let yaw_dot =
        |t: f64| 0.3 * dg(t, 1.55, 0.35) - 0.5 * dg(t, 2.45, 0.4) - 0.12 * dg(t, 3.3, 1.2);
    let w = 2.0 * PI * 0.7;
    let ay = |t: f64| 6.0 * (w * (t - 1.0)).sin();
    let dt = 1e-3;
    let mut trace = Trace::new();
    for k in 0..=6000 {
        let t = k as f64 * dt;
        push(
            &mut trace,
            t,
            amplitude * swd.profile(t - swd.steer_start_s),
            yaw(t),
            ay(t),
            0.0,
        );
    }
    let c = swd.criteria(&vehicle, &trace, Ending::Completed).unwrap();
    let (t, steer, _, _) = hand_process(&trace);
    let (bos, _, cos) = hand_events(&t, &steer);
    assert!((c.bos_s - bos).abs() < 1e-9 && (c.cos_s - cos).abs() < 1e-9);
    // Offsets: the closed-form signals' means over the 0.5 s before the steer starts
    // (the first sample past 0.1 deg, at 1.001 s).
    let window: Vec<f64> = (501..=1000).map(|k| k as f64 * dt).collect();
    let yaw0 = window.iter().map(|t| yaw(*t)).sum::<f64>() / window.len() as f64;
    let ay0 = window.iter().map(|t| ay(*t)).sum::<f64>() / window.len() as f64;
    // First peak of the reversed yaw rate: the zero of its derivative near 2.45 s.
    let (mut lo, mut hi) = (2.0, 2.9);
    for _ in 0..100 {
        let mid = 0.5 * (lo + hi);
        if -yaw_dot(mid) > 0.0 {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    let peak = -(yaw(lo) - yaw0);
    let ratio = |after: f64| -(yaw(cos + after) - yaw0) / peak;
    assert!(
        (c.first_peak_s - lo).abs() < 1e-4,
        "{} vs {lo}",
        c.first_peak_s
    );
    assert!(
        (c.ratio_1_00 - ratio(1.0)).abs() < 1e-6,
        "{} vs {}",
        c.ratio_1_00,
        ratio(1.0)
    );
    assert!(
        (c.ratio_1_75 - ratio(1.75)).abs() < 1e-6,
        "{} vs {}",
        c.ratio_1_75,
        ratio(1.75)
    );
    // Double integral of 6 sin(w (t - 1)) - ay0 from BOS over 1.07 s.
    let (b, span) = (bos, 1.07);
    let phase = |t: f64| w * (t - 1.0);
    let displacement = -6.0 / w
        * ((phase(b + span).sin() - phase(b).sin()) / w - span * phase(b).cos())
        - 0.5 * ay0 * span * span;
    assert!(
        (c.lateral_displacement_m - displacement).abs() < 1e-5,
        "{} vs {displacement}",
        c.lateral_displacement_m
    );
    assert!(c.responsiveness_applies && c.displacement_limit_m == 1.83);
}

#[test]
fn criteria_on_a_plant_run_match_a_hand_check() {
    let vehicle = load_vehicle("sedan").unwrap();
    let swd = SineWithDwell::new(&ManeuverOptions::default());
    let settings = RunSettings {
        dt_s: 2e-3,
        ..RunSettings::default()
    };
    let result = run(&vehicle, &swd, &mut Passive, &settings);
    assert_eq!(result.ending, Ending::Completed);
    let c = swd
        .criteria(&vehicle, &result.trace, result.ending)
        .unwrap();
    let (t, steer, yaw, ay) = hand_process(&result.trace);
    let (bos, reversal, cos) = hand_events(&t, &steer);
    // First local peak of the reversed yaw rate after the reversal, refined by a parabola.
    let mut i = reversal;
    while !(-yaw[i] > 0.0 && -yaw[i] >= -yaw[i - 1] && -yaw[i] > -yaw[i + 1]) {
        i += 1;
    }
    let (y0, y1, y2) = (-yaw[i - 1], -yaw[i], -yaw[i + 1]);
    let h = t[i + 1] - t[i];
    let offset = 0.5 * h * (y0 - y2) / (y0 - 2.0 * y1 + y2);
    let peak = y1 - 0.25 * (y0 - y2) * offset / h;
    let ratio = |after: f64| -lerp(&t, &yaw, cos + after) / peak;
    assert!((c.ratio_1_00 - ratio(1.0)).abs() < 1e-6);
    assert!((c.ratio_1_75 - ratio(1.75)).abs() < 1e-6);
    // Displacement: trapezoids from BOS (interpolated) to BOS + 1.07 s (interpolated).
    let end = bos + 1.07;
    let mut ts = vec![bos];
    let mut xs = vec![lerp(&t, &ay, bos)];
    for k in 0..t.len() {
        if t[k] > bos && t[k] < end {
            ts.push(t[k]);
            xs.push(ay[k]);
        }
    }
    ts.push(end);
    xs.push(lerp(&t, &ay, end));
    let (mut v, mut y) = (0.0, 0.0);
    for k in 1..ts.len() {
        let h = ts[k] - ts[k - 1];
        let v_next = v + 0.5 * (xs[k] + xs[k - 1]) * h;
        y += 0.5 * (v + v_next) * h;
        v = v_next;
    }
    assert!((c.lateral_displacement_m - y).abs() < 1e-6);
    // The world-frame displacement agrees with the standard's integral within a few %
    // (the integral is of the body-frame a_y, which turns with the car).
    let world = c.world_lateral_displacement_m;
    assert!(
        (world - y).abs() < 0.05 * y,
        "world {world} vs integral {y}"
    );
    // 6.5 A of the single-track A: responsiveness applies and passes.
    assert_eq!(c.responsive(), Some(true));
    assert_eq!(result.report.passed(), Some(true));
}

#[test]
fn amplitude_plan_follows_s7_6() {
    let plan = SeriesPlan::default();
    let deg = |v: &[f64]| v.iter().map(|a| a.to_degrees()).collect::<Vec<_>>();
    // A = 20 deg: 6.5 A = 130 deg < 270 deg, so the steps go on to 270 deg.
    let a = deg(&plan.amplitudes_rad(20.0_f64.to_radians()));
    assert!((a[0] - 30.0).abs() < 1e-9 && (a[1] - 40.0).abs() < 1e-9);
    assert!((a[a.len() - 1] - 270.0).abs() < 1e-9 && (a[a.len() - 2] - 260.0).abs() < 1e-9);
    assert_eq!(a.len(), 25);
    // A = 44 deg: 6.5 A = 286 deg is the final amplitude.
    let a = deg(&plan.amplitudes_rad(44.0_f64.to_radians()));
    assert!((a[a.len() - 1] - 286.0).abs() < 1e-9 && (a[a.len() - 2] - 264.0).abs() < 1e-9);
    // A = 50 deg: 6.5 A = 325 deg > 300 deg, so the series ends at 300 deg.
    let a = deg(&plan.amplitudes_rad(50.0_f64.to_radians()));
    assert!((a[a.len() - 1] - 300.0).abs() < 1e-9 && (a[a.len() - 2] - 300.0 + 25.0).abs() < 1e-9);
    assert!(a.iter().all(|v| *v <= 300.0 + 1e-9));
}

#[test]
fn short_series_runs_both_sides() {
    let vehicle = load_vehicle("sedan").unwrap();
    let mut swd = SineWithDwell::new(&ManeuverOptions::default());
    swd.plan.final_factor = 2.0;
    swd.plan.final_min_rad = 0.0;
    let settings = RunSettings {
        dt_s: 2e-3,
        ..RunSettings::default()
    };
    let series = swd.run_series(&vehicle, &mut Passive, &settings);
    let a = series
        .calibration
        .a_rad
        .expect("the calibration reaches 0.4 g");
    // The plant needs more steer than its single-track model (it understeers more), but
    // the same order.
    let estimate = swd.a_for(&vehicle);
    assert!(
        a > estimate && a < 1.5 * estimate,
        "A {a} vs estimate {estimate}"
    );
    let (left, right) = (&series.calibration.sides[0], &series.calibration.sides[1]);
    assert!((left.1.unwrap() - right.1.unwrap()).abs() < 1e-9);
    assert_eq!(series.runs.len(), 4);
    for pair in series.runs.chunks(2) {
        let (l, r) = (pair[0].criteria.unwrap(), pair[1].criteria.unwrap());
        assert_eq!((pair[0].side, pair[1].side), (1.0, -1.0));
        assert_eq!((l.direction, r.direction), (1.0, -1.0));
        for (x, y) in [
            (l.ratio_1_00, r.ratio_1_00),
            (l.ratio_1_75, r.ratio_1_75),
            (l.lateral_displacement_m, r.lateral_displacement_m),
            (l.first_peak_radps, r.first_peak_radps),
        ] {
            assert!((x - y).abs() < 1e-9, "left {x} right {y}");
        }
    }
    // 1.5 A and 2 A: stable, no responsiveness check (below 5 A).
    assert_eq!(series.report.passed(), Some(true));
    assert!(series
        .runs
        .iter()
        .all(|r| !r.criteria.unwrap().responsiveness_applies));
    assert!((series.runs[2].factor - 2.0).abs() < 1e-12);
}

/// A run that ends before COS + 1.75 s (here cut 1.2 s after COS, as a spin would) has no
/// ratio there: its report leaves that metric out (no NaN anywhere) and fails.
#[test]
fn a_run_that_ends_early_reports_no_nan_and_fails() {
    let vehicle = load_vehicle("seed_car").unwrap();
    let mut m = SineWithDwell::new(&ManeuverOptions::default());
    m.amplitude_factor = 6.5;
    // COS at about 2.94 s (BOS about 1.0 s, then 1 / 0.7 Hz and the 0.5 s dwell).
    let settings = RunSettings {
        duration_s: Some(4.15),
        ..RunSettings::default()
    };
    let result = run(&vehicle, &m, &mut Passive, &settings);
    let report = m.evaluate(&vehicle, &result.trace, Ending::Spun);
    assert!(
        report.metrics.iter().all(|x| x.value.is_finite()),
        "{:?}",
        report.metrics
    );
    let names: Vec<&str> = report.metrics.iter().map(|x| x.name.as_str()).collect();
    assert!(
        names.contains(&"yaw-rate ratio 1.00 s after COS"),
        "{names:?}"
    );
    assert!(
        !names.contains(&"yaw-rate ratio 1.75 s after COS"),
        "{names:?}"
    );
    assert_eq!(report.passed(), Some(false));
}
