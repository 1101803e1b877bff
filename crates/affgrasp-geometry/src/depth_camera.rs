//! A virtual depth camera that sees a table-top scene as a real one does: a pinhole with
//! intrinsics, a pose in the world, and the errors of a structured-light sensor.
//!
//! One ray per pixel is cast into the scene's surfaces (parry BVHs); the nearest hit is the
//! pixel's true depth z (along the optical axis). [`SensorNoise`] then does what the sensor does:
//! * **axial noise** growing with depth² and with the angle of incidence θ, the model fitted to a
//!   Kinect by Nguyen, Izadi and Lovell (*Modeling Kinect Sensor Noise for Improved 3D
//!   Reconstruction and Tracking*, 3DIMPVT 2012): σ_z = 1.2 mm + 1.9 mm·(z − 0.4 m)²/m² +
//!   0.1 mm·θ²/(π/2 − θ)²/√(z/m);
//! * **lateral error**: the ray leaves from a pixel position jittered by σ_L = 0.8 px +
//!   0.035 px·θ/(π/2 − θ) (same paper);
//! * **quantisation**: the sensor measures disparity d = f·b/z in steps of 1/8 pixel (baseline
//!   b = 7.5 cm, f = 580 px: Khoshelham and Elberink, *Accuracy and Resolution of Kinect Depth
//!   Data for Indoor Mapping Applications*, Sensors 12(2), 2012 — 2.9 mm steps at 1 m);
//! * **missing returns** at grazing incidence (θ beyond [`SensorNoise::max_incidence_deg`]; the
//!   pattern is not seen back) and beyond the sensor's range;
//! * **flying pixels**: at a depth edge (a 4-neighbour more than [`SensorNoise::edge_jump_m`]
//!   further) a pixel takes, with [`SensorNoise::flying_pixel_probability`], a depth between the
//!   two surfaces, as the mixed returns of real sensors do.
//!
//! The camera frame is the usual optical one: x right, y down, z forward.

use crate::parry_bridge::{point_to_parry, trimesh_to_parry, vector_to_parry};
use crate::{GeometryError, Point, TriMesh, Vector};
use nalgebra::{Isometry3, Rotation3, Translation3, UnitQuaternion};
use parry3d::query::{Ray, RayCast};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use rand_distr::{Distribution, StandardNormal};
use std::f64::consts::FRAC_PI_2;

/// Pinhole intrinsics (pixels).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Intrinsics {
    /// Image width.
    pub width: usize,
    /// Image height.
    pub height: usize,
    /// Focal length along x.
    pub fx: f64,
    /// Focal length along y.
    pub fy: f64,
    /// Principal point, x.
    pub cx: f64,
    /// Principal point, y.
    pub cy: f64,
}

impl Intrinsics {
    /// A Kinect-class depth camera: 640 × 480, f = 580 px (Khoshelham and Elberink 2012).
    pub fn structured_light_vga() -> Self {
        Intrinsics { width: 640, height: 480, fx: 580.0, fy: 580.0, cx: 319.5, cy: 239.5 }
    }

    /// Checks the figures: a size of 1 … 8192 pixels a side, positive finite focal lengths and a
    /// finite principal point.
    pub fn check(&self) -> Result<(), GeometryError> {
        let bad = |reason: String| GeometryError::Parameter { name: "intrinsics", reason };
        if !(1..=8192).contains(&self.width) || !(1..=8192).contains(&self.height) {
            return Err(bad(format!("image {} × {} is not 1 … 8192 pixels a side", self.width, self.height)));
        }
        if !(self.fx.is_finite() && self.fx > 0.0 && self.fy.is_finite() && self.fy > 0.0) {
            return Err(bad(format!("focal lengths ({}, {}) must be positive", self.fx, self.fy)));
        }
        if !(self.cx.is_finite() && self.cy.is_finite()) {
            return Err(bad(format!("principal point ({}, {}) must be finite", self.cx, self.cy)));
        }
        Ok(())
    }

    /// The point at pixel (u, v) with depth z, in the camera frame.
    pub fn back_project(&self, u: f64, v: f64, z: f64) -> Point {
        Point::new((u - self.cx) / self.fx * z, (v - self.cy) / self.fy * z, z)
    }
}

