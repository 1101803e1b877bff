//! The object's contact collider: convex pieces cut from its own surface.
//!
//! The coarse VHACD decomposition ([`crate::object`]) gives the object its mass and rests it on
//! the table, but its few large hulls bridge the surface by millimetres (3.8 mm past the real
//! knife's), and their faces, not the surface's, set the normals at the pads. The hand touches
//! a collider that follows the surface instead: the mesh's triangles, split to at most
//! [`PIECE_CELL_M`] along an edge, are binned by centroid into cubes of that side, and each
//! cube's piece is the convex hull of its triangles' corners and of the same corners moved
//! inward along the vertex normal by [`PIECE_DEPTH_M`] (or by half the object's thickness
//! there, where it is thinner, so that a piece never pokes out of the far side of a thin blade).
//! The outside of every piece is the surface itself wherever the surface is convex over a cube;
//! concave over a cube it bridges by the sagitta (1.4 mm for a 20 mm cube on a 35 mm radius: a
//! mug's inside). The pieces are solid to their depth, so a pad pressing into a hollow scan
//! cannot fall through its shell, and convex and few, so rapier makes a few contacts per link
//! rather than one per triangle of a 16 000-triangle scan (measured in `docs/sim.md`: a plain
//! triangle-mesh collider costs 3–9 times the time per simulation).

use crate::SimError;
use affgrasp_geometry::parry_bridge::{point_to_parry, trimesh_to_parry, vector_to_parry};
use affgrasp_geometry::{Point, TriMesh, Vector};
use parry3d::math::Pose;
use parry3d::query::{Ray, RayCast};
use parry3d::shape::SharedShape;
use std::collections::BTreeMap;

/// Side of the cubes that group the surface into pieces, and the longest edge a triangle keeps
/// before it is split (m). Measured in `docs/sim.md`: 10 mm holds a few more grasps, but the
/// contacts of its twice as many pieces make the longest run 4.7 s (2.7–3.5 s at 20 mm).
pub(crate) const PIECE_CELL_M: f64 = 0.02;

/// How deep below the surface a piece reaches where the object is thick (m): several times the
/// penetration rapier leaves at a squeezing pad's forces, so no pad gets through a piece.
pub(crate) const PIECE_DEPTH_M: f64 = 0.005;

/// Of the object's thickness below a point (along the inward normal), the share its piece may
/// reach down: a half, so the pieces of a thin blade's two faces meet and never cross.
const THICKNESS_SHARE: f64 = 0.5;

/// The contact collider: a compound of convex pieces of the surface (object frame).
pub(crate) struct ContactShape {
    pub shape: SharedShape,
    /// Number of pieces.
    pub pieces: usize,
}

/// Cuts `mesh`'s surface into convex pieces (see the module's doc). Errors when no piece has a
/// volume (a mesh with every face degenerate).
pub(crate) fn contact_shape(mesh: &TriMesh) -> Result<ContactShape, SimError> {
    let inward = inward_offsets(mesh)?;
    let mut cells: BTreeMap<[i64; 3], Vec<Point>> = BTreeMap::new();
    for face in mesh.faces() {
        let corners = face.map(|v| mesh.vertices()[v as usize]);
        let below = face.map(|v| inward[v as usize]);
        let longest = (0..3).map(|i| (corners[(i + 1) % 3] - corners[i]).norm()).fold(0.0, f64::max);
        let splits = ((longest / PIECE_CELL_M).ceil() as usize).max(1);
        // The inward corners split alike, sub-triangle for sub-triangle (none where a corner has no inward point).
        let mut below_split = match below {
            [Some(a), Some(b), Some(c)] => Some(subdivide([a, b, c], splits)),
            _ => None,
        };
        for sub in subdivide(corners, splits) {
            let centroid = Point::from((sub[0].coords + sub[1].coords + sub[2].coords) / 3.0);
            let cell = cells.entry(centroid.coords.map(|c| (c / PIECE_CELL_M).floor() as i64).into()).or_default();
            cell.extend(sub);
            if let Some(below_sub) = below_split.as_mut().and_then(Iterator::next) {
                cell.extend(below_sub);
            }
        }
    }
    let parts: Vec<(Pose, SharedShape)> = cells
        .values()
        .filter_map(|points| {
            // A vertex comes once per face around it; parry's hull can fail on the repeats.
            let mut points: Vec<_> = points.iter().map(point_to_parry).collect();
            points.sort_by(|a, b| a.to_array().map(f32::to_bits).cmp(&b.to_array().map(f32::to_bits)));
            points.dedup();
            SharedShape::convex_hull(&points).map(|hull| (Pose::IDENTITY, hull))
        })
        .collect();
    if parts.is_empty() {
        return Err(SimError::Decomposition { reason: "no piece of the surface has a volume for the contact collider".into() });
    }
    let pieces = parts.len();
    Ok(ContactShape { shape: SharedShape::compound(parts), pieces })
}

