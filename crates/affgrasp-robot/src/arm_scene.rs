//! The KR5 carrying the SDH in its workcell: the table, box obstacles on it and the object
//! resting there, all in the world frame, with the one collision predicate that the planner's arm
//! term and the motion planner share ([`ArmScene::contact`]).
//!
//! Which contacts count depends on what the robot is doing ([`ArmPhase`]): in transit every link
//! must keep clear of everything; on the approach the pads arrive at the object and may touch it;
//! at the grasp the hand holds the object (the planner checked the hand against the object in the
//! object frame with its own tolerances); while carrying it the object moves with the hand. The
//! table is solid in every phase, for the fingertips too: a fingertip planned below the table top
//! stops on it when the hand closes (the physics check shows that), so such a grasp is not one
//! the robot can execute. The base and the A1 turret stand on the table by construction.

mod closing;
mod shortfall;

use crate::collision::{signed_distance, CollisionModel, KR5_SDH_ALLOWED_PAIRS};
use crate::{HandJoints, IkBranch, Kr5Arm, ObjectCollider, RobotError, Workcell};
use affgrasp_geometry::parry_bridge::isometry_to_parry;
use affgrasp_geometry::TriMesh;
use nalgebra::{Isometry3, Vector3};
use parry3d::bounding_volume::{Aabb, BoundingVolume};
use parry3d::math::Pose;
use parry3d::shape::SharedShape;

/// Links standing on the table by construction (the base and the turret turning on it).
const TABLE_MOUNTED_LINKS: [&str; 2] = ["kr5_base_link", "kr5_link_1"];

/// A box on the table the arm must keep clear of (world frame).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct BoxObstacle {
    /// Pose of the box's centre.
    pub pose: Isometry3<f64>,
    /// Half its edge lengths (metres).
    pub half_extents: Vector3<f64>,
}

/// What the robot is doing, which decides the contacts that are allowed.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ArmPhase {
    /// Moving between home and the pre-grasp: nothing may touch anything.
    Transit,
    /// Moving straight in to the grasp with the hand open: the distal links (the pads) may touch
    /// the object.
    Approach,
    /// At the grasp, and while the hand closes: the hand may touch the object.
    Grasp,
    /// Lifting the object: it moves with the hand, so only the table and the obstacles count.
    Carry,
}

/// A contact [`ArmScene::contact`] or [`ArmScene::reach_shortfall_contact`] found.
#[derive(Debug, Clone, PartialEq)]
pub struct ArmContact {
    /// The robot link.
    pub link: String,
    /// `table`, `object`, `obstacle N` (from 0) or another robot link.
    pub with: String,
    /// Signed distance (metres; negative = penetration), below the margin asked for.
    pub distance: f64,
}

/// An arm configuration that puts the palm at a target without a contact.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ArmConfiguration {
    /// A1 … A6 (radians).
    pub joints: [f64; 6],
    /// Which closed-form configuration it is.
    pub branch: IkBranch,
}

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Role {
    /// Base and turret: skip the table.
    Mounted,
    Arm,
    HandBody,
    /// Distal links, carrying the pads.
    HandDistal,
}

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Kind {
    Table,
    Obstacle(usize),
    Object,
}

/// What a robot link met: an obstacle or another link.
#[derive(Debug, Clone, Copy)]
enum Other {
    Obstacle(Kind),
    Link(usize),
}

/// A checked pair: the robot link, what it met, their signed distance (metres).
type Pair = (usize, Other, f64);

#[derive(Clone)]
struct Obstacle {
    kind: Kind,
    shape: SharedShape,
    pose: Pose,
    aabb: Aabb,
}

/// The robot in its workcell with the object and any obstacles.
#[derive(Clone)]
pub struct ArmScene {
    arm: Kr5Arm,
    collision: CollisionModel,
    workcell: Workcell,
    object_pose: Isometry3<f64>,
    obstacles: Vec<Obstacle>,
    roles: Vec<Role>,
}

impl std::fmt::Debug for ArmScene {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("ArmScene").field("object_pose", &self.object_pose).field("obstacles", &self.obstacles.len()).finish()
    }
}

