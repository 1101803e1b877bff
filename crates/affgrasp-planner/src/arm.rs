//! The arm term (issue #16): the KR5 must reach the grasp, collision-free, with the object
//! resting on the table at its placement. The planner scores candidates with it during the
//! search ([`ArmCheck::InSearch`]), so that the search climbs toward grasps the arm can execute,
//! or checks only the grasp it returns ([`ArmCheck::AtEnd`], the design before #16, kept for
//! the ablation).
//!
//! The IK is the KR5's closed form (every branch), seeded by the arm's home configuration: the
//! branches that are clear of the table, the obstacles, the object (arm links) and the arm itself
//! are kept, nearest home first, so the motion planner starts from the branch with the least
//! travel.

use crate::PlannerError;
use affgrasp_robot::{ArmConfiguration, ArmContact, ArmPhase, ArmScene, HandJoints, Opening, Sdh};
use nalgebra::Isometry3;
use serde::Serialize;
use std::fmt;

/// Where the planner checks the arm.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum ArmCheck {
    /// Candidates the arm cannot reach collision-free score below every reachable one during the
    /// search, and a grasp counts as found only if the arm reaches it.
    InSearch,
    /// The search ignores the arm; the returned grasp's reach is only reported (the ablation).
    AtEnd,
}

/// The arm's answer for one grasp.
#[derive(Debug, Clone, PartialEq)]
pub struct ArmReach {
    /// The object's pose in the world (robot base) frame.
    pub object_pose: Isometry3<f64>,
    /// The palm's pose in the world frame.
    pub palm_pose: Isometry3<f64>,
    /// How far back along −e the pre-grasp lies ([`crate::PlannerParams::pregrasp_retreat_m`]).
    pub retreat_m: f64,
    /// Every closed-form configuration that puts the palm there without contact and from which
    /// the arm reaches the pre-grasp too, nearest the home configuration first; empty when the
    /// arm cannot reach the grasp.
    pub configurations: Vec<ArmConfiguration>,
    /// How the hand opens on the way in: one of [`Opening::LADDER`] with which the opened hand,
    /// its closing and the pre-grasp are clear ([`Opening::Full`] when none is).
    pub opening: Opening,
}

impl ArmReach {
    /// Whether some configuration reaches the grasp collision-free.
    pub fn reachable(&self) -> bool {
        !self.configurations.is_empty()
    }
}

/// Why the arm does not reach a grasp, read at the closed-form configuration that comes nearest.
#[derive(Debug, Clone, PartialEq)]
pub enum ArmMiss {
    /// No configuration within the joint limits puts the palm there.
    OutOfReach,
    /// At the grasp, the nearest configuration's deepest contact (`distance` < 0: that deep).
    Contact(ArmContact),
    /// The grasp itself is clear; the hand opened there, its closing, the pre-grasp retracted
    /// along −e, or the way in from it, is not.
    PreGrasp,
}

impl fmt::Display for ArmMiss {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            ArmMiss::OutOfReach => write!(f, "no arm configuration within the joint limits puts the palm there"),
            ArmMiss::Contact(c) => write!(f, "{} meets {}, {:.1} mm deep", c.link, c.with, -1000.0 * c.distance),
            ArmMiss::PreGrasp => {
                write!(f, "the grasp is clear, but not the hand opened or closing there, the pre-grasp, or the straight way in from it")
            }
        }
    }
}

/// The scene and seed the arm term uses during one planning run.
pub(crate) struct ArmTerm {
    pub scene: ArmScene,
    pub home: [f64; 6],
    /// Allowed penetration (the planner's collision tolerance, as a negative margin).
    pub margin: f64,
    /// [`crate::PlannerParams::pregrasp_retreat_m`].
    pub retreat_m: f64,
    /// The hand, for opening it ([`Sdh::opened`]).
    pub sdh: Sdh,
    /// [`crate::PlannerParams::hand_open_rad`].
    pub open_rad: f64,
}

/// The shortfall charged (metres) when no arm configuration puts the palm at the grasp at all:
/// more than any contact depth the workcell's links produce, so the search prefers a grasp the
/// arm reaches with a collision over one it cannot reach.
const OUT_OF_REACH_SHORTFALL: f64 = 0.2;

impl ArmTerm {
    /// How far the arm is from reaching the grasp cleanly (metres): the deepest contact of its
    /// best configuration, or [`OUT_OF_REACH_SHORTFALL`] when none reaches it.
    pub fn shortfall(&self, palm_in_object: &Isometry3<f64>, hand: &HandJoints) -> Result<f64, PlannerError> {
        let palm_pose = self.scene.object_pose() * palm_in_object;
        Ok(self.scene.reach_shortfall(&palm_pose, hand, ArmPhase::Grasp)?.unwrap_or(OUT_OF_REACH_SHORTFALL))
    }

    /// Why the arm does not reach the palm at `palm_in_object` with the hand at `hand`.
    pub fn miss(&self, palm_in_object: &Isometry3<f64>, hand: &HandJoints) -> Result<ArmMiss, PlannerError> {
        let palm_pose = self.scene.object_pose() * palm_in_object;
        Ok(match self.scene.reach_shortfall_contact(&palm_pose, hand, ArmPhase::Grasp)? {
            None => ArmMiss::OutOfReach,
            Some((depth, Some(contact))) if depth > -self.margin => ArmMiss::Contact(contact),
            Some(_) => ArmMiss::PreGrasp,
        })
    }

