//! The one place where affgrasp's nalgebra (f64) math meets parry's and rapier's glam (f32)
//! types. Every crate that talks to parry or rapier converts through these functions.

use crate::{GeometryError, Point, TriMesh, Vector};
use nalgebra::{Isometry3, Quaternion, Translation3, UnitQuaternion};
use parry3d::math::{Pose, Rotation, Vector as PVector};

/// A point as parry's vector type.
pub fn point_to_parry(p: &Point) -> PVector {
    PVector::new(p.x as f32, p.y as f32, p.z as f32)
}

/// A vector as parry's vector type.
pub fn vector_to_parry(v: &Vector) -> PVector {
    PVector::new(v.x as f32, v.y as f32, v.z as f32)
}

/// A parry vector as a point.
pub fn point_from_parry(v: PVector) -> Point {
    Point::new(v.x as f64, v.y as f64, v.z as f64)
}

/// A parry vector as a vector.
pub fn vector_from_parry(v: PVector) -> Vector {
    Vector::new(v.x as f64, v.y as f64, v.z as f64)
}

/// A rigid transform as parry's pose.
pub fn isometry_to_parry(iso: &Isometry3<f64>) -> Pose {
    let q = iso.rotation.quaternion();
    let rotation = Rotation::from_xyzw(q.i as f32, q.j as f32, q.k as f32, q.w as f32).normalize();
    Pose::from_parts(vector_to_parry(&iso.translation.vector), rotation)
}

/// A parry pose as a rigid transform.
pub fn isometry_from_parry(pose: &Pose) -> Isometry3<f64> {
    let r = pose.rotation;
    let t = vector_from_parry(pose.translation);
    Isometry3::from_parts(
        Translation3::from(t),
        UnitQuaternion::from_quaternion(Quaternion::new(r.w as f64, r.x as f64, r.y as f64, r.z as f64)),
    )
}

/// The mesh as a parry triangle mesh (with its BVH), for ray casts and distance queries.
pub fn trimesh_to_parry(mesh: &TriMesh) -> Result<parry3d::shape::TriMesh, GeometryError> {
    let vertices = mesh.vertices().iter().map(point_to_parry).collect();
    parry3d::shape::TriMesh::new(vertices, mesh.faces().to_vec())
        .map_err(|e| GeometryError::Parameter { name: "mesh", reason: format!("parry rejected the mesh: {e}") })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn isometry_round_trips() {
        let iso = Isometry3::new(Vector::new(0.1, -0.2, 0.3), Vector::new(0.4, 0.5, -0.6));
        let back = isometry_from_parry(&isometry_to_parry(&iso));
        assert!((back.translation.vector - iso.translation.vector).norm() < 1e-6);
        assert!(back.rotation.angle_to(&iso.rotation) < 1e-6);
    }
}
