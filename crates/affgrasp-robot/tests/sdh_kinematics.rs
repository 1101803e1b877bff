//! SDH forward kinematics against hand-computed positions from the reference table.

use affgrasp_robot::{Finger, HandJoints, RobotError, Sdh};
use nalgebra::{Isometry3, Point3, Vector3};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use std::f64::consts::{FRAC_PI_2, FRAC_PI_3};

/// Palm z of the finger bases, knuckle → proximal axis, proximal → distal axis (reference table).
const BASE_Z: f64 = 0.0745;
const PROXIMAL_OFFSET: f64 = 0.0165;
const DISTAL_OFFSET: f64 = 0.0865;
/// Our pad contact point in the distal frame: on the inner face (half the 0.029 m thickness), one
/// half thickness below the tip end at 0.0685.
const PAD_X: f64 = 0.0145;
const PAD_Z: f64 = 0.0685 - 0.005;

fn close(a: &Point3<f64>, b: &Point3<f64>) -> bool {
    (a - b).norm() < 1e-9
}

#[test]
fn loads_with_seven_dofs_and_reference_masses() {
    let sdh = Sdh::new().unwrap();
    assert_eq!(sdh.model().dof_count(), 7);
    assert!((sdh.model().total_mass() - (1.0288 + 3.0 * (0.047 + 0.167 + 0.0929))).abs() < 1e-9);
}

#[test]
fn fingertip_height_at_zero_is_sum_of_offsets_plus_pad() {
    let sdh = Sdh::new().unwrap();
    let frames = sdh.contact_frames(&HandJoints::default()).unwrap();
    let height = BASE_Z + PROXIMAL_OFFSET + DISTAL_OFFSET + PAD_Z;
    assert!((height - 0.241).abs() < 1e-12);
    let thumb = frames[Finger::Thumb.index()];
    assert!(close(&Point3::from(thumb.translation.vector), &Point3::new(-0.03811 + PAD_X, 0.0, height)));
    assert!((thumb.rotation * Vector3::z() - Vector3::x()).norm() < 1e-9, "thumb pad faces +x");
    let one = frames[Finger::One.index()];
    assert!(close(&Point3::from(one.translation.vector), &Point3::new(0.01905 - PAD_X, 0.033, height)));
    assert!((one.rotation * Vector3::z() + Vector3::x()).norm() < 1e-9, "finger 1 pad faces -x at swivel 0");
    let two = frames[Finger::Two.index()];
    assert!(close(&Point3::from(two.translation.vector), &Point3::new(0.01905 - PAD_X, -0.033, height)));
}

#[test]
fn thumb_bent_ninety_degrees_points_its_pad_down() {
    let sdh = Sdh::new().unwrap();
    let mut joints = HandJoints::default();
    joints.flexion[Finger::Thumb.index()] = [FRAC_PI_2, 0.0];
    let frames = sdh.contact_frames(&joints).unwrap();
    let thumb = frames[Finger::Thumb.index()];
    let axis_height = BASE_Z + PROXIMAL_OFFSET;
    let expected = Point3::new(-0.03811 + DISTAL_OFFSET + PAD_Z, 0.0, axis_height - PAD_X);
    assert!(close(&Point3::from(thumb.translation.vector), &expected));
    assert!((thumb.rotation * Vector3::z() + Vector3::z()).norm() < 1e-9);
}

#[test]
fn centric_swivel_puts_every_flexion_plane_through_the_palm_axis() {
    let sdh = Sdh::new().unwrap();
    let joints = HandJoints { swivel: FRAC_PI_3, ..Default::default() };
    let contacts = sdh.contacts(&joints);
    for finger in Finger::ALL {
        let c = contacts[finger.index()];
        // The pad normal is horizontal and points at the palm axis (x = y = 0).
        let radial = Vector3::new(-c.position.x, -c.position.y, 0.0).normalize();
        // The reference's rounded base positions (0.01905, 0.033) sit 1.5e-4 rad off exact 60°.
        assert!((c.normal.into_inner() - radial).norm() < 1e-3, "{finger:?}");
    }
}

#[test]
fn finger_two_swivel_mimics_the_knuckle() {
    let sdh = Sdh::new().unwrap();
    let joints = HandJoints { swivel: 0.7, ..Default::default() };
    let q = sdh.model_q(&joints);
    let values = sdh.model().joint_values(&q).unwrap();
    let knuckle = sdh.model().joint_index("sdh_knuckle_joint").unwrap();
    let mimic = sdh.model().joint_index("sdh_finger_2_swivel_joint").unwrap();
    assert_eq!(values[knuckle], 0.7);
    assert_eq!(values[mimic], 0.7);
    // Mirror symmetry about the palm xz plane: finger 2 is finger 1 reflected in y.
    let c = sdh.contacts(&joints);
    let (a, b) = (c[0].position, c[1].position);
    assert!((a.x - b.x).abs() < 1e-12 && (a.y + b.y).abs() < 1e-12 && (a.z - b.z).abs() < 1e-12);
}

