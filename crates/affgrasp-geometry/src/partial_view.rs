//! Partial views: what a virtual depth camera on a sphere around the object sees.
//!
//! The camera is a pinhole at `centre + distance · d` (with `d` the unit viewpoint direction and
//! `distance` a multiple of the bounding-sphere radius), looking at the bounding-box centre, with a
//! square field of view that just contains the bounding sphere. One ray per pixel is cast against
//! the mesh's BVH (parry); each first hit is a visible point, with its face's outward normal.
//! Optional Gaussian depth noise moves points along their rays, as a real depth sensor would.

use crate::parry_bridge::{point_to_parry, trimesh_to_parry, vector_to_parry};
use crate::{GeometryError, Point, PointCloud, TriMesh, Vector};
use parry3d::query::{Ray, RayCast};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use rand_distr::{Distribution, Normal};

/// Virtual depth camera settings.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CameraParams {
    /// Pixels along each side of the square image (one ray per pixel).
    pub resolution: usize,
    /// Camera distance from the object centre, in bounding-sphere radii (> 1).
    pub distance_radii: f64,
    /// Standard deviation of depth noise along each ray, metres (0 = exact).
    pub depth_noise_std: f64,
}

impl Default for CameraParams {
    fn default() -> Self {
        Self { resolution: 160, distance_radii: 3.0, depth_noise_std: 0.0 }
    }
}

/// A partial view: the visible points with normals, the face each was seen on, and the camera.
#[derive(Debug, Clone)]
pub struct PartialView {
    /// The visible surface points (metres, the mesh's frame), one per pixel that hit the mesh,
    /// each with the outward normal of the face it lies on.
    pub cloud: PointCloud,
    /// Index of the mesh face each point was seen on, parallel to the cloud's points.
    pub faces: Vec<u32>,
    /// The camera's position (metres, the mesh's frame).
    pub camera: Point,
}

/// A viewpoint direction drawn uniformly on the unit sphere, deterministic in `seed`.
pub fn viewpoint_on_sphere(seed: u64) -> Vector {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let z: f64 = rng.random_range(-1.0..1.0);
    let phi: f64 = rng.random_range(0.0..std::f64::consts::TAU);
    let r = (1.0 - z * z).sqrt();
    Vector::new(r * phi.cos(), r * phi.sin(), z)
}

/// Renders the view of `mesh` from unit direction `viewpoint` (camera placed along it).
/// `noise_seed` drives the depth noise. Fails when the view sees nothing.
pub fn partial_view(mesh: &TriMesh, viewpoint: &Vector, params: &CameraParams, noise_seed: u64) -> Result<PartialView, GeometryError> {
    let dir = viewpoint
        .try_normalize(1e-12)
        .ok_or_else(|| GeometryError::Parameter { name: "viewpoint", reason: "zero or non-finite direction".into() })?;
    if params.resolution < 2 || params.resolution > 4096 {
        return Err(GeometryError::Parameter { name: "resolution", reason: format!("{} not in 2..=4096", params.resolution) });
    }
    if !(params.distance_radii > 1.0 && params.distance_radii.is_finite()) {
        return Err(GeometryError::Parameter { name: "distance_radii", reason: "must be finite and > 1".into() });
    }
    if !(params.depth_noise_std >= 0.0 && params.depth_noise_std.is_finite()) {
        return Err(GeometryError::Parameter { name: "depth_noise_std", reason: "must be finite and ≥ 0".into() });
    }
    let (lo, hi) = mesh.aabb();
    let centre = nalgebra::center(&lo, &hi);
    let radius = (hi - lo).norm() / 2.0;
    if radius <= 0.0 {
        return Err(GeometryError::Degenerate { extent: [0.0; 3] });
    }
    let shape = trimesh_to_parry(mesh)?;
    let camera = centre + dir * (radius * params.distance_radii);
    // Orthonormal image axes (u, v) perpendicular to the optical axis -dir.
    let helper = if dir.z.abs() < 0.9 { Vector::z() } else { Vector::x() };
    let u = helper.cross(&dir).normalize();
    let v = dir.cross(&u);
    let half = (radius / (radius * params.distance_radii)).asin().tan();
    let n = params.resolution;
    let normal_noise = Normal::new(0.0, params.depth_noise_std.max(f64::MIN_POSITIVE))
        .map_err(|e| GeometryError::Parameter { name: "depth_noise_std", reason: e.to_string() })?;
    let mut rng = ChaCha8Rng::seed_from_u64(noise_seed);
    let max_toi = (2.0 * radius * params.distance_radii) as f32;
    let mut points = Vec::new();
    let mut normals = Vec::new();
    let mut faces = Vec::new();
    for row in 0..n {
        for col in 0..n {
            let sx = ((col as f64 + 0.5) / n as f64 * 2.0 - 1.0) * half;
            let sy = ((row as f64 + 0.5) / n as f64 * 2.0 - 1.0) * half;
            let ray_dir = (-dir + u * sx + v * sy).normalize();
            let ray = Ray::new(point_to_parry(&camera), vector_to_parry(&ray_dir));
            if let Some(hit) = shape.cast_local_ray_and_get_normal(&ray, max_toi, false) {
                let mut depth = hit.time_of_impact as f64;
                if params.depth_noise_std > 0.0 {
                    depth += normal_noise.sample(&mut rng);
                }
                let face = hit.subshape as usize % mesh.faces().len();
                points.push(camera + ray_dir * depth);
                normals.push(mesh.face_normal(face));
                faces.push(face as u32);
            }
        }
    }
    if points.is_empty() {
        return Err(GeometryError::TooSmall { what: "partial view", count: 0, unit: "points", min: 1 });
    }
    Ok(PartialView { cloud: PointCloud::with_normals(points, normals)?, faces, camera })
}
