//! The sideslip estimator with production sensors (noise, bias, quantisation; no sideslip
//! sensor), on the runs where a controller needs it: the error of the estimate the
//! controller used against the plant's true sideslip, beside the error of assuming no
//! sideslip at all, on the FMVSS 126 sine with dwell (6.5 A, the single trace run) and the
//! ISO 3888-1 lane change at 80 km/h (the seed car at 90, where it needs a controller),
//! with each controller. The estimate must be much better
//! than assuming no sideslip (RMS error below 0.6 of the true sideslip's RMS, and below
//! 1 deg) with a peak error below 3 deg; the test prints the figures.

mod common;

use common::{maneuver, run, vehicle, ACTIVE};
use yawlab_maneuvers::ManeuverOptions;
use yawlab_sim::RunSettings;

/// (RMS error, peak error, RMS of the true sideslip), rad, over the samples above 5 m/s.
fn errors(r: &yawlab_sim::RunResult) -> (f64, f64, f64) {
    let truth = r.trace.channel("sideslip_rad");
    let estimate = r.trace.channel("controller_sideslip_estimate_rad");
    let speed = r.trace.channel("speed_mps");
    let (mut se, mut peak, mut st, mut n) = (0.0, 0.0f64, 0.0, 0.0);
    for k in 0..truth.len() {
        if speed[k] > 5.0 {
            let e = estimate[k] - truth[k];
            se += e * e;
            st += truth[k] * truth[k];
            peak = peak.max(e.abs());
            n += 1.0;
        }
    }
    ((se / n).sqrt(), peak, (st / n).sqrt())
}

#[test]
fn the_estimate_follows_the_true_sideslip() {
    for car in ["seed_car", "sedan", "ev_awd"] {
        let v = vehicle(car);
        // The lane change where the passive car needs the controller: at 80 km/h the seed
        // car passes it on its own with 1.1 deg of sideslip (0.40 deg RMS, of the order of
        // the sensors' bias drift, 0.25 deg RMS of estimate error), at 90 km/h it slides
        // through with 49 deg and 6 cones; the sedan and the ev_awd slide at 80 km/h.
        let lane_change_kmh = if car == "seed_car" { 90.0 } else { 80.0 };
        for (name, options) in [
            ("sine_with_dwell", ManeuverOptions::default()),
            (
                "lane_change",
                ManeuverOptions {
                    speed_kmh: Some(lane_change_kmh),
                    ..ManeuverOptions::default()
                },
            ),
        ] {
            let m = maneuver(name, &v, options);
            for c in ACTIVE {
                let r = run(&v, &*m, c);
                let (rms, peak, truth) = errors(&r);
                eprintln!(
                    "{car} {name} {c}: sideslip estimate error RMS {:.2} deg, peak {:.2} deg; \
                     true sideslip RMS {:.2} deg (peak {:.2} deg)",
                    rms.to_degrees(),
                    peak.to_degrees(),
                    truth.to_degrees(),
                    common::peak_abs(&r, "sideslip_rad").to_degrees()
                );
                // Better than assuming no sideslip by a wide margin; the sensors' biases
                // (0.3 deg/s of yaw rate, 0.1 m/s^2 of a_y) drift the kinematic part by up
                // to about 0.6 deg per second of hard cornering, which bounds the peak.
                assert!(rms < 0.6 * truth, "{car} {name} {c}: {rms} vs {truth}");
                assert!(rms < 1f64.to_radians(), "{car} {name} {c}: RMS {rms}");
                assert!(peak < 3f64.to_radians(), "{car} {name} {c}: peak {peak}");
            }
        }
    }
}

/// Sideslip and friction estimates on dry, wet and snow, over five sensor seeds: the sine
/// with dwell's trace run (the single run) with the PID; the friction estimate's error is
/// taken where the car uses more than 80 % of the road's friction.
#[test]
fn estimates_on_dry_wet_and_snow_over_seeds() {
    use yawlab_sim::SensorModel;
    let v = vehicle("sedan");
    for mu in [1.0, 0.6, 0.3] {
        let m = maneuver(
            "sine_with_dwell",
            &v,
            ManeuverOptions {
                mu: Some(mu),
                ..ManeuverOptions::default()
            },
        );
        let (mut worst_rms, mut worst_mu) = (0.0f64, 0.0f64);
        for seed in 0..5 {
            let r = common::run_with(&v, &*m, "pid", SensorModel::production(seed));
            let (rms, peak, truth) = errors(&r);
            // The friction estimate where the car uses most of the road's friction.
            let est = r.trace.channel("controller_mu_estimate");
            let ax = r.trace.channel("ax_mps2");
            let ay = r.trace.channel("ay_mps2");
            let (mut se, mut n) = (0.0, 0.0);
            for k in 0..est.len() {
                let used = ax[k].hypot(ay[k]) / 9.81;
                if used > 0.8 * mu {
                    se += (est[k] - mu).powi(2);
                    n += 1.0;
                }
            }
            let mu_rms = if n > 0.0 { (se / n).sqrt() } else { 0.0 };
            eprintln!(
                "sedan mu {mu} seed {seed}: sideslip error RMS {:.2} deg, peak {:.2} deg (truth \
                 RMS {:.2} deg); friction estimate RMS error {mu_rms:.3} over {n} samples at the \
                 limit",
                rms.to_degrees(),
                peak.to_degrees(),
                truth.to_degrees()
            );
            worst_rms = worst_rms.max(rms);
            worst_mu = worst_mu.max(mu_rms);
        }
        eprintln!(
            "sedan mu {mu}: worst sideslip RMS {:.2} deg, worst friction RMS {worst_mu:.3}",
            worst_rms.to_degrees()
        );
        // Measured: sideslip 0.30 / 0.30 / 0.36 deg, friction 0.12 / 0.05 / 0.09 (dry, wet,
        // snow; worst of five seeds).
        assert!(worst_rms < 0.5f64.to_radians(), "mu {mu}: {worst_rms}");
        assert!(worst_mu < 0.15, "mu {mu}: friction RMS error {worst_mu}");
    }
}

/// A controller told a friction below the estimator's floor (0.1) keeps to it: no panic,
/// the estimate never above what it was told (found by the bench's random sweep).
#[test]
fn a_friction_told_below_the_floor_is_kept() {
    let v = vehicle("seed_car");
    let m = maneuver(
        "lane_change",
        &v,
        ManeuverOptions {
            mu: Some(0.2),
            ..ManeuverOptions::default()
        },
    );
    for name in ACTIVE {
        let table: toml::Table = "mu = 0.05".parse().unwrap();
        let mut c = yawlab_controllers::build(name, &v, &table).unwrap();
        let r = yawlab_sim::run(&v, &*m, &mut *c, &RunSettings::default());
        let mu = r.trace.channel("controller_mu_estimate");
        assert!(!mu.is_empty(), "{name}");
        assert!(mu.iter().all(|m| *m <= 0.05 + 1e-12), "{name}");
    }
}
