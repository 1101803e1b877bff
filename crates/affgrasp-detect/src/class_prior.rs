//! The CO-CNN's class read into the AFF-CNN's window votes.
//!
//! A window sees a few centimetres of surface, and there a thin flat bar is a table knife's
//! blade (cut) as much as a spoon's handle (poke) or a pen seen from above. The CO-CNN reads the
//! whole object and is far surer of its class than a window is of its part. Given that the
//! object is of class `c`, a window can only show a part that `c`'s objects have, or a part that
//! affords nothing, so each window's distribution is restricted to those outputs and
//! renormalised; with the class uncertain, the restricted distributions are mixed by the class
//! probabilities:
//!
//! `q(o | Ṽ) = Σ_c p(c | V) · p(o | Ṽ) [o ∈ A(c) ∪ {none}] / Σ_{o' ∈ A(c) ∪ {none}} p(o' | Ṽ)`
//!
//! Eq. 3–4 then vote with `q` instead of `p`. A class read with certainty removes the outputs it
//! cannot have; a class split between a knife and a pen keeps both readings in proportion.

use crate::{accumulate_scores, AffordanceScores, DetectError, WindowVote};
use affgrasp_core::{ObjectClass, Task};

/// Output index of the AFF-CNN's "none" (after the five tasks).
const NONE_OUTPUT: usize = 5;

/// How far a class distribution's sum may be from 1 (they are float32 softmax outputs).
const SUM_TOLERANCE: f32 = 1e-3;

/// The class distribution of one object and, per class, which AFF-CNN outputs its parts carry.
#[derive(Debug, Clone, PartialEq)]
pub struct ClassPrior {
    /// `(p(c), outputs c may show)` for every class with `p(c) > 0`.
    classes: Vec<(f32, [bool; 6])>,
}

impl ClassPrior {
    /// The prior of an object whose class distribution is `class_probabilities` (in
    /// [`ObjectClass::ALL`] order, summing to 1), where class `c`'s parts afford `tasks_of(c)`.
    /// "none" is allowed for every class.
    pub fn new(class_probabilities: &[f32], tasks_of: impl Fn(ObjectClass) -> Vec<Task>) -> Result<Self, DetectError> {
        if class_probabilities.len() != ObjectClass::ALL.len() {
            return Err(DetectError::ClassPrior(format!(
                "expected {} class probabilities, got {}",
                ObjectClass::ALL.len(),
                class_probabilities.len()
            )));
        }
        if let Some(p) = class_probabilities.iter().find(|p| !p.is_finite() || **p < 0.0) {
            return Err(DetectError::ClassPrior(format!("a class probability must be finite and non-negative, got {p}")));
        }
        let sum: f32 = class_probabilities.iter().sum();
        if (sum - 1.0).abs() > SUM_TOLERANCE {
            return Err(DetectError::ClassPrior(format!("the class probabilities must sum to 1, got {sum}")));
        }
        let classes = ObjectClass::ALL
            .into_iter()
            .zip(class_probabilities)
            .filter(|(_, &p)| p > 0.0)
            .map(|(class, &p)| {
                let mut outputs = [false; 6];
                outputs[NONE_OUTPUT] = true;
                for task in tasks_of(class) {
                    outputs[task.index()] = true;
                }
                (p, outputs)
            })
            .collect();
        Ok(ClassPrior { classes })
    }

    /// `q(· | Ṽ)` of one window's `p(· | Ṽ)` (module docs). A class none of whose outputs got
    /// any probability adds nothing.
    pub fn restrict(&self, probabilities: &[f32; 6]) -> [f32; 6] {
        let mut q = [0f32; 6];
        for (weight, outputs) in &self.classes {
            let kept: f32 = (0..6).filter(|&o| outputs[o]).map(|o| probabilities[o]).sum();
            if kept <= 0.0 {
                continue;
            }
            for o in (0..6).filter(|&o| outputs[o]) {
                q[o] += weight * probabilities[o] / kept;
            }
        }
        q
    }
}

/// Eq. 3–4 ([`accumulate_scores`]) with every window's distribution restricted by `prior`
/// ([`ClassPrior::restrict`]).
pub fn accumulate_scores_given_class(votes: &[WindowVote], prior: &ClassPrior) -> AffordanceScores {
    let restricted: Vec<WindowVote> =
        votes.iter().map(|v| WindowVote { window: v.window, probabilities: prior.restrict(&v.probabilities) }).collect();
    accumulate_scores(&restricted)
}
