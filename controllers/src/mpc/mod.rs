//! `mpc`: torque-vectoring linear time-varying model predictive control, one QP per control
//! step solved by clarabel.
//!
//! # Prediction model
//!
//! [`model`]: the single-track motion in sideslip and yaw rate with the four wheels'
//! lateral forces linearised at combined slip, at each wheel's slip angle and current
//! longitudinal force, from the car's own tire model (so braking a wheel lowers its
//! predicted side force, and a saturated wheel's slope is near zero), and the four
//! actuators' first-order lags (the brake's or the motor's time constant) as states.
//! Re-linearised at every control step about the current estimate; the driver's steering
//! over the horizon is a known disturbance, held or extrapolated with its current rate
//! (`steering`). Discretised at the control period by the zero-order hold.
//!
//! The measurement is older than the command by `delay_steps` control steps (the sensors'
//! sampling and transport delay: production sensors are 10 ms late, one step at 100 Hz):
//! the prediction starts from the measured state and the actuator states of that instant,
//! and runs the commands already sent through those first steps before the first free
//! move.
//!
//! # The QP
//!
//! [`qp`]: move blocking (the inputs may change at `input_blocks` points of the horizon:
//! the first free step alone, then the rest in equal blocks), condensed but for the
//! sideslip: the predicted states are affine in the inputs and are substituted, so the
//! variables are 4 inputs (the yaw-control force change commanded at each wheel, kN) per
//! block, each step's sideslip (tied to the inputs by an equality) and one sideslip slack.
//! Minimise
//!
//! ```text
//! sum_k [q_yaw_rate (r_k - r_ref)^2 + q_sideslip (beta_k - beta_ref)^2 + r_force |u_k|^2]
//!     + r_rate sum_j |v_j - v_{j-1}|^2 + slack_linear s + slack_quadratic s^2
//!     + brake_cost sum_k sum_(brake-only wheels) |u_k,i|
//! ```
//!
//! (`u_k` the input of the block of step k, `v_{-1}` the yaw-control part of the last
//! command, without the understeer braking; `r_ref`, `beta_ref` the shared reference over
//! the horizon, [`crate::core::Core::reference_trajectory`], the yaw-rate target less
//! `heading_gain` times the heading error against the reference (the integral of `r -
//! r_ref` beyond the deadband, forgotten over [`HEADING_MEMORY_S`]: the car's heading is
//! held, not only its yaw rate, which is what keeps a car braked on split friction pointed
//! down its lane; with `steer`, once an intervention begins, the integral of the whole
//! error until the heading is back within [`HEADING_SETTLED_RAD`], since steering costs no
//! deceleration) and
//! moved toward the measured yaw rate by the deadband) subject to the dynamics (substituted), hard
//! limits on each input (the actuator and `mu Fz` friction limits of
//! [`crate::allocation::Allocator::force_bounds`]; the understeer braking comes on top, the
//! allocation keeping the sum within the limits, so the yaw control cannot undo it) and
//! the soft sideslip bound `|beta_k| <= atan(0.02 mu g) + s` at every step, `s >= 0`. The understeer braking ([`crate::core::Core::understeer_forces_n`])
//! enters the prediction as a known part of every wheel's command.
//!
//! The problem is built once ([`Mpc::new`], with the model of the car driving straight, as
//! the solver scales the problem from the matrices it is set up with) and updated in place
//! every step (`update_P`, `update_A`, `update_b`, `update_q`), with presolve off and
//! structural zeros kept as clarabel requires for updates. Clarabel has no warm start: each solve starts cold. The
//! solver's own `time_limit` would count set-up and earlier solves, so the budget is
//! deterministic instead: `max_iter` iterations. Solves longer than the control period are
//! counted, not acted upon (acting on wall time would make runs irreproducible).
//!
//! While the yaw-rate error is inside the shared deadband and the sideslip within half its
//! bound, no QP is solved and no yaw command given (counted as "calls inside the deadband").
//!
//! # Fallback
//!
//! When the solver does not return `Solved` or `AlmostSolved`, or its solution is not
//! finite, the step applies the PID's yaw moment through the allocation instead
//! (`fallback = "pid"`) or no command (`"none"`), and counts it. The fallback PID takes the
//! MPC's common parameters and its own from a `[fallback_pid]` table of the MPC's
//! configuration (the PID's keys); it runs every step on the MPC's estimate, and while the
//! MPC drives its integrator tracks the yaw moment applied (back-calculation), so it takes
//! over without a bump; while it drives, its integral stops growing when the allocation
//! cannot give its moment (anti-windup). The command goes through the slip limiter like
//! every controller's.

pub mod model;
pub mod qp;

