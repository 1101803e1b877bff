use thiserror::Error;

/// What can go wrong when building voxel grids.
#[derive(Debug, Error)]
pub enum VoxelError {
    /// The input geometry is unusable (empty, single point, zero extent, non-finite...).
    #[error(transparent)]
    Geometry(#[from] affgrasp_geometry::GeometryError),
    /// A per-point array does not match the number of points.
    #[error("{what}: {got} values for {expected} points")]
    Length {
        /// Which array is too short or too long (`"labels"`, `"part mask"`, `"voxel labels"`).
        what: &'static str,
        /// How many values it has.
        got: usize,
        /// How many it must have: one per point (one per voxel, `GRID³`, for voxel labels).
        expected: usize,
    },
    /// The part to crop has no point.
    #[error("the part to crop has no point")]
    EmptyPart,
    /// A parameter is out of range.
    #[error("invalid parameter {name}: {reason}")]
    Parameter {
        /// The parameter's name.
        name: &'static str,
        /// Why its value was rejected.
        reason: String,
    },
}
