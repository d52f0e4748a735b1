//! The MPC's QP, condensed but for the sideslip: the states are eliminated, except each
//! step's sideslip, which the soft bound constrains.
//!
//! Variables `z = [v_0 .. v_{B-1}, beta_1 .. beta_N, s]`: the four wheels' inputs per input
//! block (move blocking), and with integrated steering a fifth, the front steering addition;
//! the sideslip of each step; one sideslip slack. The linearised model is the same at every
//! step of the horizon, so each predicted state is affine in the inputs, `x_k = X_k v + h_k`
//! ([`Prediction`]): the yaw rate is substituted into the cost, and the sideslip is tied to
//! the inputs by one equality per step, `beta_k - G_k v = h_k` (the first rows, zero cone).
//! Then (`A z <= b`, nonnegative cone): two bounds per input and block, with steering two
//! rate rows per block after the first, two sideslip rows per step (`|beta_k| <= bound +
//! s`) and `s >= 0`. The first `delay` steps of the horizon carry no free input: the
//! commands already sent act there (the measurement is that much older than the command).
//!
//! The QP has the sparse one's minimiser (the same cost and constraints with the states
//! substituted): at horizon 20, 37 variables and 93 rows instead of 137 and 193. Substituting
//! the sideslip too would leave 17 variables, but its bound's rows then each hold every input
//! and the slack, and clarabel takes about twice the iterations (12-13 against 7) at about
//! the same cost per iteration.

use clarabel::algebra::CscMatrix;
use nalgebra::{SMatrix, SVector};

use super::model::{NW, NX};

/// Most inputs per block: the four wheels' force changes and the steering addition.
pub const NU_MAX: usize = NW + 1;
/// Index of the steering input within a block.
pub const STEER: usize = NW;

/// The QP's layout: horizon, delay, input blocks, and where each variable and row is.
#[derive(Clone, Debug)]
pub struct Layout {
    /// Horizon, steps.
    pub n: usize,
    /// Steps at the start of the horizon with the inputs already sent.
    pub delay: usize,
    /// First step of each input block (the first block is step `delay` alone).
    pub block_start: Vec<usize>,
    /// Inputs per block: 4, or 5 with the steering addition.
    pub nu: usize,
}

impl Layout {
    /// A horizon of `n` steps, the first `delay` of them fixed, the rest in `blocks` input
    /// blocks (at most one per free step), with or without the steering input.
    pub fn new(n: usize, delay: usize, blocks: usize, steer: bool) -> Self {
        let delay = delay.min(n - 1);
        let free = n - delay;
        let blocks = blocks.clamp(1, free);
        let mut block_start = vec![delay];
        if blocks > 1 {
            // The first free step alone, then the rest of the horizon in equal parts.
            let rest = free - 1;
            for j in 0..blocks - 1 {
                block_start.push(delay + 1 + j * rest / (blocks - 1));
            }
        }
        block_start.dedup();
        Self {
            n,
            delay,
            block_start,
            nu: if steer { NW + 1 } else { NW },
        }
    }

    /// True with the steering input.
    pub fn steers(&self) -> bool {
        self.nu > NW
    }

    /// Number of input blocks.
    pub fn blocks(&self) -> usize {
        self.block_start.len()
    }

    /// Steps in block j.
    pub fn block_len(&self, j: usize) -> usize {
        let end = self.block_start.get(j + 1).copied().unwrap_or(self.n);
        end - self.block_start[j]
    }

    /// The block of step k (`None` within the delay).
    pub fn block_of(&self, k: usize) -> Option<usize> {
        (k >= self.delay).then(|| self.block_start.partition_point(|s| *s <= k) - 1)
    }

    /// Column of input i of block j.
    pub fn col_u(&self, j: usize, i: usize) -> usize {
        self.nu * j + i
    }

    /// Number of inputs (all blocks).
    pub fn inputs(&self) -> usize {
        self.nu * self.blocks()
    }

    /// Inputs the state at step k (1..=n) depends on: those of the blocks that start before
    /// k, the first `active(k)` columns.
    pub fn active(&self, k: usize) -> usize {
        self.nu * self.block_start.partition_point(|s| *s < k)
    }

    /// Column of the sideslip slack.
    pub fn col_s(&self) -> usize {
        self.inputs() + self.n
    }
    /// Column of the sideslip at step k (1..=n).
    pub fn col_beta(&self, k: usize) -> usize {
        self.inputs() + k - 1
    }

    /// Number of variables.
    pub fn cols(&self) -> usize {
        self.col_s() + 1
    }

    /// First row of the input bounds (after the sideslip equalities, one per step).
    pub fn row_bounds(&self) -> usize {
        self.n
    }