impl ArmScene {
    /// The arm in `workcell` with `object` (vertices in its own frame) resting at `object_pose`
    /// (world frame, e.g. from [`Workcell::object_pose`]) and the box `obstacles`.
    pub fn new(
        arm: &Kr5Arm,
        workcell: &Workcell,
        object: &TriMesh,
        object_pose: Isometry3<f64>,
        obstacles: &[BoxObstacle],
    ) -> Result<Self, RobotError> {
        let mut placed = Vec::with_capacity(obstacles.len() + 2);
        let (table_pose, half) = workcell.table_box();
        placed.push(Obstacle::new(Kind::Table, cuboid(&half)?, &table_pose));
        for (i, b) in obstacles.iter().enumerate() {
            if !(b.pose.translation.vector.iter().chain(b.pose.rotation.coords.iter()).all(|v| v.is_finite())) {
                return Err(RobotError::InvalidInput { name: "obstacle", reason: format!("obstacle {i}'s pose is not finite") });
            }
            placed.push(Obstacle::new(Kind::Obstacle(i), cuboid(&b.half_extents)?, &b.pose));
        }
        let object_collider = ObjectCollider::from_mesh(object, object_pose)?;
        placed.push(Obstacle::new(Kind::Object, object_collider.shape.clone(), &object_pose));
        let model = arm.model();
        let roles = model
            .links()
            .iter()
            .map(|l| match l.name.as_str() {
                n if TABLE_MOUNTED_LINKS.contains(&n) => Role::Mounted,
                n if n.starts_with("sdh_") && n.ends_with("_distal") => Role::HandDistal,
                n if n.starts_with("sdh_") => Role::HandBody,
                _ => Role::Arm,
            })
            .collect();
        Ok(ArmScene {
            arm: arm.clone(),
            collision: CollisionModel::new(model, &KR5_SDH_ALLOWED_PAIRS),
            workcell: workcell.clone(),
            object_pose,
            obstacles: placed,
            roles,
        })
    }

    /// The arm.
    pub fn arm(&self) -> &Kr5Arm {
        &self.arm
    }

    /// The workcell.
    pub fn workcell(&self) -> &Workcell {
        &self.workcell
    }

    /// The object's pose in the world frame.
    pub fn object_pose(&self) -> &Isometry3<f64> {
        &self.object_pose
    }

    /// The deepest contact in `phase`: the smallest signed distance (metres) over every pair
    /// [`Self::contact`] checks whose bounding boxes come within `reach` of each other, or `None`
    /// when no pair does. The planner's arm term grades unreachable grasps by it.
    pub fn deepest_contact(&self, arm: &[f64; 6], hand: &HandJoints, phase: ArmPhase, reach: f64) -> Result<Option<f64>, RobotError> {
        Ok(self.deepest_pair(arm, hand, phase, reach)?.map(|(_, _, d)| d))
    }

    /// [`Self::deepest_contact`]'s pair: (link, what it meets, signed distance).
    fn deepest_pair(
        &self,
        arm: &[f64; 6],
        hand: &HandJoints,
        phase: ArmPhase,
        reach: f64,
    ) -> Result<Option<(usize, Other, f64)>, RobotError> {
        let mut deepest: Option<(usize, Other, f64)> = None;
        self.visit_pairs(arm, hand, phase, reach, &mut |link, with, d| {
            if deepest.is_none_or(|(_, _, x)| d < x) {
                deepest = Some((link, with, d));
            }
            false
        })?;
        Ok(deepest)
    }

    /// The first link whose signed distance to something it must avoid in `phase` is below
    /// `margin` (metres; negative allows that much penetration), or `None` when the configuration
    /// is clear. Errors when a joint is beyond its limits.
    ///
    /// Two of the hand's own links are held to `margin` only where it allows penetration: they
    /// keep their distance wherever the arm moves the hand, so a clearance margin (the transit's)
    /// between them guards against nothing, and would turn down at home a hand shape that was
    /// clear at the grasp.
    pub fn contact(&self, arm: &[f64; 6], hand: &HandJoints, phase: ArmPhase, margin: f64) -> Result<Option<ArmContact>, RobotError> {
        let mut found = None;
        self.visit_pairs(arm, hand, phase, margin, &mut |link, with, d| {
            let threshold = if self.within_hand(link, with) { margin.min(0.0) } else { margin };
            if d < threshold {
                found = Some((link, with, d));
                return true;
            }
            false
        })?;
        Ok(found.map(|(link, with, d)| self.named(link, with, d)))
    }

