//! Invariant: the seed paper's Figures 8 and 9 on its car (`seed_car`, one motor per rear
//! wheel, no steering, from rest, 10 s at 1 ms): equal drive torques on the two rear wheels
//! keep the car straight; unequal torques turn it toward the side with LESS torque, on the
//! radius the torque difference's yaw moment gives.
//!
//! Straight: the paper's criterion is a lateral drift below a millimetre over the run. The
//! plant is exactly symmetric (mirrored tires, sums of opposite terms), so the drift is 0.
//!
//! Radius, hand estimate. The extra torque dT on the right wheel pushes it with dT / R_l
//! more than the left one (R_l = R0 - Fz / k_z, the loaded radius the plant uses as Fx's
//! lever; both wheels accelerate alike, so their inertia cancels in the difference): a yaw
//! moment dM = (T_R - T_L) / R_l * t_r / 2 to the left. At these low speeds (< 5 m/s,
//! a_y ~ 0.01 m/s^2) the lateral forces nearly cancel, Fy_f = -Fy_r = -dM / L, and the
//! axles' slip angles alpha = -Fy / C give the curvature `L / R = alpha_r - alpha_f`:
//!
//! ```text
//! R = L^2 C_f C_r / (dM (C_f + C_r))      (the single-track model with a yaw moment, v -> 0)
//! ```
//!
//! with the axle cornering stiffnesses of [`SingleTrack::from_vehicle`]. For 50 / 150 N*m:
//! dM = 100 / 0.331 * 0.69 = 208.7 N*m, R = 1739 m; the plant runs on 1747 m at 10 s
//! (+0.5 %; 0 / 200 N*m: 869.6 m for 869.5 m; the heading gained from 2 to 10 s is 0.3 %
//! short of distance / R). Tolerance 3 %: the estimate leaves out the
//! aligning moment (trail 17 / 12 mm on L = 2.443 m: 0.2 %), the rear drive slip's small
//! loss of cornering stiffness and the yaw-rate lag while the car accelerates (the measured
//! radius is v / r at the end).
//!
//! The kinematic estimate from the rear wheel speeds, `R = (t/2)(w_R + w_L)/(w_R - w_L)`, is
//! not usable here: the 300 N drive-force difference makes a slip difference
//! `dkappa = dFx / C_kappa ~ 0.8 %` whose wheel-speed difference is ten times that of the
//! curve (it would give 160 m instead of 1750 m).

use yawlab_tire::TireModel;
use yawlab_vehicle::bicycle::SingleTrack;
use yawlab_vehicle::{load_vehicle, Road, Vehicle, VehicleInput, VehicleState, RL, RR};

const DT_S: f64 = 1e-3;
const RUN_S: f64 = 10.0;

/// Drive from rest with the rear torques (left, right) for 10 s: the states at 2 s and at
/// the end.
fn drive(vehicle: &Vehicle, left_nm: f64, right_nm: f64) -> (VehicleState, VehicleState) {
    let road = Road::uniform(1.0);
    let mut s = vehicle.initial_state(0.0, 0.0, 0.0, 0.0);
    let mut input = VehicleInput::default();
    input.drive_torque_nm[RL] = left_nm;
    input.drive_torque_nm[RR] = right_nm;
    let mut at_2_s = s;
    for k in 1..=(RUN_S / DT_S).round() as usize {
        vehicle.step(&mut s, &input, &road, DT_S);
        assert!(s.is_finite());
        if k == 2000 {
            at_2_s = s;
        }
    }
    (at_2_s, s)
}

/// The hand estimate of the radius (module documentation), m, positive to the left.
fn radius_estimate(vehicle: &Vehicle, left_nm: f64, right_nm: f64) -> f64 {
    let st = SingleTrack::from_vehicle(vehicle);
    let loads = vehicle.static_loads_n();
    let tire = vehicle.tire(RL);
    let loaded_radius = tire.unloaded_radius_m() - loads[RL] / tire.vertical_stiffness_n_per_m();
    let dm = (right_nm - left_nm) / loaded_radius * vehicle.params().geometry.track_rear_m / 2.0;
    let (cf, cr, l) = (st.cf_n_per_rad, st.cr_n_per_rad, st.wheelbase_m());
    l * l * cf * cr / (dm * (cf + cr))
}

