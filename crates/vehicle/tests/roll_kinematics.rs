//! Roll steer (`suspension.roll_steer_front` / `_rear`): a steer `eps phi` per axle, so at a
//! fixed road-wheel angle the steady yaw rate of the single-track model scales by
//! `(delta + eps_f phi - eps_r phi) / delta` (front and rear steer enter as their difference).
//!
//! Camber from body roll (`suspension.camber_per_roll_front` / `_rear`): the tires' camber
//! thrust has the ISO 8855 sign (a wheel leaning to the right, gamma > 0, pushes to the right,
//! Fy < 0, at zero slip; with ISO slip angles `C_alpha = dFy/dalpha < 0` too), and in steady
//! cornering the camber the roll gives changes the yaw rate as the linear single-track model
//! says once each axle's camber force is written as a slip-angle shift:
//! `Fy = C_alpha (alpha + (C_gamma / C_alpha) gamma)`, and since the front slip angle is
//! `beta + l_f r / v - delta`, a shift `e` at the front is a steer `-e`, at the rear a steer
//! `+e`: at a fixed road-wheel angle `delta` the yaw rate scales by `(delta - e_f + e_r) /
//! delta` with `e = (C_gamma / C_alpha) k phi` per axle (`k` the gain, `phi` the steady roll,
//! positive in a left turn). With the gains at zero (every preset) nothing changes, bit for
//! bit.

use yawlab_tire::{SlipMode, Tire, TireInput, TireModel};
use yawlab_vehicle::{load_vehicle_parts, Road, Vehicle, VehicleInput, VehicleState};

fn fy(tire: &Tire, fz_n: f64, alpha_rad: f64, gamma_rad: f64) -> f64 {
    tire.evaluate(
        &TireInput {
            fz_n,
            alpha_rad,
            gamma_rad,
            vx_mps: 22.0,
            ..TireInput::default()
        },
        SlipMode::Combined,
    )
    .fy_n
}

/// (dFy/dgamma, dFy/dalpha) at zero slip and camber `gamma_rad`, central differences.
fn stiffnesses_at(tire: &Tire, fz_n: f64, gamma_rad: f64) -> (f64, f64) {
    let h = 1e-4;
    let g = gamma_rad;
    (
        (fy(tire, fz_n, 0.0, g + h) - fy(tire, fz_n, 0.0, g - h)) / (2.0 * h),
        (fy(tire, fz_n, h, g) - fy(tire, fz_n, -h, g)) / (2.0 * h),
    )
}

fn stiffnesses(tire: &Tire, fz_n: f64) -> (f64, f64) {
    stiffnesses_at(tire, fz_n, 0.0)
}

/// An axle's C_gamma / C_alpha in a steady state: both wheels at their loads and static
/// camber (the left wheel's top outward is a negative ISO inclination).
fn axle_ratio(vehicle: &Vehicle, s: &VehicleState, axle: usize) -> f64 {
    let out = vehicle.outputs(s, &VehicleInput::default(), &Road::uniform(1.0));
    let w = &vehicle.params().wheels;
    let camber = [w.static_camber_front_rad, w.static_camber_rear_rad][axle];
    let (mut cg, mut ca) = (0.0, 0.0);
    for (i, gamma) in [(2 * axle, -camber), (2 * axle + 1, camber)] {
        let (g, a) = stiffnesses_at(vehicle.tire(i), out.wheels.fz_n[i], gamma);
        cg += g;
        ca += a;
    }
    cg / ca
}

fn vehicle(preset: &str, front: f64, rear: f64) -> Vehicle {
    let (mut p, f, r) = load_vehicle_parts(preset).unwrap();
    p.suspension.camber_per_roll_front = front;
    p.suspension.camber_per_roll_rear = rear;
    Vehicle::new(p, f, r).unwrap()
}

fn roll_steering(preset: &str, front: f64, rear: f64) -> Vehicle {
    let (mut p, f, r) = load_vehicle_parts(preset).unwrap();
    p.suspension.roll_steer_front = front;
    p.suspension.roll_steer_rear = rear;
    Vehicle::new(p, f, r).unwrap()
}

