//! yawlab's maneuver catalogue, each with the figures of the standard it follows (see each
//! module) and its own metrics and pass criteria:
//!
//! | name | standard |
//! |---|---|
//! | `lane_change` | ISO 3888-1 double lane change |
//! | `obstacle_avoidance` | ISO 3888-2 obstacle avoidance ("moose test") |
//! | `sine_with_dwell` | FMVSS 126 / UN R140 sine with dwell |
//! | `step_steer` | ISO 7401 step steer |
//! | `pulse_steer` | ISO 7401 pulse steer |
//! | `constant_radius` | ISO 4138 steady-state circular driving |
//! | `split_mu_braking` | ISO 14512 straight-ahead braking on split friction, open loop |
//! | `seed_straight` | the seed paper's Figure 8: equal rear torques, no steering |
//! | `seed_torque_split` | the seed paper's Figure 9: unequal rear torques, no steering |
//! | `random_steer` | none: seeded band-limited random steering at a held speed |
#![warn(missing_docs)]

pub mod constant_radius;
pub mod filters;
pub mod lane_change;
mod options;
pub mod pulse_steer;
pub mod random_steer;
pub mod seed;
pub mod sine_with_dwell;
pub mod split_mu_braking;
pub mod step_steer;

pub use options::{ManeuverOptions, MAX_MU, MAX_SPEED_KMH};
use yawlab_sim::Maneuver;

/// The maneuvers by name, in catalogue order, with a one-line description each.
pub const CATALOGUE: [(&str, &str); 10] = [
    ("lane_change", "ISO 3888-1 double lane change, closed loop, 80 km/h"),
    ("obstacle_avoidance", "ISO 3888-2 obstacle avoidance (moose test), closed loop, 80 km/h, throttle released"),
    ("sine_with_dwell", "FMVSS 126 sine with dwell: calibration, amplitude series, stability and responsiveness criteria"),
    ("step_steer", "ISO 7401 step steer: response times, overshoot, TB factor"),
    ("pulse_steer", "ISO 7401 pulse steer: yaw-rate frequency response"),
    ("constant_radius", "ISO 4138 steady-state circular driving: understeer gradient"),
    ("split_mu_braking", "ISO 14512 straight-ahead braking on split mu, open loop, 100 km/h: yaw, deviation, stopping distance"),
    ("seed_straight", "seed paper Fig. 8: equal drive torque on both rear wheels, no steering"),
    ("seed_torque_split", "seed paper Fig. 9: unequal rear drive torques, no steering"),
    ("random_steer", "random steering (no standard): seeded sines in 0.2-1.2 Hz at 3 A, 80 km/h, 10 s"),
];

/// Names of the maneuvers, in catalogue order.
pub fn names() -> Vec<&'static str> {
    CATALOGUE.iter().map(|(n, _)| *n).collect()
}

/// A maneuver by name, configured by `options`; `None` for an unknown name (the caller lists
/// [`names`]).
pub fn build(name: &str, options: &ManeuverOptions) -> Option<Box<dyn Maneuver>> {
    Some(match name {
        "lane_change" => Box::new(sized(lane_change::LaneChange::iso_3888_1(options), options)),
        "obstacle_avoidance" => {
            Box::new(sized(lane_change::LaneChange::iso_3888_2(options), options))
        }
        "sine_with_dwell" => Box::new(sine_with_dwell::SineWithDwell::new(options)),
        "step_steer" => Box::new(step_steer::StepSteer::new(options)),
        "pulse_steer" => Box::new(pulse_steer::PulseSteer::new(options)),
        "constant_radius" => Box::new(constant_radius::ConstantRadius::new(options)),
        "split_mu_braking" => Box::new(split_mu_braking::SplitMuBraking::new(options)),
        "seed_straight" => Box::new(seed::SeedRun::straight(options)),
        "seed_torque_split" => Box::new(seed::SeedRun::torque_split(options)),
        "random_steer" => Box::new(random_steer::RandomSteer::new(options)),
        _ => return None,
    })
}

/// A lane change with its gates sized for the body width in the options, if given.
fn sized(m: lane_change::LaneChange, options: &ManeuverOptions) -> lane_change::LaneChange {
    match options.body_width_m {
        Some(b) => m.with_body_width(b),
        None => m,
    }
}
