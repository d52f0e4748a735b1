//! The MPC's integrated steering (`steer = true`): on ISO 14512 split-mu braking, side by
//! side with braking alone, the steering addition at the road wheels stays within its
//! limits (3 deg, 40 deg/s) in the plant's own trace, every QP is solved, and it steers
//! against the brake's yaw moment (to the right, the low-friction side, when the car yaws
//! to the left); it holds the heading better than braking alone (at the stop and 2 s after
//! the brakes come on) and lowers the peak yaw rate, within 5 % of braking alone's stopping
//! distance; braking alone (with the heading hold) stops with at most 5 deg of heading
//! change.

mod common;

use common::{maneuver, metric, statistic, vehicle};
use yawlab_maneuvers::ManeuverOptions;
use yawlab_sim::RunSettings;

#[test]
fn the_steering_addition_keeps_its_limits_and_steers_against_the_yaw() {
    for car in ["seed_car", "sedan", "ev_awd"] {
        let v = vehicle(car);
        let m = maneuver("split_mu_braking", &v, ManeuverOptions::default());
        let run = |config: &str| {
            let table: toml::Table = config.parse().unwrap();
            let mut c = yawlab_controllers::build("mpc", &v, &table).unwrap();
            yawlab_sim::run(&v, &*m, &mut *c, &RunSettings::default())
        };
        let braking = run("");
        let steering = run("steer = true");
        for (label, r) in [("braking", &braking), ("steering", &steering)] {
            eprintln!(
                "{car} mpc {label}: heading at stop {:.1} deg, 2 s after brake start {:.1} deg, \
                 yaw-rate peak {:.1} deg/s, stopping distance {:.1} m, peak steering {:.2} deg",
                metric(&r.report, "heading change at stop"),
                metric(&r.report, "heading change 2 s after brake start"),
                metric(&r.report, "yaw-rate peak"),
                metric(&r.report, "stopping distance"),
                statistic(r, "peak |steering addition|"),
            );
            assert_eq!(
                statistic(r, "QP solved"),
                statistic(r, "QP solves"),
                "{car} {label}"
            );
        }
        // What the README's table claims: with the heading hold the MPC stops every car with
        // at most 5 deg of heading change (measured 3.2-4.2); the steering holds the heading
        // better (measured at the stop 1.6-2.2 deg against 3.2-4.2, 2 s after the brakes
        // come on 3.2-3.8 against 4.4-4.6) and lowers the peak yaw rate (measured by 12-16 %)
        // within 5 % of braking alone's stopping distance (measured +0.7 to +3.5 %).
        let heading = |r: &yawlab_sim::RunResult| metric(&r.report, "heading change at stop");
        let heading_2s =
            |r: &yawlab_sim::RunResult| metric(&r.report, "heading change 2 s after brake start");
        let peak = |r: &yawlab_sim::RunResult| metric(&r.report, "yaw-rate peak").abs();
        let stop = |r: &yawlab_sim::RunResult| metric(&r.report, "stopping distance");
        assert!(
            heading(&braking).abs() < 5.0,
            "{car}: {}",
            heading(&braking)
        );
        assert!(
            heading(&steering).abs() < 0.8 * heading(&braking).abs(),
            "{car}: {} vs {}",
            heading(&steering),
            heading(&braking)
        );
        assert!(
            heading_2s(&steering).abs() < 0.9 * heading_2s(&braking).abs(),
            "{car}: {} vs {}",
            heading_2s(&steering),
            heading_2s(&braking)
        );
        assert!(peak(&steering) < peak(&braking), "{car}");
        assert!(
            (stop(&steering) / stop(&braking) - 1.0).abs() < 0.05,
            "{car}: {} vs {}",
            stop(&steering),
            stop(&braking)
        );
        // Braking alone never steers.
        let none = braking.trace.channel("steer_addition_rad");
        assert!(none.iter().all(|d| *d == 0.0), "{car}");
        // Within +-3 deg, and at most 40 deg/s between control steps (10 ms).
        let d = steering.trace.channel("steer_addition_rad");
        let t = steering.trace.channel("time_s");
        let max = 3f64.to_radians();
        assert!(d.iter().all(|x| x.abs() <= max + 1e-12), "{car}");
        let mut last = (0.0, 0.0);
        for (x, time) in d.iter().zip(t) {
            if *x != last.1 {
                let dt = (time - last.0).max(0.01);
                assert!(
                    (x - last.1).abs() <= 40f64.to_radians() * dt + 1e-9,
                    "{car}: {} deg in {dt} s",
                    (x - last.1).to_degrees()
                );
                last = (*time, *x);
            }
        }
        let peak = d.iter().fold(0.0f64, |m, x| m.max(x.abs()));
        assert!(peak > 0.1f64.to_radians(), "{car}: it steers ({peak} rad)");
        // Against the yaw: the car yaws toward the high-friction side (left, r > 0), the
        // steering goes right (negative) while it does.
        let r = steering.trace.channel("yaw_rate_radps");
        let against: f64 = d
            .iter()
            .zip(r)
            .filter(|(_, r)| **r > 0.05)
            .map(|(d, _)| *d)
            .sum();
        assert!(against < 0.0, "{car}: {against}");
    }
}
