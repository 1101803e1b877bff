//! The planner: hierarchy → batches of parallel restarts → validation of the best candidates →
//! arm reachability, with the reason when no grasp comes out.

use crate::arm::{ArmCheck, ArmMiss, ArmReach, ArmTerm};
use crate::hierarchy::ContactHierarchy;
use crate::objective::{Objective, SearchStats};
use crate::search::{nearer, run_restart, sort_candidates, ArmNearMiss, Candidate};
use crate::validate::{validate, Rejection, RejectionCounts};
use crate::{GraspProblem, PlannerError, PlannerParams, PlannerRobot};
use affgrasp_constraints::ApproachConstraint;
use affgrasp_core::Cancel;
use affgrasp_robot::{ArmScene, ContactTarget, HandJoints, ObjectCollider};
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
    /// With the object's weight given: the largest fraction of the finger drives' torque limits
    /// that holding it takes while it is lifted and carried (at most 1; see
    /// [`crate::PlannerParams::hold_acceleration_g`]).
    pub drive_load: Option<f64>,
    /// The KR5 check.
    pub arm: ArmReach,
}

/// The caller's verdict on the grasps [`plan_with`] offers it together: one validated candidate
/// with each opening the arm reaches it with, in [`affgrasp_robot::Opening::LADDER`] order. The
/// caller may check them side by side (the pipeline simulates them in parallel), but judges
/// them as if one after another: each grasp before the one it takes or stops at counts as
/// turned down ([`Rejection::NotAccepted`](crate::Rejection::NotAccepted)).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Acceptance {
    /// Take the grasp at this index of the offer: the run ends with it.
    Take(usize),
    /// Turn every grasp of the offer down and validate the next candidate.
    Refuse,
    /// Turn down the grasps up to this index and end the run without trying more candidates or
    /// tilting D: the caller will take none (the pipeline's physics check has spent its
    /// budget). The run ends as [`PlanOutcome::AllCandidatesRejected`].
    Stop(usize),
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
    /// O_t has three or more distinct points, but fewer than three that a fingertip pad reaches
    /// with its distal link above the table ([`affgrasp_robot::PadFootprint::clears`]): the
    /// allowed region lies against the table top, as the underside of a tool lying on it does.
    NoContactAboveTable {
        /// Points of O_t.
        allowed_points: usize,
    },
    /// No evaluated triple was force closure.
    NoForceClosure,
    /// Force-closure triples were found, but the hand fits none of them within
    /// [`PlannerParams::max_residual`] with its approach inside D.
    NoReachableClosure,
    /// Force-closure triples the hand reaches inside D were found, but the arm reaches none of
    /// them without contact from where the object rests (with the arm in the search).
    ArmUnreachable {
        /// Triples the arm was checked for.
        arm_checks: usize,
        /// Why, at the triple the arm fell least short of.
        nearest: Option<ArmMiss>,
    },
    /// Force-closure triples the hand reaches inside D (and the arm, with the arm in the search)
    /// were found, but the SDH's finger drives hold the object's load with none of them
    /// ([`crate::PlannerParams::hold_acceleration_g`]; only with a load given).
    WeakHold {
        /// Triples the hold was checked for.
        hold_checks: usize,
        /// The least fraction of the drives' torque limits any of them needs (infinite: no
        /// contact forces within the friction cones balance the load).
        least_load: f64,
    },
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

    /// Why the arm reaches none of the grasps found, at the one it came nearest
    /// ([`PlanOutcome::ArmUnreachable`]'s `nearest`).
    pub fn arm_miss(&self) -> Option<&ArmMiss> {
        match self {
            PlanOutcome::ArmUnreachable { nearest, .. } => nearest.as_ref(),
            _ => None,
        }
    }

    /// A short reason for reports: `found`, `no allowed contact region`, ...
    pub fn reason(&self) -> &'static str {
        match self {
            PlanOutcome::Found(_) => "found",
            PlanOutcome::NoAllowedContactRegion { .. } => "no allowed contact region",
            PlanOutcome::NoContactAboveTable { .. } => "no point of the allowed region that a fingertip reaches above the table",
            PlanOutcome::NoForceClosure => "no force closure",
            PlanOutcome::NoReachableClosure => "no force closure the hand reaches inside D",
            PlanOutcome::ArmUnreachable { .. } => "the arm reaches none of the grasps found without collision from where the object rests",
            PlanOutcome::WeakHold { .. } => "the SDH's finger drives hold the object with none of the grasps found",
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
    /// Points of O_t that no fingertip pad reaches with its distal link above the table
    /// ([`affgrasp_robot::PadFootprint::clears`]); the search never proposes them.
    pub below_table_points: usize,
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
    /// Seconds in the KR5 reachability check of the grasp returned and the caller's acceptance
    /// check (the pipeline's motion planning), summed over the candidates offered.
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
    /// How far D was tilted down from the problem's a (degrees): 0, or kθ when the arm could not
    /// execute any grasp inside the problem's D and the k − 1 tilts before
    /// ([`PlannerParams::approach_tilt_steps`]).
    pub approach_tilt_deg: f64,
    /// The D the grasp was planned in (the problem's, or its tilted copy).
    pub approach: Option<ApproachConstraint>,
}

