//! The planner: hierarchy → batches of parallel restarts → validation of the best candidates →
//! arm reachability, with the reason when no grasp comes out.

use crate::arm::{check_reach, ArmReach};
use crate::hierarchy::ContactHierarchy;
use crate::objective::{Objective, SearchStats};
use crate::search::{run_restart, sort_candidates, Candidate};
use crate::validate::{validate, RejectionCounts};
use crate::{GraspProblem, PlannerError, PlannerParams, PlannerRobot};
use affgrasp_robot::{ContactTarget, HandJoints, ObjectCollider};
use nalgebra::{Isometry3, Unit, Vector3};
use rayon::prelude::*;
use serde::Serialize;
use std::time::Instant;

/// A planned grasp g = (φ, T) with what it achieves. All poses are in the object frame.
#[derive(Debug, Clone, PartialEq)]
pub struct Grasp {
    /// Cloud indices of the contacts γ*, in finger order (finger 1, finger 2, thumb).
    pub contacts: [usize; 3],
    /// The contact points and outward normals.
    pub targets: [ContactTarget; 3],
    /// φ: the 7 hand joints.
    pub joints: HandJoints,
    /// T: the palm pose.
    pub palm_pose: Isometry3<f64>,
    /// e: the palm normal, the direction the hand moves in.
    pub approach: Unit<Vector3<f64>>,
    /// ∠(a, e) in degrees (`None` without an approach constraint).
    pub approach_angle_deg: Option<f64>,
    /// Q: the Ferrari–Canny ε.
    pub epsilon: f64,
    /// R: the fingertip IK residual (metres).
    pub residual: f64,
    /// O(γ*) of Eq. 5.
    pub objective: f64,
    /// Palm, knuckle and proximal links vs the object (metres, negative = penetration).
    pub object_clearance: f64,
    /// Distal links vs the object, reported only (the pads touch the object; see `docs/planner.md`).
    pub pad_clearance: f64,
    /// Hand links vs the table plane (reported; the arm check requires it).
    pub table_clearance: f64,
    /// The KR5 check.
    pub arm: ArmReach,
}

/// What a planning run produced.
#[derive(Debug, Clone, PartialEq)]
pub enum PlanOutcome {
    /// A grasp that passed every check.
    Found(Box<Grasp>),
    /// O_t has fewer distinct points than the three fingertips need (none at all when
    /// `allowed_points` is 0): "no allowed contact region".
    NoAllowedContactRegion {
        /// Points of O_t.
        allowed_points: usize,
    },
    /// No evaluated triple was force closure.
    NoForceClosure,
    /// Force-closure triples were found, but the hand fits none of them within
    /// [`PlannerParams::max_residual`] with its approach inside D.
    NoReachableClosure,
    /// Force-closure triples were found, but every one failed a post-optimisation check.
    AllCandidatesRejected {
        /// How many candidates each check rejected.
        rejections: RejectionCounts,
    },
    /// The wall-clock safety cap ([`PlannerParams::wall_clock_cap`]) stopped the search before
    /// its work budget was spent: unlike every other outcome, this one depends on the machine.
    WallClockCap {
        /// Seconds run.
        elapsed_s: f64,
        /// Why the candidates validated so far were rejected.
        rejections: RejectionCounts,
    },
}

impl PlanOutcome {
    /// The grasp, if one was found.
    pub fn grasp(&self) -> Option<&Grasp> {
        match self {
            PlanOutcome::Found(g) => Some(g),
            _ => None,
        }
    }

    /// A short reason for reports: `found`, `no allowed contact region`, ...
    pub fn reason(&self) -> &'static str {
        match self {
            PlanOutcome::Found(_) => "found",
            PlanOutcome::NoAllowedContactRegion { .. } => "no allowed contact region",
            PlanOutcome::NoForceClosure => "no force closure",
            PlanOutcome::NoReachableClosure => "no force closure the hand reaches inside D",
            PlanOutcome::AllCandidatesRejected { .. } => "all candidates rejected",
            PlanOutcome::WallClockCap { .. } => "wall-clock safety cap reached",
        }
    }
}