    /// The arm's answer for the palm at `palm_in_object` (object frame) with the hand at `hand`,
    /// opened in turn as [`Opening::LADDER`] lists until one opening is clear.
    pub fn reach(&self, palm_in_object: &Isometry3<f64>, hand: &HandJoints) -> Result<ArmReach, PlannerError> {
        let mut reaches = self.reaches(palm_in_object, hand, true)?;
        Ok(if reaches.is_empty() { self.unreached(palm_in_object) } else { reaches.swap_remove(0) })
    }

    /// The arm's answers for every opening of [`Opening::LADDER`] with which it reaches the grasp,
    /// in that order: the hand closes differently from each, and the physics check may hold the
    /// object with one and not the other.
    pub fn reach_each(&self, palm_in_object: &Isometry3<f64>, hand: &HandJoints) -> Result<Vec<ArmReach>, PlannerError> {
        self.reaches(palm_in_object, hand, false)
    }

    /// The reaching answers, in [`Opening::LADDER`] order (only the first with `first_only`):
    /// the arm's configurations at the grasp and the pre-grasp are found once, and each opening
    /// only checks the opened hand and its closing there.
    fn reaches(&self, palm_in_object: &Isometry3<f64>, hand: &HandJoints, first_only: bool) -> Result<Vec<ArmReach>, PlannerError> {
        let object_pose = *self.scene.object_pose();
        let palm_pose = object_pose * palm_in_object;
        let approaches = self.scene.grasp_approaches(&palm_pose, hand, self.margin, (self.retreat_m, &self.home))?;
        let mut out = Vec::new();
        if approaches.is_empty() {
            return Ok(out);
        }
        for opening in Opening::LADDER {
            let open = self.sdh.opened(hand, self.open_rad, opening);
            let configurations = self.scene.clear_opened(&approaches, (hand, &open), self.margin)?;
            if !configurations.is_empty() {
                out.push(ArmReach { object_pose, palm_pose, retreat_m: self.retreat_m, configurations, opening });
                if first_only {
                    break;
                }
            }
        }
        Ok(out)
    }

    /// The answer for a grasp the arm reaches with no opening.
    fn unreached(&self, palm_in_object: &Isometry3<f64>) -> ArmReach {
        let object_pose = *self.scene.object_pose();
        let palm_pose = object_pose * palm_in_object;
        ArmReach { object_pose, palm_pose, retreat_m: self.retreat_m, configurations: Vec::new(), opening: Opening::Full }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use affgrasp_geometry::TriMesh;
    use affgrasp_robot::{Kr5Arm, Workcell};
    use nalgebra::Translation3;

    /// The hand pointing down beside a small box, its fingers leaning in, `height_m` above where
    /// the straight fingers' tips would touch the table; the arm term and the palm in the
    /// object frame.
    fn leaning_pinch(height_m: f64) -> (ArmTerm, Isometry3<f64>, HandJoints) {
        let cell = Workcell::bundled().unwrap();
        let arm = Kr5Arm::new().unwrap();
        let object = TriMesh::cuboid([0.03, 0.03, 0.05]).unwrap();
        let pose = cell.object_pose(&cell.default_object, object.vertices()).unwrap();
        let scene = ArmScene::new(&arm, &cell, &object, pose, &[]).unwrap();
        let down = arm.palm_pose(&cell.home_joints_rad).unwrap().rotation;
        let palm = Isometry3::from_parts(Translation3::new(0.55, 0.2, cell.table_top_z() + 0.246 + height_m), down);
        let closed = HandJoints { swivel: 0.0, flexion: [[0.35, 0.0], [0.35, 0.0], [-0.35, 0.0]] };
        let term = ArmTerm {
            scene,
            home: cell.home_joints_rad,
            margin: -0.001,
            retreat_m: 0.1,
            sdh: Sdh::new().unwrap(),
            open_rad: std::f64::consts::PI,
        };
        (term, pose.inverse() * palm, closed)
    }

    /// Fully opened, fingers that lean in at the grasp swing through vertical on the way in and
    /// strike the table 3 mm below their straight tips; opened at the distal joints only they
    /// close clear, so the arm term offers that opening (issue #17, the pinch of a tool lying
    /// on the table), or with the distal joints turned out only a little ([`Opening::Narrow`]),
    /// and offers every opening where all are clear.
    #[test]
    fn a_grasp_whose_full_opening_strikes_the_table_is_reached_opened_at_the_distal_joints() {
        let (term, palm, closed) = leaning_pinch(-0.003);
        let reach = term.reach(&palm, &closed).unwrap();
        assert!(reach.reachable() && reach.opening == Opening::Distal, "{:?}", reach.opening);
        let each: Vec<Opening> = term.reach_each(&palm, &closed).unwrap().iter().map(|r| r.opening).collect();
        assert_eq!(each, [Opening::Distal, Opening::Narrow]);

        let (term, palm, closed) = leaning_pinch(0.03);
        let each: Vec<Opening> = term.reach_each(&palm, &closed).unwrap().iter().map(|r| r.opening).collect();
        assert_eq!(each, Opening::LADDER, "3 cm higher every opening closes clear, the full one first");
        assert_eq!(term.reach(&palm, &closed).unwrap().opening, Opening::Full);
    }
}
