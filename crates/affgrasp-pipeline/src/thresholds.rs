//! One affordance threshold ε per task.

use crate::PipelineError;
use affgrasp_core::Task;
use serde::{Deserialize, Serialize};
use std::collections::BTreeMap;

/// ε of Algorithm 1, line 10, one per task: a point affords `t` when `score(p, t) > ε_t`.
/// Every ε lies in [0, 1) (scores are shares of a voxel's votes, so ε = 1 would find nothing).
///
/// In JSON a map from every task's name to its ε, e.g.
/// `{"cut": 0.5, "poke": 0.2, "pound": 0.5, "pour": 0.8, "support": 0.8}`; a missing or an
/// unknown task is an error.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(try_from = "BTreeMap<String, f32>", into = "BTreeMap<String, f32>")]
pub struct TaskThresholds([f32; 5]);

impl TaskThresholds {
    /// One ε per task, in [`Task::ALL`] order.
    pub fn new(per_task: [f32; 5]) -> Result<Self, PipelineError> {
        for task in Task::ALL {
            check(per_task[task.index()]).map_err(|reason| bad(format!("{}: {reason}", task.name())))?;
        }
        Ok(TaskThresholds(per_task))
    }

    /// The same ε for every task.
    pub fn uniform(epsilon: f32) -> Result<Self, PipelineError> {
        check(epsilon).map_err(bad)?;
        Ok(TaskThresholds([epsilon; 5]))
    }

    /// ε of `task`.
    pub fn get(&self, task: Task) -> f32 {
        self.0[task.index()]
    }
}

/// Why `epsilon` cannot be a threshold, if it cannot.
fn check(epsilon: f32) -> Result<(), String> {
    if epsilon.is_finite() && (0.0..1.0).contains(&epsilon) {
        Ok(())
    } else {
        Err(format!("must lie in [0, 1), got {epsilon}"))
    }
}

fn bad(reason: String) -> PipelineError {
    PipelineError::InvalidInput { name: "affordance threshold", reason }
}

impl TryFrom<BTreeMap<String, f32>> for TaskThresholds {
    type Error = PipelineError;

    fn try_from(map: BTreeMap<String, f32>) -> Result<Self, Self::Error> {
        if let Some(unknown) = map.keys().find(|k| k.parse::<Task>().is_err()) {
            return Err(bad(format!("unknown task `{unknown}` (expected cut, poke, pound, pour and support)")));
        }
        let mut per_task = [0.0; 5];
        for task in Task::ALL {
            per_task[task.index()] = *map.get(task.name()).ok_or_else(|| bad(format!("no threshold for task {}", task.name())))?;
        }
        Self::new(per_task)
    }
}

impl From<TaskThresholds> for BTreeMap<String, f32> {
    fn from(t: TaskThresholds) -> Self {
        Task::ALL.iter().map(|task| (task.name().to_string(), t.get(*task))).collect()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn reads_and_writes_a_map_of_every_task() {
        let t: TaskThresholds = serde_json::from_str(r#"{"support": 0.8, "cut": 0.5, "poke": 0.2, "pound": 0.5, "pour": 0.8}"#).unwrap();
        assert_eq!(Task::ALL.map(|task| t.get(task)), [0.5, 0.2, 0.5, 0.8, 0.8]);
        assert_eq!(serde_json::to_string(&t).unwrap(), r#"{"cut":0.5,"poke":0.2,"pound":0.5,"pour":0.8,"support":0.8}"#);
    }

    #[test]
    fn a_missing_an_unknown_or_an_out_of_range_task_is_an_error_naming_it() {
        let err = |json: &str| serde_json::from_str::<TaskThresholds>(json).unwrap_err().to_string();
        assert!(err(r#"{"cut": 0.5, "poke": 0.2, "pound": 0.5, "pour": 0.8}"#).contains("no threshold for task support"));
        assert!(err(r#"{"cut": 0.5, "poke": 0.2, "pound": 0.5, "pour": 0.8, "support": 0.8, "stir": 0.1}"#).contains("unknown task `stir`"));
        assert!(err(r#"{"cut": 1.0, "poke": 0.2, "pound": 0.5, "pour": 0.8, "support": 0.8}"#).contains("cut: must lie in [0, 1), got 1"));
        assert!(err(r#"0.7"#).contains("expected a map"));
        assert_eq!(TaskThresholds::uniform(f32::NAN).unwrap_err().to_string(), "invalid affordance threshold: must lie in [0, 1), got NaN");
        assert!(TaskThresholds::new([0.5, 0.2, -0.1, 0.8, 0.8]).unwrap_err().to_string().contains("pound"));
    }
}
