//! The objective of Eq. 5, O(γ) = Q(γ) / (R(γ) + β(1 − a·e(γ)) + α), for an ordered contact
//! triple γ = (finger 1, finger 2, thumb), with the cheap rejections in front of the costly parts.

use crate::arm::ArmTerm;
use crate::hold::drive_load;
use crate::{GraspProblem, PlannerError, PlannerParams, PlannerRobot};
use affgrasp_quality::{epsilon_if_force_closure, Contact};
use affgrasp_robot::{ContactTarget, FingertipIkOptions, HandFit, RobotError};
use nalgebra::{Isometry3, Vector3};
use std::time::Instant;

/// What one triple scored. Scores order every triple in tiers: feasible force-closure triples
/// (R ≤ max_residual, ∠(a, e) ≤ θ, with the arm in the search reached by the arm without
/// contact, and with the object's load given held by the finger drives) by O(γ), then
/// infeasible force-closure triples by O(γ),
/// then non-closure triples, then rejected ones — so the search climbs toward feasible grasps.
/// Inside the non-closure tiers the score falls with the triple's [`closure_gap`], so that the
/// search climbs toward contacts whose normals oppose one another instead of walking a plateau.
#[derive(Debug, Clone, Copy)]
pub(crate) enum Verdict {
    /// Two contacts closer than [`PlannerParams::min_contact_separation`].
    TooClose,
    /// The friction cones lie in one open half-space: no force closure, found without ε; with
    /// the triple's [`closure_gap`].
    OpenHalfSpace { gap: f64 },
    /// ε says the grasp is not force closure; with the triple's [`closure_gap`].
    NoClosure { gap: f64 },
    /// Force closure: ε, the hand fit, O(γ), whether the fit meets the residual and
    /// approach-cone limits (and, with the arm in the search, the arm reaches it, and the drives
    /// hold the load), when the arm was what turned it down, how far it fell short
    /// ([`ArmTerm::shortfall`]), and the drive load when it was computed ([`drive_load`]).
    Scored { epsilon: f64, fit: HandFit, objective: f64, feasible: bool, arm_shortfall: Option<f64>, drive_load: Option<f64> },
}

/// A triple the drives cannot hold has [`PlannerParams::arm_penalty`] times its drive load added
/// to the denominator of Eq. 5, so that the climb heads for grasps needing less of the drives;
/// loads beyond this (and contacts that cannot balance the load at all, an infinite load) count
/// as this.
const MAX_GRADED_LOAD: f64 = 10.0;

/// Offset between score tiers; O(γ) ≤ ε/α stays far below it (ε < 1, α ≥ 1e-4 → O < 1e4 only
/// for absurd α, see [`PlannerParams::validate`]).
const TIER: f64 = 1e6;

impl Verdict {
    pub fn score(&self) -> f64 {
        match self {
            Verdict::TooClose => -4.0 * TIER,
            Verdict::OpenHalfSpace { gap } => -3.0 * TIER - gap,
            Verdict::NoClosure { gap } => -2.0 * TIER - gap,
            Verdict::Scored { objective, feasible: false, .. } => objective - TIER,
            Verdict::Scored { objective, feasible: true, .. } => *objective,
        }
    }
}

/// Where the evaluations went: counts and the time inside ε and the fingertip IK.
#[derive(Debug, Clone, Copy, Default, PartialEq, serde::Serialize)]
pub struct SearchStats {
    /// Triples evaluated (cache misses).
    pub evaluations: usize,
    /// Triples found in the per-restart cache.
    pub cache_hits: usize,
    /// Rejected because two contacts coincide.
    pub too_close: usize,
    /// Rejected by the half-space test before ε.
    pub half_space_rejects: usize,
    /// ε computations.
    pub epsilon_calls: usize,
    /// ε computations that found no force closure.
    pub no_closure: usize,
    /// Fingertip IK fits (one per force-closure triple).
    pub ik_calls: usize,
    /// Seconds inside ε.
    pub epsilon_s: f64,
    /// Seconds inside the fingertip IK.
    pub ik_s: f64,
    /// Arm checks (IK and collision) of otherwise feasible triples during the search.
    pub arm_calls: usize,
    /// Of those, the triples the arm could not reach collision-free.
    pub arm_unreachable: usize,
    /// Seconds inside the arm checks.
    pub arm_s: f64,
    /// Hold checks ([`crate::hold`]) of triples otherwise feasible (the arm reaching them), with
    /// the object's load given.
    pub hold_calls: usize,
    /// Of those, the triples whose finger drives cannot hold the load.
    pub weak_holds: usize,
    /// The least drive load of those triples (a fraction of the limits; infinite where the
    /// contacts cannot balance the load at all), `None` before the first.
    pub least_weak_load: Option<f64>,
    /// Seconds inside the hold checks.
    pub hold_s: f64,
}

