//! The evaluation's per-object work cut into parts that can run anywhere (the Python package's
//! Ray tasks) and be put back together: [`evaluation_parts`] lists them, [`run_evaluation_part`]
//! computes one, [`assemble_evaluation`] merges the results in any order into the same
//! [`crate::EvalReport`] that [`crate::run_evaluation`] gives — which is itself these three steps,
//! one part per phase.

use crate::affordance::{count_affordances, DetectionCounts};
use crate::classification::{predict, Predictions};
use crate::{EvalConfig, EvalError, EvalModels, Progress};
use affgrasp_dataset::{calibration_specs, dataset_specs, DatasetPlan, SampleParams, SampleSpec, Split};
use serde::{Deserialize, Serialize};

/// One phase of the evaluation: a set of generated objects and what is measured on them.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Hash, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum EvalPhase {
    /// Affordance counts on training objects, from which the thresholds are chosen.
    Thresholds,
    /// Affordance counts on the test split, full views.
    AffordanceFull,
    /// Affordance counts on the test split, partial views.
    AffordancePartial,
    /// The full-view CO-CNN on full views of the test split.
    ClassFullOnFull,
    /// The full-view CO-CNN on partial views.
    ClassFullOnPartial,
    /// The partial-view CO-CNN on partial views.
    ClassPartialOnPartial,
    /// The shipped CO-CNN (`co_cnn.json`) on the calibration split, full and partial views:
    /// where the class temperature is fitted.
    Calibration,
    /// The shipped CO-CNN on full views of the test split (its calibration scored).
    ShippedOnFull,
    /// The shipped CO-CNN on partial views of the test split.
    ShippedOnPartial,
}

impl EvalPhase {
    /// Every phase, in the order the evaluation runs them.
    pub const ALL: [EvalPhase; 9] = [
        EvalPhase::Thresholds,
        EvalPhase::AffordanceFull,
        EvalPhase::AffordancePartial,
        EvalPhase::ClassFullOnFull,
        EvalPhase::ClassFullOnPartial,
        EvalPhase::ClassPartialOnPartial,
        EvalPhase::Calibration,
        EvalPhase::ShippedOnFull,
        EvalPhase::ShippedOnPartial,
    ];

    /// Whether the phase measures class and orientation (its parts carry predictions).
    fn classifies(self) -> bool {
        !matches!(self, EvalPhase::Thresholds | EvalPhase::AffordanceFull | EvalPhase::AffordancePartial)
    }

    /// The name progress is reported under.
    pub fn name(self) -> &'static str {
        match self {
            EvalPhase::Thresholds => "thresholds",
            EvalPhase::AffordanceFull => "affordance full",
            EvalPhase::AffordancePartial => "affordance part.",
            EvalPhase::ClassFullOnFull => "class full/full",
            EvalPhase::ClassFullOnPartial => "class full/partial",
            EvalPhase::ClassPartialOnPartial => "class partial/partial",
            EvalPhase::Calibration => "class calibration",
            EvalPhase::ShippedOnFull => "shipped class full",
            EvalPhase::ShippedOnPartial => "shipped class part.",
        }
    }

    /// The phase's objects, in order.
    pub(crate) fn specs(self, config: &EvalConfig) -> Vec<SampleSpec> {
        let plan = |objects_per_class, split, partial| dataset_specs(&DatasetPlan { objects_per_class, split, partial, epoch: 0 });
        let (n_aff, n) = (config.affordance_objects_per_class, config.objects_per_class);
        match self {
            EvalPhase::Thresholds => plan(n_aff, Split::Train, false),
            EvalPhase::AffordanceFull => plan(n_aff, Split::Test, false),
            EvalPhase::AffordancePartial => plan(n_aff, Split::Test, true),
            EvalPhase::ClassFullOnFull | EvalPhase::ShippedOnFull => plan(n, Split::Test, false),
            EvalPhase::ClassFullOnPartial | EvalPhase::ClassPartialOnPartial | EvalPhase::ShippedOnPartial => plan(n, Split::Test, true),
            EvalPhase::Calibration => {
                let n = config.calibration_objects_per_class();
                [calibration_specs(n, false), calibration_specs(n, true)].concat()
            }
        }
    }
}

/// Objects `first..end` of a phase.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Hash, Serialize, Deserialize)]
pub struct EvalPart {
    /// The phase.
    pub phase: EvalPhase,
    /// The first object (index into the phase's objects).
    pub first: usize,
    /// One past the last.
    pub end: usize,
}

/// What one part measured.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum EvalPartResult {
    /// Voxel and window counts (the affordance phases; boxed: a few kilobytes of counts).
    Counts(Box<DetectionCounts>),
    /// Class and orientation predictions, in object order (the class phases).
    Predictions(Predictions),
}

/// Every phase cut into parts of at most `part_size` objects (at least 1), in order.
pub fn evaluation_parts(config: &EvalConfig, part_size: usize) -> Vec<EvalPart> {
    let size = part_size.max(1);
    EvalPhase::ALL
        .iter()
        .flat_map(|&phase| {
            let n = phase.specs(config).len();
            (0..n).step_by(size).map(move |first| EvalPart { phase, first, end: (first + size).min(n) })
        })
        .collect()
}

