//! ISO 4138 constant radius: the understeer gradient of the plant against single-track
//! references.
//!
//! Invariant: at low lateral acceleration (series 0.25-1.0 m/s^2 in 0.25 m/s^2 steps on the
//! 100 m circle, sedan) the understeer gradient `U = d(delta_H / i_s - L / R) / d a_y`
//! measured closed loop is that of a linear single-track model, once the model has what
//! the plant's yaw balance has and the plain model lacks.
//!
//! - Plain model `U = (m / L)(l_r / C_f - l_f / C_r)` (Gillespie 1992, ch. 6), its axle
//!   stiffnesses carrying the suspension kinematics (`SingleTrack::from_vehicle`): the plant
//!   has tire aligning moments, load transfer and camber that it lacks, and measures about
//!   +37 % above it for the sedan (which has no kinematics; with a strut/multi-link set of
//!   kinematics tried on it, 2.819e-3 vs 2.418e-3 rad/(m/s^2), +16.6 %: the kinematics add
//!   about the same to both). We check the sign and the order of magnitude only:
//!   `1 <= U / U_plain <= 2` (the extra effects all add understeer here).
//! - Refined model with pneumatic trail: the plant's yaw equation includes each tire's
//!   aligning moment `M_z` (crates/vehicle/src/plant.rs), which for small slip is
//!   `M_z = -t F_y` with the pneumatic trail `t = (dM_z/d alpha) / C`. It moves each axle's
//!   force point back by `t`: lever arms `a_f = l_f - t_f`, `a_r = l_r + t_r`, and the
//!   steady state becomes `U = m / (a_f + a_r) (a_r / C_f - a_f / C_r)`. `C` and `dM_z/d alpha`
//!   are read from the vehicle's own tires at their static loads and static camber (central
//!   differences at +-0.002 rad); the trail is the tires' own, the suspension kinematics
//!   then act on `C` as in the plain model. The plant measures about 10 % above this
//!   reference (5.9 % with the kinematics tried, 2.662e-3); the
//!   rest is load transfer, which acts to first order in `a_y` through the tires'
//!   camber and offset terms (the outer wheel carries more load) and to second order
//!   through load sensitivity. Tolerance: 15 %.

use yawlab_maneuvers::constant_radius::ConstantRadius;
use yawlab_maneuvers::ManeuverOptions;
use yawlab_sim::{run, Ending, Passive, RunSettings};
use yawlab_tire::{TireInput, TireModel};
use yawlab_vehicle::bicycle::SingleTrack;
use yawlab_vehicle::{load_vehicle, Vehicle};

fn settings() -> RunSettings {
    RunSettings {
        dt_s: 2e-3,
        ..RunSettings::default()
    }
}

/// Axle cornering stiffness (N/rad) and aligning-moment stiffness (N*m/rad) of the front
/// (`axle` 0) or rear (1) tires at their static loads and static camber.
fn axle_stiffness(vehicle: &Vehicle, axle: usize, speed_mps: f64) -> (f64, f64) {
    let loads = vehicle.static_loads_n();
    let w = &vehicle.params().wheels;
    let camber = if axle == 0 {
        w.static_camber_front_rad
    } else {
        w.static_camber_rear_rad
    };
    let (mut c, mut k) = (0.0, 0.0);
    for (corner, gamma) in [(2 * axle, -camber), (2 * axle + 1, camber)] {
        let tire = vehicle.tire(corner);
        let at = |alpha: f64| {
            tire.forces(&TireInput {
                fz_n: loads[corner],
                alpha_rad: alpha,
                gamma_rad: gamma,
                vx_mps: speed_mps,
                ..TireInput::default()
            })
        };
        let (p, m) = (at(2e-3), at(-2e-3));
        c += -(p.fy_n - m.fy_n) / 4e-3;
        k += (p.mz_nm - m.mz_nm) / 4e-3;
    }
    (c, k)
}

