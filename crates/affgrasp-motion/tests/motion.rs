//! The motion planner on a box resting on the table: every path it returns is checked by an
//! independent dense resampling against the robot's general collision queries (not the planner's
//! own checker), the same seed gives the same path, and a box obstacle is gone around.

use affgrasp_geometry::TriMesh;
use affgrasp_motion::{plan_motion, ArmMotion, MotionOutcome, MotionParams, MotionRequest, PathPhase};
use affgrasp_robot::collision::KR5_SDH_ALLOWED_PAIRS;
use affgrasp_robot::{ArmPhase, ArmScene, BoxObstacle, CollisionModel, HandJoints, Kr5Arm, ObjectCollider, Workcell};
use nalgebra::{Isometry3, UnitQuaternion, Vector3};

struct Setup {
    arm: Kr5Arm,
    cell: Workcell,
    object: TriMesh,
    object_pose: Isometry3<f64>,
    palm: Isometry3<f64>,
    hand: HandJoints,
}

/// A 6 × 6 × 10 cm box at the workcell's default spot and a palm 35 cm above its centre
/// pointing down (the straight SDH fingers then end above the box).
fn setup() -> Setup {
    let cell = Workcell::bundled().unwrap();
    let arm = Kr5Arm::new().unwrap();
    let object = TriMesh::cuboid([0.03, 0.03, 0.05]).unwrap();
    let object_pose = cell.object_pose(&cell.default_object, object.vertices()).unwrap();
    let palm = Isometry3::from_parts(
        (object_pose.translation.vector + Vector3::new(0.0, 0.0, 0.35)).into(),
        UnitQuaternion::from_axis_angle(&Vector3::x_axis(), std::f64::consts::PI),
    );
    Setup { arm, cell, object, object_pose, palm, hand: HandJoints::default() }
}

fn plan(s: &Setup, obstacles: &[BoxObstacle], seed: u64) -> ArmMotion {
    let scene = ArmScene::new(&s.arm, &s.cell, &s.object, s.object_pose, obstacles).unwrap();
    let grasp_configurations = scene.reach(&s.palm, &s.hand, ArmPhase::Grasp, 0.0, &s.cell.home_joints_rad).unwrap();
    assert!(!grasp_configurations.is_empty());
    let request = MotionRequest {
        scene: &scene,
        home: s.cell.home_joints_rad,
        palm: s.palm,
        retreat_m: 0.10,
        grasp_configurations,
        hand_open: s.hand,
        hand_closed: s.hand,
    };
    match plan_motion(&request, &MotionParams { seed, ..MotionParams::default() }).unwrap() {
        MotionOutcome::Planned(m) => *m,
        MotionOutcome::Failed(f) => panic!("no motion: {f}"),
    }
}

/// Resamples every segment so that no joint moves more than 0.01 rad and no link origin more
/// than 5 mm between samples, and checks each sample against the table plane, the obstacles,
/// the object and the robot itself with `CollisionModel`'s general queries.
fn assert_densely_collision_free(s: &Setup, motion: &ArmMotion, obstacles: &[BoxObstacle]) {
    let model = CollisionModel::new(s.arm.model(), &KR5_SDH_ALLOWED_PAIRS);
    let object = ObjectCollider::from_mesh(&s.object, s.object_pose).unwrap();
    let boxes: Vec<ObjectCollider> = obstacles
        .iter()
        .map(|b| {
            let h = b.half_extents;
            ObjectCollider::convex_hull(&TriMesh::cuboid([h.x, h.y, h.z]).unwrap(), b.pose).unwrap()
        })
        .collect();
    let limits = s.arm.arm_limits();
    let with_shapes = || s.arm.model().links().iter().filter(|l| !l.collision.is_empty()).map(|l| l.name.as_str());
    let every_link: Vec<&str> = with_shapes().collect();
    let not_distal: Vec<&str> = with_shapes().filter(|n| !n.ends_with("_distal")).collect();
    let mut samples = 0;
    let points = motion.trajectory.points();
    for (k, w) in points.windows(2).enumerate() {
        let phase = motion.phases[k + 1];
        let (a, b) = (w[0].joints, w[1].joints);
        let mut n = ((0..6).map(|i| (b[i] - a[i]).abs()).fold(0.0, f64::max) / 0.01).ceil().max(1.0) as usize;
        // Refine until no link origin moves more than 5 mm between two samples.
        let at = |s_: f64| -> [f64; 6] { std::array::from_fn(|i| a[i] + (b[i] - a[i]) * s_) };
        loop {
            let moved = (0..n).any(|j| {
                let p = s.arm.link_poses(&at(j as f64 / n as f64), &s.hand).unwrap();
                let q = s.arm.link_poses(&at((j + 1) as f64 / n as f64), &s.hand).unwrap();
                p.iter().zip(&q).any(|(x, y)| (x.translation.vector - y.translation.vector).norm() > 0.005)
            });
            if !moved {
                break;
            }
            n *= 2;
        }
        for j in 0..=n {
            let q = at(j as f64 / n as f64);
            for (i, v) in q.iter().enumerate() {
                assert!(*v >= limits[i].0 && *v <= limits[i].1, "A{} = {v} beyond its limits", i + 1);
            }
            let poses = s.arm.link_poses(&q, &s.hand).unwrap();
            // Lines may touch by the planner's 1 mm tolerance; transit keeps clear.
            let floor = if phase == PathPhase::Transit { 0.0 } else { -0.001 - 1e-6 };
            let table = model.table_distance(&poses, s.cell.table_top_z(), &["kr5_base_link", "kr5_link_1"]).unwrap().unwrap();
            assert!(table.distance >= floor, "segment {k} sample {j}: {table:?}");
            for o in &boxes {
                let d = model.object_distance(&poses, o, &[]).unwrap().unwrap();
                assert!(d.distance >= floor, "segment {k} sample {j} meets the obstacle: {d:?}");
            }
            // In transit nothing touches the object; on the way in only the pads may; lifting, it moves with the hand.
            let near_object = match phase {
                PathPhase::Transit => Some(&every_link),
                PathPhase::Approach => Some(&not_distal),
                PathPhase::Lift => None,
            };
            if let Some(links) = near_object {
                let d = model.object_distance(&poses, &object, links).unwrap().unwrap();
                assert!(d.distance >= floor, "segment {k} sample {j} meets the object: {d:?}");
            }
            if let Some(d) = model.self_collision(&poses).unwrap() {
                assert!(d.distance >= floor, "segment {k} sample {j}: {d:?}");
            }
            samples += 1;
        }
    }
    assert!(samples > 100, "{samples} samples");
}