use clarabel::algebra::CscMatrix;
use clarabel::solver::{
    DefaultSettingsBuilder, DefaultSolver, IPSolver, NonnegativeConeT, SolverStatus, ZeroConeT,
};
use nalgebra::SVector;
use yawlab_sim::{
    ActuatorCommand, Controller, ControllerTelemetry, DriverRequest, Metric, Sensors,
};

use crate::config::{ParamSpec, Params};
use crate::core::{Core, Reference};
use crate::estimator::Estimate;
use crate::pid::Pid;
use model::NW as NU;
use model::{OperatingPoint, NX};
use qp::{build_a, build_p, Layout, Prediction, Weights, STEER};

/// The MPC's own parameters (after [`crate::core::COMMON_PARAMS`]).
pub const PARAMS: [ParamSpec; 19] = [
    ParamSpec::integer("horizon", 20, 2, 200, "prediction horizon, control steps"),
    ParamSpec::integer("input_blocks", 4, 1, 200, "free input moves over the horizon (move blocking: the first free step alone, the rest in equal blocks)"),
    ParamSpec::integer("delay_steps", 1, 0, MAX_DELAY as i64, "control steps from the measurement to the command taking effect (production sensors: 10 ms, one step at 100 Hz; ideal sensors: 0)"),
    ParamSpec::number("q_yaw_rate", "1/(rad/s)^2", 400.0, 0.0, 1e9, "weight on the yaw-rate error"),
    ParamSpec::number("q_sideslip", "1/rad^2", 100.0, 0.0, 1e9, "weight on the sideslip error"),
    ParamSpec::number("r_force", "1/kN^2", 0.2, 1e-9, 1e9, "weight on each wheel's force change"),
    ParamSpec::number("r_rate", "1/kN^2", 0.02, 0.0, 1e9, "weight on each commanded force change's change per step (small: with the actuators' lag in the model a command may lead the force it asks for)"),
    ParamSpec::number("slack_linear", "1/rad", 1000.0, 0.0, 1e9, "linear weight on the sideslip-bound slack"),
    ParamSpec::number("slack_quadratic", "1/rad^2", 1e5, 1e-6, 1e12, "quadratic weight on the sideslip-bound slack"),
    ParamSpec::number("brake_cost", "1/kN", 2.0, 0.0, 1e6, "linear cost of friction braking per kN and step (motor torque is free of it), so the brakes are used only where they pay off"),
    ParamSpec::integer("max_iter", 50, 5, 1000, "solver iteration budget per step"),
    ParamSpec::choice("steering", "held", &["held", "extrapolated"], "the driver's steering over the horizon"),
    ParamSpec::choice("fallback", "pid", &["pid", "none"], "command when the QP is not solved (the PID's own parameters from a [fallback_pid] table)"),
    ParamSpec::flag("steer", false, "integrated steering: a front road-wheel steering addition as a decision variable, blended with the wheel forces"),
    ParamSpec::number("steer_max_deg", "deg", 3.0, 0.0, 10.0, "largest steering addition, at the road wheels"),
    ParamSpec::number("steer_rate_degps", "deg/s", 40.0, 1.0, 1000.0, "largest rate of the steering addition, at the road wheels"),
    ParamSpec::number("r_steer", "1/rad^2", 5000.0, 0.0, 1e9, "weight on the steering addition per step"),
    ParamSpec::number("r_steer_rate", "1/rad^2", 1000.0, 0.0, 1e9, "weight on the steering addition's change per step"),
    ParamSpec::number("heading_gain", "1/s", 2.0, 0.0, 20.0, "the yaw-rate target less this times the heading error against the reference (its integral, forgotten over 3 s), so the car's heading is held, not only its yaw rate (0: off; with steer, the whole yaw-rate error from the start of an intervention until the heading is back within 0.5 deg)"),
];

/// Time over which the heading error of the heading hold is forgotten, s.
pub const HEADING_MEMORY_S: f64 = 3.0;

/// Heading error below which an intervention with steering ends, rad (0.5 deg).
pub const HEADING_SETTLED_RAD: f64 = 0.5 * std::f64::consts::PI / 180.0;

/// Largest `delay_steps`.
pub const MAX_DELAY: usize = 4;

/// Solver figures over a run.
#[derive(Clone, Debug, Default)]
struct SolveTally {
    solves: u64,
    solved: u64,
    almost: u64,
    failed: u64,
    fallbacks: u64,
    idle: u64,
    over_period: u64,
    iterations: Vec<u32>,
    times_s: Vec<f64>,
}