impl SearchStats {
    pub(crate) fn add(&mut self, other: &SearchStats) {
        self.evaluations += other.evaluations;
        self.cache_hits += other.cache_hits;
        self.too_close += other.too_close;
        self.half_space_rejects += other.half_space_rejects;
        self.epsilon_calls += other.epsilon_calls;
        self.no_closure += other.no_closure;
        self.ik_calls += other.ik_calls;
        self.epsilon_s += other.epsilon_s;
        self.ik_s += other.ik_s;
        self.arm_calls += other.arm_calls;
        self.arm_unreachable += other.arm_unreachable;
        self.arm_s += other.arm_s;
        self.hold_calls += other.hold_calls;
        self.weak_holds += other.weak_holds;
        self.least_weak_load = least(self.least_weak_load, other.least_weak_load);
        self.hold_s += other.hold_s;
    }
}

pub(crate) struct Objective<'a> {
    pub problem: &'a GraspProblem,
    /// The arm term, when the arm is checked during the search.
    pub arm: Option<&'a ArmTerm>,
    pub robot: &'a PlannerRobot,
    pub params: &'a PlannerParams,
    pub ik_options: FingertipIkOptions,
    /// sin of the friction-cone half-angle atan μ.
    sin_cone: f64,
    /// cos θ of the approach cone (−1 without one).
    cos_tolerance: f64,
}

impl<'a> Objective<'a> {
    pub fn new(problem: &'a GraspProblem, robot: &'a PlannerRobot, params: &'a PlannerParams, arm: Option<&'a ArmTerm>) -> Self {
        let sin_cone = problem.quality.friction.atan().sin();
        let cos_tolerance = problem.approach.map_or(-1.0, |a| a.tolerance_deg.to_radians().cos());
        Objective { problem, arm, robot, params, ik_options: FingertipIkOptions::default(), sin_cone, cos_tolerance }
    }

    /// The fingertip targets of a triple, in [`affgrasp_robot::Finger::ALL`] order.
    pub fn targets(&self, triple: [usize; 3]) -> [ContactTarget; 3] {
        triple.map(|i| ContactTarget { position: self.problem.points[i], normal: self.problem.normals[i] })
    }

    pub fn evaluate(&self, triple: [usize; 3], stats: &mut SearchStats) -> Result<Verdict, PlannerError> {
        stats.evaluations += 1;
        let p = &self.problem.points;
        let min_sq = self.params.min_contact_separation.powi(2);
        let pairs = [(0, 1), (0, 2), (1, 2)];
        if pairs.iter().any(|&(a, b)| (p[triple[a]] - p[triple[b]]).norm_squared() < min_sq) {
            stats.too_close += 1;
            return Ok(Verdict::TooClose);
        }
        let inward = triple.map(|i| -self.problem.normals[i].into_inner());
        if self.cones_in_open_half_space(&inward) {
            stats.half_space_rejects += 1;
            return Ok(Verdict::OpenHalfSpace { gap: closure_gap(&inward) });
        }
        let contacts = triple.map(|i| Contact::new(p[i], self.problem.normals[i].into_inner()));
        let start = Instant::now();
        let epsilon = epsilon_if_force_closure(&contacts, &self.problem.quality)?;
        stats.epsilon_calls += 1;
        stats.epsilon_s += start.elapsed().as_secs_f64();
        let Some(epsilon) = epsilon.filter(|e| *e > 0.0) else {
            stats.no_closure += 1;
            return Ok(Verdict::NoClosure { gap: closure_gap(&inward) });
        };
        let targets = self.targets(triple);
        let start = Instant::now();
        let fit = self.robot.sdh.fit_fingertips_accepting(&targets, &self.ik_options, &mut |fit| self.usable(fit))?.fit;
        stats.ik_calls += 1;
        stats.ik_s += start.elapsed().as_secs_f64();
        let (misalignment, within_cone) = self.approach_terms(&fit);
        let mut feasible = within_cone && fit.residual <= self.params.max_residual;
        let mut arm_shortfall = None;
        if let (true, Some(arm)) = (feasible, self.arm) {
            let start = Instant::now();
            let reachable = arm.reach(&fit.palm_pose, &fit.joints)?.reachable();
            stats.arm_calls += 1;
            stats.arm_s += start.elapsed().as_secs_f64();
            if !reachable {
                stats.arm_unreachable += 1;
                feasible = false;
                arm_shortfall = Some(arm.shortfall(&fit.palm_pose, &fit.joints)?);
            }
        }
        let mut load = None;
        if feasible && self.problem.load.is_some() {
            let start = Instant::now();
            load = drive_load(self.problem, self.robot, &fit, &targets, self.params.hold_acceleration_g)?;
            stats.hold_calls += 1;
            stats.hold_s += start.elapsed().as_secs_f64();
        }
        let weak_load = load.filter(|l| *l > 1.0);
        if weak_load.is_some() {
            stats.weak_holds += 1;
            stats.least_weak_load = least(stats.least_weak_load, weak_load);
            feasible = false;
        }
        let arm_penalty = arm_shortfall.map_or(0.0, |s| self.params.arm_penalty + s);
        let hold_penalty = weak_load.map_or(0.0, |l| self.params.arm_penalty * l.min(MAX_GRADED_LOAD));
        let objective = epsilon / (fit.residual + misalignment + self.params.alpha + arm_penalty + hold_penalty);
        Ok(Verdict::Scored { epsilon, fit, objective, feasible, arm_shortfall, drive_load: load })
    }

