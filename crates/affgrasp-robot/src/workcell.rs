//! The workcell the robot works in, read from `assets/workcell/kr5_table.json` (drawn in
//! `docs/workcell.svg`): the table, the keep-out zone of the robot's base, where an object rests
//! by default, and the arm's home configuration. The planner's arm term, the motion planner, the
//! physics check and the log all read this one description.
//!
//! World frame = the KR5's base frame: origin on the A1 axis at the foot of the robot, z up, x
//! forward (the direction the arm points at q = 0). The robot is bolted to the table top, so the
//! table's top face is the plane z = `table.top_z_m` under both the robot and the object.

use crate::RobotError;
use nalgebra::{Isometry3, Point3, Translation3, UnitQuaternion, Vector3};
use serde::Deserialize;
use std::path::Path;

/// The bundled workcell description.
pub const BUNDLED_WORKCELL_JSON: &str = include_str!("../../../assets/workcell/kr5_table.json");

/// The table: a box whose top face is the plane the robot and the objects stand on.
#[derive(Debug, Clone, Copy, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Table {
    /// Centre of the top face in world x, y (metres).
    pub center_xy_m: [f64; 2],
    /// Edge lengths along world x and y (metres).
    pub size_xy_m: [f64; 2],
    /// Height of the top face in the world frame (metres).
    pub top_z_m: f64,
    /// Height of the top face above the floor (metres): the table's thickness as a solid.
    pub height_above_floor_m: f64,
}

/// Where an object rests on the table: its frame's world (x, y) and its turn about +z.
#[derive(Debug, Clone, Copy, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ObjectPlacement {
    /// World x of the object frame's origin (metres).
    pub x_m: f64,
    /// World y of the object frame's origin (metres).
    pub y_m: f64,
    /// Turn about world +z (degrees).
    pub yaw_deg: f64,
}

impl ObjectPlacement {
    /// A placement at (x, y) turned by `yaw_deg`.
    pub fn new(x_m: f64, y_m: f64, yaw_deg: f64) -> Self {
        ObjectPlacement { x_m, y_m, yaw_deg }
    }
}

/// The table, the robot base's keep-out zone, the default object placement and the home pose.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Workcell {
    /// What the description is (free text, kept with the data).
    pub about: String,
    /// The table under the robot and the object.
    pub table: Table,
    /// No part of an object may rest closer than this to the A1 axis (metres): the robot's base
    /// and A1 turret stand there.
    pub robot_base_keepout_radius_m: f64,
    /// Where an object rests when the user names no placement: well inside the arm's workspace.
    pub default_object: ObjectPlacement,
    /// A1 … A6 where every motion starts (radians): the hand above the table, pointing down.
    pub home_joints_rad: [f64; 6],
}

impl Workcell {
    /// The bundled workcell ([`BUNDLED_WORKCELL_JSON`]).
    pub fn bundled() -> Result<Self, RobotError> {
        Self::from_json_str(BUNDLED_WORKCELL_JSON, "assets/workcell/kr5_table.json")
    }

    /// Reads and checks a workcell file.
    pub fn load(path: &Path) -> Result<Self, RobotError> {
        let text = std::fs::read_to_string(path).map_err(|source| RobotError::Io { path: path.to_path_buf(), source })?;
        Self::from_json_str(&text, &path.display().to_string())
    }

    /// Parses and checks a workcell description; `origin` names it in errors.
    pub fn from_json_str(text: &str, origin: &str) -> Result<Self, RobotError> {
        let cell: Workcell = serde_json::from_str(text)
            .map_err(|e| RobotError::Parse { origin: origin.to_string(), reason: format!("workcell description: {e}") })?;
        cell.validate().map_err(|reason| RobotError::Parse { origin: origin.to_string(), reason })?;
        Ok(cell)
    }

    fn validate(&self) -> Result<(), String> {
        let t = &self.table;
        let finite = t.center_xy_m.iter().chain(&t.size_xy_m).chain(&self.home_joints_rad).all(|v| v.is_finite())
            && t.top_z_m.is_finite()
            && self.robot_base_keepout_radius_m.is_finite();
        if !finite {
            return Err("every number must be finite".into());
        }
        if t.size_xy_m.iter().any(|&s| s <= 0.0) || t.height_above_floor_m <= 0.0 || self.robot_base_keepout_radius_m < 0.0 {
            return Err("the table's size and height must be positive and the keep-out radius ≥ 0".into());
        }
        Ok(())
    }

