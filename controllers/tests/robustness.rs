//! Whatever a controller is fed, it never panics and never commands a number that is not
//! finite: 3000 calls per controller and car with random readings and requests (standstill,
//! reversing, 70 m/s, locked and spinning wheels, full lock, torque requests beyond the
//! actuators, time going backwards), and readings holding a NaN or an infinity, which get
//! no command at all.

mod common;

use common::vehicle;
use yawlab_sim::{ActuatorCommand, DriverRequest, Sensors};

/// A small deterministic generator (SplitMix64), uniform in [lo, hi).
struct Random(u64);

impl Random {
    fn next(&mut self) -> f64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        ((z ^ (z >> 31)) >> 11) as f64 / (1u64 << 53) as f64
    }
    fn range(&mut self, lo: f64, hi: f64) -> f64 {
        lo + (hi - lo) * self.next()
    }
}

fn finite(c: &ActuatorCommand) -> bool {
    c.drive_torque_delta_nm
        .iter()
        .chain(&c.brake_torque_delta_nm)
        .all(|v| v.is_finite())
        && c.steer_addition_rad.is_finite()
}

#[test]
fn random_readings_give_finite_commands_and_bad_numbers_give_none() {
    let mut rng = Random(7);
    for car in ["seed_car", "sedan", "ev_awd"] {
        let v = vehicle(car);
        for name in ["pid", "lqr", "mpc"] {
            let mut c = yawlab_controllers::build(name, &v, &toml::Table::new()).unwrap();
            c.reset();
            let mut t = 0.0;
            for k in 0..3000 {
                // Mostly forward in time, sometimes a jump back (a reset the runner forgot).
                t += if k % 500 == 499 { -1.0 } else { 0.01 };
                let speed = match k % 4 {
                    0 => rng.range(-5.0, 70.0),
                    1 => rng.range(0.0, 1.0),
                    _ => rng.range(10.0, 40.0),
                };
                let radius = 0.33;
                let s = Sensors {
                    time_s: t,
                    speed_mps: speed,
                    yaw_rate_radps: rng.range(-2.0, 2.0),
                    ax_mps2: rng.range(-15.0, 15.0),
                    ay_mps2: rng.range(-15.0, 15.0),
                    steering_wheel_angle_rad: rng.range(-10.0, 10.0),
                    wheel_speed_radps: std::array::from_fn(|_| match k % 5 {
                        0 => 0.0,
                        1 => rng.range(0.0, 3.0) * speed / radius,
                        _ => speed / radius * rng.range(0.9, 1.1),
                    }),
                    true_sideslip_rad: (k % 3 == 0).then(|| rng.range(-1.0, 1.0)),
                };
                let d = DriverRequest {
                    steering_wheel_angle_rad: s.steering_wheel_angle_rad,
                    drive_torque_nm: std::array::from_fn(|_| rng.range(-500.0, 6000.0)),
                    brake_torque_nm: std::array::from_fn(|_| {
                        if k % 2 == 0 {
                            0.0
                        } else {
                            rng.range(0.0, 5000.0)
                        }
                    }),
                    target_speed_mps: None,
                };
                let out = c.update(&s, &d);
                assert!(
                    finite(&out),
                    "{car} {name} call {k}: {out:?} from {s:?} {d:?}"
                );
            }
            for bad in [f64::NAN, f64::INFINITY, f64::NEG_INFINITY] {
                for field in 0..4 {
                    let mut s = Sensors {
                        time_s: t + 0.01,
                        speed_mps: 20.0,
                        yaw_rate_radps: 0.3,
                        ay_mps2: 5.0,
                        steering_wheel_angle_rad: 1.0,
                        wheel_speed_radps: [60.0; 4],
                        ..Sensors::default()
                    };
                    let mut d = DriverRequest::default();
                    match field {
                        0 => s.yaw_rate_radps = bad,
                        1 => s.wheel_speed_radps[2] = bad,
                        2 => s.true_sideslip_rad = Some(bad),
                        _ => d.brake_torque_nm[1] = bad,
                    }
                    let out = c.update(&s, &d);
                    assert_eq!(
                        out,
                        ActuatorCommand::default(),
                        "{car} {name}: {bad} in {field}"
                    );
                }
            }
            let unusable = c
                .statistics()
                .iter()
                .find(|m| m.name == "unusable readings (no command)")
                .map(|m| m.value);
            assert_eq!(unusable, Some(12.0), "{car} {name}");
        }
    }
}