/// Where a run's time and effort went.
#[derive(Debug, Clone, Copy, Default, PartialEq, Serialize)]
pub struct PlanStats {
    /// What the restarts evaluated, summed over them.
    pub search: SearchStats,
    /// Nodes of the contact hierarchy.
    pub hierarchy_nodes: usize,
    /// Restarts run.
    pub restarts: usize,
    /// Batches run (at most [`PlannerParams::max_batches`]).
    pub batches: usize,
    /// Candidates handed to the post-optimisation checks.
    pub candidates_validated: usize,
    /// How many of them each check rejected.
    pub rejections: RejectionCounts,
    /// Seconds building the hierarchy and the object collider.
    pub setup_s: f64,
    /// Seconds in the restarts (wall clock).
    pub search_s: f64,
    /// Seconds in the post-optimisation checks.
    pub validation_s: f64,
    /// Seconds in the KR5 reachability check.
    pub arm_s: f64,
    /// Seconds of the whole run.
    pub total_s: f64,
}

/// The search's state after one iteration, over the restarts running together.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct PlanProgress {
    /// Proposal index, counted on across batches.
    pub iteration: usize,
    /// The best O(γ) of a feasible force-closure triple found so far (0 before the first).
    pub best_objective: f64,
    /// Its Ferrari–Canny ε.
    pub best_epsilon: f64,
    /// Triples evaluated so far, over all restarts.
    pub evaluations: usize,
}

/// A run's outcome and statistics.
#[derive(Debug, Clone, PartialEq)]
pub struct PlanReport {
    /// A grasp, or why none.
    pub outcome: PlanOutcome,
    /// Where the effort went.
    pub stats: PlanStats,
    /// The search's progress (one entry per iteration; validation does not add entries).
    pub progress: Vec<PlanProgress>,
}

/// Plans a grasp for `problem`. Restarts run on the current rayon pool; the result is the same
/// at every thread count and under any load for the same `params.seed` (the budget is
/// [`PlannerParams::max_batches`]), unless the wall-clock safety cap stops it (checked only
/// between batches, reported as [`PlanOutcome::WallClockCap`]).
pub fn plan(problem: &GraspProblem, params: &PlannerParams, robot: &PlannerRobot) -> Result<PlanReport, PlannerError> {
    params.validate()?;
    let started = Instant::now();
    let mut stats = PlanStats::default();
    let allowed: Vec<usize> = (0..problem.points.len()).filter(|&i| problem.allowed[i]).collect();
    let mut progress: Vec<PlanProgress> = Vec::new();
    let finish = |outcome, mut stats: PlanStats, progress: Vec<PlanProgress>| {
        stats.total_s = started.elapsed().as_secs_f64();
        Ok(PlanReport { outcome, stats, progress })
    };
    if allowed.len() < 3 {
        return finish(PlanOutcome::NoAllowedContactRegion { allowed_points: allowed.len() }, stats, progress);
    }
    let hierarchy = ContactHierarchy::build(&features(problem, params), &allowed, params.branching, params.seed);
    stats.hierarchy_nodes = hierarchy.nodes.len();
    let Some(start_depth) = start_depth(&hierarchy, params.min_start_nodes) else {
        // Three or more allowed points, but fewer than three distinct ones.
        return finish(PlanOutcome::NoAllowedContactRegion { allowed_points: allowed.len() }, stats, progress);
    };
    let collider = ObjectCollider::from_mesh(&problem.mesh, Isometry3::identity())?;
    stats.setup_s = started.elapsed().as_secs_f64();
    let objective = Objective::new(problem, &robot.sdh, params);
    for batch in 0..params.max_batches {
        if batch > 0 && params.wall_clock_cap.is_some_and(|cap| started.elapsed() > cap) {
            let elapsed_s = started.elapsed().as_secs_f64();
            return finish(PlanOutcome::WallClockCap { elapsed_s, rejections: stats.rejections }, stats, progress);
        }
        let search_start = Instant::now();
        let first = (batch * params.restarts_per_batch) as u64;
        let results: Vec<_> = (first..first + params.restarts_per_batch as u64)
            .into_par_iter()
            .map(|r| run_restart(&objective, &hierarchy, start_depth, r, params.candidates_per_restart))
            .collect();
        let results = results.into_iter().collect::<Result<Vec<_>, _>>()?;
        merge_progress(&mut progress, &results.iter().map(|r| r.trace.as_slice()).collect::<Vec<_>>());
        let mut candidates: Vec<Candidate> = Vec::new();
        for result in results {
            stats.search.add(&result.stats);
            candidates.extend(result.candidates);
        }
        stats.search_s += search_start.elapsed().as_secs_f64();
        stats.restarts += params.restarts_per_batch;
        stats.batches += 1;
        sort_candidates(&mut candidates);
        let validation_start = Instant::now();
        for candidate in &candidates {
            stats.candidates_validated += 1;
            match validate(candidate, problem, params, robot, &collider)? {
                Err(rejection) => stats.rejections.count(rejection),
                Ok(clearances) => {
                    stats.validation_s += validation_start.elapsed().as_secs_f64();
                    let arm_start = Instant::now();
                    let fit = &candidate.fit;
                    let arm = check_reach(robot, params, problem.table_z, &fit.palm_pose, &fit.joints)?;
                    stats.arm_s = arm_start.elapsed().as_secs_f64();
                    let grasp = Grasp {
                        contacts: candidate.triple,
                        targets: Objective::new(problem, &robot.sdh, params).targets(candidate.triple),
                        joints: fit.joints,
                        palm_pose: fit.palm_pose,
                        approach: fit.approach(),
                        approach_angle_deg: clearances.approach_angle_deg,
                        epsilon: candidate.epsilon,
                        residual: fit.residual,
                        objective: candidate.objective,
                        object_clearance: clearances.object,
                        pad_clearance: clearances.pads,
                        table_clearance: clearances.table,
                        arm,
                    };
                    return finish(PlanOutcome::Found(Box::new(grasp)), stats, progress);
                }
            }
        }
        stats.validation_s += validation_start.elapsed().as_secs_f64();
    }
    let outcome = if stats.candidates_validated > 0 {
        PlanOutcome::AllCandidatesRejected { rejections: stats.rejections }
    } else if stats.search.ik_calls > 0 {
        PlanOutcome::NoReachableClosure
    } else {
        PlanOutcome::NoForceClosure
    };
    finish(outcome, stats, progress)
}

