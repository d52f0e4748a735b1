//! `mpc`: torque-vectoring linear time-varying model predictive control, one QP per control
//! step solved by clarabel.
//!
//! # Prediction model
//!
//! The single-track model in the state `x = [beta (rad), r (rad/s)]`, re-linearised at every
//! control step about the current estimate, with affine axle lateral forces taken from the
//! car's own Magic Formula tires: at the estimated slip angles
//! `alpha_f0 = beta + l_f r / v_x - delta`, `alpha_r0 = beta - l_r r / v_x` and the estimated
//! wheel loads, each axle's force is its two tires' `Fy` (pure slip, estimated friction)
//! plus its local slope,
//! `Fy(alpha) = Fy0 + C' (alpha - alpha0)`, `C' = dFy/dalpha` by a central difference (never
//! positive: a tire beyond its peak predicts no more force rather than a negative stiffness).
//! So the MPC knows when the tires saturate: a saturated axle's slope is near zero.
//!
//! ```text
//! beta' = (Fy_f cos(delta) + Fy_r) / (m v_x) - r
//! r'    = (l_f Fy_f cos(delta) - l_r Fy_r + sum_i a_i dFx_i) / I_z
//! ```
//!
//! with `a_i` the yaw arm of wheel i ([`crate::car::Car::yaw_arms_m`]) and `dFx_i` the
//! inputs: the longitudinal force change of each wheel, in kN. The driver's steering over
//! the horizon is a known disturbance, held at its current value or extrapolated with its
//! current rate (`steering`). The model is discretised at the control period by the zero-
//! order hold (the matrix exponential of the augmented system).
//!
//! # The QP
//!
//! Move blocking: the inputs may change at `input_blocks` points of the horizon (step 0
//! alone, then the rest in equal blocks), which keeps the QP small at long horizons.
//! Variables `z = [v_0 .. v_{B-1}, x_1 .. x_N, s]`: 4 inputs (kN) per block, 2 states per
//! step, one sideslip slack. Minimise
//!
//! ```text
//! sum_k [q_yaw_rate (r_k - r_ref)^2 + q_sideslip (beta_k - beta_ref)^2 + r_force |u_k|^2]
//!     + r_rate sum_j |v_j - v_{j-1}|^2 + slack_linear s + slack_quadratic s^2
//!     + brake_cost sum_k sum_(brake-only wheels) |u_k,i|
//! ```
//!
//! (`u_k` the input of the block of step k, `v_{-1}` the force changes applied at the last
//! step; `r_ref`, `beta_ref` the shared reference over the horizon,
//! [`crate::core::Core::reference_trajectory`], the yaw-rate target moved toward the
//! measured yaw rate by the deadband) subject to the dynamics (equalities), hard limits
//! on each input (the actuator and `mu Fz` friction limits of
//! [`crate::allocation::Allocator::force_bounds`]) and the soft sideslip bound `|beta_k| <=
//! atan(0.02 mu g) + s` at every step, `s >= 0`.
//!
//! The problem is built once ([`Mpc::new`]) and updated in place every step (`update_q`,
//! `update_A`, `update_b`; `P` is constant), with presolve off and structural zeros kept as
//! clarabel requires for updates. Clarabel has no warm start: each solve starts cold. The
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
//! (`fallback = "pid"`) or no command (`"none"`), and counts it. The solution's first input
//! goes through the slip limiter like every controller's command.

use clarabel::algebra::CscMatrix;
use clarabel::solver::{
    DefaultSettingsBuilder, DefaultSolver, IPSolver, NonnegativeConeT, SolverStatus, ZeroConeT,
};
use nalgebra::{SMatrix, Vector2};
use yawlab_sim::{
    ActuatorCommand, Controller, ControllerTelemetry, DriverRequest, Metric, Sensors,
};
use yawlab_tire::{SlipMode, TireInput, TireModel};

use crate::config::{ParamSpec, Params};
use crate::core::{Core, Reference};
use crate::estimator::Estimate;
use crate::pid::Pid;

