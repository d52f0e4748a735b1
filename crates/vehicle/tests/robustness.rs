//! Invariant: whatever it is asked, the plant never produces NaN or infinity and never
//! panics: every state after every step is finite (`VehicleState::is_finite`), and so is
//! every output at it.
//!
//! Sweep: 400 random sequences (a xorshift64* generator with a fixed seed, so every run
//! tests the same sequences and a failure names its sequence), 0.5 s each at the default
//! 1 ms step, taking the three presets in turn. Each draws a road (uniform or split-mu, mu from
//! 0.1 to 1.2, sometimes a grade of up to +-0.2 rad), a start (at rest, within 3 m/s of
//! rest, or -20 to 60 m/s, so some start backwards; any heading; sometimes already yawing
//! and sliding sideways) and inputs
//! held for 20-150 ms: full-lock or random steering (also beyond the lock), full or random
//! braking per wheel, drive torque steps from -max to +max (reversing, regeneration, wheel
//! spin on ice), steering additions, and now and then a NaN or infinite command (the plant
//! treats those as 0). Spins, lock-ups, reversals and standstills all happen in the sweep.
//!
//! Beyond finiteness the test asks loose physical bounds, so that a blow-up that stays
//! finite is caught too: speed below 100 m/s (the fastest start is 60 m/s and no drive adds
//! more than ~8 m/s in 0.5 s), wheel spin below 3000 rad/s, wheel loads >= 0 and below
//! 5 m g.

use yawlab_vehicle::{
    load_vehicle, Friction, Road, Vehicle, VehicleInput, VehicleOutputs, GRAVITY_MPS2, STATE_LEN,
};

const SEQUENCES: usize = 400;
const STEPS_PER_SEQUENCE: usize = 500;
const DT_S: f64 = 1e-3;

/// xorshift64* (Vigna 2016): small, deterministic, good enough to spread test cases.
struct Rng(u64);

impl Rng {
    fn next_u64(&mut self) -> u64 {
        self.0 ^= self.0 >> 12;
        self.0 ^= self.0 << 25;
        self.0 ^= self.0 >> 27;
        self.0.wrapping_mul(0x2545_f491_4f6c_dd1d)
    }

    /// Uniform in [0, 1).
    fn unit(&mut self) -> f64 {
        (self.next_u64() >> 11) as f64 / (1u64 << 53) as f64
    }

    fn range(&mut self, lo: f64, hi: f64) -> f64 {
        lo + (hi - lo) * self.unit()
    }

    fn chance(&mut self, p: f64) -> bool {
        self.unit() < p
    }

    fn pick<T: Copy>(&mut self, items: &[T]) -> T {
        items[(self.next_u64() % items.len() as u64) as usize]
    }
}

fn random_road(rng: &mut Rng) -> Road {
    let mut road = if rng.chance(0.3) {
        Road::split_mu(rng.range(0.1, 1.2), rng.range(0.1, 1.2))
    } else {
        Road::uniform(rng.range(0.1, 1.2))
    };
    if rng.chance(0.2) {
        road.grade_rad = rng.range(-0.2, 0.2);
    }
    road
}

/// Start speed, m/s: at rest, near it (where the low-speed tire model and the brake hold
/// work, and where reversing happens), or anything from 20 m/s backwards to 60 m/s.
fn random_speed(rng: &mut Rng) -> f64 {
    match rng.pick(&[0, 1, 1, 2, 2, 2, 2]) {
        0 => 0.0,
        1 => rng.range(-3.0, 3.0),
        _ => rng.range(-20.0, 60.0),
    }
}

