//! The linear single-track model: closed-form steady state against the state-space
//! matrices, the zero-order-hold discretisation against the continuous solution, and the
//! presets' cornering stiffnesses and understeer.

use nalgebra::{Matrix2, SMatrix, Vector2};
use yawlab_vehicle::bicycle::{SingleTrack, YAW_RATE_BOUND_FACTOR};
use yawlab_vehicle::{load_vehicle, load_vehicle_parts, preset_names, GRAVITY_MPS2};

fn preset(name: &str) -> SingleTrack {
    SingleTrack::from_vehicle(&load_vehicle(name).unwrap_or_else(|e| panic!("{e}")))
}

/// A made-up oversteering car (rear axle softer than the weight split asks for).
fn oversteering() -> SingleTrack {
    SingleTrack {
        mass_kg: 1200.0,
        yaw_inertia_kgm2: 1800.0,
        lf_m: 1.0,
        lr_m: 1.6,
        cf_n_per_rad: 120_000.0,
        cr_n_per_rad: 60_000.0,
        steering_ratio: 15.0,
    }
}

fn models() -> Vec<(String, SingleTrack)> {
    let mut v: Vec<(String, SingleTrack)> = preset_names()
        .iter()
        .map(|n| (n.to_string(), preset(n)))
        .collect();
    v.push(("oversteering".into(), oversteering()));
    v
}

fn rel_close(a: f64, b: f64, tol: f64) -> bool {
    (a - b).abs() <= tol * a.abs().max(b.abs()).max(f64::MIN_POSITIVE)
}

fn mat_close<const R: usize, const C: usize>(
    a: &SMatrix<f64, R, C>,
    b: &SMatrix<f64, R, C>,
    tol: f64,
) -> bool {
    (a - b).norm() <= tol * a.norm().max(b.norm())
}

#[test]
fn new_and_from_vehicle_agree() {
    for name in preset_names() {
        let (params, front, rear) = load_vehicle_parts(name).unwrap();
        let a = SingleTrack::new(&params, &front, &rear);
        let b = preset(name);
        assert_eq!(a.mass_kg, params.mass.mass_kg);
        assert_eq!(a.yaw_inertia_kgm2, params.mass.yaw_inertia_kgm2);
        assert_eq!(a.lr_m, params.geometry.cg_to_rear_axle_m);
        assert!(rel_close(
            a.lf_m + a.lr_m,
            params.geometry.wheelbase_m,
            1e-15
        ));
        assert_eq!(a.steering_ratio, params.steering.ratio);
        // from_vehicle folds the kinematics in: C / (1 - C lambda) per axle, lambda = 0
        // without them.
        let vehicle = yawlab_vehicle::load_vehicle(name).unwrap();
        let [lf, lr] = vehicle.steady_kinematic_steer_rad_per_n();
        let cf = a.cf_n_per_rad / (1.0 - a.cf_n_per_rad * lf);
        let cr = a.cr_n_per_rad / (1.0 - a.cr_n_per_rad * lr);
        assert!(rel_close(cf, b.cf_n_per_rad, 1e-12), "{name}");
        assert!(rel_close(cr, b.cr_n_per_rad, 1e-12), "{name}");
    }
}

#[test]
fn seed_car_cornering_stiffness_is_the_pac89_bcd_at_the_static_loads() {
    let st = preset("seed_car");
    // Seed paper, Table 1.
    let (m, l, lr) = (980.0, 2.443, 1.460);
    let lf = l - lr;
    let fz_front_kn = m * GRAVITY_MPS2 * lr / l / 2.0 / 1000.0;
    let fz_rear_kn = m * GRAVITY_MPS2 * lf / l / 2.0 / 1000.0;
    // PAC89: BCD = a3 sin(2 atan(Fz / a4)) in N/deg with Fz in kN (zero camber).
    let (a3, a4) = (3036.0, 12.8);
    let per_rad = 180.0 / std::f64::consts::PI;
    let bcd = |fz_kn: f64| a3 * (2.0 * (fz_kn / a4).atan()).sin() * per_rad;
    let cf = 2.0 * bcd(fz_front_kn);
    let cr = 2.0 * bcd(fz_rear_kn);
    assert!(
        rel_close(st.cf_n_per_rad, cf, 1e-9),
        "{} vs {cf}",
        st.cf_n_per_rad
    );
    assert!(
        rel_close(st.cr_n_per_rad, cr, 1e-9),
        "{} vs {cr}",
        st.cr_n_per_rad
    );
    assert!(rel_close(st.lf_m, lf, 1e-12));
    assert_eq!(st.lr_m, lr);
}

