//! Dense, area-weighted surface sampling: the paper's dense point cloud `O`.

use crate::{GeometryError, PointCloud, TriMesh};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

/// Points in the dense cloud `O` of a full view of a mesh: what the networks were trained on and
/// what every command and binding samples by default.
pub const DENSE_SURFACE_POINTS: usize = 30_000;

/// A point on the surface of a mesh: where it is, its face's outward normal, and its face index.
#[derive(Debug, Clone)]
pub struct SurfaceSamples {
    /// The sampled points (metres, the mesh's frame), each with its face's outward unit normal.
    pub cloud: PointCloud,
    /// Index of the face each point was drawn from.
    pub faces: Vec<u32>,
}

/// Draws `count` points uniformly over the mesh surface (faces chosen with probability
/// proportional to area, barycentric coordinates uniform), each with its face's outward normal.
/// Deterministic in `seed`.
pub fn sample_surface(mesh: &TriMesh, count: usize, seed: u64) -> Result<SurfaceSamples, GeometryError> {
    if count == 0 {
        return Err(GeometryError::Parameter { name: "count", reason: "must be at least 1".into() });
    }
    let mut cumulative = Vec::with_capacity(mesh.faces().len());
    let mut total = 0.0;
    for i in 0..mesh.faces().len() {
        total += mesh.face_area(i);
        cumulative.push(total);
    }
    if total <= 0.0 || !total.is_finite() {
        return Err(GeometryError::Degenerate { extent: extent(mesh) });
    }
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let mut points = Vec::with_capacity(count);
    let mut normals = Vec::with_capacity(count);
    let mut faces = Vec::with_capacity(count);
    for _ in 0..count {
        let r = rng.random::<f64>() * total;
        let face = cumulative.partition_point(|&c| c <= r).min(cumulative.len() - 1);
        let [a, b, c] = mesh.triangle(face);
        let (mut u, mut v) = (rng.random::<f64>(), rng.random::<f64>());
        if u + v > 1.0 {
            u = 1.0 - u;
            v = 1.0 - v;
        }
        points.push(a + (b - a) * u + (c - a) * v);
        normals.push(mesh.face_normal(face));
        faces.push(face as u32);
    }
    Ok(SurfaceSamples { cloud: PointCloud::with_normals(points, normals)?, faces })
}

fn extent(mesh: &TriMesh) -> [f64; 3] {
    let (lo, hi) = mesh.aabb();
    let e = hi - lo;
    [e.x, e.y, e.z]
}
