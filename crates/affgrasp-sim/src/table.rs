//! The table protocol ([`settle_on_table`]): a static table under the object, the palm's
//! approach from a pre-grasp pose, and a lift after closing.

use crate::hand::{HandBodies, HAND_GROUP, OBJECT_GROUP, TABLE_GROUP};
use crate::object::SimObject;
use crate::settle::{check_finite, check_finite_pose, simulate};
use crate::{SettleParams, SettleReport, SimError};
use affgrasp_core::Cancel;
use affgrasp_geometry::{Point, TriMesh};
use affgrasp_robot::{HandJoints, Opening, Sdh};
use nalgebra::Isometry3;
use rapier3d::prelude::*;

/// Half the side of the table's square footprint (m): 1.5 m × 1.5 m, far beyond any hand pose
/// near a household object.
const TABLE_HALF_SIDE_M: f64 = 0.75;
/// Half the table's thickness (m): 5 cm.
const TABLE_HALF_THICKNESS_M: f64 = 0.025;
/// How far the table top may cut into the object (m): the solver pushes the object out of a
/// millimetre's overlap gently, a deeper one would throw it.
const TABLE_ABOVE_OBJECT_M: f64 = 1.0e-3;
/// How far the table top may lie below the object's lowest vertex (m): a 1 cm drop lands within
/// 45 ms of the table settle.
const TABLE_BELOW_OBJECT_M: f64 = 0.01;

/// Where the grasp happens: a static table under the object and the approach the palm follows.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TableGrasp {
    /// Height of the table-top plane in the object frame (the object rests on it; normally the mesh's lowest vertex z).
    pub table_z: f64,
    /// The palm's pose (object frame) at the start of the approach: the pre-grasp, retracted from T along −e.
    pub pregrasp_palm_pose: Isometry3<f64>,
    /// Which flexion joints are open on the way in (by [`SettleParams::open_rad`]): the fingers
    /// close from there.
    pub opening: Opening,
}

/// Simulates the grasp (`palm_pose` = T and `joints` = φ in the object frame) on `mesh`
/// picked from a table: [`SimObject::settle_on_table`] on the object prepared from `mesh`
/// (prepare it once to simulate several grasps).
pub fn settle_on_table(
    sdh: &Sdh,
    mesh: &TriMesh,
    palm_pose: &Isometry3<f64>,
    joints: &HandJoints,
    table: &TableGrasp,
    params: &SettleParams,
) -> Result<SettleReport, SimError> {
    SimObject::new(mesh, params)?.settle_on_table(sdh, palm_pose, joints, table, params)
}

impl SimObject {
    /// Simulates the grasp (`palm_pose` = T and `joints` = φ in the object frame, as for
    /// [`SimObject::settle`]) picked from a table and reports whether it holds.
    ///
    /// The object frame is the world frame, z up. A static table whose top is at
    /// `table.table_z` lies under the object, which starts at the identity pose and settles on it
    /// under gravity (−z) for `table_settle_s`, while the open hand waits at
    /// `table.pregrasp_palm_pose`. The kinematic palm then moves straight to T over `approach_s`
    /// (fingers open), the fingers close as in [`SimObject::settle`] but with gravity on, the
    /// palm lifts by `lift_height_m` and holds, and finally gravity turns along ±x, ±y, ±z and the
    /// palm shakes, as in [`SimObject::settle`]. The finger links and the object collide with the
    /// table; the kinematic palm does not (its depth below the table top is reported). The
    /// report's `lift` holds the lift's outcome, and `success` needs every phase, the lift
    /// included.
    ///
    /// Errors: everything [`SimObject::settle`] rejects, a non-finite `table_z` or pre-grasp
    /// pose ([`SimError::NonFinite`]), and a table top more than 1 mm above or 1 cm below the
    /// mesh's lowest vertex ([`SimError::InvalidTable`]).
    pub fn settle_on_table(
        &self,
        sdh: &Sdh,
        palm_pose: &Isometry3<f64>,
        joints: &HandJoints,
        table: &TableGrasp,
        params: &SettleParams,
    ) -> Result<SettleReport, SimError> {
        let never = Cancel::new();
        Ok(self.settle_on_table_unless(sdh, palm_pose, joints, table, params, &never)?.expect("only a raised stop ends a run early"))
    }