#[test]
fn understeer_gradient_formula() {
    for (name, st) in models() {
        let l = st.lf_m + st.lr_m;
        let u = st.mass_kg / l * (st.lr_m / st.cf_n_per_rad - st.lf_m / st.cr_n_per_rad);
        // Relative to the terms that cancel (the bmw_320i's tire has a cornering stiffness
        // proportional to load: its U is nearly zero).
        let scale = st.mass_kg / l * (st.lr_m / st.cf_n_per_rad + st.lf_m / st.cr_n_per_rad);
        let close = |a: f64, b: f64, tol: f64| (a - b).abs() <= tol * scale;
        assert!(
            close(st.understeer_gradient_rad_per_mps2(), u, 1e-14),
            "{name}"
        );
        assert!(rel_close(st.wheelbase_m(), l, 1e-15), "{name}");
        // Equivalent form: U = (W_f / C_f - W_r / C_r) / g with the axle weights W.
        let wf = st.mass_kg * st.lr_m / l;
        let wr = st.mass_kg * st.lf_m / l;
        let u2 = wf / st.cf_n_per_rad - wr / st.cr_n_per_rad;
        assert!(
            close(st.understeer_gradient_rad_per_mps2(), u2, 1e-12),
            "{name}"
        );
    }
}

#[test]
fn every_preset_understeers() {
    for name in preset_names() {
        let st = preset(name);
        let u = st.understeer_gradient_rad_per_mps2();
        assert!(u > 0.0, "{name}: U = {u} rad/(m/s^2)");
        let v_char = st.characteristic_speed_mps().unwrap();
        assert!(v_char > 0.0 && v_char.is_finite(), "{name}");
        assert!(st.critical_speed_mps().is_none(), "{name}");
    }
    let over = oversteering();
    assert!(over.understeer_gradient_rad_per_mps2() < 0.0);
    assert!(over.characteristic_speed_mps().is_none());
    assert!(over.critical_speed_mps().is_some());
}

#[test]
fn continuous_steady_state_matches_the_closed_form() {
    for (name, st) in models() {
        let speeds: Vec<f64> = match st.critical_speed_mps() {
            // Stay clear of the singular critical speed.
            Some(v_crit) => vec![1.0, 5.0, 0.5 * v_crit, 0.9 * v_crit],
            None => vec![1.0, 5.0, 15.0, 30.0, 50.0, 70.0],
        };
        for vx in speeds {
            for delta in [0.02, -0.05] {
                let (a, b) = st.continuous(vx);
                let u = Vector2::new(delta, 0.0);
                let x = a.lu().solve(&(-(b * u))).unwrap();
                let r = st.steady_state_yaw_rate_radps(vx, delta);
                let beta = st.steady_state_sideslip_rad(vx, delta);
                assert!(rel_close(x[1], r, 1e-12), "{name} {vx}: {} vs {r}", x[1]);
                assert!(
                    rel_close(x[0] / vx, beta, 1e-12),
                    "{name} {vx}: {} vs {beta}",
                    x[0] / vx
                );
                let ss = st.steady_state(vx, u).unwrap();
                assert!((ss - x).norm() <= 1e-12 * x.norm(), "{name} {vx}");
                assert!(rel_close(st.yaw_rate_gain(vx) * delta, r, 1e-15));
                assert!(rel_close(
                    st.lateral_acceleration_gain(vx) * delta,
                    vx * r,
                    1e-15
                ));
            }
        }
    }
}

