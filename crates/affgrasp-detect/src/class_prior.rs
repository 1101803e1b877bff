//! The CO-CNN's class read into the AFF-CNN's window votes.
//!
//! A window sees a few centimetres of surface, and there a thin flat bar is a table knife's
//! blade (cut) as much as a spoon's handle (poke) or a pen seen from above. The CO-CNN reads the
//! whole object and is far surer of its class than a window is of its part. The AFF-CNN's
//! `p(o | Ṽ)` was trained on windows of every class, whose labels occur with the shares `π(o)`;
//! among the windows of class `c` they occur with the shares `π_c(o)`. Given the class, Bayes' rule
//! turns the network's output into `p(o | Ṽ, c) ∝ p(o | Ṽ) · π_c(o) / π(o)` (the prior-shift
//! correction of Saerens, Latinne and Decaestecker, Neural Computation 14(1), 2002): an output the
//! class never shows (a knife's poke) drops out, and of the rest those the class shows more often
//! than the training mixture gain. With the class uncertain, the corrected distributions are mixed
//! by the class probabilities:
//!
//! `q(o | Ṽ) = Σ_c p(c | V) · p(o | Ṽ, c)`
//!
//! Eq. 3–4 then vote with `q` instead of `p`. `π_c` is [`WINDOW_LABEL_FREQUENCIES`], measured on
//! the generated training objects; `π` is its mean over the classes, which the training data
//! balances.

use crate::{accumulate_scores, AffordanceScores, DetectError, WindowVote};
use affgrasp_core::ObjectClass;

/// How far a distribution's sum may be from 1 (float32 softmax outputs, rounded shares).
const SUM_TOLERANCE: f32 = 1e-3;

/// Training instances per class behind [`WINDOW_LABEL_FREQUENCIES`].
pub const WINDOW_LABEL_INSTANCES: u64 = 20;

/// Per class (in [`ObjectClass::ALL`] order), the share of its training windows labelled with
/// each AFF-CNN output (cut, poke, pound, pour, support, none): every non-empty sliding window of
/// instances `0..WINDOW_LABEL_INSTANCES` of the training split, seen fully and in one partial view,
/// labelled by the majority affordance of its voxels. Measured by
/// `cargo run --release -p affgrasp-dataset --example window_label_frequencies`; a test of
/// `affgrasp-dataset` measures it again and fails when the generator has changed it.
#[rustfmt::skip]
pub const WINDOW_LABEL_FREQUENCIES: [[f32; 6]; 10] = [
    // cut, poke, pound, pour, support, none
    [0.0000, 0.0000, 0.0000, 1.0000, 0.0000, 0.0000], // bottle
    [0.0000, 0.0000, 0.0000, 1.0000, 0.0000, 0.0000], // can
    [0.0000, 0.0000, 0.4327, 0.0000, 0.0000, 0.5673], // hammer
    [0.6427, 0.0000, 0.3573, 0.0000, 0.0000, 0.0000], // knife
    [0.0000, 0.0000, 0.0000, 0.9141, 0.0000, 0.0859], // mug
    [0.0000, 0.0000, 0.0000, 0.0000, 0.8024, 0.1976], // pan
    [0.0000, 1.0000, 0.0000, 0.0000, 0.0000, 0.0000], // pen
    [0.0000, 0.3254, 0.6746, 0.0000, 0.0000, 0.0000], // screwdriver
    [0.0000, 0.5436, 0.0000, 0.0000, 0.4564, 0.0000], // spoon
    [0.0000, 0.0000, 0.0000, 0.7357, 0.0000, 0.2643], // wine glass
];

/// The class distribution of one object and, per class, the factor `π_c(o) / π(o)` of each output.
#[derive(Debug, Clone, PartialEq)]
pub struct ClassPrior {
    /// `(p(c), π_c(·) / π(·))` for every class with `p(c) > 0`.
    classes: Vec<(f32, [f32; 6])>,
}

impl ClassPrior {
    /// The prior of an object whose class distribution is `class_probabilities` (in
    /// [`ObjectClass::ALL`] order, summing to 1), with the windows of class `c` labelled with the
    /// shares `label_frequencies[c]` (each row summing to 1; see [`WINDOW_LABEL_FREQUENCIES`]).
    pub fn new(class_probabilities: &[f32], label_frequencies: &[[f32; 6]; 10]) -> Result<Self, DetectError> {
        check_distribution("class probabilities", class_probabilities, ObjectClass::ALL.len())?;
        for (class, row) in ObjectClass::ALL.iter().zip(label_frequencies) {
            check_distribution(&format!("window label shares of {class}"), row, 6)?;
        }
        let mean: [f32; 6] = std::array::from_fn(|o| label_frequencies.iter().map(|row| row[o]).sum::<f32>() / 10.0);
        let classes = class_probabilities
            .iter()
            .zip(label_frequencies)
            .filter(|(&p, _)| p > 0.0)
            .map(|(&p, row)| (p, std::array::from_fn(|o| if mean[o] > 0.0 { row[o] / mean[o] } else { 0.0 })))
            .collect();
        Ok(ClassPrior { classes })
    }

    /// `q(· | Ṽ)` of one window's `p(· | Ṽ)` (module docs). A class that gives every output the
    /// window has probability for a factor 0 adds nothing.
    pub fn correct(&self, probabilities: &[f32; 6]) -> [f32; 6] {
        let mut q = [0f32; 6];
        for (weight, factors) in &self.classes {
            let shifted: [f32; 6] = std::array::from_fn(|o| probabilities[o] * factors[o]);
            let total: f32 = shifted.iter().sum();
            if total <= 0.0 {
                continue;
            }
            for (q, s) in q.iter_mut().zip(shifted) {
                *q += weight * s / total;
            }
        }
        q
    }
}

/// `values` has `len` finite, non-negative entries summing to 1.
fn check_distribution(what: &str, values: &[f32], len: usize) -> Result<(), DetectError> {
    if values.len() != len {
        return Err(DetectError::ClassPrior(format!("expected {len} {what}, got {}", values.len())));
    }
    if let Some(p) = values.iter().find(|p| !p.is_finite() || **p < 0.0) {
        return Err(DetectError::ClassPrior(format!("the {what} must be finite and non-negative, got {p}")));
    }
    let sum: f32 = values.iter().sum();
    if (sum - 1.0).abs() > SUM_TOLERANCE {
        return Err(DetectError::ClassPrior(format!("the {what} must sum to 1, got {sum}")));
    }
    Ok(())
}

/// Eq. 3–4 ([`accumulate_scores`]) with every window's distribution corrected by `prior`
/// ([`ClassPrior::correct`]).
pub fn accumulate_scores_given_class(votes: &[WindowVote], prior: &ClassPrior) -> AffordanceScores {
    let corrected: Vec<WindowVote> =
        votes.iter().map(|v| WindowVote { window: v.window, probabilities: prior.correct(&v.probabilities) }).collect();
    accumulate_scores(&corrected)
}