/// What the MPC remembers of the commands it sent, for the actuator states and the delay.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
struct Actuation {
    /// The applied force changes (the actuators' lag states) at this call (index 0) and the
    /// calls before it, kN.
    lag_kn: [[f64; NU]; MAX_DELAY + 1],
    /// The force changes sent at the last call (index 0) and the ones before it, kN.
    sent_kn: [[f64; NU]; MAX_DELAY],
    /// The yaw-control part of the last command (without the understeer braking), kN.
    last_yaw_kn: [f64; NU],
    /// The steering additions sent at the last call (index 0) and before, rad.
    steer_sent_rad: [f64; MAX_DELAY],
}

/// The torque-vectoring MPC.
pub struct Mpc {
    core: Core,
    fallback_pid: Option<Pid>,
    layout: Layout,
    q_yaw_rate: f64,
    q_sideslip: f64,
    r_rate: f64,
    slack_linear: f64,
    brake_cost: f64,
    extrapolate: bool,
    solver: DefaultSolver<f64>,
    /// The cost matrix (its constant part in `p0`, the yaw rate's terms added each step).
    p: CscMatrix<f64>,
    p0: Vec<f64>,
    a: CscMatrix<f64>,
    q: Vec<f64>,
    b: Vec<f64>,
    /// Where the sideslip equalities' input entries sit in `a` ([`build_a`]).
    slots: Vec<usize>,
    prediction: Prediction,
    /// Largest steering addition, rad, and its rate, rad/s.
    steer_limits: (f64, f64),
    r_steer_rate: f64,
    peak_steer_rad: f64,
    heading_gain: f64,
    /// Heading error against the yaw-rate reference, rad (heading hold).
    heading_err_rad: f64,
    /// An intervention with steering is under way: the heading hold counts the whole
    /// yaw-rate error until the heading has settled.
    heading_held: bool,
    /// Per wheel `exp(-dt / tau)` of its actuator's lag over one control period.
    lag_decay: [f64; NU],
    /// Per wheel the actuator's time constant, s.
    time_constant_s: [f64; NU],
    actuation: Actuation,
    last_delta: Option<(f64, f64)>,
    reference: Vec<(f64, f64)>,
    last_solved: Option<SolvedStep>,
    tally: SolveTally,
}

/// What the last step that used the QP's solution applied, against the limits it was given.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SolvedStep {
    /// The per-wheel force-change limits of the QP's inputs, N.
    pub bounds_n: crate::allocation::ForceBounds,
    /// The QP's first input, N.
    pub solution_n: [f64; NU],
    /// The force changes applied (after the understeer deceleration and the slip limiter),
    /// N.
    pub applied_n: [f64; NU],
    /// The limits the applied force changes were kept within (those of the allocation, or,
    /// while the understeer intervention cuts the driver's drive torque, those of the cut
    /// request), N.
    pub applied_bounds_n: crate::allocation::ForceBounds,
}

impl std::fmt::Debug for Mpc {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Mpc")
            .field("horizon", &self.layout.n)
            .field("delay", &self.layout.delay)
            .field("input_blocks", &self.layout.blocks())
            .finish_non_exhaustive()
    }
}

