//! What Algorithm 1's sliding windows see. Each non-empty window of a test object has a true label,
//! the majority affordance of its occupied voxels (the AFF-CNN's training target, "none" for parts
//! that afford nothing); the AFF-CNN's winner is scored against it. The same true labels, cast as
//! votes of probability 1, give the scores of a perfect window classifier: the ceiling of the
//! per-voxel F1 that Eq. 3–4 allow, whatever the network.

use crate::metrics::Confusion;
use crate::EvalError;
use affgrasp_core::{Affordance, Task};
use affgrasp_detect::{WindowVote, NONE_LABEL};
use affgrasp_voxel::VoxelGrid;

/// The AFF-CNN's outputs in order: the five tasks, then "none".
pub fn window_labels() -> Vec<String> {
    Task::ALL.iter().map(|t| t.name().to_string()).chain([NONE_LABEL.to_string()]).collect()
}

/// The output index (task index, 5 for "none") of an affordance label id.
fn output_of(id: u8) -> Result<usize, EvalError> {
    Ok(Affordance::from_id(u32::from(id))?.task().map_or(5, Task::index))
}

/// The vote a perfect classifier casts on each of `votes`' windows: probability 1 for the
/// window's true label.
pub fn true_votes(votes: &[WindowVote], grid: &VoxelGrid, labels: &[u8]) -> Result<Vec<WindowVote>, EvalError> {
    votes
        .iter()
        .map(|v| {
            // Only non-empty windows are voted on, so a label always exists; "none" otherwise.
            let output = v.window.majority_label(grid, labels)?.map_or(Ok(5), output_of)?;
            let mut probabilities = [0.0; 6];
            probabilities[output] = 1.0;
            Ok(WindowVote { window: v.window, probabilities })
        })
        .collect()
}

/// Counts each window's winner (`votes`) against its true label (`truth`, from [`true_votes`]).
pub fn add_windows(confusion: &mut Confusion, votes: &[WindowVote], truth: &[WindowVote]) {
    for (v, t) in votes.iter().zip(truth) {
        confusion.add(t.winning_output(), v.winning_output());
    }
}