#[test]
fn every_returned_path_is_collision_free_and_within_the_limits_when_densely_resampled() {
    let s = setup();
    let motion = plan(&s, &[], 0);
    assert_eq!(motion.trajectory.points()[0].joints, s.cell.home_joints_rad, "starts at home");
    assert_eq!(*motion.phases.last().unwrap(), PathPhase::Lift);
    assert!(motion.phases.contains(&PathPhase::Approach));
    assert_densely_collision_free(&s, &motion, &[]);
    // The pre-grasp is 10 cm back along −e, i.e. 10 cm above the grasp for this palm.
    let pre = s.arm.palm_pose(&motion.pregrasp_joints).unwrap();
    assert!((pre.translation.vector - s.palm.translation.vector - Vector3::new(0.0, 0.0, 0.10)).norm() < 1e-4);
    let end = s.arm.palm_pose(&motion.trajectory.points().last().unwrap().joints).unwrap();
    assert!((end.translation.vector - s.palm.translation.vector - Vector3::new(0.0, 0.0, 0.10)).norm() < 1e-4, "lifted 10 cm");
}

#[test]
fn the_same_seed_gives_the_same_path() {
    let s = setup();
    let obstacle = wall(&s);
    let (a, b) = (plan(&s, &[obstacle], 5), plan(&s, &[obstacle], 5));
    assert!(a.rrt_samples > 0, "the RRT ran");
    assert_eq!((&a.trajectory, &a.phases, a.grasp, a.rrt_samples), (&b.trajectory, &b.phases, b.grasp, b.rrt_samples));
    let other = plan(&s, &[obstacle], 6);
    assert_ne!(a.trajectory, other.trajectory, "another seed, another path");
}

/// A wall between home and the pre-grasp: a thin box standing on the table under the hand's
/// straight way from home.
fn wall(s: &Setup) -> BoxObstacle {
    let home_palm = s.arm.palm_pose(&s.cell.home_joints_rad).unwrap().translation.vector;
    let x = 0.5 * (home_palm.x + s.palm.translation.x);
    BoxObstacle { pose: Isometry3::translation(x, 0.0, 0.2), half_extents: Vector3::new(0.01, 0.3, 0.2) }
}

#[test]
fn a_box_obstacle_on_the_table_is_gone_around() {
    let s = setup();
    let direct = plan(&s, &[], 0);
    let obstacle = wall(&s);
    let around = plan(&s, &[obstacle], 0);
    assert!(around.rrt_samples > 0, "the straight way from home is blocked");
    assert!(around.trajectory.length_rad() > direct.trajectory.length_rad());
    assert_densely_collision_free(&s, &around, &[obstacle]);
}

#[test]
fn lever_arms_bound_every_link_corner() {
    // Turning one axis by δ moves no corner of any collision shape further than LEVER_ARM_M · δ.
    use rand::{Rng, SeedableRng};
    let arm = Kr5Arm::new().unwrap();
    let limits = arm.arm_limits();
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(3);
    let corners = |q: &[f64; 6], hand: &HandJoints| -> Vec<nalgebra::Point3<f64>> {
        let poses = arm.link_poses(q, hand).unwrap();
        arm.model()
            .links()
            .iter()
            .enumerate()
            .flat_map(|(i, l)| {
                let pose = poses[i];
                l.collision.iter().flat_map(move |c| c.box_corners().map(move |p| pose * p))
            })
            .collect()
    };
    let delta = 1e-4;
    for _ in 0..300 {
        let q: [f64; 6] = std::array::from_fn(|i| rng.random_range(limits[i].0 + delta..limits[i].1 - delta));
        let hand =
            HandJoints::from_array(std::array::from_fn(|k| if k == 0 { rng.random_range(0.0..1.5) } else { rng.random_range(-0.5..1.0) }));
        let before = corners(&q, &hand);
        for axis in 0..6 {
            let mut moved = q;
            moved[axis] += delta;
            let after = corners(&moved, &hand);
            let worst = before.iter().zip(&after).map(|(a, b)| (a - b).norm()).fold(0.0, f64::max);
            assert!(worst <= affgrasp_motion::LEVER_ARM_M[axis] * delta * 1.001, "A{}: {} m per rad", axis + 1, worst / delta);
        }
    }
}
