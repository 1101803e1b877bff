//! Collision distances on constructed cases: separated (positive) and penetrating (negative).

use affgrasp_geometry::TriMesh;
use affgrasp_robot::collision::SDH_ALLOWED_PAIRS;
use affgrasp_robot::{CollisionModel, HandJoints, Kr5Arm, ObjectCollider, Sdh};
use nalgebra::Isometry3;
use std::f64::consts::FRAC_PI_2;

/// An axis-aligned cube of half-size `h` centred at the origin, outward-facing triangles.
fn cube(h: f64) -> TriMesh {
    TriMesh::cuboid([h; 3]).unwrap()
}

const THUMB_DISTAL_INNER_X: f64 = -0.03811 + 0.0145;

#[test]
fn cube_between_open_fingers_is_separated_from_the_thumb_pad() {
    let sdh = Sdh::new().unwrap();
    let collision = CollisionModel::new(sdh.model(), &SDH_ALLOWED_PAIRS);
    let poses = sdh.link_poses(&Isometry3::identity(), &HandJoints::default()).unwrap();
    // Cube x ∈ [-0.0195, 0.0005]: 0.0041 m from the thumb's distal box, farther from the fingers.
    let pose = Isometry3::translation(-0.0095, 0.0, 0.215);
    let expected = -0.0195 - THUMB_DISTAL_INNER_X;
    for object in [ObjectCollider::convex_hull(&cube(0.01), pose).unwrap(), ObjectCollider::from_mesh(&cube(0.01), pose).unwrap()] {
        let p = collision.object_distance(&poses, &object, &[]).unwrap().unwrap();
        assert!((p.distance - expected).abs() < 1e-5, "{p:?}");
        assert_eq!(p.link, "sdh_thumb_distal");
    }
}

#[test]
fn cube_pushed_into_the_thumb_pad_has_negative_distance() {
    let sdh = Sdh::new().unwrap();
    let collision = CollisionModel::new(sdh.model(), &SDH_ALLOWED_PAIRS);
    let poses = sdh.link_poses(&Isometry3::identity(), &HandJoints::default()).unwrap();
    // Cube x ∈ [-0.035, -0.015] overlaps the thumb's distal box (x ≤ -0.0236) by 0.0114 m.
    let pose = Isometry3::translation(-0.025, 0.0, 0.215);
    let hull = ObjectCollider::convex_hull(&cube(0.01), pose).unwrap();
    let p = collision.object_distance(&poses, &hull, &["sdh_thumb_distal"]).unwrap().unwrap();
    assert!((p.distance - (THUMB_DISTAL_INNER_X - (-0.035))).abs() < 1e-4 || (p.distance + 0.0114).abs() < 1e-4, "{p:?}");
    assert!(p.distance < 0.0);
    let mesh = ObjectCollider::from_mesh(&cube(0.01), pose).unwrap();
    assert!(collision.object_distance(&poses, &mesh, &[]).unwrap().unwrap().distance < 0.0);
}

#[test]
fn link_wholly_inside_a_closed_mesh_counts_as_penetrating() {
    let sdh = Sdh::new().unwrap();
    let collision = CollisionModel::new(sdh.model(), &SDH_ALLOWED_PAIRS);
    let poses = sdh.link_poses(&Isometry3::identity(), &HandJoints::default()).unwrap();
    let object = ObjectCollider::from_mesh(&cube(0.5), Isometry3::identity()).unwrap();
    let p = collision.object_distance(&poses, &object, &["sdh_thumb_distal"]).unwrap().unwrap();
    assert!(p.distance < 0.0, "{p:?}");
}

#[test]
fn open_hand_is_free_of_self_collision_and_crossed_fingers_are_not() {
    let sdh = Sdh::new().unwrap();
    let collision = CollisionModel::new(sdh.model(), &SDH_ALLOWED_PAIRS);
    let open = sdh.link_poses(&Isometry3::identity(), &HandJoints::default()).unwrap();
    let free = collision.self_collision(&open).unwrap().unwrap();
    assert!(free.distance > 0.0, "{free:?}");
    // Fingers 1 and 2 face each other (swivel π/2) and both fold 90°: they pass through each other.
    let mut joints = HandJoints { swivel: FRAC_PI_2, ..Default::default() };
    joints.flexion[0][0] = FRAC_PI_2;
    joints.flexion[1][0] = FRAC_PI_2;
    let crossed = sdh.link_poses(&Isometry3::identity(), &joints).unwrap();
    let hit = collision.self_collision(&crossed).unwrap().unwrap();
    assert!(hit.distance < 0.0, "{hit:?}");
    let pair = [hit.link.as_str(), hit.other_link.as_deref().unwrap()];
    assert!(pair.iter().any(|l| l.starts_with("sdh_finger_1")) && pair.iter().any(|l| l.starts_with("sdh_finger_2")), "{pair:?}");
}

#[test]
fn arm_at_zero_is_above_the_table_and_free_of_self_collision() {
    let arm = Kr5Arm::new().unwrap();
    let collision = CollisionModel::new(arm.model(), &SDH_ALLOWED_PAIRS);
    let poses = arm.link_poses(&[0.0; 6], &HandJoints::default()).unwrap();
    let table = collision.table_distance(&poses, 0.0, &["kr5_base_link"]).unwrap().unwrap();
    // The rotating column (link 1) starts 0.10 m above the floor plate.
    assert!((table.distance - 0.10).abs() < 1e-5, "{table:?}");
    assert_eq!(table.link, "kr5_link_1");
    let free = collision.self_collision(&poses).unwrap().unwrap();
    assert!(free.distance > 0.0, "{free:?}");
}

#[test]
fn arm_bent_down_goes_through_the_table() {
    let arm = Kr5Arm::new().unwrap();
    let collision = CollisionModel::new(arm.model(), &SDH_ALLOWED_PAIRS);
    // A2 = 90°: the upper arm lies forward at shoulder height and the forearm points down.
    let poses = arm.link_poses(&[0.0, FRAC_PI_2, 0.0, 0.0, 0.0, 0.0], &HandJoints::default()).unwrap();
    let table = collision.table_distance(&poses, 0.0, &["kr5_base_link"]).unwrap().unwrap();
    assert!(table.distance < -0.1, "{table:?}");
    assert!(table.link.starts_with("sdh_"), "{table:?}");
}

#[test]
fn wrong_number_of_poses_is_rejected() {
    let sdh = Sdh::new().unwrap();
    let collision = CollisionModel::new(sdh.model(), &SDH_ALLOWED_PAIRS);
    assert!(collision.self_collision(&[Isometry3::identity()]).is_err());
}
