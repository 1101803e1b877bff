use crate::{GridTransform, VoxelError, VoxelGrid};
use affgrasp_geometry::{Point, PointCloud};

/// A voxel grid with the transform that made it.
#[derive(Debug, Clone, PartialEq)]
pub struct Voxelization {
    /// The occupancy grid: a voxel is 1 when at least one point lies in it.
    pub grid: VoxelGrid,
    /// The fit that maps the cloud's metres to this grid's voxels (and back).
    pub transform: GridTransform,
}

/// VOXELIZE: scales the cloud to fit the grid (see [`GridTransform::fit`]); a voxel is 1 when a
/// point lies in it. Fails on an empty, single-point or zero-extent cloud.
pub fn voxelize(cloud: &PointCloud) -> Result<Voxelization, VoxelError> {
    cloud.validate_object()?;
    let (lo, hi) = cloud.aabb().expect("validated cloud is not empty");
    let transform = GridTransform::fit(&lo, &hi)?;
    Ok(Voxelization { grid: voxelize_with(cloud.points(), &transform), transform })
}

/// Marks the voxels of `transform`'s grid that hold a point; points outside the grid are ignored.
pub fn voxelize_with(points: &[Point], transform: &GridTransform) -> VoxelGrid {
    let mut grid = VoxelGrid::empty();
    for p in points {
        if let Some(v) = transform.voxel_of(p) {
            grid.set(v);
        }
    }
    grid
}
