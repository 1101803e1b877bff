use crate::QualityError;
use nalgebra::{Point3, Vector3};

/// How far a contact normal's length may be from 1 before it is rejected
/// ([`QualityError::NonUnitNormal`]). Normals inside the tolerance are re-normalised exactly;
/// the slack admits normals that went through `f32` storage.
pub const NORMAL_LENGTH_TOLERANCE: f64 = 1e-6;

/// A point contact with Coulomb friction on the object's surface.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Contact {
    /// Where the fingertip touches the object (metres, object frame).
    pub position: Point3<f64>,
    /// The surface's outward unit normal at `position`, as a mesh gives it. The finger pushes
    /// along its negation.
    pub outward_normal: Vector3<f64>,
}

impl Contact {
    /// A contact at `position` with outward unit normal `outward_normal`.
    pub fn new(position: Point3<f64>, outward_normal: Vector3<f64>) -> Self {
        Self { position, outward_normal }
    }
}

/// Which grasp wrench space the hull is built over.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum WrenchSpace {
    /// The convex hull of the union of all cone-edge wrenches: the fingers' normal forces sum
    /// to at most 1 (Ferrari–Canny's usual measure).
    #[default]
    L1,
    /// The Minkowski sum of the per-contact hulls (each including the zero wrench): every
    /// finger's normal force is at most 1 independently.
    LInf,
}

/// Everything besides the contacts that the Ferrari–Canny measure depends on.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct QualityParams {
    /// Coulomb friction coefficient μ > 0.
    pub friction: f64,
    /// Number of edges k ≥ 3 of the linearised friction cone.
    pub cone_edges: usize,
    /// Multiplies torques so they are commensurate with forces: usually 1 over the largest
    /// distance from `center` to the surface (see [`torque_scale_for_surface`]), which makes ε
    /// independent of the object's size.
    pub torque_scale: f64,
    /// The object's centre of mass, about which torques are taken.
    pub center: Point3<f64>,
    /// Which wrench space to measure.
    pub space: WrenchSpace,
}

impl QualityParams {
    /// Default friction of [`QualityParams::new`].
    pub const DEFAULT_FRICTION: f64 = 0.5;
    /// Default number of cone edges of [`QualityParams::new`].
    pub const DEFAULT_CONE_EDGES: usize = 8;

    /// μ = 0.5, 8 cone edges, the L1 space, torques about `center` scaled by `torque_scale`.
    pub fn new(center: Point3<f64>, torque_scale: f64) -> Self {
        Self { friction: Self::DEFAULT_FRICTION, cone_edges: Self::DEFAULT_CONE_EDGES, torque_scale, center, space: WrenchSpace::L1 }
    }

    /// Checks every parameter, naming the first bad one.
    pub fn validate(&self) -> Result<(), QualityError> {
        validate_friction(self.friction)?;
        if self.cone_edges < 3 {
            return Err(QualityError::TooFewConeEdges(self.cone_edges));
        }
        if !(self.torque_scale.is_finite() && self.torque_scale > 0.0) {
            return Err(QualityError::InvalidTorqueScale(self.torque_scale));
        }
        validate_center(&self.center)
    }
}

/// 1 over the largest distance from `center` to any of `surface_points`: the torque scale that
/// makes ε scale invariant (with it a sphere of any radius gets the unit sphere's ε).
pub fn torque_scale_for_surface(center: &Point3<f64>, surface_points: &[Point3<f64>]) -> Result<f64, QualityError> {
    validate_center(center)?;
    let mut radius: f64 = 0.0;
    for p in surface_points {
        if !p.coords.iter().all(|v| v.is_finite()) {
            return Err(QualityError::NoTorqueRadius("a surface point has a non-finite coordinate"));
        }
        radius = radius.max((p - center).norm());
    }
    if surface_points.is_empty() {
        return Err(QualityError::NoTorqueRadius("no surface points given"));
    }
    if radius <= 0.0 {
        return Err(QualityError::NoTorqueRadius("every surface point coincides with the centre"));
    }
    Ok(1.0 / radius)
}

pub(crate) fn validate_friction(mu: f64) -> Result<(), QualityError> {
    if mu.is_finite() && mu > 0.0 {
        Ok(())
    } else {
        Err(QualityError::InvalidFriction(mu))
    }
}

pub(crate) fn validate_center(center: &Point3<f64>) -> Result<(), QualityError> {
    if center.coords.iter().all(|v| v.is_finite()) {
        Ok(())
    } else {
        Err(QualityError::NonFiniteCenter)
    }
}

/// Checks a contact and returns its outward normal re-normalised to exactly unit length.
pub(crate) fn checked_unit_normal(index: usize, contact: &Contact) -> Result<Vector3<f64>, QualityError> {
    if !contact.position.coords.iter().all(|v| v.is_finite()) {
        return Err(QualityError::NonFiniteContact { index, field: "position" });
    }
    let n = contact.outward_normal;
    if !n.iter().all(|v| v.is_finite()) {
        return Err(QualityError::NonFiniteContact { index, field: "outward normal" });
    }
    let length = n.norm();
    if length < 1e-12 {
        return Err(QualityError::ZeroNormal { index, length });
    }
    if (length - 1.0).abs() > NORMAL_LENGTH_TOLERANCE {
        return Err(QualityError::NonUnitNormal { index, length });
    }
    Ok(n / length)
}
