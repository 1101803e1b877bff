//! The class the CO-CNN reads, as the prior of the AFF-CNN's window votes.

use affgrasp_detect::{ClassPrior, Classification, DetectError, WINDOW_LABEL_FREQUENCIES};

/// The prior the pipeline corrects the window votes by ([`affgrasp_detect::ClassPrior`]): the
/// calibrated class distribution of `classification`, with the window label shares of the
/// generated training objects ([`WINDOW_LABEL_FREQUENCIES`]).
pub fn class_prior(classification: &Classification) -> Result<ClassPrior, DetectError> {
    ClassPrior::new(&classification.class_probabilities, &WINDOW_LABEL_FREQUENCIES)
}
