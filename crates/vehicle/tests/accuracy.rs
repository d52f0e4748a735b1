//! Invariant: the default step (1 ms, RK4) is accurate: over 10 s of a double lane change at
//! 80 km/h (peak lateral acceleration about 4 m/s^2) the path stays within 1 cm of the same
//! run at a tenth of the step (0.1 ms), which stands in for the exact solution (RK4's error
//! falls with dt^4, so the 0.1 ms run is 10^4 times closer to it).
//!
//! Both runs see the same input signal: the steering profile is sampled on the 1 ms grid
//! and held, so the 0.1 ms run holds each sample for ten steps and the comparison measures
//! the integration alone, not a finer sampling of the input. The drive torque is constant
//! (about what holds the speed against drag and rolling resistance).
//!
//! Tolerance: the 1 cm over the 10 s (about 220 m of path, a lateral offset of about
//! 4 m). Measured: the largest distance between the two paths is 1e-6-4e-6 m for the
//! presets (seed car 9.7e-7 m, sedan 4.0e-6 m, ev_awd 2.8e-6 m);
//! the smooth maneuver (no lock, no clamp, no low-speed switch) keeps RK4 in its asymptotic
//! range, where the error of the 1 ms run is far below the tolerance.

use yawlab_vehicle::{load_vehicle, Road, Vehicle, VehicleInput, VehicleState, DEFAULT_STEP_S};

const SPEED_MPS: f64 = 80.0 / 3.6;
const RUN_S: f64 = 10.0;

/// Steering-wheel angle of the double lane change, rad: out to the left lane between 1 and
/// 3.5 s (one sine period), back between 5 and 7.5 s.
fn steering_wheel(amplitude_rad: f64, t: f64) -> f64 {
    let period = 2.5;
    let w = 2.0 * std::f64::consts::PI / period;
    if (1.0..3.5).contains(&t) {
        amplitude_rad * (w * (t - 1.0)).sin()
    } else if (5.0..7.5).contains(&t) {
        -amplitude_rad * (w * (t - 5.0)).sin()
    } else {
        0.0
    }
}

/// Steering amplitude for a peak a_y of about 4 m/s^2: 4.5 m/s^2 at the single-track
/// steady-state gain (the 0.4 Hz sine reaches ~85-90 % of it), rad.
fn amplitude(vehicle: &Vehicle) -> f64 {
    let st = yawlab_vehicle::bicycle::SingleTrack::from_vehicle(vehicle);
    4.5 / st.lateral_acceleration_gain(SPEED_MPS) * st.steering_ratio
}

/// Run the maneuver with step `dt`, recording the state at every 1 ms; also the peak |a_y|.
fn run(vehicle: &Vehicle, dt: f64) -> (Vec<VehicleState>, f64) {
    let road = Road::uniform(1.0);
    let a = amplitude(vehicle);
    let driven_torque = match vehicle.params().powertrain.driven {
        yawlab_vehicle::DrivenAxles::Rear => [0.0, 0.0, 50.0, 50.0],
        yawlab_vehicle::DrivenAxles::Front => [55.0, 55.0, 0.0, 0.0],
        yawlab_vehicle::DrivenAxles::All => [25.0; 4],
    };
    let substeps = (DEFAULT_STEP_S / dt).round() as usize;
    let samples = (RUN_S / DEFAULT_STEP_S).round() as usize;
    let mut s = vehicle.initial_state(SPEED_MPS, 0.0, 0.0, 0.0);
    let mut path = Vec::with_capacity(samples);
    let mut peak_ay = 0.0f64;
    for k in 0..samples {
        let input = VehicleInput {
            steering_wheel_angle_rad: steering_wheel(a, k as f64 * DEFAULT_STEP_S),
            drive_torque_nm: driven_torque,
            ..VehicleInput::default()
        };
        for _ in 0..substeps {
            vehicle.step(&mut s, &input, &road, dt);
        }
        if substeps == 1 {
            peak_ay = peak_ay.max(vehicle.outputs(&s, &input, &road).ay_mps2.abs());
        }
        path.push(s);
    }
    (path, peak_ay)
}

#[test]
fn the_1_ms_path_is_within_1_cm_of_the_0_1_ms_path() {
    for name in ["seed_car", "sedan", "ev_awd"] {
        let vehicle = load_vehicle(name).unwrap();
        let (coarse, peak_ay) = run(&vehicle, DEFAULT_STEP_S);
        let (fine, _) = run(&vehicle, DEFAULT_STEP_S / 10.0);
        let mut worst = 0.0f64;
        for (c, f) in coarse.iter().zip(&fine) {
            assert!((c.time_s - f.time_s).abs() < 1e-9);
            worst = worst.max((c.x_m - f.x_m).hypot(c.y_m - f.y_m));
        }
        let end = coarse.last().unwrap();
        let offset = coarse.iter().map(|s| s.y_m).fold(f64::MIN, f64::max);
        eprintln!(
            "{name}: peak a_y {peak_ay:.2} m/s^2, largest lateral offset {offset:.2} m, end x {:.2} m, y {:.3} m, \
             v {:.2} m/s; largest distance 1 ms vs 0.1 ms {worst:.2e} m",
            end.x_m, end.y_m, end.vx_mps
        );
        assert!(
            (3.0..5.5).contains(&peak_ay),
            "{name}: peak a_y {peak_ay} m/s^2"
        );
        assert!(
            end.x_m > 200.0 && offset > 3.0,
            "{name}: it changed lanes: offset {offset} m"
        );
        assert!(
            worst < 0.01,
            "{name}: the 1 ms path is {worst} m off the 0.1 ms path"
        );
    }
}
