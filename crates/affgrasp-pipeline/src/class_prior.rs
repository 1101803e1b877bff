//! The class the CO-CNN reads, as the prior of the AFF-CNN's window votes.

use affgrasp_constraints::afforded_tasks;
use affgrasp_detect::{ClassPrior, Classification, DetectError};

/// The prior the pipeline restricts the window votes by ([`affgrasp_detect::ClassPrior`]): the
/// calibrated class distribution of `classification`, each class allowing the tasks ψ(t, c)
/// defines for it (Fig. 3: a knife's parts cut or pound, a pen's poke) and "none".
pub fn class_prior(classification: &Classification) -> Result<ClassPrior, DetectError> {
    ClassPrior::new(&classification.class_probabilities, afforded_tasks)
}
