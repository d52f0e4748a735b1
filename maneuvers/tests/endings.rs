//! A run's ending and its metrics never contradict each other: every catalogue maneuver,
//! passive, on a dry, a snowy and a split road, at its standard speed, at 5 km/h and at the
//! highest entry speed taken (`MAX_SPEED_KMH`): each simulates time, ends `completed` only
//! when its duration ran out and `finished` only before, does not pass when it spun or left
//! the course, and reports only finite values ([`yawlab_sim::RunResult::contradiction`]).

use yawlab_maneuvers::{ManeuverOptions, MAX_SPEED_KMH};
use yawlab_sim::{run, Passive, RunSettings};
use yawlab_vehicle::load_vehicle;

#[test]
fn no_run_of_the_catalogue_contradicts_itself() {
    let vehicle = load_vehicle("sedan").unwrap();
    let mut checked = 0;
    for name in yawlab_maneuvers::names() {
        for speed in [None, Some(5.0), Some(MAX_SPEED_KMH)] {
            for (mu, split) in [
                (Some(1.0), None),
                (Some(0.3), None),
                (None, Some((1.0, 0.2))),
            ] {
                let options = ManeuverOptions {
                    speed_kmh: speed,
                    mu,
                    split_mu: split,
                    body_width_m: Some(vehicle.params().geometry.body_width_m),
                    ..ManeuverOptions::default()
                };
                options.check().unwrap();
                let m = yawlab_maneuvers::build(name, &options).unwrap();
                let r = run(&vehicle, &*m, &mut Passive, &RunSettings::default());
                assert_eq!(
                    r.contradiction(),
                    None,
                    "{name} at {speed:?} km/h, mu {mu:?} / {split:?}: ended {:?} after {} s",
                    r.ending,
                    r.simulated_s
                );
                checked += 1;
            }
        }
    }
    assert!(checked >= 90, "{checked} runs");
    // Found by the bench's random sweep: the seed paper's torque split at 51 m/s on mu
    // 0.16 spins the seed car, and a spin is not a pass.
    let car = load_vehicle("seed_car").unwrap();
    let options = ManeuverOptions {
        speed_kmh: Some(51.1 * 3.6),
        mu: Some(0.16),
        ..ManeuverOptions::default()
    };
    let m = yawlab_maneuvers::build("seed_torque_split", &options).unwrap();
    let r = run(&car, &*m, &mut Passive, &RunSettings::default());
    assert_eq!(r.ending, yawlab_sim::Ending::Spun);
    assert_eq!(r.report.passed(), Some(false));
    assert_eq!(r.contradiction(), None);
    // What the check is for: a speed beyond the limit, were it let through, gave a lane
    // change "completed" after no time at all.
    let options = ManeuverOptions {
        speed_kmh: Some(1e9),
        ..ManeuverOptions::default()
    };
    assert!(options.check().unwrap_err().contains("250 km/h"));
    let m = yawlab_maneuvers::build("lane_change", &options).unwrap();
    let r = run(&vehicle, &*m, &mut Passive, &RunSettings::default());
    let said = r.contradiction().expect("a contradiction");
    assert!(
        said.contains("simulated") || said.contains("completed after"),
        "{said}"
    );
}