    /// The misalignment term β(1 − a·e) of Eq. 5 and whether e lies inside the approach cone D.
    fn approach_terms(&self, fit: &HandFit) -> (f64, bool) {
        match &self.problem.approach {
            Some(a) => {
                let cos = a.alignment(&fit.approach());
                (self.params.beta * (1.0 - cos), cos >= self.cos_tolerance)
            }
            None => (0.0, true),
        }
    }

    /// Whether the fingertip IK should settle for `fit`: it meets the residual and approach-cone
    /// limits and the hand keeps its links out of one another (to within
    /// [`PlannerParams::collision_tolerance`], as the arm's check at the grasp holds them). A hand
    /// through itself is a grasp no arm executes, so the IK is asked for another shape; where it
    /// has none that meets the limits, it returns its best fit, and the arm's check charges the
    /// collision as before — a clear fit outside the limits would escape that charge and draw
    /// the search toward grasps it can never use.
    fn usable(&self, fit: &HandFit) -> Result<bool, RobotError> {
        if fit.residual > self.params.max_residual || !self.approach_terms(fit).1 {
            return Ok(false);
        }
        let poses = self.robot.sdh.link_poses(&Isometry3::identity(), &fit.joints)?;
        let nearest = self.robot.hand_collision.self_collision(&poses)?;
        Ok(nearest.is_none_or(|p| p.distance >= -self.params.collision_tolerance))
    }

    /// Whether the three friction cones (half-angle atan μ about the inward normals) lie in one
    /// open half-space, tested against the half-space about their mean direction: then no
    /// positive combination of contact forces sums to zero, so the grasp cannot be force closure.
    fn cones_in_open_half_space(&self, inward: &[Vector3<f64>; 3]) -> bool {
        let sum = inward[0] + inward[1] + inward[2];
        let norm = sum.norm();
        if norm < 1e-9 {
            return false;
        }
        let d = sum / norm;
        inward.iter().all(|u| u.dot(&d) > self.sin_cone)
    }
}

/// The smaller of two optional values (either one when the other is `None`).
fn least(a: Option<f64>, b: Option<f64>) -> Option<f64> {
    match (a, b) {
        (Some(a), Some(b)) => Some(a.min(b)),
        (a, b) => a.or(b),
    }
}

/// How far three contacts are from pushing against one another: the length of the mean of their
/// inward unit normals, 0 when the normals balance (as every force-closure triple's nearly do)
/// and 1 when all three push the same way. Unit-free, in [0, 1], far below a score tier.
fn closure_gap(inward: &[Vector3<f64>; 3]) -> f64 {
    ((inward[0] + inward[1] + inward[2]) / 3.0).norm()
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The search once walked a plateau among non-closure triples, where every one scored the
    /// same: on a thin handle nine in ten triples it drew were such, and it rarely reached a
    /// closure (issue #17). Opposed normals must now score above those that push one way.
    #[test]
    fn non_closure_triples_score_higher_the_nearer_their_normals_balance() {
        let balanced = [Vector3::x(), -Vector3::x(), Vector3::y()];
        let one_way = [Vector3::x(), Vector3::x(), Vector3::x()];
        assert!((closure_gap(&one_way) - 1.0).abs() < 1e-12);
        let s = 3f64.sqrt() / 2.0;
        let tripod = [Vector3::x(), Vector3::new(-0.5, s, 0.0), Vector3::new(-0.5, -s, 0.0)];
        assert!(closure_gap(&tripod) < 1e-12);
        let (near, far) = (closure_gap(&balanced), closure_gap(&one_way));
        assert!(near < far);
        for tier in [|gap| Verdict::NoClosure { gap }, |gap| Verdict::OpenHalfSpace { gap }] {
            assert!(tier(near).score() > tier(far).score());
        }
        assert!(Verdict::OpenHalfSpace { gap: 0.0 }.score() < Verdict::NoClosure { gap: 1.0 }.score(), "the tiers stay apart");
        assert!(Verdict::TooClose.score() < Verdict::OpenHalfSpace { gap: 1.0 }.score());
    }
}
