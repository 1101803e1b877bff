use crate::{GridTransform, VoxelError, VoxelGrid, GRID};
use affgrasp_geometry::Point;

/// The label of each voxel: the most frequent label among the points in it (ties go to the
/// smaller label id), 0 for voxels without points. `labels[i]` belongs to `points[i]`.
pub fn voxel_labels(points: &[Point], labels: &[u8], transform: &GridTransform) -> Result<Vec<u8>, VoxelError> {
    if labels.len() != points.len() {
        return Err(VoxelError::Length { what: "labels", got: labels.len(), expected: points.len() });
    }
    // Sorting (voxel, label) pairs groups each voxel's votes without a per-voxel histogram.
    let mut votes: Vec<(u32, u8)> =
        points.iter().zip(labels).filter_map(|(p, &l)| transform.voxel_of(p).map(|v| (VoxelGrid::index(v) as u32, l))).collect();
    votes.sort_unstable();
    let mut out = vec![0u8; GRID * GRID * GRID];
    for group in votes.chunk_by(|a, b| a.0 == b.0) {
        let mut best = (0usize, group[0].1);
        for run in group.chunk_by(|a, b| a.1 == b.1) {
            if run.len() > best.0 {
                best = (run.len(), run[0].1);
            }
        }
        out[group[0].0 as usize] = best.1;
    }
    Ok(out)
}
