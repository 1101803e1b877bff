//! The AFF-CNN's training input: an object part's bounding sub-volume of the object,
//! upscaled to its largest size inside `GRID³` with the aspect kept (paper Sec. V-B-1), optionally
//! augmented by scaling, rotation and translation.
//!
//! The crop is re-voxelized from the points rather than resampled from voxels, so an upscaled
//! part keeps a one-voxel-thick surface instead of growing blocky.

use crate::{voxelize_with, GridTransform, VoxelError, VoxelGrid, GRID};
use affgrasp_geometry::Point;
use nalgebra::{Rotation3, Vector3};
use rand::Rng;

/// Random changes applied to a crop.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CropAugmentation {
    /// The part's longest side fills this fraction of the grid, drawn uniformly from the range.
    pub fill: (f64, f64),
    /// Rotation about z, uniform in ±this many degrees.
    pub max_yaw_deg: f64,
    /// Tilt about a random horizontal axis, uniform in ±this many degrees.
    pub max_tilt_deg: f64,
    /// Shift of the crop centre, uniform in ±this fraction of the grid per axis (clipped so the
    /// part stays inside).
    pub max_shift: f64,
}

impl Default for CropAugmentation {
    fn default() -> Self {
        Self { fill: (0.75, 1.0), max_yaw_deg: 180.0, max_tilt_deg: 10.0, max_shift: 0.1 }
    }
}

/// The crop of the part `part[i] == true` of the object whose points are `points`, in the grid
/// given by `object` (the object's own voxelization). With `augment`, the crop is randomly scaled,
/// rotated and shifted using `rng`.
pub fn part_crop(
    points: &[Point],
    part: &[bool],
    object: &GridTransform,
    augment: Option<(&CropAugmentation, &mut dyn rand::RngCore)>,
) -> Result<VoxelGrid, VoxelError> {
    if part.len() != points.len() {
        return Err(VoxelError::Length { what: "part mask", got: part.len(), expected: points.len() });
    }
    // The part's bounding sub-volume (its points' bounding box, within the object's grid).
    let part_points: Vec<Point> = points.iter().zip(part).filter(|(p, &m)| m && object.voxel_of(p).is_some()).map(|(p, _)| *p).collect();
    if part_points.is_empty() {
        return Err(VoxelError::EmptyPart);
    }
    let (box_lo, box_hi) = part_points.iter().fold((part_points[0], part_points[0]), |(lo, hi), p| (lo.inf(p), hi.sup(p)));
    let centre = nalgebra::center(&box_lo, &box_hi);
    // A part of a single voxel's size still gets a finite zoom.
    let longest = (box_hi - box_lo).max().max(object.voxel_size);
    // Everything of the object inside the sub-volume, relative to its centre.
    let inside: Vec<Vector3<f64>> =
        points.iter().filter(|p| (0..3).all(|a| p[a] >= box_lo[a] && p[a] <= box_hi[a])).map(|p| p - centre).collect();
    let (fill, rotation, shift) = match augment {
        None => (1.0, Rotation3::identity(), Vector3::zeros()),
        Some((aug, rng)) => sample_augmentation(aug, rng)?,
    };
    // Voxel size so that the longest side spans `fill` of the grid (slightly inside, so the
    // far faces stay in the last voxel).
    let voxel = longest / (fill * GRID as f64) * (1.0 + 1e-9);
    let room = ((1.0 - fill) * GRID as f64 / 2.0).max(0.0) * voxel;
    let offset = shift.map(|t| t * GRID as f64 * voxel).map(|t| t.clamp(-room, room));
    let moved: Vec<Point> = inside.iter().map(|d| Point::from(rotation * d + offset)).collect();
    let transform = GridTransform::centred(&Point::origin(), voxel)?;
    Ok(voxelize_with(&moved, &transform))
}

fn sample_augmentation(aug: &CropAugmentation, rng: &mut dyn rand::RngCore) -> Result<(f64, Rotation3<f64>, Vector3<f64>), VoxelError> {
    let (a, b) = aug.fill;
    if !(0.0 < a && a <= b && b <= 1.0) {
        return Err(VoxelError::Parameter { name: "fill", reason: format!("({a}, {b}) is not a range within (0, 1]") });
    }
    let fill = if a == b { a } else { rng.random_range(a..=b) };
    let yaw = aug.max_yaw_deg.to_radians() * rng.random_range(-1.0..=1.0);
    let tilt = aug.max_tilt_deg.to_radians() * rng.random_range(-1.0..=1.0);
    let tilt_axis_angle = rng.random_range(0.0..std::f64::consts::TAU);
    let tilt_axis = nalgebra::Unit::new_normalize(Vector3::new(tilt_axis_angle.cos(), tilt_axis_angle.sin(), 0.0));
    let rotation = Rotation3::from_axis_angle(&tilt_axis, tilt) * Rotation3::from_axis_angle(&Vector3::z_axis(), yaw);
    let shift = Vector3::from_fn(|_, _| aug.max_shift * rng.random_range(-1.0..=1.0));
    Ok((fill, rotation, shift))
}
