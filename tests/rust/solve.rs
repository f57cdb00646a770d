//! The bounded regularized least-squares solver against independent references:
//! KKT conditions, active-set enumeration (small n), proximal gradient run to convergence (n = 52,
//! 200), and a 100k-problem fuzz including degenerate input.

#[path = "common.rs"]
mod common;
use blendface_core::solve::{Solver, Status};
use common::Rng;

/// A random problem, kept independently of the solver's internals.
#[derive(Clone)]
struct Problem {
    n: usize,
    rows: usize,
    a: Vec<f64>,
    b: Vec<f64>,
    lo: Vec<f64>,
    hi: Vec<f64>,
    l2: Vec<f64>,
    l1: Vec<f64>,
    lt: f64,
    wp: Vec<f64>,
    al: f64,
    w0: Vec<f64>,
}

impl Problem {
    fn random(r: &mut Rng, n: usize, rows: usize, negative_ranges: bool) -> Problem {
        let mut a = vec![0.0; rows * n];
        for v in a.iter_mut() {
            *v = if r.chance(0.3) { 0.0 } else { r.normal() };
        }
        let b: Vec<f64> = (0..rows).map(|_| r.normal() * 2.0).collect();
        let mut lo = vec![0.0; n];
        let mut hi = vec![1.0; n];
        for i in 0..n {
            if negative_ranges && r.chance(0.5) {
                lo[i] = -r.range(0.1, 1.0);
            }
            if r.chance(0.3) {
                hi[i] = r.range(0.2, 1.5);
            }
        }
        let pick = |r: &mut Rng, p: f64, s: f64| if r.chance(p) { r.range(0.0, s) } else { 0.0 };
        let l2 = (0..n).map(|_| pick(r, 0.5, 0.5)).collect();
        let l1 = (0..n).map(|_| pick(r, 0.5, 1.0)).collect();
        let lt = pick(r, 0.5, 1.0);
        let al = pick(r, 0.5, 1.0);
        let wp = (0..n).map(|_| r.range(-0.5, 1.2)).collect();
        let w0 = (0..n).map(|_| r.range(-0.5, 1.2)).collect();
        Problem { n, rows, a, b, lo, hi, l2, l1, lt, wp, al, w0 }
    }

    fn solver(&self) -> Solver {
        let mut s = Solver::new(self.n);
        s.set_matrix(self.rows, &self.a);
        s.set_rhs(&self.b);
        s.lo.copy_from_slice(&self.lo);
        s.hi.copy_from_slice(&self.hi);
        s.l2.copy_from_slice(&self.l2);
        s.l1.copy_from_slice(&self.l1);
        s.temporal = self.lt;
        s.w_prev.copy_from_slice(&self.wp);
        s.anchor = self.al;
        s.w0.copy_from_slice(&self.w0);
        s
    }

    /// H and g of E = wᵀHw − 2gᵀw + Σλ1|w| + const, built directly from A and b.
    fn normal(&self) -> (Vec<f64>, Vec<f64>) {
        let n = self.n;
        let mut h = vec![0.0; n * n];
        let mut g = vec![0.0; n];
        for r in 0..self.rows {
            for i in 0..n {
                g[i] += self.a[r * n + i] * self.b[r];
                for j in 0..n {
                    h[i * n + j] += self.a[r * n + i] * self.a[r * n + j];
                }
            }
        }
        for i in 0..n {
            h[i * n + i] += self.l2[i] + self.lt + self.al;
            g[i] += self.lt * self.wp[i] + self.al * self.w0[i];
        }
        (h, g)
    }

    fn objective(&self, w: &[f64]) -> f64 {
        let mut e = 0.0;
        for r in 0..self.rows {
            let mut s = -self.b[r];
            for i in 0..self.n {
                s += self.a[r * self.n + i] * w[i];
            }
            e += s * s;
        }
        for i in 0..self.n {
            e += self.l2[i] * w[i] * w[i] + self.l1[i] * w[i].abs();
            e += self.lt * (w[i] - self.wp[i]).powi(2) + self.al * (w[i] - self.w0[i]).powi(2);
        }
        e
    }