/// The MPC's own parameters (after [`crate::core::COMMON_PARAMS`]).
pub const PARAMS: [ParamSpec; 12] = [
    ParamSpec::integer("horizon", 20, 2, 200, "prediction horizon, control steps"),
    ParamSpec::integer("input_blocks", 4, 1, 200, "free input moves over the horizon (move blocking: step 0 alone, the rest in equal blocks)"),
    ParamSpec::number("q_yaw_rate", "1/(rad/s)^2", 400.0, 0.0, 1e9, "weight on the yaw-rate error"),
    ParamSpec::number("q_sideslip", "1/rad^2", 100.0, 0.0, 1e9, "weight on the sideslip error"),
    ParamSpec::number("r_force", "1/kN^2", 0.2, 1e-9, 1e9, "weight on each wheel's force change"),
    ParamSpec::number("r_rate", "1/kN^2", 0.2, 0.0, 1e9, "weight on each force change's change per step"),
    ParamSpec::number("slack_linear", "1/rad", 1000.0, 0.0, 1e9, "linear weight on the sideslip-bound slack"),
    ParamSpec::number("slack_quadratic", "1/rad^2", 1e5, 1e-6, 1e12, "quadratic weight on the sideslip-bound slack"),
    ParamSpec::number("brake_cost", "1/kN", 2.0, 0.0, 1e6, "linear cost of friction braking per kN and step (motor torque is free of it), so the brakes are used only where they pay off"),
    ParamSpec::integer("max_iter", 50, 5, 1000, "solver iteration budget per step"),
    ParamSpec::choice("steering", "held", &["held", "extrapolated"], "the driver's steering over the horizon"),
    ParamSpec::choice("fallback", "pid", &["pid", "none"], "command when the QP is not solved"),
];

/// Number of wheels (inputs per step).
const NU: usize = 4;
/// Number of states.
const NX: usize = 2;

/// Where the model's entries sit in the constraint matrix's nonzeros.
#[derive(Clone, Debug)]
struct Slots {
    /// For each step k >= 1, the nonzero indices of -Ad (2x2, row-major).
    ad: Vec<[usize; NX * NX]>,
    /// For each step k, the nonzero indices of -Bd (2x4, row-major).
    bd: Vec<[usize; NX * NU]>,
}

/// The QP's layout: horizon, input blocks, and where each variable and row is.
#[derive(Clone, Debug)]
struct Layout {
    /// Horizon, steps.
    n: usize,
    /// First step of each input block (the first block is step 0 alone).
    block_start: Vec<usize>,
}

impl Layout {
    fn new(n: usize, blocks: usize) -> Self {
        let blocks = blocks.clamp(1, n);
        let mut block_start = vec![0];
        if blocks > 1 {
            // Step 0 alone, then the rest of the horizon in equal parts.
            let rest = n - 1;
            for j in 0..blocks - 1 {
                block_start.push(1 + j * rest / (blocks - 1));
            }
        }
        block_start.dedup();
        Self { n, block_start }
    }

    fn blocks(&self) -> usize {
        self.block_start.len()
    }

    /// Steps in block j.
    fn block_len(&self, j: usize) -> usize {
        let end = self.block_start.get(j + 1).copied().unwrap_or(self.n);
        end - self.block_start[j]
    }

    /// The block of step k.
    fn block_of(&self, k: usize) -> usize {
        self.block_start.partition_point(|s| *s <= k) - 1
    }

    /// Column of input i of block j.
    fn col_u(&self, j: usize, i: usize) -> usize {
        NU * j + i
    }

    /// Column of state c at step k (1..=n).
    fn col_x(&self, k: usize, c: usize) -> usize {
        NU * self.blocks() + NX * (k - 1) + c
    }

    /// Column of the sideslip slack.
    fn col_s(&self) -> usize {
        NU * self.blocks() + NX * self.n
    }

    fn cols(&self) -> usize {
        self.col_s() + 1
    }

    /// First row of the input bounds (after the 2n dynamics rows).
    fn row_bounds(&self) -> usize {
        NX * self.n
    }

    /// First row of the sideslip rows.
    fn row_sideslip(&self) -> usize {
        self.row_bounds() + 2 * NU * self.blocks()
    }

    fn rows(&self) -> usize {
        self.row_sideslip() + 2 * self.n + 1
    }
}

