//! Primal active-set solver for the bounded, regularized least-squares problem of [`super`].
//!
//! Works on the normal equations H w = g with H = AᵀA + diag(λ2 + λt + α) and
//! g = Aᵀb + λt w_prev + α w0. The Gram matrix AᵀA is cached while A is unchanged; the Cholesky
//! factor of the free block is cached while the free set and H are unchanged (the common case for
//! a warm-started solve). The L1 term is exact: a target whose range straddles 0 treats 0 as a
//! bound it may rest on (a kink), and each free target lives on one side of it. Nothing allocates
//! once the solver is sized.

use super::cholesky;

/// Bit flags describing how a solve went. `OPTIMAL` alone means a clean, exact solve.
pub struct Status;
impl Status {
    pub const OPTIMAL: u32 = 0;
    /// H (or a free block of it) was singular: a tiny ridge was added to make the solution unique.
    pub const RANK_DEFICIENT: u32 = 1;
    /// NaN or Inf in A or b: those entries (rows of b) were ignored.
    pub const NONFINITE_INPUT: u32 = 2;
    /// A range had lo > hi or a NaN bound: lo > hi is solved as lo = hi = midpoint, NaN as unbounded.
    pub const BAD_BOUNDS: u32 = 4;
    /// The iteration cap was hit: the weights are feasible and the objective is lower, not optimal.
    pub const MAX_ITERATIONS: u32 = 8;
    /// A regularization weight was negative or not finite: treated as 0.
    pub const BAD_PARAMETERS: u32 = 16;
}

/// The outcome of one solve.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct SolveInfo {
    pub objective: f64,
    pub iterations: u32,
    pub status: u32,
}

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum State {
    Free,
    AtLo,
    AtHi,
    AtZero,
}

/// The solver: sized for `n` unknowns; set A (or its Gram matrix) and b, the terms, and solve.
///
/// ```
/// use blendface_core::solve::Solver;
/// let mut s = Solver::new(2);
/// s.set_matrix(2, &[1.0, 0.0, 0.0, 1.0]);     // A = I
/// s.set_rhs(&[2.0, -1.0]);                    // b
/// let mut w = [0.0; 2];
/// let info = s.solve(&mut w);                 // bounds default to [0, 1]
/// assert_eq!(w, [1.0, 0.0]);
/// assert_eq!(info.status, 0);
/// ```
pub struct Solver {
    n: usize,
    rows: usize,
    a: Vec<f64>,
    /// AᵀA as given; `gram` is the working copy (rows of b that were NaN/Inf are taken out of it).
    gram_full: Vec<f64>,
    gram: Vec<f64>,
    gram_dropped: bool,
    atb: Vec<f64>,
    btb: f64,
    input_status: u32,
    rhs_status: u32,
    /// Per-target lower and upper bounds (default 0 and 1).
    pub lo: Vec<f64>,
    pub hi: Vec<f64>,
    /// Per-target L2 (λ2) and L1 (λ1) weights (default 0).
    pub l2: Vec<f64>,
    pub l1: Vec<f64>,
    /// Temporal weight λt and the previous solution it pulls towards.
    pub temporal: f64,
    pub w_prev: Vec<f64>,
    /// Anchor weight α and the weights it pulls towards (direct manipulation's w0).
    pub anchor: f64,
    pub w0: Vec<f64>,
    /// Iteration cap (default 10 n + 20).
    pub max_iterations: u32,
    // scratch
    h_diag: Vec<f64>,
    g: Vec<f64>,
    x: Vec<f64>,
    z: Vec<f64>,
    state: Vec<State>,
    sign: Vec<f64>,
    free: Vec<usize>,
    chol: Vec<f64>,
    /// The free targets in the factor's order, and which targets are in it.
    chol_free: Vec<usize>,
    in_chol: Vec<bool>,
    chol_valid: bool,
    col: Vec<f64>,
    params_key: Vec<f64>,
    ridge: f64,
    blo: Vec<f64>,
    bhi: Vec<f64>,
    l1c: Vec<f64>,
}

