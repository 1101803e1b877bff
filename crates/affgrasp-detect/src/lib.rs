#![doc = include_str!("../README.md")]

mod calibration;
mod classify;
mod error;
mod heads;
mod scores;

pub use calibration::{ClassCalibration, OrientationCandidate};
pub use classify::{classify, classify_readings, Classification, Readings};
pub use error::DetectError;
pub use scores::{accumulate_scores, affordance_scores, window_probabilities, AffordanceScores, WindowVote, NONE_LABEL};
