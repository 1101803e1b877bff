//! What a robot's camera sees of an object resting on a table: the structured-light depth camera
//! of [`crate::render_depth`] at a table-top pose (elevation 20–60°, 0.4–1.0 m, any azimuth), with
//! the table in the scene — it hides the object's underside, and the object's silhouette against
//! it gets the sensor's flying pixels — and only the pixels whose ray hit the object kept, less
//! the flying pixels that streak out of its bounding box, as a segmentation would keep them. The sphere viewpoints of [`crate::partial_view`] (the
//! paper's) see the object from below as often as from above, with exact depth; this view is
//! the scan-like input the pipeline gets from a real camera.

use crate::{look_at, render_depth, GeometryError, Intrinsics, PartialView, Point, PointCloud, SensorNoise, TriMesh, Vector};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

/// Half the side of the square table top rendered under the object (metres): wider than any
/// crop of the image around the object.
const TABLE_HALF_SIDE_M: f64 = 1.0;
/// Pixels of margin around the object's projected bounding box in the rendered crop.
const CROP_MARGIN_PX: f64 = 4.0;
/// A point of the object more than this far outside its bounding box (metres) is a flying pixel
/// streaking toward the table behind the silhouette: up to tens of centimetres along the ray when
/// the table lies far behind. A segmentation drops such points (the pipeline's Euclidean
/// clustering and outlier filter do), so the view does too; 3σ of the sensor's axial noise at
/// 1 m is about 6 mm.
const OUTSIDE_BOX_M: f64 = 0.006;

/// The camera and the ranges its poses are drawn from.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TableTopCamera {
    /// The full image's intrinsics; only the crop around the object is rendered.
    pub intrinsics: Intrinsics,
    /// The sensor's errors.
    pub noise: SensorNoise,
    /// Elevation above the table, degrees: drawn uniformly in this range.
    pub elevation_deg: [f64; 2],
    /// Distance from the object's bounding-box centre, metres: drawn uniformly in this range.
    pub distance_m: [f64; 2],
}

impl Default for TableTopCamera {
    /// The Kinect-class VGA camera with its fitted noise, 20–60° up and 0.4–1.0 m away: a robot's
    /// head or wrist camera looking at a table in front of it (issue #18's ranges).
    fn default() -> Self {
        TableTopCamera {
            intrinsics: Intrinsics::structured_light_vga(),
            noise: SensorNoise::structured_light(),
            elevation_deg: [20.0, 60.0],
            distance_m: [0.4, 1.0],
        }
    }
}

/// One drawn camera pose about the object.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TableTopPose {
    /// Degrees above the table.
    pub elevation_deg: f64,
    /// Metres from the object's bounding-box centre.
    pub distance_m: f64,
    /// Degrees about +z (0: the camera on the +x side).
    pub azimuth_deg: f64,
}

impl TableTopCamera {
    /// The pose drawn from `seed` (uniform in the ranges, azimuth in 0–360°).
    pub fn draw_pose(&self, seed: u64) -> TableTopPose {
        let mut rng = ChaCha8Rng::seed_from_u64(seed ^ 0x7AB1_E70F);
        let [e0, e1] = self.elevation_deg;
        let [d0, d1] = self.distance_m;
        TableTopPose {
            elevation_deg: e0 + (e1 - e0) * rng.random::<f64>(),
            distance_m: d0 + (d1 - d0) * rng.random::<f64>(),
            azimuth_deg: 360.0 * rng.random::<f64>(),
        }
    }

    fn check(&self) -> Result<(), GeometryError> {
        let [e0, e1] = self.elevation_deg;
        let [d0, d1] = self.distance_m;
        if !(e0.is_finite() && e1.is_finite() && 0.0 < e0 && e0 <= e1 && e1 < 89.9) {
            return Err(GeometryError::Parameter { name: "elevation_deg", reason: format!("[{e0}, {e1}] must rise within (0, 89.9)°") });
        }
        if !(d0.is_finite() && d1.is_finite() && 0.0 < d0 && d0 <= d1) {
            return Err(GeometryError::Parameter { name: "distance_m", reason: format!("[{d0}, {d1}] must be positive and rising") });
        }
        Ok(())
    }
}

/// The view of `mesh` (its frame; it rests on the plane through its lowest vertex) from the pose
/// `camera` draws from `seed`, which also drives the sensor's noise: the points that hit the
/// object, in the mesh's frame, with the normal of the face each was seen on. Fails when the
/// camera sees none of the object.
pub fn table_top_view(mesh: &TriMesh, camera: &TableTopCamera, seed: u64) -> Result<PartialView, GeometryError> {
    camera.check()?;
    let (lo, hi) = mesh.aabb();
    let rest = Vector::new(0.0, 0.0, -lo.z);
    let world = TriMesh::new(mesh.vertices().iter().map(|p| p + rest).collect(), mesh.faces().to_vec())?;
    let s = TABLE_HALF_SIDE_M;
    let table = TriMesh::new(
        vec![Point::new(-s, -s, 0.0), Point::new(s, -s, 0.0), Point::new(s, s, 0.0), Point::new(-s, s, 0.0)],
        vec![[0, 1, 2], [0, 2, 3]],
    )?;
    let drawn = camera.draw_pose(seed);
    let pose = look_at(&(nalgebra::center(&lo, &hi) + rest), drawn.distance_m, drawn.elevation_deg, drawn.azimuth_deg)?;
    let crop = crop_around(&camera.intrinsics, &pose, &(lo + rest), &(hi + rest))?;
    let render = render_depth(&[&world, &table], &crop, &pose, &camera.noise, seed)?;
    let (points, pixels) = render.image.to_cloud(&crop, &pose);
    let mut seen = Vec::new();
    let mut normals = Vec::new();
    let mut faces = Vec::new();
    let inside = |p: &Point| (0..3).all(|k| p[k] >= lo[k] - OUTSIDE_BOX_M && p[k] <= hi[k] + OUTSIDE_BOX_M);
    for (p, i) in points.into_iter().zip(pixels) {
        if let (Some(0), Some(face)) = (render.hit_surface[i], render.hit_face[i]) {
            let p = p - rest;
            if !inside(&p) {
                continue;
            }
            seen.push(p);
            normals.push(mesh.face_normal(face as usize));
            faces.push(face);
        }
    }
    if seen.is_empty() {
        return Err(GeometryError::TooSmall { what: "table-top view", count: 0, unit: "points", min: 1 });
    }
    Ok(PartialView { cloud: PointCloud::with_normals(seen, normals)?, faces, camera: Point::from(pose.translation.vector - rest) })
}

