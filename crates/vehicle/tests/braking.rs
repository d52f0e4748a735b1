//! Invariant: straight braking passes the brake torque to the road as long as the road can
//! carry it, and locks the wheels only when it cannot; a stopped car with its brakes on stays
//! stopped; coasting decelerates by rolling resistance plus drag.
//!
//! References and tolerances:
//! - Below the road's limit (torque at each wheel a share of `mu mu_x,peak(Fz) Fz R_e`, with
//!   the steady braking load transfer `m a h / L` and the tire's own peak `mu_x,peak`), each
//!   wheel's torque reaches the road through its effective rolling radius R_e (Fx's lever
//!   in the plant), so `a_x = -(sum T / R_e + F_rr + D) / (m + sum I_w / R_e^2)` (rolling
//!   resistance F_rr, drag D; the wheels spinning down at a_x / R_e add their inertia).
//!   Within 1 % (measured |error| <= 0.13 %), averaged over 0.6-1.2 s (after the 50 ms brake
//!   lag, over the pitch transient). At 90 % of the limit (mu = 0.3) the car brakes at
//!   0.85-0.95 of the tires' peak `mu g` (measured 0.920 seed car, 0.932 sedan, 0.920
//!   ev_awd) and no wheel
//!   locks. At mu = 1 the test stays at 50 %: from 80 % on, the pitch overshoots the steady
//!   load transfer (the brakes build up in 50 ms, the pitch mode is ~1.3 Hz) and the
//!   unloaded rear wheels run past their peak slip for a moment, and the seed car's front
//!   brakes reach their 1500 N*m limit.
//! - Above the limit (130 %), the wheels lock: each reaches exactly 0 rad/s within 0.7 s
//!   and reads exactly 0 at every later step (no chatter), the slip goes to -1 and the car
//!   decelerates at the tires' sliding friction `sum |Fx(kappa = -1, Fz, mu)| / m` (plus
//!   drag), within 2 % (measured 0.00 %). (Found by this test: the wheels chattered between
//!   0 and 0.4 rad/s; fixed in the plant by locking a wheel that would stop within a step.)
//! - Stopped: from rest with the brakes on, nothing moves (exactly). At standstill each tire
//!   is a carcass spring `C_kappa / sigma_kappa`: braked to a stop on a flat road the car
//!   rocks back by the springs' deflection under the braking force (seed car 6.3 mm for
//!   6.2 mm, sedan 15.8 mm for 16.4 mm, ev_awd 19.0 mm for 18.9 mm; within 25 %) and then
//!   moves less than 0.1 mm in 2 s (measured 1e-9 m, 7e-9 m and 7e-9 m). On a 10 % grade
//!   with brakes that hold, it settles downhill by the deflection under `m g sin(grade)`
//!   (0.86 / 2.86 / 3.38 mm for 0.85 / 2.85 / 3.34 mm; within 10 %) and stays (< 0.1 mm in
//!   4 s). (Found by this test: the car crept downhill
//!   at 5 mm/s, the tire being a damper without static stiffness below VXLOW; fixed.)
//! - Coast-down: `a_x = -(c_rr m g + 0.5 rho CdA v^2) / m` (c_rr: the seed PAC89 file's
//!   ROLLING_RESISTANCE 0.010; the sedan's PAC2002 file has none, so the preset's
//!   `rolling_resistance_fallback` 0.012, as ev_awd's) within 5 % (measured -2.3 ... -3.6 %,
//!   the most on ev_awd with its heavier spinning parts); refined with the
//!   rolling-resistance moment (`c Fz R0` for PAC89, `c Fz R_e` for the fallback) acting
//!   through R_e and the wheels' spin inertia as extra mass (both 2-3 %), within 1 %
//!   (measured |error| <= 0.03 %).

use yawlab_tire::{SlipMode, TireInput, TireModel};
use yawlab_vehicle::{load_vehicle, Road, Vehicle, VehicleInput, VehicleOutputs, GRAVITY_MPS2};

const PRESETS: [&str; 3] = ["seed_car", "sedan", "ev_awd"];
const DT_S: f64 = 1e-3;