#[test]
fn continuous_matrices_are_the_iso_equations() {
    for (name, st) in models() {
        let vx = 20.0;
        let (a, b) = st.continuous(vx);
        let (vy, r, delta, mz) = (0.31, -0.17, 0.04, 750.0);
        let fy_f = st.cf_n_per_rad * (delta - (vy + st.lf_m * r) / vx);
        let fy_r = -st.cr_n_per_rad * (vy - st.lr_m * r) / vx;
        let vy_dot = (fy_f + fy_r) / st.mass_kg - vx * r;
        let r_dot = (st.lf_m * fy_f - st.lr_m * fy_r + mz) / st.yaw_inertia_kgm2;
        let x_dot = a * Vector2::new(vy, r) + b * Vector2::new(delta, mz);
        assert!(rel_close(x_dot[0], vy_dot, 1e-13), "{name}");
        assert!(rel_close(x_dot[1], r_dot, 1e-13), "{name}");
    }
}

#[test]
fn steering_left_turns_left() {
    for name in preset_names() {
        let st = preset(name);
        let delta = 0.03;
        for vx in [5.0, 20.0, 40.0] {
            assert!(
                st.steady_state_yaw_rate_radps(vx, delta) > 0.0,
                "{name} {vx}"
            );
        }
        // Sideslip beta = v_y / v_x: positive at low speed (the CG velocity points further
        // into the turn than the heading), changing sign at sqrt(l_r C_r L / (m l_f)).
        let l = st.wheelbase_m();
        let v0 = (st.lr_m * st.cr_n_per_rad * l / (st.mass_kg * st.lf_m)).sqrt();
        assert!(
            st.steady_state_sideslip_rad(0.5 * v0, delta) > 0.0,
            "{name}"
        );
        assert!(
            st.steady_state_sideslip_rad(v0, delta).abs() < 1e-15,
            "{name}"
        );
        assert!(
            st.steady_state_sideslip_rad(1.5 * v0, delta) < 0.0,
            "{name}"
        );
        // Kinematic limit at low speed: r = v delta / L, beta = delta l_r / L.
        let v = 0.01;
        assert!(rel_close(
            st.steady_state_yaw_rate_radps(v, delta),
            v * delta / l,
            1e-6
        ));
        assert!(rel_close(
            st.steady_state_sideslip_rad(v, delta),
            delta * st.lr_m / l,
            1e-6
        ));
    }
}

#[test]
fn characteristic_speed_has_the_largest_yaw_rate_gain() {
    for name in preset_names() {
        let st = preset(name);
        let v = st.characteristic_speed_mps().unwrap();
        let g = st.yaw_rate_gain(v);
        // There the vehicle needs twice the Ackermann steer: r / delta = v / (2 L).
        assert!(rel_close(g, v / (2.0 * st.wheelbase_m()), 1e-12), "{name}");
        assert!(st.yaw_rate_gain(0.95 * v) < g && st.yaw_rate_gain(1.05 * v) < g);
    }
}

#[test]
fn oversteering_model_loses_stability_at_the_critical_speed() {
    let st = oversteering();
    let v_crit = st.critical_speed_mps().unwrap();
    let stable = |vx: f64| {
        let (a, _) = st.continuous(vx);
        // 2x2: stable when trace < 0 and det > 0.
        a.trace() < 0.0 && a.determinant() > 0.0
    };
    assert!(stable(0.95 * v_crit));
    assert!(!stable(1.05 * v_crit));
    let (a, _) = st.continuous(v_crit);
    let scale = a.norm() * a.norm();
    assert!(a.determinant().abs() < 1e-12 * scale);
}

/// x' = A x + B u by RK4 with `n` steps over `t`.
fn rk4(
    a: &Matrix2<f64>,
    b: &Matrix2<f64>,
    x0: Vector2<f64>,
    u: Vector2<f64>,
    t: f64,
    n: usize,
) -> Vector2<f64> {
    let f = |x: &Vector2<f64>| a * x + b * u;
    let h = t / n as f64;
    let mut x = x0;
    for _ in 0..n {
        let k1 = f(&x);
        let k2 = f(&(x + k1 * (h / 2.0)));
        let k3 = f(&(x + k2 * (h / 2.0)));
        let k4 = f(&(x + k3 * h));
        x += (k1 + k2 * 2.0 + k3 * 2.0 + k4) * (h / 6.0);
    }
    x
}

