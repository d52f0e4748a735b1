//! Every controller's commands stay within what the plant's tires can actually do: the
//! longitudinal force a wheel is asked for (the driver's request with the controller's change,
//! torque over the wheel radius) is compared at each call with the friction limit of that
//! wheel in the plant at that instant (`mu Fz` from the trace: the plant's own load and road
//! friction, not the controller's estimate), or the driver's own request where that is more.
//! A controller cannot know a road's friction before its tires tell it, nor a wheel's load
//! exactly: on a road it takes for dry it may ask a wheel for more, until the wheel's slip
//! shows it (its slip limiter then takes the force back). So the claim is that no wheel is
//! asked for more than 15 % (of its grip at its static load) beyond its limit for longer
//! than 0.1 s (10 calls at 100 Hz) on end (measured: up to 10 calls, on snow); on the dry
//! road also never by more than 20 % (measured: up to 14.6 %; the loads are estimated from
//! the measured accelerations in steady state, and an inner wheel in a transient has less).
//! Run on the sine with dwell, the lane change (dry and snow) and split-mu braking, with
//! production sensors.

mod common;

use std::cell::RefCell;
use std::rc::Rc;

use common::{maneuver, vehicle, ACTIVE};
use yawlab_controllers::car::Car;
use yawlab_maneuvers::ManeuverOptions;
use yawlab_sim::{ActuatorCommand, Controller, DriverRequest, Metric, RunSettings, Sensors};

/// (time, per wheel: asked force, driver's own force), N.
type Asked = Vec<(f64, [(f64, f64); 4])>;

struct Recorded {
    inner: Box<dyn Controller>,
    radius_m: [f64; 4],
    asked: Rc<RefCell<Asked>>,
}

impl Controller for Recorded {
    fn name(&self) -> &str {
        self.inner.name()
    }
    fn reset(&mut self) {
        self.inner.reset();
        self.asked.borrow_mut().clear();
    }
    fn rate_hz(&self) -> f64 {
        self.inner.rate_hz()
    }
    fn update(&mut self, s: &Sensors, d: &DriverRequest) -> ActuatorCommand {
        let c = self.inner.update(s, d);
        let wheels = std::array::from_fn(|i| {
            let driver = (d.drive_torque_nm[i] - d.brake_torque_nm[i]) / self.radius_m[i];
            let brake = (d.brake_torque_nm[i] + c.brake_torque_delta_nm[i]).max(0.0);
            let drive = d.drive_torque_nm[i] + c.drive_torque_delta_nm[i];
            ((drive - brake) / self.radius_m[i], driver)
        });
        self.asked.borrow_mut().push((s.time_s, wheels));
        c
    }
    fn statistics(&self) -> Vec<Metric> {
        self.inner.statistics()
    }
}

#[test]
fn commands_stay_within_the_plants_tire_forces() {
    let names = ["fl", "fr", "rl", "rr"];
    for car in ["seed_car", "sedan", "ev_awd"] {
        let v = vehicle(car);
        let car_model = Car::of(&v);
        let radius = car_model.wheel_radius_m;
        let static_load = car_model.static_load_n;
        for (name, mu) in [
            ("sine_with_dwell", 1.0),
            ("lane_change", 1.0),
            ("lane_change", 0.3),
            ("split_mu_braking", 1.0),
        ] {
            let options = ManeuverOptions {
                mu: (name != "split_mu_braking").then_some(mu),
                ..ManeuverOptions::default()
            };
            let m = maneuver(name, &v, options);
            for c in ACTIVE {
                let asked = Rc::new(RefCell::new(Vec::new()));
                let mut rec = Recorded {
                    inner: yawlab_controllers::build(c, &v, &toml::Table::new()).unwrap(),
                    radius_m: radius,
                    asked: asked.clone(),
                };
                let r = yawlab_sim::run(&v, &*m, &mut rec, &RunSettings::default());
                let t = r.trace.channel("time_s");
                let mut worst = 0.0f64;
                let mut at = String::new();
                let mut calls = 0;
                let (mut over, mut longest) = ([0usize; 4], 0usize);
                for (time, wheels) in asked.borrow().iter() {
                    let k = t.partition_point(|x| x < time).min(t.len() - 1);
                    for (i, (force, driver)) in wheels.iter().enumerate() {
                        let fz = r.trace.channel(&format!("fz_{}_n", names[i]))[k];
                        let wheel_mu = r.trace.channel(&format!("mu_{}", names[i]))[k];
                        let limit = (wheel_mu * fz).max(driver.abs());
                        // In shares of the wheel's grip at its static load (a nearly
                        // unloaded wheel's few newtons are not a share of nothing).
                        let excess = (force.abs() - limit) / (wheel_mu * static_load[i]);
                        over[i] = if excess > 0.15 { over[i] + 1 } else { 0 };
                        longest = longest.max(over[i]);
                        if excess > worst {
                            worst = excess;
                            at = format!(
                                "{} at {time:.2} s: asked {force:.0} N, driver {driver:.0} N, \
                                 mu Fz {:.0} N",
                                names[i],
                                wheel_mu * fz
                            );
                        }
                    }
                    calls += 1;
                }
                eprintln!(
                    "{car} {name} mu {mu} {c}: {calls} calls, largest ask beyond the tire's \
                     limit {:.1} % of mu Fz ({at}), longest beyond 15 %: {longest} calls",
                    100.0 * worst
                );
                assert!(calls > 100, "{car} {name} {c}");
                assert!(longest <= 10, "{car} {name} mu {mu} {c}: {longest} calls");
                if mu == 1.0 && name != "split_mu_braking" {
                    assert!(worst < 0.2, "{car} {name} mu {mu} {c}: {worst}");
                }
            }
        }
    }
}
