#![doc = include_str!("../README.md")]

mod calibration;
mod class_prior;
mod classify;
mod error;
mod heads;
mod scores;

pub use calibration::{ClassCalibration, OrientationCandidate};
pub use class_prior::{accumulate_scores_given_class, ClassPrior, WINDOW_LABEL_FREQUENCIES, WINDOW_LABEL_INSTANCES};
pub use classify::{classify, classify_readings, Classification, Readings};
pub use error::DetectError;
pub use scores::{accumulate_scores, affordance_scores, window_probabilities, AffordanceScores, WindowVote, NONE_LABEL};
