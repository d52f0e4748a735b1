//! The sideslip estimator with production sensors (noise, bias, quantisation; no sideslip
//! sensor), on the runs where a controller needs it: the error of the estimate the
//! controller used against the plant's true sideslip, beside the error of assuming no
//! sideslip at all, on the FMVSS 126 sine with dwell (6.5 A, the single trace run) and the
//! ISO 3888-1 lane change at 80 km/h, with each controller. The estimate must be much better
//! than assuming no sideslip (RMS error below 0.6 of the true sideslip's RMS, and below
//! 1 deg) with a peak error below 3 deg; the test prints the figures.

mod common;

use common::{maneuver, run, vehicle, ACTIVE};
use yawlab_maneuvers::ManeuverOptions;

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
        for (name, options) in [
            ("sine_with_dwell", ManeuverOptions::default()),
            ("lane_change", ManeuverOptions::default()),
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
