//! Levenberg–Marquardt for sparse, banded nonlinear least squares.
//!
//! Minimises `F(x) = Σ rᵢ(x)²` for a problem that reports each residual with its sparse Jacobian
//! row. Each iteration forms the normal equations `(JᵀJ + λI)·δ = −Jᵀr`, solves them with a banded
//! Cholesky factorisation ([`banded`]) and accepts the step when the gain ratio
//! `ρ = (actual decrease) / (decrease predicted by the linear model)` is positive, updating the
//! damping λ by Nielsen's rule (`λ ← λ·max(1/3, 1 − (2ρ − 1)³)` on success, `λ ← λ·ν, ν ← 2ν` on
//! failure; Madsen, Nielsen & Tingleff, *Methods for Non-Linear Least Squares Problems*, 2004,
//! §3.2). The starting damping is `τ · max diag(JᵀJ)` as there (and in g2o, which the original
//! TEB uses).
//!
//! The problems this crate solves (the timed elastic band) couple only a few consecutive
//! variables per residual, so JᵀJ is banded with a small half bandwidth `b` and one iteration
//! costs `O(n·b²)`: linear in the number of variables. The solver knows nothing about robots;
//! how it stopped is part of its [`LmReport`], not an error.

pub mod banded;

use banded::BandedSym;
use serde::{Deserialize, Serialize};

/// Receives residuals one at a time from [`LeastSquaresProblem::evaluate`].
pub trait ResidualSink {
    /// Adds the residual `r` whose non-zero partial derivatives are `jac` as
    /// `(variable index, ∂r/∂x)`. `group` tags the residual for per-group cost reports (the solver
    /// ignores it).
    fn push(&mut self, group: usize, r: f64, jac: &[(usize, f64)]);

    /// [`ResidualSink::push`] for a Jacobian row of exactly `N` partials `jac` at the strictly
    /// ascending variable indices `idx` (zero partials allowed): sinks can unroll it. The default
    /// forwards to `push` without the zero partials.
    fn push_fixed<const N: usize>(&mut self, group: usize, r: f64, idx: &[usize; N], jac: &[f64; N]) {
        let mut row = [(0usize, 0.0f64); N];
        let mut m = 0;
        for (&i, &j) in idx.iter().zip(jac) {
            if j != 0.0 {
                row[m] = (i, j);
                m += 1;
            }
        }
        self.push(group, r, &row[..m]);
    }

    /// [`ResidualSink::push_fixed`] for the `N` consecutive variables `first, first + 1, …,
    /// first + N − 1` (zero partials allowed): the layout of most TEB terms, which sinks can
    /// assemble with offsets known at compile time. The default forwards to `push_fixed`.
    fn push_block<const N: usize>(&mut self, group: usize, r: f64, first: usize, jac: &[f64; N]) {
        let mut idx = [0usize; N];
        for (k, i) in idx.iter_mut().enumerate() {
            *i = first + k;
        }
        self.push_fixed(group, r, &idx, jac);
    }

    /// Several residuals on the same `N` consecutive variables from `first`, in order: the same
    /// as [`ResidualSink::push_block`] for each row (what the default does), so that sinks can
    /// assemble them in one pass over their block.
    fn push_blocks<const N: usize>(&mut self, first: usize, rows: &[BlockRow<N>]) {
        for row in rows {
            self.push_block(row.group, row.r, first, &row.jac);
        }
    }

    /// True when the residuals pushed so far already settle what the sink is collecting for
    /// (a trial point whose partial cost exceeds the current cost is rejected whatever follows),
    /// so [`LeastSquaresProblem::evaluate`] may stop early. The default never stops.
    fn saturated(&self) -> bool {
        false
    }
}

/// One residual of a [`ResidualSink::push_blocks`] batch: its group, its value and its partials
/// on the batch's consecutive variables.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct BlockRow<const N: usize> {
    /// Group tag, as in [`ResidualSink::push`].
    pub group: usize,
    /// Residual value.
    pub r: f64,
    /// Partial derivatives by the batch's variables `first, first + 1, …` (zeros allowed).
    pub jac: [f64; N],
}

/// A nonlinear least-squares problem `min Σ rᵢ(x)²` with a banded normal matrix.
pub trait LeastSquaresProblem {
    /// Number of variables.
    fn num_params(&self) -> usize;

