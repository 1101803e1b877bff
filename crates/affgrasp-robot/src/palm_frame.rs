//! Candidate palm orientations for three target contacts, for the fingertip IK's start.
//!
//! Each SDH finger flexes in a plane that contains the palm z axis and the finger's knuckle, and
//! its pad normal lies in that plane. So for a trial palm rotation the targets say everything
//! needed to score it: each target normal's horizontal part gives the finger's closing direction
//! (hence the swivel, from fingers 1 and 2), the thumb's gives the palm x axis, and the three
//! planes must pass through the targets for one in-plane palm offset (a 3 × 2 least-squares
//! problem). The score is that plane misfit plus the normals' out-of-plane parts; it is zero at
//! the true rotation of a real hand pose. Palm z directions are scanned on a Fibonacci hemisphere,
//! each with both signs of the thumb-derived x axis.

use nalgebra::{Matrix3, Rotation3, Vector3};

/// Palm z directions scanned on a hemisphere (mean spacing ≈ 18°); a direction and its opposite
/// give the same flexion planes, so the other hemisphere adds nothing to the score.
pub(crate) const DIRECTIONS: usize = 64;

/// `DIRECTIONS` unit vectors of a Fibonacci lattice on the z ≥ 0 hemisphere.
pub(crate) fn hemisphere_directions() -> [Vector3<f64>; DIRECTIONS] {
    let golden = std::f64::consts::PI * (3.0 - 5f64.sqrt());
    std::array::from_fn(|i| {
        let z = 1.0 - (i as f64 + 0.5) / DIRECTIONS as f64;
        let r = (1.0 - z * z).sqrt();
        let (s, c) = (golden * i as f64).sin_cos();
        Vector3::new(r * c, r * s, z)
    })
}

/// Palm axes for palm normal `z`: x along `x_sign` × the part of `thumb_inward` ⟂ z (the thumb
/// pad's normal lies in the palm xz plane), or along `fallback`'s part ⟂ z where the thumb normal
/// is nearly parallel to z.
pub(crate) fn axes(z: &Vector3<f64>, x_sign: f64, thumb_inward: &Vector3<f64>, fallback: &Vector3<f64>) -> Rotation3<f64> {
    let horizontal = thumb_inward - z * z.dot(thumb_inward);
    let x = if horizontal.norm() > 1e-3 {
        horizontal.normalize() * x_sign
    } else {
        let f = fallback - z * z.dot(fallback);
        if f.norm() > 1e-9 {
            f.normalize() * x_sign
        } else {
            any_perpendicular(z)
        }
    };
    Rotation3::from_matrix_unchecked(Matrix3::from_columns(&[x, z.cross(&x), *z]))
}

/// A unit vector perpendicular to `v`.
pub(crate) fn any_perpendicular(v: &Vector3<f64>) -> Vector3<f64> {
    let helper = if v.x.abs() < 0.9 { Vector3::x() } else { Vector3::y() };
    v.cross(&helper).normalize()
}

/// The contact triangle's frame (z against its normal, x from the thumb toward fingers 1 and 2,
/// the layout of an open hand) and its three half-turns about its own axes: flexed fingers can
/// cross, which flips either axis.
pub(crate) fn triangle_candidates(p: &[Vector3<f64>; 3]) -> [Rotation3<f64>; 4] {
    let normal = (p[1] - p[0]).cross(&(p[2] - p[0]));
    let z = if normal.norm() > 1e-12 { -normal.normalize() } else { any_perpendicular(&(p[1] - p[0] + Vector3::new(1e-9, 0.0, 0.0))) };
    let r = axes(&z, 1.0, &((p[0] + p[1]) / 2.0 - p[2]), &Vector3::x());
    let half_z = Rotation3::from_axis_angle(&Vector3::z_axis(), std::f64::consts::PI);
    let half_y = Rotation3::from_axis_angle(&Vector3::y_axis(), std::f64::consts::PI);
    [r, r * half_z, r * half_y, r * half_y * half_z]
}