/// Plans a grasp for `problem`. Restarts run on the current rayon pool; the result is the same
/// at every thread count and under any load for the same `params.seed` (the budget is
/// [`PlannerParams::max_batches`]), unless the wall-clock safety cap stops it (checked only
/// between batches, reported as [`PlanOutcome::WallClockCap`]).
pub fn plan(problem: &GraspProblem, params: &PlannerParams, robot: &PlannerRobot) -> Result<PlanReport, PlannerError> {
    plan_with(problem, params, robot, |_| Ok::<Acceptance, PlannerError>(Acceptance::Take(0)))
}

/// [`plan`] with a last check of the validated grasps by the caller: `accept` is offered each
/// candidate with every opening the arm reaches it with and says which grasp is taken
/// ([`Acceptance`]; the pipeline plans the arm's motion there and simulates the grasp). A grasp
/// turned down counts as [`Rejection::NotAccepted`](crate::Rejection::NotAccepted) and the next
/// candidate is validated; after [`PlannerParams::max_acceptance_attempts`] refusals (an offer
/// never holds more grasps than are left of them), or at [`Acceptance::Stop`], the run
/// ends as [`PlanOutcome::AllCandidatesRejected`]. When the arm executes no grasp inside D (outcome
/// [`PlanOutcome::ArmUnreachable`] or [`PlanOutcome::NoReachableClosure`], or all candidates
/// rejected after the arm turned down at least half of the triples the hand could take), the
/// search runs again with D tilted down by θ, then 2θ, … ([`ApproachConstraint::tilted_down`],
/// at most [`PlannerParams::approach_tilt_steps`] times, the axis never past vertical); the
/// first grasp found is returned with [`PlanReport::approach_tilt_deg`] = the tilt.
pub fn plan_with<E: From<PlannerError>>(
    problem: &GraspProblem,
    params: &PlannerParams,
    robot: &PlannerRobot,
    mut accept: impl FnMut(&[Grasp]) -> Result<Acceptance, E>,
) -> Result<PlanReport, E> {
    let (mut first, stopped) = plan_in_cone(problem, params, robot, &mut accept)?;
    let Some(nominal) = problem.approach.filter(|_| !stopped) else { return Ok(first) };
    let mut previous_unexecutable = unexecutable(&first);
    let mut spent = (first.stats.total_s, first.stats.arm_s);
    // Every tilted run has half the budget, so that two of them cost what the nominal run did.
    let tilted_params = PlannerParams { max_batches: params.max_batches.div_ceil(2), ..params.clone() };
    for step in 1..=params.approach_tilt_steps {
        let tilt = nominal.tolerance_deg * step as f64;
        if !previous_unexecutable || tilt > 90.0 {
            break;
        }
        let Ok(tilted) = nominal.tilted_down(tilt) else { break };
        let tilted_problem = problem.with_constraints(problem.allowed.clone(), Some(tilted))?;
        let (mut report, stopped) = plan_in_cone(&tilted_problem, &tilted_params, robot, &mut accept)?;
        if report.outcome.grasp().is_some() {
            report.approach_tilt_deg = tilt;
            report.stats.total_s += spent.0;
            report.stats.arm_s += spent.1;
            return Ok(report);
        }
        spent = (spent.0 + report.stats.total_s, spent.1 + report.stats.arm_s);
        previous_unexecutable = unexecutable(&report) && !stopped;
    }
    // No tilt gave a grasp: the nominal run's outcome says why, with the time of every run.
    (first.stats.total_s, first.stats.arm_s) = spent;
    Ok(first)
}

