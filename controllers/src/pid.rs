//! `pid`: the yaw-rate PID ESC, the classical baseline a production ESC resembles.
//!
//! ```text
//! e      = r_ref - r                                  (yaw-rate error, rad/s)
//! e_db   = sign(e) max(|e| - deadband, 0)             (the shared deadband, continuous)
//! g(v)   = speed schedule: gain_at_low_speed at v <= low_speed_mps, 1 at v >= high_speed_mps,
//!          linear between
//! M_yaw  = g(v) (kp e_db + ki integral(e_db) + kd d(e_db)/dt)
//! M_beta = sideslip_gain (beta - clamp(beta, -b, b)),  b = sideslip_threshold * atan(0.02 mu g)
//! M_z    = clamp(M_yaw + M_beta, -max_yaw_moment_nm, max_yaw_moment_nm)
//! ```
//!
//! - Sideslip override: while the sideslip is beyond its threshold, a yaw-rate term that
//!   would turn the car further into the slide (the opposite sign of `M_beta`) is dropped.
//! - Anti-windup: the integral is clamped to `integral_limit_nm` of moment, it does not grow
//!   while the allocation cannot deliver the moment asked for (conditional integration), and
//!   it decays with 0.5 s inside the deadband.
//! - The derivative is of the error, through a first-order filter of 20 ms.
//! - Below `min_speed_mps` the controller is idle and its integral cleared.
//!
//! The moment is allocated by [`crate::allocation`] (motors and/or brakes, `allocation`).
//! Sideslip: the shared estimator's ([`crate::estimator`]); friction: configured `mu`,
//! lowered by the estimator when `estimate_mu`.

use yawlab_sim::{
    ActuatorCommand, Controller, ControllerTelemetry, DriverRequest, Metric, Sensors,
};

use crate::config::{ParamSpec, Params};
use crate::core::{Core, Reference};
use crate::estimator::Estimate;

/// The PID's own parameters (after [`crate::core::COMMON_PARAMS`]).
pub const PARAMS: [ParamSpec; 10] = [
    ParamSpec::number(
        "kp",
        "N*m/(rad/s)",
        25000.0,
        0.0,
        1e6,
        "proportional gain on the yaw-rate error",
    ),
    ParamSpec::number(
        "ki",
        "N*m/rad",
        50000.0,
        0.0,
        1e7,
        "integral gain (yaw-rate error integrated over time)",
    ),
    ParamSpec::number("kd", "N*m/(rad/s^2)", 300.0, 0.0, 1e5, "derivative gain"),
    ParamSpec::number(
        "sideslip_gain",
        "N*m/rad",
        150000.0,
        0.0,
        1e7,
        "yaw moment per rad of sideslip beyond its threshold",
    ),
    ParamSpec::number(
        "sideslip_threshold",
        "-",
        0.5,
        0.05,
        1.0,
        "share of the sideslip bound atan(0.02 mu g) where the sideslip term starts",
    ),
    ParamSpec::number(
        "low_speed_mps",
        "m/s",
        10.0,
        0.0,
        100.0,
        "speed of the low end of the gain schedule",
    ),
    ParamSpec::number(
        "high_speed_mps",
        "m/s",
        30.0,
        0.0,
        100.0,
        "speed of the high end of the gain schedule (gain factor 1)",
    ),
    ParamSpec::number(
        "gain_at_low_speed",
        "-",
        1.5,
        0.0,
        10.0,
        "gain factor at and below low_speed_mps",
    ),
    ParamSpec::number(
        "integral_limit_nm",
        "N*m",
        3000.0,
        0.0,
        1e5,
        "largest moment of the integral term",
    ),
    ParamSpec::number(
        "max_yaw_moment_nm",
        "N*m",
        10000.0,
        0.0,
        1e5,
        "largest yaw moment asked of the allocation",
    ),
];

/// The yaw-rate PID ESC.
#[derive(Clone, Debug)]
pub struct Pid {
    core: Core,
    /// Gains and limits, as configured.
    pub gains: PidGains,
    integral: f64,
    last_error: f64,
    derivative: f64,
    saturated: bool,
    first: bool,
}

