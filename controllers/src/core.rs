//! What every stability controller of this crate shares: the car, the estimator, the
//! yaw-rate reference and sideslip bound, the allocation, the common parameters, and the
//! telemetry and statistics they report.

use yawlab_sim::{ControllerTelemetry, DriverRequest, Metric, Sensors};

use yawlab_vehicle::bicycle::SingleTrack;

use crate::allocation::{Actuators, Allocation, Allocator};
use crate::car::Car;
use crate::config::{ParamSpec, Params};
use crate::estimator::{Estimate, Estimator};

/// The parameters every controller takes (before its own).
pub const COMMON_PARAMS: [ParamSpec; 11] = [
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
        "|longitudinal slip| beyond which the slip limiter (ABS, traction control) cuts the wheel's torque",
    ),
    ParamSpec::number(
        "deadband_radps",
        "rad/s",
        0.03,
        0.0,
        1.0,
        "yaw-rate error the controller ignores (plus deadband_share of the reference)",
    ),
    ParamSpec::number(
        "deadband_share",
        "-",
        0.1,
        0.0,
        1.0,
        "share of |yaw-rate reference| added to the deadband (the model's own error)",
    ),
    ParamSpec::flag(
        "reference_dynamics",
        true,
        "the reference follows the single-track model's yaw response (false: its steady state)",
    ),
    ParamSpec::number(
        "understeer_decel_gain",
        "-",
        1.0,
        0.0,
        20.0,
        "deceleration per (speed x yaw rate the driver asks beyond the friction bound); 0: off",
    ),
    ParamSpec::number(
        "max_decel_share",
        "-",
        0.5,
        0.0,
        1.0,
        "largest understeer deceleration, as a share of mu g",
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

/// How long the driver's drive torque stays cut after an understeer deceleration request,
/// s (the engine-torque reduction of an ESC is held, not switched on and off with every
/// sample of the request).
pub const DRIVE_CUT_HOLD_S: f64 = 0.5;

/// The friction bound of the yaw-rate reference, `0.85 mu g / v_x`, rad/s, at forward speed
/// `vx_mps` (m/s, > 0) on a road of friction `mu`.
pub fn yaw_rate_bound_radps(vx_mps: f64, mu: f64) -> f64 {
    yawlab_vehicle::bicycle::YAW_RATE_BOUND_FACTOR * mu.max(0.0) * yawlab_vehicle::GRAVITY_MPS2
        / vx_mps
}

/// One step of the reference model (the discrete single-track model `ad`, `bd` with the
/// road-wheel angle `delta_rad`) from `x = [v_y, r]`; beyond the yaw-rate bound both states
/// are scaled back together, so the model stays a state it could be in (its sideslip does
/// not wind up behind a clamped yaw rate).
fn step_reference(
    ad: &nalgebra::Matrix2<f64>,
    bd: &nalgebra::Matrix2<f64>,
    x: [f64; 2],
    delta_rad: f64,
    bound_radps: f64,
) -> [f64; 2] {
    let next =
        ad * nalgebra::Vector2::new(x[0], x[1]) + bd * nalgebra::Vector2::new(delta_rad, 0.0);
    let scale = if next[1].abs() > bound_radps {
        bound_radps / next[1].abs()
    } else {
        1.0
    };
    [next[0] * scale, next[1] * scale]
}

/// The steady-state reference `(beta, r)` at `vx_mps` and `delta_rad`: the yaw rate bounded
/// by `bound_radps`, the sideslip scaled like it.
fn steady_reference(st: &SingleTrack, vx_mps: f64, delta_rad: f64, bound_radps: f64) -> (f64, f64) {
    let r_ss = st.steady_state_yaw_rate_radps(vx_mps, delta_rad);
    let r = r_ss.clamp(-bound_radps, bound_radps);
    let scale = if r_ss.abs() > 1e-9 { r / r_ss } else { 1.0 };
    (st.steady_state_sideslip_rad(vx_mps, delta_rad) * scale, r)
}

/// The yaw-rate reference and the sideslip bound at one instant.
///
/// The reference is the single-track model's yaw rate for the driver's road-wheel angle at
/// the current speed (with the vehicle's understeer gradient), limited to `0.85 mu g / v_x`
/// ([`yawlab_vehicle::bicycle::SingleTrack::yaw_rate_reference_radps`]; Rajamani, *Vehicle
/// Dynamics and Control*, sec. 8). With `reference_dynamics` (the default) it is the model
/// driven through its own yaw response (the discrete single-track model stepped with the
/// measured steering, its state held inside the bound), not its steady state: a car that
/// is slower to yaw than the steady state only because of its inertia is not corrected.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Reference {
    /// Reference yaw rate, rad/s.
    pub yaw_rate_radps: f64,
    /// Sideslip bound `atan(0.02 mu g)`, rad.
    pub sideslip_bound_rad: f64,
    /// Yaw-rate error the control laws ignore, rad/s: `deadband_radps + deadband_share
    /// |r_ref|`.
    pub deadband_radps: f64,
}

