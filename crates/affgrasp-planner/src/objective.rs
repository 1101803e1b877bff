//! The objective of Eq. 5, O(γ) = Q(γ) / (R(γ) + β(1 − a·e(γ)) + α), for an ordered contact
//! triple γ = (finger 1, finger 2, thumb), with the cheap rejections in front of the costly parts.

use crate::arm::ArmTerm;
use crate::{GraspProblem, PlannerError, PlannerParams};
use affgrasp_quality::{epsilon_if_force_closure, Contact};
use affgrasp_robot::{ContactTarget, FingertipIkOptions, HandFit, Sdh};
use std::time::Instant;

/// What one triple scored. Scores order every triple in tiers: feasible force-closure triples
/// (R ≤ max_residual, ∠(a, e) ≤ θ and, with the arm in the search, reached by the arm without
/// contact) by O(γ), then infeasible force-closure triples by O(γ),
/// then non-closure triples, then rejected ones — so the search climbs toward feasible grasps.
#[derive(Debug, Clone, Copy)]
pub(crate) enum Verdict {
    /// Two contacts closer than [`PlannerParams::min_contact_separation`].
    TooClose,
    /// The friction cones lie in one open half-space: no force closure, found without ε.
    OpenHalfSpace,
    /// ε says the grasp is not force closure.
    NoClosure,
    /// Force closure: ε, the hand fit, O(γ), whether the fit meets the residual and
    /// approach-cone limits (and, with the arm in the search, the arm reaches it), and when the
    /// arm was what turned it down, how far it fell short ([`ArmTerm::shortfall`]).
    Scored { epsilon: f64, fit: HandFit, objective: f64, feasible: bool, arm_shortfall: Option<f64> },
}

/// Offset between score tiers; O(γ) ≤ ε/α stays far below it (ε < 1, α ≥ 1e-4 → O < 1e4 only
/// for absurd α, see [`PlannerParams::validate`]).
const TIER: f64 = 1e6;

impl Verdict {
    pub fn score(&self) -> f64 {
        match self {
            Verdict::TooClose => -4.0 * TIER,
            Verdict::OpenHalfSpace => -3.0 * TIER,
            Verdict::NoClosure => -2.0 * TIER,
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
    }
}

pub(crate) struct Objective<'a> {
    pub problem: &'a GraspProblem,
    /// The arm term, when the arm is checked during the search.
    pub arm: Option<&'a ArmTerm>,
    pub sdh: &'a Sdh,
    pub params: &'a PlannerParams,
    pub ik_options: FingertipIkOptions,
    /// sin of the friction-cone half-angle atan μ.
    sin_cone: f64,
    /// cos θ of the approach cone (−1 without one).
    cos_tolerance: f64,
}

impl<'a> Objective<'a> {
    pub fn new(problem: &'a GraspProblem, sdh: &'a Sdh, params: &'a PlannerParams, arm: Option<&'a ArmTerm>) -> Self {
        let sin_cone = problem.quality.friction.atan().sin();
        let cos_tolerance = problem.approach.map_or(-1.0, |a| a.tolerance_deg.to_radians().cos());
        Objective { problem, arm, sdh, params, ik_options: FingertipIkOptions::default(), sin_cone, cos_tolerance }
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
        if self.cones_in_open_half_space(triple) {
            stats.half_space_rejects += 1;
            return Ok(Verdict::OpenHalfSpace);
        }
        let contacts = triple.map(|i| Contact::new(p[i], self.problem.normals[i].into_inner()));
        let start = Instant::now();
        let epsilon = epsilon_if_force_closure(&contacts, &self.problem.quality)?;
        stats.epsilon_calls += 1;
        stats.epsilon_s += start.elapsed().as_secs_f64();
        let Some(epsilon) = epsilon.filter(|e| *e > 0.0) else {
            stats.no_closure += 1;
            return Ok(Verdict::NoClosure);
        };
        let start = Instant::now();
        let fit = self.sdh.fit_fingertips(&self.targets(triple), &self.ik_options)?;
        stats.ik_calls += 1;
        stats.ik_s += start.elapsed().as_secs_f64();
        let (misalignment, within_cone) = match &self.problem.approach {
            Some(a) => {
                let cos = a.alignment(&fit.approach());
                (self.params.beta * (1.0 - cos), cos >= self.cos_tolerance)
            }
            None => (0.0, true),
        };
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
        let arm_penalty = arm_shortfall.map_or(0.0, |s| self.params.arm_penalty + s);
        let objective = epsilon / (fit.residual + misalignment + self.params.alpha + arm_penalty);
        Ok(Verdict::Scored { epsilon, fit, objective, feasible, arm_shortfall })
    }

    /// Whether the three friction cones (half-angle atan μ about the inward normals) lie in one
    /// open half-space, tested against the half-space about their mean direction: then no
    /// positive combination of contact forces sums to zero, so the grasp cannot be force closure.
    fn cones_in_open_half_space(&self, triple: [usize; 3]) -> bool {
        let inward = triple.map(|i| -self.problem.normals[i].into_inner());
        let sum = inward[0] + inward[1] + inward[2];
        let norm = sum.norm();
        if norm < 1e-9 {
            return false;
        }
        let d = sum / norm;
        inward.iter().all(|u| u.dot(&d) > self.sin_cone)
    }
}
