//! What every stability controller of this crate shares: the car, the estimator, the
//! yaw-rate reference and sideslip bound, the allocation, the common parameters, and the
//! telemetry and statistics they report.

use yawlab_sim::{ControllerTelemetry, DriverRequest, Metric, Sensors};

use crate::allocation::{Actuators, Allocation, Allocator};
use crate::car::Car;
use crate::config::{ParamSpec, Params};
use crate::estimator::{Estimate, Estimator};

/// The parameters every controller takes (before its own).
pub const COMMON_PARAMS: [ParamSpec; 6] = [
    ParamSpec::number("rate_hz", "Hz", 100.0, 10.0, 1000.0, "control rate"),
    ParamSpec::number(
        "mu",
        "-",
        1.0,
        0.05,
        2.0,
        "largest road friction the controller assumes (the yaw-rate and sideslip bounds)",
    ),
    ParamSpec::flag(
        "estimate_mu",
        true,
        "lower the friction from the measured accelerations when the tires saturate",
    ),
    ParamSpec::choice(
        "allocation",
        "auto",
        Actuators::WORDS,
        "actuators: wheel motors where the car has them, then brakes (auto); brakes; motors",
    ),
    ParamSpec::number(
        "slip_limit",
        "-",
        0.12,
        0.02,
        0.5,
        "|longitudinal slip| beyond which the slip limiter withdraws the added torque",
    ),
    ParamSpec::number(
        "min_speed_mps",
        "m/s",
        5.0,
        0.0,
        60.0,
        "below this speed the controller does nothing",
    ),
];

/// The yaw-rate reference and the sideslip bound at one instant.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Reference {
    /// Reference yaw rate, rad/s: the single-track model's steady state for the driver's
    /// road-wheel angle at the current speed, limited to `0.85 mu g / v_x`.
    pub yaw_rate_radps: f64,
    /// Sideslip bound `atan(0.02 mu g)`, rad.
    pub sideslip_bound_rad: f64,
}

/// Figures accumulated over a run.
#[derive(Clone, Copy, Debug, Default)]
struct Tally {
    calls: u64,
    active: u64,
    abs_moment_sum: f64,
    peak_moment: f64,
}

/// The shared part of a controller.
#[derive(Clone, Debug)]
pub struct Core {
    /// The car.
    pub car: Car,
    /// The estimator.
    pub estimator: Estimator,
    /// The allocator.
    pub allocator: Allocator,
    /// Below this speed the controller does nothing, m/s.
    pub min_speed_mps: f64,
    /// Control period, s.
    pub dt_s: f64,
    /// The last call's telemetry.
    pub telemetry: ControllerTelemetry,
    tally: Tally,
}

impl Core {
    /// From the car and the common parameters.
    pub fn new(car: Car, params: &Params) -> Self {
        let rate_hz = params.number("rate_hz");
        let estimator = Estimator::new(&car, params.number("mu"), params.flag("estimate_mu"));
        let allocator = Allocator::new(
            &car,
            Actuators::from_word(params.word("allocation")),
            params.number("slip_limit"),
        );
        Self {
            car,
            estimator,
            allocator,
            min_speed_mps: params.number("min_speed_mps"),
            dt_s: 1.0 / rate_hz,
            telemetry: ControllerTelemetry::default(),
            tally: Tally::default(),
        }
    }

    /// Back to the start of a run.
    pub fn reset(&mut self) {
        self.estimator.reset();
        self.allocator.reset();
        self.telemetry = ControllerTelemetry::default();
        self.tally = Tally::default();
    }

    /// Estimate the state and the reference from one reading (and start this call's
    /// telemetry).
    pub fn observe(&mut self, s: &Sensors) -> (Estimate, Reference) {
        let e = self.estimator.update(s);
        let r = Reference {
            yaw_rate_radps: self.car.single_track.yaw_rate_reference_radps(
                e.vx_mps.max(0.0),
                e.road_wheel_angle_rad,
                e.mu,
            ),
            sideslip_bound_rad: Car::sideslip_bound_rad(e.mu),
        };
        self.telemetry = ControllerTelemetry {
            yaw_rate_reference_radps: r.yaw_rate_radps,
            sideslip_estimate_rad: e.sideslip_rad,
            mu_estimate: e.mu,
            ..ControllerTelemetry::default()
        };
        self.tally.calls += 1;
        (e, r)
    }

    /// True when the speed is high enough to act.
    pub fn active_speed(&self, e: &Estimate) -> bool {
        e.vx_mps >= self.min_speed_mps.max(crate::estimator::MIN_SPEED_MPS)
    }

    /// Allocate a requested yaw moment and record it (oversteer: the moment opposes the
    /// reference yaw rate, or the car yaws beyond it).
    pub fn allocate(
        &mut self,
        mz_nm: f64,
        s: &Sensors,
        driver: &DriverRequest,
        e: &Estimate,
        r: &Reference,
    ) -> Allocation {
        let oversteer =
            mz_nm * s.yaw_rate_radps.signum() < 0.0 || mz_nm * r.yaw_rate_radps.signum() < 0.0;
        let a = self
            .allocator
            .allocate_moment(mz_nm, driver, e, s, oversteer, self.dt_s);
        self.record(mz_nm, &a);
        a
    }

    /// Record what was asked and applied in the telemetry and the tally.
    pub fn record(&mut self, requested_nm: f64, a: &Allocation) {
        self.telemetry.yaw_moment_request_nm = requested_nm;
        self.telemetry.yaw_moment_applied_nm = a.yaw_moment_nm;
        // A command of more than 10 N*m at some wheel (noise-level commands are not
        // activity).
        let c = &a.command;
        let busy = c
            .drive_torque_delta_nm
            .iter()
            .chain(&c.brake_torque_delta_nm)
            .any(|t| t.abs() > 10.0);
        if busy {
            self.tally.active += 1;
        }
        self.tally.abs_moment_sum += a.yaw_moment_nm.abs();
        self.tally.peak_moment = self.tally.peak_moment.max(a.yaw_moment_nm.abs());
    }

    /// The shared statistics of a run.
    pub fn statistics(&self) -> Vec<Metric> {
        let t = &self.tally;
        let n = t.calls.max(1) as f64;
        vec![
            Metric::info("controller calls", t.calls as f64, ""),
            Metric::info(
                "share of calls with a command",
                100.0 * t.active as f64 / n,
                "%",
            ),
            Metric::info("mean |yaw moment applied|", t.abs_moment_sum / n, "N*m"),
            Metric::info("peak |yaw moment applied|", t.peak_moment, "N*m"),
            Metric::info(
                "slip-limiter interventions",
                self.allocator.limiter.interventions as f64,
                "calls",
            ),
        ]
    }
}
