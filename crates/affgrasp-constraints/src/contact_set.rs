//! The contact constraint O_t = {p ∈ O | A_t(p)·ψ(t, c) = 0} (Eq. 2).

use crate::{psi, ConstraintError, Preference};
use affgrasp_core::{ObjectClass, Task};
use nalgebra::Point3;

/// When a contact set is too small to grasp.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ContactSetLimits {
    /// Fewest allowed points: one per fingertip.
    pub min_points: usize,
    /// Smallest allowed extent (the longest side of the allowed points' bounding box), metres.
    pub min_extent: f64,
}

impl ContactSetLimits {
    /// The Schunk SDH: three fingertips, so at least 3 points, spread over at least 1 cm
    /// (below that the 29 mm wide fingertips cannot reach separate contacts).
    pub const SDH: ContactSetLimits = ContactSetLimits { min_points: 3, min_extent: 0.01 };
}

impl Default for ContactSetLimits {
    fn default() -> Self {
        Self::SDH
    }
}

/// A checked contact set O_t.
#[derive(Debug, Clone, PartialEq)]
pub struct ContactSet {
    /// Indices into the cloud of the points the fingertips may touch, ascending.
    pub indices: Vec<usize>,
    /// The longest side of their axis-aligned bounding box, metres.
    pub extent: f64,
}

/// The indices of the points the fingertips may touch (Eq. 2): every point when ψ = 0, the
/// points with A_t(p) = false when ψ = −1. `affords[i]` is A_t at point i.
pub fn allowed_points(task: Task, class: ObjectClass, affords: &[bool]) -> Result<Vec<usize>, ConstraintError> {
    Ok(match psi(task, class)? {
        Preference::Neutral => (0..affords.len()).collect(),
        Preference::Avoid => affords.iter().enumerate().filter(|(_, &a)| !a).map(|(i, _)| i).collect(),
    })
}

/// O_t for the cloud `points` with affordance predicate `affords`, checked against `limits`:
/// an error when it is empty, has fewer than `min_points` points, or spans less than
/// `min_extent`.
pub fn contact_set(
    task: Task,
    class: ObjectClass,
    affords: &[bool],
    points: &[Point3<f64>],
    limits: &ContactSetLimits,
) -> Result<ContactSet, ConstraintError> {
    if limits.min_points == 0 {
        return Err(ConstraintError::InvalidLimits("min_points must be at least 1"));
    }
    if !(limits.min_extent.is_finite() && limits.min_extent >= 0.0) {
        return Err(ConstraintError::InvalidLimits("min_extent must be finite and non-negative"));
    }
    if affords.len() != points.len() {
        return Err(ConstraintError::LengthMismatch { affords: affords.len(), points: points.len() });
    }
    if let Some(index) = points.iter().position(|p| !p.coords.iter().all(|v| v.is_finite())) {
        return Err(ConstraintError::NonFinitePoint { index });
    }
    let indices = allowed_points(task, class, affords)?;
    if indices.is_empty() {
        return Err(ConstraintError::EmptyContactSet { class, task });
    }
    if indices.len() < limits.min_points {
        return Err(ConstraintError::TooFewContactPoints { found: indices.len(), min: limits.min_points });
    }
    let first = points[indices[0]].coords;
    let (lo, hi) = indices.iter().fold((first, first), |(lo, hi), &i| {
        let p = points[i].coords;
        (lo.inf(&p), hi.sup(&p))
    });
    let extent = (hi - lo).max();
    if extent < limits.min_extent {
        return Err(ConstraintError::ContactSetTooSmall { extent, min: limits.min_extent });
    }
    Ok(ContactSet { indices, extent })
}
