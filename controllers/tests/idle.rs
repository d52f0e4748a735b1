//! A stability controller stays out of the way when the car is fine: on a dry road at
//! moderate speed (ISO 3888-1 lane change at 60 km/h, ISO 4138 constant radius at 4 m/s^2)
//! each controller's mean |yaw moment| and the brake energy it adds stay small, and the
//! car's path is what it is without the controller. Side by side with the same car and
//! maneuver passive.

mod common;

use common::{brake_energy_j, integral, maneuver, peak_abs, run, vehicle, ACTIVE};
use yawlab_maneuvers::ManeuverOptions;

/// `from_s`: the window starts there (the constant-radius run starts straight with the
/// circle's steering already applied; its first seconds are a transient the controller
/// rightly acts on).
fn check(car: &str, name: &str, options: ManeuverOptions, from_s: f64) {
    let v = vehicle(car);
    let m = maneuver(name, &v, options);
    let passive = run(&v, &*m, "none");
    let passive_energy = brake_energy_j(&passive, from_s);
    let kinetic = 0.5 * v.params().mass.mass_kg * m.start().speed_mps.powi(2);
    for c in ACTIVE {
        let r = run(&v, &*m, c);
        let applied = r.trace.channel("yaw_moment_applied_nm");
        let span = r.simulated_s - from_s;
        let moment = integral(&r, from_s, |k| applied[k].abs()) / span;
        let added = brake_energy_j(&r, from_s) - passive_energy;
        let peak_decel = peak_abs(&r, "deceleration_request_mps2");
        let t = r.trace.time();
        let ydiff = r
            .trace
            .channel("y_m")
            .iter()
            .zip(passive.trace.channel("y_m"))
            .zip(t)
            .filter(|(_, t)| **t >= from_s)
            .map(|((a, b), _)| (a - b).abs())
            .fold(0.0, f64::max);
        eprintln!(
            "{car} {name} {c}: mean |M_z| {moment:.1} N*m, added brake energy {added:.0} J \
             ({:.2} % of the kinetic energy), peak deceleration request {peak_decel:.2} m/s^2, \
             path differs by up to {ydiff:.3} m (passive brake energy {passive_energy:.0} J)",
            100.0 * added / kinetic
        );
        assert!(moment < 150.0, "{car} {name} {c}: mean |M_z| {moment}");
        assert!(
            added < 0.01 * kinetic,
            "{car} {name} {c}: brake energy {added}"
        );
        assert!(ydiff < 0.15, "{car} {name} {c}: path moved by {ydiff}");
    }
}

#[test]
fn idle_in_a_lane_change_at_60_kmh() {
    for car in ["seed_car", "sedan", "ev_awd"] {
        check(
            car,
            "lane_change",
            ManeuverOptions {
                speed_kmh: Some(60.0),
                ..ManeuverOptions::default()
            },
            0.0,
        );
    }
}

#[test]
fn idle_on_the_constant_radius() {
    for car in ["seed_car", "sedan", "ev_awd"] {
        check(car, "constant_radius", ManeuverOptions::default(), 3.0);
    }
}