/// A CSC matrix from (row, column, value) triplets with unique positions; also returns,
/// for each triplet in the given order, its index among the nonzeros.
fn csc(rows: usize, cols: usize, t: &[(usize, usize, f64)]) -> (CscMatrix<f64>, Vec<usize>) {
    let mut order: Vec<usize> = (0..t.len()).collect();
    order.sort_by_key(|&i| (t[i].1, t[i].0));
    let mut colptr = vec![0usize; cols + 1];
    let mut rowval = Vec::with_capacity(t.len());
    let mut nzval = Vec::with_capacity(t.len());
    let mut position = vec![0usize; t.len()];
    for (idx, &i) in order.iter().enumerate() {
        let (r, c, v) = t[i];
        colptr[c + 1] += 1;
        rowval.push(r);
        nzval.push(v);
        position[i] = idx;
    }
    for c in 0..cols {
        colptr[c + 1] += colptr[c];
    }
    (CscMatrix::new(rows, cols, colptr, rowval, nzval), position)
}

/// The constraint matrix's pattern with its model slots.
fn build_a(l: &Layout) -> (CscMatrix<f64>, Slots) {
    let n = l.n;
    let mut t: Vec<(usize, usize, f64)> = Vec::new();
    let mut ad_at = vec![[0usize; NX * NX]; n];
    let mut bd_at = vec![[0usize; NX * NU]; n];
    for k in 0..n {
        for j in 0..NX {
            let row = NX * k + j;
            t.push((row, l.col_x(k + 1, j), 1.0));
            if k >= 1 {
                for jj in 0..NX {
                    ad_at[k][j * NX + jj] = t.len();
                    t.push((row, l.col_x(k, jj), 0.0));
                }
            }
            for i in 0..NU {
                bd_at[k][j * NU + i] = t.len();
                t.push((row, l.col_u(l.block_of(k), i), 0.0));
            }
        }
    }
    for j in 0..l.blocks() {
        for i in 0..NU {
            let row = l.row_bounds() + 2 * (NU * j + i);
            t.push((row, l.col_u(j, i), 1.0));
            t.push((row + 1, l.col_u(j, i), -1.0));
        }
    }
    for k in 1..=n {
        let row = l.row_sideslip() + 2 * (k - 1);
        t.push((row, l.col_x(k, 0), 1.0));
        t.push((row, l.col_s(), -1.0));
        t.push((row + 1, l.col_x(k, 0), -1.0));
        t.push((row + 1, l.col_s(), -1.0));
    }
    t.push((l.rows() - 1, l.col_s(), -1.0));
    let (a, position) = csc(l.rows(), l.cols(), &t);
    let slots = Slots {
        ad: ad_at.iter().map(|s| s.map(|i| position[i])).collect(),
        bd: bd_at.iter().map(|s| s.map(|i| position[i])).collect(),
    };
    (a, slots)
}

/// The constant cost matrix (upper triangle).
fn build_p(l: &Layout, w: &Weights) -> CscMatrix<f64> {
    let mut t: Vec<(usize, usize, f64)> = Vec::new();
    let b = l.blocks();
    for j in 0..b {
        for i in 0..NU {
            let c = l.col_u(j, i);
            // Rate terms: block j against the one before it (or the last applied input),
            // and against the next one.
            let rate_terms = if j + 1 < b { 2.0 } else { 1.0 };
            let force = w.r_force * l.block_len(j) as f64;
            t.push((c, c, 2.0 * force + 2.0 * w.r_rate * rate_terms));
            if j >= 1 {
                t.push((l.col_u(j - 1, i), c, -2.0 * w.r_rate));
            }
        }
    }
    for k in 1..=l.n {
        t.push((l.col_x(k, 0), l.col_x(k, 0), 2.0 * w.q_sideslip));
        t.push((l.col_x(k, 1), l.col_x(k, 1), 2.0 * w.q_yaw_rate));
    }
    t.push((l.col_s(), l.col_s(), 2.0 * w.slack_quadratic));
    csc(l.cols(), l.cols(), &t).0
}

struct Weights {
    q_yaw_rate: f64,
    q_sideslip: f64,
    r_force: f64,
    r_rate: f64,
    slack_quadratic: f64,
}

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
    a: CscMatrix<f64>,
    q: Vec<f64>,
    b: Vec<f64>,
    slots: Slots,
    last_u_kn: [f64; NU],
    last_delta: Option<(f64, f64)>,
    reference: Vec<(f64, f64)>,
    last_solved: Option<SolvedStep>,
    tally: SolveTally,
}

