//! Native solver benchmark: a tracking-sized problem (936 rows = 468 landmarks × 2, 52 targets),
//! warm-started frame after frame, against nalgebra's dense unconstrained solve + clamping.
//! Prints `BENCH <id> <value> <unit>` lines (medians over batches).

use blendface_core::rig::Rig;
use blendface_core::solve::drag::{DragOptions, DragSolver, Pin};
use blendface_core::solve::Solver;
use nalgebra::{DMatrix, DVector};
use std::time::Instant;

struct Lcg(u64);
impl Lcg {
    fn f(&mut self) -> f64 {
        self.0 = self.0.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
        (self.0 >> 11) as f64 / (1u64 << 53) as f64
    }
}

fn median(mut v: Vec<f64>) -> f64 {
    v.sort_by(|a, b| a.partial_cmp(b).unwrap());
    v[v.len() / 2]
}

fn main() {
    let (rows, n) = (936usize, 52usize);
    let mut r = Lcg(7);
    // a landmark-like basis: each target moves a local patch of rows
    let mut a = vec![0.0f64; rows * n];
    for k in 0..n {
        let c = (r.f() * rows as f64) as usize;
        for i in 0..rows {
            let d = (i as f64 - c as f64).abs();
            if d < 120.0 {
                a[i * n + k] = (1.0 - d / 120.0) * (r.f() - 0.3);
            }
        }
    }
    let frames = 400;
    // smooth weight trajectories in [-0.1, 1.1] (some land on the bounds) + noise
    let truth: Vec<Vec<f64>> = (0..frames)
        .map(|f| (0..n).map(|k| 0.5 + 0.6 * ((f as f64) * 0.05 + k as f64).sin()).collect())
        .collect();
    let bs: Vec<Vec<f64>> = truth
        .iter()
        .map(|w| (0..rows).map(|i| (0..n).map(|k| a[i * n + k] * w[k]).sum::<f64>() + 0.01 * (r.f() - 0.5)).collect())
        .collect();
    let lambda = 1e-3;

    // ours
    let mut s = Solver::new(n);
    s.set_matrix(rows, &a);
    s.l2 = vec![lambda; n];
    s.temporal = 1e-3;
    let mut w = vec![0.0; n];
    let mut times = vec![];
    let mut iters = vec![];
    for rep in 0..5 {
        for (f, b) in bs.iter().enumerate() {
            let t = Instant::now();
            s.w_prev.copy_from_slice(&w);
            s.set_rhs(b);
            let info = s.solve(&mut w);
            let dt = t.elapsed().as_secs_f64() * 1e3;
            if rep > 0 {
                times.push(dt);
                iters.push(info.iterations as f64);
            }
            let _ = f;
        }
    }
    let ours = median(times);

    // baseline: nalgebra dense normal equations + Cholesky + clamp, per frame
    let am = DMatrix::from_row_slice(rows, n, &a);
    let mut times = vec![];
    let mut sink = 0.0;
    for rep in 0..5 {
        for b in &bs {
            let t = Instant::now();
            let bv = DVector::from_column_slice(b);
            let mut h = am.tr_mul(&am);
            for k in 0..n {
                h[(k, k)] += lambda + 1e-3;
            }
            let g = am.tr_mul(&bv);
            let x = h.cholesky().map(|c| c.solve(&g)).unwrap_or(g);
            let x = x.map(|v| v.clamp(0.0, 1.0));
            sink += x[0];
            if rep > 0 {
                times.push(t.elapsed().as_secs_f64() * 1e3);
            }
        }
    }
    let dense = median(times);

    // baseline with the factor cached (the cheapest possible unconstrained solve + clamp)
    let mut h = am.tr_mul(&am);
    for k in 0..n {
        h[(k, k)] += lambda + 1e-3;
    }
    let chol = h.cholesky().unwrap();
    let mut times = vec![];
    for rep in 0..5 {
        for b in &bs {
            let t = Instant::now();
            let bv = DVector::from_column_slice(b);
            let g = am.tr_mul(&bv);
            let x = chol.solve(&g).map(|v| v.clamp(0.0, 1.0));
            sink += x[0];
            if rep > 0 {
                times.push(t.elapsed().as_secs_f64() * 1e3);
            }
        }
    }
    let cached = median(times);
    assert!(sink.is_finite());

    drag_bench(&mut r);
    println!("BENCH solve.track936_native_ms {ours:.4} ms (synthetic 936 × 52, no L1)");
    println!("BENCH solve.track936_native_iterations {:.1} iterations", median(iters));
    println!("BENCH solve.dense_clamp_native_ms {dense:.4} ms");
    println!("BENCH solve.dense_clamp_cached_native_ms {cached:.4} ms");
    // the fair baseline keeps its normal matrix across frames, as ours does
    println!("BENCH solve.speedup_vs_dense_clamp {:.2} x (vs nalgebra's normal-equation solve + clamping with AᵀA cached, as ours caches it)", cached / ours);
    println!("BENCH solve.speedup_vs_dense_clamp_rebuilt {:.2} x (extra: that baseline rebuilding AᵀA every frame)", dense / ours);
}

/// Drag solves on a face-sized synthetic rig (3000 vertices, 52 targets, 4 of them with 4 shapes).
fn drag_bench(r: &mut Lcg) {
    let nv = 3000;
    let mut rig = Rig::new((0..nv * 3).map(|_| r.f() as f32).collect()).unwrap();
    for k in 0..52 {
        let idx: Vec<u32> = (0..nv as u32).filter(|_| r.f() < 0.15).collect();
        let knots: &[f32] = if k % 13 == 0 { &[0.25, 0.5, 0.75, 1.0] } else { &[1.0] };
        let shapes = knots.iter().map(|&kn| (kn, idx.clone(), idx.iter().flat_map(|_| [0.0f32; 3]).map(|_| (r.f() - 0.5) as f32 * kn).collect())).collect();
        rig.add_target(&format!("t{k}"), 0.0, 1.0, shapes).unwrap();
    }
    for count in [1usize, 4, 16] {
        let mut d = DragSolver::new(&rig);
        let verts: Vec<u32> = (0..count).map(|_| (r.f() * (nv - 3) as f64) as u32).collect();
        let w0 = vec![0.0f32; 52];
        let mut w = w0.clone();
        let mut times = vec![];
        for f in 0..300 {
            let s = 0.05 * ((f as f32) * 0.1).sin();
            let pins: Vec<Pin> = verts
                .iter()
                .enumerate()
                .map(|(k, &v)| {
                    let p = [rig.neutral[v as usize * 3], rig.neutral[v as usize * 3 + 1], rig.neutral[v as usize * 3 + 2]];
                    if k == 0 {
                        Pin { vertices: [v, v + 1, v + 2], bary: [1.0, 0.0, 0.0], target: [p[0] + s, p[1] + s, p[2]], plane: Some(([1.0, 0.0, 0.0], [0.0, 1.0, 0.0])) }
                    } else {
                        Pin { vertices: [v, v + 1, v + 2], bary: [1.0, 0.0, 0.0], target: p, plane: None }
                    }
                })
                .collect();
            let t = Instant::now();
            d.solve(&rig, &pins, &w0, &mut w, &DragOptions::default());
            if f >= 20 {
                times.push(t.elapsed().as_secs_f64() * 1e3);
            }
        }
        println!("BENCH solve.drag_{count}pin_native_ms {:.4} ms", median(times));
    }
}
