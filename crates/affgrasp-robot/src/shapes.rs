//! Link collision geometry: URDF primitives, and their parry shapes.

use nalgebra::{Isometry3, UnitQuaternion, Vector3};
use parry3d::shape::SharedShape;
use std::f64::consts::FRAC_PI_2;

/// A URDF collision primitive, in metres. Cylinders and capsules have their axis along local z
/// (the URDF convention).
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Primitive {
    /// A box centred on its frame's origin.
    Box {
        /// Half the edge lengths along local x, y, z.
        half_extents: Vector3<f64>,
    },
    /// A solid cylinder centred on its frame's origin, axis along local z.
    Cylinder {
        /// Radius of the circular faces.
        radius: f64,
        /// Half the distance between the circular faces.
        half_length: f64,
    },
    /// A cylinder with hemispherical caps, centred on its frame's origin, axis along local z.
    Capsule {
        /// Radius of the cylinder and of the caps.
        radius: f64,
        /// Half the length of the cylindrical part (the caps' centres lie at ±half_length).
        half_length: f64,
    },
    /// A sphere centred on its frame's origin.
    Sphere {
        /// Its radius.
        radius: f64,
    },
}

/// One collision primitive of a link, placed in the link frame.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LinkShape {
    /// Primitive frame in the link frame.
    pub origin: Isometry3<f64>,
    /// The shape, in the primitive frame.
    pub primitive: Primitive,
}

impl LinkShape {
    /// The parry shape and its pose in the link frame. parry's cylinders run along y, so a URDF
    /// cylinder is turned by +90° about x to put its axis on z.
    pub fn to_parry(&self) -> (Isometry3<f64>, SharedShape) {
        let y_to_z = UnitQuaternion::from_axis_angle(&Vector3::x_axis(), FRAC_PI_2);
        match self.primitive {
            Primitive::Box { half_extents: h } => (self.origin, SharedShape::cuboid(h.x as f32, h.y as f32, h.z as f32)),
            Primitive::Cylinder { radius, half_length } => (self.origin * y_to_z, SharedShape::cylinder(half_length as f32, radius as f32)),
            Primitive::Capsule { radius, half_length } => (self.origin, SharedShape::capsule_z(half_length as f32, radius as f32)),
            Primitive::Sphere { radius } => (self.origin, SharedShape::ball(radius as f32)),
        }
    }

    /// The corners of the primitive's bounding box in the link frame (for drawing).
    pub fn box_corners(&self) -> [nalgebra::Point3<f64>; 8] {
        let h = match self.primitive {
            Primitive::Box { half_extents } => half_extents,
            Primitive::Cylinder { radius, half_length } => Vector3::new(radius, radius, half_length),
            Primitive::Capsule { radius, half_length } => Vector3::new(radius, radius, half_length + radius),
            Primitive::Sphere { radius } => Vector3::repeat(radius),
        };
        let mut corners = [nalgebra::Point3::origin(); 8];
        for (i, c) in corners.iter_mut().enumerate() {
            let sign = |bit: usize| if i & bit == 0 { -1.0 } else { 1.0 };
            *c = self.origin * nalgebra::Point3::new(sign(1) * h.x, sign(2) * h.y, sign(4) * h.z);
        }
        corners
    }
}
