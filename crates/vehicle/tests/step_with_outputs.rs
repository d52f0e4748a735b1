//! `Vehicle::step_with_outputs` is `Vehicle::outputs` at the state, then `Vehicle::step`,
//! bit for bit: for every preset, through steering, driving and a braked stop that locks
//! wheels, and for a car whose actuators have no lag (where the first RK4 stage does not see
//! the state's own torques and the outputs are evaluated apart).

use yawlab_vehicle::{load_vehicle, load_vehicle_parts, Road, Vehicle, VehicleInput};

fn input(k: usize) -> VehicleInput {
    let t = k as f64 * 1e-3;
    VehicleInput {
        steering_wheel_angle_rad: 1.5 * (1.3 * t).sin(),
        steer_addition_rad: 0.0,
        drive_torque_nm: if t < 2.0 { [300.0; 4] } else { [0.0; 4] },
        brake_torque_nm: if t < 2.0 { [0.0; 4] } else { [2500.0; 4] },
    }
}

fn check(vehicle: &Vehicle, label: &str) {
    let road = Road::split_mu(1.0, 0.4);
    let mut a = vehicle.initial_state(20.0, 0.0, 0.0, 0.0);
    let mut b = a;
    for k in 0..5000 {
        let u = input(k);
        let expected = vehicle.outputs(&a, &u, &road);
        vehicle.step(&mut a, &u, &road, 1e-3);
        let got = vehicle.step_with_outputs(&mut b, &u, &road, 1e-3);
        assert_eq!(got, expected, "{label}: outputs at step {k}");
        assert_eq!(a, b, "{label}: state after step {k}");
    }
    assert!(
        a.speed_mps() < 1.0,
        "{label}: the brakes stopped it ({})",
        a.speed_mps()
    );
}

#[test]
fn step_with_outputs_is_outputs_then_step() {
    for name in yawlab_vehicle::preset_names() {
        check(&load_vehicle(name).unwrap(), name);
    }
    let (mut params, front, rear) = load_vehicle_parts("sedan").unwrap();
    params.powertrain.time_constant_s = 0.0;
    params.brakes.time_constant_s = 0.0;
    check(
        &Vehicle::new(params, front, rear).unwrap(),
        "sedan without actuator lag",
    );
}