/// What the last step that used the QP's solution applied, against the limits it was given.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SolvedStep {
    /// The per-wheel force-change limits of the QP, N.
    pub bounds_n: crate::allocation::ForceBounds,
    /// The QP's first input, N.
    pub solution_n: [f64; NU],
    /// The force changes applied (after the understeer deceleration and the slip limiter),
    /// N.
    pub applied_n: [f64; NU],
    /// The limits the applied force changes were kept within (those of the QP, or, while
    /// the understeer intervention cuts the driver's drive torque, those of the cut
    /// request), N.
    pub applied_bounds_n: crate::allocation::ForceBounds,
}

impl std::fmt::Debug for Mpc {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Mpc")
            .field("horizon", &self.layout.n)
            .field("input_blocks", &self.layout.blocks())
            .finish_non_exhaustive()
    }
}

/// The discrete affine model `x+ = Ad x + Bd u + bd_delta (delta - delta0) + cd` at one
/// operating point.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct AffineModel {
    /// State matrix.
    pub ad: SMatrix<f64, 2, 2>,
    /// Input matrix (u in kN).
    pub bd: SMatrix<f64, 2, 4>,
    /// Steering column (per rad of road-wheel angle change).
    pub bd_delta: Vector2<f64>,
    /// Constant term.
    pub cd: Vector2<f64>,
    /// Front and rear axle slopes dFy/dalpha, N/rad (<= 0).
    pub slopes_n_per_rad: [f64; 2],
}

/// Axle lateral force and its slope at a slip angle, summed over the axle's two tires.
fn axle(core: &Core, e: &Estimate, axle: usize, alpha: f64) -> (f64, f64) {
    let h = 2e-3;
    let mut f0 = 0.0;
    let mut slope = 0.0;
    for w in [2 * axle, 2 * axle + 1] {
        let tire = &core.car.tires[w];
        let at = |a: f64| {
            tire.evaluate(
                &TireInput {
                    fz_n: e.wheel_load_n[w],
                    kappa: 0.0,
                    alpha_rad: a,
                    gamma_rad: 0.0,
                    vx_mps: e.vx_mps,
                    mu: e.mu,
                },
                SlipMode::Pure,
            )
            .fy_n
        };
        f0 += at(alpha);
        slope += (at(alpha + h) - at(alpha - h)) / (2.0 * h);
    }
    (f0, slope.min(0.0))
}

/// The MPC's prediction model at the current estimate (see the module documentation).
pub fn affine_model(core: &Core, e: &Estimate, yaw_rate_radps: f64, dt_s: f64) -> AffineModel {
    let car = &core.car;
    let (m, iz, lf, lr) = (car.mass_kg, car.yaw_inertia_kgm2, car.lf_m, car.lr_m);
    let v = e.vx_mps.max(1.0);
    let delta = e.road_wheel_angle_rad;
    let beta = e.sideslip_rad;
    let af0 = beta + lf * yaw_rate_radps / v - delta;
    let ar0 = beta - lr * yaw_rate_radps / v;
    let (ff0, cf) = axle(core, e, 0, af0);
    let (fr0, cr) = axle(core, e, 1, ar0);
    let cd = delta.cos();
    // Fy_f = ff0 + cf (beta + lf r / v - delta - af0), Fy_r = fr0 + cr (beta - lr r / v - ar0).
    let mut a = SMatrix::<f64, 2, 2>::zeros();
    a[(0, 0)] = (cf * cd + cr) / (m * v);
    a[(0, 1)] = (cf * cd * lf - cr * lr) / (m * v * v) - 1.0;
    a[(1, 0)] = (lf * cf * cd - lr * cr) / iz;
    a[(1, 1)] = (lf * lf * cf * cd + lr * lr * cr) / (iz * v);
    let ff_const = ff0 - cf * (delta + af0);
    let fr_const = fr0 - cr * ar0;
    let c = Vector2::new(
        (ff_const * cd + fr_const) / (m * v),
        (lf * ff_const * cd - lr * fr_const) / iz,
    );
    let b_delta = Vector2::new(-cf * cd / (m * v), -lf * cf * cd / iz);
    let arms = car.yaw_arms_m(delta);
    // Augmented [A, B (4), b_delta, c; 0] of size 8, its exponential over dt.
    let mut big = SMatrix::<f64, 8, 8>::zeros();
    big.fixed_view_mut::<2, 2>(0, 0).copy_from(&a);
    for i in 0..NU {
        big[(1, 2 + i)] = arms[i] * 1000.0 / iz;
    }
    big[(0, 6)] = b_delta[0];
    big[(1, 6)] = b_delta[1];
    big[(0, 7)] = c[0];
    big[(1, 7)] = c[1];
    let ex = (big * dt_s).exp();
    AffineModel {
        ad: ex.fixed_view::<2, 2>(0, 0).into_owned(),
        bd: ex.fixed_view::<2, 4>(0, 2).into_owned(),
        bd_delta: Vector2::new(ex[(0, 6)], ex[(1, 6)]),
        cd: Vector2::new(ex[(0, 7)], ex[(1, 7)]),
        slopes_n_per_rad: [cf, cr],
    }
}