impl Solver {
    /// A solver for `n` unknowns with default terms (no regularization, bounds [0, 1]).
    pub fn new(n: usize) -> Solver {
        Solver {
            n,
            rows: 0,
            a: Vec::new(),
            gram_full: vec![0.0; n * n],
            gram: vec![0.0; n * n],
            gram_dropped: false,
            atb: vec![0.0; n],
            btb: 0.0,
            input_status: 0,
            rhs_status: 0,
            lo: vec![0.0; n],
            hi: vec![1.0; n],
            l2: vec![0.0; n],
            l1: vec![0.0; n],
            temporal: 0.0,
            w_prev: vec![0.0; n],
            anchor: 0.0,
            w0: vec![0.0; n],
            max_iterations: 10 * n as u32 + 20,
            h_diag: vec![0.0; n],
            g: vec![0.0; n],
            x: vec![0.0; n],
            z: vec![0.0; n],
            state: vec![State::Free; n],
            sign: vec![1.0; n],
            free: Vec::with_capacity(n),
            chol: vec![0.0; n * n],
            chol_free: Vec::with_capacity(n),
            in_chol: vec![false; n],
            chol_valid: false,
            col: vec![0.0; n],
            params_key: vec![f64::NAN; n + 1],
            ridge: 0.0,
            blo: vec![0.0; n],
            bhi: vec![1.0; n],
            l1c: vec![0.0; n],
        }
    }

    pub fn n(&self) -> usize {
        self.n
    }

    /// Rows of the current A.
    pub fn rows(&self) -> usize {
        self.rows
    }

    /// Sets A (`rows` × n, row-major) and caches AᵀA. Non-finite entries count as 0 (flagged).
    pub fn set_matrix(&mut self, rows: usize, a: &[f64]) {
        let n = self.n;
        assert_eq!(a.len(), rows * n, "A must be rows × n");
        self.rows = rows;
        self.a.clear();
        self.a.extend_from_slice(a);
        self.input_status &= !Status::NONFINITE_INPUT;
        for v in self.a.iter_mut() {
            if !v.is_finite() {
                *v = 0.0;
                self.input_status |= Status::NONFINITE_INPUT;
            }
        }
        for v in self.gram.iter_mut() {
            *v = 0.0;
        }
        for r in 0..rows {
            let row = &self.a[r * n..(r + 1) * n];
            for i in 0..n {
                let ai = row[i];
                if ai == 0.0 {
                    continue;
                }
                let gi = &mut self.gram[i * n..(i + 1) * n];
                for j in i..n {
                    gi[j] += ai * row[j];
                }
            }
        }
        for i in 0..n {
            for j in 0..i {
                self.gram[i * n + j] = self.gram[j * n + i];
            }
        }
        self.gram_full.copy_from_slice(&self.gram);
        self.gram_dropped = false;
        self.rhs_status = 0;
        self.chol_valid = false;
        self.ridge = 0.0;
    }

    /// Sets the normal equations directly: G = AᵀA (n×n, symmetric), Aᵀb and bᵀb.
    /// For problem builders that form them faster than A itself.
    pub fn set_normal_equations(&mut self, gram: &[f64], atb: &[f64], btb: f64) {
        self.rows = 0;
        self.a.clear();
        self.gram.copy_from_slice(gram);
        self.atb.copy_from_slice(atb);
        self.btb = btb;
        self.input_status = 0;
        for v in self.gram.iter_mut().chain(self.atb.iter_mut()) {
            if !v.is_finite() {
                *v = 0.0;
                self.input_status |= Status::NONFINITE_INPUT;
            }
        }
        self.gram_full.copy_from_slice(&self.gram);
        self.gram_dropped = false;
        self.rhs_status = 0;
        self.chol_valid = false;
        self.ridge = 0.0;
    }

    /// Sets b for the A given to [`Solver::set_matrix`]. Non-finite entries of b drop their row
    /// for this b only (the next b starts from the whole AᵀA again).
    pub fn set_rhs(&mut self, b: &[f64]) {
        let n = self.n;
        assert_eq!(b.len(), self.rows, "b must have one entry per row of A");
        if self.gram_dropped {
            self.gram.copy_from_slice(&self.gram_full);
            self.gram_dropped = false;
            self.chol_valid = false;
        }
        self.rhs_status = 0;
        for v in self.atb.iter_mut() {
            *v = 0.0;
        }
        self.btb = 0.0;
        let mut bad = false;
        for (r, &br) in b.iter().enumerate() {
            if !br.is_finite() {
                bad = true;
                continue;
            }
            if br == 0.0 {
                continue;
            }
            self.btb += br * br;
            let row = &self.a[r * n..(r + 1) * n];
            for (o, &ai) in self.atb.iter_mut().zip(row) {
                *o += ai * br;
            }
        }
        if bad {
            // a dropped row still contributes its A-part to AᵀA: remove it so the row is ignored whole
            for (r, &br) in b.iter().enumerate() {
                if br.is_finite() {
                    continue;
                }
                let row = &self.a[r * n..(r + 1) * n];
                for i in 0..n {
                    for j in 0..n {
                        self.gram[i * n + j] -= row[i] * row[j];
                    }
                }
            }
            self.gram_dropped = true;
            self.chol_valid = false;
            self.rhs_status = Status::NONFINITE_INPUT;
        }
    }