/// Whether the arm executes no grasp inside the run's D: the planner's outcome is
/// `ArmUnreachable`, `NoReachableClosure` or `WeakHold` (a grasp the drives cannot hold is not
/// executed either, and another D may offer one they hold), or all candidates were rejected
/// after the arm turned down at least half of the triples the hand could take.
fn unexecutable(report: &PlanReport) -> bool {
    let search = &report.stats.search;
    let arm_bound = search.arm_calls > 0 && 2 * search.arm_unreachable >= search.arm_calls;
    match report.outcome {
        PlanOutcome::ArmUnreachable { .. } | PlanOutcome::NoReachableClosure | PlanOutcome::WeakHold { .. } => true,
        PlanOutcome::AllCandidatesRejected { .. } => arm_bound,
        _ => false,
    }
}

/// One planning run inside the problem's own D, and whether the caller stopped it.
fn plan_in_cone<E: From<PlannerError>>(
    problem: &GraspProblem,
    params: &PlannerParams,
    robot: &PlannerRobot,
    accept: &mut impl FnMut(&[Grasp]) -> Result<Acceptance, E>,
) -> Result<(PlanReport, bool), E> {
    params.validate()?;
    let started = Instant::now();
    let mut stats = PlanStats::default();
    let allowed: Vec<usize> = (0..problem.points.len()).filter(|&i| problem.allowed[i]).collect();
    let floor_z = problem.table_z - params.collision_tolerance;
    let above_table: Vec<usize> = allowed
        .iter()
        .copied()
        .filter(|&i| robot.pads.clears(&ContactTarget { position: problem.points[i], normal: problem.normals[i] }, floor_z))
        .collect();
    stats.below_table_points = allowed.len() - above_table.len();
    let mut progress: Vec<PlanProgress> = Vec::new();
    let finish = |outcome, mut stats: PlanStats, progress: Vec<PlanProgress>| {
        stats.total_s = started.elapsed().as_secs_f64();
        Ok((PlanReport { outcome, stats, progress, approach_tilt_deg: 0.0, approach: problem.approach }, false))
    };
    let arm = arm_term(problem, params, robot)?;
    if allowed.len() < 3 {
        return finish(PlanOutcome::NoAllowedContactRegion { allowed_points: allowed.len() }, stats, progress);
    }
    if above_table.len() < 3 {
        return finish(PlanOutcome::NoContactAboveTable { allowed_points: allowed.len() }, stats, progress);
    }
    let hierarchy = ContactHierarchy::build(&features(problem, params), &above_table, params.branching, params.seed);
    stats.hierarchy_nodes = hierarchy.nodes.len();
    let Some(start_depth) = start_depth(&hierarchy, params.min_start_nodes) else {
        // Three or more allowed points, but fewer than three distinct ones.
        return finish(PlanOutcome::NoAllowedContactRegion { allowed_points: allowed.len() }, stats, progress);
    };
    let collider = ObjectCollider::from_mesh(&problem.mesh, Isometry3::identity()).map_err(PlannerError::from)?;
    stats.setup_s = started.elapsed().as_secs_f64();
    let in_search = (params.arm_check == ArmCheck::InSearch).then_some(&arm);
    let objective = Objective::new(problem, robot, params, in_search);
    let mut nearest_miss: Option<ArmNearMiss> = None;
    for batch in 0..params.max_batches {
        if params.cancel.as_ref().is_some_and(Cancel::is_cancelled) {
            return Err(PlannerError::Cancelled.into());
        }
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
            nearest_miss = nearer(nearest_miss, result.nearest_miss);
        }
        stats.search_s += search_start.elapsed().as_secs_f64();
        stats.restarts += params.restarts_per_batch;
        stats.batches += 1;
        sort_candidates(&mut candidates);
        for candidate in &candidates {
            stats.candidates_validated += 1;
            let validation_start = Instant::now();
            let clearances = validate(candidate, problem, params, robot, &collider)?;
            stats.validation_s += validation_start.elapsed().as_secs_f64();
            let clearances = match clearances {
                Err(rejection) => {
                    stats.rejections.count(rejection);
                    continue;
                }
                Ok(c) => c,
            };
            let arm_start = Instant::now();
            let fit = &candidate.fit;
            let reaches = match params.arm_check {
                ArmCheck::InSearch => arm.reach_each(&fit.palm_pose, &fit.joints)?,
                ArmCheck::AtEnd => vec![arm.reach(&fit.palm_pose, &fit.joints)?],
            };
            stats.arm_s += arm_start.elapsed().as_secs_f64();
            if reaches.is_empty() {
                stats.rejections.count(Rejection::ArmUnreachable);
                continue;
            }
            // Every opening the arm reaches the grasp with is offered at once, as many as the
            // refusals left allow.
            let room = params.max_acceptance_attempts - stats.rejections.not_accepted;
            let offer: Vec<Grasp> = reaches
                .into_iter()
                .take(room)
                .map(|reach| Grasp {
                    contacts: candidate.triple,
                    targets: objective.targets(candidate.triple),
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
                    drive_load: clearances.drive_load,
                    arm: reach,
                })
                .collect();
            let accept_start = Instant::now();
            let verdict = accept(&offer)?;
            stats.arm_s += accept_start.elapsed().as_secs_f64();
            if let Acceptance::Take(i) | Acceptance::Stop(i) = verdict {
                if i >= offer.len() {
                    let reason = format!("chose grasp {i} of an offer of {}", offer.len());
                    return Err(PlannerError::InvalidInput { name: "accept", reason }.into());
                }
            }
            let refused = match verdict {
                Acceptance::Take(i) => i,
                Acceptance::Stop(i) => i + 1,
                Acceptance::Refuse => offer.len(),
            };
            (0..refused).for_each(|_| stats.rejections.count(Rejection::NotAccepted));
            if let Acceptance::Take(i) = verdict {
                let grasp = offer.into_iter().nth(i).expect("checked above");
                return finish(PlanOutcome::Found(Box::new(grasp)), stats, progress);
            }
            if let Acceptance::Stop(_) = verdict {
                let (report, _) = finish(PlanOutcome::AllCandidatesRejected { rejections: stats.rejections }, stats, progress)?;
                return Ok((report, true));
            }
            if stats.rejections.not_accepted >= params.max_acceptance_attempts {
                return finish(PlanOutcome::AllCandidatesRejected { rejections: stats.rejections }, stats, progress);
            }
        }
    }
    let outcome = if stats.candidates_validated > 0 {
        PlanOutcome::AllCandidatesRejected { rejections: stats.rejections }
    } else if stats.search.arm_calls > 0 && stats.search.arm_unreachable == stats.search.arm_calls {
        let nearest = nearest_miss.map(|(_, _, fit)| arm.miss(&fit.palm_pose, &fit.joints)).transpose()?;
        PlanOutcome::ArmUnreachable { arm_checks: stats.search.arm_calls, nearest }
    } else if let (true, Some(least_load)) = (stats.search.weak_holds == stats.search.hold_calls, stats.search.least_weak_load) {
        PlanOutcome::WeakHold { hold_checks: stats.search.hold_calls, least_load }
    } else if stats.search.ik_calls > 0 {
        PlanOutcome::NoReachableClosure
    } else {
        PlanOutcome::NoForceClosure
    };
    finish(outcome, stats, progress)
}

/// The arm term of this run: the workcell scene with the object resting at the problem's
/// placement (an error when that placement is off the table or inside the robot's base).
fn arm_term(problem: &GraspProblem, params: &PlannerParams, robot: &PlannerRobot) -> Result<ArmTerm, PlannerError> {
    let cell = &robot.workcell;
    let placement = problem.placement.unwrap_or(cell.default_object);
    let object_pose = cell.object_pose_on(&placement, problem.mesh.vertices(), problem.table_z())?;
    let scene = ArmScene::new(&robot.arm, cell, &problem.mesh, object_pose, &problem.obstacles)?;
    Ok(ArmTerm {
        scene,
        home: cell.home_joints_rad,
        margin: -params.collision_tolerance,
        retreat_m: params.pregrasp_retreat_m,
        sdh: robot.sdh.clone(),
        open_rad: params.hand_open_rad,
    })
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