    /// Whether a visited pair is two links of the hand.
    fn within_hand(&self, link: usize, with: Other) -> bool {
        let hand = |l: usize| matches!(self.roles[l], Role::HandBody | Role::HandDistal);
        matches!(with, Other::Link(other) if hand(link) && hand(other))
    }

    /// A visited pair, with its names.
    fn named(&self, link: usize, with: Other, distance: f64) -> ArmContact {
        let name = |link: usize| self.collision.link_names[link].clone();
        let with = match with {
            Other::Obstacle(kind) => kind.name(),
            Other::Link(other) => name(other),
        };
        ArmContact { link: name(link), with, distance }
    }

    /// Calls `visit(link, other, signed distance)` for every pair checked in `phase` whose
    /// bounding boxes come within `margin` (at least 0) of each other, until it returns `true`.
    fn visit_pairs(
        &self,
        arm: &[f64; 6],
        hand: &HandJoints,
        phase: ArmPhase,
        margin: f64,
        visit: &mut dyn FnMut(usize, Other, f64) -> bool,
    ) -> Result<(), RobotError> {
        let poses = self.arm.link_poses(arm, hand)?;
        let loosen = margin.max(0.0) as f32;
        let placed: Vec<(usize, Pose, &SharedShape, Aabb)> = self
            .collision
            .shapes
            .iter()
            .map(|(link, local, shape)| {
                let pose = isometry_to_parry(&(poses[*link] * local));
                let aabb = shape.compute_aabb(&pose).loosened(loosen);
                (*link, pose, shape, aabb)
            })
            .collect();
        for (link, pose, shape, aabb) in &placed {
            for o in &self.obstacles {
                if !checked(self.roles[*link], o.kind, phase) || !aabb.intersects(&o.aabb) {
                    continue;
                }
                let d = signed_distance(pose, shape.as_ref(), &o.pose, o.shape.as_ref())?;
                if visit(*link, Other::Obstacle(o.kind), d) {
                    return Ok(());
                }
            }
        }
        for (i, (la, pa, sa, aa)) in placed.iter().enumerate() {
            for (lb, pb, sb, ab) in &placed[i + 1..] {
                if !self.collision.checks_pair(*la, *lb) || !aa.intersects(ab) {
                    continue;
                }
                let d = signed_distance(pa, sa.as_ref(), pb, sb.as_ref())?;
                if visit(*la, Other::Link(*lb), d) {
                    return Ok(());
                }
            }
        }
        Ok(())
    }

    /// Every closed-form arm configuration that puts the palm at `palm` (world frame) with no
    /// contact in `phase` below `margin`, nearest `seed` first (largest joint difference, ties in
    /// the closed form's branch order): the arm's IK seeded by the configuration it comes from.
    pub fn reach(
        &self,
        palm: &Isometry3<f64>,
        hand: &HandJoints,
        phase: ArmPhase,
        margin: f64,
        seed: &[f64; 6],
    ) -> Result<Vec<ArmConfiguration>, RobotError> {
        let options = crate::ArmIkOptions::default();
        let mut out = Vec::new();
        for s in self.arm.ik_solutions(palm, &options)? {
            if self.contact(&s.joints, hand, phase, margin)?.is_none() {
                out.push(ArmConfiguration { joints: s.joints, branch: s.branch });
            }
        }
        out.sort_by(|a, b| joint_distance(&a.joints, seed).total_cmp(&joint_distance(&b.joints, seed)));
        Ok(out)
    }
}

/// Largest joint change (radians) between the grasp configuration and the pre-grasp one that
/// [`ArmScene::reach_with_pregrasp`] accepts as the same arm posture: over a retreat of ~10 cm
/// the arm's joints move by a few tenths of a radian; a larger jump is another branch.
const PREGRASP_JUMP_RAD: f64 = 1.0;