fn random_input(rng: &mut Rng, vehicle: &Vehicle) -> VehicleInput {
    let p = vehicle.params();
    let lock = p.steering.max_road_wheel_angle_rad * p.steering.ratio;
    let t_max = p.powertrain.max_wheel_torque_nm;
    let b_max = [
        p.brakes.max_torque_front_nm,
        p.brakes.max_torque_front_nm,
        p.brakes.max_torque_rear_nm,
        p.brakes.max_torque_rear_nm,
    ];
    let mut u = VehicleInput {
        steering_wheel_angle_rad: match rng.pick(&[0, 1, 2, 3]) {
            0 => lock,
            1 => -lock,
            2 => rng.range(-1.5 * lock, 1.5 * lock),
            _ => 0.0,
        },
        steer_addition_rad: if rng.chance(0.2) {
            rng.range(-0.3, 0.3)
        } else {
            0.0
        },
        ..VehicleInput::default()
    };
    let drive_mode = rng.pick(&[0, 1, 2, 3]);
    let brake_mode = rng.pick(&[0, 0, 1, 2, 3]);
    for (i, &b_max) in b_max.iter().enumerate() {
        u.drive_torque_nm[i] = match drive_mode {
            0 => 0.0,
            1 => t_max,
            2 => -t_max,
            _ => rng.range(-1.2 * t_max, 1.2 * t_max),
        };
        u.brake_torque_nm[i] = match brake_mode {
            0 => 0.0,
            1 => b_max,
            2 if i >= 2 => b_max, // handbrake
            2 => 0.0,
            _ => rng.range(-0.1 * b_max, 1.2 * b_max),
        };
    }
    if rng.chance(0.03) {
        let bad = rng.pick(&[f64::NAN, f64::INFINITY, f64::NEG_INFINITY]);
        match rng.pick(&[0, 1, 2, 3]) {
            0 => u.steering_wheel_angle_rad = bad,
            1 => u.steer_addition_rad = bad,
            2 => u.drive_torque_nm[rng.pick(&[0, 1, 2, 3])] = bad,
            _ => u.brake_torque_nm[rng.pick(&[0, 1, 2, 3])] = bad,
        }
    }
    u
}

/// Every number of the outputs.
fn output_numbers(o: &VehicleOutputs) -> Vec<f64> {
    let w = &o.wheels;
    let mut v = vec![
        o.time_s,
        o.x_m,
        o.y_m,
        o.yaw_rad,
        o.vx_mps,
        o.vy_mps,
        o.speed_mps,
        o.yaw_rate_radps,
        o.yaw_acceleration_radps2,
        o.sideslip_rad,
        o.ax_mps2,
        o.ay_mps2,
        o.roll_rad,
        o.pitch_rad,
        o.road_wheel_angle_rad,
        o.drag_n,
    ];
    for a in [
        w.steer_angle_rad,
        w.speed_radps,
        w.kappa,
        w.alpha_rad,
        w.fz_n,
        w.fx_n,
        w.fy_n,
        w.mz_nm,
        w.mu,
        w.drive_torque_nm,
        w.brake_torque_nm,
    ] {
        v.extend_from_slice(&a);
    }
    v
}

/// What a sequence went through: a wheel locked, a spin (yaw rate above 1 rad/s), the
/// forward speed changed sign.
#[derive(Default)]
struct Coverage {
    locked: bool,
    spun: bool,
    reversed: bool,
}

