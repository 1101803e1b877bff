//! How far the arm is from reaching a palm pose cleanly, and the contact that decides it: the
//! planner's arm term grades unreachable grasps by the depth, and says why by the contact.

use super::{ArmContact, ArmPhase, ArmScene, Pair};
use crate::{HandJoints, RobotError};
use nalgebra::Isometry3;

impl ArmScene {
    /// How far the arm is from reaching `palm` cleanly: over the closed-form configurations, the
    /// smallest depth (metres, ≥ 0) of the deepest contact in `phase`; `None` when no
    /// configuration within the joint limits puts the palm there at all.
    pub fn reach_shortfall(&self, palm: &Isometry3<f64>, hand: &HandJoints, phase: ArmPhase) -> Result<Option<f64>, RobotError> {
        Ok(self.shallowest_configuration(palm, hand, phase)?.map(|(depth, _)| depth))
    }

    /// [`Self::reach_shortfall`] with the contact that decides it: the deepest contact of the
    /// configuration whose deepest contact is shallowest (`None` when that configuration is
    /// clear), for saying why the arm does not reach `palm`.
    pub fn reach_shortfall_contact(
        &self,
        palm: &Isometry3<f64>,
        hand: &HandJoints,
        phase: ArmPhase,
    ) -> Result<Option<(f64, Option<ArmContact>)>, RobotError> {
        Ok(self
            .shallowest_configuration(palm, hand, phase)?
            .map(|(depth, pair)| (depth, pair.map(|(link, with, d)| self.named(link, with, d)))))
    }

    /// Over the closed-form configurations that put the palm at `palm`, the smallest depth of the
    /// deepest contact in `phase`, and that contact when it is a penetration.
    fn shallowest_configuration(
        &self,
        palm: &Isometry3<f64>,
        hand: &HandJoints,
        phase: ArmPhase,
    ) -> Result<Option<(f64, Option<Pair>)>, RobotError> {
        let mut best: Option<(f64, Option<Pair>)> = None;
        for s in self.arm.ik_solutions(palm, &crate::ArmIkOptions::default())? {
            let pair = self.deepest_pair(&s.joints, hand, phase, 0.0)?;
            let depth = pair.map_or(0.0, |(_, _, d)| (-d).max(0.0));
            if best.is_none_or(|(b, _)| depth < b) {
                best = Some((depth, pair.filter(|_| depth > 0.0)));
            }
        }
        Ok(best)
    }
}
