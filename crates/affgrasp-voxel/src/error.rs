use thiserror::Error;

/// What can go wrong when building voxel grids.
#[derive(Debug, Error)]
pub enum VoxelError {
    /// The input geometry is unusable (empty, single point, zero extent, non-finite...).
    #[error(transparent)]
    Geometry(#[from] affgrasp_geometry::GeometryError),
    /// A per-point array does not match the number of points.
    #[error("{what}: {got} values for {expected} points")]
    Length { what: &'static str, got: usize, expected: usize },
    /// The part to crop has no point.
    #[error("the part to crop has no point")]
    EmptyPart,
    /// A parameter is out of range.
    #[error("invalid parameter {name}: {reason}")]
    Parameter { name: &'static str, reason: String },
}