    /// Largest `|a − b|` over variable pairs `a, b` sharing a residual; pairs further apart are
    /// reported as [`Termination::BandwidthViolated`].
    fn half_bandwidth(&self) -> usize;

    /// Pushes every residual at `x`, with its Jacobian row, into `sink`; may stop as soon as
    /// [`ResidualSink::saturated`] says so.
    fn evaluate<S: ResidualSink>(&self, x: &[f64], sink: &mut S);

    /// Maps `x + δ` back onto the problem's domain (wrapping angles, clamping positive
    /// variables); the default leaves it as is.
    fn retract(&self, _x: &mut [f64]) {}
}

/// Solver settings.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default)]
pub struct LmConfig {
    /// Iterations (accepted steps) before stopping (default 10).
    pub max_iterations: usize,
    /// τ: the starting damping is τ · max diag(JᵀJ) (default 1e-5).
    pub initial_damping_factor: f64,
    /// When positive, the starting damping λ itself (e.g. a previous run's
    /// [`LmReport::final_damping`] for a warm restart), overriding τ (default 0).
    pub initial_damping: f64,
    /// Damping increases tried within one iteration before giving up (default 10).
    pub max_damping_tries: usize,
    /// Stop when the largest gradient component `|Jᵀr|` is below this (default 1e-10).
    pub gradient_tolerance: f64,
    /// Stop when the step is below this relative to `|x|` (default 1e-10).
    pub step_tolerance: f64,
    /// Stop when the cost `Σ r²` is below this (default 0).
    pub cost_tolerance: f64,
    /// Stop after an accepted step that lowered the cost by less than this fraction of it
    /// (default 0: never; the step itself is kept).
    pub relative_decrease_tolerance: f64,
}

impl Default for LmConfig {
    fn default() -> Self {
        Self {
            max_iterations: 10,
            initial_damping_factor: 1e-5,
            initial_damping: 0.0,
            max_damping_tries: 10,
            gradient_tolerance: 1e-10,
            step_tolerance: 1e-10,
            cost_tolerance: 0.0,
            relative_decrease_tolerance: 0.0,
        }
    }
}

/// Why the solver stopped.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub enum Termination {
    /// `max_iterations` steps were taken.
    MaxIterations,
    /// The gradient fell below `gradient_tolerance` (a stationary point).
    SmallGradient,
    /// The step fell below `step_tolerance`.
    SmallStep,
    /// The cost fell below `cost_tolerance`.
    SmallCost,
    /// An accepted step lowered the cost by less than `relative_decrease_tolerance` of it.
    SmallDecrease,
    /// No damping in `max_damping_tries` gave a decrease; `x` is the best point found.
    NoImprovement,
    /// A residual or derivative at the starting point is NaN or infinite; `x` is unchanged.
    NonFinite,
    /// The problem pushed a Jacobian row wider than its declared half bandwidth; `x` is unchanged.
    BandwidthViolated,
    /// The problem has no variables; nothing was evaluated.
    NoVariables,
}

/// What the solver did.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct LmReport {
    /// How it stopped.
    pub termination: Termination,
    /// Accepted steps.
    pub iterations: usize,
    /// Problem evaluations (each with the Jacobian).
    pub evaluations: usize,
    /// Cost `Σ r²` at the start.
    pub initial_cost: f64,
    /// Cost `Σ r²` at the returned point.
    pub final_cost: f64,
    /// Damping λ at the end (can seed a warm restart).
    pub final_damping: f64,
}

/// Passed to the per-iteration observer of [`minimize`].
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct IterationInfo {
    /// 1-based number of the accepted step.
    pub iteration: usize,
    /// Cost `Σ r²` after the step.
    pub cost: f64,
    /// Damping used for the step.
    pub damping: f64,
}

/// Group tags whose costs [`NormalEquations`] keeps apart ([`NormalEquations::group_costs`]).
pub const GROUPS: usize = 16;