    /// First row of the steering rate rows (two per block after the first).
    pub fn row_steer_rate(&self) -> usize {
        self.row_bounds() + 2 * self.inputs()
    }

    /// First row of the sideslip rows (two per step).
    pub fn row_sideslip(&self) -> usize {
        let rate_rows = if self.steers() {
            2 * (self.blocks() - 1)
        } else {
            0
        };
        self.row_steer_rate() + rate_rows
    }

    /// Number of rows.
    pub fn rows(&self) -> usize {
        self.row_sideslip() + 2 * self.n + 1
    }

    /// Index of the cost matrix's entry (r, c), r <= c, among its nonzeros: the inputs'
    /// upper triangle is dense, column after column; the sideslips' and the slack's columns
    /// hold their diagonal only (r = c).
    pub fn p_at(&self, r: usize, c: usize) -> usize {
        let nv = self.inputs();
        if c < nv {
            c * (c + 1) / 2 + r
        } else {
            nv * (nv + 1) / 2 + (c - nv)
        }
    }
}

/// A CSC matrix from (row, column, value) triplets with unique positions; also returns,
/// for each triplet in the given order, its index among the nonzeros.
pub fn csc(rows: usize, cols: usize, t: &[(usize, usize, f64)]) -> (CscMatrix<f64>, Vec<usize>) {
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

/// The constraint matrix's pattern, and for each step k (1..=n) and input c below
/// `active(k)` the nonzero index of its entry in step k's sideslip equality, at
/// `[(k - 1) * inputs + c]`.
pub fn build_a(l: &Layout) -> (CscMatrix<f64>, Vec<usize>) {
    let mut t: Vec<(usize, usize, f64)> = Vec::new();
    let nu = l.nu;
    for j in 0..l.blocks() {
        for i in 0..nu {
            let row = l.row_bounds() + 2 * (nu * j + i);
            t.push((row, l.col_u(j, i), 1.0));
            t.push((row + 1, l.col_u(j, i), -1.0));
        }
    }
    if l.steers() {
        // |v_j - v_{j-1}| of the steering, rows (+, -) per block after the first.
        for j in 1..l.blocks() {
            let row = l.row_steer_rate() + 2 * (j - 1);
            t.push((row, l.col_u(j, STEER), 1.0));
            t.push((row, l.col_u(j - 1, STEER), -1.0));
            t.push((row + 1, l.col_u(j, STEER), -1.0));
            t.push((row + 1, l.col_u(j - 1, STEER), 1.0));
        }
    }
    let inputs = l.inputs();
    let mut at = vec![usize::MAX; l.n * inputs];
    for k in 1..=l.n {
        let row = k - 1;
        t.push((row, l.col_beta(k), 1.0));
        for c in 0..l.active(k) {
            at[(k - 1) * inputs + c] = t.len();
            t.push((row, c, 0.0));
        }
        let row = l.row_sideslip() + 2 * (k - 1);
        t.push((row, l.col_beta(k), 1.0));
        t.push((row + 1, l.col_beta(k), -1.0));
        t.push((row, l.col_s(), -1.0));
        t.push((row + 1, l.col_s(), -1.0));
    }
    t.push((l.rows() - 1, l.col_s(), -1.0));
    let (a, position) = csc(l.rows(), l.cols(), &t);
    let slots = at
        .iter()
        .map(|&i| if i == usize::MAX { i } else { position[i] })
        .collect();
    (a, slots)
}

/// The cost's weights.
#[derive(Clone, Copy, Debug)]
pub struct Weights {
    /// On the yaw-rate error, 1/(rad/s)^2.
    pub q_yaw_rate: f64,
    /// On the sideslip error, 1/rad^2.
    pub q_sideslip: f64,
    /// On each input, 1/kN^2.
    pub r_force: f64,
    /// On each input's change between blocks, 1/kN^2.
    pub r_rate: f64,
    /// On the steering addition, 1/rad^2.
    pub r_steer: f64,
    /// On the steering addition's change between blocks, 1/rad^2.
    pub r_steer_rate: f64,
    /// Quadratic on the slack, 1/rad^2.
    pub slack_quadratic: f64,
}

/// The cost matrix's pattern ([`Layout::p_at`]) with its constant part: the inputs' size and
/// rate terms, the sideslips' and the slack's (the yaw rate's terms are added every step,
/// [`Prediction::cost_matrix`]).
pub fn build_p(l: &Layout, w: &Weights) -> CscMatrix<f64> {
    let cols = l.cols();
    let mut t: Vec<(usize, usize, f64)> = Vec::with_capacity(cols * (cols + 1) / 2);
    for c in 0..cols {
        if c < l.inputs() {
            for r in 0..=c {
                t.push((r, c, 0.0));
            }
        } else {
            t.push((c, c, 0.0));
        }
    }
    let (mut p, position) = csc(cols, cols, &t);
    debug_assert!(position.iter().enumerate().all(|(i, p)| i == *p));
    let b = l.blocks();
    for j in 0..b {
        for i in 0..l.nu {
            let c = l.col_u(j, i);
            let (size, rate) = if i == STEER {
                (w.r_steer, w.r_steer_rate)
            } else {
                (w.r_force, w.r_rate)
            };
            // Rate terms: block j against the one before it (or the last command), and
            // against the next one.
            let rate_terms = if j + 1 < b { 2.0 } else { 1.0 };
            let own = size * l.block_len(j) as f64;
            p.nzval[l.p_at(c, c)] = 2.0 * own + 2.0 * rate * rate_terms;
            if j >= 1 {
                p.nzval[l.p_at(l.col_u(j - 1, i), c)] = -2.0 * rate;
            }
        }
    }
    p.nzval[l.p_at(l.col_s(), l.col_s())] = 2.0 * w.slack_quadratic;
    for k in 1..=l.n {
        p.nzval[l.p_at(l.col_beta(k), l.col_beta(k))] = 2.0 * w.q_sideslip;
    }
    p
}

/// The predicted sideslip and yaw rate of every step as affine functions of the inputs.
#[derive(Clone, Debug)]
pub struct Prediction {
    /// `[(k - 1) * inputs + c]`: d(sideslip at step k)/d(input c), rad per input unit.
    pub sideslip: Vec<f64>,
    /// `[(k - 1) * inputs + c]`: d(yaw rate at step k)/d(input c), rad/s per input unit.
    pub yaw_rate: Vec<f64>,
    /// `[k - 1]`: sideslip (rad) and yaw rate (rad/s) at step k with every input zero.
    pub free: Vec<(f64, f64)>,
}

impl Prediction {
    /// Room for the layout's horizon and inputs.
    pub fn new(l: &Layout) -> Self {
        Self {
            sideslip: vec![0.0; l.n * l.inputs()],
            yaw_rate: vec![0.0; l.n * l.inputs()],
            free: vec![(0.0, 0.0); l.n],
        }
    }

    /// The prediction of `x_{k+1} = ad x_k + [bd | bd_steer] u_k + c_k` (`u_k` the input of
    /// step k's block, none within the delay), with `c(k)` the constant term of step k
    /// (the initial state's share included in `c(0)`, as `ad x_0`).
    pub fn fill(
        &mut self,
        l: &Layout,
        ad: &SMatrix<f64, NX, NX>,
        bd: &SMatrix<f64, NX, NW>,
        bd_steer: &SVector<f64, NX>,
        c: impl Fn(usize) -> SVector<f64, NX>,
    ) {
        let inputs = l.inputs();
        // Each input's effect, column by column: nothing until its block starts, then its
        // column of the input matrix at every step of the block, carried on by ad.
        for j in 0..l.blocks() {
            let start = l.block_start[j];
            let end = start + l.block_len(j);
            for i in 0..l.nu {
                let col = l.col_u(j, i);
                let b: SVector<f64, NX> = if i == STEER {
                    *bd_steer
                } else {
                    bd.column(i).into_owned()
                };
                let mut x = SVector::<f64, NX>::zeros();
                for k in start..l.n {
                    x = ad * x;
                    if k < end {
                        x += b;
                    }
                    self.sideslip[k * inputs + col] = x[0];
                    self.yaw_rate[k * inputs + col] = x[1];
                }
            }
        }
        let mut x = SVector::<f64, NX>::zeros();
        for k in 0..l.n {
            x = if k == 0 { c(0) } else { ad * x + c(k) };
            self.free[k] = (x[0], x[1]);
        }
    }
}

impl Prediction {
    /// The sideslip equalities' input entries of the constraint matrix `a` (`-G_k`, at
    /// `slots`, [`build_a`]).
    pub fn constraint_entries(&self, l: &Layout, slots: &[usize], a: &mut CscMatrix<f64>) {
        let inputs = l.inputs();
        for k in 1..=l.n {
            for c in 0..l.active(k) {
                a.nzval[slots[(k - 1) * inputs + c]] = -self.sideslip[(k - 1) * inputs + c];
            }
        }
    }

    /// The cost matrix: its constant part `p0` (the nonzeros of [`build_p`]) and the
    /// quadratic part of the yaw rate's cost, `sum_k q_r r_k^2` (1/(rad/s)^2).
    pub fn cost_matrix(&self, l: &Layout, p0: &[f64], q_r: f64, p: &mut CscMatrix<f64>) {
        p.nzval.copy_from_slice(p0);
        let inputs = l.inputs();
        for k in 1..=l.n {
            let gr = &self.yaw_rate[(k - 1) * inputs..k * inputs];
            for c in 0..l.active(k) {
                let column = &mut p.nzval[l.p_at(0, c)..=l.p_at(c, c)];
                for (rr, entry) in column.iter_mut().enumerate() {
                    *entry += 2.0 * q_r * gr[rr] * gr[c];
                }
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn blocks_start_after_the_delay_and_cover_the_horizon() {
        let l = Layout::new(20, 1, 4, false);
        assert_eq!(l.block_start, vec![1, 2, 8, 14]);
        assert_eq!(l.block_of(0), None);
        assert_eq!(l.block_of(1), Some(0));
        assert_eq!(l.block_of(19), Some(3));
        assert_eq!((0..l.blocks()).map(|j| l.block_len(j)).sum::<usize>(), 19);
        // x_1 is the delay's (no input yet), x_2 sees the first block, x_9 the third.
        assert_eq!((l.active(1), l.active(2), l.active(9)), (0, 4, 12));
        let l = Layout::new(20, 0, 4, true);
        assert_eq!(l.block_start[0], 0);
        assert_eq!((0..l.blocks()).map(|j| l.block_len(j)).sum::<usize>(), 20);
        // The steering input after the wheels', its rate rows before the sideslip rows.
        assert_eq!((l.nu, l.col_u(1, STEER)), (5, 9));
        assert_eq!(l.row_sideslip() - l.row_steer_rate(), 2 * (l.blocks() - 1));
        let (a, slots) = build_a(&l);
        assert_eq!((a.m, a.n), (l.rows(), l.cols()));
        assert_eq!(slots.len(), l.n * l.inputs());
        let p = build_p(&l, &weights());
        let nv = l.inputs();
        assert_eq!(p.nzval.len(), nv * (nv + 1) / 2 + l.n + 1);
        assert_eq!(l.p_at(l.col_s(), l.col_s()), p.nzval.len() - 1);
    }

    fn weights() -> Weights {
        Weights {
            q_yaw_rate: 400.0,
            q_sideslip: 100.0,
            r_force: 0.2,
            r_rate: 0.02,
            r_steer: 5000.0,
            r_steer_rate: 1000.0,
            slack_quadratic: 1e5,
        }
    }

    #[test]
    fn the_prediction_is_the_simulated_model() {
        // An arbitrary stable model: the condensed prediction against stepping the model
        // with some inputs, 1e-12 apart.
        let l = Layout::new(12, 2, 4, true);
        let ad = SMatrix::<f64, NX, NX>::from_fn(|r, c| {
            if r == c {
                0.9
            } else {
                0.03 * ((r * 7 + c * 3) % 5) as f64 - 0.05
            }
        });
        let bd = SMatrix::<f64, NX, NW>::from_fn(|r, c| 0.1 * (r as f64 - c as f64));
        let bd_steer = SVector::<f64, NX>::from_fn(|r, _| 0.2 - 0.05 * r as f64);
        let c = |k: usize| SVector::<f64, NX>::from_fn(|r, _| 0.01 * (k + r) as f64);
        let mut p = Prediction::new(&l);
        p.fill(&l, &ad, &bd, &bd_steer, c);
        let v: Vec<f64> = (0..l.inputs()).map(|i| (i as f64 * 0.37).sin()).collect();
        let mut x = SVector::<f64, NX>::zeros();
        for k in 0..l.n {
            x = ad * x + c(k);
            if let Some(j) = l.block_of(k) {
                for i in 0..l.nu {
                    let b: SVector<f64, NX> = if i == STEER {
                        bd_steer
                    } else {
                        bd.column(i).into_owned()
                    };
                    x += b * v[l.col_u(j, i)];
                }
            }
            let row = |g: &[f64]| -> f64 {
                (0..l.inputs())
                    .map(|c| g[k * l.inputs() + c] * v[c])
                    .sum::<f64>()
            };
            let beta = p.free[k].0 + row(&p.sideslip);
            let r = p.free[k].1 + row(&p.yaw_rate);
            assert!((beta - x[0]).abs() < 1e-12, "step {k}: {beta} {}", x[0]);
            assert!((r - x[1]).abs() < 1e-12, "step {k}: {r} {}", x[1]);
            // No input acts before its block starts.
            for c in l.active(k + 1)..l.inputs() {
                assert_eq!(p.sideslip[k * l.inputs() + c], 0.0);
            }
        }
    }
}
