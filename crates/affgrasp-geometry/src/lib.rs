//! Geometry for affgrasp: the object surface `O` of the paper.
//!
//! * [`TriMesh`]: a welded, validated triangle mesh in metres.
//! * [`PointCloud`]: points with optional normals (the dense cloud `O`, or a partial view).
//! * [`load_mesh`] / [`load_point_cloud`]: OBJ, STL and PLY meshes; PLY, XYZ and `.npy` clouds.
//! * [`sample_surface`]: area-weighted dense sampling with normals.
//! * [`partial_view`]: what a virtual depth camera sees from a viewpoint on a sphere.
//!
//! All math is nalgebra; [`parry_bridge`] is the one place that converts to parry's types.

mod error;
mod mesh;
mod point_cloud;
pub mod parry_bridge;

pub use error::GeometryError;
pub use mesh::TriMesh;
pub use point_cloud::PointCloud;

/// Scalar type of all geometry (metres).
pub type Real = f64;
/// A point in metres.
pub type Point = nalgebra::Point3<Real>;
/// A vector in metres.
pub type Vector = nalgebra::Vector3<Real>;