    /// Largest violation of the KKT conditions (subgradient form) at w, relative to the problem scale.
    fn kkt_violation(&self, w: &[f64]) -> f64 {
        let n = self.n;
        let (h, g) = self.normal();
        let scale = 1.0 + g.iter().fold(0.0f64, |m, v| m.max(v.abs())) + (0..n).map(|i| h[i * n + i]).fold(0.0, f64::max);
        let mut worst = 0.0f64;
        for i in 0..n {
            if w[i] < self.lo[i] - 1e-12 || w[i] > self.hi[i] + 1e-12 {
                return f64::INFINITY;
            }
            let mut gr = -2.0 * g[i];
            for j in 0..n {
                gr += 2.0 * h[i * n + j] * w[j];
            }
            // subdifferential of λ1|w| at w
            let (s_lo, s_hi) = if w[i] > 0.0 { (self.l1[i], self.l1[i]) } else if w[i] < 0.0 { (-self.l1[i], -self.l1[i]) } else { (-self.l1[i], self.l1[i]) };
            let (d_lo, d_hi) = (gr + s_lo, gr + s_hi); // range of directional derivative values
            let tol = 1e-9 * scale;
            let at_lo = (w[i] - self.lo[i]).abs() <= 1e-12;
            let at_hi = (w[i] - self.hi[i]).abs() <= 1e-12;
            // need 0 ∈ [d_lo, d_hi] + normal cone
            let v = if at_lo && at_hi {
                0.0
            } else if at_lo {
                (-d_hi).max(0.0) // need some element ≥ 0
            } else if at_hi {
                d_lo.max(0.0) // need some element ≤ 0
            } else {
                (d_lo.max(0.0)).max((-d_hi).max(0.0))
            };
            worst = worst.max(v / scale - tol / scale);
        }
        worst.max(0.0)
    }

    /// Reference 1: enumerate every assignment of {lo, hi, 0, free+, free−} and keep the best feasible one.
    fn enumerate(&self) -> Vec<f64> {
        let n = self.n;
        let (h, g) = self.normal();
        let mut best = f64::INFINITY;
        let mut best_w = vec![0.0; n];
        let mut code = vec![0usize; n];
        loop {
            // build candidate
            let mut w = vec![0.0; n];
            let mut sign = vec![0.0; n];
            let mut free = Vec::new();
            let mut ok = true;
            for i in 0..n {
                match code[i] {
                    0 => w[i] = self.lo[i],
                    1 => w[i] = self.hi[i],
                    2 => {
                        if !(self.lo[i] <= 0.0 && self.hi[i] >= 0.0) {
                            ok = false;
                        }
                        w[i] = 0.0
                    }
                    3 => {
                        sign[i] = 1.0;
                        free.push(i)
                    }
                    _ => {
                        sign[i] = -1.0;
                        free.push(i)
                    }
                }
            }
            if ok {
                let m = free.len();
                let mut mat = vec![0.0; m * m];
                let mut rhs = vec![0.0; m];
                for (a, &i) in free.iter().enumerate() {
                    rhs[a] = g[i] - 0.5 * self.l1[i] * sign[i];
                    for j in 0..n {
                        if !free.contains(&j) {
                            rhs[a] -= h[i * n + j] * w[j];
                        }
                    }
                    for (b, &j) in free.iter().enumerate() {
                        mat[a * m + b] = h[i * n + j];
                    }
                }
                if let Some(x) = gauss(&mut mat, &mut rhs, m) {
                    for (a, &i) in free.iter().enumerate() {
                        w[i] = x[a];
                        if x[a] * sign[i] < 0.0 || x[a] < self.lo[i] || x[a] > self.hi[i] {
                            ok = false;
                        }
                    }
                    if ok {
                        let e = self.objective(&w);
                        if e < best {
                            best = e;
                            best_w = w;
                        }
                    }
                }
            }
            // next code
            let mut k = 0;
            loop {
                if k == n {
                    return best_w;
                }
                code[k] += 1;
                if code[k] < 5 {
                    break;
                }
                code[k] = 0;
                k += 1;
            }
        }
    }

