use thiserror::Error;

/// What can go wrong while making data.
#[derive(Debug, Error)]
pub enum DatasetError {
    /// The object generator failed for the sample's `(class, instance)`.
    #[error(transparent)]
    Synth(#[from] affgrasp_synth::SynthError),
    /// Sampling or viewing the object failed (for instance a view that sees nothing), or a shard
    /// could not be written.
    #[error(transparent)]
    Geometry(#[from] affgrasp_geometry::GeometryError),
    /// Voxelizing the points, labelling the voxels or cropping a part failed.
    #[error(transparent)]
    Voxel(#[from] affgrasp_voxel::VoxelError),
    /// An orientation bin out of range.
    #[error(transparent)]
    Vocabulary(#[from] affgrasp_core::VocabularyError),
    /// Writing shards failed.
    #[error("cannot write {path}: {source}")]
    Io {
        /// The directory or file that could not be written.
        path: std::path::PathBuf,
        /// The operating system's error.
        #[source]
        source: std::io::Error,
    },
    /// A parameter is out of range.
    #[error("invalid parameter {name}: {reason}")]
    Parameter {
        /// The parameter's name.
        name: &'static str,
        /// Why its value was rejected.
        reason: String,
    },
}