#[test]
fn equal_rear_torques_drive_straight() {
    let vehicle = load_vehicle("seed_car").unwrap();
    let (_, s) = drive(&vehicle, 100.0, 100.0);
    eprintln!(
        "100 / 100 N*m: x {:.3} m, y {:e} m, yaw {:e} rad, v {:.3} m/s",
        s.x_m, s.y_m, s.yaw_rad, s.vx_mps
    );
    assert!(
        s.x_m > 20.0 && s.vx_mps > 4.5,
        "it drove off: x {} m",
        s.x_m
    );
    assert!(s.y_m.abs() < 1e-3, "lateral drift {} m", s.y_m);
    assert!(
        s.yaw_rad.abs() < 1e-6 && s.vy_mps.abs() < 1e-9,
        "yaw {} rad",
        s.yaw_rad
    );
}

#[test]
fn unequal_rear_torques_curve_toward_the_side_with_less_torque() {
    let vehicle = load_vehicle("seed_car").unwrap();
    let radius = |s: &VehicleState| s.vx_mps / s.yaw_rate_radps;

    // More torque on the right: the car turns left (y > 0, yaw rate > 0).
    let (early, left_turn) = drive(&vehicle, 50.0, 150.0);
    let (r_meas, r_est) = (radius(&left_turn), radius_estimate(&vehicle, 50.0, 150.0));
    eprintln!(
        "50 / 150 N*m: x {:.3} m, y {:.4} m, yaw {:.5} rad, radius {r_meas:.1} m, estimate {r_est:.1} m ({:+.2} %)",
        left_turn.x_m, left_turn.y_m, left_turn.yaw_rad, 100.0 * (r_meas / r_est - 1.0)
    );
    assert!(left_turn.y_m > 0.1 && left_turn.yaw_rad > 0.0 && left_turn.yaw_rate_radps > 0.0);
    assert!(
        (r_meas / r_est - 1.0).abs() < 0.03,
        "radius {r_meas:.1} m vs {r_est:.1} m"
    );
    // The path agrees with the radius: from 2 s on (after the start below VXLOW, where the
    // tires act as carcass springs and the yaw moment turns the car by 0.3 mrad in place)
    // the heading grows by distance / R.
    let turned = left_turn.yaw_rad - early.yaw_rad;
    let arc = (left_turn.x_m - early.x_m) / r_est;
    assert!(
        (turned / arc - 1.0).abs() < 0.03,
        "heading change {turned} rad vs {arc} rad"
    );

    // More torque on the left: the mirror image.
    let (_, right_turn) = drive(&vehicle, 150.0, 50.0);
    assert!(right_turn.y_m < 0.0 && right_turn.yaw_rate_radps < 0.0);
    assert!((right_turn.y_m + left_turn.y_m).abs() < 1e-9 * left_turn.y_m.abs());

    // Twice the torque difference: half the radius.
    let (_, tighter) = drive(&vehicle, 0.0, 200.0);
    let (r2, r2_est) = (radius(&tighter), radius_estimate(&vehicle, 0.0, 200.0));
    eprintln!(
        "0 / 200 N*m: radius {r2:.1} m, estimate {r2_est:.1} m ({:+.2} %)",
        100.0 * (r2 / r2_est - 1.0)
    );
    assert!(
        (r2 / r2_est - 1.0).abs() < 0.03,
        "radius {r2:.1} m vs {r2_est:.1} m"
    );
    assert!(
        (r2 / r_meas - 0.5).abs() < 0.01,
        "{r2} m is not half of {r_meas} m"
    );
}
