//! The MPC's prediction model checked against what it approximates: the car's own tire
//! forces at combined slip (the plant evaluates them in the same mode), by finite
//! differences of the full nonlinear single-track motion; the linear single-track model at
//! small slip; and the actuators' first-order lag.

#![allow(clippy::needless_range_loop)] // index arithmetic over wheels and matrix rows

mod common;

use common::vehicle;
use yawlab_controllers::car::Car;
use yawlab_controllers::mpc::model::{self, OperatingPoint, WheelPoint};
use yawlab_tire::{SlipMode, TireInput, TireModel};

/// The slip at which a tire makes `fx` N, by bisection (independent of the model's own
/// search), within +-0.12.
fn kappa_for(car: &Car, w: usize, p: &WheelPoint) -> f64 {
    let fx = |k: f64| {
        car.tires[w]
            .evaluate(
                &TireInput {
                    fz_n: p.fz_n,
                    kappa: k,
                    alpha_rad: p.alpha_rad,
                    gamma_rad: 0.0,
                    vx_mps: p.vx_mps,
                    mu: p.mu,
                },
                SlipMode::Combined,
            )
            .fx_n
    };
    let (mut lo, mut hi) = (-0.12, 0.12);
    for _ in 0..100 {
        let mid = 0.5 * (lo + hi);
        if fx(mid) < p.fx_n {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    0.5 * (lo + hi)
}

/// A tire's lateral force at combined slip making `p.fx_n`, N.
fn tire_fy(car: &Car, w: usize, p: &WheelPoint) -> f64 {
    let kappa = kappa_for(car, w, p);
    car.tires[w]
        .evaluate(
            &TireInput {
                fz_n: p.fz_n,
                kappa,
                alpha_rad: p.alpha_rad,
                gamma_rad: 0.0,
                vx_mps: p.vx_mps,
                mu: p.mu,
            },
            SlipMode::Combined,
        )
        .fy_n
}

/// The nonlinear rates [beta', r'] of the single-track motion with the four tires at
/// combined slip (the model's equations without the linearisation). With suspension
/// kinematics each axle steers by its steady steer at the operating point's lateral
/// acceleration, `s`, plus `2 lambda` per N of the wheel's force change from the operating
/// point: the wheel's force solves `F = Fy(alpha - s - 2 lambda (F - F_op))`, found by
/// bisection.
fn rates(car: &Car, op: &OperatingPoint, beta: f64, r: f64, f_kn: [f64; 4]) -> [f64; 2] {
    let v = op.vx_mps;
    let steer = car.kinematic_steer_rad(op.lateral_acceleration_mps2);
    let (mut fy_sum, mut mz) = (0.0, 0.0);
    for i in 0..4 {
        let (x, y) = car.wheel_position_m[i];
        let d = if i < 2 { op.road_wheel_angle_rad } else { 0.0 };
        let alpha = beta + x * r / v - d - steer[i / 2];
        let fx = op.driver_force_n[i] + 1000.0 * f_kn[i];
        let p = WheelPoint {
            fz_n: op.wheel_load_n[i],
            alpha_rad: alpha,
            fx_n: fx,
            vx_mps: v,
            mu: op.mu,
            kappa_max: op.kappa_max,
        };
        let lambda = 2.0 * car.kinematic_steer_rad_per_n[i / 2];
        let fy = if lambda == 0.0 {
            tire_fy(car, i, &p)
        } else {
            let (x0, d0) = (
                car.wheel_position_m[i].0,
                if i < 2 { op.road_wheel_angle_rad } else { 0.0 },
            );
            let at_op = WheelPoint {
                alpha_rad: op.sideslip_rad + x0 * op.yaw_rate_radps / v - d0 - steer[i / 2],
                fx_n: op.driver_force_n[i] + 1000.0 * op.applied_kn[i],
                ..p
            };
            let f_op = tire_fy(car, i, &at_op);
            let excess = |f: f64| {
                f - tire_fy(
                    car,
                    i,
                    &WheelPoint {
                        alpha_rad: alpha - lambda * (f - f_op),
                        ..p
                    },
                )
            };
            let (mut lo, mut hi) = (-3.0 * p.fz_n, 3.0 * p.fz_n);
            for _ in 0..80 {
                let mid = 0.5 * (lo + hi);
                if excess(mid) < 0.0 {
                    lo = mid;
                } else {
                    hi = mid;
                }
            }
            0.5 * (lo + hi)
        };
        let (sd, cd) = d.sin_cos();
        fy_sum += fy * cd + fx * sd;
        mz += fy * (x * cd + y * sd) + fx * (x * sd - y * cd);
    }
    [fy_sum / (car.mass_kg * v) - r, mz / car.yaw_inertia_kgm2]
}

fn cornering_and_braking(car: &Car) -> OperatingPoint {
    // A left turn at 20 m/s with 0.05 rad of steer; the front left wheel braked with 2 kN
    // by the controller, the rear right with 1 kN.
    let loads = car.wheel_loads_n(-1.5, 5.0);
    OperatingPoint {
        vx_mps: 20.0,
        sideslip_rad: -0.01,
        yaw_rate_radps: 0.25,
        road_wheel_angle_rad: 0.05,
        wheel_load_n: loads,
        mu: 1.0,
        driver_force_n: [0.0; 4],
        applied_kn: [-2.0, 0.0, 0.0, -1.0],
        known_kn: [0.0; 4],
        time_constant_s: [0.05; 4],
        kappa_max: 0.12,
        lateral_acceleration_mps2: 5.0,
    }
}

#[test]
fn the_linearisation_matches_finite_differences_of_the_tire_forces_at_combined_slip() {
    for name in ["seed_car", "sedan", "ev_awd"] {
        let car = Car::of(&vehicle(name));
        let op = cornering_and_braking(&car);
        let m = model::continuous(&car, &op);
        let (b0, r0, f0) = (op.sideslip_rad, op.yaw_rate_radps, op.applied_kn);
        // The model's rates at the operating point equal the nonlinear rates there.
        let here = rates(&car, &op, b0, r0, f0);
        let x0 = [b0, r0, f0[0], f0[1], f0[2], f0[3]];
        for row in 0..2 {
            let lin: f64 = (0..6).map(|c| m.a[(row, c)] * x0[c]).sum::<f64>() + m.c[row];
            let scale = here[row].abs().max(0.05);
            assert!(
                (lin - here[row]).abs() < 2e-3 * scale + 1e-6,
                "{name} row {row}: model {lin} vs {}",
                here[row]
            );
        }
        // Each column against a central difference of the nonlinear rates.
        let steps = [1e-4, 1e-4, 0.01, 0.01, 0.01, 0.01];
        for col in 0..6 {
            let h = steps[col];
            let at = |s: f64| {
                let mut x = x0;
                x[col] += s;
                rates(&car, &op, x[0], x[1], [x[2], x[3], x[4], x[5]])
            };
            let (p, q) = (at(h), at(-h));
            for row in 0..2 {
                let fd = (p[row] - q[row]) / (2.0 * h);
                let scale = (0..6).map(|c| m.a[(row, c)].abs()).fold(0.0, f64::max);
                assert!(
                    (m.a[(row, col)] - fd).abs() < 0.02 * fd.abs() + 2e-3 * scale,
                    "{name}: A[{row},{col}] = {} vs finite difference {fd}",
                    m.a[(row, col)]
                );
            }
        }
        // Braking a wheel lowers its side force: the braked front-left wheel (2 kN) makes
        // less side force than unbraked, and the slope predicts the change to 0.5 kN less
        // braking within 5 % of the force.
        let w = m.wheels[0];
        assert!(w.dfy_dfx * w.fy_n.signum() > 0.0, "{name}: {w:?}");
        let at = |kn: f64| {
            model::continuous(
                &car,
                &OperatingPoint {
                    applied_kn: [kn, 0.0, 0.0, -1.0],
                    ..op
                },
            )
            .wheels[0]
                .fy_n
        };
        let unbraked = at(0.0);
        assert!(
            w.fy_n.abs() < unbraked.abs(),
            "{name}: {} vs {unbraked}",
            w.fy_n
        );
        let (predicted, actual) = (w.fy_n + w.dfy_dfx * 500.0, at(-1.5));
        assert!(
            (predicted - actual).abs() < 0.05 * actual.abs(),
            "{name}: linear {predicted} vs tire {actual}"
        );
    }
}

#[test]
fn at_small_slip_the_model_is_the_linear_single_track_model() {
    for name in ["seed_car", "sedan", "ev_awd"] {
        let v = vehicle(name);
        let car = Car::of(&v);
        let st = &car.single_track;
        let speed = 25.0;
        let op = OperatingPoint {
            vx_mps: speed,
            sideslip_rad: 0.0,
            yaw_rate_radps: 0.0,
            road_wheel_angle_rad: 0.0,
            wheel_load_n: car.static_load_n,
            mu: 1.0,
            driver_force_n: [0.0; 4],
            applied_kn: [0.0; 4],
            known_kn: [0.0; 4],
            time_constant_s: [0.05; 4],
            kappa_max: 0.12,
            lateral_acceleration_mps2: 0.0,
        };
        let m = model::continuous(&car, &op);
        // The single-track model's state is [v_y, r]; ours [beta = v_y / v, r].
        let (a, b) = st.continuous(speed);
        let expected = [
            [a[(0, 0)], a[(0, 1)] / speed],
            [a[(1, 0)] * speed, a[(1, 1)]],
        ];
        for (row, cols) in expected.iter().enumerate() {
            for (col, e) in cols.iter().enumerate() {
                let got = m.a[(row, col)];
                assert!(
                    (got - e).abs() < 0.02 * e.abs() + 1e-9,
                    "{name}: A[{row},{col}] {got} vs single track {e}"
                );
            }
        }
        // The steering addition's slope over 2 deg: never steeper than the tangent, within
        // 25 % of it straight ahead (the seed car's PAC89 tires are 19 % below it at 2 deg).
        for i in 0..2 {
            let w = m.wheels[i];
            assert!(w.secant_n_per_rad.abs() <= w.dfy_dalpha_n_per_rad.abs() + 1e-9);
            assert!(
                w.secant_n_per_rad.abs() > 0.75 * w.dfy_dalpha_n_per_rad.abs(),
                "{name}: {w:?}"
            );
        }
        // Steering: the single-track model's B column (per rad), in beta.
        let (bb, br) = (b[(0, 0)] / speed, b[(1, 0)]);
        assert!(
            (m.b_delta[0] - bb).abs() < 0.02 * bb.abs(),
            "{name}: {}",
            m.b_delta[0]
        );
        assert!(
            (m.b_delta[1] - br).abs() < 0.02 * br.abs(),
            "{name}: {}",
            m.b_delta[1]
        );
        // A force change's yaw moment is its arm (kN -> N).
        let arms = car.yaw_arms_m(0.0);
        for i in 0..4 {
            let expected = arms[i] * 1000.0 / car.yaw_inertia_kgm2;
            assert!(
                (m.a[(1, 2 + i)] - expected).abs() < 1e-9 * expected.abs() + 1e-12,
                "{name} wheel {i}"
            );
        }
    }
}

#[test]
fn the_actuators_lag_like_first_order_systems() {
    let car = Car::of(&vehicle("sedan"));
    let op = OperatingPoint {
        time_constant_s: [0.05, 0.05, 0.02, 0.0],
        ..cornering_and_braking(&car)
    };
    let dt = 0.01;
    let d = model::discretise(&model::continuous(&car, &op), dt);
    for (i, tau) in op.time_constant_s.iter().enumerate() {
        let phi = (-dt / tau.max(model::MIN_TIME_CONSTANT_S)).exp();
        assert!((d.ad[(2 + i, 2 + i)] - phi).abs() < 1e-12, "wheel {i}");
        assert!((d.bd[(2 + i, i)] - (1.0 - phi)).abs() < 1e-12, "wheel {i}");
    }
    // A command reaches the yaw rate only through the lag: after one period of a 50 ms
    // lag, less than a lag-free actuator would give.
    let fast = model::discretise(
        &model::continuous(
            &car,
            &OperatingPoint {
                time_constant_s: [0.0; 4],
                ..op
            },
        ),
        dt,
    );
    assert!(d.bd[(1, 0)].abs() < 0.5 * fast.bd[(1, 0)].abs());
}
