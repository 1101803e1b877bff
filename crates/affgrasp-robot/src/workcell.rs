//! The documented world frame the planner works in.
//!
//! World frame = the KR5's base frame: origin on the A1 axis at the foot of the robot, z up, x
//! forward (the direction the arm points at q = 0). The robot stands on the table-top plane
//! z = `table_top_z` and objects are placed on that plane in front of it, inside
//! `object_x` × `object_y`. The default region x ∈ [0.35, 0.65] m keeps a top-down grasp's wrist
//! centre (≈ 0.39 m above the contacts) well inside the arm's 0.85 m reach from A2.

use crate::RobotError;
use nalgebra::{Isometry3, Translation3, UnitQuaternion, Vector3};

/// Table and object placement relative to the robot base.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Workcell {
    /// Height of the table-top plane the robot and the object stand on (metres).
    pub table_top_z: f64,
    /// Range of object positions in front of the robot along world x (metres).
    pub object_x: (f64, f64),
    /// Range of object positions along world y (metres).
    pub object_y: (f64, f64),
}

impl Default for Workcell {
    fn default() -> Self {
        Workcell { table_top_z: 0.0, object_x: (0.35, 0.65), object_y: (-0.25, 0.25) }
    }
}

impl Workcell {
    /// The default object position: the centre of the object region, on the table.
    pub fn default_object_xy(&self) -> (f64, f64) {
        (0.5 * (self.object_x.0 + self.object_x.1), 0.5 * (self.object_y.0 + self.object_y.1))
    }

    /// Object positions to try, in a fixed order: a `columns` × `rows` grid over the object
    /// region (corners included), nearest the default position first, ties in grid order (x
    /// rows, then y). With `columns` or `rows` below 2 that axis holds only the region's centre.
    pub fn placements(&self, columns: usize, rows: usize) -> Vec<(f64, f64)> {
        let axis = |(lo, hi): (f64, f64), n: usize| -> Vec<f64> {
            if n < 2 {
                return vec![0.5 * (lo + hi)];
            }
            (0..n).map(|i| (lo + (hi - lo) * i as f64 / (n - 1) as f64).clamp(lo, hi)).collect()
        };
        let (xs, ys) = (axis(self.object_x, columns), axis(self.object_y, rows));
        let mut grid: Vec<(f64, f64)> = xs.iter().flat_map(|&x| ys.iter().map(move |&y| (x, y))).collect();
        let (cx, cy) = self.default_object_xy();
        // A stable sort keeps grid order among equal distances, so the order is deterministic.
        grid.sort_by(|a, b| {
            let d = |p: &(f64, f64)| (p.0 - cx).hypot(p.1 - cy);
            d(a).total_cmp(&d(b))
        });
        grid
    }

    /// Pose of an object's nominal frame (see the class-frame convention: origin at the AABB
    /// centre) standing on the table at (x, y), turned by `yaw` about +z. `lowest_z` is the
    /// lowest vertex height in the object's own frame (negative, −half height for a centred box).
    pub fn object_pose(&self, x: f64, y: f64, yaw: f64, lowest_z: f64) -> Result<Isometry3<f64>, RobotError> {
        let inside = x >= self.object_x.0 && x <= self.object_x.1 && y >= self.object_y.0 && y <= self.object_y.1;
        if !(inside && yaw.is_finite() && lowest_z.is_finite()) {
            return Err(RobotError::InvalidInput {
                name: "object placement",
                reason: format!(
                    "({x}, {y}) must lie in x {:?}, y {:?} with finite yaw ({yaw}) and lowest_z ({lowest_z})",
                    self.object_x, self.object_y
                ),
            });
        }
        Ok(Isometry3::from_parts(
            Translation3::new(x, y, self.table_top_z - lowest_z),
            UnitQuaternion::from_axis_angle(&Vector3::z_axis(), yaw),
        ))
    }
}