#[test]
fn closed_form_contacts_match_urdf_forward_kinematics() {
    let sdh = Sdh::new().unwrap();
    let mut rng = ChaCha8Rng::seed_from_u64(7);
    for _ in 0..200 {
        let mut a = [0.0; 7];
        a[0] = rng.random_range(0.0..FRAC_PI_2);
        for v in &mut a[1..] {
            *v = rng.random_range(-FRAC_PI_2..FRAC_PI_2);
        }
        let joints = HandJoints::from_array(a);
        let frames = sdh.contact_frames(&joints).unwrap();
        let fast = sdh.contacts(&joints);
        for i in 0..3 {
            assert!((frames[i].translation.vector - fast[i].position.coords).norm() < 1e-12);
            assert!((frames[i].rotation * Vector3::z() - fast[i].normal.into_inner()).norm() < 1e-12);
        }
    }
}

#[test]
fn out_of_limit_joints_are_rejected() {
    let sdh = Sdh::new().unwrap();
    let joints = HandJoints { swivel: -0.1, ..Default::default() };
    assert!(matches!(sdh.contact_frames(&joints), Err(RobotError::JointOutOfLimits { .. })));
    let clamped = sdh.clamp(&joints);
    assert_eq!(clamped.swivel, 0.0);
}

#[test]
fn approach_axis_is_palm_z() {
    let pose = Isometry3::new(Vector3::new(0.1, 0.2, 0.3), Vector3::new(FRAC_PI_2, 0.0, 0.0));
    let e = Sdh::approach_axis(&pose);
    assert!((e.into_inner() - Vector3::new(0.0, -1.0, 0.0)).norm() < 1e-12);
}

#[test]
fn finger_two_not_mirroring_finger_one_is_a_structure_error() {
    // The fingertip IK relies on finger 2 mirroring finger 1 in the thumb's flexion plane.
    let urdf = affgrasp_robot::bundled::SDH_URDF.replace(
        r#"<origin xyz="0.019050000000000001 -0.033000000000000002 0.074499999999999997" rpy="0 0 3.1415926535897931"/>"#,
        r#"<origin xyz="0.019050000000000001 -0.030000000000000000 0.074499999999999997" rpy="0 0 3.1415926535897931"/>"#,
    );
    assert_ne!(urdf, affgrasp_robot::bundled::SDH_URDF, "the finger 2 knuckle origin was moved");
    let model = affgrasp_robot::KinematicModel::from_urdf_str(&urdf, "moved finger 2").unwrap();
    let err = Sdh::from_model(model).unwrap_err();
    assert!(matches!(err, RobotError::Structure { ref reason, .. } if reason.contains("mirror")), "{err}");
}

/// The flexion loads are the Jacobian transpose: by virtual work the torque a force f at the
/// contact needs about a joint is f · ∂p/∂q, compared here with finite differences of the
/// contact point over random configurations; the limits are the URDF's efforts (SDH data).
#[test]
fn flexion_loads_are_the_contact_jacobian_transpose_with_the_sdh_torques() {
    let sdh = Sdh::new().unwrap();
    let mut rng = ChaCha8Rng::seed_from_u64(17);
    let h = 1e-6;
    for _ in 0..50 {
        let mut q = [0.0; 7];
        q[0] = rng.random_range(0.0..FRAC_PI_2);
        for v in q.iter_mut().skip(1) {
            *v = rng.random_range(-1.2..1.2);
        }
        let joints = HandJoints::from_array(q);
        let loads = sdh.flexion_loads(&joints);
        let force = Vector3::new(rng.random_range(-5.0..5.0), rng.random_range(-5.0..5.0), rng.random_range(-5.0..5.0));
        for finger in Finger::ALL {
            let i = finger.index();
            for k in 0..2 {
                let (mut plus, mut minus) = (q, q);
                plus[1 + 2 * i + k] += h;
                minus[1 + 2 * i + k] -= h;
                let dp = (sdh.contacts(&HandJoints::from_array(plus))[i].position
                    - sdh.contacts(&HandJoints::from_array(minus))[i].position)
                    / (2.0 * h);
                let torque = loads[i][k].lever.dot(&force);
                assert!((torque - dp.dot(&force)).abs() < 1e-6, "{finger:?} joint {k}: {torque} vs {}", dp.dot(&force));
                let expected = if k == 0 { 2.1 } else { 1.4 };
                assert_eq!(loads[i][k].max_torque, Some(expected));
            }
        }
    }
}
