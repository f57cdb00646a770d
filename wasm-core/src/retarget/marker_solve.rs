//! Solving a rig's weights at the markers, frame by frame (survey Eq 4.2/4.3): each marker is a
//! point on the rig's surface (3 vertices and barycentric weights) that should sit where the
//! marker is; the weights minimise the misfit plus λ₂‖w‖² + λ₁|w| + λₜ‖w − w_prev‖², bounded, by
//! the direct-manipulation problem builder on the shared solver (Gauss–Newton through in-betweens
//! and combination targets). A marker missing in a frame is left out of that frame's rows.

use crate::rig::Rig;
use crate::skin::Skin;
use crate::solve::drag::{DragOptions, DragSolver, Pin};

/// The terms of the marker solve, in units of the rig's size (as the drag's), with defaults.
#[derive(Clone, Copy, Debug)]
pub struct MarkerOptions {
    /// λₜ: pull towards the previous frame's weights (default 1e-4).
    pub temporal: f64,
    /// λ₂: pull towards zero (default 1e-5).
    pub l2: f64,
    /// λ₁: sparsity (default 0).
    pub l1: f64,
}

impl Default for MarkerOptions {
    fn default() -> Self {
        MarkerOptions { temporal: 1e-4, l2: 1e-5, l1: 0.0 }
    }
}

/// Solves frames of marker targets for one rig; holds the scratch, so a frame allocates nothing
/// once the largest marker set was seen.
pub struct MarkerSolver {
    drag: DragSolver,
    pins: Vec<Pin>,
    prev: Vec<f32>,
}

impl MarkerSolver {
    pub fn new(rig: &Rig) -> MarkerSolver {
        MarkerSolver { drag: DragSolver::new(rig), pins: Vec::new(), prev: vec![0.0; rig.targets.len()] }
    }

    /// Which targets the solve may move (one flag per target).
    pub fn set_free(&mut self, free: &[bool]) {
        self.drag.set_free(free);
    }

    /// Starts a take: the previous frame's weights become `w0` (e.g. the neutral's, zeros).
    pub fn reset(&mut self, w0: &[f32]) {
        self.prev.clear();
        self.prev.extend_from_slice(w0);
    }

    /// Solves one frame: `surface` gives each marker's 3 vertices and barycentric weights,
    /// `targets` its position in rig space (3 per marker), `valid` whether it is seen. `w` is the
    /// warm start in and the frame's weights out. Returns the solver status bits.
    #[allow(clippy::too_many_arguments)]
    pub fn solve_frame(&mut self, rig: &Rig, skin: Option<(&Skin, u64)>, vertices: &[[u32; 3]], bary: &[[f32; 3]], targets: &[f32], valid: &[u8], w: &mut [f32], opt: &MarkerOptions) -> u32 {
        self.pins.clear();
        for m in 0..vertices.len() {
            if valid[m] == 0 {
                continue;
            }
            self.pins.push(Pin { vertices: vertices[m], bary: bary[m], target: [targets[m * 3], targets[m * 3 + 1], targets[m * 3 + 2]], plane: None });
        }
        if self.pins.is_empty() {
            w.copy_from_slice(&self.prev);
            return 0;
        }
        let o = DragOptions { anchor: opt.temporal, l2: opt.l2, l1: opt.l1, steps: 3 };
        let info = self.drag.solve_skinned(rig, skin, &self.pins, &self.prev, w, &o);
        self.prev.copy_from_slice(w);
        info.status
    }
}
