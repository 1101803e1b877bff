//! The robot the planner plans for, loaded once and shared by every query.

use crate::PlannerError;
use affgrasp_robot::collision::SDH_ALLOWED_PAIRS;
use affgrasp_robot::{CollisionModel, Kr5Arm, PadFootprint, Sdh, Workcell};

/// The SDH (fingertip IK, collision shapes), the KR5 carrying it, and the workcell.
#[derive(Debug, Clone)]
pub struct PlannerRobot {
    /// The hand: kinematics, fingertip IK, collision shapes.
    pub sdh: Sdh,
    /// The KR5 sixx R850 that carries it.
    pub arm: Kr5Arm,
    /// Where the arm stands and the table it reaches over.
    pub workcell: Workcell,
    pub(crate) hand_collision: CollisionModel,
    /// The distal links behind the pads, for the contacts a pad reaches above the table.
    pub(crate) pads: PadFootprint,
    /// Hand links with collision shapes: (name, is a distal link).
    hand_links: Vec<(String, bool)>,
}

impl PlannerRobot {
    /// The bundled SDH and KR5 in the bundled workcell (`assets/workcell/kr5_table.json`).
    pub fn new() -> Result<Self, PlannerError> {
        Self::with_workcell(Workcell::bundled()?)
    }

    /// The same robot with the table top at world height `top_z_m` (the floor where it was): a
    /// scene's table, found by the camera.
    pub fn with_table_top(&self, top_z_m: f64) -> Result<Self, PlannerError> {
        let mut workcell = self.workcell.clone();
        let table = &mut workcell.table;
        let floor = table.top_z_m - table.height_above_floor_m;
        if !(top_z_m.is_finite() && top_z_m > floor) {
            return Err(PlannerError::InvalidInput {
                name: "table top",
                reason: format!("{top_z_m} m is not above the floor at {floor} m"),
            });
        }
        table.height_above_floor_m = top_z_m - floor;
        table.top_z_m = top_z_m;
        Ok(PlannerRobot { workcell, ..self.clone() })
    }

    /// The bundled robot in `workcell`.
    pub fn with_workcell(workcell: Workcell) -> Result<Self, PlannerError> {
        let sdh = Sdh::new()?;
        let arm = Kr5Arm::new()?;
        let hand_collision = CollisionModel::new(sdh.model(), &SDH_ALLOWED_PAIRS);
        let hand_links =
            sdh.model().links().iter().filter(|l| !l.collision.is_empty()).map(|l| (l.name.clone(), l.name.ends_with("_distal"))).collect();
        let pads = PadFootprint::new(&sdh)?;
        Ok(PlannerRobot { sdh, arm, workcell, hand_collision, pads, hand_links })
    }

    /// Palm, knuckles, proximal links: must not touch the object.
    pub(crate) fn body_links(&self) -> Vec<&str> {
        self.hand_links.iter().filter(|(_, distal)| !distal).map(|(n, _)| n.as_str()).collect()
    }

    /// The distal links carrying the pads.
    pub(crate) fn distal_links(&self) -> Vec<&str> {
        self.hand_links.iter().filter(|(_, distal)| *distal).map(|(n, _)| n.as_str()).collect()
    }
}
