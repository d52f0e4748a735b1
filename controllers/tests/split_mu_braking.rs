//! ISO 14512 straight-line braking on split friction (mu 1.0 left, 0.2 right, 100 km/h,
//! full brake pedal, steering held straight), side by side: the passive car (no ABS) locks
//! its low-side wheels and spins toward the high side; with each controller (their slip
//! limiter is the car's ABS, their yaw control releases the high side's brakes) it stops
//! with a small heading change.

mod common;

use common::{maneuver, metric, run, vehicle, ACTIVE};
use yawlab_maneuvers::ManeuverOptions;
use yawlab_sim::Ending;

#[test]
fn controllers_hold_the_car_straighter_than_the_passive_car() {
    for car in ["seed_car", "sedan", "ev_awd"] {
        let v = vehicle(car);
        let m = maneuver("split_mu_braking", &v, ManeuverOptions::default());
        let passive = run(&v, &*m, "none");
        let passive_heading = metric(&passive.report, "heading change at stop");
        eprintln!(
            "{car} none: {:?}, heading {passive_heading:.1} deg, yaw-rate peak {:.1} deg/s",
            passive.ending,
            metric(&passive.report, "yaw-rate peak")
        );
        for c in ACTIVE {
            let r = run(&v, &*m, c);
            let heading = metric(&r.report, "heading change at stop");
            let peak = metric(&r.report, "yaw-rate peak");
            // A run that left the area reports the distance braked until then.
            let distance = r
                .report
                .metrics
                .iter()
                .find(|m| m.name == "stopping distance" || m.name == "distance braked, not stopped")
                .map_or(f64::NAN, |m| m.value);
            eprintln!(
                "{car} {c}: {:?}, heading {heading:.1} deg, yaw-rate peak {peak:.1} deg/s, \
                 stopping distance {distance:.1} m",
                r.ending
            );
            // It stops, or drifts off the 7 m wide test area with its steering held (open
            // loop: nobody steers against the heading change); it never spins.
            assert_ne!(r.ending, Ending::Spun, "{car} {c}: spun");
            assert!(heading.abs() < 20.0, "{car} {c}: heading {heading}");
            assert!(
                heading.abs() < 0.35 * passive_heading.abs(),
                "{car} {c}: {heading} vs passive {passive_heading}"
            );
            // With production sensors the yaw-rate reference carries the steering sensor's
            // offset and the inertial signals come 10 ms late (ideal sensors: below 20).
            assert!(peak.abs() < 30.0, "{car} {c}: yaw-rate peak {peak}");
        }
    }
}
