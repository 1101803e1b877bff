//! The arm's part of a query: the scene the object rests in, and the motion to a grasp the
//! planner offers (home → pre-grasp → grasp → lift), planned by `affgrasp-motion`.

use crate::PipelineError;
use affgrasp_motion::{plan_motion, MotionOutcome, MotionParams, MotionRequest};
use affgrasp_planner::{ArmReach, Grasp, PlannerRobot};
use affgrasp_robot::{ArmScene, BoxObstacle, ObjectPlacement};
use affgrasp_sim::TableGrasp;
use nalgebra::{Isometry3, Translation3};

/// The arm's motion to `grasp` in `scene`, seeded by `seed`; the hand moves in opened by
/// `open_rad` as the grasp's [`ArmReach::opening`] says (as the physics check closes it) and
/// lifts closed.
pub(crate) fn motion_to(
    robot: &PlannerRobot,
    scene: &ArmScene,
    grasp: &Grasp,
    (params, open_rad, seed): (&MotionParams, f64, u64),
) -> Result<MotionOutcome, PipelineError> {
    let ArmReach { palm_pose, configurations, retreat_m, opening, .. } = &grasp.arm;
    let request = MotionRequest {
        scene,
        home: robot.workcell.home_joints_rad,
        palm: *palm_pose,
        retreat_m: *retreat_m,
        grasp_configurations: configurations.clone(),
        hand_open: robot.sdh.opened(&grasp.joints, open_rad, *opening),
        hand_closed: grasp.joints,
    };
    Ok(plan_motion(&request, &MotionParams { seed, ..params.clone() })?)
}

/// The workcell scene with the object (its collision surface, object frame) resting at
/// `placement` among `obstacles`, and the object's world pose: the plane z = `table_z` of its
/// frame on the table top ([`crate::Observation::table_z`]).
pub(crate) fn arm_scene(
    robot: &PlannerRobot,
    mesh: &affgrasp_geometry::TriMesh,
    placement: &ObjectPlacement,
    obstacles: &[BoxObstacle],
    table_z: f64,
) -> Result<(ArmScene, Isometry3<f64>), PipelineError> {
    let pose = robot.workcell.object_pose_on(placement, mesh.vertices(), table_z)?;
    Ok((ArmScene::new(&robot.arm, &robot.workcell, mesh, pose, obstacles)?, pose))
}

/// The physics check's table and approach for `grasp` (object frame): the table top at the
/// physical mesh's lowest point, the palm coming in from the pre-grasp back along −e, the hand
/// opened as the arm term found clear.
pub(crate) fn table_grasp(grasp: &Grasp, table_z: f64) -> TableGrasp {
    let back = Translation3::from(-grasp.approach.into_inner() * grasp.arm.retreat_m);
    TableGrasp { table_z, pregrasp_palm_pose: back * grasp.palm_pose, opening: grasp.arm.opening }
}
