//! affgrasp's own plain-data messages (`affgrasp.Classification`, `affgrasp.PlannerProgress`).

use crate::time::Stamp;
use crate::wire::finite;
use crate::LogError;
use affgrasp_core::{ObjectClass, OrientationBin};
use serde::Serialize;

/// CO-CNN output: the object class, the score of every class, and the z-orientation bin.
#[derive(Debug, Clone, PartialEq)]
pub struct Classification {
    /// The class the CO-CNN chose.
    pub class: ObjectClass,
    /// One score per class in [`ObjectClass::ALL`] order.
    pub class_scores: Vec<f64>,
    /// The orientation bin the CO-CNN chose (rotation about +z from the nominal class frame).
    pub orientation: OrientationBin,
}

/// The planner's state after one iteration.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PlannerProgress {
    /// Index of the iteration just finished.
    pub iteration: u64,
    /// Best O(γ) found so far.
    pub best_objective: f64,
    /// Ferrari–Canny ε of that grasp.
    pub best_quality: f64,
    /// Candidate grasps evaluated so far.
    pub evaluations: u64,
}

#[derive(Serialize)]
pub(crate) struct ClassificationMsg {
    timestamp: Stamp,
    class: &'static str,
    class_scores: Vec<f64>,
    orientation_bin: usize,
    orientation_deg: f64,
}

impl ClassificationMsg {
    pub(crate) fn new(t_ns: u64, c: &Classification) -> Result<Self, LogError> {
        if c.class_scores.len() != ObjectClass::ALL.len() {
            return Err(LogError::FieldLength {
                field: "class_scores".into(),
                expected: ObjectClass::ALL.len(),
                actual: c.class_scores.len(),
            });
        }
        let class_scores = c
            .class_scores
            .iter()
            .zip(ObjectClass::ALL)
            .map(|(s, class)| finite(&format!("score of class {}", class.name()), *s))
            .collect::<Result<_, _>>()?;
        Ok(Self {
            timestamp: Stamp::from_nanos(t_ns),
            class: c.class.name(),
            class_scores,
            orientation_bin: c.orientation.index(),
            orientation_deg: c.orientation.index() as f64 * OrientationBin::DEGREES_PER_BIN,
        })
    }
}

#[derive(Serialize)]
pub(crate) struct PlannerProgressMsg {
    timestamp: Stamp,
    iteration: u64,
    best_objective: f64,
    best_quality: f64,
    evaluations: u64,
}

impl PlannerProgressMsg {
    pub(crate) fn new(t_ns: u64, p: &PlannerProgress) -> Result<Self, LogError> {
        Ok(Self {
            timestamp: Stamp::from_nanos(t_ns),
            iteration: p.iteration,
            best_objective: finite("planner best objective", p.best_objective)?,
            best_quality: finite("planner best quality", p.best_quality)?,
            evaluations: p.evaluations,
        })
    }
}
