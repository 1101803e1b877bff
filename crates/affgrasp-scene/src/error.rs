//! The one error type of scene input.

use std::path::PathBuf;
use thiserror::Error;

/// Why a scene could not be read or split into table and object.
#[derive(Debug, Error)]
pub enum SceneError {
    /// The cloud or a depth image's geometry is unusable.
    #[error(transparent)]
    Geometry(#[from] affgrasp_geometry::GeometryError),
    /// No plane holds enough of the scene's points to be the table.
    #[error("no table found in the scene: the best plane holds {inliers} of {points} points (at least {needed} needed)")]
    NoTable {
        /// Points on the best plane.
        inliers: usize,
        /// Points in the scene.
        points: usize,
        /// The fewest that make a table.
        needed: usize,
    },
    /// The table is not level in the world frame (a wrong camera pose).
    #[error("the table found is tilted {tilt_deg:.1}° from level (at most {max_deg}°): check the camera pose")]
    TableTilted {
        /// Its tilt.
        tilt_deg: f64,
        /// The most accepted.
        max_deg: f64,
    },
    /// Nothing stands on the table.
    #[error("no object stands on the table: {above} points lie above it, no cluster has {min_points} or more")]
    NoObject {
        /// Points above the table.
        above: usize,
        /// The smallest cluster that counts as an object.
        min_points: usize,
    },
    /// A file could not be read.
    #[error("cannot read {path}: {reason}")]
    Read {
        /// The file.
        path: PathBuf,
        /// Why.
        reason: String,
    },
    /// A file could not be written.
    #[error("cannot write {path}: {reason}")]
    Write {
        /// The file.
        path: PathBuf,
        /// Why.
        reason: String,
    },
    /// A parameter or file content is out of range.
    #[error("invalid {name}: {reason}")]
    Invalid {
        /// What.
        name: &'static str,
        /// Why.
        reason: String,
    },
}
