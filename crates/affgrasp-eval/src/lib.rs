//! The paper's evaluation, on held-out generated objects (the 30 % test split) and on real meshes.
//!
//! * [`affordance`]: per-voxel F1 per task and overall, and the ROC over ε (Figs. 12, 16).
//! * [`classification`]: precision, recall, F1, accuracy and confusion of class and orientation
//!   (Figs. 17, 18), orientation scored only on classes that have one.
//! * [`real_meshes`]: the same on the meshes of `../shared/meshes/`.
//! * [`windows`]: the AFF-CNN on each sliding window against its true label, and the F1 ceiling
//!   of a perfect window classifier.
//! * [`metrics`]: the counting behind them.

pub mod affordance;
pub mod classification;
mod error;
pub mod metrics;
pub mod plots;
pub mod real_meshes;
pub mod windows;

pub use error::EvalError;
