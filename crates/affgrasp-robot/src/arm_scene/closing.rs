//! The hand closing at the grasp: the one sweep that the planner's arm term and the motion
//! planner both check, so that the search steers clear of grasps whose closing fingers would
//! strike the table on the way to the contacts.

use super::{ArmContact, ArmPhase, ArmScene};
use crate::{HandJoints, RobotError};

/// Steps of the closing sweep: the hand's joints move linearly from open to closed, checked at
/// 1/10, 2/10, … and the closed hand itself (the open hand at the grasp is the approach's end).
const CLOSING_STEPS: usize = 10;

impl ArmScene {
    /// The first contact below `margin` (in [`ArmPhase::Grasp`]: the object held does not count)
    /// while the hand, with the arm at `arm`, closes from `open` to `closed`; `None` when the
    /// whole sweep is clear.
    pub fn closing_contact(
        &self,
        arm: &[f64; 6],
        (open, closed): (&HandJoints, &HandJoints),
        margin: f64,
    ) -> Result<Option<ArmContact>, RobotError> {
        let (open, closed) = (open.to_array(), closed.to_array());
        for k in 1..=CLOSING_STEPS {
            let s = k as f64 / CLOSING_STEPS as f64;
            let hand = HandJoints::from_array(std::array::from_fn(|i| open[i] + (closed[i] - open[i]) * s));
            if let Some(c) = self.contact(arm, &hand, ArmPhase::Grasp, margin)? {
                return Ok(Some(c));
            }
        }
        Ok(None)
    }
}
