//! Rigging a head that has no targets (auto-rig): the template face registered onto the head by
//! non-rigid ICP (`nicp`, survey Eq 3.1), the template's targets carried over by deformation
//! transfer (`transfer`, Sumner & Popović 2004), bound onto the head's own vertices (`onto_mesh`),
//! and refined from example poses (`personalise`, Li et al. 2010, survey §3.2).
//!
//! `mesh` holds the triangle mesh type and its normals and neighbours, `closest` the closest-point
//! queries on a mesh, `sparse` the sparse Cholesky the registration and transfer solve with, `gradients` the
//! per-triangle gradient operators and Poisson integration the transfer and personalisation share.

pub mod closest;
pub mod gradients;
pub mod mesh;
pub mod nicp;
pub mod onto_mesh;
pub mod personalise;
pub mod sparse;
pub mod transfer;
