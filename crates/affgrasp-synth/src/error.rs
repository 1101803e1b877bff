use affgrasp_core::ObjectClass;
use affgrasp_geometry::GeometryError;
use thiserror::Error;

/// Why an object could not be generated.
#[derive(Debug, Error)]
pub enum SynthError {
    /// The assembled parts did not form a valid [`affgrasp_geometry::TriMesh`] (for instance a
    /// non-finite coordinate). This is a generator bug for that `(class, seed)`; the message names
    /// both so that it can be reproduced.
    #[error("generated {class} mesh for seed {seed} is invalid: {source}")]
    InvalidMesh {
        /// The class that was generated.
        class: ObjectClass,
        /// The seed of the failing instance.
        seed: u64,
        /// Why the assembled mesh was rejected.
        #[source]
        source: GeometryError,
    },
    /// More parts than a `u16` face label can address (generators use a handful).
    #[error("generated {class} object for seed {seed} has {count} parts, more than the u16 part labels can index")]
    TooManyParts {
        /// The class that was generated.
        class: ObjectClass,
        /// The seed of the failing instance.
        seed: u64,
        /// How many parts the instance had.
        count: usize,
    },
}