/// The intrinsics of the part of the image that the box `lo`–`hi` (world) projects into, with a
/// margin: the same camera, so every pixel sees what it would in the full image.
fn crop_around(full: &Intrinsics, pose: &nalgebra::Isometry3<f64>, lo: &Point, hi: &Point) -> Result<Intrinsics, GeometryError> {
    let to_camera = pose.inverse();
    let (mut u0, mut u1, mut v0, mut v1) = (f64::INFINITY, f64::NEG_INFINITY, f64::INFINITY, f64::NEG_INFINITY);
    for k in 0..8 {
        let corner =
            Point::new(if k & 1 == 0 { lo.x } else { hi.x }, if k & 2 == 0 { lo.y } else { hi.y }, if k & 4 == 0 { lo.z } else { hi.z });
        let c = to_camera * corner;
        if c.z <= 1e-6 {
            // A corner at or behind the camera: keep the whole image.
            return Ok(*full);
        }
        let (u, v) = (full.fx * c.x / c.z + full.cx, full.fy * c.y / c.z + full.cy);
        (u0, u1, v0, v1) = (u0.min(u), u1.max(u), v0.min(v), v1.max(v));
    }
    let clamp = |x: f64, n: usize| x.clamp(0.0, n as f64);
    let (u0, u1) = (clamp((u0 - CROP_MARGIN_PX).floor(), full.width), clamp((u1 + CROP_MARGIN_PX).ceil(), full.width));
    let (v0, v1) = (clamp((v0 - CROP_MARGIN_PX).floor(), full.height), clamp((v1 + CROP_MARGIN_PX).ceil(), full.height));
    if u1 <= u0 || v1 <= v0 {
        return Err(GeometryError::TooSmall { what: "table-top view", count: 0, unit: "pixels", min: 1 });
    }
    Ok(Intrinsics { width: (u1 - u0) as usize, height: (v1 - v0) as usize, fx: full.fx, fy: full.fy, cx: full.cx - u0, cy: full.cy - v0 })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::test_shapes::cube;

    #[test]
    fn sees_the_top_and_sides_of_an_object_on_the_table_never_its_underside() {
        let mesh = cube(0.1);
        for seed in 0..6 {
            let view = table_top_view(&mesh, &TableTopCamera::default(), seed).unwrap();
            let points = view.cloud.points();
            assert!(points.len() > 500, "seed {seed}: {} points", points.len());
            let tops = points.iter().filter(|p| p.z > 0.045).count();
            assert!(tops > points.len() / 10, "seed {seed}: the camera above sees the top face");
            // The noise is millimetres; no point lies on the underside, which rests on the table.
            let bottom = view.faces.iter().filter(|&&f| f < 2).count();
            assert_eq!(bottom, 0, "seed {seed}: a point on the bottom face");
            assert!(points.iter().all(|p| p.coords.abs().max() < 0.05 + 0.0061), "seed {seed}: a point outside the box");
        }
    }

    #[test]
    fn the_same_seed_gives_the_same_view_and_poses_stay_in_their_ranges() {
        let camera = TableTopCamera::default();
        let mesh = cube(0.08);
        let a = table_top_view(&mesh, &camera, 3).unwrap();
        let b = table_top_view(&mesh, &camera, 3).unwrap();
        assert_eq!(a.cloud.points(), b.cloud.points());
        assert_eq!(a.faces, b.faces);
        for seed in 0..200 {
            let p = camera.draw_pose(seed);
            assert!((20.0..=60.0).contains(&p.elevation_deg) && (0.4..=1.0).contains(&p.distance_m), "{p:?}");
            assert!((0.0..360.0).contains(&p.azimuth_deg));
        }
    }

    #[test]
    fn a_camera_with_bad_ranges_is_refused() {
        let camera = TableTopCamera { elevation_deg: [70.0, 30.0], ..TableTopCamera::default() };
        assert!(matches!(table_top_view(&cube(0.1), &camera, 0), Err(GeometryError::Parameter { name: "elevation_deg", .. })));
        let camera = TableTopCamera { distance_m: [0.0, 1.0], ..TableTopCamera::default() };
        assert!(matches!(table_top_view(&cube(0.1), &camera, 0), Err(GeometryError::Parameter { name: "distance_m", .. })));
    }
}