    /// The objective of the (unridged) problem at `w`.
    pub fn objective(&self, w: &[f64]) -> f64 {
        let n = self.n;
        let mut e = self.btb;
        for i in 0..n {
            let mut hw = 0.0;
            for j in 0..n {
                hw += self.gram[i * n + j] * w[j];
            }
            e += w[i] * hw - 2.0 * self.atb[i] * w[i];
            let l2 = clean(self.l2[i]);
            let l1 = clean(self.l1[i]);
            e += l2 * w[i] * w[i] + l1 * w[i].abs();
        }
        let (lt, al) = (clean(self.temporal), clean(self.anchor));
        for i in 0..n {
            e += lt * sq(w[i] - finite_or_zero(self.w_prev[i])) + al * sq(w[i] - finite_or_zero(self.w0[i]));
        }
        e
    }

    /// Solves in place: `w` holds the warm start on entry (clamped into range) and the solution on exit.
    pub fn solve_f32(&mut self, w: &mut [f32]) -> SolveInfo {
        for i in 0..self.n {
            self.x[i] = w[i] as f64;
        }
        let mut x = std::mem::take(&mut self.x);
        let info = self.solve(&mut x);
        for i in 0..self.n {
            w[i] = x[i] as f32;
        }
        self.x = x;
        info
    }

