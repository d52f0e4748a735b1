//! Suspension kinematics and compliance against closed forms and each other.
//!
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

/// A preset without kinematics, then with suspension coefficients set by `set`.
fn kinematic(preset: &str, set: impl FnOnce(&mut yawlab_vehicle::SuspensionParams)) -> Vehicle {
    let (mut p, f, r) = load_vehicle_parts(preset).unwrap();
    p.suspension = p.suspension.without_kinematics();
    set(&mut p.suspension);
    Vehicle::new(p, f, r).unwrap()
}

fn vehicle(preset: &str, front: f64, rear: f64) -> Vehicle {
    kinematic(preset, |s| {
        s.camber_per_roll_front = front;
        s.camber_per_roll_rear = rear;
    })
}

fn roll_steering(preset: &str, front: f64, rear: f64) -> Vehicle {
    kinematic(preset, |s| {
        s.roll_steer_front = front;
        s.roll_steer_rear = rear;
    })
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
    // Zero gains are free: the seed car (a preset without kinematics) and the same car with
    // every coefficient set to zero explicitly corner bit for bit alike.
    let seed = yawlab_vehicle::load_vehicle("seed_car").unwrap();
    assert_eq!(
        seed.params().suspension,
        seed.params().suspension.without_kinematics()
    );
    assert_eq!(
        corner(&seed, v, delta),
        corner(&vehicle("seed_car", 0.0, 0.0), v, delta)
    );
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
    let text =
        kinematics_free_toml().replace("[suspension]\n", "[suspension]\nroll_steer_rear = -3.0\n");
    let e = refusal(&text);
    assert!(
        e.contains("suspension.roll_steer_rear") && e.contains("-3"),
        "{e}"
    );
}

/// A preset's TOML without any kinematics key (the seed car's: the tests add theirs).
fn kinematics_free_toml() -> &'static str {
    let text = yawlab_vehicle::preset_toml("seed_car").unwrap();
    assert!(!text.lines().any(|l| l.starts_with("camber_per")
        || l.starts_with("roll_steer")
        || l.starts_with("bump_steer")
        || l.contains("compliance_") && !l.starts_with('#')));
    text
}