/// A configuration that puts the palm at the grasp without contact with the hand closed, and
/// the pre-grasp configuration the arm comes in from, in about the same posture.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct GraspApproach {
    /// At the grasp.
    pub grasp: ArmConfiguration,
    /// At the pre-grasp (A1 … A6, radians).
    pub pregrasp: [f64; 6],
}

impl ArmScene {
    /// [`Self::reach`] with the closed hand `hand`, each configuration paired with the one that
    /// reaches the pre-grasp `retreat_m` back along the palm normal −e in about the same posture
    /// (a grasp reached only with the wrist folded against the base cannot be approached); the
    /// open hand is not checked yet ([`Self::clear_opened`]).
    pub fn grasp_approaches(
        &self,
        palm: &Isometry3<f64>,
        hand: &HandJoints,
        margin: f64,
        (retreat_m, seed): (f64, &[f64; 6]),
    ) -> Result<Vec<GraspApproach>, RobotError> {
        let e = palm.rotation * Vector3::z();
        let pregrasp = nalgebra::Translation3::from(-e * retreat_m) * palm;
        let solutions = self.arm.ik_solutions(&pregrasp, &crate::ArmIkOptions::default())?;
        let limits = self.arm.arm_limits();
        let mut out = Vec::new();
        for c in self.reach(palm, hand, ArmPhase::Grasp, margin, seed)? {
            let nearest = solutions
                .iter()
                .map(|s| nearest_turns(&s.joints, &c.joints, &limits))
                .min_by(|a, b| joint_distance(a, &c.joints).total_cmp(&joint_distance(b, &c.joints)));
            if let Some(q) = nearest.filter(|q| joint_distance(q, &c.joints) <= PREGRASP_JUMP_RAD) {
                out.push(GraspApproach { grasp: c, pregrasp: q });
            }
        }
        Ok(out)
    }

    /// The grasp configurations of `approaches` at which the hand opened to `open` is clear too
    /// (in [`ArmPhase::Approach`]), at the grasp and at the pre-grasp, and from which it closes
    /// to `hand` without striking anything ([`Self::closing_contact`]).
    pub fn clear_opened(
        &self,
        approaches: &[GraspApproach],
        (hand, open): (&HandJoints, &HandJoints),
        margin: f64,
    ) -> Result<Vec<ArmConfiguration>, RobotError> {
        let mut out = Vec::new();
        for a in approaches {
            // The ten-step closing sweep last: the single poses are cheaper to rule out.
            let clear = self.contact(&a.grasp.joints, open, ArmPhase::Approach, margin)?.is_none()
                && self.contact(&a.pregrasp, open, ArmPhase::Approach, margin)?.is_none()
                && self.closing_contact(&a.grasp.joints, (open, hand), margin)?.is_none();
            if clear {
                out.push(a.grasp);
            }
        }
        Ok(out)
    }

    /// [`Self::grasp_approaches`] then [`Self::clear_opened`]: the configurations that reach the
    /// grasp with the closed hand `hand` and the pre-grasp, and are clear with the hand opened to
    /// `open` and while it closes.
    pub fn reach_with_pregrasp(
        &self,
        palm: &Isometry3<f64>,
        (hand, open): (&HandJoints, &HandJoints),
        margin: f64,
        retreat: (f64, &[f64; 6]),
    ) -> Result<Vec<ArmConfiguration>, RobotError> {
        self.clear_opened(&self.grasp_approaches(palm, hand, margin, retreat)?, (hand, open), margin)
    }
}

/// `q` with each angle moved by whole turns to lie nearest `reference` within `limits` (the
/// closed form returns angles nearest zero; a path needs them nearest where the arm is).
pub fn nearest_turns(q: &[f64; 6], reference: &[f64; 6], limits: &[(f64, f64); 6]) -> [f64; 6] {
    std::array::from_fn(|i| {
        let (lo, hi) = limits[i];
        (-2..=2)
            .map(|k| q[i] + std::f64::consts::TAU * k as f64)
            .filter(|a| *a >= lo && *a <= hi)
            .min_by(|a, b| (a - reference[i]).abs().total_cmp(&(b - reference[i]).abs()))
            .unwrap_or(q[i])
    })
}

