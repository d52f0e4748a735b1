//! The MPC's QP on the runs where it works hardest (sine with dwell 6.5 A, also with the
//! steering extrapolated over a 40-step horizon; ISO 3888-1 at 80 km/h, split-mu braking)
//! and where it should idle (lane change at 60 km/h, constant radius): clarabel returns `Solved` at every step it is asked (no fallback), the solution
//! lies within the per-wheel force limits it was given (actuators and friction) within the
//! solver's tolerance, and the commands applied keep every actuator within its limit.

mod common;

use common::{maneuver, statistic, vehicle};
use yawlab_controllers::car::Car;
use yawlab_controllers::core::Core;
use yawlab_controllers::mpc::Mpc;
use yawlab_controllers::Params;
use yawlab_maneuvers::ManeuverOptions;
use yawlab_sim::{ActuatorCommand, Controller, DriverRequest, Metric, RunSettings, Sensors};

/// The MPC, with every command checked against its limits.
struct Checked {
    mpc: Mpc,
    car: Car,
    solved_steps: usize,
    /// Largest excursion of the QP solution beyond its bounds, N.
    solution_excess_n: f64,
    /// Largest excursion of the applied force changes beyond the bounds, N.
    applied_excess_n: f64,
    /// Largest actuator-limit violation of a command, N*m.
    actuator_excess_nm: f64,
}

impl Controller for Checked {
    fn name(&self) -> &str {
        "mpc"
    }
    fn reset(&mut self) {
        self.mpc.reset();
    }
    fn update(&mut self, s: &Sensors, d: &DriverRequest) -> ActuatorCommand {
        let c = self.mpc.update(s, d);
        if let Some(step) = self.mpc.last_solved() {
            self.solved_steps += 1;
            for i in 0..4 {
                let out = |(lo, hi): (f64, f64), v: f64| (lo - v).max(v - hi).max(0.0);
                let solution = out(step.bounds_n[i], step.solution_n[i]);
                let applied = out(step.applied_bounds_n[i], step.applied_n[i]);
                self.solution_excess_n = self.solution_excess_n.max(solution);
                if applied > 1.0 && std::env::var("MPC_DEBUG").is_ok() {
                    eprintln!(
                        "t {} wheel {i}: {step:?} driver {d:?} command {c:?}",
                        s.time_s
                    );
                }
                self.applied_excess_n = self.applied_excess_n.max(applied);
            }
        }
        for i in 0..4 {
            let a = self.car.actuators[i];
            let brake = d.brake_torque_nm[i] + c.brake_torque_delta_nm[i];
            let mut excess = (-brake).max(brake - a.brake_max_nm.max(d.brake_torque_nm[i]));
            let drive = d.drive_torque_nm[i] + c.drive_torque_delta_nm[i];
            excess = excess.max(match a.motor_max_nm {
                Some(max) => drive.abs() - max.max(d.drive_torque_nm[i].abs()),
                // No motor of its own: the driver's drive may be cut, never raised.
                None => c.drive_torque_delta_nm[i].max(-drive),
            });
            self.actuator_excess_nm = self.actuator_excess_nm.max(excess);
        }
        c
    }
    fn statistics(&self) -> Vec<Metric> {
        self.mpc.statistics()
    }
}

fn checked(car: &str, config: &str) -> Checked {
    let v = vehicle(car);
    let specs = yawlab_controllers::params("mpc").unwrap();
    let p = Params::read("mpc", &specs, &config.parse().unwrap()).unwrap();
    let core = Core::new(Car::of(&v), &p);
    Checked {
        mpc: Mpc::new(core, &p, None).unwrap(),
        car: Car::of(&v),
        solved_steps: 0,
        solution_excess_n: 0.0,
        applied_excess_n: 0.0,
        actuator_excess_nm: 0.0,
    }
}

#[test]
fn every_qp_is_solved_and_every_command_is_within_its_limits() {
    let extrapolating = "steering = 'extrapolated'\nhorizon = 40\ninput_blocks = 8";
    let runs: [(&str, &str, ManeuverOptions, &str); 7] = [
        (
            "seed_car",
            "sine_with_dwell",
            ManeuverOptions::default(),
            "",
        ),
        ("sedan", "sine_with_dwell", ManeuverOptions::default(), ""),
        (
            "sedan",
            "sine_with_dwell",
            ManeuverOptions::default(),
            extrapolating,
        ),
        ("sedan", "lane_change", ManeuverOptions::default(), ""),
        ("ev_awd", "split_mu_braking", ManeuverOptions::default(), ""),
        (
            "ev_awd",
            "lane_change",
            ManeuverOptions {
                speed_kmh: Some(60.0),
                ..ManeuverOptions::default()
            },
            "",
        ),
        (
            "seed_car",
            "constant_radius",
            ManeuverOptions::default(),
            "",
        ),
    ];
    for (car, name, options, config) in runs {
        let v = vehicle(car);
        let m = maneuver(name, &v, options);
        let mut c = checked(car, config);
        let name = format!("{name} [{}]", config.replace('\n', ", "));
        let r = yawlab_sim::run(&v, &*m, &mut c, &RunSettings::default());
        let solves = statistic(&r, "QP solves");
        let solved = statistic(&r, "QP solved");
        let fallbacks = statistic(&r, "fallbacks applied");
        eprintln!(
            "{car} {name}: {solves} QPs, {solved} solved, {} almost, {fallbacks} fallbacks, \
             iterations mean {:.1} max {}, solve time median {:.0} us p99 {:.0} us; \
             solution beyond its bounds by up to {:.2e} N, applied by {:.2e} N, actuators by \
             {:.2e} N*m",
            statistic(&r, "QP almost solved"),
            statistic(&r, "solver iterations, mean"),
            statistic(&r, "solver iterations, max"),
            statistic(&r, "solve time, median"),
            statistic(&r, "solve time, p99"),
            c.solution_excess_n,
            c.applied_excess_n,
            c.actuator_excess_nm,
        );
        assert_eq!(solved, solves, "{car} {name}: every QP solved");
        assert_eq!(fallbacks, 0.0, "{car} {name}");
        assert_eq!(c.solved_steps as f64, solves, "{car} {name}");
        // The solver's feasibility tolerance is 1e-8 on the scaled (kN) problem.
        assert!(
            c.solution_excess_n < 1e-3,
            "{car} {name}: {}",
            c.solution_excess_n
        );
        assert!(
            c.applied_excess_n < 1e-6,
            "{car} {name}: {}",
            c.applied_excess_n
        );
        assert!(
            c.actuator_excess_nm < 1e-6,
            "{car} {name}: {}",
            c.actuator_excess_nm
        );
    }
}