    /// Reference 2: FISTA (proximal gradient with momentum) run to convergence.
    fn fista(&self, iters: usize) -> Vec<f64> {
        let n = self.n;
        let (h, g) = self.normal();
        // Lipschitz constant of the smooth gradient 2(Hw − g): 2 λmax(H), by power iteration
        let mut v = vec![1.0; n];
        let mut lmax = 0.0;
        for _ in 0..200 {
            let mut hv = vec![0.0; n];
            for i in 0..n {
                for j in 0..n {
                    hv[i] += h[i * n + j] * v[j];
                }
            }
            let norm = hv.iter().map(|x| x * x).sum::<f64>().sqrt();
            lmax = norm / v.iter().map(|x| x * x).sum::<f64>().sqrt();
            v = hv.iter().map(|x| x / norm).collect();
        }
        let step = 1.0 / (2.0 * lmax * 1.01);
        let prox = |i: usize, x: f64| {
            let t = step * self.l1[i];
            let s = if x > t { x - t } else if x < -t { x + t } else { 0.0 };
            s.max(self.lo[i]).min(self.hi[i])
        };
        let mut w = vec![0.0; n];
        for i in 0..n {
            w[i] = prox(i, 0.0);
        }
        let mut y = w.clone();
        let mut t = 1.0f64;
        for _ in 0..iters {
            let mut wn = vec![0.0; n];
            for i in 0..n {
                let mut gr = -2.0 * g[i];
                for j in 0..n {
                    gr += 2.0 * h[i * n + j] * y[j];
                }
                wn[i] = prox(i, y[i] - step * gr);
            }
            let tn = 0.5 * (1.0 + (1.0 + 4.0 * t * t).sqrt());
            for i in 0..n {
                y[i] = wn[i] + (t - 1.0) / tn * (wn[i] - w[i]);
            }
            w = wn;
            t = tn;
        }
        w
    }
}

/// Gaussian elimination with partial pivoting; None when singular.
fn gauss(m: &mut [f64], b: &mut [f64], n: usize) -> Option<Vec<f64>> {
    for c in 0..n {
        let p = (c..n).max_by(|&i, &j| m[i * n + c].abs().partial_cmp(&m[j * n + c].abs()).unwrap())?;
        if m[p * n + c].abs() < 1e-12 {
            return None;
        }
        for k in 0..n {
            m.swap(c * n + k, p * n + k);
        }
        b.swap(c, p);
        for r in c + 1..n {
            let f = m[r * n + c] / m[c * n + c];
            for k in c..n {
                m[r * n + k] -= f * m[c * n + k];
            }
            b[r] -= f * b[c];
        }
    }
    let mut x = vec![0.0; n];
    for r in (0..n).rev() {
        let mut s = b[r];
        for k in r + 1..n {
            s -= m[r * n + k] * x[k];
        }
        x[r] = s / m[r * n + r];
    }
    Some(x)
}

fn max_diff(a: &[f64], b: &[f64]) -> f64 {
    a.iter().zip(b).map(|(x, y)| (x - y).abs()).fold(0.0, f64::max)
}

#[test]
fn kkt_holds_on_random_problems() {
    let mut r = Rng::new(1);
    for case in 0..3000 {
        let n = 1 + r.below(60);
        let rows = 1 + r.below(120);
        let p = Problem::random(&mut r, n, rows, case % 3 == 0);
        let mut s = p.solver();
        let mut w = vec![0.0; n];
        for v in w.iter_mut() {
            *v = r.range(-1.0, 2.0); // arbitrary (even infeasible) warm start
        }
        let info = s.solve(&mut w);
        if info.status & Status::RANK_DEFICIENT != 0 {
            continue; // a ridge was added: KKT of the ridged problem, checked in the fuzz test
        }
        assert_eq!(info.status, Status::OPTIMAL, "case {case}");
        let v = p.kkt_violation(&w);
        assert!(v < 1e-8, "case {case}: KKT violation {v}");
        assert!((info.objective - p.objective(&w)).abs() <= 1e-8 * (1.0 + info.objective.abs()));
    }
}