/// Figures accumulated over a run.
#[derive(Clone, Copy, Debug, Default)]
struct Tally {
    unusable: u64,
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
    /// Understeer deceleration gain, dimensionless.
    pub understeer_decel_gain: f64,
    /// Largest understeer deceleration, share of mu g.
    pub max_decel_share: f64,
    /// Deadband, rad/s, and its share of the reference.
    pub deadband: (f64, f64),
    /// Whether the reference follows the model's dynamics.
    pub reference_dynamics: bool,
    /// State of the reference model, [v_y (m/s), r (rad/s)].
    reference_state: [f64; 2],
    /// The driver's drive torque stays cut until this time, s.
    drive_cut_until_s: f64,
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
            understeer_decel_gain: params.number("understeer_decel_gain"),
            max_decel_share: params.number("max_decel_share"),
            deadband: (
                params.number("deadband_radps"),
                params.number("deadband_share"),
            ),
            reference_dynamics: params.flag("reference_dynamics"),
            reference_state: [0.0; 2],
            drive_cut_until_s: f64::NEG_INFINITY,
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
        self.reference_state = [0.0; 2];
        self.drive_cut_until_s = f64::NEG_INFINITY;
    }

    /// False (and counted) when a reading or the driver's request holds a number that is
    /// not finite: the controller then commands nothing, so a NaN never travels into the
    /// plant.
    pub fn usable(&mut self, s: &Sensors, d: &DriverRequest) -> bool {
        let finite = [
            s.time_s,
            s.speed_mps,
            s.yaw_rate_radps,
            s.ax_mps2,
            s.ay_mps2,
            s.steering_wheel_angle_rad,
            d.steering_wheel_angle_rad,
        ]
        .iter()
        .chain(&s.wheel_speed_radps)
        .chain(&d.drive_torque_nm)
        .chain(&d.brake_torque_nm)
        .chain(s.true_sideslip_rad.iter())
        .all(|v| v.is_finite());
        if !finite {
            self.tally.unusable += 1;
            self.telemetry = ControllerTelemetry::default();
        }
        finite
    }

    /// Estimate the state and the reference from one reading (and start this call's
    /// telemetry).
    pub fn observe(&mut self, s: &Sensors) -> (Estimate, Reference) {
        let e = self.estimator.update(s);
        let st = &self.car.single_track;
        let vx = e.vx_mps.max(0.0);
        let yaw_rate = if self.reference_dynamics && vx > crate::estimator::MIN_SPEED_MPS {
            let (ad, bd) = st.discrete(vx, self.dt_s);
            let bound = yaw_rate_bound_radps(vx, e.mu);
            self.reference_state = step_reference(
                &ad,
                &bd,
                self.reference_state,
                e.road_wheel_angle_rad,
                bound,
            );
            self.reference_state[1]
        } else {
            self.reference_state = [0.0; 2];
            st.yaw_rate_reference_radps(vx, e.road_wheel_angle_rad, e.mu)
        };
        let r = Reference {
            yaw_rate_radps: yaw_rate,
            sideslip_bound_rad: Car::sideslip_bound_rad(e.mu),
            deadband_radps: self.deadband.0 + self.deadband.1 * yaw_rate.abs(),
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

    /// The reference over a horizon: `(beta_ref, r_ref)` (rad, rad/s) at steps 1..=n of
    /// `dt_s` ahead, with the road-wheel angle `delta0 + rate * t` (rad, rad/s). With
    /// `reference_dynamics` the reference model is stepped on from its current state (the
    /// sideslip reference its `v_y / v_x`); otherwise each step takes the steady state
    /// (the sideslip reference scaled like the bounded yaw rate). Both bounded: the yaw rate
    /// by `0.85 mu g / v_x`, the sideslip by `atan(0.02 mu g)`. Fills `out` (cleared first).
    pub fn reference_trajectory(
        &self,
        e: &Estimate,
        rate_radps: f64,
        n: usize,
        out: &mut Vec<(f64, f64)>,
    ) {
        out.clear();
        let st = &self.car.single_track;
        let vx = e.vx_mps.max(crate::estimator::MIN_SPEED_MPS);
        let bound_r = yaw_rate_bound_radps(vx, e.mu);
        let bound_b = Car::sideslip_bound_rad(e.mu);
        let delta0 = e.road_wheel_angle_rad;
        let delta = |k: usize| delta0 + rate_radps * self.dt_s * k as f64;
        if self.reference_dynamics {
            let (ad, bd) = st.discrete(vx, self.dt_s);
            let mut x = self.reference_state;
            for k in 1..=n {
                x = step_reference(&ad, &bd, x, delta(k), bound_r);
                out.push(((x[0] / vx).clamp(-bound_b, bound_b), x[1]));
            }
        } else {
            for k in 1..=n {
                let (b, r) = steady_reference(st, vx, delta(k), bound_r);
                out.push((b.clamp(-bound_b, bound_b), r));
            }
        }
    }

    /// The sideslip reference now, rad: the reference model's `v_y / v_x` with
    /// `reference_dynamics`, else the steady state scaled like the bounded yaw rate; within
    /// `atan(0.02 mu g)`.
    pub fn sideslip_reference_rad(&self, e: &Estimate, r: &Reference) -> f64 {
        let st = &self.car.single_track;
        let vx = e.vx_mps.max(crate::estimator::MIN_SPEED_MPS);
        let b = if self.reference_dynamics {
            self.reference_state[0] / vx
        } else {
            let bound = yaw_rate_bound_radps(vx, e.mu);
            steady_reference(st, vx, e.road_wheel_angle_rad, bound).0
        };
        b.clamp(-r.sideslip_bound_rad, r.sideslip_bound_rad)
    }

    /// True when the speed is high enough to act.
    pub fn active_speed(&self, e: &Estimate) -> bool {
        e.vx_mps >= self.min_speed_mps.max(crate::estimator::MIN_SPEED_MPS)
    }

    /// The deceleration the understeer intervention asks for, m/s^2 (>= 0): when the
    /// driver's steering asks for a steady-state yaw rate beyond the friction bound of the
    /// reference, `a = understeer_decel_gain * v_x * (|r_ss(delta)| - 0.85 mu g / v_x)`, at most
    /// `max_decel_share * mu g`. Slowing down is what lets an understeering car make the
    /// turn (the bound `0.85 mu g / v_x` rises as `v_x` falls); production ESC systems do
    /// it with engine-torque reduction and braking (van Zanten, SAE 2000-01-1633). Only
    /// while the car understeers (yaw rate no faster than the reference, sideslip within
    /// half its bound).
    pub fn understeer_decel_mps2(&self, s: &Sensors, e: &Estimate, r: &Reference) -> f64 {
        let st = &self.car.single_track;
        if e.vx_mps <= crate::estimator::MIN_SPEED_MPS {
            return 0.0;
        }
        // Only while the car understeers: it yaws no faster than the reference, the same
        // way, and its sideslip is within half its bound (braking an oversteering car would
        // take grip from its rear axle).
        let understeering = s.yaw_rate_radps * r.yaw_rate_radps >= 0.0
            && s.yaw_rate_radps.abs() <= r.yaw_rate_radps.abs() + r.deadband_radps
            && e.sideslip_rad.abs() <= 0.5 * r.sideslip_bound_rad;
        if !understeering {
            return 0.0;
        }
        let asked = st.steady_state_yaw_rate_radps(e.vx_mps, e.road_wheel_angle_rad);
        let bound =
            yawlab_vehicle::bicycle::YAW_RATE_BOUND_FACTOR * e.mu * yawlab_vehicle::GRAVITY_MPS2
                / e.vx_mps;
        let excess = (asked.abs() - bound).max(0.0);
        (self.understeer_decel_gain * e.vx_mps * excess)
            .min(self.max_decel_share * e.mu * yawlab_vehicle::GRAVITY_MPS2)
    }

    /// The force changes of an understeer deceleration `decel_mps2` (m/s^2, >= 0), N (<= 0):
    /// on the front wheels in proportion to their estimated loads (braking them takes grip
    /// from the front axle, which steadies the car; braking the rear would take it from the
    /// rear).
    pub fn understeer_forces_n(&self, decel_mps2: f64, e: &Estimate) -> [f64; 4] {
        let front = (e.wheel_load_n[0] + e.wheel_load_n[1]).max(1.0);
        std::array::from_fn(|i| {
            if i < 2 {
                -self.car.mass_kg * decel_mps2 * e.wheel_load_n[i] / front
            } else {
                0.0
            }
        })
    }

    /// Turn the yaw-control force changes `df_yaw` (N) into the command: add the understeer
    /// deceleration (the driver's drive torque cut, held for [`DRIVE_CUT_HOLD_S`] after the
    /// last request; the front wheels braked in proportion to their estimated loads), keep everything within the wheels' limits, and pass it
    /// through the slip limiter. Records it; `requested_nm` is the yaw moment the law
    /// asked for.
    pub fn finish(
        &mut self,
        requested_nm: f64,
        df_yaw: [f64; 4],
        s: &Sensors,
        driver: &DriverRequest,
        e: &Estimate,
        r: &Reference,
    ) -> Allocation {
        let decel = self.understeer_decel_mps2(s, e, r);
        if decel > 0.0 {
            self.drive_cut_until_s = s.time_s + DRIVE_CUT_HOLD_S;
        }
        let cutting = s.time_s < self.drive_cut_until_s;
        let effective = self.car.effective_request(driver);
        let used = if cutting {
            DriverRequest {
                drive_torque_nm: effective.drive_torque_nm.map(|t| t.min(0.0)),
                ..effective
            }
        } else {
            effective
        };
        let bounds = self.allocator.force_bounds(&used, e);
        let brake = self.understeer_forces_n(decel, e);
        let df: [f64; 4] =
            std::array::from_fn(|i| (df_yaw[i] + brake[i]).clamp(bounds[i].0, bounds[i].1));
        let mut a = self.allocator.apply_forces(df, &used, e, s, self.dt_s);
        // The limits the command keeps: the allocation's, and for a wheel driven through a
        // differential the drive torque the traction control may take away.
        a.bounds_n = std::array::from_fn(|i| {
            let (lo, hi) = bounds[i];
            let engine = if self.car.actuators[i].motor_max_nm.is_none() {
                used.drive_torque_nm[i].max(0.0) / self.car.wheel_radius_m[i]
            } else {
                0.0
            };
            (lo - engine, hi)
        });
        for i in 0..4 {
            a.command.drive_torque_delta_nm[i] +=
                used.drive_torque_nm[i] - driver.drive_torque_nm[i];
        }
        let c = &a.command;
        let finite = c
            .drive_torque_delta_nm
            .iter()
            .chain(&c.brake_torque_delta_nm)
            .all(|v| v.is_finite())
            && c.steer_addition_rad.is_finite();
        if !finite {
            // Never reached with finite readings; a guard, not a path.
            a = Allocation {
                bounds_n: a.bounds_n,
                ..Allocation::default()
            };
        }
        self.telemetry.deceleration_request_mps2 = decel;
        self.record(requested_nm, &a);
        a
    }

    /// Allocate a requested yaw moment ([`Allocator::moment_to_forces`]; oversteer: the
    /// moment opposes the reference yaw rate, or the car's yaw rate) and
    /// [`Core::finish`] it.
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
        let effective = self.car.effective_request(driver);
        let bounds = self.allocator.force_bounds(&effective, e);
        let df = self.allocator.moment_to_forces(
            mz_nm,
            &bounds,
            &effective,
            e.road_wheel_angle_rad,
            oversteer,
        );
        self.finish(mz_nm, df, s, driver, e, r)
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
            Metric::info("unusable readings (no command)", t.unusable as f64, "calls"),
            Metric::info(
                "slip-limiter interventions",
                self.allocator.limiter.interventions as f64,
                "calls",
            ),
        ]
    }
}