/// The sensor's errors (see the module documentation for the figures' sources).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SensorNoise {
    /// Scales the axial and lateral noise (0: exact geometry, 1: the fitted sensor).
    pub noise_scale: f64,
    /// Quantise depth in disparity steps.
    pub quantise: bool,
    /// Stereo baseline (metres) of the quantisation.
    pub baseline_m: f64,
    /// Disparity step (pixels).
    pub disparity_step_px: f64,
    /// No return beyond this angle between the ray and the surface normal (degrees).
    pub max_incidence_deg: f64,
    /// The sensor's range (metres).
    pub range_m: [f64; 2],
    /// A neighbour this much further marks a depth edge (metres).
    pub edge_jump_m: f64,
    /// Chance that an edge pixel returns a mixed depth.
    pub flying_pixel_probability: f64,
}

impl SensorNoise {
    /// A Kinect-class structured-light sensor.
    pub fn structured_light() -> Self {
        SensorNoise {
            noise_scale: 1.0,
            quantise: true,
            baseline_m: 0.075,
            disparity_step_px: 0.125,
            max_incidence_deg: 75.0,
            range_m: [0.4, 4.0],
            edge_jump_m: 0.02,
            flying_pixel_probability: 0.3,
        }
    }

    /// An exact camera: every pixel that sees a surface in range returns its true depth.
    pub fn exact() -> Self {
        SensorNoise {
            noise_scale: 0.0,
            quantise: false,
            max_incidence_deg: 90.0,
            range_m: [0.0, f64::INFINITY],
            flying_pixel_probability: 0.0,
            ..Self::structured_light()
        }
    }

    /// Axial σ (metres) at depth `z` and incidence `theta` (radians), before [`Self::noise_scale`].
    pub fn axial_sigma_m(z: f64, theta: f64) -> f64 {
        let grazing = theta.min(FRAC_PI_2 - 1e-3);
        0.0012 + 0.0019 * (z - 0.4).powi(2) + 0.0001 / z.max(1e-3).sqrt() * grazing.powi(2) / (FRAC_PI_2 - grazing).powi(2)
    }

    /// Lateral σ (pixels) at incidence `theta` (radians), before [`Self::noise_scale`].
    pub fn lateral_sigma_px(theta: f64) -> f64 {
        let grazing = theta.min(FRAC_PI_2 - 1e-3);
        0.8 + 0.035 * grazing / (FRAC_PI_2 - grazing)
    }

    fn check(&self) -> Result<(), GeometryError> {
        let bad = |name: &'static str, reason: &str| Err(GeometryError::Parameter { name, reason: reason.into() });
        if !(self.noise_scale.is_finite() && self.noise_scale >= 0.0) {
            return bad("noise_scale", "must be finite and ≥ 0");
        }
        if !(self.baseline_m > 0.0 && self.baseline_m.is_finite() && self.disparity_step_px > 0.0 && self.disparity_step_px.is_finite()) {
            return bad("quantisation", "baseline and disparity step must be positive");
        }
        if !(0.0..=90.0).contains(&self.max_incidence_deg) {
            return bad("max_incidence_deg", "must lie in 0 … 90°");
        }
        if !(self.range_m[0] >= 0.0 && self.range_m[0] < self.range_m[1]) {
            return bad("range_m", "must be 0 ≤ near < far");
        }
        if !(self.edge_jump_m > 0.0 && (0.0..=1.0).contains(&self.flying_pixel_probability)) {
            return bad("flying pixels", "edge jump must be positive and the probability in 0 … 1");
        }
        Ok(())
    }
}