/// Run one sequence; Err describes the first problem.
fn run_sequence(vehicle: &Vehicle, rng: &mut Rng) -> Result<Coverage, String> {
    let mut seen = Coverage::default();
    let road = random_road(rng);
    let speed = random_speed(rng);
    let mut s = vehicle.initial_state(
        speed,
        rng.range(-50.0, 50.0),
        rng.range(-5.0, 5.0),
        rng.range(-3.2, 3.2),
    );
    if rng.chance(0.3) {
        s.yaw_rate_radps = rng.range(-1.5, 1.5);
        s.vy_mps = rng.range(-5.0, 5.0);
    }
    let weight = vehicle.params().mass.mass_kg * GRAVITY_MPS2;
    let mut input = random_input(rng, vehicle);
    let mut hold_steps = 0usize;
    for k in 0..STEPS_PER_SEQUENCE {
        if hold_steps == 0 {
            input = random_input(rng, vehicle);
            hold_steps = (rng.range(20.0, 150.0) as usize).max(1);
        }
        hold_steps -= 1;
        let vx_before = s.vx_mps;
        vehicle.step(&mut s, &input, &road, DT_S);
        seen.locked |= s.wheel_speed_radps.contains(&0.0) && s.speed_mps() > 1.0;
        seen.spun |= s.yaw_rate_radps.abs() > 1.0;
        seen.reversed |= vx_before * s.vx_mps < 0.0;
        let at = || {
            format!(
                "step {k}, road {:?}, start speed {speed:.2} m/s, input {input:?}",
                road.friction
            )
        };
        if !s.is_finite() {
            return Err(format!("state not finite at {}: {s:?}", at()));
        }
        let o = vehicle.outputs(&s, &input, &road);
        if let Some(j) = output_numbers(&o).iter().position(|v| !v.is_finite()) {
            return Err(format!("output #{j} not finite at {}: {o:?}", at()));
        }
        if s.speed_mps() >= 100.0 || s.wheel_speed_radps.iter().any(|w| w.abs() >= 3000.0) {
            return Err(format!("blow-up at {}: {s:?}", at()));
        }
        if o.wheels.fz_n.iter().any(|f| *f < 0.0 || *f > 5.0 * weight) {
            return Err(format!("wheel loads {:?} at {}", o.wheels.fz_n, at()));
        }
    }
    Ok(seen)
}

#[test]
fn random_input_sequences_never_produce_nan_inf_or_a_panic() {
    let vehicles = [
        load_vehicle("seed_car").unwrap(),
        load_vehicle("sedan").unwrap(),
        load_vehicle("ev_awd").unwrap(),
    ];
    let mut rng = Rng(0x9e37_79b9_7f4a_7c15);
    let mut failures = Vec::new();
    let (mut split_roads, mut backwards) = (0, 0);
    let (mut locked, mut spun, mut reversed) = (0, 0, 0);
    for n in 0..SEQUENCES {
        let vehicle = &vehicles[n % vehicles.len()];
        // Each sequence from its own generator state, so a failure can be replayed alone.
        let mut seq_rng = Rng(rng.next_u64() | 1);
        let mut probe = Rng(seq_rng.0);
        split_roads += usize::from(matches!(
            random_road(&mut probe).friction,
            Friction::SplitMu { .. }
        ));
        backwards += usize::from(random_speed(&mut probe) < 0.0);
        let result = std::panic::catch_unwind(std::panic::AssertUnwindSafe(|| {
            run_sequence(vehicle, &mut seq_rng)
        }));
        match result {
            Ok(Ok(seen)) => {
                locked += usize::from(seen.locked);
                spun += usize::from(seen.spun);
                reversed += usize::from(seen.reversed);
            }
            Ok(Err(e)) => failures.push(format!("sequence {n} ({}): {e}", vehicle.params().name)),
            Err(_) => failures.push(format!(
                "sequence {n} ({}): panicked",
                vehicle.params().name
            )),
        }
    }
    eprintln!(
        "{SEQUENCES} sequences of {STEPS_PER_SEQUENCE} steps ({STATE_LEN} state numbers each step): \
         {split_roads} on split-mu roads, {backwards} starting backwards, {locked} locking a wheel while moving, \
         {spun} spinning (|r| > 1 rad/s), {reversed} reversing; {} failures",
        failures.len()
    );
    for (what, n) in [
        ("split roads", split_roads),
        ("backward starts", backwards),
        ("lock-ups", locked),
        ("spins", spun),
        ("reversals", reversed),
    ] {
        assert!(n >= 10, "the sweep covers {what}: {n} sequences");
    }
    assert!(
        failures.is_empty(),
        "{} of {SEQUENCES} sequences failed:\n{}",
        failures.len(),
        failures.join("\n")
    );
}