fn lever_radius(vehicle: &Vehicle, i: usize, fz: f64) -> f64 {
    // Fx's lever in the plant is the effective rolling radius (see plant.rs).
    vehicle.tire(i).effective_rolling_radius_m(fz, 0.0)
}

/// Rolling resistance of a preset's tires: the coefficient, and whether its moment's lever
/// is the unloaded radius (PAC89: `My = -c Fz R0`) or the effective rolling radius (the
/// plant's fallback for files without one: `My = -c Fz R_e`).
fn rolling_resistance(name: &str, vehicle: &Vehicle) -> (f64, bool) {
    match name {
        // seed_car_pac89.tir: ROLLING_RESISTANCE = 0.010
        "seed_car" => (0.010, true),
        _ => (vehicle.params().tires.rolling_resistance_fallback, false),
    }
}

/// Longitudinal carcass stiffness of the four tires together at the static loads, N/m: each
/// tire at standstill is a spring `C_kappa / sigma_kappa` (slip stiffness over relaxation
/// length).
fn carcass_stiffness(vehicle: &Vehicle) -> f64 {
    let loads = vehicle.static_loads_n();
    (0..4)
        .map(|i| {
            let t = vehicle.tire(i);
            t.slip_stiffness(loads[i]).longitudinal_n
                / t.relaxation_lengths(loads[i]).longitudinal_m
        })
        .sum()
}

/// Brake torques at `share` of what the road carries at each wheel with the steady braking
/// load transfer of the deceleration they make (fixed point), and that deceleration.
fn torques_at_share_of_limit(vehicle: &Vehicle, mu: f64, share: f64) -> ([f64; 4], f64) {
    let p = vehicle.params();
    let (m, h, l) = (
        p.mass.mass_kg,
        p.geometry.cg_height_m,
        p.geometry.wheelbase_m,
    );
    let st = vehicle.static_loads_n();
    let mut decel = 0.0;
    let mut torque = [0.0; 4];
    for _ in 0..60 {
        let transfer = m * decel * h / l / 2.0;
        let mut force = 0.0;
        for i in 0..4 {
            let fz = if i < 2 {
                st[i] + transfer
            } else {
                st[i] - transfer
            };
            let carried = mu * vehicle.tire(i).peak_friction(fz).mu_x * fz;
            torque[i] = share * carried * lever_radius(vehicle, i, fz);
            force += share * carried;
        }
        decel = force / m;
    }
    (torque, decel)
}

/// Deceleration the brake torques, rolling resistance and drag make at one instant (module
/// documentation), m/s^2 (negative).
fn torque_deceleration(
    vehicle: &Vehicle,
    (c_rr, lever_r0): (f64, bool),
    torque: &[f64; 4],
    o: &VehicleOutputs,
) -> f64 {
    let p = vehicle.params();
    let mut force = o.drag_n;
    let mut mass = p.mass.mass_kg;
    for (i, torque) in torque.iter().enumerate() {
        let tire = vehicle.tire(i);
        let fz = o.wheels.fz_n[i];
        let rl = lever_radius(vehicle, i, fz);
        let re = tire.effective_rolling_radius_m(fz, o.wheels.speed_radps[i]);
        let lever = if lever_r0 {
            tire.unloaded_radius_m()
        } else {
            re
        };
        force += torque / rl + c_rr * fz * lever / rl;
        // The wheel spins down at a_x / R_e; its inertia acts through R_e too.
        mass += p.wheels.spin_inertia_kgm2 / (re * rl);
    }
    -force / mass
}