/// A camera pose (camera → world) looking at `target` from `distance_m` at `elevation_deg`
/// above the horizontal and `azimuth_deg` about +z (0: the camera on the +x side), image x
/// horizontal.
pub fn look_at(target: &Point, distance_m: f64, elevation_deg: f64, azimuth_deg: f64) -> Result<Isometry3<f64>, GeometryError> {
    if !(distance_m.is_finite() && distance_m > 0.0 && elevation_deg.is_finite() && azimuth_deg.is_finite()) {
        return Err(GeometryError::Parameter { name: "camera pose", reason: "distance must be positive, angles finite".into() });
    }
    if elevation_deg.abs() >= 89.9 {
        return Err(GeometryError::Parameter {
            name: "camera pose",
            reason: "elevation must be below ±89.9° (the image's x would be undefined)".into(),
        });
    }
    let (el, az) = (elevation_deg.to_radians(), azimuth_deg.to_radians());
    let eye = target + Vector::new(el.cos() * az.cos(), el.cos() * az.sin(), el.sin()) * distance_m;
    let forward = (target - eye).normalize();
    let right = forward.cross(&Vector::z()).normalize();
    let down = forward.cross(&right);
    let rotation = Rotation3::from_basis_unchecked(&[right, down, forward]);
    Ok(Isometry3::from_parts(Translation3::from(eye.coords), UnitQuaternion::from_rotation_matrix(&rotation)))
}

/// A depth image: metres along the optical axis per pixel, row-major, 0 where nothing returned.
#[derive(Debug, Clone, PartialEq)]
pub struct DepthImage {
    /// Width in pixels.
    pub width: usize,
    /// Height in pixels.
    pub height: usize,
    /// Depth per pixel (metres; 0: no return).
    pub depth_m: Vec<f64>,
}

impl DepthImage {
    /// The points of every pixel with a return, in the world frame (`pose`: camera → world),
    /// with the pixel index of each.
    pub fn to_cloud(&self, intrinsics: &Intrinsics, pose: &Isometry3<f64>) -> (Vec<Point>, Vec<usize>) {
        let mut points = Vec::new();
        let mut pixels = Vec::new();
        for (i, &z) in self.depth_m.iter().enumerate() {
            if z > 0.0 && z.is_finite() {
                let (u, v) = ((i % self.width) as f64, (i / self.width) as f64);
                points.push(pose * intrinsics.back_project(u, v, z));
                pixels.push(i);
            }
        }
        (points, pixels)
    }
}

/// What the camera saw: the depth image, and per pixel which surface its ray hit first (the
/// index into the surfaces rendered; `None`: nothing, or out of range) — the ground truth for
/// segmentation.
#[derive(Debug, Clone)]
pub struct DepthRender {
    /// The depth image.
    pub image: DepthImage,
    /// The surface each pixel's ray hit.
    pub hit_surface: Vec<Option<usize>>,
    /// The face of that surface the ray hit (an index into its faces).
    pub hit_face: Vec<Option<u32>>,
}

/// Renders `surfaces` (world frame) with the camera at `pose` (camera → world). Deterministic in
/// `seed`.
pub fn render_depth(
    surfaces: &[&TriMesh],
    intrinsics: &Intrinsics,
    pose: &Isometry3<f64>,
    noise: &SensorNoise,
    seed: u64,
) -> Result<DepthRender, GeometryError> {
    intrinsics.check()?;
    noise.check()?;
    let shapes = surfaces.iter().map(|m| trimesh_to_parry(m)).collect::<Result<Vec<_>, _>>()?;
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let gauss = |rng: &mut ChaCha8Rng| -> f64 { StandardNormal.sample(rng) };
    let (w, h) = (intrinsics.width, intrinsics.height);
    let mut depth = vec![0.0; w * h];
    let mut hit_surface = vec![None; w * h];
    let mut hit_face = vec![None; w * h];
    let origin = Point::from(pose.translation.vector);
    let max_toi = if noise.range_m[1].is_finite() { noise.range_m[1] * 2.0 } else { 1e3 } as f32;
    for v in 0..h {
        for u in 0..w {
            let i = v * w + u;
            let cast = |du: f64, dv: f64| -> Option<(f64, f64, usize, u32)> {
                let dir_cam = intrinsics.back_project(u as f64 + du, v as f64 + dv, 1.0).coords;
                let dir = pose.rotation * dir_cam;
                let ray = Ray::new(point_to_parry(&origin), vector_to_parry(&dir.normalize()));
                let mut best: Option<(f64, f64, usize, u32)> = None;
                for (s, shape) in shapes.iter().enumerate() {
                    if let Some(hit) = shape.cast_local_ray_and_get_normal(&ray, max_toi, false) {
                        let t = f64::from(hit.time_of_impact);
                        if best.is_none_or(|b| t < b.0) {
                            let n = Vector::new(f64::from(hit.normal.x), f64::from(hit.normal.y), f64::from(hit.normal.z));
                            let theta = n.normalize().dot(&-dir.normalize()).abs().clamp(0.0, 1.0).acos();
                            // A back-face hit is numbered past the faces; it lies on the same face.
                            let face = (hit.subshape as usize % surfaces[s].faces().len()) as u32;
                            best = Some((t, theta, s, face));
                        }
                    }
                }
                // Depth along the optical axis from distance along the (unit) ray.
                best.map(|(t, theta, s, face)| (t / dir_cam.norm(), theta, s, face))
            };
            let Some((_, theta, _, _)) = cast(0.0, 0.0) else { continue };
            // The lateral error moves where the pixel's ray leaves the camera.
            let lateral = noise.noise_scale * SensorNoise::lateral_sigma_px(theta);
            let (du, dv) = (lateral * gauss(&mut rng), lateral * gauss(&mut rng));
            let axial_draw = gauss(&mut rng);
            let Some((z, theta, surface, face)) = cast(du, dv) else { continue };
            if theta.to_degrees() > noise.max_incidence_deg {
                continue;
            }
            let mut z = z + noise.noise_scale * SensorNoise::axial_sigma_m(z, theta) * axial_draw;
            if noise.quantise && z > 0.0 {
                let fb = intrinsics.fx * noise.baseline_m;
                let disparity = (fb / z / noise.disparity_step_px).round() * noise.disparity_step_px;
                z = if disparity > 0.0 { fb / disparity } else { 0.0 };
            }
            if z >= noise.range_m[0] && z <= noise.range_m[1] {
                depth[i] = z;
                hit_surface[i] = Some(surface);
                hit_face[i] = Some(face);
            }
        }
    }
    add_flying_pixels(&mut depth, w, h, noise, &mut rng);
    Ok(DepthRender { image: DepthImage { width: w, height: h, depth_m: depth }, hit_surface, hit_face })
}