/// The PID's gains and limits (see the module documentation for their meaning).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PidGains {
    /// N*m/(rad/s).
    pub kp: f64,
    /// N*m/rad.
    pub ki: f64,
    /// N*m/(rad/s^2).
    pub kd: f64,
    /// N*m/rad.
    pub sideslip_gain: f64,
    /// Share of the bound, dimensionless.
    pub sideslip_threshold: f64,
    /// m/s.
    pub low_speed_mps: f64,
    /// m/s.
    pub high_speed_mps: f64,
    /// Dimensionless.
    pub gain_at_low_speed: f64,
    /// N*m.
    pub integral_limit_nm: f64,
    /// N*m.
    pub max_yaw_moment_nm: f64,
}

impl PidGains {
    /// From checked parameters.
    pub fn from_params(p: &Params) -> Self {
        Self {
            kp: p.number("kp"),
            ki: p.number("ki"),
            kd: p.number("kd"),
            sideslip_gain: p.number("sideslip_gain"),
            sideslip_threshold: p.number("sideslip_threshold"),
            low_speed_mps: p.number("low_speed_mps"),
            high_speed_mps: p.number("high_speed_mps"),
            gain_at_low_speed: p.number("gain_at_low_speed"),
            integral_limit_nm: p.number("integral_limit_nm"),
            max_yaw_moment_nm: p.number("max_yaw_moment_nm"),
        }
    }

    /// The gain factor of the speed schedule at `v_mps`.
    pub fn schedule(&self, v_mps: f64) -> f64 {
        let (lo, hi) = (
            self.low_speed_mps,
            self.high_speed_mps.max(self.low_speed_mps),
        );
        if v_mps >= hi {
            1.0
        } else if v_mps <= lo {
            self.gain_at_low_speed
        } else {
            let t = (v_mps - lo) / (hi - lo);
            self.gain_at_low_speed + t * (1.0 - self.gain_at_low_speed)
        }
    }
}

impl Pid {
    /// A PID for a car, with checked parameters (common and own).
    pub fn new(core: Core, params: &Params) -> Self {
        Self {
            core,
            gains: PidGains::from_params(params),
            integral: 0.0,
            last_error: 0.0,
            derivative: 0.0,
            saturated: false,
            first: true,
        }
    }

    /// The yaw moment the law asks for, N*m (also used by the MPC as its fallback).
    pub fn moment(&mut self, s: &Sensors, e: &Estimate, r: &Reference) -> f64 {
        let g = &self.gains;
        let dt = self.core.dt_s;
        let error = r.yaw_rate_radps - s.yaw_rate_radps;
        let e_db = error.signum() * (error.abs() - r.deadband_radps).max(0.0);
        let k = g.schedule(e.vx_mps);
        if e_db == 0.0 {
            self.integral *= (-dt / 0.5).exp();
        } else if !self.saturated {
            self.integral += e_db * dt;
        }
        if g.ki > 0.0 {
            let limit = g.integral_limit_nm / (g.ki * k.max(1e-9));
            self.integral = self.integral.clamp(-limit, limit);
        }
        let raw = if self.first {
            0.0
        } else {
            (e_db - self.last_error) / dt
        };
        self.first = false;
        self.last_error = e_db;
        let alpha = dt / (0.02 + dt);
        self.derivative += alpha * (raw - self.derivative);
        let mut yaw = k * (g.kp * e_db + g.ki * self.integral + g.kd * self.derivative);
        let b = g.sideslip_threshold * r.sideslip_bound_rad;
        let excess = e.sideslip_rad - e.sideslip_rad.clamp(-b, b);
        let beta = g.sideslip_gain * excess;
        if excess != 0.0 && yaw * excess < 0.0 {
            yaw = 0.0;
        }
        (yaw + beta).clamp(-g.max_yaw_moment_nm, g.max_yaw_moment_nm)
    }

