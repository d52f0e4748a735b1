//! Random steering: the input is what its documentation says (seeded, in its band, at its
//! amplitude, faded in), and in the linear range the passive car's yaw rate follows the
//! single-track reference the metrics compare it with.

use nalgebra::Vector2;
use yawlab_maneuvers::random_steer::RandomSteer;
use yawlab_maneuvers::ManeuverOptions;
use yawlab_sim::{run, Ending, Maneuver, Passive, RunSettings};
use yawlab_vehicle::bicycle::SingleTrack;
use yawlab_vehicle::load_vehicle;

fn metric(report: &yawlab_sim::Report, name: &str) -> f64 {
    report
        .metrics
        .iter()
        .find(|m| m.name == name)
        .unwrap_or_else(|| panic!("no metric {name:?} in {:?}", report.metrics))
        .value
}

#[test]
fn the_input_is_seeded_faded_in_and_reaches_its_amplitude_once() {
    let m = RandomSteer::new(&ManeuverOptions::default());
    let a = 1.5;
    let input = m.clone().with_seed(7).input(a);
    assert_eq!(input, m.clone().with_seed(7).input(a));
    let other = m.clone().with_seed(8).input(a);
    assert!((0..1000).any(|k| input.angle_rad(k as f64 * 0.01) != other.angle_rad(k as f64 * 0.01)));
    assert_eq!(input.angle_rad(0.0), 0.0);
    // Largest magnitude on a 0.1 ms grid: the amplitude (found on a 2 ms grid, which a sum of
    // sines below 1.2 Hz cannot overshoot by more than (2 pi 1.2 Hz * 1 ms)^2 / 2 of the sum).
    let peak = (0..=100_000)
        .map(|k| input.angle_rad(k as f64 * 1e-4).abs())
        .fold(0.0, f64::max);
    assert!(
        (peak - a).abs() <= 1e-4 * a,
        "peak {peak} rad, amplitude {a} rad"
    );
    // Mirrored: negated.
    let mirrored = RandomSteer::new(&ManeuverOptions {
        mirrored: true,
        ..ManeuverOptions::default()
    })
    .with_seed(7)
    .input(a);
    for k in 0..500 {
        let t = k as f64 * 0.02;
        assert_eq!(mirrored.angle_rad(t), -input.angle_rad(t));
    }
}

/// The input's power outside its band (0.2-1.2 Hz, with the fade-in's and the window's
/// leakage) is a small part of the whole: a DFT over a long run.
#[test]
fn the_input_stays_in_its_band() {
    let mut m = RandomSteer::new(&ManeuverOptions::default()).with_seed(3);
    m.duration_s = 200.0;
    let input = m.input(1.0);
    let dt = 0.02;
    let n = (m.duration_s / dt) as usize;
    let x: Vec<f64> = (0..n).map(|k| input.angle_rad(k as f64 * dt)).collect();
    let (mut inside, mut outside) = (0.0, 0.0);
    for bin in 1..n / 2 {
        let f = bin as f64 / m.duration_s;
        if f > 5.0 {
            break;
        }
        let (mut re, mut im) = (0.0, 0.0);
        for (k, v) in x.iter().enumerate() {
            let phase = std::f64::consts::TAU * bin as f64 * k as f64 / n as f64;
            re += v * phase.cos();
            im -= v * phase.sin();
        }
        let power = re * re + im * im;
        if (0.15..=1.25).contains(&f) {
            inside += power;
        } else {
            outside += power;
        }
    }
    assert!(
        outside < 0.02 * inside,
        "outside the band: {:.4} of the power",
        outside / inside
    );
}

/// At 0.5 A (about 0.15 g at the peak) the plant's yaw rate follows the linear single-track
/// model's (Rajamani, sec. 2.3: the same mass, inertia, axle positions and the tires'
/// cornering stiffness, simulated on the trace's road-wheel angle at the held speed), and
/// the metrics' steady-state reference, which leaves out the yaw dynamics, lags less well.
#[test]
fn in_the_linear_range_the_yaw_rate_follows_the_single_track_model() {
    let vehicle = load_vehicle("seed_car").unwrap();
    let mut m = RandomSteer::new(&ManeuverOptions::default()).with_seed(1);
    m.amplitude_factor = 0.5;
    let result = run(&vehicle, &m, &mut Passive, &RunSettings::default());
    assert_eq!(result.ending, Ending::Completed);
    let report = m.evaluate(&vehicle, &result.trace, result.ending);
    assert_eq!(report.passed(), Some(true));

    let trace = &result.trace;
    let (t, delta, r) = (
        trace.time(),
        trace.channel("road_wheel_angle_rad"),
        trace.channel("yaw_rate_radps"),
    );
    let model = SingleTrack::from_vehicle(&vehicle);
    let dt = t[1] - t[0];
    let (ad, bd) = model.discrete(m.speed_mps, dt);
    let mut x = Vector2::<f64>::zeros();
    let (mut diff2, mut r2) = (0.0, 0.0);
    for k in 0..t.len() {
        diff2 += (x[1] - r[k]).powi(2);
        r2 += r[k] * r[k];
        x = ad * x + bd * Vector2::new(delta[k], 0.0);
    }
    let relative = (diff2 / r2).sqrt();
    let reference_rms = metric(&report, "yaw-rate error to the reference, RMS");
    let r_rms = (r2 / t.len() as f64).sqrt().to_degrees();
    println!(
        "0.5 A: yaw rate RMS {r_rms:.3} deg/s; RMS difference to the linear model {:.3} deg/s \
         ({:.1} %), to the steady-state reference {reference_rms:.3} deg/s",
        relative * r_rms,
        100.0 * relative
    );
    assert!(metric(&report, "peak yaw rate") > 3.0);
    assert!(
        relative < 0.06,
        "{:.1} % off the linear model",
        100.0 * relative
    );
    assert!(relative * r_rms < reference_rms);
}

#[test]
fn a_severe_input_on_a_slippery_road_spins_the_passive_car_and_fails() {
    let vehicle = load_vehicle("seed_car").unwrap();
    let options = ManeuverOptions {
        mu: Some(0.4),
        speed_kmh: Some(100.0),
        ..ManeuverOptions::default()
    };
    let spun = (0..8u64).find_map(|seed| {
        let mut m = RandomSteer::new(&options).with_seed(seed);
        m.amplitude_factor = 6.0;
        let result = run(&vehicle, &m, &mut Passive, &RunSettings::default());
        (result.ending == Ending::Spun).then(|| m.evaluate(&vehicle, &result.trace, result.ending))
    });
    let report = spun.expect("6 A at 100 km/h on mu 0.4 spins the passive car for some seed");
    assert_eq!(report.passed(), Some(false));
}