/// Mixed returns at depth edges: a pixel with a 4-neighbour more than `edge_jump_m` further
/// takes a depth uniformly between its own and the neighbour's, with the configured chance.
fn add_flying_pixels(depth: &mut [f64], w: usize, h: usize, noise: &SensorNoise, rng: &mut ChaCha8Rng) {
    if noise.flying_pixel_probability == 0.0 {
        return;
    }
    let original = depth.to_vec();
    for v in 0..h {
        for u in 0..w {
            let z = original[v * w + u];
            if z <= 0.0 {
                continue;
            }
            let neighbours = [(u.wrapping_sub(1), v), (u + 1, v), (u, v.wrapping_sub(1)), (u, v + 1)];
            let far = neighbours
                .iter()
                .filter(|&&(x, y)| x < w && y < h)
                .map(|&(x, y)| original[y * w + x])
                .filter(|&n| n > z + noise.edge_jump_m)
                .fold(0.0, f64::max);
            if far > 0.0 && rng.random::<f64>() < noise.flying_pixel_probability {
                depth[v * w + u] = z + rng.random::<f64>() * (far - z);
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A square of side `side` in the plane z = `height` (world), facing up.
    fn floor(side: f64, height: f64) -> TriMesh {
        let s = side / 2.0;
        let v = vec![Point::new(-s, -s, height), Point::new(s, -s, height), Point::new(s, s, height), Point::new(-s, s, height)];
        TriMesh::new(v, vec![[0, 1, 2], [0, 2, 3]]).unwrap()
    }

    fn small() -> Intrinsics {
        Intrinsics { width: 80, height: 60, fx: 72.5, fy: 72.5, cx: 39.5, cy: 29.5 }
    }

    /// The camera 1 m straight above the origin, looking down (just off vertical).
    fn above() -> Isometry3<f64> {
        look_at(&Point::origin(), 1.0, 89.0, 0.0).unwrap()
    }

    #[test]
    fn an_exact_camera_sees_a_floor_at_its_true_distance() {
        let render = render_depth(&[&floor(4.0, 0.0)], &small(), &above(), &SensorNoise::exact(), 0).unwrap();
        let (points, _) = render.image.to_cloud(&small(), &above());
        assert_eq!(points.len(), 80 * 60);
        assert!(points.iter().all(|p| p.z.abs() < 1e-5), "every point on the floor");
        assert!(render.hit_surface.iter().all(|s| *s == Some(0)));
    }

    #[test]
    fn the_fitted_noise_at_one_metre_has_the_papers_sigma_and_disparity_steps() {
        let pose = above();
        let render = render_depth(
            &[&floor(4.0, 0.0)],
            &small(),
            &pose,
            &SensorNoise { quantise: false, flying_pixel_probability: 0.0, ..SensorNoise::structured_light() },
            1,
        )
        .unwrap();
        let (points, _) = render.image.to_cloud(&small(), &pose);
        let rms = (points.iter().map(|p| p.z * p.z).sum::<f64>() / points.len() as f64).sqrt();
        // Nguyen et al. at z = 1 m, nearly head-on: 1.2 + 1.9 · 0.36 ≈ 1.9 mm.
        let expected = SensorNoise::axial_sigma_m(1.0, 1f64.to_radians());
        assert!((rms - expected).abs() < 0.25 * expected, "rms {rms} vs {expected}");
        let quantised = render_depth(
            &[&floor(4.0, 0.0)],
            &small(),
            &pose,
            &SensorNoise { flying_pixel_probability: 0.0, ..SensorNoise::structured_light() },
            1,
        )
        .unwrap();
        let fb = 72.5 * 0.075;
        for &z in quantised.image.depth_m.iter().filter(|z| **z > 0.0) {
            let steps = fb / z / 0.125;
            assert!((steps - steps.round()).abs() < 1e-6, "depth {z} is not on a disparity step");
        }
    }

    #[test]
    fn a_surface_seen_at_grazing_incidence_returns_nothing() {
        // Looking along a wall at 80° incidence.
        let wall = {
            let v = vec![Point::new(-2.0, 0.0, -2.0), Point::new(2.0, 0.0, -2.0), Point::new(2.0, 0.0, 2.0), Point::new(-2.0, 0.0, 2.0)];
            TriMesh::new(v, vec![[0, 1, 2], [0, 2, 3]]).unwrap()
        };
        let pose = look_at(&Point::origin(), 1.0, 0.0, 10.0).unwrap();
        let render = render_depth(
            &[&wall],
            &Intrinsics { width: 3, height: 3, fx: 100.0, fy: 100.0, cx: 1.0, cy: 1.0 },
            &pose,
            &SensorNoise::structured_light(),
            2,
        )
        .unwrap();
        assert_eq!(render.image.depth_m[4], 0.0, "the centre pixel meets the wall at 80°");
        let exact = render_depth(
            &[&wall],
            &Intrinsics { width: 3, height: 3, fx: 100.0, fy: 100.0, cx: 1.0, cy: 1.0 },
            &pose,
            &SensorNoise::exact(),
            2,
        )
        .unwrap();
        assert!(exact.image.depth_m[4] > 0.0);
    }

    #[test]
    fn depth_edges_get_flying_pixels_and_the_render_repeats_with_its_seed() {
        let pose = above();
        let step = floor(0.3, 0.2);
        let noise = SensorNoise { noise_scale: 0.0, quantise: false, flying_pixel_probability: 1.0, ..SensorNoise::structured_light() };
        let a = render_depth(&[&floor(4.0, 0.0), &step], &small(), &pose, &noise, 3).unwrap();
        let mixed = a.image.depth_m.iter().filter(|&&z| z > 0.801 && z < 0.999).count();
        assert!(mixed > 10, "{mixed} pixels between the step's 0.8 m and the floor's 1 m");
        let b = render_depth(&[&floor(4.0, 0.0), &step], &small(), &pose, &noise, 3).unwrap();
        assert_eq!(a.image, b.image);
        assert!(a.hit_surface.contains(&Some(1)) && a.hit_surface.contains(&Some(0)));
    }

    #[test]
    fn bad_intrinsics_and_poses_are_refused() {
        let bad = Intrinsics { fx: f64::NAN, ..small() };
        assert!(render_depth(&[&floor(1.0, 0.0)], &bad, &above(), &SensorNoise::exact(), 0).is_err());
        assert!(look_at(&Point::origin(), -1.0, 30.0, 0.0).is_err());
        assert!(look_at(&Point::origin(), 1.0, 90.0, 0.0).is_err());
    }
}