#[test]
fn brake_torque_below_the_road_limit_decelerates_as_the_torques_ask() {
    for name in PRESETS {
        let vehicle = load_vehicle(name).unwrap();
        let c_rr = rolling_resistance(name, &vehicle);
        for (mu, share) in [(1.0, 0.5), (0.3, 0.9)] {
            let road = Road::uniform(mu);
            let (torque, _) = torques_at_share_of_limit(&vehicle, mu, share);
            let input = VehicleInput {
                brake_torque_nm: torque,
                ..VehicleInput::default()
            };
            let mut s = vehicle.initial_state(20.0, 0.0, 0.0, 0.0);
            let (mut sum_ax, mut sum_pred, mut sum_peak, mut n) = (0.0, 0.0, 0.0, 0.0);
            for k in 1..=1200 {
                vehicle.step(&mut s, &input, &road, DT_S);
                for i in 0..4 {
                    let rolling = s.vx_mps / vehicle.tire(i).unloaded_radius_m();
                    assert!(
                        s.wheel_speed_radps[i] > 0.5 * rolling,
                        "{name} mu {mu}: wheel {i} locks at {:.3} s ({} rad/s, free rolling {rolling})",
                        s.time_s,
                        s.wheel_speed_radps[i]
                    );
                }
                if k > 600 {
                    let o = vehicle.outputs(&s, &input, &road);
                    sum_ax += o.ax_mps2;
                    sum_pred += torque_deceleration(&vehicle, c_rr, &torque, &o);
                    sum_peak += (0..4)
                        .map(|i| {
                            mu * vehicle.tire(i).peak_friction(o.wheels.fz_n[i]).mu_x
                                * o.wheels.fz_n[i]
                        })
                        .sum::<f64>()
                        / vehicle.params().mass.mass_kg;
                    n += 1.0;
                }
            }
            let (ax, pred, peak) = (sum_ax / n, sum_pred / n, sum_peak / n);
            eprintln!(
                "{name} mu {mu}, {:.0} % of the limit: a_x {ax:.4} m/s^2, from the torques {pred:.4} ({:+.2} %), \
                 {:.3} of the peak mu g",
                100.0 * share,
                100.0 * (ax / pred - 1.0),
                -ax / peak
            );
            assert!(
                (ax / pred - 1.0).abs() < 0.01,
                "{name} mu {mu}: a_x {ax} vs {pred}"
            );
            if share > 0.8 {
                assert!(
                    (0.85..0.95).contains(&(-ax / peak)),
                    "{name} mu {mu}: {} of the peak",
                    -ax / peak
                );
            }
        }
    }
}

/// Brake at 130 % of the road's limit at mu = 0.3 from 20 m/s: the states of every step.
fn brake_above_the_limit(vehicle: &Vehicle) -> (Vec<yawlab_vehicle::VehicleState>, VehicleInput) {
    let road = Road::uniform(0.3);
    let (torque, _) = torques_at_share_of_limit(vehicle, 0.3, 1.3);
    let input = VehicleInput {
        brake_torque_nm: torque,
        ..VehicleInput::default()
    };
    let mut s = vehicle.initial_state(20.0, 0.0, 0.0, 0.0);
    let mut states = Vec::new();
    for _ in 0..1500 {
        vehicle.step(&mut s, &input, &road, DT_S);
        states.push(s);
    }
    (states, input)
}

#[test]
fn above_the_road_limit_the_car_slides_at_the_sliding_friction() {
    for name in PRESETS {
        let vehicle = load_vehicle(name).unwrap();
        let road = Road::uniform(0.3);
        let (states, input) = brake_above_the_limit(&vehicle);
        let s = states[1199];
        let o = vehicle.outputs(&s, &input, &road);
        let sliding: f64 = (0..4)
            .map(|i| {
                vehicle
                    .tire(i)
                    .evaluate(
                        &TireInput {
                            fz_n: o.wheels.fz_n[i],
                            kappa: -1.0,
                            vx_mps: s.vx_mps,
                            mu: 0.3,
                            ..TireInput::default()
                        },
                        SlipMode::Combined,
                    )
                    .fx_n
            })
            .sum();
        let expected = (sliding - o.drag_n) / vehicle.params().mass.mass_kg;
        eprintln!(
            "{name} mu 0.3, 130 % of the limit, at 1.2 s: kappa {:.4?}, wheel speeds {:.3?} rad/s, a_x {:.4}, sliding {expected:.4} ({:+.2} %)",
            o.wheels.kappa,
            s.wheel_speed_radps,
            o.ax_mps2,
            100.0 * (o.ax_mps2 / expected - 1.0)
        );
        assert!(
            o.wheels.kappa.iter().all(|k| *k < -0.98),
            "{name}: the wheels slide"
        );
        assert!(
            s.wheel_speed_radps
                .iter()
                .all(|w| *w < 0.02 * s.vx_mps / 0.3),
            "{name}: the wheels (nearly) stop: {:?}",
            s.wheel_speed_radps
        );
        assert!(
            (o.ax_mps2 / expected - 1.0).abs() < 0.02,
            "{name}: a_x {} vs {expected}",
            o.ax_mps2
        );
    }
}