/// Each vertex moved inward along its area-weighted normal by [`PIECE_DEPTH_M`], or by
/// [`THICKNESS_SHARE`] of the way to the surface behind it where that is closer. `None` where
/// the ray inward does not leave the object through the back of a face: at a vertex whose
/// neighbours fold over (a rolled rim of a scanned can) the mean normal can point out of the
/// object, and a point moved along it would stick out. A mesh with negative signed volume has
/// its faces wound inward; its normals are flipped.
fn inward_offsets(mesh: &TriMesh) -> Result<Vec<Option<Point>>, SimError> {
    let outward = if mesh.signed_volume() < 0.0 { -1.0 } else { 1.0 };
    let mut normals = vec![Vector::zeros(); mesh.vertices().len()];
    for (i, face) in mesh.faces().iter().enumerate() {
        let weighted = mesh.face_normal(i) * mesh.face_area(i);
        for &v in face {
            normals[v as usize] += weighted;
        }
    }
    let surface = trimesh_to_parry(mesh).map_err(|e| SimError::Decomposition { reason: e.to_string() })?;
    // The ray starts this far inside, so that it does not hit the vertex's own faces.
    let start = 1.0e-5;
    Ok(mesh
        .vertices()
        .iter()
        .zip(&normals)
        .map(|(p, n)| {
            let inward = (-n * outward).try_normalize(1.0e-12)?;
            let ray = Ray::new(point_to_parry(&(p + inward * start)), vector_to_parry(&inward));
            let hit = surface.cast_local_ray_and_get_normal(&ray, f32::MAX, false)?;
            let exits = mesh.face_normal(hit.subshape as usize).dot(&inward) * outward > 0.0;
            let behind = f64::from(hit.time_of_impact) + start;
            exits.then(|| p + inward * PIECE_DEPTH_M.min(THICKNESS_SHARE * behind))
        })
        .collect())
}

/// The `splits²` triangles of a uniform split of `t` (each edge into `splits` parts).
fn subdivide(t: [Point; 3], splits: usize) -> impl Iterator<Item = [Point; 3]> {
    let n = splits as f64;
    let at = move |i: usize, j: usize| Point::from(t[0].coords + (t[1] - t[0]) * (i as f64 / n) + (t[2] - t[0]) * (j as f64 / n));
    (0..splits).flat_map(move |i| {
        (0..splits - i).flat_map(move |j| {
            let up = [at(i, j), at(i + 1, j), at(i, j + 1)];
            let down = (i + j + 1 < splits).then(|| [at(i + 1, j), at(i + 1, j + 1), at(i, j + 1)]);
            std::iter::once(up).chain(down)
        })
    })
}

#[cfg(test)]
mod tests {
    mod shared {
        include!(concat!(env!("CARGO_MANIFEST_DIR"), "/../../tests/support/shared_meshes.rs"));
    }
    use super::*;
    use crate::object::decompose;
    use crate::SettleParams;
    use parry3d::query::PointQuery;
    use parry3d::shape::TriMeshFlags;
    use shared::shared_meshes;

    fn inside(shape: &SharedShape, p: &Point) -> bool {
        shape.contains_local_point(point_to_parry(p))
    }

    /// The share of `mesh`'s vertices farther than `tolerance` outside every piece of `shape`.
    fn uncovered(mesh: &TriMesh, shape: &SharedShape, tolerance: f32) -> f64 {
        let far = mesh.vertices().iter().filter(|v| shape.distance_to_local_point(point_to_parry(v), true) > tolerance).count();
        far as f64 / mesh.vertices().len() as f64
    }

