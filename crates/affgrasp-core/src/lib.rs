//! The vocabulary that every affgrasp stage shares.
//!
//! * [`ObjectClass`]: the paper's ten object classes `C`.
//! * [`Task`]: the paper's five tasks `T`, which are also the AFF-CNN's five outputs.
//! * [`Affordance`]: a part label — a task, or [`Affordance::None`] for parts that afford none.
//!   Its numeric id (0 none, 1 cut, 2 poke, 3 pound, 4 pour, 5 support) is the `label` stored in
//!   PLY files and datasets.
//! * [`OrientationBin`]: the CO-CNN's 36 bins of 10° about +z.
//! * [`Cancel`]: the flag that stops a long call early (Ctrl-C in Python).
//!
//! # The nominal class frame
//! Metres, right-handed, z up, origin at the centre of the axis-aligned bounding box, the object
//! resting on its natural support. See [`ObjectClass`] for each class's pose, and
//! `docs/nominal-frames.md` for pictures.

mod affordance;
mod cancel;
mod class;
mod error;
mod orientation;

pub use affordance::{Affordance, Task};
pub use cancel::Cancel;
pub use class::ObjectClass;
pub use error::VocabularyError;
pub use orientation::OrientationBin;
