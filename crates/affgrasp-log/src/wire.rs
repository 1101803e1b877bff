//! Foxglove's geometry building blocks as they appear in JSON, and the finiteness checks every
//! number passes before it is written (serde_json would silently turn NaN into `null`).

use crate::LogError;
use nalgebra::{Isometry3, Point3, UnitQuaternion, Vector3};
use serde::Serialize;

/// `foxglove.Vector3` / `foxglove.Point3`.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub(crate) struct Xyz {
    pub x: f64,
    pub y: f64,
    pub z: f64,
}

/// `foxglove.Quaternion`.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub(crate) struct Quat {
    pub x: f64,
    pub y: f64,
    pub z: f64,
    pub w: f64,
}

/// `foxglove.Pose`.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub(crate) struct Pose {
    pub position: Xyz,
    pub orientation: Quat,
}

/// An RGBA colour, each channel in `[0, 1]` (`foxglove.Color`).
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Color {
    /// Red, 0 to 1.
    pub r: f64,
    /// Green, 0 to 1.
    pub g: f64,
    /// Blue, 0 to 1.
    pub b: f64,
    /// Opacity (alpha): 0 transparent, 1 opaque.
    pub a: f64,
}

impl Color {
    /// An opaque colour.
    pub const fn rgb(r: f64, g: f64, b: f64) -> Self {
        Self { r, g, b, a: 1.0 }
    }

    pub(crate) fn checked(&self, what: &str) -> Result<Self, LogError> {
        for (c, v) in [("r", self.r), ("g", self.g), ("b", self.b), ("a", self.a)] {
            if !(0.0..=1.0).contains(&v) {
                return Err(LogError::NonFinite { what: format!("{what} colour channel {c} (must be in [0, 1])"), value: v });
            }
        }
        Ok(*self)
    }
}

/// `value` if it is finite, else a [`LogError::NonFinite`] naming `what`.
pub(crate) fn finite(what: &str, value: f64) -> Result<f64, LogError> {
    if value.is_finite() {
        Ok(value)
    } else {
        Err(LogError::NonFinite { what: what.to_string(), value })
    }
}

/// `value` as an f32 if it is finite and within f32 range.
pub(crate) fn finite_f32(what: &str, value: f64) -> Result<f32, LogError> {
    let v = value as f32;
    if value.is_finite() && v.is_finite() {
        Ok(v)
    } else {
        Err(LogError::NonFinite { what: what.to_string(), value })
    }
}

pub(crate) fn vector(what: &str, v: &Vector3<f64>) -> Result<Xyz, LogError> {
    Ok(Xyz { x: finite(what, v.x)?, y: finite(what, v.y)?, z: finite(what, v.z)? })
}

pub(crate) fn point(what: &str, p: &Point3<f64>) -> Result<Xyz, LogError> {
    vector(what, &p.coords)
}

pub(crate) fn quaternion(what: &str, q: &UnitQuaternion<f64>) -> Result<Quat, LogError> {
    Ok(Quat { x: finite(what, q.i)?, y: finite(what, q.j)?, z: finite(what, q.k)?, w: finite(what, q.w)? })
}

pub(crate) fn pose(what: &str, iso: &Isometry3<f64>) -> Result<Pose, LogError> {
    Ok(Pose { position: vector(what, &iso.translation.vector)?, orientation: quaternion(what, &iso.rotation)? })
}

pub(crate) const IDENTITY_POSE: Pose =
    Pose { position: Xyz { x: 0.0, y: 0.0, z: 0.0 }, orientation: Quat { x: 0.0, y: 0.0, z: 0.0, w: 1.0 } };
