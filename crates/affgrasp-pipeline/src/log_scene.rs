//! A scene's part of a grasp run's log (see the table in `log.rs`): the scene's cloud in `world`
//! with each point's role (table, the picked object, anything else), and the table plane found.

use crate::log_arm::WORLD;
use crate::{PipelineError, SceneCloud};
use affgrasp_log::{Color, Cuboid, McapLogger, SceneEntity};
use nalgebra::{Isometry3, Rotation3, Translation3, UnitQuaternion, Vector3};
use std::io::{Seek, Write};

/// Thickness the found plane is drawn with (metres).
const PLANE_THICKNESS_M: f64 = 0.002;

/// At stamp 0: `/scene/points` (field `role`: 0 other, 1 table, 2 the object picked) and
/// `/scene/table_plane` (the plane found, over its inliers' extent).
pub(crate) fn log_scene_cloud<W: Write + Seek>(log: &mut McapLogger<W>, scene: &SceneCloud) -> Result<(), PipelineError> {
    let roles: Vec<f64> = scene.roles.iter().map(|&r| f64::from(r)).collect();
    log.log_point_cloud("/scene/points", 0, WORLD, &scene.points, &[("role", &roles)])?;
    let table: Vec<_> = scene.points.iter().zip(&scene.roles).filter(|(_, &r)| r == SceneCloud::TABLE).map(|(p, _)| p).collect();
    if let Some(first) = table.first() {
        let (lo, hi) = table.iter().fold((**first, **first), |(lo, hi), p| (lo.inf(p), hi.sup(p)));
        let n = scene.plane_normal;
        let (cx, cy) = ((lo.x + hi.x) / 2.0, (lo.y + hi.y) / 2.0);
        let cz = (scene.plane_offset - n.x * cx - n.y * cy) / n.z;
        let turn =
            UnitQuaternion::from_rotation_matrix(&Rotation3::rotation_between(&Vector3::z(), &n).unwrap_or_else(Rotation3::identity));
        let plane = SceneEntity {
            id: "table plane".into(),
            frame_id: WORLD.into(),
            cuboids: vec![Cuboid {
                pose: Isometry3::from_parts(Translation3::new(cx, cy, cz - PLANE_THICKNESS_M / 2.0), turn),
                size: Vector3::new(hi.x - lo.x, hi.y - lo.y, PLANE_THICKNESS_M),
                color: Color { r: 0.2, g: 0.45, b: 0.9, a: 0.35 },
            }],
            ..SceneEntity::default()
        };
        log.log_scene("/scene/table_plane", 0, &[plane])?;
    }
    Ok(())
}
