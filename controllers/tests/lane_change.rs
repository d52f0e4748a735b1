//! ISO 3888-1 double lane changes where the passive car loses control, side by side with
//! each controller: the seed car at 80 km/h on mu 0.3 (it cannot make the course and
//! understeers off it) and at 120 km/h on a dry road (it spins out of the second lane
//! change and leaves the course), the sedan and the ev_awd at 80 km/h on a dry road (with
//! their suspension kinematics the sedan slides through the course with 29 deg of sideslip,
//! the ev_awd spins with 57). With a controller the car never spins; where the passive car
//! slides it slides less (its peak sideslip is lower); at 120 km/h it stays on the course.
//! The sedan and the ev_awd hit fewer cones with each controller (6 and 10 passive; at the
//! sensor seeds 0-3 the sedan 0-1 with each controller, the ev_awd 0 with the PID and the MPC
//! and 4-5 with the LQR; peak sideslip at most 6.1 deg controlled). The throttle is held from the
//! first gate (ISO 3888-1), so the controllers' braking slows the car through the course (to
//! 50-60 km/h at the last gate). For the seed car cone hits are printed, not asserted: on mu 0.3 the
//! course is beyond the friction at 80 km/h with or without a controller (4-5 cones each),
//! and at 120 km/h the controlled car stays on the course and hits more cones over the whole
//! course (10-14) than the passive car did before it left it (8; see the README).

mod common;

use common::{maneuver, metric, peak_abs, run, run_with, vehicle, ACTIVE};
use yawlab_maneuvers::ManeuverOptions;
use yawlab_sim::{Ending, SensorModel};

/// The production sensors' noise seeds each controller is checked at: at the limit a run's
/// cone count and sideslip move with the noise (the passive car has no sensors), so the
/// claim rests on several. (At 120 km/h the seed car's LQR run slid more than the passive
/// car on five of seeds 0-7 while the driver held the speed through the course, re-
/// accelerating after each brake intervention; with the throttle held as ISO 3888-1 asks,
/// its peak sideslip is 9.6-10.5 deg on every seed 0-7, PID 8.9-9.7, MPC 6.8-7.5.)
const SEEDS: [u64; 4] = [0, 1, 2, 3];

/// `slip_margin_deg`: how much more than the passive car's peak sideslip is accepted (0.3
/// deg of noise; more where the passive car barely slides because it understeers off the
/// course, see the mu 0.3 case).
/// `fewer_cones`: the controllers must hit fewer cones than the passive car.
/// `seeds`: the production sensors' noise seeds each controller runs at.
/// Returns the largest peak sideslip of the controlled runs, deg.
fn check(
    car: &str,
    options: ManeuverOptions,
    stays_on_course: bool,
    slip_margin_deg: f64,
    fewer_cones: bool,
    seeds: &[u64],
) -> f64 {
    let v = vehicle(car);
    let label = format!("{car} {:?} km/h mu {:?}", options.speed_kmh, options.mu);
    let m = maneuver("lane_change", &v, options);
    let passive = run(&v, &*m, "none");
    let passive_slip = peak_abs(&passive, "sideslip_rad").to_degrees();
    let passive_cones = metric(&passive.report, "cones hit");
    let mut worst_slip = 0.0f64;
    eprintln!(
        "{label} none: {:?}, course completed {}, cones {}, peak sideslip {passive_slip:.1} deg",
        passive.ending,
        metric(&passive.report, "course completed"),
        metric(&passive.report, "cones hit")
    );
    for (c, &seed) in ACTIVE
        .into_iter()
        .flat_map(|c| seeds.iter().map(move |seed| (c, seed)))
    {
        let r = run_with(&v, &*m, c, SensorModel::production(seed));
        let slip = peak_abs(&r, "sideslip_rad").to_degrees();
        worst_slip = worst_slip.max(slip);
        let c = format!("{c} (sensor seed {seed})");
        eprintln!(
            "{label} {c}: {:?}, course completed {}, cones {}, peak sideslip {slip:.1} deg, \
             speed at the last gate {:.1} km/h",
            r.ending,
            metric(&r.report, "course completed"),
            metric(&r.report, "cones hit"),
            r.report
                .metrics
                .iter()
                .find(|m| m.name == "speed at the last gate")
                .map_or(f64::NAN, |m| m.value)
        );
        assert_ne!(r.ending, Ending::Spun, "{label} {c}");
        assert!(
            slip <= passive_slip + slip_margin_deg,
            "{label} {c}: {slip} vs {passive_slip}"
        );
        if stays_on_course {
            assert_eq!(
                metric(&r.report, "course completed"),
                1.0,
                "{label} {c}: {:?}",
                r.ending
            );
        }
        if fewer_cones {
            let cones = metric(&r.report, "cones hit");
            assert!(
                cones < passive_cones,
                "{label} {c}: {cones} vs {passive_cones}"
            );
        }
    }
    worst_slip
}

#[test]
fn seed_car_on_mu_0_3_at_80_kmh() {
    let options = ManeuverOptions {
        mu: Some(0.3),
        ..ManeuverOptions::default()
    };
    // The passive car understeers straight off the course with 1.3 deg of sideslip; the
    // controllers leave it with 1.0-1.8 deg, far from a spin (the margin allows more, as
    // earlier tunings turned it further into the course with 4-6 deg). Measured, not a
    // goal: see the README's notes on this case.
    let _ = check("seed_car", options, false, 5.0, false, &[0]);
}

#[test]
fn seed_car_at_120_kmh() {
    let options = ManeuverOptions {
        speed_kmh: Some(120.0),
        ..ManeuverOptions::default()
    };
    let worst = check("seed_car", options, true, 0.3, false, &SEEDS);
    // With the throttle held the controlled car stays well short of the passive car's
    // 40 deg (6.8-10.5 deg measured over seeds 0-7); with the speed held the LQR reached
    // 19-51 deg.
    assert!(worst < 12.0, "peak sideslip {worst} deg");
}

#[test]
fn sedan_and_ev_awd_at_80_kmh() {
    for car in ["sedan", "ev_awd"] {
        let _ = check(car, ManeuverOptions::default(), true, 0.3, true, &SEEDS);
    }
}