impl Mpc {
    /// Build the MPC and its QP for the car of `core`, with the PID that stands behind it
    /// when a QP is not solved (`None`: no command then).
    pub fn new(core: Core, p: &Params, fallback_pid: Option<Pid>) -> Result<Self, String> {
        let n = p.integer("horizon");
        let w = Weights {
            q_yaw_rate: p.number("q_yaw_rate"),
            q_sideslip: p.number("q_sideslip"),
            r_force: p.number("r_force"),
            r_rate: p.number("r_rate"),
            r_steer: p.number("r_steer"),
            r_steer_rate: p.number("r_steer_rate"),
            slack_quadratic: p.number("slack_quadratic"),
        };
        let layout = Layout::new(
            n,
            p.integer("delay_steps"),
            p.integer("input_blocks"),
            p.flag("steer"),
        );
        // Each wheel's actuator: its own motor where the controller uses it, else the brake.
        let car = &core.car;
        let motors = core.allocator.actuators != crate::allocation::Actuators::Brakes;
        let time_constant_s: [f64; NU] = std::array::from_fn(|i| {
            if motors && car.actuators[i].motor_max_nm.is_some() {
                car.motor_time_constant_s
            } else {
                car.brake_time_constant_s
            }
        });
        // The solver scales the problem once, at set-up, from the matrices it is given
        // (updates reuse that scaling): set it up with the model of the car driving
        // straight at 22 m/s, so the scaling fits the matrices it will see.
        let p0 = build_p(&layout, &w);
        let (mut a, slots) = build_a(&layout);
        let mut pm = p0.clone();
        let mut prediction = Prediction::new(&layout);
        {
            let nominal = OperatingPoint {
                vx_mps: 22.0,
                sideslip_rad: 0.0,
                yaw_rate_radps: 0.0,
                road_wheel_angle_rad: 0.0,
                wheel_load_n: car.static_load_n,
                mu: 1.0,
                driver_force_n: [0.0; NU],
                applied_kn: [0.0; NU],
                known_kn: [0.0; NU],
                time_constant_s,
                kappa_max: core.allocator.limiter.slip_limit,
                lateral_acceleration_mps2: 0.0,
            };
            let m = model::discretise(&model::continuous(car, &nominal), core.dt_s);
            prediction.fill(&layout, &m.ad, &m.bd, &m.bd_steer, |_| m.cd);
            prediction.constraint_entries(&layout, &slots, &mut a);
            prediction.cost_matrix(&layout, &p0.nzval, w.q_yaw_rate, &mut pm);
        }
        let q = vec![0.0; a.n];
        let mut b = vec![0.0; a.m];
        // Finite placeholders: bounds 0 (all inputs at 0), sideslip bound 0.1.
        let sideslip_rows = layout.row_sideslip()..layout.rows() - 1;
        b[sideslip_rows].fill(0.1);
        let settings = DefaultSettingsBuilder::default()
            .presolve_enable(false)
            .input_sparse_dropzeros(false)
            .verbose(false)
            .max_iter(p.integer("max_iter") as u32)
            .build()
            .map_err(|e| format!("solver settings: {e:?}"))?;
        let cones = [
            ZeroConeT(layout.n),
            NonnegativeConeT(layout.rows() - layout.n),
        ];
        let solver = DefaultSolver::new(&pm, &q, &a, &b, &cones, settings)
            .map_err(|e| format!("cannot set up the QP: {e:?}"))?;
        if !solver.is_data_update_allowed() {
            return Err("the QP cannot be updated in place".into());
        }
        let dt = core.dt_s;
        let lag_decay =
            time_constant_s.map(|tau| (-dt / tau.max(model::MIN_TIME_CONSTANT_S)).exp());
        let steps = 20_000;
        Ok(Self {
            core,
            fallback_pid,
            layout,
            q_yaw_rate: w.q_yaw_rate,
            q_sideslip: w.q_sideslip,
            r_rate: w.r_rate,
            slack_linear: p.number("slack_linear"),
            brake_cost: p.number("brake_cost"),
            extrapolate: p.word("steering") == "extrapolated",
            solver,
            p0: p0.nzval,
            p: pm,
            a,
            q,
            b,
            slots,
            prediction,
            steer_limits: (
                p.number("steer_max_deg").to_radians(),
                p.number("steer_rate_degps").to_radians(),
            ),
            r_steer_rate: w.r_steer_rate,
            peak_steer_rad: 0.0,
            heading_gain: p.number("heading_gain"),
            heading_err_rad: 0.0,
            heading_held: false,
            lag_decay,
            time_constant_s,
            actuation: Actuation::default(),
            last_delta: None,
            reference: Vec::with_capacity(n),
            last_solved: None,
            tally: SolveTally {
                iterations: Vec::with_capacity(steps),
                times_s: Vec::with_capacity(steps),
                ..SolveTally::default()
            },
        })
    }

    /// The last step solved by the QP (`None` before the first, or when the last step was
    /// not solved by it).
    pub fn last_solved(&self) -> Option<SolvedStep> {
        self.last_solved
    }

    /// The horizon, steps.
    pub fn horizon(&self) -> usize {
        self.layout.n
    }

    /// The operating point of the prediction: the estimate now, the actuator states at the
    /// measurement's instant, the known understeer braking (kN).
    pub fn operating_point(
        &self,
        s: &Sensors,
        driver: &DriverRequest,
        e: &Estimate,
        known_kn: [f64; NU],
    ) -> OperatingPoint {
        let effective = self.core.car.effective_request(driver);
        OperatingPoint {
            vx_mps: e.vx_mps,
            sideslip_rad: e.sideslip_rad,
            yaw_rate_radps: s.yaw_rate_radps,
            road_wheel_angle_rad: e.road_wheel_angle_rad + self.actuation.steer_sent_rad[0],
            wheel_load_n: e.wheel_load_n,
            mu: e.mu,
            driver_force_n: self.core.allocator.driver_force_n(&effective),
            applied_kn: self.actuation.lag_kn[self.layout.delay],
            known_kn,
            time_constant_s: self.time_constant_s,
            kappa_max: self.core.allocator.limiter.slip_limit,
            lateral_acceleration_mps2: e.ay_mps2,
        }
    }