/// The normal equations `JᵀJ`, `Jᵀr` and cost accumulated from residuals.
#[derive(Clone, Debug)]
pub struct NormalEquations {
    /// JᵀJ.
    pub jtj: BandedSym,
    /// Jᵀr.
    pub g: Vec<f64>,
    /// Σ r².
    pub cost: f64,
    /// Σ r² per group tag, for the tags below [`GROUPS`] (the others count in `cost` only),
    /// summed in the order the residuals arrive: what a sink summing each group's squares
    /// itself gets, without another evaluation.
    pub group_costs: [f64; GROUPS],
    /// Jacobian pairs that fell outside the band.
    pub out_of_band: usize,
    /// True when some residual or derivative was NaN or infinite.
    pub non_finite: bool,
    /// Once `cost` exceeds this, further residuals are not assembled and the sink reports
    /// itself [`ResidualSink::saturated`] (∞ after [`NormalEquations::reset`]).
    pub cost_limit: f64,
}

impl Default for NormalEquations {
    fn default() -> Self {
        NormalEquations {
            jtj: BandedSym::default(),
            g: Vec::new(),
            cost: 0.0,
            group_costs: [0.0; GROUPS],
            out_of_band: 0,
            non_finite: false,
            cost_limit: f64::INFINITY,
        }
    }
}

impl NormalEquations {
    /// Zeroes everything for `n` variables and half bandwidth `b`.
    pub fn reset(&mut self, n: usize, b: usize) {
        self.jtj.reset(n, b);
        self.g.clear();
        self.g.resize(n, 0.0);
        self.cost = 0.0;
        self.group_costs = [0.0; GROUPS];
        self.out_of_band = 0;
        self.non_finite = false;
        self.cost_limit = f64::INFINITY;
    }
}

impl ResidualSink for NormalEquations {
    #[inline]
    fn push(&mut self, group: usize, r: f64, jac: &[(usize, f64)]) {
        // one pass for finiteness, the index range and whether the indices ascend
        let (mut finite, mut sorted) = (r.is_finite(), true);
        let (mut lo, mut hi, mut prev) = (usize::MAX, 0, 0);
        for (k, &(a, j)) in jac.iter().enumerate() {
            finite &= j.is_finite();
            sorted &= k == 0 || a > prev;
            (lo, hi, prev) = (lo.min(a), hi.max(a), a);
        }
        if !finite {
            self.non_finite = true;
            return;
        }
        self.cost += r * r;
        self.add_group_cost(group, r * r);
        if self.cost > self.cost_limit || jac.is_empty() {
            return;
        }
        if hi >= self.g.len() || hi - lo > self.jtj.half_bandwidth() {
            self.out_of_band += 1;
            return;
        }
        for &(a, ja) in jac {
            self.g[a] += ja * r;
        }
        if sorted {
            self.jtj.add_outer_sorted(jac);
        } else {
            for (k, &(a, ja)) in jac.iter().enumerate() {
                self.jtj.add_scaled_row(a, ja, &jac[..=k]);
            }
        }
    }

    /// Same sums as [`ResidualSink::push`] in the same order (zero partials add zeros), with
    /// the loops of constant length so they unroll: the short variable-length loops of `push`
    /// cost a mispredicted exit per Jacobian entry.
    #[inline]
    fn push_fixed<const N: usize>(&mut self, group: usize, r: f64, idx: &[usize; N], jac: &[f64; N]) {
        let sorted = idx.windows(2).all(|w| w[0] < w[1]);
        let in_band = N > 0 && sorted && idx[N - 1] < self.g.len() && idx[N - 1] - idx[0] <= self.jtj.half_bandwidth();
        if !in_band || !r.is_finite() || jac.iter().any(|j| !j.is_finite()) {
            // let the general path classify it
            let mut row = [(0usize, 0.0f64); N];
            for (o, (&i, &j)) in row.iter_mut().zip(idx.iter().zip(jac)) {
                *o = (i, j);
            }
            return self.push(group, r, &row);
        }
        self.cost += r * r;
        self.add_group_cost(group, r * r);
        if self.cost > self.cost_limit {
            return;
        }
        for (&i, &j) in idx.iter().zip(jac) {
            self.g[i] += j * r;
        }
        self.jtj.add_outer_fixed(idx, jac);
    }

