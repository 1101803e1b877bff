//! Sampling and partial views.
mod common;

use affgrasp_geometry::parry_bridge::{point_to_parry, trimesh_to_parry};
use affgrasp_geometry::{partial_view, sample_surface, viewpoint_on_sphere, CameraParams, Vector};
use common::cube;
use parry3d::query::PointQuery;
use proptest::prelude::*;

#[test]
fn samples_lie_on_the_surface_with_outward_normals() {
    let mesh = cube([0.05, 0.03, 0.02]);
    let s = sample_surface(&mesh, 2000, 7).unwrap();
    let normals = s.cloud.normals().unwrap();
    for (p, n) in s.cloud.points().iter().zip(normals) {
        let on_face = (p.x.abs() - 0.05).abs() < 1e-12 || (p.y.abs() - 0.03).abs() < 1e-12 || (p.z.abs() - 0.02).abs() < 1e-12;
        assert!(on_face, "{p:?} is not on the box surface");
        assert!(p.coords.dot(n) > 0.0, "normal {n:?} at {p:?} is not outward");
    }
    // Area weighting: the ±z faces hold 0.1·0.06·2 / total of the area.
    let total = 2.0 * (0.1 * 0.06 + 0.1 * 0.04 + 0.06 * 0.04);
    let share = s.cloud.points().iter().filter(|p| (p.z.abs() - 0.02).abs() < 1e-12).count() as f64 / 2000.0;
    assert!((share - 2.0 * 0.1 * 0.06 / total).abs() < 0.04, "z-face share {share}");
    assert_eq!(sample_surface(&mesh, 2000, 7).unwrap().cloud, s.cloud, "same seed, same samples");
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(24))]

    /// A partial view is a subset of the visible surface: every point lies on the mesh and the
    /// segment from the camera to it crosses no other surface.
    #[test]
    fn partial_view_is_a_subset_of_the_visible_surface(seed in 0u64..10_000, hx in 0.02..0.2f64, hy in 0.02..0.2f64, hz in 0.01..0.1f64) {
        let mesh = cube([hx, hy, hz]);
        let dir = viewpoint_on_sphere(seed);
        let view = partial_view(&mesh, &dir, &CameraParams { resolution: 48, ..Default::default() }, seed).unwrap();
        let shape = trimesh_to_parry(&mesh).unwrap();
        let tol = 1e-5 * (hx.max(hy).max(hz));
        for (p, n) in view.cloud.points().iter().zip(view.cloud.normals().unwrap()) {
            let d = shape.distance_to_local_point(point_to_parry(p), false) as f64;
            prop_assert!(d < tol.max(1e-6), "point {:?} is {} m off the surface", p, d);
            // Visible: the camera is on the outer side of the face it was seen on.
            prop_assert!((view.camera - p).dot(n) > 0.0);
            // Nothing in between: along the segment camera → p, the first hit is p itself.
            let seg: Vector = p - view.camera;
            let ray = parry3d::query::Ray::new(point_to_parry(&view.camera), affgrasp_geometry::parry_bridge::vector_to_parry(&seg.normalize()));
            let toi = parry3d::query::RayCast::cast_local_ray(&shape, &ray, 10.0, false).unwrap() as f64;
            prop_assert!((toi - seg.norm()).abs() < tol.max(1e-6) * 10.0);
        }
        // The box lies inside the camera's field of view, so some of it is always seen (and the
        // checks above ran on at least one point).
        prop_assert!(!view.cloud.is_empty());
    }
}

#[test]
fn depth_noise_moves_points_and_is_seeded() {
    let mesh = cube([0.05, 0.05, 0.05]);
    let dir = Vector::new(1.0, 0.5, 0.3);
    let noisy = CameraParams { resolution: 32, depth_noise_std: 0.001, ..Default::default() };
    let a = partial_view(&mesh, &dir, &noisy, 1).unwrap();
    let b = partial_view(&mesh, &dir, &noisy, 1).unwrap();
    let exact = partial_view(&mesh, &dir, &CameraParams { resolution: 32, ..Default::default() }, 1).unwrap();
    assert_eq!(a.cloud, b.cloud);
    assert_ne!(a.cloud, exact.cloud);
    assert!(partial_view(&mesh, &Vector::zeros(), &noisy, 1).is_err());
}
