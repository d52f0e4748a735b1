//! Invariant: the seed paper's Figures 8 and 9 on its car (`seed_car`, one motor per rear
//! wheel, no steering, from rest, 10 s at 1 ms): equal drive torques on the two rear wheels
//! keep the car straight; unequal torques turn it toward the side with LESS torque, on the
//! radius the torque difference's yaw moment gives. The same runs on the four-motor
//! `ev_awd`, with the torques on all four wheels: equal torques drive straight, a left/right
//! difference on both axles or on either one turns it toward the side with less torque.
//!
//! Straight: the paper's criterion is a lateral drift below a millimetre over the run. The
//! plant is exactly symmetric (mirrored tires, sums of opposite terms), so the drift is 0.
//!
//! Radius, hand estimate. The extra torque dT on the right wheel pushes it with dT / R_e
//! more than the left one (R_e, the effective rolling radius at the static load, is the
//! plant's lever of Fx, see plant.rs; both wheels accelerate alike, so their inertia cancels
//! in the difference): a yaw moment dM = (T_R - T_L) / R_e * t / 2 to the left per driven
//! axle. At these low speeds (< 5 m/s, a_y ~ 0.01 m/s^2) the lateral forces nearly cancel,
//! Fy_f = -Fy_r = -dM / L, and the axles' slip angles alpha = -Fy / C give the curvature
//! `L / R = alpha_r - alpha_f`:
//!
//! ```text
//! R = L^2 C_f C_r / (dM (C_f + C_r))      (the single-track model with a yaw moment, v -> 0)
//! ```
//!
//! with the axle cornering stiffnesses of [`SingleTrack::with_wheel_loads`] at the static
//! loads and, of the suspension kinematics, the lateral-force compliance steer `k` only
//! (`C / (1 - C k / 2)`; with no lateral acceleration the body does not roll, so roll and
//! bump steer and camber do not act). Seed car, 50 / 150 N*m: dM = 100 / 0.3374 * 0.69 =
//! 204.5 N*m, R = 1773 m; the plant runs on 1782 m at 10 s (+0.5 %; 0 / 200 N*m: 887.1 m
//! for 886.5 m; the heading gained from 2 to 10 s is 0.35 % short of distance / R).
//! `ev_awd`, 50 / 150 N*m on both axles: dM = 100 / 0.3359 * 1.58 / 2 + 100 / 0.3363 *
//! 1.57 / 2 = 468.6 N*m, R = 1232 m, run on 1247 m (+1.2 %; on the front or the rear axle
//! only: 2485 m for 2455 m and 2502 m for 2473 m, +1.2 %; heading 0.7 % short). With a
//! strut/multi-link set of kinematics tried on it (compliance steer -1.75e-6 / +0.5e-6
//! rad/N) it runs on 1208 m for 1177 m (+2.7 %, heading 1.5 % short): the compliance
//! steer, which here turns the car into the yaw moment (the front force points out of the
//! turn and the front wheels steer away from it), shortens the run's radius by 3.5 %
//! against the estimate's 4.5 %. (With the
//! loaded radius R_l = R0 - Fz / k_z as the lever instead, the estimates come out 2-3.5 %
//! short of the runs.) Tolerance 3 %: the estimate leaves out the aligning moment (seed
//! car: trail 17 / 12 mm on L = 2.443 m, 0.2 %), the drive slip's small loss of cornering
//! stiffness and the yaw-rate lag while the car accelerates (the measured radius is v / r
//! at the end).
//!
//! The kinematic estimate from the rear wheel speeds, `R = (t/2)(w_R + w_L)/(w_R - w_L)`, is
//! not usable here: the 300 N drive-force difference makes a slip difference
//! `dkappa = dFx / C_kappa ~ 0.8 %` whose wheel-speed difference is ten times that of the
//! curve (it would give 160 m instead of 1750 m).

use yawlab_tire::TireModel;
use yawlab_vehicle::bicycle::SingleTrack;
use yawlab_vehicle::{load_vehicle, Road, Vehicle, VehicleInput, VehicleState, FL, FR, RL, RR};

const DT_S: f64 = 1e-3;
const RUN_S: f64 = 10.0;