    /// Fill q, A and b for this step; returns the per-wheel input bounds used (kN).
    fn update_problem(
        &mut self,
        s: &Sensors,
        driver: &DriverRequest,
        e: &Estimate,
        r: &Reference,
        known_kn: [f64; NU],
    ) -> Result<[(f64, f64); NU], String> {
        let n = self.layout.n;
        let delay = self.layout.delay;
        let dt = self.core.dt_s;
        let op = self.operating_point(s, driver, e, known_kn);
        let m = model::discretise(&model::continuous(&self.core.car, &op), dt);
        let delta0 = e.road_wheel_angle_rad;
        let rate = match (self.extrapolate, self.last_delta) {
            (true, Some((t, d))) if s.time_s > t => (delta0 - d) / (s.time_s - t),
            _ => 0.0,
        };
        self.last_delta = Some((s.time_s, delta0));
        // The prediction from the initial state (and, within the delay, the commands sent).
        let mut x0 = SVector::<f64, NX>::zeros();
        x0[0] = e.sideslip_rad;
        x0[1] = s.yaw_rate_radps;
        for i in 0..NU {
            x0[2 + i] = op.applied_kn[i];
        }
        let ax0 = m.ad * x0;
        // The steering addition is an input about the one applied now (the operating
        // point's road-wheel angle includes it).
        let steer_now = self.actuation.steer_sent_rad[0];
        let actuation = &self.actuation;
        let steers = self.layout.steers();
        let constant = |k: usize| {
            // The driver's road-wheel angle at step k, from the measurement's instant.
            let d = rate * dt * k as f64;
            let mut c = m.cd + m.bd_delta * d;
            if k < delay {
                let sent = actuation.sent_kn[delay - 1 - k];
                let extra: SVector<f64, NU> = SVector::from_fn(|i, _| sent[i] - known_kn[i]);
                c += m.bd * extra;
                c += m.bd_steer * (actuation.steer_sent_rad[delay - 1 - k] - steer_now);
            } else if steers {
                c -= m.bd_steer * steer_now;
            }
            if k == 0 {
                c += ax0;
            }
            c
        };
        self.prediction
            .fill(&self.layout, &m.ad, &m.bd, &m.bd_steer, constant);
        let effective = self.core.car.effective_request(driver);
        let bounds = self.core.allocator.force_bounds(&effective, e);
        // The inputs' room: the wheel's limits (the understeer braking comes on top, and
        // the allocation keeps the sum within them: the yaw control is not given room to
        // undo the understeer intervention).
        let kn: [(f64, f64); NU] = bounds.map(|(lo, hi)| (lo / 1000.0, hi / 1000.0));
        let l = &self.layout;
        let (steer_max, steer_rate) = self.steer_limits;
        let last_steer = self.actuation.steer_sent_rad[0];
        for j in 0..l.blocks() {
            for (i, (lo, hi)) in kn.iter().enumerate() {
                let row = l.row_bounds() + 2 * (l.nu * j + i);
                self.b[row] = *hi;
                self.b[row + 1] = -*lo;
            }
            if l.steers() {
                // Within the limit; the first move within one period's rate of the last.
                let step = steer_rate * dt;
                let (lo, hi) = if j == 0 {
                    (
                        (last_steer - step).max(-steer_max),
                        (last_steer + step).min(steer_max),
                    )
                } else {
                    (-steer_max, steer_max)
                };
                let row = l.row_bounds() + 2 * (l.nu * j + STEER);
                self.b[row] = hi;
                self.b[row + 1] = -lo;
                if j >= 1 {
                    let gap = (l.block_start[j] - l.block_start[j - 1]) as f64;
                    let row = l.row_steer_rate() + 2 * (j - 1);
                    self.b[row] = step * gap;
                    self.b[row + 1] = step * gap;
                }
            }
        }
        // The sideslip: beta_k - G_k v = h_k, and |beta_k| <= bound + s.
        let inputs = l.inputs();
        let pr = &self.prediction;
        for k in 1..=n {
            self.b[k - 1] = pr.free[k - 1].0;
            let row = l.row_sideslip() + 2 * (k - 1);
            self.b[row] = r.sideslip_bound_rad;
            self.b[row + 1] = r.sideslip_bound_rad;
        }
        pr.constraint_entries(l, &self.slots, &mut self.a);
        // q: tracking targets, the last yaw-control command for the rate term, the slack.
        let car = &self.core.car;
        for j in 0..l.blocks() {
            for i in 0..NU {
                let rate = if j == 0 {
                    -2.0 * self.r_rate * self.actuation.last_yaw_kn[i]
                } else {
                    0.0
                };
                // A wheel that can only brake (no motor in use, no driver's brake to
                // release): u <= 0 there, and -brake_cost * u is the braking's cost.
                let brake_only = (car.actuators[i].motor_max_nm.is_none()
                    || self.core.allocator.actuators == crate::allocation::Actuators::Brakes)
                    && driver.brake_torque_nm[i] <= 0.0;
                let brake = if brake_only {
                    -self.brake_cost * l.block_len(j) as f64
                } else {
                    0.0
                };
                self.q[l.col_u(j, i)] = rate + brake;
            }
            if l.steers() {
                self.q[l.col_u(j, STEER)] = if j == 0 {
                    -2.0 * self.r_steer_rate * last_steer
                } else {
                    0.0
                };
            }
        }
        let mut trajectory = std::mem::take(&mut self.reference);
        self.core.reference_trajectory(e, rate, n, &mut trajectory);
        // The states' cost, q_b (beta_k - beta_ref)^2 + q_r (r_k - target)^2: the sideslip's
        // on its variables, the yaw rate's with the predicted yaw rate affine in the inputs
        // (its quadratic part into P, its linear part into q).
        pr.cost_matrix(l, &self.p0, self.q_yaw_rate, &mut self.p);
        let (qb, qr) = (self.q_sideslip, self.q_yaw_rate);
        for (k, (beta_ref, r_ref)) in (1..=n).zip(trajectory.iter().copied()) {
            // The deadband: the target is the reference moved toward the measured yaw rate
            // by the deadband (as the PID and LQR see their errors).
            let gap = r_ref - self.heading_gain * self.heading_err_rad - s.yaw_rate_radps;
            let target = s.yaw_rate_radps + gap.signum() * (gap.abs() - r.deadband_radps).max(0.0);
            let hr = pr.free[k - 1].1;
            let gr = &pr.yaw_rate[(k - 1) * inputs..k * inputs];
            self.q[l.col_beta(k)] = -2.0 * qb * beta_ref;
            for (q, g) in self.q.iter_mut().zip(gr).take(l.active(k)) {
                *q += 2.0 * qr * (hr - target) * g;
            }
        }
        self.reference = trajectory;
        self.q[l.col_s()] = self.slack_linear;
        self.solver
            .update_P(&self.p)
            .map_err(|e| format!("update_P: {e:?}"))?;
        self.solver
            .update_A(&self.a)
            .map_err(|e| format!("update_A: {e:?}"))?;
        self.solver
            .update_b(&self.b)
            .map_err(|e| format!("update_b: {e:?}"))?;
        self.solver
            .update_q(&self.q)
            .map_err(|e| format!("update_q: {e:?}"))?;
        Ok(kn)
    }

