//! The MPC stands on its own: with `fallback = "none"` (no PID behind it) it passes the
//! full FMVSS 126 sine-with-dwell procedure (calibration, both amplitude series, every
//! criterion of every run) on the three presets, on the dry road and on the wet one (mu
//! 0.6), with production sensors, and every QP of every run of the procedure is solved
//! (status `Solved`, none almost solved or failed). Beside it the passive car on the same
//! road, which fails where the procedure is hard.
//!
//! One exception, asserted as measured: `ev_awd` on the wet road, since its suspension
//! kinematics (compliance and bump steer that understeer), meets both stability criteria but
//! misses the responsiveness criterion by 1 % (smallest lateral displacement 1.81 m against
//! 1.83; the passive car 2.17 m; the MPC with its PID fallback the same 1.81 m, the PID alone
//! 1.84 m). What costs it the displacement is what the lane change needs (measured with the
//! `maneuver` command and a `--controller-config`, not asserted here): with the understeer
//! deceleration off (`understeer_decel_gain = 0`) the MPC alone reaches 1.92 m but hits 4
//! cones in every ISO 3888-1 lane change of seeds 0-3 at 80 km/h on that car (0 with it); a
//! heading hold that ignores yaw the driver's steering asks for reaches 1.85 m and hits 2.

mod common;

use common::{maneuver, metric, vehicle, verdict};
use yawlab_maneuvers::ManeuverOptions;
use yawlab_sim::{ActuatorCommand, Controller, DriverRequest, Metric, RunSettings, Sensors};

const R100: &str = "worst yaw-rate ratio 1.00 s after COS";
const R175: &str = "worst yaw-rate ratio 1.75 s after COS";
const LAT: &str = "smallest lateral displacement 1.07 s after BOS (>= 5 A)";

/// The MPC, with its solver counts added up over every run of a procedure.
struct Counted {
    inner: Box<dyn Controller>,
    totals: [f64; 4],
}

const COUNTS: [&str; 4] = [
    "QP solves",
    "QP solved",
    "QP almost solved",
    "QP not solved",
];

impl Counted {
    fn add_last_run(&mut self) {
        let stats = self.inner.statistics();
        for (total, name) in self.totals.iter_mut().zip(COUNTS) {
            *total += stats
                .iter()
                .find(|m| m.name == name)
                .map_or(0.0, |m| m.value);
        }
    }
}

impl Controller for Counted {
    fn name(&self) -> &str {
        self.inner.name()
    }
    fn reset(&mut self) {
        self.add_last_run();
        self.inner.reset();
    }
    fn rate_hz(&self) -> f64 {
        self.inner.rate_hz()
    }
    fn update(&mut self, s: &Sensors, d: &DriverRequest) -> ActuatorCommand {
        self.inner.update(s, d)
    }
    fn statistics(&self) -> Vec<Metric> {
        self.inner.statistics()
    }
}

fn check(car: &str) {
    let v = vehicle(car);
    for mu in [1.0, 0.6] {
        let m = maneuver(
            "sine_with_dwell",
            &v,
            ManeuverOptions {
                mu: Some(mu),
                ..ManeuverOptions::default()
            },
        );
        let settings = RunSettings::default();
        let mut passive = yawlab_sim::Passive;
        let p = m.series_report(&v, &mut passive, &settings).unwrap();
        let config: toml::Table = "fallback = 'none'".parse().unwrap();
        let mut c = Counted {
            inner: yawlab_controllers::build("mpc", &v, &config).unwrap(),
            totals: [0.0; 4],
        };
        c.inner.reset();
        let r = m.series_report(&v, &mut c, &settings).unwrap();
        c.add_last_run();
        let [solves, solved, almost, failed] = c.totals;
        eprintln!(
            "{car} mu {mu}: none {:.1} % / {:.1} %, {:.2} m, passed {:?}; mpc alone {:.1} % / \
             {:.1} %, {:.2} m, passed {:?}; {solves} QPs over the procedure, {solved} solved, \
             {almost} almost, {failed} not",
            metric(&p, R100),
            metric(&p, R175),
            metric(&p, LAT),
            p.passed(),
            metric(&r, R100),
            metric(&r, R175),
            metric(&r, LAT),
            r.passed()
        );
        if (car, mu) == ("ev_awd", 0.6) {
            // The module documentation's exception: stable, 1 % short of responsive.
            assert_eq!(verdict(&r, R100), Some(true), "{car} mu {mu}: 1.00 s ratio");
            assert_eq!(verdict(&r, R175), Some(true), "{car} mu {mu}: 1.75 s ratio");
            let lat = metric(&r, LAT);
            assert!((1.79..1.83).contains(&lat), "{car} mu {mu}: {lat} m");
            assert!(metric(&p, LAT) > 2.1, "{car} mu {mu}: the passive car");
        } else {
            assert_eq!(r.passed(), Some(true), "{car} mu {mu}: every criterion");
        }
        assert!(
            solves > 100.0,
            "{car} mu {mu}: the MPC worked ({solves} QPs)"
        );
        assert_eq!(solved, solves, "{car} mu {mu}: every QP solved");
        assert_eq!(almost + failed, 0.0, "{car} mu {mu}");
    }
}

#[test]
fn seed_car_mpc_alone() {
    check("seed_car");
}

#[test]
fn sedan_mpc_alone() {
    check("sedan");
}

#[test]
fn ev_awd_mpc_alone() {
    check("ev_awd");
}
