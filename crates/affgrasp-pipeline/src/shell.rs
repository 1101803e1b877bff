//! A closed stand-in surface for objects known only by points.

use crate::PipelineError;
use affgrasp_geometry::{Point, TriMesh};
use std::collections::HashSet;

/// The boundary of the voxels (edge `voxel` metres) that hold a point: every face of an occupied
/// voxel that borders an empty one, as two triangles, outward. It follows the observed surface
/// within one voxel, so the planner's hand/object collision checks and the settling simulation
/// have a surface even when only a (possibly partial) cloud was given. A convex hull would
/// instead fill the space between a hammer's head and handle.
pub fn voxel_shell(points: &[Point], voxel: f64) -> Result<TriMesh, PipelineError> {
    if points.is_empty() {
        return Err(PipelineError::Points { reason: "an empty cloud has no surface".into() });
    }
    if !(voxel.is_finite() && voxel > 0.0) {
        return Err(PipelineError::InvalidInput { name: "shell_voxel", reason: format!("must be positive, got {voxel}") });
    }
    let key = |p: &Point| [(p.x / voxel).floor() as i64, (p.y / voxel).floor() as i64, (p.z / voxel).floor() as i64];
    let occupied: HashSet<[i64; 3]> = points.iter().map(key).collect();
    let mut cells: Vec<[i64; 3]> = occupied.iter().copied().collect();
    cells.sort_unstable();
    let mut vertices = Vec::new();
    let mut faces = Vec::new();
    for c in cells {
        for axis in 0..3 {
            for side in [-1i64, 1] {
                let mut n = c;
                n[axis] += side;
                if occupied.contains(&n) {
                    continue;
                }
                push_face(&mut vertices, &mut faces, c, axis, side, voxel);
            }
        }
    }
    Ok(TriMesh::new(vertices, faces)?.welded(voxel * 1e-3)?)
}

/// The square face of cell `c` on its `side` (−1 or +1) along `axis`, wound so that its normal
/// points out of the cell.
fn push_face(vertices: &mut Vec<Point>, faces: &mut Vec<[u32; 3]>, c: [i64; 3], axis: usize, side: i64, voxel: f64) {
    let (u, v) = ((axis + 1) % 3, (axis + 2) % 3);
    let corner = |du: i64, dv: i64| {
        let mut q = c;
        q[axis] += i64::from(side > 0);
        q[u] += du;
        q[v] += dv;
        Point::new(q[0] as f64 * voxel, q[1] as f64 * voxel, q[2] as f64 * voxel)
    };
    let base = vertices.len() as u32;
    vertices.extend([corner(0, 0), corner(1, 0), corner(1, 1), corner(0, 1)]);
    // (u, v, axis) is right-handed, so counter-clockwise in (u, v) faces +axis.
    if side > 0 {
        faces.extend([[base, base + 1, base + 2], [base, base + 2, base + 3]]);
    } else {
        faces.extend([[base, base + 2, base + 1], [base, base + 3, base + 2]]);
    }
}
