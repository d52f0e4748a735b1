//! The cost of the plant: one 1 ms step of the sedan preset (four combined-slip PAC2002
//! tires, `Sedan_Pac02Tire.tir`) in a steady cornering state, and 10 s of simulated driving
//! (a double lane change at 80 km/h), and one step of the seed car (four PAC89 tires, evaluated
//! as lanes) in the same cornering, against a baseline measured in the same run: one
//! combined-slip evaluation of the sedan tire. A step is four RK4 stages of four tires, so
//! it costs at least 16 tire evaluations; the ratio step / tire says what the rest costs.
//! And 64 seed cars stepped by `Vehicle::step_batch` against one at a time.
//!
//! Run: `cargo bench -p yawlab-vehicle --bench plant_step` (add
//! `-- --warm-up-time 1 --measurement-time 3` for a quick run).

use std::hint::black_box;

use criterion::{criterion_group, criterion_main, Criterion};
use yawlab_tire::{SlipMode, TireInput, TireModel};
use yawlab_vehicle::{load_vehicle, Road, Vehicle, VehicleInput, VehicleState, DEFAULT_STEP_S};

const SPEED_MPS: f64 = 80.0 / 3.6;

/// The sedan after 3 s on a constant steering-wheel angle of 0.6 rad at 80 km/h (a_y of
/// 5-6 m/s^2), with the input that holds it there.
fn steady_cornering(vehicle: &Vehicle, road: &Road) -> (VehicleState, VehicleInput) {
    let input = VehicleInput {
        steering_wheel_angle_rad: 0.6,
        drive_torque_nm: [120.0, 120.0, 0.0, 0.0],
        ..VehicleInput::default()
    };
    let mut s = vehicle.initial_state(SPEED_MPS, 0.0, 0.0, 0.0);
    for _ in 0..3000 {
        vehicle.step(&mut s, &input, road, DEFAULT_STEP_S);
    }
    (s, input)
}

/// Steering-wheel angle of a double lane change, rad (one sine period out, one back).
fn lane_change(t: f64) -> f64 {
    let w = 2.0 * std::f64::consts::PI / 2.5;
    if (1.0..3.5).contains(&t) {
        0.45 * (w * (t - 1.0)).sin()
    } else if (5.0..7.5).contains(&t) {
        -0.45 * (w * (t - 5.0)).sin()
    } else {
        0.0
    }
}

