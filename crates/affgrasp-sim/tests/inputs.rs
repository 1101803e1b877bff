//! Bad inputs come back as typed errors naming the problem.

use affgrasp_geometry::TriMesh;
use affgrasp_robot::{HandJoints, Sdh};
use affgrasp_sim::{settle, SettleParams, SimError};
use nalgebra::{Isometry3, Point3, Translation3, UnitQuaternion};

fn tetrahedron(scale: f64) -> TriMesh {
    let v = vec![Point3::new(0.0, 0.0, 0.0), Point3::new(scale, 0.0, 0.0), Point3::new(0.0, scale, 0.0), Point3::new(0.0, 0.0, scale)];
    TriMesh::new(v, vec![[0, 2, 1], [0, 1, 3], [0, 3, 2], [1, 2, 3]]).unwrap()
}

fn palm() -> Isometry3<f64> {
    Isometry3::translation(0.0, 0.0, -0.2)
}

fn run(mesh: &TriMesh, palm: &Isometry3<f64>, joints: &HandJoints, params: &SettleParams) -> Result<(), SimError> {
    let sdh = Sdh::new().unwrap();
    settle(&sdh, mesh, palm, joints, params).map(|_| ())
}

#[test]
fn non_finite_pose_or_joints_are_rejected() {
    let mesh = tetrahedron(0.05);
    let params = SettleParams::default();
    let nan_translation = Isometry3::from_parts(Translation3::new(f64::NAN, 0.0, 0.0), UnitQuaternion::identity());
    let err = run(&mesh, &nan_translation, &HandJoints::default(), &params).unwrap_err();
    assert!(matches!(err, SimError::NonFinite { what: "palm pose", .. }), "{err}");
    let nan_rotation = Isometry3::from_parts(
        Translation3::new(0.0, 0.0, 0.0),
        UnitQuaternion::new_unchecked(nalgebra::Quaternion::new(f64::NAN, 0.0, 0.0, 0.0)),
    );
    assert!(matches!(run(&mesh, &nan_rotation, &HandJoints::default(), &params), Err(SimError::NonFinite { .. })));
    let joints = HandJoints { swivel: 0.1, flexion: [[0.0, f64::INFINITY], [0.0, 0.0], [0.0, 0.0]] };
    let err = run(&mesh, &palm(), &joints, &params).unwrap_err();
    assert!(matches!(err, SimError::NonFinite { what: "hand joint", .. }), "{err}");
    assert!(err.to_string().contains("entry 2"), "{err}");
}

#[test]
fn joints_outside_the_limits_are_rejected() {
    let joints = HandJoints { swivel: 2.5, flexion: [[0.0; 2]; 3] };
    let err = run(&tetrahedron(0.05), &palm(), &joints, &SettleParams::default()).unwrap_err();
    assert!(matches!(err, SimError::Robot(_)), "{err}");
    assert!(err.to_string().contains("sdh_knuckle_joint"), "{err}");
}

#[test]
fn invalid_parameters_are_rejected_by_name() {
    let base = SettleParams::default();
    assert!(base.validate().is_ok());
    let cases = [
        ("timestep_s", SettleParams { timestep_s: 0.0, ..base }),
        ("timestep_s", SettleParams { timestep_s: 0.1, ..base }),
        ("density", SettleParams { density: -1.0, ..base }),
        ("friction", SettleParams { friction: f64::NAN, ..base }),
        ("max_drift_m", SettleParams { max_drift_m: f64::INFINITY, ..base }),
        ("max_rotation_deg", SettleParams { max_rotation_deg: 270.0, ..base }),
        ("squeeze_rad", SettleParams { squeeze_rad: -0.1, ..base }),
        ("solver_iterations", SettleParams { solver_iterations: 0, ..base }),
        ("decomposition_resolution", SettleParams { decomposition_resolution: 1, ..base }),
        ("max_convex_parts", SettleParams { max_convex_parts: 0, ..base }),
        ("timestep_s", SettleParams { timestep_s: 1e-7, ..base }),
    ];
    for (name, params) in cases {
        match params.validate() {
            Err(SimError::InvalidParam { name: got, .. }) => assert_eq!(got, name),
            other => panic!("{name}: expected InvalidParam, got {other:?}"),
        }
        assert!(matches!(run(&tetrahedron(0.05), &palm(), &HandJoints::default(), &params), Err(SimError::InvalidParam { .. })));
    }
}

#[test]
fn flat_and_tiny_meshes_are_degenerate() {
    let flat = TriMesh::new(
        vec![Point3::new(0.0, 0.0, 0.0), Point3::new(0.1, 0.0, 0.0), Point3::new(0.0, 0.1, 0.0), Point3::new(0.1, 0.1, 0.0)],
        vec![[0, 1, 2], [1, 3, 2]],
    )
    .unwrap();
    let err = run(&flat, &palm(), &HandJoints::default(), &SettleParams::default()).unwrap_err();
    assert!(matches!(err, SimError::DegenerateMesh { .. }), "{err}");
    let tiny = tetrahedron(1e-5);
    assert!(matches!(run(&tiny, &palm(), &HandJoints::default(), &SettleParams::default()), Err(SimError::DegenerateMesh { .. })));
}