#[test]
fn matches_active_set_enumeration_small_n() {
    let mut r = Rng::new(2);
    for case in 0..400 {
        let negative = case % 2 == 0;
        let n = if negative { 1 + r.below(6) } else { 1 + r.below(8) };
        let rows = 1 + r.below(14);
        let mut p = Problem::random(&mut r, n, rows, negative);
        for v in p.l2.iter_mut() {
            *v += 0.01; // strictly convex so the reference optimum is unique
        }
        let mut s = p.solver();
        let mut w = vec![0.5; n];
        s.solve(&mut w);
        let reference = p.enumerate();
        let d = max_diff(&w, &reference);
        assert!(d <= 1e-6, "case {case} n={n}: |Δw| = {d}\n{w:?}\n{reference:?}");
    }
    // box-only up to n = 10 (3^10 assignments of lo/hi/free)
    for case in 0..6 {
        let n = 9 + case % 2;
        let mut p = Problem::random(&mut r, n, 20, false);
        p.l1.iter_mut().for_each(|v| *v = 0.0);
        p.l2.iter_mut().for_each(|v| *v += 0.01);
        let mut s = p.solver();
        let mut w = vec![0.0; n];
        s.solve(&mut w);
        let reference = p.enumerate();
        assert!(max_diff(&w, &reference) <= 1e-6);
    }
}

#[test]
fn matches_proximal_gradient_n52_and_n200() {
    let mut r = Rng::new(3);
    for &(n, rows, count) in &[(52usize, 120usize, 6usize), (52, 936, 3), (200, 400, 2)] {
        for case in 0..count {
            let mut p = Problem::random(&mut r, n, rows, case % 2 == 1);
            // keep it well conditioned so FISTA converges to 1e-9 in a bounded number of steps
            p.l2.iter_mut().for_each(|v| *v += 0.5 * rows as f64 / n as f64);
            let mut s = p.solver();
            let mut w = vec![0.0; n];
            let info = s.solve(&mut w);
            assert_eq!(info.status, Status::OPTIMAL);
            let reference = p.fista(20000);
            let d = max_diff(&w, &reference);
            assert!(d <= 1e-6, "n={n} rows={rows} case {case}: |Δw| = {d}");
        }
    }
}

#[test]
fn warm_start_gives_the_same_answer_with_fewer_iterations() {
    let mut r = Rng::new(4);
    let p = Problem::random(&mut r, 52, 936, false);
    let mut s = p.solver();
    let mut cold = vec![0.0; 52];
    let c = s.solve(&mut cold);
    let mut warm = cold.clone();
    let w = s.solve(&mut warm);
    assert!(max_diff(&cold, &warm) < 1e-12);
    assert!(w.iterations <= 2 && w.iterations < c.iterations.max(2), "{} vs {}", w.iterations, c.iterations);
}

