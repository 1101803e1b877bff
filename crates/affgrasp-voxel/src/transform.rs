use crate::{VoxelError, GRID};
use affgrasp_geometry::{GeometryError, Point};

/// The uniform scale-and-shift between metres and voxel coordinates of one grid (GET-VOXEL and
/// back). Voxel `v` spans `[origin + v·size, origin + (v+1)·size)` on each axis.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct GridTransform {
    /// The corner of voxel (0, 0, 0), metres.
    pub origin: Point,
    /// Edge length of one voxel, metres.
    pub voxel_size: f64,
}

impl GridTransform {
    /// The transform that fits the box `[lo, hi]` in the grid: the longest side spans all `GRID`
    /// voxels and the box is centred.
    pub fn fit(lo: &Point, hi: &Point) -> Result<Self, VoxelError> {
        let ext = hi - lo;
        let longest = ext.max();
        if !(longest > 1e-9 && longest.is_finite()) {
            return Err(GeometryError::Degenerate { extent: [ext.x, ext.y, ext.z] }.into());
        }
        Self::centred(&nalgebra::center(lo, hi), longest / GRID as f64)
    }

    /// The transform whose grid is centred on `centre` with voxels of `voxel_size` metres.
    pub fn centred(centre: &Point, voxel_size: f64) -> Result<Self, VoxelError> {
        if !(voxel_size > 0.0 && voxel_size.is_finite()) {
            return Err(VoxelError::Parameter { name: "voxel_size", reason: format!("{voxel_size} is not positive") });
        }
        let half = voxel_size * GRID as f64 / 2.0;
        Ok(Self { origin: Point::new(centre.x - half, centre.y - half, centre.z - half), voxel_size })
    }

    /// GET-VOXEL: the voxel holding `p`, or `None` when `p` lies outside the grid. Points on the
    /// far faces (within a rounding error) belong to the last voxel.
    pub fn voxel_of(&self, p: &Point) -> Option<[usize; 3]> {
        let mut v = [0usize; 3];
        for axis in 0..3 {
            let f = (p[axis] - self.origin[axis]) / self.voxel_size;
            let tol = 1e-9 * GRID as f64;
            if !(f >= -tol && f <= GRID as f64 + tol) {
                return None;
            }
            v[axis] = (f.floor().max(0.0) as usize).min(GRID - 1);
        }
        Some(v)
    }

    /// The centre of voxel `v`, metres.
    pub fn voxel_centre(&self, v: [usize; 3]) -> Point {
        let s = self.voxel_size;
        Point::new(
            self.origin.x + (v[0] as f64 + 0.5) * s,
            self.origin.y + (v[1] as f64 + 0.5) * s,
            self.origin.z + (v[2] as f64 + 0.5) * s,
        )
    }
}