/// Why a car with the TOML `text` is refused (reading or building it).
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
    let text = kinematics_free_toml().replace(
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

/// The sedan without kinematics, then with suspension coefficients set by `set`.
fn with(set: impl FnOnce(&mut yawlab_vehicle::SuspensionParams)) -> Vehicle {
    kinematic("sedan", set)
}

/// A steady state's front-axle travel per radian of roll (the outer wheel's bump): the body
/// at half the track less the tire's deflection under the load transfer, `t / 2 - dFz /
/// (k_z phi)`, from the wheels' loads in the outputs.
fn front_travel_per_roll(car: &Vehicle, s: &VehicleState, delta: f64) -> f64 {
    let out = car.outputs(s, &steering(car, delta), &Road::uniform(1.0));
    let transfer = 0.5 * (out.wheels.fz_n[1] - out.wheels.fz_n[0]);
    let k_z = car.tire(0).vertical_stiffness_n_per_m();
    0.5 * car.params().geometry.track_front_m - transfer / (k_z * s.roll_rad)
}

fn steering(car: &Vehicle, delta: f64) -> VehicleInput {
    VehicleInput {
        steering_wheel_angle_rad: delta * car.params().steering.ratio,
        ..VehicleInput::default()
    }
}

/// Camber from bump travel is the camber from roll its travel gives: a front `D` (rad/m, top
/// outward per bump) in steady cornering is `camber_per_roll_front = D (t / 2 - dFz / (k_z
/// phi))` with the tire's deflection taken out (the outer wheel rises, the inner falls: the
/// same ISO camber on both), and negative camber in bump tilts the outer front wheel into
/// the turn: more front grip, more yaw rate.
#[test]
fn bump_camber_is_the_roll_camber_of_the_travel_it_sees() {
    let (v, delta, d_f) = (22.0, 0.02, -0.4);
    let s0 = corner(&with(|_| {}), v, delta);
    let bump = with(|s| s.camber_per_bump_front_rad_per_m = d_f);
    let s_bump = corner(&bump, v, delta);
    let per_roll = front_travel_per_roll(&bump, &s_bump, delta);
    // The tire's share is real but small (its vertical rate is ~10 times the roll's).
    assert!(per_roll > 0.4 && per_roll < 0.5 * 1.58, "{per_roll}");
    let equivalent = d_f * per_roll;
    let s_roll = corner(&with(|s| s.camber_per_roll_front = equivalent), v, delta);
    let (change, equivalent_change) = (
        s_bump.yaw_rate_radps - s0.yaw_rate_radps,
        s_roll.yaw_rate_radps - s0.yaw_rate_radps,
    );
    eprintln!(
        "bump camber {d_f} rad/m (= {equivalent:.4} rad/rad of roll): {:+.3} %, as roll \
         camber {:+.3} %",
        100.0 * change / s0.yaw_rate_radps,
        100.0 * equivalent_change / s0.yaw_rate_radps
    );
    assert!(change > 0.005 * s0.yaw_rate_radps, "{change}");
    // The same car but for the pitch's travel, which is opposite on the two sides of an axle
    // and cancels in its camber thrust to first order.
    assert!(
        (change / equivalent_change - 1.0).abs() < 0.01,
        "{change} against {equivalent_change} rad/s"
    );
}

/// Bump steer likewise is the roll steer of its travel: toe-in in bump at the front steers
/// the axle into the turn (the outer wheel rises toe-in, the inner falls toe-out), so `h`
/// rad/m is a roll steer `h (t / 2 - dFz / (k_z phi))`, and oversteer.
#[test]
fn bump_steer_is_the_roll_steer_of_the_travel_it_sees() {
    let (v, delta, h) = (22.0, 0.02, 0.1);
    let s0 = corner(&with(|_| {}), v, delta);
    let bump = with(|s| s.bump_steer_front_rad_per_m = h);
    let s_bump = corner(&bump, v, delta);
    let equivalent = h * front_travel_per_roll(&bump, &s_bump, delta);
    let s_roll = corner(&with(|s| s.roll_steer_front = equivalent), v, delta);
    let (change, equivalent_change) = (
        s_bump.yaw_rate_radps - s0.yaw_rate_radps,
        s_roll.yaw_rate_radps - s0.yaw_rate_radps,
    );
    let predicted = delta + equivalent * s_bump.roll_rad;
    eprintln!(
        "bump steer {h} rad/m (= {equivalent:.4} rad/rad of roll): {:+.3} %, as roll steer \
         {:+.3} %, single-track model {:+.3} %",
        100.0 * change / s0.yaw_rate_radps,
        100.0 * equivalent_change / s0.yaw_rate_radps,
        100.0 * (predicted / delta - 1.0)
    );
    assert!(change > 0.005 * s0.yaw_rate_radps, "{change}");
    assert!(
        (change / equivalent_change - 1.0).abs() < 0.01,
        "{change} against {equivalent_change} rad/s"
    );
    // The wheels' reported angles: the outer (right) wheel in bump, toe-in: positive.
    let out = bump.outputs(&s_bump, &steering(&bump, delta), &Road::uniform(1.0));
    let no_kinematics = with(|_| {}).outputs(&s_bump, &steering(&bump, delta), &Road::uniform(1.0));
    let toe = out.wheels.steer_angle_rad[1] - no_kinematics.wheels.steer_angle_rad[1];
    assert!(
        toe > 0.0 && (toe / (equivalent * s_bump.roll_rad) - 1.0).abs() < 0.05,
        "{toe}"
    );
}

/// Compliance steer: each wheel turns by `k Fy` with its own force, which the reported
/// angles show exactly, and the steady yaw rate changes as the single-track model says with
/// the axles' mean compliance steer `k (Fy_l + Fy_r) / 2` added to their angles. Front
/// understeer (`k < 0`) lowers the yaw rate, rear compliance toward the force (`k > 0`)
/// lowers it too.
#[test]
fn compliance_steer_turns_each_wheel_by_its_force_and_changes_the_yaw_rate_as_predicted() {
    let (v, delta) = (22.0, 0.02);
    let s0 = corner(&with(|_| {}), v, delta);
    for (kf, kr) in [(-3e-6, 0.0), (0.0, 3e-6)] {
        let car = with(|s| {
            s.compliance_steer_front_rad_per_n = kf;
            s.compliance_steer_rear_rad_per_n = kr;
        });
        let s = corner(&car, v, delta);
        let out = car.outputs(&s, &steering(&car, delta), &Road::uniform(1.0));
        let plain = with(|_| {}).outputs(&s, &steering(&car, delta), &Road::uniform(1.0));
        let w = &out.wheels;
        for i in 0..4 {
            let k = if i < 2 { kf } else { kr };
            let expected = plain.wheels.steer_angle_rad[i] + k * w.fy_n[i];
            assert!(
                (w.steer_angle_rad[i] - expected).abs() < 1e-12,
                "wheel {i}: {} against {expected}",
                w.steer_angle_rad[i]
            );
        }
        let front = kf * 0.5 * (w.fy_n[0] + w.fy_n[1]);
        let rear = kr * 0.5 * (w.fy_n[2] + w.fy_n[3]);
        let predicted_change = s0.yaw_rate_radps * (front - rear) / delta;
        let change = s.yaw_rate_radps - s0.yaw_rate_radps;
        eprintln!(
            "compliance steer {kf:e}/{kr:e} rad/N: {:+.2} %, predicted {:+.2} %",
            100.0 * change / s0.yaw_rate_radps,
            100.0 * predicted_change / s0.yaw_rate_radps
        );
        assert!(change < -0.01 * s0.yaw_rate_radps, "{change}");
        assert!(
            (change / predicted_change - 1.0).abs() < 0.07,
            "change {change} rad/s, the model's {predicted_change} rad/s"
        );
    }
}

/// Lateral compliance leaves the steady state as it is and slows the tires' force build-up
/// by the relaxation length it adds, `C_alpha c`: a few milliseconds after a steer step
/// (before the body has moved) the front tire's force is the first-order lag's `1 -
/// exp(-v t / sigma)` of its target, so the two cars' forces stand in the ratio of those
/// with `sigma` and `sigma + C_alpha c`.
#[test]
fn lateral_compliance_lengthens_the_tire_lag_by_the_relaxation_length_it_adds() {
    let (v, delta, c) = (22.0, 0.02, 1e-5);
    let plain = with(|_| {});
    let compliant = with(|s| {
        s.lateral_compliance_front_m_per_n = c;
        s.lateral_compliance_rear_m_per_n = c;
    });
    let steps = 3;
    let force_after = |car: &Vehicle| {
        let road = Road::uniform(1.0);
        let mut s = car.initial_state(v, 0.0, 0.0, 0.0);
        let input = steering(car, delta);
        // From the force at the start (the tire's offsets give one at zero slip).
        let start = car.outputs(&s, &input, &road).wheels.fy_n[0];
        for _ in 0..steps {
            car.step(&mut s, &input, &road, 1e-3);
        }
        car.outputs(&s, &input, &road).wheels.fy_n[0] - start
    };
    let fz = plain.static_loads_n()[0];
    let sigma = plain.tire(0).relaxation_lengths(fz).lateral_m;
    let added = c * plain.tire(0).slip_stiffness(fz).cornering_n_per_rad.abs();
    let t = steps as f64 * 1e-3;
    let lag = |length: f64| 1.0 - (-v * t / length).exp();
    let predicted = lag(sigma) / lag(sigma + added);
    let ratio = force_after(&plain) / force_after(&compliant);
    eprintln!(
        "front force after {t} s, plain over compliant ({c:e} m/N, {added:.3} m added to \
         {sigma:.3} m): {ratio:.4}, first-order lag {predicted:.4}"
    );
    assert!(
        (ratio / predicted - 1.0).abs() < 0.03,
        "{ratio} against {predicted}"
    );
    let (s0, s1) = (corner(&plain, v, delta), corner(&compliant, v, delta));
    assert!(
        ((s1.yaw_rate_radps - s0.yaw_rate_radps) / s0.yaw_rate_radps).abs() < 1e-6,
        "{} against {}",
        s1.yaw_rate_radps,
        s0.yaw_rate_radps
    );
}

#[test]
fn travel_and_compliance_coefficients_are_validated_by_key() {
    for (key, bad, shown) in [
        ("camber_per_bump_front_rad_per_m", "4.0", "= 4:"),
        ("camber_per_bump2_rear_rad_per_m2", "-60.0", "= -60:"),
        ("bump_steer_rear_rad_per_m", "nan", "= NaN:"),
        ("compliance_steer_front_rad_per_n", "0.001", "= 0.001:"),
        ("lateral_compliance_rear_m_per_n", "-1e-6", "= -0.000001:"),
    ] {
        let text = kinematics_free_toml()
            .replace("[suspension]\n", &format!("[suspension]\n{key} = {bad}\n"));
        let e = refusal(&text);
        assert!(e.contains(&format!("suspension.{key} {shown}")), "{e}");
    }
    // Compliance needs the tires' slip states.
    let text = kinematics_free_toml()
        .replace(
            "[suspension]\n",
            "[suspension]\ncompliance_steer_front_rad_per_n = -2e-6\n",
        )
        .replace(
            "slip_dynamics = \"relaxation\"",
            "slip_dynamics = \"steady_state\"",
        );
    let e = refusal(&text);
    assert!(
        e.contains("suspension.compliance_steer_front_rad_per_n") && e.contains("relaxation"),
        "{e}"
    );
}

/// The single-track model of a car with kinematics (`SingleTrack::from_vehicle`, the
/// kinematics folded into the axles' cornering stiffnesses) predicts what they change in the
/// plant's steady yaw rate: each term alone and all together, within 10 % of the change
/// (measured at 22 m/s, 0.01 rad: compliance steer -17.37 % against the model's -18.15 %,
/// roll steer -8.19 / -8.72, bump steer -4.33 / -4.63, roll camber -5.38 / -5.38, bump camber
/// -3.42 / -3.17, all -23.32 / -24.08 %).
#[test]
fn the_single_track_model_carries_the_kinematics_into_the_steady_yaw_rate() {
    use yawlab_vehicle::bicycle::SingleTrack;
    // In the linear range (1.4 m/s^2), where the model's static cornering stiffnesses hold.
    let (v, delta) = (22.0, 0.01);
    let plain = with(|_| {});
    let (r0, m0) = (
        corner(&plain, v, delta).yaw_rate_radps,
        SingleTrack::from_vehicle(&plain).steady_state_yaw_rate_radps(v, delta),
    );
    type Set = fn(&mut yawlab_vehicle::SuspensionParams);
    let cases: [(&str, Set); 6] = [
        ("compliance steer", |s| {
            s.compliance_steer_front_rad_per_n = -2.5e-6;
            s.compliance_steer_rear_rad_per_n = 1e-6;
        }),
        ("roll steer", |s| s.roll_steer_front = -0.08),
        ("bump steer", |s| s.bump_steer_rear_rad_per_m = 0.06),
        ("roll camber", |s| s.camber_per_roll_front = 0.8),
        ("bump camber", |s| {
            s.camber_per_roll_front = 1.0;
            s.camber_per_roll_rear = 1.0;
            s.camber_per_bump_front_rad_per_m = -0.25;
            s.camber_per_bump_rear_rad_per_m = -0.64;
        }),
        ("all", |s| {
            s.compliance_steer_front_rad_per_n = -2.5e-6;
            s.compliance_steer_rear_rad_per_n = 1e-6;
            s.bump_steer_front_rad_per_m = -0.05;
            s.bump_steer_rear_rad_per_m = 0.03;
            s.camber_per_roll_front = 1.0;
            s.camber_per_roll_rear = 1.0;
            s.camber_per_bump_front_rad_per_m = -0.25;
            s.camber_per_bump_rear_rad_per_m = -0.64;
            s.lateral_compliance_front_m_per_n = 5e-6;
            s.lateral_compliance_rear_m_per_n = 5e-6;
        }),
    ];
    for (name, set) in cases {
        let car = with(set);
        let r = corner(&car, v, delta).yaw_rate_radps;
        let m = SingleTrack::from_vehicle(&car).steady_state_yaw_rate_radps(v, delta);
        let (change, predicted) = (r / r0 - 1.0, m / m0 - 1.0);
        eprintln!(
            "{name}: plant {:+.2} %, single-track model {:+.2} %",
            100.0 * change,
            100.0 * predicted
        );
        assert!(change.abs() > 0.01, "{name}: {change}");
        assert!(
            (change / predicted - 1.0).abs() < 0.10,
            "{name}: plant {change}, model {predicted}"
        );
    }
}

/// The body has no heave: downforce loads the tires but moves no wheel, so camber from
/// travel stays as it is on a straight road at speed (the tire forces are the same as
/// without the coefficient), while a load transfer does move the wheels.
#[test]
fn downforce_moves_no_wheel_but_load_transfer_does() {
    let car = |d: f64| {
        let (mut p, f, r) = load_vehicle_parts("sedan").unwrap();
        p.suspension = p.suspension.without_kinematics();
        p.suspension.camber_per_bump_front_rad_per_m = d;
        p.aero.downforce_area_m2 = 1.0;
        // No drag, whose pitching moment would transfer load front to rear.
        p.aero.drag_area_m2 = 0.0;
        Vehicle::new(p, f, r).unwrap()
    };
    let (plain, bumped) = (car(0.0), car(-0.5));
    let road = Road::uniform(1.0);
    let straight = plain.initial_state(40.0, 0.0, 0.0, 0.0);
    let input = VehicleInput::default();
    let (a, b) = (
        plain.outputs(&straight, &input, &road).wheels,
        bumped.outputs(&straight, &input, &road).wheels,
    );
    assert!(
        a.fz_n[0] > plain.static_loads_n()[0] + 100.0,
        "{:?}",
        a.fz_n
    );
    assert_eq!(a.fy_n, b.fy_n);
    // Rolled (a load transfer): the camber from travel changes the front tires' force.
    let mut rolled = straight;
    rolled.roll_rad = 0.03;
    let (a, b) = (
        plain.outputs(&rolled, &input, &road).wheels,
        bumped.outputs(&rolled, &input, &road).wheels,
    );
    assert!(
        (a.fy_n[0] - b.fy_n[0]).abs() > 1.0,
        "{} {}",
        a.fy_n[0],
        b.fy_n[0]
    );
}
