//! `Pipeline.grasp_scene`'s inputs: a scene cloud or a depth image in numpy, the camera's
//! intrinsics and pose in plain Python values, and which object to pick.

use crate::convert::points_from;
use affgrasp_geometry::{DepthImage, Intrinsics, Point};
use affgrasp_scene::Pick;
use nalgebra::{Isometry3, Quaternion, Translation3, UnitQuaternion};
use numpy::{PyReadonlyArray2, PyUntypedArrayMethods};
use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;

/// `camera_pose=((x, y, z), (qx, qy, qz, qw))` as Python gives it.
pub(crate) type PosePair = ((f64, f64, f64), (f64, f64, f64, f64));

/// `camera_pose`: the optical frame in the world, checked.
pub(crate) fn camera_pose(pose: PosePair) -> PyResult<Isometry3<f64>> {
    let ((x, y, z), (qx, qy, qz, qw)) = pose;
    let norm = (qx * qx + qy * qy + qz * qz + qw * qw).sqrt();
    if ![x, y, z, qx, qy, qz, qw].iter().all(|v| v.is_finite()) || norm < 1e-9 {
        return Err(PyValueError::new_err("camera_pose must be ((x, y, z), (qx, qy, qz, qw)) of finite numbers, the quaternion non-zero"));
    }
    Ok(Isometry3::from_parts(Translation3::new(x, y, z), UnitQuaternion::from_quaternion(Quaternion::new(qw, qx, qy, qz))))
}

/// `pick="nearest" | "largest" | (x, y, z)`.
pub(crate) fn pick_of(pick: &Bound<'_, PyAny>) -> PyResult<Pick> {
    if let Ok(name) = pick.extract::<String>() {
        return match name.as_str() {
            "nearest" | "largest" => name.parse::<Pick>().map_err(|e| PyValueError::new_err(e.to_string())),
            _ => Err(PyValueError::new_err(format!("pick {name:?} is not 'nearest', 'largest' or an (x, y, z) point"))),
        };
    }
    let (x, y, z) =
        pick.extract::<(f64, f64, f64)>().map_err(|_| PyValueError::new_err("pick must be 'nearest', 'largest' or an (x, y, z) point"))?;
    if ![x, y, z].iter().all(|v| v.is_finite()) {
        return Err(PyValueError::new_err("the pick point must be finite"));
    }
    Ok(Pick::Near(Point::new(x, y, z)))
}

/// The scene's points (world frame) and the camera's position: an (N, 3) cloud in the world, or
/// an (H, W) depth image in metres (0 or NaN: no return) with `intrinsics=(fx, fy, cx, cy)` and
/// the camera's pose.
pub(crate) fn scene_points(
    scene: &Bound<'_, PyAny>,
    intrinsics: Option<(f64, f64, f64, f64)>,
    pose: Option<Isometry3<f64>>,
) -> PyResult<(Vec<Point>, Option<Point>)> {
    let camera = pose.map(|p| Point::from(p.translation.vector));
    let array: PyReadonlyArray2<'_, f64> =
        scene.extract().map_err(|_| PyValueError::new_err("scene must be a 2-D float64 array: (N, 3) points or an (H, W) depth image"))?;
    match intrinsics {
        None => Ok((points_from(&array, "scene")?, camera)),
        Some((fx, fy, cx, cy)) => {
            let pose = pose.ok_or_else(|| PyValueError::new_err("a depth image needs camera_pose too"))?;
            let [height, width] = [array.shape()[0], array.shape()[1]];
            let intrinsics = Intrinsics { width, height, fx, fy, cx, cy };
            intrinsics.check().map_err(|e| PyValueError::new_err(e.to_string()))?;
            let depth_m = array.as_array().iter().map(|&z| if z.is_finite() && z > 0.0 { z } else { 0.0 }).collect();
            let (points, _) = DepthImage { width, height, depth_m }.to_cloud(&intrinsics, &pose);
            Ok((points, camera))
        }
    }
}