impl Mpc {
    /// Build the MPC and its QP for the car of `core`.
    pub fn new(core: Core, p: &Params, fallback_pid: Option<Pid>) -> Result<Self, String> {
        let n = p.integer("horizon");
        let w = Weights {
            q_yaw_rate: p.number("q_yaw_rate"),
            q_sideslip: p.number("q_sideslip"),
            r_force: p.number("r_force"),
            r_rate: p.number("r_rate"),
            slack_quadratic: p.number("slack_quadratic"),
        };
        let layout = Layout::new(n, p.integer("input_blocks"));
        let pm = build_p(&layout, &w);
        let (a, slots) = build_a(&layout);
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
            ZeroConeT(layout.row_bounds()),
            NonnegativeConeT(layout.rows() - layout.row_bounds()),
        ];
        let solver = DefaultSolver::new(&pm, &q, &a, &b, &cones, settings)
            .map_err(|e| format!("cannot set up the QP: {e:?}"))?;
        if !solver.is_data_update_allowed() {
            return Err("the QP cannot be updated in place".into());
        }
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
            a,
            q,
            b,
            slots,
            last_u_kn: [0.0; NU],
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

    /// Fill q, A and b for this step; returns the per-wheel bounds used (kN).
    fn update_problem(
        &mut self,
        s: &Sensors,
        driver: &DriverRequest,
        e: &Estimate,
        r: &Reference,
    ) -> Result<[(f64, f64); NU], String> {
        let n = self.layout.n;
        let dt = self.core.dt_s;
        let model = affine_model(&self.core, e, s.yaw_rate_radps, dt);
        let delta0 = e.road_wheel_angle_rad;
        let rate = match (self.extrapolate, self.last_delta) {
            (true, Some((t, d))) if s.time_s > t => (delta0 - d) / (s.time_s - t),
            _ => 0.0,
        };
        self.last_delta = Some((s.time_s, delta0));
        // A: -Ad and -Bd at their slots.
        for k in 0..n {
            for j in 0..NX {
                if k >= 1 {
                    for jj in 0..NX {
                        self.a.nzval[self.slots.ad[k][j * NX + jj]] = -model.ad[(j, jj)];
                    }
                }
                for i in 0..NU {
                    self.a.nzval[self.slots.bd[k][j * NU + i]] = -model.bd[(j, i)];
                }
            }
        }
        // b: dynamics, bounds, sideslip.
        let x0 = Vector2::new(e.sideslip_rad, s.yaw_rate_radps);
        let ax0 = model.ad * x0;
        for k in 0..n {
            let d = rate * dt * k as f64;
            let c = model.cd + model.bd_delta * d;
            for j in 0..NX {
                self.b[NX * k + j] = c[j] + if k == 0 { ax0[j] } else { 0.0 };
            }
        }
        let effective = self.core.car.effective_request(driver);
        let bounds = self.core.allocator.force_bounds(&effective, e);
        let kn: [(f64, f64); NU] = bounds.map(|(lo, hi)| (lo / 1000.0, hi / 1000.0));
        let l = &self.layout;
        for j in 0..l.blocks() {
            for (i, (lo, hi)) in kn.iter().enumerate() {
                let row = l.row_bounds() + 2 * (NU * j + i);
                self.b[row] = *hi;
                self.b[row + 1] = -*lo;
            }
        }
        self.b[l.row_sideslip()..l.rows() - 1].fill(r.sideslip_bound_rad);
        // q: tracking targets, the last applied input for the rate term, the slack.
        let car = &self.core.car;
        for j in 0..l.blocks() {
            for i in 0..NU {
                let rate = if j == 0 {
                    -2.0 * self.r_rate * self.last_u_kn[i]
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
        }
        let mut trajectory = std::mem::take(&mut self.reference);
        self.core.reference_trajectory(e, rate, n, &mut trajectory);
        for (k, (beta_ref, r_ref)) in (1..=n).zip(trajectory.iter().copied()) {
            // The deadband: the target is the reference moved toward the measured yaw rate
            // by the deadband (as the PID and LQR see their errors).
            let gap = r_ref - s.yaw_rate_radps;
            let target = s.yaw_rate_radps + gap.signum() * (gap.abs() - r.deadband_radps).max(0.0);
            self.q[l.col_x(k, 0)] = -2.0 * self.q_sideslip * beta_ref;
            self.q[l.col_x(k, 1)] = -2.0 * self.q_yaw_rate * target;
        }
        self.reference = trajectory;
        self.q[l.col_s()] = self.slack_linear;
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

    fn fallback(
        &mut self,
        pid_moment_nm: Option<f64>,
        s: &Sensors,
        driver: &DriverRequest,
        e: &Estimate,
        r: &Reference,
    ) -> ActuatorCommand {
        self.tally.fallbacks += 1;
        self.core.telemetry.solver_status = 3.0;
        match pid_moment_nm {
            Some(mz) => {
                let a = self.core.allocate(mz, s, driver, e, r);
                self.last_u_kn = a.force_change_n.map(|f| f / 1000.0);
                a.command
            }
            None => {
                self.last_u_kn = [0.0; NU];
                ActuatorCommand::default()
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
        self.last_u_kn = [0.0; NU];
        self.last_delta = None;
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
            self.last_u_kn = [0.0; NU];
            self.last_delta = None;
            return ActuatorCommand::default();
        }
        let bound = r.sideslip_bound_rad;
        let beta_ref = self.core.sideslip_reference_rad(&e, &r);
        // The fallback PID runs every step, so its state is current when it is needed.
        let pid_mz = self.fallback_pid.as_mut().map(|pid| pid.moment(s, &e, &r));
        // Inside the deadband there is nothing to solve for.
        let quiet = (r.yaw_rate_radps - s.yaw_rate_radps).abs() <= r.deadband_radps
            && (e.sideslip_rad - beta_ref).abs() <= 0.5 * bound;
        if quiet {
            self.tally.idle += 1;
            self.last_u_kn = [0.0; NU];
            return self.core.finish(0.0, [0.0; NU], s, driver, &e, &r).command;
        }
        let bounds = match self.update_problem(s, driver, &e, &r) {
            Ok(b) => b,
            Err(_) => return self.fallback(pid_mz, s, driver, &e, &r),
        };
        self.solver.solve();
        let sol = &self.solver.solution;
        self.tally.solves += 1;
        self.tally.iterations.push(sol.iterations);
        self.tally.times_s.push(sol.solve_time);
        if sol.solve_time > self.core.dt_s {
            self.tally.over_period += 1;
        }
        self.core.telemetry.solver_iterations = sol.iterations as f64;
        self.core.telemetry.solver_time_s = sol.solve_time;
        let status = sol.status;
        let u: [f64; NU] = std::array::from_fn(|i| sol.x[self.layout.col_u(0, i)]);
        let usable = matches!(status, SolverStatus::Solved | SolverStatus::AlmostSolved)
            && u.iter().all(|v| v.is_finite());
        match status {
            SolverStatus::Solved => self.tally.solved += 1,
            SolverStatus::AlmostSolved => self.tally.almost += 1,
            _ => self.tally.failed += 1,
        }
        if !usable {
            return self.fallback(pid_mz, s, driver, &e, &r);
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
        let a = self.core.finish(requested, df, s, driver, &e, &r);
        self.last_solved = Some(SolvedStep {
            bounds_n: bounds.map(|(lo, hi)| (lo * 1000.0, hi * 1000.0)),
            solution_n: u.map(|v| v * 1000.0),
            applied_n: a.force_change_n,
            applied_bounds_n: a.bounds_n,
        });
        self.last_u_kn = a.force_change_n.map(|f| f / 1000.0);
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
        ]);
        m
    }
}