#[test]
fn above_the_road_limit_the_wheels_lock_and_stay_locked() {
    for name in PRESETS {
        let vehicle = load_vehicle(name).unwrap();
        let (states, _) = brake_above_the_limit(&vehicle);
        for i in 0..4 {
            let first = states.iter().position(|s| s.wheel_speed_radps[i] == 0.0);
            let Some(first) = first else {
                let min = states
                    .iter()
                    .map(|s| s.wheel_speed_radps[i])
                    .fold(f64::MAX, f64::min);
                panic!("{name}: wheel {i} never locks (lowest spin {min} rad/s)");
            };
            assert!(first < 700, "{name}: wheel {i} locks late, at step {first}");
            for s in &states[first..] {
                assert_eq!(
                    s.wheel_speed_radps[i], 0.0,
                    "{name}: wheel {i} unlocks at {:.3} s",
                    s.time_s
                );
            }
        }
    }
}

#[test]
fn a_car_at_rest_with_its_brakes_on_does_not_move() {
    for name in PRESETS {
        let vehicle = load_vehicle(name).unwrap();
        let road = Road::uniform(1.0);
        let start = vehicle.initial_state(0.0, 3.0, -2.0, 0.5);
        let mut s = start;
        let input = VehicleInput {
            brake_torque_nm: [500.0; 4],
            ..VehicleInput::default()
        };
        for _ in 0..5000 {
            vehicle.step(&mut s, &input, &road, DT_S);
        }
        let moved = yawlab_vehicle::VehicleState {
            time_s: start.time_s,
            brake_torque_nm: start.brake_torque_nm,
            ..s
        };
        assert_eq!(
            moved, start,
            "{name}: only time and the brake torque change"
        );
    }
}

#[test]
fn a_car_braked_to_a_stop_stays_stopped() {
    for name in PRESETS {
        let vehicle = load_vehicle(name).unwrap();
        let road = Road::uniform(1.0);
        let (torque, _) = torques_at_share_of_limit(&vehicle, 1.0, 0.5);
        let input = VehicleInput {
            brake_torque_nm: torque,
            ..VehicleInput::default()
        };
        let mut s = vehicle.initial_state(20.0, 0.0, 0.0, 0.0);
        let mut stopped_at = None;
        for k in 0..12_000 {
            vehicle.step(&mut s, &input, &road, DT_S);
            if stopped_at.is_none() && s.wheel_speed_radps.iter().all(|w| *w == 0.0) {
                stopped_at = Some((k, s.x_m));
            }
            if let Some((k0, _)) = stopped_at {
                if k == k0 + 4000 {
                    break;
                }
            }
        }
        let (k0, x_stop) = stopped_at.unwrap_or_else(|| panic!("{name}: never stopped"));
        let settled = s;
        for _ in 0..2000 {
            vehicle.step(&mut s, &input, &road, DT_S);
            assert!(
                s.wheel_speed_radps.iter().all(|w| *w == 0.0),
                "{name}: wheels stay locked"
            );
        }
        // While braking, the carcass springs carry the braking force: the car stands that
        // far ahead of the contact patches when the wheels stop, and rocks back by about
        // that much as the springs unload.
        let braking_force: f64 = (0..4)
            .map(|i| torque[i] / lever_radius(&vehicle, i, vehicle.static_loads_n()[i]))
            .sum();
        let deflection = braking_force / carcass_stiffness(&vehicle);
        let rocked = x_stop - settled.x_m;
        eprintln!(
            "{name}: stopped at {:.3} s at x {x_stop:.4} m, rocked back {rocked:.4} m (carcass deflection \
             under the braking force {deflection:.4} m), then moved {:.2e} m in 2 s",
            k0 as f64 * DT_S,
            s.x_m - settled.x_m
        );
        assert!(
            (rocked / deflection - 1.0).abs() < 0.25,
            "{name}: rocked back {rocked} m, the carcass deflection is {deflection} m"
        );
        assert!(
            (s.x_m - settled.x_m).abs() < 1e-4 && s.vx_mps.abs() < 1e-4,
            "{name}: creeps"
        );
    }
}