/// Appends one batch's restart traces to `progress`: at each iteration the best over the
/// restarts (and the batches before), with the evaluations summed. A restart that ended
/// earlier keeps its last state.
fn merge_progress(progress: &mut Vec<PlanProgress>, traces: &[&[(f64, f64, usize)]]) {
    let (first, mut best, before) =
        progress.last().map_or((0, (0.0, 0.0), 0), |p| (p.iteration + 1, (p.best_objective, p.best_epsilon), p.evaluations));
    let len = traces.iter().map(|t| t.len()).max().unwrap_or(0);
    for i in 0..len {
        let mut evaluations = before;
        for t in traces {
            let Some(&(objective, epsilon, evals)) = t.get(i).or(t.last()) else { continue };
            evaluations += evals;
            if objective > best.0 {
                best = (objective, epsilon);
            }
        }
        progress.push(PlanProgress { iteration: first + i, best_objective: best.0, best_epsilon: best.1, evaluations });
    }
}

/// k-means features: position over the object's size (bounding-box diagonal of the cloud), and
/// the unit normal times [`PlannerParams::normal_feature_weight`].
fn features(problem: &GraspProblem, params: &PlannerParams) -> Vec<[f64; 6]> {
    let (lo, hi) = problem
        .points
        .iter()
        .fold((problem.points[0].coords, problem.points[0].coords), |(lo, hi), p| (lo.inf(&p.coords), hi.sup(&p.coords)));
    let size = (hi - lo).norm().max(f64::MIN_POSITIVE);
    let w = params.normal_feature_weight;
    problem.points.iter().zip(&problem.normals).map(|(p, n)| [p.x / size, p.y / size, p.z / size, w * n.x, w * n.y, w * n.z]).collect()
}

/// The shallowest level with at least `min_nodes` nodes, else the widest level; `None` when no
/// level offers three distinct nodes.
fn start_depth(hierarchy: &ContactHierarchy, min_nodes: usize) -> Option<usize> {
    let frontiers = &hierarchy.frontiers;
    let depth = frontiers.iter().position(|f| f.len() >= min_nodes).unwrap_or(frontiers.len() - 1);
    (frontiers[depth].len() >= 3).then_some(depth)
}