/// 6 s at 1 ms of cornering at `v` m/s, road-wheel angle `delta`, the speed held on the
/// driven wheels (all four get the same small P torque: enough here, and the same for every
/// variant compared).
fn corner(vehicle: &Vehicle, v: f64, delta: f64) -> VehicleState {
    let road = Road::uniform(1.0);
    let mut s = vehicle.initial_state(v, 0.0, 0.0, 0.0);
    let mut input = VehicleInput {
        steering_wheel_angle_rad: delta * vehicle.params().steering.ratio,
        ..VehicleInput::default()
    };
    for _ in 0..6000 {
        let torque = 1000.0 * (v - s.vx_mps) + 20.0;
        input.drive_torque_nm = [torque; 4];
        vehicle.step(&mut s, &input, &road, 1e-3);
    }
    s
}

#[test]
fn camber_thrust_has_the_iso_sign_for_every_shipped_preset_tire() {
    for preset in ["seed_car", "sedan", "ev_awd"] {
        let (p, front, rear) = load_vehicle_parts(preset).unwrap();
        let fz = p.mass.mass_kg * 9.81 / 4.0;
        for (axle, tire) in [("front", &front), ("rear", &rear)] {
            let (c_gamma, c_alpha) = stiffnesses(tire, fz);
            assert!(
                c_gamma < 0.0 && c_alpha < 0.0,
                "{preset} {axle}: C_gamma {c_gamma} N/rad, C_alpha {c_alpha} N/rad"
            );
        }
    }
}

#[test]
fn roll_camber_changes_the_steady_yaw_rate_as_the_single_track_model_says() {
    let (v, delta) = (22.0, 0.02);
    let base = vehicle("sedan", 0.0, 0.0);
    let s0 = corner(&base, v, delta);
    // The presets' gains are zero: explicitly zero gains are the same car bit for bit.
    let (p, _, _) = load_vehicle_parts("sedan").unwrap();
    assert_eq!(
        (
            p.suspension.camber_per_roll_front,
            p.suspension.camber_per_roll_rear
        ),
        (0.0, 0.0)
    );
    let preset = yawlab_vehicle::load_vehicle("sedan").unwrap();
    assert_eq!(corner(&preset, v, delta), s0);
    assert!(
        s0.roll_rad > 0.005,
        "a left turn rolls the body right: {}",
        s0.roll_rad
    );
    // Each axle's ratio at the wheels' loads in the steady state.
    let (rf, rr) = (axle_ratio(&base, &s0, 0), axle_ratio(&base, &s0, 1));
    let mut single = [0.0; 2];
    for (kf, kr) in [(0.7, 0.0), (0.0, 0.7), (0.7, 0.4)] {
        let s = corner(&vehicle("sedan", kf, kr), v, delta);
        let (e_f, e_r) = (rf * kf * s.roll_rad, rr * kr * s.roll_rad);
        let predicted = s0.yaw_rate_radps * (delta - e_f + e_r) / delta;
        let change = s.yaw_rate_radps - s0.yaw_rate_radps;
        let predicted_change = predicted - s0.yaw_rate_radps;
        eprintln!(
            "k {kf}/{kr}: yaw rate {:.6} against {:.6} ({:+.2} %), predicted {:+.2} %",
            s.yaw_rate_radps,
            s0.yaw_rate_radps,
            100.0 * change / s0.yaw_rate_radps,
            100.0 * predicted_change / s0.yaw_rate_radps
        );
        if kr == 0.0 || kf == 0.0 {
            // One axle: the model within 10 % (measured: front 8 %, rear 5 %; the rest is
            // the lateral load transfer and the camber's own aligning moment, which the
            // model leaves out). Front camber leans the front tires out of the turn: more
            // understeer; rear camber: less.
            assert!(
                (change / predicted_change - 1.0).abs() < 0.10,
                "{kf}/{kr}: change {change} rad/s, the model's {predicted_change} rad/s"
            );
            assert_eq!(change < 0.0, kf > 0.0, "{kf}/{kr}: {change}");
            single[usize::from(kf == 0.0)] = change / if kf > 0.0 { kf } else { kr };
        } else {
            // Both: the sum of the single-axle changes, each linear in its gain, within
            // 10 % (measured 7 %).
            let sum = single[0] * kf + single[1] * kr;
            assert!(
                (change / sum - 1.0).abs() < 0.10,
                "{kf}/{kr}: change {change} rad/s, the single axles' sum {sum} rad/s"
            );
        }
    }
}

