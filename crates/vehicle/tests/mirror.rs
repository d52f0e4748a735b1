//! Invariant: the plant has no handedness. The mirror image of a maneuver (inputs
//! `VehicleInput::mirrored`, road `Road::mirrored`, start `VehicleState::mirrored`) gives the
//! mirror image of the run: at every step the mirrored run's state equals the original run's
//! `state.mirrored()`.
//!
//! Maneuver (3 s at 1 ms, every preset, from 20 m/s on a split-mu road, mu 1.0 left of
//! y = 0 and 0.3 right of it, the car straddling the line): a steering sine of 0.8 rad at
//! the steering wheel for 2 s, braking of the left wheels only from 0.5 s (600 / 300 N*m;
//! 1000 / 500 N*m on `ev_awd`), unequal drive torques. It leaves the linear range on purpose:
//! the left wheels lock, the car crosses the split line, spins (yaw 2.16 rad seed car, 1.91
//! rad sedan, 2.36 rad ev_awd at 3 s) and slows to 0-7 m/s. With 800 / 400 N*m the heavier
//! `ev_awd` (1900 kg, wheel spin inertia 2.0 kg*m^2, with its suspension kinematics) locks no
//! wheel and stays near the linear range (yaw 0.60 rad, still 15.9 m/s at 3 s), so it brakes
//! two thirds harder.
//!
//! Tolerance: 1e-9 relative (absolute for components below 1). Bit-exactness does not hold
//! and is not asked: the plant sums the four wheels' forces in the order FL, FR, RL, RR, and
//! the mirror run adds the same terms in the other order, so the results differ in the last
//! bits (measured: the largest relative difference over the run is 4e-13, and about half of
//! all component-steps are not bit-equal; the trajectories stay mirrored through the lock and
//! the spin, which amplify any real asymmetry by orders of magnitude).

use yawlab_vehicle::{load_vehicle, Road, VehicleInput, FL, FR, RL, RR, STATE_LEN};

const DT_S: f64 = 1e-3;

/// Brake torques of the left wheels (front, rear), N*m: the module documentation's
/// 600 / 300, two thirds more on the heavier `ev_awd`.
fn left_brakes(name: &str) -> (f64, f64) {
    match name {
        "ev_awd" => (1000.0, 500.0),
        _ => (600.0, 300.0),
    }
}

fn input_at(t: f64, (front_nm, rear_nm): (f64, f64)) -> VehicleInput {
    let mut u = VehicleInput::default();
    if t < 2.0 {
        u.steering_wheel_angle_rad = 0.8 * (std::f64::consts::PI * t).sin();
    }
    if t > 0.5 {
        u.brake_torque_nm[FL] = front_nm;
        u.brake_torque_nm[RL] = rear_nm;
    }
    u.drive_torque_nm[FL] = 50.0;
    u.drive_torque_nm[FR] = 0.0;
    u.drive_torque_nm[RL] = 100.0;
    u.drive_torque_nm[RR] = 200.0;
    u
}

#[test]
fn the_mirrored_maneuver_gives_the_mirrored_run() {
    for name in ["seed_car", "sedan", "ev_awd"] {
        let vehicle = load_vehicle(name).unwrap();
        let road = Road::split_mu(1.0, 0.3);
        let mirror_road = road.mirrored();
        // The mirror road has the high friction on the right.
        assert_eq!(mirror_road, Road::split_mu(0.3, 1.0));
        let mut a = vehicle.initial_state(20.0, 0.0, 0.0, 0.0);
        let mut b = a.mirrored();
        let mut worst = 0.0f64;
        let mut differing_bits = 0usize;
        let mut saw_split = false;
        let mut saw_lock = false;
        for k in 0..3000 {
            let u = input_at(k as f64 * DT_S, left_brakes(name));
            vehicle.step(&mut a, &u, &road, DT_S);
            vehicle.step(&mut b, &u.mirrored(), &mirror_road, DT_S);
            let (want, got) = (a.mirrored().to_array(), b.to_array());
            for j in 0..STATE_LEN {
                let err = (got[j] - want[j]).abs() / want[j].abs().max(1.0);
                worst = worst.max(err);
                differing_bits += usize::from(got[j] != want[j]);
                assert!(
                    err <= 1e-9,
                    "{name}: state component {j} at {:.3} s: mirrored run {} vs {}",
                    a.time_s,
                    got[j],
                    want[j]
                );
            }
            assert_eq!(b.time_s, a.time_s);
            let mu = vehicle.outputs(&a, &u, &road).wheels.mu;
            saw_split |= mu[FL] != mu[FR] && mu[RL] != mu[RR];
            saw_lock |= a.wheel_speed_radps[FL] == 0.0;
        }
        eprintln!(
            "{name}: end x {:.2} m, y {:.2} m, yaw {:.2} rad, v_x {:.2} m/s; largest difference {worst:.1e}, \
             {differing_bits} component-steps not bit-equal",
            a.x_m, a.y_m, a.yaw_rad, a.vx_mps
        );
        assert!(
            saw_split && saw_lock,
            "{name}: the maneuver ran on the split and locked a wheel"
        );
        assert!(
            a.yaw_rad.abs() > 1.0,
            "{name}: the maneuver left the linear range"
        );
    }
}
