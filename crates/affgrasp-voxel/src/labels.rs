use crate::{GridTransform, VoxelError, GRID};
use affgrasp_geometry::Point;

/// The label of each voxel: the most frequent label among the points in it (ties go to the
/// smaller label id), 0 for voxels without points. `labels[i]` belongs to `points[i]`; ids < 16.
pub fn voxel_labels(points: &[Point], labels: &[u8], transform: &GridTransform) -> Result<Vec<u8>, VoxelError> {
    if labels.len() != points.len() {
        return Err(VoxelError::Length { what: "labels", got: labels.len(), expected: points.len() });
    }
    if let Some(&bad) = labels.iter().find(|&&l| l >= 16) {
        return Err(VoxelError::Parameter { name: "labels", reason: format!("label {bad} ≥ 16") });
    }
    let mut counts = vec![[0u32; 16]; GRID * GRID * GRID];
    for (p, &l) in points.iter().zip(labels) {
        if let Some(v) = transform.voxel_of(p) {
            counts[crate::VoxelGrid::index(v)][l as usize] += 1;
        }
    }
    Ok(counts
        .iter()
        .map(|c| {
            let (best, n) = c.iter().enumerate().fold((0, 0), |acc, (l, &n)| if n > acc.1 { (l, n) } else { acc });
            if n == 0 { 0 } else { best as u8 }
        })
        .collect())
}