#[test]
fn a_braked_car_stays_stopped_on_a_grade() {
    for name in PRESETS {
        let vehicle = load_vehicle(name).unwrap();
        let mut road = Road::uniform(1.0);
        road.grade_rad = 0.1;
        // m g sin(0.1) R_e / 4 is about 80-160 N*m per wheel: 500 N*m hold it three times over.
        let input = VehicleInput {
            brake_torque_nm: [500.0; 4],
            ..VehicleInput::default()
        };
        let mut s = vehicle.initial_state(0.0, 0.0, 0.0, 0.0);
        for _ in 0..1000 {
            vehicle.step(&mut s, &input, &road, DT_S);
        }
        let settled = s;
        for _ in 0..4000 {
            vehicle.step(&mut s, &input, &road, DT_S);
            assert!(
                s.wheel_speed_radps.iter().all(|w| *w == 0.0),
                "{name}: wheels held"
            );
        }
        // The carcass springs take the downhill weight component: the car settles that far
        // downhill (-x) and stays.
        let weight = vehicle.params().mass.mass_kg * GRAVITY_MPS2;
        let deflection = weight * road.grade_rad.sin() / carcass_stiffness(&vehicle);
        eprintln!(
            "{name}: 10 % grade: settled at x {:.5} m in 1 s (carcass deflection under m g sin(grade) {:.5} m), \
             then moved {:.2e} m in 4 s",
            settled.x_m,
            -deflection,
            s.x_m - settled.x_m
        );
        assert!(
            (settled.x_m / -deflection - 1.0).abs() < 0.1,
            "{name}: settled at {} m",
            settled.x_m
        );
        assert!(
            (s.x_m - settled.x_m).abs() < 1e-4,
            "{name}: creeps {} m",
            s.x_m - settled.x_m
        );
    }
}

#[test]
fn coast_down_decelerates_by_rolling_resistance_and_drag() {
    for name in PRESETS {
        let vehicle = load_vehicle(name).unwrap();
        let p = vehicle.params();
        let c_rr = rolling_resistance(name, &vehicle);
        let road = Road::uniform(1.0);
        let input = VehicleInput::default();
        for v0 in [25.0, 10.0] {
            let mut s = vehicle.initial_state(v0, 0.0, 0.0, 0.0);
            // 1.5 s for the wheel-spin and pitch transients of the start to die out.
            for _ in 0..1500 {
                vehicle.step(&mut s, &input, &road, DT_S);
            }
            let o = vehicle.outputs(&s, &input, &road);
            let m = p.mass.mass_kg;
            let drag =
                0.5 * p.aero.air_density_kg_per_m3 * p.aero.drag_area_m2 * s.vx_mps * s.vx_mps;
            assert!((o.drag_n / drag - 1.0).abs() < 1e-12);
            let simple = -(c_rr.0 * m * GRAVITY_MPS2 + drag) / m;
            let refined = torque_deceleration(&vehicle, c_rr, &[0.0; 4], &o);
            eprintln!(
                "{name} coasting at {:.2} m/s: a_x {:.5} m/s^2, (c_rr m g + D) / m {simple:.5} ({:+.2} %), refined {refined:.5} ({:+.2} %)",
                s.vx_mps,
                o.ax_mps2,
                100.0 * (o.ax_mps2 / simple - 1.0),
                100.0 * (o.ax_mps2 / refined - 1.0)
            );
            assert!((o.ax_mps2 / simple - 1.0).abs() < 0.05, "{name} {v0} m/s");
            assert!((o.ax_mps2 / refined - 1.0).abs() < 0.01, "{name} {v0} m/s");
        }
    }
}
