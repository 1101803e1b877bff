//! Rigid motions used across the pipeline.

use crate::{Point, TriMesh};
use nalgebra::{Rotation3, Vector3};

/// The mesh rotated by `angle_rad` about +z through the origin (an orientation bin's rotation).
pub fn rotate_about_z(mesh: &TriMesh, angle_rad: f64) -> TriMesh {
    let r = Rotation3::from_axis_angle(&Vector3::z_axis(), angle_rad);
    mesh.map_vertices(|p| r * p)
}

/// The mesh translated so that its axis-aligned bounding box is centred at the origin.
pub fn recentre(mesh: &TriMesh) -> TriMesh {
    let (lo, hi) = mesh.aabb();
    let c = nalgebra::center(&lo, &hi).coords;
    mesh.map_vertices(|p| Point::from(p.coords - c))
}