    /// Solves in place (f64): see [`Solver::solve_f32`].
    pub fn solve(&mut self, w: &mut [f64]) -> SolveInfo {
        let n = self.n;
        assert_eq!(w.len(), n);
        let mut status = self.input_status | self.rhs_status;

        // --- sanitize the terms into H's diagonal, g and the bounds
        let lt = clean(self.temporal);
        let al = clean(self.anchor);
        if lt != self.temporal || al != self.anchor {
            status |= Status::BAD_PARAMETERS;
        }
        for i in 0..n {
            let (l2, l1) = (clean(self.l2[i]), clean(self.l1[i]));
            if l2 != self.l2[i] || l1 != self.l1[i] {
                status |= Status::BAD_PARAMETERS;
            }
            self.h_diag[i] = l2 + lt + al;
            self.l1c[i] = l1;
            let wp = if self.w_prev[i].is_finite() { self.w_prev[i] } else { 0.0 };
            let w0 = if self.w0[i].is_finite() { self.w0[i] } else { 0.0 };
            self.g[i] = self.atb[i] + lt * wp + al * w0;
            let (mut lo, mut hi) = (self.lo[i], self.hi[i]);
            if lo.is_nan() {
                lo = f64::NEG_INFINITY;
                status |= Status::BAD_BOUNDS;
            }
            if hi.is_nan() {
                hi = f64::INFINITY;
                status |= Status::BAD_BOUNDS;
            }
            if lo > hi {
                let m = 0.5 * (lo + hi);
                lo = m;
                hi = m;
                status |= Status::BAD_BOUNDS;
            }
            self.blo[i] = lo;
            self.bhi[i] = hi;
        }
        if (0..n).any(|i| self.params_key[i].to_bits() != self.h_diag[i].to_bits()) {
            self.params_key[..n].copy_from_slice(&self.h_diag);
            self.chol_valid = false;
        }
        let max_diag = (0..n).map(|i| self.gram[i * n + i] + self.h_diag[i]).fold(0.0f64, f64::max);
        let scale = max_diag.max(1e-300);
        let gscale = self.g.iter().fold(1e-300f64, |m, v| m.max(v.abs()));
        let kkt_tol = 1e-11 * (gscale + scale);

        // --- feasible start and its states
        for i in 0..n {
            let (lo, hi) = (self.blo[i], self.bhi[i]);
            let mut v = if w[i].is_finite() { w[i] } else { 0.0 };
            v = v.max(lo).min(hi);
            if !v.is_finite() {
                v = 0.0f64.max(lo).min(hi);
            }
            w[i] = v;
            let kinked = self.l1c[i] > 0.0 && lo < 0.0 && hi > 0.0;
            self.state[i] = if v == lo {
                State::AtLo
            } else if v == hi {
                State::AtHi
            } else if kinked && v == 0.0 {
                State::AtZero
            } else {
                State::Free
            };
            self.sign[i] = if v > 0.0 || (v == 0.0 && lo >= 0.0) { 1.0 } else { -1.0 };
        }

        let mut iterations = 0u32;
        loop {
            if iterations >= self.max_iterations {
                status |= Status::MAX_ITERATIONS;
                break;
            }
            iterations += 1;

            // --- minimise over the free set with the others fixed
            self.free.clear();
            for i in 0..n {
                if self.state[i] == State::Free {
                    self.free.push(i);
                }
            }
            let nf = self.free.len();
            if nf > 0 {
                // the factor of the free block: kept up to date by a column added or removed when
                // the free set changed by a few targets, else made afresh
                if !(self.chol_valid && self.update_factor(scale * 1e-12)) {
                    loop {
                        for (a, &i) in self.free.iter().enumerate() {
                            for (b, &j) in self.free.iter().enumerate().take(a + 1) {
                                self.chol[a * n + b] = self.gram[i * n + j];
                            }
                            self.chol[a * n + a] += self.h_diag[i] + self.ridge;
                        }
                        if cholesky::factor_strided(&mut self.chol, nf, n, scale * 1e-12) {
                            break;
                        }
                        // singular block: make the problem strictly convex with a tiny ridge
                        self.ridge = if self.ridge == 0.0 { scale * 1e-10 } else { self.ridge * 100.0 };
                        status |= Status::RANK_DEFICIENT;
                    }
                    self.chol_free.clear();
                    self.chol_free.extend_from_slice(&self.free);
                    self.in_chol.iter_mut().for_each(|f| *f = false);
                    for &i in &self.free {
                        self.in_chol[i] = true;
                    }
                    self.chol_valid = true;
                }
                if self.ridge > 0.0 {
                    status |= Status::RANK_DEFICIENT;
                }
                // the right-hand side in the factor's order
                for (a, &i) in self.chol_free.iter().enumerate() {
                    let mut r = self.g[i] - 0.5 * self.l1c[i] * self.sign[i];
                    let gi = &self.gram[i * n..(i + 1) * n];
                    for j in 0..n {
                        if self.state[j] != State::Free && w[j] != 0.0 {
                            r -= gi[j] * w[j];
                        }
                    }
                    self.z[a] = r;
                }
                cholesky::solve_strided(&self.chol, nf, n, &mut self.z[..nf]);

                // --- step towards the free minimiser, stopping at the first bound in the way
                let mut step = 1.0f64;
                let mut block = usize::MAX;
                let mut block_state = State::Free;
                for (a, &i) in self.chol_free.iter().enumerate() {
                    let (lo, hi) = self.segment(i);
                    let (from, to) = (w[i], self.z[a]);
                    if to < lo {
                        let t = if from - to > 0.0 { (from - lo) / (from - to) } else { 0.0 };
                        if t < step {
                            step = t.max(0.0);
                            block = i;
                            block_state = if lo == self.blo[i] { State::AtLo } else { State::AtZero };
                        }
                    } else if to > hi {
                        let t = if to - from > 0.0 { (hi - from) / (to - from) } else { 0.0 };
                        if t < step {
                            step = t.max(0.0);
                            block = i;
                            block_state = if hi == self.bhi[i] { State::AtHi } else { State::AtZero };
                        }
                    }
                }
                for (a, &i) in self.chol_free.iter().enumerate() {
                    w[i] += step * (self.z[a] - w[i]);
                    let (lo, hi) = self.segment(i);
                    w[i] = w[i].max(lo).min(hi);
                }
                if block != usize::MAX {
                    self.state[block] = block_state;
                    w[block] = match block_state {
                        State::AtLo => self.blo[block],
                        State::AtHi => self.bhi[block],
                        _ => 0.0,
                    };
                    continue;
                }
            }

            // --- KKT on the fixed set: release the most violated bound, or stop
            let mut worst = kkt_tol;
            let mut release = usize::MAX;
            let mut release_sign = 1.0;
            for i in 0..n {
                let st = self.state[i];
                if st == State::Free || self.blo[i] == self.bhi[i] {
                    continue;
                }
                let gi = &self.gram[i * n..(i + 1) * n];
                let mut gr = (self.h_diag[i] + self.ridge) * w[i] - self.g[i];
                for j in 0..n {
                    gr += gi[j] * w[j];
                }
                let h = 0.5 * self.l1c[i];
                // the move that lowers the objective, and how strongly
                let (viol, sgn) = match st {
                    State::AtLo => {
                        let s = if self.blo[i] < 0.0 { -1.0 } else { 1.0 };
                        (-(gr + h * s), 1.0) // moving up helps if the upward derivative is negative
                    }
                    State::AtHi => {
                        let s = if self.bhi[i] > 0.0 { 1.0 } else { -1.0 };
                        (gr + h * s, -1.0)
                    }
                    State::AtZero => {
                        if gr + h < 0.0 {
                            (-(gr + h), 1.0)
                        } else {
                            (gr - h, -1.0)
                        }
                    }
                    State::Free => (0.0, 1.0),
                };
                if viol > worst {
                    worst = viol;
                    release = i;
                    release_sign = sgn;
                }
            }
            if release == usize::MAX {
                break;
            }
            let i = release;
            self.state[i] = State::Free;
            let (lo, hi) = (self.blo[i], self.bhi[i]);
            self.sign[i] = if lo >= 0.0 {
                1.0
            } else if hi <= 0.0 {
                -1.0
            } else if w[i] == 0.0 {
                release_sign
            } else if w[i] > 0.0 {
                1.0
            } else {
                -1.0
            };
        }
        SolveInfo { objective: self.objective(w), iterations, status }
    }