/// The largest absolute joint difference (radians).
pub fn joint_distance(a: &[f64; 6], b: &[f64; 6]) -> f64 {
    a.iter().zip(b).map(|(x, y)| (x - y).abs()).fold(0.0, f64::max)
}

/// Whether a link of `role` is checked against an obstacle of `kind` in `phase`.
fn checked(role: Role, kind: Kind, phase: ArmPhase) -> bool {
    !matches!(
        (kind, role, phase),
        (Kind::Table, Role::Mounted, _)
            | (Kind::Object, _, ArmPhase::Carry)
            | (Kind::Object, Role::HandBody | Role::HandDistal, ArmPhase::Grasp)
            | (Kind::Object, Role::HandDistal, ArmPhase::Approach)
    )
}

fn cuboid(half: &Vector3<f64>) -> Result<SharedShape, RobotError> {
    if !(half.iter().all(|h| h.is_finite() && *h > 0.0)) {
        return Err(RobotError::InvalidInput { name: "obstacle", reason: format!("half extents must be positive, got {half:?}") });
    }
    Ok(SharedShape::cuboid(half.x as f32, half.y as f32, half.z as f32))
}

impl Obstacle {
    fn new(kind: Kind, shape: SharedShape, pose: &Isometry3<f64>) -> Self {
        let pose = isometry_to_parry(pose);
        let aabb = shape.compute_aabb(&pose);
        Obstacle { kind, shape, pose, aabb }
    }
}

impl Kind {
    fn name(self) -> String {
        match self {
            Kind::Table => "table".into(),
            Kind::Obstacle(i) => format!("obstacle {i}"),
            Kind::Object => "object".into(),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The transit's 5 mm clearance margin once held the hand's own links apart too, so that a
    /// hand shape clear at the grasp was turned down at home ("the home configuration is in
    /// collision: sdh_finger_1_proximal meets the sdh_thumb_proximal", issue #16). Hand shapes
    /// over a grid of swivel and flexion values: those with two hand links nearer than the
    /// margin but apart are clear, those with two hand links overlapping are not.
    #[test]
    fn regression_the_transit_margin_does_not_hold_the_hands_own_links_apart() {
        let cell = Workcell::bundled().unwrap();
        let arm = Kr5Arm::new().unwrap();
        let object = TriMesh::cuboid([0.03, 0.03, 0.05]).unwrap();
        let pose = cell.object_pose(&cell.default_object, object.vertices()).unwrap();
        let scene = ArmScene::new(&arm, &cell, &object, pose, &[]).unwrap();
        let home = cell.home_joints_rad;
        let margin = 0.005;
        let (mut near, mut overlapping) = (0, 0);
        for swivel in (0..=15).map(|k| f64::from(k) * 0.1) {
            for finger in (-6..=6).map(|k| f64::from(k) * 0.25) {
                for thumb in (-6..=6).map(|k| f64::from(k) * 0.25) {
                    let hand = HandJoints { swivel, flexion: [[finger, 0.3], [finger, 0.3], [thumb, 0.3]] };
                    // The least distance between two hand links, and between anything else.
                    let (mut own, mut rest) = (f64::INFINITY, f64::INFINITY);
                    scene
                        .visit_pairs(&home, &hand, ArmPhase::Transit, margin, &mut |link, with, d| {
                            let least = if scene.within_hand(link, with) { &mut own } else { &mut rest };
                            *least = least.min(d);
                            false
                        })
                        .unwrap();
                    if rest < margin {
                        continue;
                    }
                    let contact = scene.contact(&home, &hand, ArmPhase::Transit, margin).unwrap();
                    if own < 0.0 {
                        overlapping += 1;
                        let c = contact.expect("overlapping hand links are a contact");
                        assert!(c.link.starts_with("sdh_") && c.with.starts_with("sdh_"), "{c:?}");
                    } else {
                        near += usize::from(own < margin);
                        assert_eq!(contact, None, "swivel {swivel}, flexion {finger} / thumb {thumb}: hand links {own} m apart");
                    }
                }
            }
        }
        assert!(near > 0 && overlapping > 0, "the grid must hold both kinds: {near} near, {overlapping} overlapping");
    }
}
