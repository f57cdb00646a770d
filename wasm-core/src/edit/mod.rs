//! Editing targets (the online rig editor's operations on deltas, in the rig's own vertex order):
//! the X-symmetry map (`mirror`), splitting a target into its left and right halves or flipping it
//! to the other side (`split`), sculpting brushes (`brush`), and principal components (`pca`).

pub mod brush;
pub mod mirror;
pub mod pca;
pub mod split;
