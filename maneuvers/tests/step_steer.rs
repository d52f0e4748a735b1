//! ISO 7401 step steer against the linear single-track model.
//!
//! Invariant: at a low lateral acceleration (1 m/s^2, where the tires are linear and the
//! load transfer small) the plant's step response is that of its linear single-track
//! model (`SingleTrack::continuous`, simulated here with RK4 and the same steering ramp):
//!
//! - yaw-rate response time (50 % steer to 90 % of the steady state) within 15 %. The plant
//!   adds what the model lacks: tire relaxation (0.4-0.5 m, about 20 ms at 80 km/h), the
//!   aligning moments, roll and load-transfer lags; the measured difference is 7-9 %, the
//!   plant being the faster one because its lower steady state is reached sooner;
//! - steady-state yaw-rate gain within 7 %. The plant understeers more than the model: its
//!   tires' aligning moments (pneumatic trail 20-30 mm) act in the yaw balance and the
//!   model omits them; a single-track model with that trail predicts 3.4 % less gain for
//!   the sedan and 2 % for the seed car, the small load transfer at 1 m/s^2 adds about 2 %.
//!
//! Also: the default step rises 10-90 % within ISO 7401's 0.15 s, a right-hand step reports
//! the same numbers as the left-hand one, and the calibrated run reaches 4 m/s^2.

use yawlab_maneuvers::step_steer::StepSteer;
use yawlab_maneuvers::ManeuverOptions;
use yawlab_sim::signal::first_crossing;
use yawlab_sim::{run, Passive, RunSettings};
use yawlab_vehicle::bicycle::SingleTrack;
use yawlab_vehicle::{load_vehicle, Vehicle};

fn settings() -> RunSettings {
    RunSettings {
        dt_s: 2e-3,
        ..RunSettings::default()
    }
}

/// The single-track model's yaw-rate response time to the maneuver's ramp, s, and its
/// steady-state yaw-rate gain per rad of steering-wheel angle, 1/s.
fn model_response(vehicle: &Vehicle, step: &StepSteer, speed_mps: f64) -> (f64, f64) {
    let model = SingleTrack::from_vehicle(vehicle);
    let (a, b) = model.continuous(speed_mps);
    let angle = step.steering_wheel_amplitude_rad(vehicle);
    let (t0, ramp) = (step.step_start_s, step.ramp_s);
    let delta = |t: f64| angle / model.steering_ratio * ((t - t0) / ramp).clamp(0.0, 1.0);
    let f = |x: [f64; 2], d: f64| {
        [
            a[(0, 0)] * x[0] + a[(0, 1)] * x[1] + b[(0, 0)] * d,
            a[(1, 0)] * x[0] + a[(1, 1)] * x[1] + b[(1, 0)] * d,
        ]
    };
    let dt = 1e-4;
    let (mut x, mut t) = ([0.0, 0.0], 0.0);
    let (mut times, mut yaw) = (vec![0.0], vec![0.0]);
    while t < t0 + step.hold_s {
        let k1 = f(x, delta(t));
        let k2 = f(
            [x[0] + 0.5 * dt * k1[0], x[1] + 0.5 * dt * k1[1]],
            delta(t + 0.5 * dt),
        );
        let k3 = f(
            [x[0] + 0.5 * dt * k2[0], x[1] + 0.5 * dt * k2[1]],
            delta(t + 0.5 * dt),
        );
        let k4 = f([x[0] + dt * k3[0], x[1] + dt * k3[1]], delta(t + dt));
        for j in 0..2 {
            x[j] += dt / 6.0 * (k1[j] + 2.0 * k2[j] + 2.0 * k3[j] + k4[j]);
        }
        t += dt;
        times.push(t);
        yaw.push(x[1]);
    }
    let steady = model.steady_state_yaw_rate_radps(speed_mps, angle / model.steering_ratio);
    let t50 = t0 + 0.5 * ramp;
    let t90 = first_crossing(&times, &yaw, 0.9 * steady).expect("the model reaches 90 %");
    (t90 - t50, steady / angle)
}

#[test]
fn low_ay_step_matches_single_track_model() {
    for name in ["sedan", "seed_car"] {
        let vehicle = load_vehicle(name).unwrap();
        let mut step = StepSteer::new(&ManeuverOptions::default());
        step.target_ay_mps2 = 1.0;
        let result = run(&vehicle, &step, &mut Passive, &settings());
        let r = step.response(&result.trace).expect("a step response");
        let (model_time, model_gain) = model_response(&vehicle, &step, r.speed_mps);
        let plant_time = r.yaw_rate.response_time_s.expect("reaches 90 %");
        let time_error = (plant_time - model_time) / model_time;
        assert!(
            time_error.abs() < 0.15,
            "{name}: yaw-rate response time {plant_time:.4} s vs model {model_time:.4} s"
        );
        let gain_error = (r.yaw_rate_gain_per_s() - model_gain) / model_gain;
        assert!(
            gain_error.abs() < 0.07,
            "{name}: yaw-rate gain {:.4} 1/s vs model {model_gain:.4} 1/s",
            r.yaw_rate_gain_per_s()
        );
        // The plant understeers more than the model, never less (see the header).
        assert!(gain_error < 0.0, "{name}: gain error {gain_error}");
    }
}

#[test]
fn default_step_rises_within_iso_limit_and_mirrors() {
    let vehicle = load_vehicle("sedan").unwrap();
    let left = StepSteer::new(&ManeuverOptions::default());
    let right = StepSteer::new(&ManeuverOptions {
        mirrored: true,
        ..ManeuverOptions::default()
    });
    let a = run(&vehicle, &left, &mut Passive, &settings());
    let b = run(&vehicle, &right, &mut Passive, &settings());
    let rise = a
        .report
        .metrics
        .iter()
        .find(|m| m.name == "steer rise time (10-90 %)")
        .unwrap();
    assert_eq!(rise.pass, Some(true), "rise time {} s", rise.value);
    assert_eq!(a.report.metrics.len(), b.report.metrics.len());
    for (ml, mr) in a.report.metrics.iter().zip(&b.report.metrics) {
        assert_eq!(ml.name, mr.name);
        let scale = ml.value.abs().max(1e-3);
        assert!(
            (ml.value - mr.value).abs() <= 1e-6 * scale || (ml.value.is_nan() && mr.value.is_nan()),
            "{}: left {} right {}",
            ml.name,
            ml.value,
            mr.value
        );
    }
    let r = left.response(&a.trace).unwrap();
    // The sedan overshoots in yaw at 80 km/h, so the TB factor is defined.
    assert!(r.yaw_rate.overshoot > 0.0 && r.tb_factor_s_deg() > 0.0);
    // The model-sized step lands within 15 % of 4 m/s^2 (the plant's extra understeer);
    // one correction on the plant brings it within 1 %.
    let ay = r.lateral_acceleration.steady;
    assert!((ay - 4.0).abs() < 0.6, "model-sized a_y {ay}");
    let calibrated = left.run_calibrated(&vehicle, &mut Passive, &settings());
    let ay = left
        .response(&calibrated.run.trace)
        .unwrap()
        .lateral_acceleration
        .steady;
    assert!((ay - 4.0).abs() < 0.04, "calibrated a_y {ay}");
}