    /// Same sums as [`ResidualSink::push_fixed`] in the same order; the block's place in the
    /// band needs one check instead of one per index pair.
    #[inline]
    fn push_block<const N: usize>(&mut self, group: usize, r: f64, first: usize, jac: &[f64; N]) {
        let in_band = N > 0 && first + N <= self.g.len() && N - 1 <= self.jtj.half_bandwidth();
        if !in_band || !r.is_finite() || jac.iter().any(|j| !j.is_finite()) {
            // let the general path classify it
            let mut row = [(0usize, 0.0f64); N];
            for (k, (o, &j)) in row.iter_mut().zip(jac).enumerate() {
                *o = (first + k, j);
            }
            return self.push(group, r, &row);
        }
        self.cost += r * r;
        self.add_group_cost(group, r * r);
        if self.cost > self.cost_limit {
            return;
        }
        for (g, &j) in self.g[first..first + N].iter_mut().zip(jac) {
            *g += j * r;
        }
        self.jtj.add_outer_block(first, jac);
    }

    /// Same sums as [`ResidualSink::push_block`] row after row, in the same order: every entry
    /// of `g` and of the block of JᵀJ is loaded once, receives the rows' contributions in their
    /// order, and is stored once (instead of once per row). Only when the rows take the cost
    /// past [`NormalEquations::cost_limit`] does the assembly differ (none of the rows is
    /// assembled, where single pushes would assemble those before the limit): the normal
    /// equations of a saturated sink are incomplete and unused either way.
    ///
    /// The page's module assembles row by row (the trait's default): there the batches gained
    /// nothing measurable, and their unrolled copies for every batch shape would take ~4 KB of
    /// its first-load budget.
    #[cfg(not(target_arch = "wasm32"))]
    #[inline]
    fn push_blocks<const N: usize>(&mut self, first: usize, rows: &[BlockRow<N>]) {
        match rows.len() {
            0 => {}
            1 => self.push_block(rows[0].group, rows[0].r, first, &rows[0].jac),
            2 => self.push_rows::<N, 2>(first, rows),
            3 => self.push_rows::<N, 3>(first, rows),
            4 => self.push_rows::<N, 4>(first, rows),
            5 => self.push_rows::<N, 5>(first, rows),
            6 => self.push_rows::<N, 6>(first, rows),
            _ => {
                for row in rows {
                    self.push_block(row.group, row.r, first, &row.jac);
                }
            }
        }
    }

    #[inline]
    fn saturated(&self) -> bool {
        self.cost > self.cost_limit
    }
}

impl NormalEquations {
    #[inline(always)]
    fn add_group_cost(&mut self, group: usize, r2: f64) {
        if let Some(c) = self.group_costs.get_mut(group) {
            *c += r2;
        }
    }

    /// [`ResidualSink::push_blocks`] for exactly `M` rows (loops of constant length).
    #[cfg(not(target_arch = "wasm32"))]
    #[inline(always)]
    fn push_rows<const N: usize, const M: usize>(&mut self, first: usize, rows: &[BlockRow<N>]) {
        let Ok(rows) = <&[BlockRow<N>; M]>::try_from(rows) else {
            for row in rows {
                self.push_block(row.group, row.r, first, &row.jac);
            }
            return;
        };
        let in_band = N > 0 && first + N <= self.g.len() && N - 1 <= self.jtj.half_bandwidth();
        let finite = rows.iter().all(|w| w.r.is_finite() && w.jac.iter().all(|j| j.is_finite()));
        if !in_band || !finite {
            // row by row, so the general path classifies each as before
            for w in rows {
                self.push_block(w.group, w.r, first, &w.jac);
            }
            return;
        }
        for w in rows {
            self.cost += w.r * w.r;
            self.add_group_cost(w.group, w.r * w.r);
        }
        if self.cost > self.cost_limit {
            return;
        }
        for (i, g) in self.g[first..first + N].iter_mut().enumerate() {
            let mut acc = *g;
            for w in rows {
                acc += w.jac[i] * w.r;
            }
            *g = acc;
        }
        let jac: [&[f64; N]; M] = std::array::from_fn(|k| &rows[k].jac);
        self.jtj.add_outer_blocks(first, &jac);
    }
}

/// Reusable memory for [`minimize`] (no allocation per iteration once warm).
#[derive(Clone, Debug, Default)]
pub struct LmWorkspace {
    current: NormalEquations,
    trial: NormalEquations,
    delta: Vec<f64>,
    x_trial: Vec<f64>,
}

