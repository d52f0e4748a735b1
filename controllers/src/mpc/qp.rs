//! The MPC's QP: where each variable and constraint sits, and the constant matrices.
//!
//! Variables `z = [v_0 .. v_{B-1}, x_1 .. x_N, s]`: the four wheels' inputs per input block
//! (move blocking), and with integrated steering a fifth, the front steering addition;
//! [`NX`] states per step, one sideslip slack. Rows: the dynamics (equalities, `NX` per
//! step), then two bounds per input and block, with steering two rate rows per block after
//! the first, two sideslip rows per step and `s >= 0` (nonnegative cone). The first `delay` steps of the horizon carry no free input:
//! the commands already sent act there (the measurement is that much older than the
//! command).

use clarabel::algebra::CscMatrix;

use super::model::{NW, NX};

/// Most inputs per block: the four wheels' force changes and the steering addition.
pub const NU_MAX: usize = NW + 1;
/// Index of the steering input within a block.
pub const STEER: usize = NW;

/// Where the model's entries sit in the constraint matrix's nonzeros.
#[derive(Clone, Debug)]
pub struct Slots {
    /// For each step k >= 1, the nonzero indices of -Ad (row-major).
    pub ad: Vec<[usize; NX * NX]>,
    /// For each step k >= delay, the nonzero indices of -Bd (row-major, `nu` inputs per
    /// row); unused before.
    pub bd: Vec<[usize; NX * NU_MAX]>,
}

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

    /// Column of state c at step k (1..=n).
    pub fn col_x(&self, k: usize, c: usize) -> usize {
        self.nu * self.blocks() + NX * (k - 1) + c
    }

    /// Column of the sideslip slack.
    pub fn col_s(&self) -> usize {
        self.nu * self.blocks() + NX * self.n
    }

    /// Number of variables.
    pub fn cols(&self) -> usize {
        self.col_s() + 1
    }

    /// First row of the input bounds (after the dynamics rows).
    pub fn row_bounds(&self) -> usize {
        NX * self.n
    }

    /// First row of the steering rate rows (two per block after the first).
    pub fn row_steer_rate(&self) -> usize {
        self.row_bounds() + 2 * self.nu * self.blocks()
    }

    /// First row of the sideslip rows.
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

/// The constraint matrix's pattern with its model slots.
pub fn build_a(l: &Layout) -> (CscMatrix<f64>, Slots) {
    let n = l.n;
    let mut t: Vec<(usize, usize, f64)> = Vec::new();
    let mut ad_at = vec![[0usize; NX * NX]; n];
    let nu = l.nu;
    let mut bd_at = vec![[0usize; NX * NU_MAX]; n];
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
            if let Some(block) = l.block_of(k) {
                for i in 0..nu {
                    bd_at[k][j * nu + i] = t.len();
                    t.push((row, l.col_u(block, i), 0.0));
                }
            }
        }
    }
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

/// The constant cost matrix (upper triangle).
pub fn build_p(l: &Layout, w: &Weights) -> CscMatrix<f64> {
    let mut t: Vec<(usize, usize, f64)> = Vec::new();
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
            t.push((c, c, 2.0 * own + 2.0 * rate * rate_terms));
            if j >= 1 {
                t.push((l.col_u(j - 1, i), c, -2.0 * rate));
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
        let l = Layout::new(20, 0, 4, true);
        assert_eq!(l.block_start[0], 0);
        assert_eq!((0..l.blocks()).map(|j| l.block_len(j)).sum::<usize>(), 20);
        // The steering input after the wheels', its rate rows before the sideslip rows.
        assert_eq!((l.nu, l.col_u(1, STEER)), (5, 9));
        assert_eq!(l.row_sideslip() - l.row_steer_rate(), 2 * (l.blocks() - 1));
        let (a, _) = build_a(&l);
        assert_eq!((a.m, a.n), (l.rows(), l.cols()));
    }
}