fn bench(c: &mut Criterion) {
    let vehicle = load_vehicle("sedan").unwrap();
    let road = Road::uniform(1.0);
    let (cornering, cornering_input) = steady_cornering(&vehicle, &road);
    let loads = vehicle.outputs(&cornering, &cornering_input, &road).wheels;

    let mut group = c.benchmark_group("plant_step");
    // The four operating points of the cornering state (and small variations), so the
    // baseline evaluates what the step evaluates and nothing is constant-folded.
    let tire = vehicle.tire(0);
    let points: Vec<TireInput> = (0..64)
        .map(|i| {
            let w = i % 4;
            TireInput {
                fz_n: loads.fz_n[w] * (1.0 + 0.001 * i as f64),
                kappa: loads.kappa[w],
                alpha_rad: loads.alpha_rad[w],
                gamma_rad: -0.0087,
                vx_mps: SPEED_MPS,
                mu: 1.0,
            }
        })
        .collect();
    let mut k = 0usize;
    group.bench_function(
        "baseline: one sedan tire evaluation (PAC2002, combined)",
        |b| {
            b.iter(|| {
                k = (k + 1) & 63;
                black_box(tire.evaluate(black_box(&points[k]), SlipMode::Combined))
            })
        },
    );
    group.bench_function("one 1 ms step, sedan, steady cornering", |b| {
        b.iter(|| {
            let mut s = black_box(cornering);
            vehicle.step(&mut s, black_box(&cornering_input), &road, DEFAULT_STEP_S);
            black_box(s)
        })
    });
    // The sedan with every suspension kinematics and compliance term on (camber from roll
    // and travel, roll, bump and compliance steer, lateral compliance), and with all of them
    // zero: what the kinematics cost, and that zero costs nothing.
    for (label, on) in [
        (
            "one 1 ms step, sedan, no kinematics, steady cornering",
            false,
        ),
        (
            "one 1 ms step, sedan, every kinematics term, steady cornering",
            true,
        ),
    ] {
        let (mut p, f, r) = yawlab_vehicle::load_vehicle_parts("sedan").unwrap();
        let s = &mut p.suspension;
        let k = if on { 1.0 } else { 0.0 };
        s.camber_per_roll_front = 0.7 * k;
        s.camber_per_roll_rear = 0.5 * k;
        s.camber_per_bump_front_rad_per_m = -0.4 * k;
        s.camber_per_bump_rear_rad_per_m = -0.6 * k;
        s.camber_per_bump2_front_rad_per_m2 = 1.0 * k;
        s.camber_per_bump2_rear_rad_per_m2 = 1.0 * k;
        s.roll_steer_front = -0.05 * k;
        s.roll_steer_rear = 0.05 * k;
        s.bump_steer_front_rad_per_m = -0.02 * k;
        s.bump_steer_rear_rad_per_m = 0.02 * k;
        s.compliance_steer_front_rad_per_n = -2e-6 * k;
        s.compliance_steer_rear_rad_per_n = 1e-6 * k;
        s.lateral_compliance_front_m_per_n = 5e-6 * k;
        s.lateral_compliance_rear_m_per_n = 5e-6 * k;
        let car = Vehicle::new(p, f, r).unwrap();
        let (state, input) = steady_cornering(&car, &road);
        group.bench_function(label, |b| {
            b.iter(|| {
                let mut s = black_box(state);
                car.step(&mut s, black_box(&input), &road, DEFAULT_STEP_S);
                black_box(s)
            })
        });
    }
    // The seed car (PAC89 tires, rear drive) in the same steady cornering.
    let seed = load_vehicle("seed_car").unwrap();
    let seed_input = VehicleInput {
        steering_wheel_angle_rad: 0.6,
        drive_torque_nm: [0.0, 0.0, 60.0, 60.0],
        ..VehicleInput::default()
    };
    let mut seed_cornering = seed.initial_state(SPEED_MPS, 0.0, 0.0, 0.0);
    for _ in 0..3000 {
        seed.step(&mut seed_cornering, &seed_input, &road, DEFAULT_STEP_S);
    }
    group.bench_function("one 1 ms step, seed car, steady cornering", |b| {
        b.iter(|| {
            let mut s = black_box(seed_cornering);
            seed.step(&mut s, black_box(&seed_input), &road, DEFAULT_STEP_S);
            black_box(s)
        })
    });
    // 64 seed cars, each in its own state near the steady cornering: `step_batch` against
    // stepping them one at a time (the throughput per core a vector environment gets).
    let cars: Vec<VehicleState> = (0..64)
        .map(|k| {
            let mut s = seed_cornering;
            s.yaw_rate_radps *= 1.0 + 0.002 * k as f64;
            s.vy_mps += 0.001 * k as f64;
            s
        })
        .collect();
    let car_inputs = vec![seed_input; cars.len()];
    group.bench_function("64 seed cars, one step each, one at a time", |b| {
        b.iter(|| {
            let mut states = black_box(cars.clone());
            for (s, u) in states.iter_mut().zip(&car_inputs) {
                seed.step(s, u, &road, DEFAULT_STEP_S);
            }
            black_box(states)
        })
    });
    group.bench_function("64 seed cars, one step each, step_batch", |b| {
        b.iter(|| {
            let mut states = black_box(cars.clone());
            seed.step_batch(&mut states, &car_inputs, &road, DEFAULT_STEP_S);
            black_box(states)
        })
    });
    group.finish();

    let mut group = c.benchmark_group("plant_drive");
    group.sample_size(10);
    group.bench_function(
        "10 s of driving (10 000 steps), sedan, double lane change",
        |b| {
            b.iter(|| {
                let mut s = vehicle.initial_state(SPEED_MPS, 0.0, 0.0, 0.0);
                for k in 0..10_000 {
                    let input = VehicleInput {
                        steering_wheel_angle_rad: lane_change(k as f64 * DEFAULT_STEP_S),
                        drive_torque_nm: [55.0, 55.0, 0.0, 0.0],
                        ..VehicleInput::default()
                    };
                    vehicle.step(&mut s, black_box(&input), &road, DEFAULT_STEP_S);
                }
                black_box(s)
            })
        },
    );
    group.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
