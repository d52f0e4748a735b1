//! The cost of one control step of each controller (`pid`, `lqr`, and `mpc` at horizons 10,
//! 20 and 40: estimate, reference, linearisation, QP update and solve, allocation), against a
//! baseline measured in the same run: one 1 ms plant step of the same car.
//!
//! The controllers are fed the sensor readings and driver requests recorded at every control
//! step of a sine-with-dwell run of the sedan (80 km/h, 6.5 A, production sensors) from the
//! start of the steer to 1.5 s after it, so every call does the work of an active step. Besides
//! criterion's figures, the median and p99 of 2000 individually timed calls are printed.
//!
//! Run: `cargo bench -p yawlab-controllers --bench controller_step` (add
//! `-- --warm-up-time 1 --measurement-time 3` for a quick run).

use std::hint::black_box;
use std::time::Instant;

use criterion::{criterion_group, criterion_main, Criterion};
use yawlab_maneuvers::ManeuverOptions;
use yawlab_sim::{ActuatorCommand, Controller, DriverRequest, RunSettings, Sensors};
use yawlab_vehicle::{load_vehicle, Road, VehicleInput, DEFAULT_STEP_S};

/// Records what a controller is given (and gives nothing back).
struct Recorder(Vec<(Sensors, DriverRequest)>);

impl Controller for Recorder {
    fn name(&self) -> &str {
        "recorder"
    }
    fn reset(&mut self) {
        self.0.clear();
    }
    fn update(&mut self, s: &Sensors, d: &DriverRequest) -> ActuatorCommand {
        self.0.push((*s, *d));
        ActuatorCommand::default()
    }
}

fn table(text: &str) -> toml::Table {
    text.parse().unwrap()
}

fn bench(c: &mut Criterion) {
    let vehicle = load_vehicle("sedan").unwrap();
    let m = yawlab_maneuvers::build("sine_with_dwell", &ManeuverOptions::default()).unwrap();
    let mut recorder = Recorder(Vec::new());
    yawlab_sim::run(&vehicle, &*m, &mut recorder, &RunSettings::default());
    let readings: Vec<(Sensors, DriverRequest)> = recorder
        .0
        .iter()
        .filter(|(s, _)| s.steering_wheel_angle_rad.abs() > 0.01)
        .take(150)
        .copied()
        .collect();
    assert!(readings.len() > 100, "{} readings", readings.len());

    let mut group = c.benchmark_group("controller_step");
    let road = Road::uniform(1.0);
    let input = VehicleInput {
        steering_wheel_angle_rad: 0.6,
        ..VehicleInput::default()
    };
    let mut state = vehicle.initial_state(22.0, 0.0, 0.0, 0.0);
    group.bench_function("baseline: plant step (sedan, 1 ms)", |b| {
        b.iter(|| {
            vehicle.step(black_box(&mut state), &input, &road, DEFAULT_STEP_S);
            if state.speed_mps() < 5.0 {
                state = vehicle.initial_state(22.0, 0.0, 0.0, 0.0);
            }
        })
    });

    let configs = [
        ("pid", "pid", ""),
        ("lqr", "lqr", ""),
        ("mpc horizon 10", "mpc", "horizon = 10"),
        ("mpc horizon 20", "mpc", "horizon = 20"),
        ("mpc horizon 40", "mpc", "horizon = 40"),
    ];
    for (label, name, config) in configs {
        let mut controller = yawlab_controllers::build(name, &vehicle, &table(config)).unwrap();
        controller.reset();
        let mut k = 0;
        group.bench_function(label, |b| {
            b.iter(|| {
                let (s, d) = &readings[k % readings.len()];
                k += 1;
                if k % readings.len() == 0 {
                    controller.reset();
                }
                black_box(controller.update(black_box(s), d))
            })
        });
        // Median and p99 of individually timed calls over the recorded window.
        controller.reset();
        let mut times: Vec<f64> = Vec::with_capacity(2000);
        for i in 0..2000 {
            if i % readings.len() == 0 {
                controller.reset();
            }
            let (s, d) = &readings[i % readings.len()];
            let t0 = Instant::now();
            black_box(controller.update(s, d));
            times.push(t0.elapsed().as_secs_f64());
        }
        times.sort_by(f64::total_cmp);
        eprintln!(
            "{label}: median {:.1} us, p99 {:.1} us (2000 timed calls)",
            1e6 * times[1000],
            1e6 * times[1980]
        );
    }
    group.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