    /// Height of the table-top plane (metres).
    pub fn table_top_z(&self) -> f64 {
        self.table.top_z_m
    }

    /// The table as a solid box: its centre's pose and half extents (metres).
    pub fn table_box(&self) -> (Isometry3<f64>, Vector3<f64>) {
        let t = &self.table;
        let half = Vector3::new(t.size_xy_m[0] / 2.0, t.size_xy_m[1] / 2.0, t.height_above_floor_m / 2.0);
        (Isometry3::translation(t.center_xy_m[0], t.center_xy_m[1], t.top_z_m - half.z), half)
    }

    /// Whether world (x, y) lies on the table top.
    pub fn on_table(&self, x: f64, y: f64) -> bool {
        let t = &self.table;
        (x - t.center_xy_m[0]).abs() <= t.size_xy_m[0] / 2.0 && (y - t.center_xy_m[1]).abs() <= t.size_xy_m[1] / 2.0
    }

    /// Pose of an object frame resting on the table at `placement`, for an object whose vertices
    /// (in its own frame, z up) are `vertices`: turned by the yaw about +z, lowered until its lowest
    /// vertex touches the table top. Errors when the placement is not finite, when part of the
    /// object would hang beyond the table's edge (it would fall below the table top), or when part
    /// of it would stand inside the robot base's keep-out zone.
    pub fn object_pose(&self, placement: &ObjectPlacement, vertices: &[Point3<f64>]) -> Result<Isometry3<f64>, RobotError> {
        let lowest = vertices.iter().map(|p| p.z).fold(f64::INFINITY, f64::min);
        self.object_pose_on(placement, vertices, lowest)
    }

    /// [`Self::object_pose`] with the plane z = `rest_z` of the object frame on the table top
    /// (at or below the lowest vertex: a scene's object, whose lowest millimetres the camera could
    /// not tell from the table).
    pub fn object_pose_on(&self, placement: &ObjectPlacement, vertices: &[Point3<f64>], rest_z: f64) -> Result<Isometry3<f64>, RobotError> {
        let bad = |reason: String| RobotError::InvalidInput { name: "object pose", reason };
        let ObjectPlacement { x_m: x, y_m: y, yaw_deg } = *placement;
        if !(x.is_finite() && y.is_finite() && yaw_deg.is_finite()) {
            return Err(bad(format!("x, y and yaw must be finite numbers, got ({x}, {y}, {yaw_deg}°)")));
        }
        let lowest = vertices.iter().map(|p| p.z).fold(f64::INFINITY, f64::min);
        if !lowest.is_finite() || !rest_z.is_finite() {
            return Err(bad("the object has no finite vertex to rest on the table".into()));
        }
        if rest_z > lowest + 1e-9 {
            return Err(bad(format!("the object would rest on z = {rest_z} m of its frame, above its lowest vertex at {lowest} m")));
        }
        let lowest = rest_z;
        let pose = Isometry3::from_parts(
            Translation3::new(x, y, self.table.top_z_m - lowest),
            UnitQuaternion::from_axis_angle(&Vector3::z_axis(), yaw_deg.to_radians()),
        );
        let t = &self.table;
        let (lo_x, hi_x) = (t.center_xy_m[0] - t.size_xy_m[0] / 2.0, t.center_xy_m[0] + t.size_xy_m[0] / 2.0);
        let (lo_y, hi_y) = (t.center_xy_m[1] - t.size_xy_m[1] / 2.0, t.center_xy_m[1] + t.size_xy_m[1] / 2.0);
        let mut nearest_axis = f64::INFINITY;
        for v in vertices {
            let w = pose * v;
            if !self.on_table(w.x, w.y) {
                return Err(bad(format!(
                    "at ({x}, {y}) turned {yaw_deg}° part of the object hangs beyond the table (x {lo_x:.2} … {hi_x:.2}, y {lo_y:.2} … {hi_y:.2} m) and would fall below its top"
                )));
            }
            nearest_axis = nearest_axis.min(w.x.hypot(w.y));
        }
        if nearest_axis < self.robot_base_keepout_radius_m {
            return Err(bad(format!(
                "at ({x}, {y}) part of the object comes {nearest_axis:.3} m from the robot's A1 axis, inside the base's keep-out radius of {} m",
                self.robot_base_keepout_radius_m
            )));
        }
        Ok(pose)
    }
}