#[test]
fn roll_steer_changes_the_steady_yaw_rate_as_the_single_track_model_says() {
    let (v, delta) = (22.0, 0.02);
    let s0 = corner(&roll_steering("sedan", 0.0, 0.0), v, delta);
    for (ef, er) in [(-0.1, 0.0), (0.0, 0.1), (0.05, -0.05)] {
        let car = roll_steering("sedan", ef, er);
        let s = corner(&car, v, delta);
        let predicted = s0.yaw_rate_radps * (delta + (ef - er) * s.roll_rad) / delta;
        let change = s.yaw_rate_radps - s0.yaw_rate_radps;
        let predicted_change = predicted - s0.yaw_rate_radps;
        eprintln!(
            "roll steer {ef}/{er}: {:+.2} %, predicted {:+.2} %",
            100.0 * change / s0.yaw_rate_radps,
            100.0 * predicted_change / s0.yaw_rate_radps
        );
        assert!(
            change.abs() > 0.01 * s0.yaw_rate_radps,
            "{ef}/{er}: {change}"
        );
        // Within 7 % (measured: front -0.1 -9.70 % against -10.01 %, rear +0.1 -9.69 %
        // against -10.01 %, both +11.84 % against +12.40 %; a 10 % change in yaw rate is no
        // longer small, and the axle loads move with it).
        assert!(
            (change / predicted_change - 1.0).abs() < 0.07,
            "{ef}/{er}: change {change} rad/s, the model's {predicted_change} rad/s"
        );
        // The wheels' reported angles include it.
        let out = car.outputs(
            &s,
            &VehicleInput {
                steering_wheel_angle_rad: delta * car.params().steering.ratio,
                ..VehicleInput::default()
            },
            &Road::uniform(1.0),
        );
        let rear = out.wheels.steer_angle_rad[2];
        assert!(
            (rear - er * s.roll_rad).abs() < 1e-12,
            "rear wheel angle {rear}"
        );
    }
    let text = yawlab_vehicle::preset_toml("sedan")
        .unwrap()
        .replace("[suspension]\n", "[suspension]\nroll_steer_rear = -3.0\n");
    let e = refusal(&text);
    assert!(
        e.contains("suspension.roll_steer_rear") && e.contains("-3"),
        "{e}"
    );
}

/// Why a sedan with the TOML `text` is refused (reading or building it).
fn refusal(text: &str) -> String {
    match yawlab_vehicle::vehicle_params_from_toml(text, "car.toml") {
        Err(e) => e.to_string(),
        Ok(p) => {
            let (_, f, r) = load_vehicle_parts("sedan").unwrap();
            match Vehicle::new(p, f, r) {
                Ok(_) => panic!("the vehicle was accepted"),
                Err(e) => e.to_string(),
            }
        }
    }
}

#[test]
fn a_camber_gain_out_of_range_is_refused_naming_the_key() {
    let text = yawlab_vehicle::preset_toml("sedan").unwrap().replace(
        "[suspension]\n",
        "[suspension]\ncamber_per_roll_front = 2.5\n",
    );
    let e = refusal(&text);
    assert!(
        e.contains("suspension.camber_per_roll_front") && e.contains("2.5"),
        "{e}"
    );
    let e = refusal(&text.replace("= 2.5", "= nan"));
    assert!(e.contains("suspension.camber_per_roll_front"), "{e}");
}