    /// Brings the factor of the free block (`chol`, in `chol_free`'s order) to the current free
    /// set by removing the targets that left it and appending the ones that joined, when that is
    /// at most a few changes; false (the caller refactors) otherwise or when a pivot is too small.
    fn update_factor(&mut self, min_pivot: f64) -> bool {
        let n = self.n;
        let mut changes = 0;
        for i in 0..n {
            if self.in_chol[i] != (self.state[i] == State::Free) {
                changes += 1;
            }
        }
        if changes > 4 {
            return false;
        }
        let mut p = 0;
        while p < self.chol_free.len() {
            let i = self.chol_free[p];
            if self.state[i] == State::Free {
                p += 1;
                continue;
            }
            cholesky::remove(&mut self.chol, self.chol_free.len(), n, p, &mut self.col);
            self.chol_free.remove(p);
            self.in_chol[i] = false;
        }
        for i in 0..n {
            if self.state[i] != State::Free || self.in_chol[i] {
                continue;
            }
            let m = self.chol_free.len();
            for (a, &j) in self.chol_free.iter().enumerate() {
                self.col[a] = self.gram[j * n + i];
            }
            let diag = self.gram[i * n + i] + self.h_diag[i] + self.ridge;
            if !cholesky::append(&mut self.chol, m, n, &mut self.col, diag, min_pivot) {
                return false;
            }
            self.chol_free.push(i);
            self.in_chol[i] = true;
        }
        true
    }

    /// The interval a free target currently lives in: its range, or one side of 0 for a kinked one.
    #[inline]
    fn segment(&self, i: usize) -> (f64, f64) {
        let (lo, hi) = (self.blo[i], self.bhi[i]);
        if self.l1c[i] > 0.0 && lo < 0.0 && hi > 0.0 {
            if self.sign[i] > 0.0 {
                (0.0, hi)
            } else {
                (lo, 0.0)
            }
        } else {
            (lo, hi)
        }
    }
}

#[inline]
fn finite_or_zero(x: f64) -> f64 {
    if x.is_finite() {
        x
    } else {
        0.0
    }
}

#[inline]
fn sq(x: f64) -> f64 {
    x * x
}

#[inline]
fn clean(x: f64) -> f64 {
    if x.is_finite() && x > 0.0 {
        x
    } else {
        0.0
    }
}