/// Drive from rest with the rear torques (left, right) for 10 s: the states at 2 s and at
/// the end.
fn drive(vehicle: &Vehicle, left_nm: f64, right_nm: f64) -> (VehicleState, VehicleState) {
    drive_wheels(vehicle, [0.0, 0.0, left_nm, right_nm])
}

/// Drive from rest with the four wheel torques (FL, FR, RL, RR) for 10 s: the states at 2 s
/// and at the end.
fn drive_wheels(vehicle: &Vehicle, torques_nm: [f64; 4]) -> (VehicleState, VehicleState) {
    let road = Road::uniform(1.0);
    let mut s = vehicle.initial_state(0.0, 0.0, 0.0, 0.0);
    let input = VehicleInput {
        drive_torque_nm: torques_nm,
        ..VehicleInput::default()
    };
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

/// The hand estimate of the radius (module documentation), m, positive to the left, for
/// rear torques (left, right).
fn radius_estimate(vehicle: &Vehicle, left_nm: f64, right_nm: f64) -> f64 {
    radius_estimate_wheels(vehicle, [0.0, 0.0, left_nm, right_nm])
}

/// The hand estimate of the radius for the four wheel torques (FL, FR, RL, RR): the yaw
/// moment is the sum of the two axles' `(T_R - T_L) / R_l * t / 2`.
fn radius_estimate_wheels(vehicle: &Vehicle, torques_nm: [f64; 4]) -> f64 {
    let loads = vehicle.static_loads_n();
    // The axles' stiffnesses with their lateral-force compliance steer only: with a yaw
    // moment and no lateral acceleration the body does not roll, so roll steer, bump steer
    // and camber (which SingleTrack::from_vehicle folds in for steady cornering) do not act.
    let mut st = SingleTrack::with_wheel_loads(
        vehicle.params(),
        vehicle.tire(FL),
        vehicle.tire(RL),
        0.5 * (loads[FL] + loads[FR]),
        0.5 * (loads[RL] + loads[RR]),
    );
    let s = &vehicle.params().suspension;
    st.cf_n_per_rad /= 1.0 - st.cf_n_per_rad * 0.5 * s.compliance_steer_front_rad_per_n;
    st.cr_n_per_rad /= 1.0 - st.cr_n_per_rad * 0.5 * s.compliance_steer_rear_rad_per_n;
    let g = &vehicle.params().geometry;
    let dm: f64 = [(FL, FR, g.track_front_m), (RL, RR, g.track_rear_m)]
        .into_iter()
        .map(|(left, right, track)| {
            // Fx's lever in the plant: the effective rolling radius (see plant.rs).
            let lever = vehicle
                .tire(left)
                .effective_rolling_radius_m(loads[left], 0.0);
            (torques_nm[right] - torques_nm[left]) / lever * track / 2.0
        })
        .sum();
    let (cf, cr, l) = (st.cf_n_per_rad, st.cr_n_per_rad, st.wheelbase_m());
    l * l * cf * cr / (dm * (cf + cr))
}

#[test]
fn equal_rear_torques_drive_straight() {
    let vehicle = load_vehicle("seed_car").unwrap();
    let (_, s) = drive(&vehicle, 100.0, 100.0);
    assert_straight("100 / 100 N*m", &s);
}

/// The car drove off (over 20 m, above 4.5 m/s) and exactly straight.
fn assert_straight(label: &str, s: &VehicleState) {
    eprintln!(
        "{label}: x {:.3} m, y {:e} m, yaw {:e} rad, v {:.3} m/s",
        s.x_m, s.y_m, s.yaw_rad, s.vx_mps
    );
    assert!(
        s.x_m > 20.0 && s.vx_mps > 4.5,
        "{label}: it drove off: x {} m",
        s.x_m
    );
    assert!(s.y_m.abs() < 1e-3, "{label}: lateral drift {} m", s.y_m);
    assert!(
        s.yaw_rad.abs() < 1e-6 && s.vy_mps.abs() < 1e-9,
        "{label}: yaw {} rad",
        s.yaw_rad
    );
}

/// A left turn on the estimated radius `r_est` (m) within 3 %, and a path that agrees with
/// it: from 2 s on (after the start below VXLOW, where the tires act as carcass springs and
/// the yaw moment turns the car by 0.3 mrad in place) the heading grows by distance / R.
fn assert_left_turn(label: &str, early: &VehicleState, turn: &VehicleState, r_est: f64) {
    let r_meas = turn.vx_mps / turn.yaw_rate_radps;
    eprintln!(
        "{label}: x {:.3} m, y {:.4} m, yaw {:.5} rad, radius {r_meas:.1} m, estimate {r_est:.1} m ({:+.2} %)",
        turn.x_m, turn.y_m, turn.yaw_rad, 100.0 * (r_meas / r_est - 1.0)
    );
    assert!(turn.y_m > 0.1 && turn.yaw_rad > 0.0 && turn.yaw_rate_radps > 0.0);
    assert!(
        (r_meas / r_est - 1.0).abs() < 0.03,
        "{label}: radius {r_meas:.1} m vs {r_est:.1} m"
    );
    let turned = turn.yaw_rad - early.yaw_rad;
    let arc = (turn.x_m - early.x_m) / r_est;
    eprintln!(
        "{label}: heading gained from 2 to 10 s {turned:.5} rad, distance / R {arc:.5} rad ({:+.2} %)",
        100.0 * (turned / arc - 1.0)
    );
    assert!(
        (turned / arc - 1.0).abs() < 0.03,
        "{label}: heading change {turned} rad vs {arc} rad"
    );
}

#[test]
fn unequal_rear_torques_curve_toward_the_side_with_less_torque() {
    let vehicle = load_vehicle("seed_car").unwrap();
    let radius = |s: &VehicleState| s.vx_mps / s.yaw_rate_radps;

    // More torque on the right: the car turns left (y > 0, yaw rate > 0).
    let (early, left_turn) = drive(&vehicle, 50.0, 150.0);
    let r_meas = radius(&left_turn);
    assert_left_turn(
        "50 / 150 N*m",
        &early,
        &left_turn,
        radius_estimate(&vehicle, 50.0, 150.0),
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

#[test]
fn ev_awd_equal_torques_on_the_four_wheels_drive_straight() {
    let vehicle = load_vehicle("ev_awd").unwrap();
    let (_, s) = drive_wheels(&vehicle, [100.0; 4]);
    assert_straight("ev_awd 4 x 100 N*m", &s);
}

#[test]
fn ev_awd_unequal_left_right_torques_curve_toward_the_side_with_less_torque() {
    let vehicle = load_vehicle("ev_awd").unwrap();
    let radius = |s: &VehicleState| s.vx_mps / s.yaw_rate_radps;

    // More torque on the right wheels, front and rear: the car turns left.
    let more_right = [50.0, 150.0, 50.0, 150.0];
    let (early, left_turn) = drive_wheels(&vehicle, more_right);
    assert_left_turn(
        "ev_awd 50 / 150 N*m per axle",
        &early,
        &left_turn,
        radius_estimate_wheels(&vehicle, more_right),
    );

    // More torque on the left wheels: the mirror image.
    let (_, right_turn) = drive_wheels(&vehicle, [150.0, 50.0, 150.0, 50.0]);
    assert!(right_turn.y_m < 0.0 && right_turn.yaw_rate_radps < 0.0);
    assert!((right_turn.y_m + left_turn.y_m).abs() < 1e-9 * left_turn.y_m.abs());

    // The difference on one axle only turns it half as much as on both.
    for (label, torques) in [
        ("front only", [50.0, 150.0, 100.0, 100.0]),
        ("rear only", [100.0, 100.0, 50.0, 150.0]),
    ] {
        let (_, one_axle) = drive_wheels(&vehicle, torques);
        let (r1, r1_est) = (radius(&one_axle), radius_estimate_wheels(&vehicle, torques));
        eprintln!(
            "ev_awd {label}: radius {r1:.1} m, estimate {r1_est:.1} m ({:+.2} %)",
            100.0 * (r1 / r1_est - 1.0)
        );
        assert!(one_axle.yaw_rate_radps > 0.0, "{label}: turns left");
        assert!(
            (r1 / r1_est - 1.0).abs() < 0.03,
            "{label}: radius {r1:.1} m vs {r1_est:.1} m"
        );
    }
}
