//! The seed paper's torque runs (its Figures 8 and 9), passive car, no steering.
//!
//! Invariants checked:
//! - equal rear drive torques: the car goes straight, the CG drifting less than 1 mm
//!   sideways over 10 s (the requirement on the plant: it is left-right symmetric);
//! - unequal rear torques: the car follows a slow curve toward the side with less torque,
//!   and the mirrored run turns the other way;
//! - the turn radius fitted to the trajectory agrees with speed / yaw rate at the end within
//!   3 % (R = V / r for a steady turn at constant sideslip);
//! - the circle fit itself recovers a known circle.

use yawlab_maneuvers::seed::{fit_circle, SeedRun};
use yawlab_maneuvers::ManeuverOptions;
use yawlab_sim::{run, Ending, Maneuver, Passive, Report, RunResult, RunSettings};
use yawlab_vehicle::load_vehicle;

fn metric(report: &Report, name: &str) -> f64 {
    report
        .metrics
        .iter()
        .find(|m| m.name.starts_with(name))
        .unwrap_or_else(|| panic!("no metric {name} in {report:?}"))
        .value
}

fn run_seed(maneuver: &SeedRun) -> RunResult {
    let car = load_vehicle("seed_car").expect("the seed car preset loads");
    run(&car, maneuver, &mut Passive, &RunSettings::default())
}

#[test]
fn equal_rear_torques_drive_straight() {
    let m = SeedRun::straight(&ManeuverOptions::default());
    assert_eq!(m.name(), "seed_straight");
    assert_eq!(m.duration_s(), 10.0);
    assert_eq!(m.torque_rear_left_nm, m.torque_rear_right_nm);
    let r = run_seed(&m);
    assert_eq!(r.ending, Ending::Completed);
    assert!((r.simulated_s - 10.0).abs() < 1e-9);
    let drift = r
        .trace
        .channel("y_m")
        .iter()
        .fold(0.0f64, |a, y| a.max(y.abs()));
    assert!(drift < 1e-3, "lateral drift {drift} m");
    assert_eq!(metric(&r.report, "peak lateral drift"), drift);
    assert_eq!(r.report.passed(), Some(true));
    // It moved off from rest and kept its heading.
    assert!(metric(&r.report, "final x") > 10.0, "{:?}", r.report);
    assert!(metric(&r.report, "heading change").abs() < 1e-3);
}

#[test]
fn unequal_rear_torques_curve_toward_the_lower_torque_side() {
    let m = SeedRun::torque_split(&ManeuverOptions::default());
    assert_eq!(m.name(), "seed_torque_split");
    assert_eq!(
        (m.torque_rear_left_nm, m.torque_rear_right_nm),
        (100.0, 150.0)
    );
    let r = run_seed(&m);
    assert_eq!(r.ending, Ending::Completed);
    // Less torque on the left: the car turns left (+y, positive heading change).
    assert!(metric(&r.report, "final y") > 0.01, "{:?}", r.report);
    assert!(metric(&r.report, "heading change") > 0.0);
    assert_eq!(metric(&r.report, "turn direction"), 1.0);
    assert_eq!(r.report.passed(), Some(true));

    // Mirrored: the torques swap and it turns right, the mirror image.
    let mirrored = SeedRun::torque_split(&ManeuverOptions {
        mirrored: true,
        ..ManeuverOptions::default()
    });
    assert_eq!(
        (mirrored.torque_rear_left_nm, mirrored.torque_rear_right_nm),
        (150.0, 100.0)
    );
    let rm = run_seed(&mirrored);
    assert_eq!(metric(&rm.report, "turn direction"), -1.0);
    assert_eq!(rm.report.passed(), Some(true));
    let (y, ym) = (r.trace.channel("y_m"), rm.trace.channel("y_m"));
    let worst = y
        .iter()
        .zip(ym)
        .map(|(a, b)| (a + b).abs())
        .fold(0.0, f64::max);
    assert!(worst < 1e-9, "mirror differs by {worst} m");

    // A turn to the wrong side fails the check.
    let mut wrong = m.clone();
    std::mem::swap(
        &mut wrong.torque_rear_left_nm,
        &mut wrong.torque_rear_right_nm,
    );
    let report = wrong.evaluate(
        &load_vehicle("seed_car").unwrap(),
        &r.trace,
        Ending::Completed,
    );
    assert_eq!(report.passed(), Some(false));
}

#[test]
fn fitted_radius_agrees_with_speed_over_yaw_rate() {
    let r = run_seed(&SeedRun::torque_split(&ManeuverOptions::default()));
    let fitted = metric(&r.report, "turn radius (circle fit");
    let rate = metric(&r.report, "turn radius (speed / yaw rate");
    let speed = *r.trace.channel("speed_mps").last().unwrap();
    let yaw_rate = *r.trace.channel("yaw_rate_radps").last().unwrap();
    assert!((rate - speed / yaw_rate.abs()).abs() < 1e-9 * rate);
    assert!(fitted.is_finite() && fitted > 0.0);
    assert!(
        (fitted - rate).abs() < 0.03 * rate,
        "circle fit {fitted} m, V / r {rate} m"
    );
}

#[test]
fn circle_fit_recovers_a_circle() {
    // A 20 degree arc of radius 250 m centred at (10, 260).
    let (cx, cy, radius) = (10.0, 260.0, 250.0);
    let angles: Vec<f64> = (0..200)
        .map(|i| -1.5 + (20f64.to_radians()) * i as f64 / 199.0)
        .collect();
    let x: Vec<f64> = angles.iter().map(|a| cx + radius * a.cos()).collect();
    let y: Vec<f64> = angles.iter().map(|a| cy + radius * a.sin()).collect();
    let ((fx, fy), fr) = fit_circle(&x, &y).expect("a circle");
    assert!(
        (fx - cx).abs() < 1e-6 && (fy - cy).abs() < 1e-6,
        "{fx} {fy}"
    );
    assert!((fr - radius).abs() < 1e-6, "{fr}");
    // A straight line has no circle.
    let line: Vec<f64> = (0..50).map(f64::from).collect();
    assert!(fit_circle(&line, &line).is_none());
    assert!(fit_circle(&[0.0, 1.0], &[0.0, 1.0]).is_none());
}