    /// Remember the command sent (its force changes, N, and the understeer braking in it,
    /// kN): the actuator states move on one period.
    fn sent(&mut self, force_change_n: [f64; NU], known_kn: [f64; NU], steer_rad: f64) {
        self.peak_steer_rad = self.peak_steer_rad.max(steer_rad.abs());
        let a = &mut self.actuation;
        a.steer_sent_rad.copy_within(0..MAX_DELAY - 1, 1);
        a.steer_sent_rad[0] = steer_rad;
        let sent: [f64; NU] = force_change_n.map(|f| f / 1000.0);
        let next: [f64; NU] = std::array::from_fn(|i| {
            let phi = self.lag_decay[i];
            phi * a.lag_kn[0][i] + (1.0 - phi) * sent[i]
        });
        a.lag_kn.copy_within(0..MAX_DELAY, 1);
        a.lag_kn[0] = next;
        a.sent_kn.copy_within(0..MAX_DELAY - 1, 1);
        a.sent_kn[0] = sent;
        a.last_yaw_kn = std::array::from_fn(|i| sent[i] - known_kn[i]);
    }

    /// The steering addition when the QP does not set it: back toward none at its rate.
    fn steer_released(&self) -> f64 {
        let last = self.actuation.steer_sent_rad[0];
        let step = self.steer_limits.1 * self.core.dt_s;
        last - last.clamp(-step, step)
    }

    /// Bumpless transfer: the fallback PID's integrator follows the moment applied.
    fn track(&mut self, a: &crate::allocation::Allocation, e: &Estimate, r: &Reference) {
        if let Some(pid) = self.fallback_pid.as_mut() {
            pid.track(a.yaw_moment_nm, e, r);
        }
    }

