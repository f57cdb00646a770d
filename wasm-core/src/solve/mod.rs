//! The one solver every feature shares: bounded, regularized linear least squares.
//!
//! minimise  ‖A w − b‖² + Σ_k λ2_k w_k² + Σ_k λ1_k |w_k| + λt ‖w − w_prev‖² + α ‖w − w0‖²
//! subject to lo_k ≤ w_k ≤ hi_k
//!
//! (survey Eq 4.1, and Eq 4.3 with the L2 / L1 / temporal terms of §4.3.1). Solved exactly by a
//! primal active-set method on the normal equations ([`active_set`]); problem builders for direct
//! manipulation live in [`drag`].

pub mod active_set;
pub mod cholesky;
pub mod drag;
pub mod landmarks;

pub use active_set::{SolveInfo, Solver, Status};
