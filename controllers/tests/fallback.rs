//! The MPC's fallback PID is the one the user configured: its own keys from a
//! `[fallback_pid]` table (checked, named in errors), the common ones the MPC's; and it is
//! the law that acts when a QP is not solved.

mod common;

use common::{maneuver, statistic, vehicle};
use yawlab_maneuvers::ManeuverOptions;
use yawlab_sim::RunSettings;

fn build(config: &str) -> Result<Box<dyn yawlab_sim::Controller + Send>, String> {
    let v = vehicle("sedan");
    yawlab_controllers::build("mpc", &v, &config.parse().unwrap()).map_err(|e| e.to_string())
}

#[test]
fn the_fallback_table_is_checked_and_named() {
    assert!(build("[fallback_pid]\nkp = 1000.0\nki = 0.0").is_ok());
    let e = build("[fallback_pid]\nkq = 1.0").err().unwrap();
    assert!(e.contains("fallback_pid.kq") && e.contains("kp"), "{e}");
    let e = build("[fallback_pid]\nkp = -1.0").err().unwrap();
    assert!(e.contains("fallback_pid.kp"), "{e}");
    let e = build("[fallback_pid]\nmu = 0.5").err().unwrap();
    assert!(
        e.contains("fallback_pid.mu") && e.contains("top level"),
        "{e}"
    );
    let e = build("fallback_pid = 3").err().unwrap();
    assert!(e.contains("fallback_pid"), "{e}");
}

#[test]
fn the_configured_fallback_is_the_one_that_acts() {
    // Five solver iterations are too few for some QPs of the seed car's sine with dwell: the
    // fallback acts there (the sedan's QPs, since its suspension kinematics, all solve in
    // five). A fallback with every gain zero asks for no moment, like no fallback.
    let v = vehicle("seed_car");
    let m = maneuver("sine_with_dwell", &v, ManeuverOptions::default());
    let run = |config: &str| {
        let mut c = yawlab_controllers::build("mpc", &v, &config.parse().unwrap()).unwrap();
        yawlab_sim::run(&v, &*m, &mut *c, &RunSettings::default())
    };
    let starved = "max_iter = 5\n";
    let none = run(&format!("{starved}fallback = 'none'"));
    let zero = run(&format!(
        "{starved}[fallback_pid]\nkp = 0.0\nki = 0.0\nkd = 0.0\nsideslip_gain = 0.0"
    ));
    let default = run(starved);
    let fallbacks = statistic(&zero, "fallbacks applied");
    assert!(fallbacks >= 1.0, "{fallbacks}");
    let yaw = |r: &yawlab_sim::RunResult| r.trace.channel("yaw_rate_radps").to_vec();
    assert_eq!(
        yaw(&none),
        yaw(&zero),
        "a zero-gain fallback commands nothing"
    );
    assert_ne!(yaw(&zero), yaw(&default), "the default gains act");
}