/// Measures `part`'s objects (in parallel), telling `progress` of each object done.
pub fn run_evaluation_part(
    models: &EvalModels,
    config: &EvalConfig,
    part: &EvalPart,
    progress: &dyn Progress,
) -> Result<EvalPartResult, EvalError> {
    let specs = part.phase.specs(config);
    let specs = specs.get(part.first..part.end).ok_or_else(|| {
        EvalError::Settings(format!("part {}..{} of {} is outside its {} objects", part.first, part.end, part.phase.name(), specs.len()))
    })?;
    let params = SampleParams::default();
    Ok(match part.phase {
        EvalPhase::Thresholds | EvalPhase::AffordanceFull | EvalPhase::AffordancePartial => {
            EvalPartResult::Counts(Box::new(count_affordances(&models.aff, &models.class_reader(), specs, &params, progress)?))
        }
        EvalPhase::ClassFullOnFull | EvalPhase::ClassFullOnPartial => {
            EvalPartResult::Predictions(predict(&models.co_full, specs, &params, progress)?)
        }
        EvalPhase::ClassPartialOnPartial => EvalPartResult::Predictions(predict(&models.co_partial, specs, &params, progress)?),
        EvalPhase::Calibration | EvalPhase::ShippedOnFull | EvalPhase::ShippedOnPartial => {
            EvalPartResult::Predictions(predict(&models.co, specs, &params, progress)?)
        }
    })
}

/// Every phase's results merged from `parts`, given in any order: counts summed, predictions
/// concatenated in object order. Fails unless the parts cover each phase's objects exactly once
/// and each carries its phase's kind of result.
pub(crate) fn merge_parts(config: &EvalConfig, parts: &[(EvalPart, EvalPartResult)]) -> Result<MergedPhases, EvalError> {
    let mut sorted: Vec<&(EvalPart, EvalPartResult)> = parts.iter().collect();
    sorted.sort_by_key(|(part, _)| *part);
    let none = || Predictions { quarter_turns: Vec::new(), single_pass: Vec::new() };
    let mut merged = MergedPhases {
        thresholds: DetectionCounts::empty(),
        full: DetectionCounts::empty(),
        partial: DetectionCounts::empty(),
        classes: Vec::new(),
        calibration: none(),
        shipped_full: none(),
        shipped_partial: none(),
    };
    for phase in EvalPhase::ALL {
        let n = phase.specs(config).len();
        let mut next = 0;
        let mut counts: Option<DetectionCounts> = None;
        let mut predictions = none();
        for (part, result) in sorted.iter().filter(|(p, _)| p.phase == phase) {
            if part.first != next || part.end <= part.first {
                return Err(EvalError::Settings(format!(
                    "the parts of {} do not cover its objects once each (at object {next})",
                    phase.name()
                )));
            }
            next = part.end;
            match result {
                EvalPartResult::Counts(c) if !phase.classifies() => {
                    counts = Some(match counts {
                        Some(total) => total.merged(c),
                        None => (**c).clone(),
                    })
                }
                EvalPartResult::Predictions(p) if phase.classifies() => {
                    predictions.quarter_turns.extend_from_slice(&p.quarter_turns);
                    predictions.single_pass.extend_from_slice(&p.single_pass);
                }
                _ => return Err(EvalError::Settings(format!("a part of {} carries the wrong kind of result", phase.name()))),
            }
        }
        if next != n {
            return Err(EvalError::Settings(format!("the parts of {} cover {next} of its {n} objects", phase.name())));
        }
        let counts = counts.unwrap_or_else(DetectionCounts::empty);
        match phase {
            EvalPhase::Thresholds => merged.thresholds = counts,
            EvalPhase::AffordanceFull => merged.full = counts,
            EvalPhase::AffordancePartial => merged.partial = counts,
            EvalPhase::ClassFullOnFull | EvalPhase::ClassFullOnPartial | EvalPhase::ClassPartialOnPartial => {
                merged.classes.push(predictions)
            }
            EvalPhase::Calibration => merged.calibration = predictions,
            EvalPhase::ShippedOnFull => merged.shipped_full = predictions,
            EvalPhase::ShippedOnPartial => merged.shipped_partial = predictions,
        }
    }
    Ok(merged)
}

/// The phases' merged results.
#[derive(Debug)]
pub(crate) struct MergedPhases {
    pub thresholds: DetectionCounts,
    pub full: DetectionCounts,
    pub partial: DetectionCounts,
    /// The three class phases of Figs. 17–18 in [`EvalPhase::ALL`] order.
    pub classes: Vec<Predictions>,
    /// The shipped CO-CNN on the calibration split.
    pub calibration: Predictions,
    /// The shipped CO-CNN on full views of the test split.
    pub shipped_full: Predictions,
    /// The same on partial views.
    pub shipped_partial: Predictions,
}