    #[allow(clippy::too_many_arguments)]
    fn fallback(
        &mut self,
        pid_moment_nm: Option<f64>,
        s: &Sensors,
        driver: &DriverRequest,
        e: &Estimate,
        r: &Reference,
        known_kn: [f64; NU],
    ) -> ActuatorCommand {
        self.tally.fallbacks += 1;
        self.core.telemetry.solver_status = 3.0;
        match pid_moment_nm {
            Some(mz) => {
                let mut a = self.core.allocate(mz, s, driver, e, r);
                if let Some(pid) = self.fallback_pid.as_mut() {
                    pid.note_allocation(mz, a.yaw_moment_nm);
                }
                a.command.steer_addition_rad = self.steer_released();
                self.sent(a.force_change_n, known_kn, a.command.steer_addition_rad);
                a.command
            }
            None => {
                let mut a = self.core.finish(0.0, [0.0; NU], s, driver, e, r);
                a.command.steer_addition_rad = self.steer_released();
                self.sent(a.force_change_n, known_kn, a.command.steer_addition_rad);
                a.command
            }
        }
    }
}

fn percentile(sorted: &[f64], p: f64) -> f64 {
    if sorted.is_empty() {
        return 0.0;
    }
    let i = ((p * (sorted.len() - 1) as f64).round() as usize).min(sorted.len() - 1);
    sorted[i]
}

impl Controller for Mpc {
    fn name(&self) -> &str {
        "mpc"
    }

    fn reset(&mut self) {
        self.core.reset();
        if let Some(p) = self.fallback_pid.as_mut() {
            p.reset();
        }
        self.actuation = Actuation::default();
        self.peak_steer_rad = 0.0;
        self.heading_err_rad = 0.0;
        self.heading_held = false;
        self.last_delta = None;
        self.last_solved = None;
        // A fresh tally that keeps the buffers' capacity.
        let mut iterations = std::mem::take(&mut self.tally.iterations);
        let mut times_s = std::mem::take(&mut self.tally.times_s);
        iterations.clear();
        times_s.clear();
        self.tally = SolveTally {
            iterations,
            times_s,
            ..SolveTally::default()
        };
    }