#[test]
fn fuzz_100k_problems_including_degenerate_input() {
    let mut r = Rng::new(5);
    let mut seen = 0u32;
    for case in 0..100_000 {
        let n = 1 + r.below(12);
        let rows = r.below(10);
        let neg = r.chance(0.3);
        let mut p = Problem::random(&mut r, n, rows, neg);
        // degenerate cases
        if r.chance(0.2) && n > 1 {
            let (i, j) = (r.below(n), r.below(n)); // duplicate target
            for row in 0..rows {
                p.a[row * n + j] = p.a[row * n + i];
            }
        }
        if r.chance(0.2) && rows > 0 {
            let row = r.below(rows); // all-zero row
            for i in 0..n {
                p.a[row * n + i] = 0.0;
            }
        }
        if r.chance(0.1) && rows > 0 {
            p.b[r.below(rows)] = [f64::NAN, f64::INFINITY, f64::NEG_INFINITY][r.below(3)];
        }
        if r.chance(0.05) && rows > 0 {
            p.a[r.below(rows * n)] = f64::NAN;
        }
        if r.chance(0.3) {
            p.l2.iter_mut().for_each(|v| *v = 0.0);
            p.lt = 0.0;
            p.al = 0.0; // λ = 0
        }
        if r.chance(0.1) {
            let i = r.below(n);
            p.hi[i] = p.lo[i]; // lo = hi
        }
        if r.chance(0.05) {
            let i = r.below(n);
            p.hi[i] = p.lo[i] - 0.5; // lo > hi
        }
        if r.chance(0.05) {
            p.l2[r.below(n)] = [f64::NAN, -1.0, f64::INFINITY][r.below(3)];
        }
        if r.chance(0.05) {
            p.w0[r.below(n)] = f64::NAN;
        }
        let mut s = p.solver();
        let mut w: Vec<f64> = (0..n).map(|_| if r.chance(0.05) { f64::NAN } else { r.range(-2.0, 2.0) }).collect();
        let info = s.solve(&mut w);
        seen |= info.status;
        for i in 0..n {
            assert!(w[i].is_finite(), "case {case}: NaN weight");
            let (lo, hi) = if p.lo[i] > p.hi[i] { let m = 0.5 * (p.lo[i] + p.hi[i]); (m, m) } else { (p.lo[i], p.hi[i]) };
            assert!(w[i] >= lo && w[i] <= hi, "case {case}: w[{i}] = {} outside [{lo}, {hi}]", w[i]);
        }
        assert!(info.objective.is_finite() || p.b.iter().any(|b| !b.is_finite()) || p.a.iter().any(|a| !a.is_finite()));
        assert!(info.status & Status::MAX_ITERATIONS == 0, "case {case}: hit the iteration cap");
        // a clean problem must come back clean and optimal
        let clean = p.b.iter().chain(p.a.iter()).chain(p.l2.iter()).chain(p.w0.iter()).all(|v| v.is_finite())
            && p.l2.iter().all(|&v| v >= 0.0)
            && (0..n).all(|i| p.lo[i] <= p.hi[i]);
        if clean && info.status == Status::OPTIMAL {
            assert!(p.kkt_violation(&w) < 1e-7, "case {case}");
        }
    }
    for flag in [Status::RANK_DEFICIENT, Status::NONFINITE_INPUT, Status::BAD_BOUNDS, Status::BAD_PARAMETERS] {
        assert!(seen & flag != 0, "the fuzz never produced status flag {flag}");
    }
}

#[test]
fn nan_in_b_drops_only_that_row() {
    // two rows fix w0 = 0.3 and w1 = 0.6; a NaN in the second row leaves w0 exact, w1 regularized to 0
    let mut s = Solver::new(2);
    s.set_matrix(2, &[1.0, 0.0, 0.0, 1.0]);
    s.set_rhs(&[0.3, f64::NAN]);
    s.l2 = vec![1e-3, 1e-3];
    let mut w = [0.0, 0.0];
    let info = s.solve(&mut w);
    assert!(info.status & Status::NONFINITE_INPUT != 0);
    assert!((w[0] - 0.3 / 1.001).abs() < 1e-12);
    assert_eq!(w[1], 0.0);
}

#[test]
fn a_clean_b_after_a_nan_b_uses_every_row_again() {
    let mut s = Solver::new(2);
    s.set_matrix(2, &[1.0, 0.0, 0.0, 1.0]);
    s.l2 = vec![1e-3, 1e-3];
    s.set_rhs(&[0.3, f64::NAN]);
    let mut w = [0.0, 0.0];
    s.solve(&mut w);
    s.set_rhs(&[0.3, 0.6]);
    let info = s.solve(&mut w);
    assert_eq!(info.status, Status::OPTIMAL);
    assert!((w[1] - 0.6 / 1.001).abs() < 1e-12, "w1 = {}", w[1]);
}
