//! Every bad input is a typed error naming the problem.

use affgrasp_quality::{
    ferrari_canny, min_grip_force, ray_shoot, torque_scale_for_surface, Contact, GripForceParams, QualityError, QualityParams, Wrench,
    WrenchSpace, MAX_LINF_POINTS,
};
use nalgebra::{Point3, Vector3};

fn good() -> (Vec<Contact>, QualityParams) {
    let contacts = vec![Contact::new(Point3::new(1.0, 0.0, 0.0), Vector3::x()), Contact::new(Point3::new(-1.0, 0.0, 0.0), -Vector3::x())];
    (contacts, QualityParams::new(Point3::origin(), 1.0))
}

#[test]
fn empty_contacts() {
    let (_, p) = good();
    assert_eq!(ferrari_canny(&[], &p), Err(QualityError::NoContacts));
}

#[test]
fn nan_position_and_normal() {
    let (mut c, p) = good();
    c[1].position.y = f64::NAN;
    assert_eq!(ferrari_canny(&c, &p), Err(QualityError::NonFiniteContact { index: 1, field: "position" }));
    let (mut c, p) = good();
    c[0].outward_normal.z = f64::INFINITY;
    assert_eq!(ferrari_canny(&c, &p), Err(QualityError::NonFiniteContact { index: 0, field: "outward normal" }));
}

#[test]
fn zero_and_non_unit_normals() {
    let (mut c, p) = good();
    c[0].outward_normal = Vector3::zeros();
    assert!(matches!(ferrari_canny(&c, &p), Err(QualityError::ZeroNormal { index: 0, .. })));
    let (mut c, p) = good();
    c[1].outward_normal *= 2.0;
    let err = ferrari_canny(&c, &p).unwrap_err();
    assert_eq!(err, QualityError::NonUnitNormal { index: 1, length: 2.0 });
    assert!(err.to_string().contains("contact 1"));
}

#[test]
fn nearly_unit_normals_are_accepted() {
    let (mut c, p) = good();
    c[0].outward_normal *= 1.0 + 1e-7;
    assert_eq!(ferrari_canny(&c, &p), Ok(0.0));
}

#[test]
fn bad_parameters() {
    let (c, p) = good();
    for mu in [0.0, -0.5, f64::NAN] {
        assert!(matches!(ferrari_canny(&c, &QualityParams { friction: mu, ..p }), Err(QualityError::InvalidFriction(_))));
    }
    assert_eq!(ferrari_canny(&c, &QualityParams { cone_edges: 2, ..p }), Err(QualityError::TooFewConeEdges(2)));
    for s in [0.0, -1.0, f64::INFINITY] {
        assert!(matches!(ferrari_canny(&c, &QualityParams { torque_scale: s, ..p }), Err(QualityError::InvalidTorqueScale(_))));
    }
    let bad_center = QualityParams { center: Point3::new(f64::NAN, 0.0, 0.0), ..p };
    assert_eq!(ferrari_canny(&c, &bad_center), Err(QualityError::NonFiniteCenter));
}

#[test]
fn linf_space_refuses_huge_minkowski_sums() {
    let (c, p) = good();
    let many: Vec<Contact> = c.iter().cycle().take(6).copied().collect();
    let err = ferrari_canny(&many, &QualityParams { space: WrenchSpace::LInf, ..p }).unwrap_err();
    assert_eq!(err, QualityError::TooManyMinkowskiPoints { count: 9usize.pow(6), limit: MAX_LINF_POINTS });
}

#[test]
fn bad_ray_and_wrench_input() {
    let w = vec![Wrench::repeat(1.0)];
    assert_eq!(ray_shoot(&w, &Wrench::zeros()), Err(QualityError::InvalidDirection));
    assert!(matches!(ray_shoot(&[], &Wrench::x()), Err(QualityError::InvalidWrenches(_))));
    let nan = vec![Wrench::repeat(f64::NAN)];
    assert!(matches!(ray_shoot(&nan, &Wrench::x()), Err(QualityError::InvalidWrenches(_))));
}

#[test]
fn bad_torque_scale_input() {
    let c = Point3::origin();
    assert!(matches!(torque_scale_for_surface(&c, &[]), Err(QualityError::NoTorqueRadius(_))));
    assert!(matches!(torque_scale_for_surface(&c, &[c]), Err(QualityError::NoTorqueRadius(_))));
    let s = torque_scale_for_surface(&c, &[Point3::new(0.0, 0.5, 0.0), Point3::new(0.1, 0.0, 0.0)]).unwrap();
    assert_eq!(s, 2.0);
}

#[test]
fn bad_grip_force_input() {
    let (c, _) = good();
    let p = GripForceParams::new(1.0, Point3::origin());
    assert_eq!(min_grip_force(&c, &GripForceParams { mass: 0.0, ..p }), Err(QualityError::InvalidMass(0.0)));
    let g = GripForceParams { gravity: Vector3::new(0.0, f64::NAN, 0.0), ..p };
    assert_eq!(min_grip_force(&c, &g), Err(QualityError::NonFiniteGravity));
    assert_eq!(min_grip_force(&[], &p), Err(QualityError::NoContacts));
    assert!(matches!(min_grip_force(&c, &GripForceParams { friction: -1.0, ..p }), Err(QualityError::InvalidFriction(_))));
}
