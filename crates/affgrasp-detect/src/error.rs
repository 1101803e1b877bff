use thiserror::Error;

/// Why detection could not run.
#[derive(Debug, Error)]
pub enum DetectError {
    /// The network failed (bad input grid, ...).
    #[error(transparent)]
    Cnn(#[from] affgrasp_cnn::CnnError),
    /// The model is not the network this step needs (wrong heads, labels or grid size).
    #[error("the model is not a usable {expected}: {reason}")]
    WrongModel {
        /// The network that was needed (`"a CO-CNN"`, `"an AFF-CNN"`).
        expected: &'static str,
        /// What about the model does not fit.
        reason: String,
    },
    /// A class calibration outside its range.
    #[error("{0}")]
    Calibration(String),
    /// A class distribution that cannot weigh the window votes (wrong length, negative or
    /// non-finite entries, a sum other than 1).
    #[error("invalid class prior: {0}")]
    ClassPrior(String),
    /// The network returned a probability vector that is not finite.
    #[error("the {head} head returned a non-finite probability")]
    NonFinite {
        /// The head's name (`"affordance"`, `"class"` or `"orientation"`).
        head: &'static str,
    },
}