    /// Bumpless transfer: while another law drives the car (the MPC this PID stands behind),
    /// set the integral so that the last [`Pid::moment`] would have been `applied_nm`
    /// (N*m; back-calculation, within the integral's limit), so the PID takes over from
    /// the moment in use instead of from a stale or wound-up integral.
    pub fn track(&mut self, applied_nm: f64, e: &Estimate, r: &Reference) {
        let g = &self.gains;
        let k = g.schedule(e.vx_mps).max(1e-9);
        if g.ki <= 0.0 {
            return;
        }
        let b = g.sideslip_threshold * r.sideslip_bound_rad;
        let excess = e.sideslip_rad - e.sideslip_rad.clamp(-b, b);
        let yaw = applied_nm - g.sideslip_gain * excess;
        let integral_term = yaw / k - g.kp * self.last_error - g.kd * self.derivative;
        let limit = g.integral_limit_nm / (g.ki * k);
        self.integral = (integral_term / g.ki).clamp(-limit, limit);
        self.saturated = false;
    }

    /// Anti-windup: tell the PID what the allocation gave of the moment it asked for (N*m);
    /// its integral stops growing while the two differ (conditional integration).
    pub fn note_allocation(&mut self, asked_nm: f64, given_nm: f64) {
        self.saturated = (given_nm - asked_nm).abs() > 0.1 * asked_nm.abs() + 1.0;
    }

    fn clear(&mut self) {
        self.integral = 0.0;
        self.last_error = 0.0;
        self.derivative = 0.0;
        self.saturated = false;
        self.first = true;
    }
}

impl Controller for Pid {
    fn name(&self) -> &str {
        "pid"
    }

    fn reset(&mut self) {
        self.core.reset();
        self.clear();
    }

    fn update(&mut self, s: &Sensors, driver: &DriverRequest) -> ActuatorCommand {
        if !self.core.usable(s, driver) {
            return ActuatorCommand::default();
        }
        let (e, r) = self.core.observe(s);
        if !self.core.active_speed(&e) {
            self.clear();
            return ActuatorCommand::default();
        }
        let mz = self.moment(s, &e, &r);
        let a = self.core.allocate(mz, s, driver, &e, &r);
        self.note_allocation(mz, a.yaw_moment_nm);
        a.command
    }

    fn telemetry(&self) -> ControllerTelemetry {
        self.core.telemetry
    }

    fn statistics(&self) -> Vec<Metric> {
        self.core.statistics()
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::car::Car;
    use yawlab_vehicle::load_vehicle;

    fn pid() -> Pid {
        let car = Car::of(&load_vehicle("sedan").unwrap());
        let specs = crate::params("pid").unwrap();
        let p = Params::read("pid", &specs, &toml::Table::new()).unwrap();
        Pid::new(Core::new(car, &p), &p)
    }

    #[test]
    fn tracking_makes_the_takeover_bumpless() {
        let mut c = pid();
        let e = Estimate {
            vx_mps: 25.0,
            mu: 1.0,
            ..Estimate::default()
        };
        let r = Reference {
            yaw_rate_radps: 0.3,
            sideslip_bound_rad: 0.2,
            deadband_radps: 0.03,
        };
        let s = Sensors {
            yaw_rate_radps: 0.2,
            ..Sensors::default()
        };
        // While another law applies 1500 N*m the PID's output is pulled to it.
        for _ in 0..20 {
            c.moment(&s, &e, &r);
            c.track(1500.0, &e, &r);
        }
        let next = c.moment(&s, &e, &r);
        // One more step of integration of the same error: within ki dt e of the moment.
        let step = 1.5 * c.gains.ki * 0.01 * 0.07;
        assert!((next - 1500.0).abs() <= step + 1e-6, "{next}");
        // Untracked, the same PID would have asked for its own moment.
        let mut own = pid();
        let mut m = 0.0;
        for _ in 0..21 {
            m = own.moment(&s, &e, &r);
        }
        assert!((m - 1500.0).abs() > 500.0, "{m}");
        // Anti-windup: while the allocation cannot give the moment, the integral holds.
        let mut held = pid();
        held.moment(&s, &e, &r);
        held.note_allocation(5000.0, 100.0);
        let before = held.integral;
        held.moment(&s, &e, &r);
        assert_eq!(held.integral, before);
    }
}
