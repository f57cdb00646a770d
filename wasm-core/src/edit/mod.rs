//! Editing targets (the online rig editor's operations on deltas, in the rig's own vertex order):
//! the X-symmetry map (`mirror`), and splitting a target into its left and right halves or
//! flipping it to the other side (`split`).

pub mod mirror;
pub mod split;
