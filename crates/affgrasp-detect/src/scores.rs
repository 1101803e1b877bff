use crate::heads::require_head;
use crate::DetectError;
use affgrasp_cnn::CnnModel;
use affgrasp_core::Task;
use affgrasp_geometry::Point;
use affgrasp_voxel::{sliding_windows, GridTransform, VoxelGrid, Window, GRID};

/// One window's AFF-CNN output.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct WindowVote {
    pub window: Window,
    /// `p(t | Ṽ)` in task order.
    pub probabilities: [f32; 5],
}

impl WindowVote {
    /// The most probable task (ties go to the earlier task) and its probability.
    pub fn winner(&self) -> (Task, f32) {
        let mut best = 0;
        for t in 1..5 {
            if self.probabilities[t] > self.probabilities[best] {
                best = t;
            }
        }
        (Task::ALL[best], self.probabilities[best])
    }
}

/// FORWARD-PASS of the AFF-CNN on every non-empty sliding window of `grid` (Algorithm 1,
/// lines 2–5), in window order.
pub fn window_probabilities(model: &CnnModel, grid: &VoxelGrid) -> Result<Vec<WindowVote>, DetectError> {
    let tasks: Vec<String> = Task::ALL.iter().map(|t| t.name().to_string()).collect();
    require_head(model, "an AFF-CNN", "affordance", &tasks)?;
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
            Ok(WindowVote { window, probabilities: [row[0], row[1], row[2], row[3], row[4]] })
        })
        .collect()
}

/// Per-voxel affordance scores, normalised per voxel across tasks (see the crate docs).
#[derive(Debug, Clone, PartialEq)]
pub struct AffordanceScores {
    scores: Vec<[f32; 5]>,
}

/// Eq. 3–4: every window adds its winning probability to its winning task at every voxel it
/// contains; each voxel's five sums are then divided by their total.
pub fn accumulate_scores(votes: &[WindowVote]) -> AffordanceScores {
    let mut sums = vec![[0f64; 5]; GRID * GRID * GRID];
    for vote in votes {
        let (task, p) = vote.winner();
        let w = vote.window;
        for x in w.start[0]..w.start[0] + w.size {
            for y in w.start[1]..w.start[1] + w.size {
                for z in w.start[2]..w.start[2] + w.size {
                    sums[VoxelGrid::index([x, y, z])][task.index()] += p as f64;
                }
            }
        }
    }
    let scores = sums
        .iter()
        .map(|s| {
            let total: f64 = s.iter().sum();
            if total > 0.0 { s.map(|v| (v / total) as f32) } else { [0.0; 5] }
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
