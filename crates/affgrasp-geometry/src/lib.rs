//! Geometry for affgrasp: the object surface `O` of the paper.
//!
//! * [`TriMesh`]: a welded, validated triangle mesh in metres.
//! * [`PointCloud`]: points with optional normals (the dense cloud `O`, or a partial view).
//! * [`io::load_mesh`] / [`io::load_point_cloud`]: OBJ, STL and PLY meshes; PLY, XYZ and `.npy` clouds.
//! * [`sample_surface`]: area-weighted dense sampling with normals.
//! * [`partial_view`]: what a virtual depth camera sees from a viewpoint on a sphere.
//! * [`render_depth`]: a table-top scene through a pinhole depth camera with a structured-light
//!   sensor's noise, quantisation, missing returns and flying pixels.
//! * [`rotate_about_z`]: the rotation by an orientation bin.
//!
//! All math is nalgebra; [`parry_bridge`] is the one place that converts to parry's types.

mod depth_camera;
mod error;
pub mod io;
mod mesh;
pub mod parry_bridge;
mod partial_view;
mod point_cloud;
mod sampling;
mod scan_like;
mod table_top_view;
#[cfg(test)]
mod test_shapes;
mod transform;

pub use depth_camera::{look_at, render_depth, DepthImage, DepthRender, Intrinsics, SensorNoise};
pub use error::GeometryError;
pub use mesh::TriMesh;
pub use partial_view::{partial_view, viewpoint_on_sphere, CameraParams, PartialView};
pub use point_cloud::PointCloud;
pub use sampling::{sample_surface, SurfaceSamples, DENSE_SURFACE_POINTS};
pub use scan_like::{scan_like, ScanLike};
pub use table_top_view::{table_top_view, TableTopCamera, TableTopPose};
pub use transform::{recentre, rotate_about_z};

/// Scalar type of all geometry (metres).
pub type Real = f64;
/// A point in metres.
pub type Point = nalgebra::Point3<Real>;
/// A vector in metres.
pub type Vector = nalgebra::Vector3<Real>;
