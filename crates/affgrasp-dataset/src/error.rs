use thiserror::Error;

/// What can go wrong while making data.
#[derive(Debug, Error)]
pub enum DatasetError {
    #[error(transparent)]
    Synth(#[from] affgrasp_synth::SynthError),
    #[error(transparent)]
    Geometry(#[from] affgrasp_geometry::GeometryError),
    #[error(transparent)]
    Voxel(#[from] affgrasp_voxel::VoxelError),
    #[error(transparent)]
    Vocabulary(#[from] affgrasp_core::VocabularyError),
    /// Writing shards failed.
    #[error("cannot write {path}: {source}")]
    Io {
        path: std::path::PathBuf,
        #[source]
        source: std::io::Error,
    },
    /// A parameter is out of range.
    #[error("invalid parameter {name}: {reason}")]
    Parameter { name: &'static str, reason: String },
}
