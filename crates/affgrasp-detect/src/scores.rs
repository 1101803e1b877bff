use crate::heads::require_head;
use crate::DetectError;
use affgrasp_cnn::CnnModel;
use affgrasp_core::Task;
use affgrasp_geometry::Point;
use affgrasp_voxel::{sliding_windows, GridTransform, VoxelGrid, Window, GRID};

/// The label of the AFF-CNN's optional sixth output: a window of parts that afford no task.
pub const NONE_LABEL: &str = "none";

/// One window's AFF-CNN output.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct WindowVote {
    /// The window of the object's grid that was rescaled and read.
    pub window: Window,
    /// `p(t | Ṽ)` in task order, then `p(none | Ṽ)` (0 for a five-output AFF-CNN).
    pub probabilities: [f32; 6],
}

impl WindowVote {
    /// The most probable output (ties go to the earlier one) and its probability: `Some(task)`,
    /// or `None` when the window most likely shows parts that afford nothing.
    pub fn winner(&self) -> (Option<Task>, f32) {
        let best = self.winning_output();
        (Task::ALL.get(best).copied(), self.probabilities[best])
    }

    /// The index of the most probable output (task index, 5 for "none"; ties go to the earlier).
    pub fn winning_output(&self) -> usize {
        (1..6).fold(0, |best, t| if self.probabilities[t] > self.probabilities[best] { t } else { best })
    }
}

/// The AFF-CNN head's labels: the five tasks, optionally followed by [`NONE_LABEL`]. Returns
/// whether the model has the "none" output.
fn require_affordance_head(model: &CnnModel) -> Result<bool, DetectError> {
    let tasks: Vec<String> = Task::ALL.iter().map(|t| t.name().to_string()).collect();
    let with_none: Vec<String> = tasks.iter().cloned().chain([NONE_LABEL.to_string()]).collect();
    let has_none = model.architecture().heads.iter().any(|h| h.name == "affordance" && h.labels == with_none);
    require_head(model, "an AFF-CNN", "affordance", if has_none { &with_none } else { &tasks })?;
    Ok(has_none)
}

/// FORWARD-PASS of the AFF-CNN on every non-empty sliding window of `grid` (Algorithm 1,
/// lines 2–5), in window order.
pub fn window_probabilities(model: &CnnModel, grid: &VoxelGrid) -> Result<Vec<WindowVote>, DetectError> {
    let outputs = if require_affordance_head(model)? { 6 } else { 5 };
    let windows: Vec<Window> = sliding_windows().into_iter().filter(|w| !w.is_empty_in(grid)).collect();
    let cells: Vec<Vec<u8>> = windows.iter().map(|w| w.extract(grid)).collect();
    let out = model.forward_batch(&cells)?;
    let head = out.head("affordance").expect("checked above");
    windows
        .iter()
        .enumerate()
        .map(|(i, &window)| {
            let row = head.row(i);
            if !row.iter().all(|p| p.is_finite()) {
                return Err(DetectError::NonFinite { head: "affordance" });
            }
            let mut probabilities = [0.0; 6];
            probabilities[..outputs].copy_from_slice(&row[..outputs]);
            Ok(WindowVote { window, probabilities })
        })
        .collect()
}

/// Per-voxel affordance scores, normalised per voxel across tasks (see the crate docs).
#[derive(Debug, Clone, PartialEq)]
pub struct AffordanceScores {
    scores: Vec<[f32; 5]>,
}

/// Eq. 3–4: every window adds its winning probability to its winning output at every voxel it
/// contains; each voxel's sums (five tasks and "none") are then divided by their total, and the
/// five task shares are kept.
pub fn accumulate_scores(votes: &[WindowVote]) -> AffordanceScores {
    let mut sums = vec![[0f64; 6]; GRID * GRID * GRID];
    for vote in votes {
        let slot = vote.winning_output();
        let p = vote.probabilities[slot];
        let w = vote.window;
        for x in w.start[0]..w.start[0] + w.size {
            for y in w.start[1]..w.start[1] + w.size {
                for z in w.start[2]..w.start[2] + w.size {
                    sums[VoxelGrid::index([x, y, z])][slot] += p as f64;
                }
            }
        }
    }
    let scores = sums
        .iter()
        .map(|s| {
            let total: f64 = s.iter().sum();
            if total > 0.0 {
                [0, 1, 2, 3, 4].map(|t| (s[t] / total) as f32)
            } else {
                [0.0; 5]
            }
        })
        .collect();
    AffordanceScores { scores }
}

/// Algorithm 1, lines 2–8: [`window_probabilities`] then [`accumulate_scores`].
pub fn affordance_scores(model: &CnnModel, grid: &VoxelGrid) -> Result<AffordanceScores, DetectError> {
    Ok(accumulate_scores(&window_probabilities(model, grid)?))
}

impl AffordanceScores {
    /// `score(v, ·)` in task order.
    pub fn voxel(&self, v: [usize; 3]) -> [f32; 5] {
        self.scores[VoxelGrid::index(v)]
    }

    /// `score(v, t)`.
    pub fn score(&self, v: [usize; 3], task: Task) -> f32 {
        self.voxel(v)[task.index()]
    }

    /// Per-point scores through GET-VOXEL (zeros for points outside the grid).
    pub fn point_scores(&self, transform: &GridTransform, points: &[Point]) -> Vec<[f32; 5]> {
        points.iter().map(|p| transform.voxel_of(p).map_or([0.0; 5], |v| self.voxel(v))).collect()
    }

    /// Algorithm 1, lines 9–11: `A_t(p) = score(GET-VOXEL(p), t) > ε` for every point.
    pub fn afforded(&self, transform: &GridTransform, points: &[Point], task: Task, epsilon: f32) -> Vec<bool> {
        points.iter().map(|p| transform.voxel_of(p).is_some_and(|v| self.score(v, task) > epsilon)).collect()
    }
}
