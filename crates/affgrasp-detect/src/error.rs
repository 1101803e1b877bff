use thiserror::Error;

/// Why detection could not run.
#[derive(Debug, Error)]
pub enum DetectError {
    /// The network failed (bad input grid, ...).
    #[error(transparent)]
    Cnn(#[from] affgrasp_cnn::CnnError),
    /// The model is not the network this step needs (wrong heads, labels or grid size).
    #[error("the model is not a usable {expected}: {reason}")]
    WrongModel { expected: &'static str, reason: String },
    /// The network returned a probability vector that is not finite.
    #[error("the {head} head returned a non-finite probability")]
    NonFinite { head: &'static str },
}