    /// [`Self::settle_on_table`], given up (`Ok(None)`) at the first step after another thread
    /// raises `stop`: a simulation run ahead of need, side by side with one whose outcome may
    /// make it moot. A simulation that runs to its end is the same, bit for bit, whatever else
    /// runs beside it.
    pub fn settle_on_table_unless(
        &self,
        sdh: &Sdh,
        palm_pose: &Isometry3<f64>,
        joints: &HandJoints,
        table: &TableGrasp,
        params: &SettleParams,
        stop: &Cancel,
    ) -> Result<Option<SettleReport>, SimError> {
        params.validate()?;
        self.check_params(params)?;
        params.check_step_count(params.table_total_s())?;
        check_finite(palm_pose, joints)?;
        check_table(self.aabb.0.z, table)?;
        simulate(sdh, self, palm_pose, joints, Some(table), params, Some(stop))
    }
}

/// Rejects a non-finite table or pre-grasp pose, and a table top away from the object's lowest
/// point `lowest`.
fn check_table(lowest: f64, table: &TableGrasp) -> Result<(), SimError> {
    if !table.table_z.is_finite() {
        return Err(SimError::NonFinite { what: "table height", detail: format!("table_z = {}", table.table_z) });
    }
    check_finite_pose(&table.pregrasp_palm_pose, "pre-grasp palm pose")?;
    if table.table_z > lowest + TABLE_ABOVE_OBJECT_M || table.table_z < lowest - TABLE_BELOW_OBJECT_M {
        return Err(SimError::InvalidTable {
            reason: format!(
                "table_z = {} m, but the object's lowest vertex is at z = {lowest} m: the table top must lie between \
                 {TABLE_BELOW_OBJECT_M} m below and {TABLE_ABOVE_OBJECT_M} m above it",
                table.table_z
            ),
        });
    }
    Ok(())
}

/// Inserts the static table: a 1.5 m × 1.5 m × 5 cm cuboid centred under the object's bounding
/// box `(lo, hi)` with its top face at `table_z`, colliding with the hand's fingers and the object.
pub(crate) fn insert_table(world: &mut PhysicsWorld, (lo, hi): &(Point, Point), table_z: f64, params: &SettleParams) {
    let centre = [0.5 * (lo.x + hi.x), 0.5 * (lo.y + hi.y), table_z - TABLE_HALF_THICKNESS_M].map(|v| v as f32);
    let half = [TABLE_HALF_SIDE_M, TABLE_HALF_SIDE_M, TABLE_HALF_THICKNESS_M].map(|v| v as f32);
    world.insert_collider(
        ColliderBuilder::cuboid(half[0], half[1], half[2])
            .translation(Vector::new(centre[0], centre[1], centre[2]))
            .friction(params.friction as f32)
            .restitution(0.0)
            .collision_groups(InteractionGroups::new(TABLE_GROUP, HAND_GROUP | OBJECT_GROUP, InteractionTestMode::And)),
        None,
    );
}

/// How far the palm's colliders reach below the table top now (m, 0 when above it). Their
/// bounding boxes are tight for the palm's boxes, so the lowest box corner is exact.
pub(crate) fn palm_below_table(world: &PhysicsWorld, hand: &HandBodies, table_z: f64) -> f64 {
    hand.palm_colliders
        .iter()
        .filter_map(|&c| world.colliders.get(c))
        .map(|c| table_z - f64::from(c.compute_aabb().mins.z))
        .fold(0.0, f64::max)
}
