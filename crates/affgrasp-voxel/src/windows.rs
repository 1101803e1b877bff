use crate::{VoxelError, VoxelGrid, GRID};

/// The window side lengths λ of the paper's sliding-window pass.
pub const WINDOW_SIZES: [usize; 6] = [15, 20, 25, 30, 35, 40];

/// The least overlap between neighbouring windows along an axis, as a fraction of λ.
pub const MIN_OVERLAP: f64 = 0.3;

/// A cube of side `size` voxels starting at voxel `start` of the object's grid.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub struct Window {
    /// The side λ in voxels (one of [`WINDOW_SIZES`] in the sliding-window pass).
    pub size: usize,
    /// The voxel of the object's grid at the window's lowest corner, `(x, y, z)`.
    pub start: [usize; 3],
}

/// Start positions along one axis for windows of side `size`: stride ⌊(1 − MIN_OVERLAP)·size⌋
/// while the window fits, then one window flush with the far face.
pub fn window_starts(size: usize) -> Vec<usize> {
    assert!((1..=GRID).contains(&size), "window size {size} outside 1..={GRID}");
    let stride = (((1.0 - MIN_OVERLAP) * size as f64).floor() as usize).max(1);
    let last = GRID - size;
    let mut starts: Vec<usize> = (0..).map(|k| k * stride).take_while(|&s| s < last).collect();
    starts.push(last);
    starts
}

/// All windows, λ ascending, then x, y, z start ascending (240 of them; see the crate docs).
pub fn sliding_windows() -> Vec<Window> {
    let mut out = Vec::new();
    for size in WINDOW_SIZES {
        let starts = window_starts(size);
        for &x in &starts {
            for &y in &starts {
                for &z in &starts {
                    out.push(Window { size, start: [x, y, z] });
                }
            }
        }
    }
    out
}

impl Window {
    /// Whether voxel `v` of the object's grid lies inside the window.
    pub fn contains(&self, v: [usize; 3]) -> bool {
        (0..3).all(|a| v[a] >= self.start[a] && v[a] < self.start[a] + self.size)
    }

    /// True when no voxel inside the window is occupied.
    pub fn is_empty_in(&self, grid: &VoxelGrid) -> bool {
        let r = |a: usize| self.start[a]..self.start[a] + self.size;
        !r(0).any(|x| r(1).any(|y| r(2).any(|z| grid.get([x, y, z]))))
    }

    /// The window's contents rescaled to `GRID³` by nearest neighbour: output voxel `i` on an
    /// axis reads source voxel `start + ⌊(i + ½)·size / GRID⌋`. C order `[x][y][z]`, 0/1.
    pub fn extract(&self, grid: &VoxelGrid) -> Vec<u8> {
        let map: Vec<usize> = (0..GRID).map(|i| ((2 * i + 1) * self.size) / (2 * GRID)).collect();
        let mut out = vec![0u8; GRID * GRID * GRID];
        for (ox, &sx) in map.iter().enumerate() {
            for (oy, &sy) in map.iter().enumerate() {
                for (oz, &sz) in map.iter().enumerate() {
                    let v = [self.start[0] + sx, self.start[1] + sy, self.start[2] + sz];
                    out[VoxelGrid::index([ox, oy, oz])] = grid.cells()[VoxelGrid::index(v)];
                }
            }
        }
        out
    }

    /// The most frequent label id among the window's occupied voxels (ties go to the smaller
    /// id), or `None` for an empty window: the AFF-CNN's training target for the window
    /// (docs/training.md). `labels` holds one id per voxel of the grid ([`crate::voxel_labels`]).
    pub fn majority_label(&self, grid: &VoxelGrid, labels: &[u8]) -> Result<Option<u8>, VoxelError> {
        if labels.len() != GRID * GRID * GRID {
            return Err(VoxelError::Length { what: "voxel labels", got: labels.len(), expected: GRID * GRID * GRID });
        }
        let mut counts = [0u32; 256];
        let r = |a: usize| self.start[a]..self.start[a] + self.size;
        for x in r(0) {
            for y in r(1) {
                for z in r(2) {
                    if grid.get([x, y, z]) {
                        counts[labels[VoxelGrid::index([x, y, z])] as usize] += 1;
                    }
                }
            }
        }
        let best = (1..256).fold(0, |b, id| if counts[id] > counts[b] { id } else { b });
        Ok((counts[best] > 0).then_some(best as u8))
    }
}
