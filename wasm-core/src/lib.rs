//! Blendface core: the math behind the studio, as plain Rust modules.
//!
//! - [`rig`]: neutral mesh plus sparse delta targets with in-betweens and ranges (survey Eq 2.3).
//! - [`eval`]: f = R(b0 + Σ d_k(w_k)) + t into caller-owned memory (Eq 2.4).
//! - [`solve`]: the one bounded, regularized least-squares solver (Eq 4.1/4.3 with §4.3.1 terms)
//!   and the problem builders on top of it (direct manipulation).
//! - [`pose`]: rigid fits (weighted Procrustes).
//! - [`retarget`]: marker mocap onto a rig: stabilising the head, solving the weights at the markers.
//! - [`skin`]: linear blend skinning after the morph (skinned and posed meshes, as three.js draws them).
//! - [`rigging`]: auto-rigging a head without targets: NICP registration, deformation transfer,
//!   binding onto the head's vertices, example-based personalisation.
//! - [`edit`]: editing targets: sculpting brushes, the X-symmetry map, left/right splits, flips to
//!   the other side, principal components.
//!
//! `bindings` is the only file that knows about wasm-bindgen.

pub mod edit;
pub mod eval;
pub mod pose;
pub mod retarget;
pub mod rigging;
pub mod rig;
pub mod skin;
pub mod solve;

#[cfg(target_arch = "wasm32")]
mod bindings;