#[test]
fn discrete_steps_match_the_continuous_solution() {
    for (name, st) in models() {
        for vx in [3.0, 20.0] {
            let (a, b) = st.continuous(vx);
            let (ad, bd) = st.discrete(vx, 0.01);
            let x0 = Vector2::new(0.3, -0.1);
            let u = Vector2::new(0.02, 400.0);
            let steps = 100;
            let t = 0.01 * steps as f64;
            let mut x = x0;
            for _ in 0..steps {
                x = ad * x + bd * u;
            }
            // Matrix exponential solution over the whole time: from the augmented system
            // [x; u]' = [[A, B], [0, 0]] [x; u].
            let mut m = SMatrix::<f64, 4, 4>::zeros();
            m.fixed_view_mut::<2, 2>(0, 0).copy_from(&(a * t));
            m.fixed_view_mut::<2, 2>(0, 2).copy_from(&(b * t));
            let e = m.exp();
            let exact = e.fixed_view::<2, 2>(0, 0) * x0 + e.fixed_view::<2, 2>(0, 2) * u;
            assert!(
                (x - exact).norm() <= 1e-9 * exact.norm(),
                "{name} {vx}: {x} vs {exact}"
            );
            // A fine RK4 integration of the continuous model.
            let fine = rk4(&a, &b, x0, u, t, 20_000);
            assert!(
                (x - fine).norm() <= 1e-9 * fine.norm(),
                "{name} {vx}: {x} vs {fine}"
            );
        }
    }
}

#[test]
fn zero_order_hold_tends_to_euler_for_small_steps() {
    for (name, st) in models() {
        let vx = 15.0;
        let (a, b) = st.continuous(vx);
        let (ad, bd) = st.discrete(vx, 0.0);
        assert_eq!(ad, Matrix2::identity(), "{name}");
        assert_eq!(bd, Matrix2::zeros(), "{name}");
        let mut previous = f64::INFINITY;
        for dt in [1e-3, 1e-4, 1e-5, 1e-6] {
            let (ad, bd) = st.discrete(vx, dt);
            let euler_a = Matrix2::identity() + a * dt;
            let euler_b = b * dt;
            // The remainders are the second-order terms A^2 dt^2 / 2 and A B dt^2 / 2.
            let rest_a = (ad - euler_a) / (dt * dt);
            let rest_b = (bd - euler_b) / (dt * dt);
            let tol = 10.0 * a.norm() * dt;
            if dt <= 1e-4 {
                assert!(mat_close(&rest_a, &(a * a / 2.0), tol), "{name} {dt}");
                assert!(mat_close(&rest_b, &(a * b / 2.0), tol), "{name} {dt}");
            }
            let error = (ad - euler_a).norm() / (a * dt).norm();
            assert!(error < previous, "{name} {dt}");
            previous = error;
        }
        assert!(previous < 1e-4, "{name}: {previous}");
    }
}

#[test]
fn yaw_rate_reference_is_bounded_by_friction() {
    let st = preset("seed_car");
    let vx = 20.0;
    let mu = 0.8;
    let bound = YAW_RATE_BOUND_FACTOR * mu * GRAVITY_MPS2 / vx;
    assert_eq!(YAW_RATE_BOUND_FACTOR, 0.85);
    // Small steer: the linear steady state.
    let small = 0.2 * bound / st.yaw_rate_gain(vx);
    assert_eq!(
        st.yaw_rate_reference_radps(vx, small, mu),
        st.steady_state_yaw_rate_radps(vx, small)
    );
    // Large steer either way: the bound, with the sign of the steer.
    let large = 3.0 * bound / st.yaw_rate_gain(vx);
    assert!(rel_close(
        st.yaw_rate_reference_radps(vx, large, mu),
        bound,
        1e-15
    ));
    assert!(rel_close(
        st.yaw_rate_reference_radps(vx, -large, mu),
        -bound,
        1e-15
    ));
    // Lower friction, lower bound.
    assert!(
        st.yaw_rate_reference_radps(vx, large, 0.3) < st.yaw_rate_reference_radps(vx, large, mu)
    );
    assert_eq!(st.yaw_rate_reference_radps(vx, large, 0.0), 0.0);
    assert_eq!(st.yaw_rate_reference_radps(0.0, large, mu), 0.0);
}

#[test]
#[should_panic(expected = "forward speed > 0")]
fn continuous_refuses_standstill() {
    let _ = oversteering().continuous(0.0);
}

#[test]
#[should_panic(expected = "time step")]
fn discrete_refuses_a_negative_step() {
    let _ = oversteering().discrete(10.0, -1e-3);
}