impl LmWorkspace {
    /// Σ r² per group tag at the point [`minimize`] returned, as [`NormalEquations::group_costs`]
    /// (meaningful when it ended with a finite evaluation: not after [`Termination::NonFinite`],
    /// [`Termination::BandwidthViolated`] or [`Termination::NoVariables`]).
    pub fn group_costs(&self) -> &[f64; GROUPS] {
        &self.current.group_costs
    }
}

/// Minimises `problem` starting from `x` (overwritten with the result), calling `observe` after
/// every accepted step with the new `x`.
pub fn minimize<P: LeastSquaresProblem>(
    problem: &P,
    x: &mut [f64],
    cfg: &LmConfig,
    ws: &mut LmWorkspace,
    mut observe: impl FnMut(&IterationInfo, &[f64]),
) -> LmReport {
    let n = problem.num_params().min(x.len());
    if n == 0 {
        return LmReport {
            termination: Termination::NoVariables,
            iterations: 0,
            evaluations: 0,
            initial_cost: 0.0,
            final_cost: 0.0,
            final_damping: 0.0,
        };
    }
    let b = problem.half_bandwidth().min(n - 1);
    ws.current.reset(n, b);
    problem.evaluate(x, &mut ws.current);
    let mut report = LmReport {
        termination: Termination::MaxIterations,
        iterations: 0,
        evaluations: 1,
        initial_cost: ws.current.cost,
        final_cost: ws.current.cost,
        final_damping: 0.0,
    };
    if ws.current.non_finite || !ws.current.cost.is_finite() {
        report.termination = Termination::NonFinite;
        return report;
    }
    if ws.current.out_of_band > 0 {
        report.termination = Termination::BandwidthViolated;
        return report;
    }
    let max_diag = (0..n).map(|i| ws.current.jtj.get(i, i)).fold(0.0, f64::max);
    let mut lambda = if cfg.initial_damping > 0.0 && cfg.initial_damping.is_finite() {
        cfg.initial_damping
    } else {
        (cfg.initial_damping_factor * max_diag).max(1e-12)
    };
    let mut nu = 2.0;
    ws.delta.resize(n, 0.0);
    ws.x_trial.resize(x.len(), 0.0);

    'outer: while report.iterations < cfg.max_iterations {
        if ws.current.cost <= cfg.cost_tolerance {
            report.termination = Termination::SmallCost;
            break;
        }
        if ws.current.g.iter().fold(0.0f64, |m, v| m.max(v.abs())) <= cfg.gradient_tolerance {
            report.termination = Termination::SmallGradient;
            break;
        }
        let mut accepted = false;
        for _ in 0..cfg.max_damping_tries.max(1) {
            // the damped system is factorised in the trial's matrix, which the trial evaluation
            // overwrites next anyway: one band less for the cache (long bands exceed it)
            let system = &mut ws.trial.jtj;
            system.copy_from(&ws.current.jtj);
            system.add_to_diagonal(lambda);
            for (d, g) in ws.delta.iter_mut().zip(&ws.current.g) {
                *d = -g;
            }
            if !system.cholesky_solve_in_place(&mut ws.delta) {
                lambda *= nu;
                nu *= 2.0;
                continue;
            }
            let step = ws.delta.iter().map(|d| d * d).sum::<f64>().sqrt();
            let xnorm = x[..n].iter().map(|v| v * v).sum::<f64>().sqrt();
            if step <= cfg.step_tolerance * (xnorm + cfg.step_tolerance) {
                report.termination = Termination::SmallStep;
                break 'outer;
            }
            ws.x_trial.copy_from_slice(x);
            for (t, d) in ws.x_trial.iter_mut().zip(&ws.delta) {
                *t += d;
            }
            problem.retract(&mut ws.x_trial);
            ws.trial.reset(n, b);
            // squares only add up: once the trial's partial cost passes the current cost the
            // step is rejected whatever the remaining residuals are, so they need not be
            // assembled (the decision is the same as after a full evaluation)
            ws.trial.cost_limit = ws.current.cost;
            problem.evaluate(&ws.x_trial, &mut ws.trial);
            report.evaluations += 1;
            // with F = ½Σr² the model predicts a decrease ½δᵀ(λδ − g); costs here are Σr² = 2F
            let predicted: f64 = ws.delta.iter().zip(&ws.current.g).map(|(d, g)| d * (lambda * d - g)).sum::<f64>();
            let actual = ws.current.cost - ws.trial.cost;
            let ok = !ws.trial.non_finite && ws.trial.out_of_band == 0 && ws.trial.cost.is_finite();
            let rho = if predicted > 0.0 { actual / predicted } else { -1.0 };
            if ok && actual > 0.0 && rho > 0.0 {
                x.copy_from_slice(&ws.x_trial);
                std::mem::swap(&mut ws.current, &mut ws.trial);
                let used = lambda;
                lambda *= (1.0 / 3.0f64).max(1.0 - (2.0 * rho - 1.0).powi(3));
                lambda = lambda.max(1e-15);
                nu = 2.0;
                report.iterations += 1;
                observe(&IterationInfo { iteration: report.iterations, cost: ws.current.cost, damping: used }, x);
                if actual < cfg.relative_decrease_tolerance * (ws.current.cost + actual) {
                    report.termination = Termination::SmallDecrease;
                    break 'outer;
                }
                accepted = true;
                break;
            }
            lambda *= nu;
            nu *= 2.0;
        }
        if !accepted {
            report.termination = Termination::NoImprovement;
            break;
        }
    }
    report.final_cost = ws.current.cost;
    report.final_damping = lambda;
    report
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Rosenbrock as least squares: r1 = 10(y − x²), r2 = 1 − x (minimum 0 at (1, 1)).
    struct Rosenbrock;
    impl LeastSquaresProblem for Rosenbrock {
        fn num_params(&self) -> usize {
            2
        }
        fn half_bandwidth(&self) -> usize {
            1
        }
        fn evaluate<S: ResidualSink>(&self, x: &[f64], s: &mut S) {
            s.push(0, 10.0 * (x[1] - x[0] * x[0]), &[(0, -20.0 * x[0]), (1, 10.0)]);
            s.push(1, 1.0 - x[0], &[(0, -1.0)]);
        }
    }

    /// A long chain: rᵢ = xᵢ₊₁ − xᵢ − 1 and r = x₀; the solution is xᵢ = i (linear, banded b = 1).
    struct Chain(usize);
    impl LeastSquaresProblem for Chain {
        fn num_params(&self) -> usize {
            self.0
        }
        fn half_bandwidth(&self) -> usize {
            1
        }
        fn evaluate<S: ResidualSink>(&self, x: &[f64], s: &mut S) {
            s.push(0, x[0], &[(0, 1.0)]);
            for i in 0..self.0 - 1 {
                s.push(0, x[i + 1] - x[i] - 1.0, &[(i, -1.0), (i + 1, 1.0)]);
            }
        }
    }

    #[test]
    fn block_pushes_equal_indexed_pushes_bit_for_bit() {
        // the TEB's bandwidth (compile-time kernel) and another one (general loop)
        for (n, b) in [(40, 10), (23, 6)] {
            let (mut by_index, mut by_block) = (NormalEquations::default(), NormalEquations::default());
            by_index.reset(n, b);
            by_block.reset(n, b);
            for first in 0..n - 6 {
                let jac: [f64; 7] = std::array::from_fn(|k| ((first * 7 + k) as f64 * 0.37).sin());
                let r = (first as f64 * 0.11).cos();
                let idx: [usize; 7] = std::array::from_fn(|k| first + k);
                by_index.push_fixed(0, r, &idx, &jac);
                by_block.push_block(0, r, first, &jac);
                let j3 = [jac[0], 0.0, jac[2]];
                by_index.push_fixed(0, -r, &[first, first + 1, first + 2], &j3);
                by_block.push_block(0, -r, first, &j3);
            }
            assert_eq!(by_index.cost, by_block.cost);
            // a block reaching past the matrix goes the general way and is reported
            by_block.push_block(0, 1.0, n - 2, &[1.0, 1.0, 1.0]);
            assert_eq!(by_block.out_of_band, 1);
            assert_eq!(by_index.g, by_block.g);
            for i in 0..n {
                for j in i.saturating_sub(b)..=i {
                    assert_eq!(by_index.jtj.get(i, j), by_block.jtj.get(i, j), "({i}, {j})");
                }
            }
        }
    }

    #[test]
    fn batched_block_pushes_equal_single_pushes_bit_for_bit() {
        // one to seven rows per batch (seven takes the row-by-row fallback), the TEB's
        // bandwidth and another one, costs per group included
        for (n, b) in [(40, 10), (23, 6)] {
            let (mut single, mut batched) = (NormalEquations::default(), NormalEquations::default());
            single.reset(n, b);
            batched.reset(n, b);
            for first in 0..n - 6 {
                let m = 1 + first % 7;
                let rows: Vec<BlockRow<7>> = (0..m)
                    .map(|k| BlockRow {
                        group: k % 3,
                        r: ((first * 5 + k) as f64 * 0.29).cos(),
                        jac: std::array::from_fn(|i| ((first * 7 + k * 3 + i) as f64 * 0.37).sin()),
                    })
                    .collect();
                for w in &rows {
                    single.push_block(w.group, w.r, first, &w.jac);
                }
                batched.push_blocks(first, &rows);
            }
            assert_eq!(single.cost, batched.cost);
            assert_eq!(single.group_costs, batched.group_costs);
            assert_eq!(single.g, batched.g);
            for i in 0..n {
                for j in i.saturating_sub(b)..=i {
                    assert_eq!(single.jtj.get(i, j), batched.jtj.get(i, j), "({i}, {j})");
                }
            }
            // a batch with a non-finite row is classified row by row
            batched.push_blocks(
                0,
                &[BlockRow { group: 0, r: 1.0, jac: [1.0; 3] }, BlockRow { group: 0, r: f64::NAN, jac: [1.0; 3] }],
            );
            assert!(batched.non_finite);
        }
    }

    #[test]
    fn solves_rosenbrock() {
        let mut x = [-1.2, 1.0];
        let cfg = LmConfig { max_iterations: 200, ..LmConfig::default() };
        let rep = minimize(&Rosenbrock, &mut x, &cfg, &mut LmWorkspace::default(), |_, _| {});
        assert!((x[0] - 1.0).abs() < 1e-6 && (x[1] - 1.0).abs() < 1e-6, "{x:?} {rep:?}");
        assert!(rep.final_cost < 1e-12 && rep.final_cost < rep.initial_cost);
        assert_ne!(rep.termination, Termination::MaxIterations);
    }

    #[test]
    fn linear_chain_is_solved_and_observed() {
        let n = 500;
        let mut x = vec![0.0; n];
        let mut seen = 0;
        let rep = minimize(&Chain(n), &mut x, &LmConfig::default(), &mut LmWorkspace::default(), |info, _| {
            seen = info.iteration
        });
        for (i, v) in x.iter().enumerate() {
            assert!((v - i as f64).abs() < 1e-6, "x[{i}] = {v}");
        }
        assert_eq!(seen, rep.iterations);
    }

    struct Bad(bool);
    impl LeastSquaresProblem for Bad {
        fn num_params(&self) -> usize {
            3
        }
        fn half_bandwidth(&self) -> usize {
            1
        }
        fn evaluate<S: ResidualSink>(&self, x: &[f64], s: &mut S) {
            if self.0 {
                s.push(0, f64::NAN, &[(0, 1.0)]);
            } else {
                s.push(0, x[0] - x[2], &[(0, 1.0), (2, -1.0)]);
            }
        }
    }

    #[test]
    fn bad_problems_are_reported_not_panicked() {
        let mut x = [1.0, 2.0, 3.0];
        let ws = &mut LmWorkspace::default();
        let r = minimize(&Bad(true), &mut x, &LmConfig::default(), ws, |_, _| {});
        assert_eq!(r.termination, Termination::NonFinite);
        let r = minimize(&Bad(false), &mut x, &LmConfig::default(), ws, |_, _| {});
        assert_eq!(r.termination, Termination::BandwidthViolated);
        assert_eq!(x, [1.0, 2.0, 3.0]);
        let r = minimize(&Chain(0), &mut [], &LmConfig::default(), ws, |_, _| {});
        assert_eq!(r.termination, Termination::NoVariables);
    }
}