/// The single-track understeer gradient with the pneumatic trail, rad/(m/s^2).
fn refined_understeer_gradient(vehicle: &Vehicle) -> f64 {
    let model = SingleTrack::from_vehicle(vehicle);
    let (cf, kf) = axle_stiffness(vehicle, 0, 10.0);
    let (cr, kr) = axle_stiffness(vehicle, 1, 10.0);
    // The trail is the tires' own (their M_z over their F_y), so it takes the tires'
    // stiffness; the suspension kinematics act on the axles' stiffness as
    // SingleTrack::from_vehicle folds them in (none: as is).
    let af = model.lf_m - kf / cf;
    let ar = model.lr_m + kr / cr;
    let [lambda_f, lambda_r] = vehicle.steady_kinematic_steer_rad_per_n();
    let (cf, cr) = (cf / (1.0 - cf * lambda_f), cr / (1.0 - cr * lambda_r));
    model.mass_kg / (af + ar) * (ar / cf - af / cr)
}

#[test]
fn low_ay_understeer_gradient_matches_single_track_references() {
    let vehicle = load_vehicle("sedan").unwrap();
    let mut test = ConstantRadius::new(&ManeuverOptions::default());
    test.ay_step_mps2 = 0.25;
    test.ay_max_mps2 = 1.0;
    test.linear_limit_mps2 = 1.0;
    let series = test.run_series(&vehicle, &mut Passive, &settings());
    assert_eq!(series.points.len(), 4, "{:?}", series.runs);
    for p in &series.points {
        assert_eq!(p.ending, Ending::Completed);
        assert!(
            (p.path_radius_m - 100.0).abs() < 1.0,
            "radius {}",
            p.path_radius_m
        );
    }
    let u = series.understeer_gradient_rad_per_mps2.expect("a gradient");
    let plain = SingleTrack::from_vehicle(&vehicle).understeer_gradient_rad_per_mps2();
    let ratio = u / plain;
    assert!(
        (1.0..=2.0).contains(&ratio),
        "U {u:.4e} vs plain single-track {plain:.4e} (ratio {ratio:.3})"
    );
    let refined = refined_understeer_gradient(&vehicle);
    let error = (u - refined) / refined;
    assert!(
        error.abs() < 0.15,
        "U {u:.4e} vs single-track with pneumatic trail {refined:.4e} ({:.1} %)",
        100.0 * error
    );
    let reported = series
        .report
        .metrics
        .iter()
        .find(|m| m.name == "understeer gradient")
        .unwrap();
    assert!((reported.value - u.to_degrees()).abs() < 1e-12);
}

#[test]
fn single_run_holds_the_circle_and_mirrors() {
    let vehicle = load_vehicle("sedan").unwrap();
    let left = ConstantRadius::new(&ManeuverOptions::default());
    let right = ConstantRadius::new(&ManeuverOptions {
        mirrored: true,
        ..ManeuverOptions::default()
    });
    let a = run(&vehicle, &left, &mut Passive, &settings());
    let b = run(&vehicle, &right, &mut Passive, &settings());
    assert_eq!(a.ending, Ending::Completed);
    let p = left.point(&vehicle, &a.trace, a.ending).unwrap();
    let q = right.point(&vehicle, &b.trace, b.ending).unwrap();
    // 4 m/s^2 on the circle by default, the car within 1 m of it.
    assert!((p.ay_mps2 - 4.0).abs() < 0.1, "a_y {}", p.ay_mps2);
    assert!(p.lateral_error_m.abs() < 1.0, "{}", p.lateral_error_m);
    for (x, y) in [
        (p.ay_mps2, q.ay_mps2),
        (p.steering_wheel_angle_rad, q.steering_wheel_angle_rad),
        (p.excess_steer_rad, q.excess_steer_rad),
    ] {
        assert!((x - y).abs() < 1e-6 * x.abs(), "left {x} right {y}");
    }
}
