//! The job: which tasks and seeds each object is grasped for, read from the command line's
//! `--tasks` and `--seeds`.

use crate::{BatchError, BatchInput, RowKey};
use affgrasp_core::{ObjectClass, Task};
use affgrasp_eval::Progress;
use affgrasp_pipeline::{Observation, Pipeline, View};
use rayon::prelude::*;
use std::path::{Path, PathBuf};
use std::str::FromStr;

/// Which tasks every object is grasped for.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum TaskSelection {
    /// The tasks the object's class affords: the true class where a manifest names it, otherwise
    /// the class the CO-CNN reads (one classification per object before its rows).
    Afforded,
    /// These tasks, for every object (a class that does not afford one gives a row without a
    /// grasp and that reason).
    Tasks(Vec<Task>),
}

impl TaskSelection {
    /// The tasks for an object of `class`; of an object whose class is unknown (its file could
    /// not be observed), every task for [`TaskSelection::Afforded`].
    pub fn tasks_for(&self, class: Option<ObjectClass>) -> Vec<Task> {
        match (self, class) {
            (TaskSelection::Tasks(tasks), _) => tasks.clone(),
            (TaskSelection::Afforded, Some(class)) => affgrasp_constraints::afforded_tasks(class),
            (TaskSelection::Afforded, None) => Task::ALL.to_vec(),
        }
    }
}

impl FromStr for TaskSelection {
    type Err = BatchError;

    /// `afforded`, `all`, or a comma-separated list (`cut,poke`).
    fn from_str(text: &str) -> Result<Self, BatchError> {
        match text.trim() {
            "afforded" => Ok(TaskSelection::Afforded),
            "all" => Ok(TaskSelection::Tasks(Task::ALL.to_vec())),
            list => {
                let mut tasks = Vec::new();
                for name in list.split(',') {
                    let task: Task = name.trim().parse().map_err(|e| BatchError::Job(format!("--tasks: {e} (or `afforded`, `all`)")))?;
                    if !tasks.contains(&task) {
                        tasks.push(task);
                    }
                }
                Ok(TaskSelection::Tasks(tasks))
            }
        }
    }
}

/// Seeds from `0-3` (inclusive), `0,2,5` or a mix (`0-3,10`), each once, in the order given.
pub fn parse_seeds(text: &str) -> Result<Vec<u64>, BatchError> {
    let bad = |part: &str| BatchError::Job(format!("--seeds: `{part}` is not a seed or a range a-b (e.g. 0-3,10)"));
    let mut seeds = Vec::new();
    for part in text.split(',').map(str::trim) {
        let (first, last) = match part.split_once('-') {
            Some((a, b)) => (a.trim().parse::<u64>().map_err(|_| bad(part))?, b.trim().parse::<u64>().map_err(|_| bad(part))?),
            None => {
                let seed = part.parse::<u64>().map_err(|_| bad(part))?;
                (seed, seed)
            }
        };
        if last < first || last - first >= 1_000_000 {
            return Err(bad(part));
        }
        for seed in first..=last {
            if !seeds.contains(&seed) {
                seeds.push(seed);
            }
        }
    }
    Ok(seeds)
}

/// One row to compute: its key, the object's file and its true class.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct BatchJob {
    /// The row's key.
    pub key: RowKey,
    /// The object file.
    pub path: PathBuf,
    /// The true class, where a manifest names it.
    pub true_class: Option<ObjectClass>,
}

/// Every (object, task, seed) of the job, objects in their order, then tasks, then seeds. With
/// [`TaskSelection::Afforded`], an object without a true class is classified first (the CO-CNN
/// on its full view at seed 0, in parallel over the objects, a `classify` phase of `progress`).
pub fn plan_jobs(
    pipeline: &Pipeline,
    objects: &[BatchInput],
    tasks: &TaskSelection,
    seeds: &[u64],
    progress: &dyn Progress,
) -> Result<Vec<BatchJob>, BatchError> {
    let unknown = objects.iter().filter(|o| o.true_class.is_none()).count();
    let read_classes = *tasks == TaskSelection::Afforded && unknown > 0;
    if read_classes {
        progress.phase("classify", unknown);
    }
    let tasks_per_object: Vec<Vec<Task>> = objects
        .par_iter()
        .map(|object| {
            let class = match object.true_class {
                None if read_classes => {
                    if progress.cancelled() {
                        return Err(BatchError::Cancelled);
                    }
                    let class = read_class(pipeline, &object.path);
                    progress.advance(1);
                    class
                }
                class => class,
            };
            Ok(tasks.tasks_for(class))
        })
        .collect::<Result<_, _>>()?;
    let mut jobs = Vec::new();
    for (object, tasks) in objects.iter().zip(tasks_per_object) {
        for task in tasks {
            for &seed in seeds {
                let key = RowKey { input: object.path.display().to_string(), task, seed };
                jobs.push(BatchJob { key, path: object.path.clone(), true_class: object.true_class });
            }
        }
    }
    Ok(jobs)
}

/// The CO-CNN's class of the object in `path` (its full view at seed 0); `None` when the file
/// cannot be observed — its rows then cover every task and each carries the error.
fn read_class(pipeline: &Pipeline, path: &Path) -> Option<ObjectClass> {
    let observation = Observation::from_file(path, View::full(0), pipeline.config().shell_voxel).ok()?;
    pipeline.classify(&observation.cloud).ok().map(|c| c.class)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn seeds_read_ranges_and_lists() {
        assert_eq!(parse_seeds("0-3").unwrap(), [0, 1, 2, 3]);
        assert_eq!(parse_seeds("5, 0-1,5").unwrap(), [5, 0, 1]);
        for bad in ["", "3-1", "a", "1-", "-1"] {
            assert!(matches!(parse_seeds(bad), Err(BatchError::Job(_))), "{bad}");
        }
    }

    #[test]
    fn tasks_read_afforded_all_and_lists() {
        assert_eq!("afforded".parse::<TaskSelection>().unwrap(), TaskSelection::Afforded);
        assert_eq!("all".parse::<TaskSelection>().unwrap().tasks_for(Some(ObjectClass::Mug)), Task::ALL);
        assert_eq!("pour, cut,pour".parse::<TaskSelection>().unwrap(), TaskSelection::Tasks(vec![Task::Pour, Task::Cut]));
        assert_eq!(TaskSelection::Afforded.tasks_for(Some(ObjectClass::Spoon)), [Task::Poke, Task::Support]);
        assert_eq!(TaskSelection::Afforded.tasks_for(None), Task::ALL);
        let err = "slice".parse::<TaskSelection>().unwrap_err().to_string();
        assert!(err.contains("slice"), "{err}");
    }
}