    fn update(&mut self, s: &Sensors, driver: &DriverRequest) -> ActuatorCommand {
        if !self.core.usable(s, driver) {
            return ActuatorCommand::default();
        }
        self.last_solved = None;
        let (e, r) = self.core.observe(s);
        if !self.core.active_speed(&e) {
            self.actuation = Actuation::default();
            self.last_delta = None;
            return ActuatorCommand::default();
        }
        let bound = r.sideslip_bound_rad;
        let beta_ref = self.core.sideslip_reference_rad(&e, &r);
        // The understeer braking this step's command will carry (finish adds it).
        let decel = self.core.understeer_decel_mps2(s, &e, &r);
        let known_kn = self.core.understeer_forces_n(decel, &e).map(|f| f / 1000.0);
        // The fallback PID runs every step, so its state is current when it is needed.
        let pid_mz = self.fallback_pid.as_mut().map(|pid| pid.moment(s, &e, &r));
        // Heading hold: the heading error against the reference, forgotten over
        // HEADING_MEMORY_S, moves the yaw-rate target.
        let gap = s.yaw_rate_radps - r.yaw_rate_radps;
        if self.layout.steers() && gap.abs() > r.deadband_radps {
            // An intervention begins: from here the steering holds the heading.
            self.heading_held = true;
        }
        if self.heading_gain > 0.0 {
            let dt = self.core.dt_s;
            // Braking counts only the error beyond the deadband (the reference model's own
            // error in steady cornering stays within it and must not wind up here). Steering
            // costs no deceleration: during an intervention it counts the whole error, so it
            // can also turn back the heading the transient left within the deadband.
            let counted = if self.heading_held {
                gap
            } else {
                gap.signum() * (gap.abs() - r.deadband_radps).max(0.0)
            };
            self.heading_err_rad += dt * counted - dt * self.heading_err_rad / HEADING_MEMORY_S;
        }
        let target = r.yaw_rate_radps - self.heading_gain * self.heading_err_rad;
        // Inside the deadband (and, while the steering holds the heading, with the heading
        // within HEADING_SETTLED_RAD) there is nothing to solve for.
        let settled = !self.heading_held || self.heading_err_rad.abs() <= HEADING_SETTLED_RAD;
        let quiet = (target - s.yaw_rate_radps).abs() <= r.deadband_radps
            && (e.sideslip_rad - beta_ref).abs() <= 0.5 * bound
            && settled;
        if quiet {
            // The intervention is over.
            self.heading_held = false;
        }
        if quiet {
            self.tally.idle += 1;
            let mut a = self.core.finish(0.0, [0.0; NU], s, driver, &e, &r);
            self.track(&a, &e, &r);
            a.command.steer_addition_rad = self.steer_released();
            self.sent(a.force_change_n, known_kn, a.command.steer_addition_rad);
            return a.command;
        }
        let bounds = match self.update_problem(s, driver, &e, &r, known_kn) {
            Ok(b) => b,
            Err(_) => return self.fallback(pid_mz, s, driver, &e, &r, known_kn),
        };
        // Timed here: clarabel's own `solve_time` also counts its set-up and the
        // post-processing of every earlier solve.
        let started = std::time::Instant::now();
        self.solver.solve();
        let solve_time_s = started.elapsed().as_secs_f64();
        let sol = &self.solver.solution;
        self.tally.solves += 1;
        self.tally.iterations.push(sol.iterations);
        self.tally.times_s.push(solve_time_s);
        if solve_time_s > self.core.dt_s {
            self.tally.over_period += 1;
        }
        self.core.telemetry.solver_iterations = sol.iterations as f64;
        self.core.telemetry.solver_time_s = solve_time_s;
        let status = sol.status;
        let u: [f64; NU] = std::array::from_fn(|i| sol.x[self.layout.col_u(0, i)]);
        let sol_steer = if self.layout.steers() {
            sol.x[self.layout.col_u(0, STEER)]
        } else {
            0.0
        };
        let usable = matches!(status, SolverStatus::Solved | SolverStatus::AlmostSolved)
            && u.iter().all(|v| v.is_finite())
            && sol_steer.is_finite();
        match status {
            SolverStatus::Solved => self.tally.solved += 1,
            SolverStatus::AlmostSolved => self.tally.almost += 1,
            _ => self.tally.failed += 1,
        }
        if !usable {
            return self.fallback(pid_mz, s, driver, &e, &r, known_kn);
        }
        self.core.telemetry.solver_status = if status == SolverStatus::Solved {
            1.0
        } else {
            2.0
        };
        // Within the hard limits (the solver's tolerance may leave a hair outside).
        let df: [f64; NU] = std::array::from_fn(|i| u[i].clamp(bounds[i].0, bounds[i].1) * 1000.0);
        let arms = self.core.car.yaw_arms_m(e.road_wheel_angle_rad);
        let requested: f64 = (0..NU).map(|i| arms[i] * df[i]).sum();
        let mut a = self.core.finish(requested, df, s, driver, &e, &r);
        if self.layout.steers() {
            let (max, rate) = self.steer_limits;
            let last = self.actuation.steer_sent_rad[0];
            let step = rate * self.core.dt_s;
            let steer = sol_steer.clamp((last - step).max(-max), (last + step).min(max));
            a.command.steer_addition_rad = steer;
        }
        self.last_solved = Some(SolvedStep {
            bounds_n: bounds.map(|(lo, hi)| (lo * 1000.0, hi * 1000.0)),
            solution_n: u.map(|v| v * 1000.0),
            applied_n: a.force_change_n,
            applied_bounds_n: a.bounds_n,
        });
        self.track(&a, &e, &r);
        self.sent(a.force_change_n, known_kn, a.command.steer_addition_rad);
        a.command
    }

    fn telemetry(&self) -> ControllerTelemetry {
        self.core.telemetry
    }

    fn statistics(&self) -> Vec<Metric> {
        let t = &self.tally;
        let mut times = t.times_s.clone();
        times.sort_by(f64::total_cmp);
        let iters: Vec<f64> = t.iterations.iter().map(|i| *i as f64).collect();
        let mean_iter = iters.iter().sum::<f64>() / iters.len().max(1) as f64;
        let max_iter = iters.iter().copied().fold(0.0, f64::max);
        let mut m = self.core.statistics();
        m.extend([
            Metric::info("QP solves", t.solves as f64, ""),
            Metric::info("QP solved", t.solved as f64, ""),
            Metric::info("QP almost solved", t.almost as f64, ""),
            Metric::info("QP not solved", t.failed as f64, ""),
            Metric::info("fallbacks applied", t.fallbacks as f64, ""),
            Metric::info("calls inside the deadband (no QP)", t.idle as f64, ""),
            Metric::info("solver iterations, mean", mean_iter, ""),
            Metric::info("solver iterations, max", max_iter, ""),
            Metric::info("solve time, median", 1e6 * percentile(&times, 0.5), "us"),
            Metric::info("solve time, p99", 1e6 * percentile(&times, 0.99), "us"),
            Metric::info(
                "solve time, max",
                1e6 * times.last().copied().unwrap_or(0.0),
                "us",
            ),
            Metric::info(
                "solves longer than the control period",
                t.over_period as f64,
                "",
            ),
            Metric::info(
                "peak |steering addition|",
                self.peak_steer_rad.to_degrees(),
                "deg",
            ),
        ]);
        m
    }
}
