//! Invariant: the plant makes no energy. With no inputs a car at rest stays exactly at rest;
//! a coasting car (no torques, flat road) never gains energy from one step to the next,
//! whatever it is steered to do: total energy = `kinetic_energy_j` (translation, yaw, roll,
//! pitch, wheel spin) + `suspension_energy_j` (roll and pitch springs less gravity's work).
//!
//! Reference: with no drive, no brakes and a flat road every force on the car is
//! dissipative or internal: tire slip, rolling resistance, drag, suspension dampers.
//!
//! Tolerance: a rise of 1e-9 relative per step is allowed for rounding (the energy is
//! ~2e5 J, its per-step changes from dissipation ~1e-5 relative). Measured: with the presets
//! as shipped the energy falls at every step (the smallest drop is 2e-5 relative, rolling
//! resistance and drag alone take ~5 J per ms at 20 m/s). That margin would hide a small
//! source, so the same maneuvers also run without drag and rolling resistance: the energy
//! still never rises once the car runs, through steering steps up to saturating the tires.
//!
//! The check starts at 0.5 s, with the steering step: the state starts with zero tire slip,
//! which is not free rolling for a tire with a horizontal shift (the seed PAC89 file makes
//! -47 N of Fx at zero slip, the sedan's PAC2002 file +140 N). In the first tenths of a
//! second the wheels find their free-rolling slip, and that offset force does work on the
//! slip velocity it causes (`Fx V_sx` > 0 while it lasts): up to 1.7e-8 relative per step,
//! 0.03 J in all on the seed car. It is a property of the tire data (the shift says the
//! tire rolls freely at a slip other than zero), not of the integration; the plant takes Fx
//! through the effective rolling radius the slip uses, so once rolling freely no
//! slip-free force can feed energy in.

use yawlab_tire::tir::TirFile;
use yawlab_tire::Tire;
use yawlab_vehicle::{
    load_vehicle, load_vehicle_parts, shipped_tire_text, Road, Vehicle, VehicleInput, VehicleState,
};

const DT_S: f64 = 1e-3;
const STEER_AT_S: f64 = 0.5;

fn total_energy(vehicle: &Vehicle, s: &VehicleState) -> f64 {
    vehicle.kinetic_energy_j(s) + vehicle.suspension_energy_j(s)
}

/// The preset without drag and rolling resistance (the seed car's PAC89 file re-read with
/// ROLLING_RESISTANCE = 0; the fallback coefficient set to 0 for all).
fn without_drag_and_rolling_resistance(name: &str) -> Vehicle {
    let (mut p, mut front, mut rear) = load_vehicle_parts(name).unwrap();
    p.aero.drag_area_m2 = 0.0;
    p.tires.rolling_resistance_fallback = 0.0;
    if name == "seed_car" {
        let text = shipped_tire_text("seed_car_pac89.tir").unwrap().replace(
            "ROLLING_RESISTANCE       = 0.010",
            "ROLLING_RESISTANCE       = 0.0",
        );
        let tire = Tire::from_tir(
            &TirFile::parse(&text, "seed_car_pac89.tir, no rolling resistance").unwrap(),
        )
        .unwrap();
        front = tire.clone();
        rear = tire;
    }
    Vehicle::new(p, front, rear).unwrap()
}

/// Coast from 20 m/s with a steering-wheel step at 0.5 s, held for 4 s: the largest
/// per-step relative rise of the energy after the step, and the energy lost, J.
fn coast_with_steering_step(vehicle: &Vehicle, steering_wheel_rad: f64) -> (f64, f64) {
    let road = Road::uniform(1.0);
    let mut s = vehicle.initial_state(20.0, 0.0, 0.0, 0.0);
    let mut worst_rise = f64::NEG_INFINITY;
    let mut e_prev = total_energy(vehicle, &s);
    let mut e_start = e_prev;
    for k in 0..4500 {
        let t = k as f64 * DT_S;
        let input = VehicleInput {
            steering_wheel_angle_rad: if t >= STEER_AT_S {
                steering_wheel_rad
            } else {
                0.0
            },
            ..VehicleInput::default()
        };
        if k == (STEER_AT_S / DT_S).round() as usize {
            e_start = e_prev;
        }
        vehicle.step(&mut s, &input, &road, DT_S);
        assert!(s.is_finite());
        let e = total_energy(vehicle, &s);
        if t >= STEER_AT_S {
            worst_rise = worst_rise.max((e - e_prev) / e_prev);
        }
        e_prev = e;
    }
    assert!(
        s.yaw_rad.abs() > 0.5,
        "the car turned: yaw {} rad",
        s.yaw_rad
    );
    (worst_rise, e_start - e_prev)
}

#[test]
fn at_rest_with_no_inputs_nothing_moves() {
    for name in ["seed_car", "sedan", "ev_awd"] {
        let vehicle = load_vehicle(name).unwrap();
        let road = Road::uniform(1.0);
        let start = vehicle.initial_state(0.0, 12.0, -3.0, 1.0);
        let mut s = start;
        for _ in 0..5000 {
            vehicle.step(&mut s, &VehicleInput::default(), &road, DT_S);
        }
        assert!((s.time_s - 5.0).abs() < 1e-9);
        assert_eq!(
            VehicleState {
                time_s: start.time_s,
                ..s
            },
            start,
            "{name}: the state changed"
        );
        assert_eq!(total_energy(&vehicle, &s), 0.0);
    }
}

#[test]
fn coasting_energy_never_rises() {
    for name in ["seed_car", "sedan", "ev_awd"] {
        let shipped = load_vehicle(name).unwrap();
        let lossless = without_drag_and_rolling_resistance(name);
        // 0.5 rad: a_y about 4 m/s^2; 2 rad: the tires saturate (a_y 8-10 m/s^2).
        for steer in [0.5, 2.0] {
            for (label, vehicle) in [
                ("as shipped", &shipped),
                ("no drag, no rolling resistance", &lossless),
            ] {
                let (rise, lost) = coast_with_steering_step(vehicle, steer);
                eprintln!(
                    "{name} {label}, steering {steer} rad: largest per-step change {rise:.2e} (relative), {lost:.0} J lost in 4 s"
                );
                assert!(
                    rise <= 1e-9,
                    "{name} {label}, steering {steer} rad: energy rises by {rise:e} in one step"
                );
                assert!(lost > 0.0);
            }
        }
    }
}