    /// The largest distance by which a piece of `shape` reaches outside `mesh` at its corners and face
    /// centres (m).
    fn farthest_outside(mesh: &TriMesh, shape: &SharedShape) -> f32 {
        let v = mesh.vertices().iter().map(point_to_parry).collect();
        let solid = parry3d::shape::TriMesh::with_flags(v, mesh.faces().to_vec(), TriMeshFlags::ORIENTED).unwrap();
        let parts = shape.as_compound().map(|c| c.shapes().iter().map(|(_, s)| s.clone()).collect()).unwrap_or_else(|| vec![shape.clone()]);
        let mut worst: f32 = 0.0;
        for part in parts {
            // The hull's corners and the centres of its faces: a hull whose corners all lie on the
            // mesh can still bridge a concavity with a face.
            let (corners, faces) = part.as_convex_polyhedron().unwrap().to_trimesh();
            let centres = faces.iter().map(|f| (corners[f[0] as usize] + corners[f[1] as usize] + corners[f[2] as usize]) / 3.0);
            for p in corners.iter().copied().chain(centres).collect::<Vec<_>>().iter() {
                let projection = solid.project_local_point(*p, true);
                if !projection.is_inside {
                    worst = worst.max((projection.point - *p).length());
                }
            }
        }
        worst
    }

    #[test]
    fn a_thin_slab_is_cut_into_pieces_that_fill_it_and_stay_inside_it() {
        // 120 × 30 × 2 mm: a blade. Each face's pieces reach halfway through it and no further.
        let half = [0.06, 0.015, 0.001];
        let slab = TriMesh::cuboid(half).unwrap();
        let pieces = contact_shape(&slab).unwrap();
        assert!(pieces.pieces >= 12, "{} pieces", pieces.pieces);
        let aabb = pieces.shape.compute_local_aabb();
        for (lo, hi, h) in [(aabb.mins.x, aabb.maxs.x, half[0]), (aabb.mins.y, aabb.maxs.y, half[1]), (aabb.mins.z, aabb.maxs.z, half[2])] {
            assert!((f64::from(-lo) - h).abs() < 1e-6 && (f64::from(hi) - h).abs() < 1e-6, "[{lo}, {hi}] for ±{h}");
        }
        for x in [-0.055, -0.02, 0.0, 0.033, 0.055] {
            for z in [-0.0005, 0.0005] {
                assert!(inside(&pieces.shape, &Point::new(x, 0.0, z)), "({x}, 0, {z}) is not solid");
            }
        }
        assert_eq!(uncovered(&slab, &pieces.shape, 1e-6), 0.0);
        assert!(farthest_outside(&slab, &pieces.shape) < 1e-6);
    }

    #[test]
    fn the_pieces_of_a_thick_box_reach_their_depth_below_the_surface_and_no_further() {
        let cube = TriMesh::cuboid([0.04, 0.04, 0.04]).unwrap();
        let pieces = contact_shape(&cube).unwrap();
        let below = |depth: f64| inside(&pieces.shape, &Point::new(0.001, 0.001, 0.04 - depth));
        assert!(below(0.2 * PIECE_DEPTH_M), "solid just below the top face");
        assert!(!below(2.0 * PIECE_DEPTH_M), "hollow well below its depth");
    }

    #[test]
    fn a_mesh_wound_inward_gets_the_same_pieces_as_one_wound_outward() {
        let cube = TriMesh::cuboid([0.02, 0.03, 0.04]).unwrap();
        let inward = TriMesh::new(cube.vertices().to_vec(), cube.faces().iter().map(|&[a, b, c]| [a, c, b]).collect()).unwrap();
        let (a, b) = (contact_shape(&cube).unwrap(), contact_shape(&inward).unwrap());
        assert_eq!(a.pieces, b.pieces);
        let probe = Point::new(0.001, 0.001, 0.04 - 0.2 * PIECE_DEPTH_M);
        assert!(inside(&a.shape, &probe) && inside(&b.shape, &probe));
        assert_eq!(a.shape.compute_local_aabb(), b.shape.compute_local_aabb());
    }

    /// On the real knife (a 3 mm blade lying on its side) the pieces cover the surface and reach
    /// past it by less than the hulls do (measured: 2.2 mm at a concave cube against 3.8 mm).
    #[test]
    fn the_pieces_of_the_real_knife_cover_its_surface_and_bulge_past_it_less_than_the_hulls() {
        let Some(dir) = shared_meshes() else { return };
        let knife = affgrasp_geometry::io::load_mesh(dir.join("knife/pyburdf_ycb_032_knife.obj")).unwrap();
        let pieces = contact_shape(&knife).unwrap();
        let hulls = decompose(&knife, &SettleParams::default()).unwrap();
        assert!(uncovered(&knife, &pieces.shape, 1e-4) < 0.01, "{}", uncovered(&knife, &pieces.shape, 1e-4));
        let (ours, theirs) = (farthest_outside(&knife, &pieces.shape), farthest_outside(&knife, &hulls.shape));
        assert!(ours < 2.5e-3 && ours < theirs, "pieces {ours} m past the surface, hulls {theirs} m");
    }
}
