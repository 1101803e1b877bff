//! The planner's documented parameters.

use crate::{ArmCheck, PlannerError};
use affgrasp_core::Cancel;
use std::time::Duration;

/// Everything that tunes [`crate::plan`]. The defaults are the values the benchmark reports.
#[derive(Debug, Clone, PartialEq)]
pub struct PlannerParams {
    /// α of Eq. 5 (metres): keeps O(γ) finite for a perfect fit and sets how much a residual
    /// matters. 5 mm: a fit 5 mm off halves the objective of an otherwise equal grasp.
    pub alpha: f64,
    /// β of Eq. 5 (metres per unit of 1 − a·e): 0.1 makes an approach 30° off (1 − cos 30° ≈ 0.134)
    /// cost as much as a 13 mm residual, so the search is pulled into D without ignoring ε.
    pub beta: f64,
    /// Children per node of the contact hierarchy (recursive k-means).
    pub branching: usize,
    /// Weight of the unit normal against the position (divided by the object's size) in the
    /// k-means features; 0.5 clusters by position first, splitting faces of opposite normals.
    pub normal_feature_weight: f64,
    /// The search starts at the shallowest hierarchy level with at least this many nodes.
    pub min_start_nodes: usize,
    /// Proposals per hierarchy level in one restart.
    pub iterations_per_level: usize,
    /// At the start level, the probability that a proposal jumps to any node of the level
    /// rather than a sibling.
    pub global_jump_probability: f64,
    /// Restarts run (in parallel) per batch; the batch's candidates are validated together.
    pub restarts_per_batch: usize,
    /// Candidates each restart hands to validation (its best distinct force-closure triples).
    pub candidates_per_restart: usize,
    /// Batches tried before giving up: the planner's budget, counted in work (each batch is
    /// `restarts_per_batch` restarts of `iterations_per_level` proposals per hierarchy level),
    /// so the same seed gives the same result on any machine and under any load.
    pub max_batches: usize,
    /// A safety net, not a budget: when set, no new batch starts after this much wall-clock time,
    /// and the run ends as [`crate::PlanOutcome::WallClockCap`] — the one outcome that depends on
    /// the machine, and says so. None by default: `max_batches` bounds the work, a long call is
    /// stopped with [`PlannerParams::cancel`], and a 30 s cap was reached by a debug build on a
    /// loaded 2-core machine, giving another result than an idle one (docs/planner.md).
    pub wall_clock_cap: Option<Duration>,
    /// Contacts closer than this (metres) are one contact, not two.
    pub min_contact_separation: f64,
    /// Largest fingertip-IK residual R (metres) accepted for the final grasp.
    pub max_residual: f64,
    /// Allowed penetration (metres) of the palm, knuckles and proximal links into the object (the
    /// distal links carry the pads and touch it), and of the arm and hand into the table in the
    /// reachability check.
    pub collision_tolerance: f64,
    /// Smallest Ferrari–Canny ε accepted for the final grasp. Force closure alone (ε > 0) lets
    /// through grasps a disturbance of a few percent of the grip breaks; in the physics check
    /// grasps below 0.005 mostly drop their object.
    pub min_epsilon: f64,
    /// Largest depth (metres) the distal links, which carry the pads, may reach into the object.
    /// Their flat 31 mm boxes against a curved or thin surface read as 1–2 cm "inside" even for
    /// a fit with R < 1 mm, so no small tolerance works (docs/planner.md); but in the physics
    /// check grasps deeper than 12 mm mostly fail (the first pad to touch pushes the object out):
    /// 14 of the 17 such grasps of the settling benchmark dropped their object, against 20 of
    /// the other 42 (`cargo run --release -p affgrasp-eval --example settle_bench`, docs/sim.md).
    pub max_pad_penetration: f64,
    /// Where the arm is checked: during the search (the default) or only on the returned grasp.
    pub arm_check: ArmCheck,
    /// Added to the denominator of Eq. 5 (metres, like R) for a candidate the arm cannot reach
    /// collision-free, on top of its dropping below every reachable candidate, together with the
    /// depth of the arm's deepest contact there (or 0.2 m when it cannot reach the pose at all):
    /// 0.02, four times α, so that among unreachable candidates the search climbs toward
    /// shallower contacts and still prefers the better grasps.
    pub arm_penalty: f64,
    /// How far back from the grasp along −e the pre-grasp lies (metres): the arm must reach it
    /// too, and the motion comes in from there in a straight line. 0.10 (issue #16 asks ≥ 0.08).
    pub pregrasp_retreat_m: f64,
    /// How far the hand opens from the grasp before it closes (rad, [`affgrasp_robot::Sdh::opened`]):
    /// the arm term checks the hand opened at the grasp and at the pre-grasp, and its closing
    /// sweep, as the motion planner and the physics check then move it. π (every flexion at its
    /// open limit), the physics check's default; the pipeline passes its physics check's value.
    pub hand_open_rad: f64,
    /// For an object resting on the table, an approach direction a the arm cannot execute (no
    /// grasp inside D that the arm reaches, or that the hand reaches, or the arm turned down at
    /// least half of the triples the hand could take) is tried again with D tilted down by θ,
    /// then 2θ, … up to this many times (the axis never past vertical; 0: never): each time the
    /// nearest cone of the same half-angle beyond the last, from above and to the side
    /// (`docs/constraints.md` has the measurements). 2: a horizontal a ends at most 60° down,
    /// the top-down pinch of a tool lying flat.
    pub approach_tilt_steps: usize,
    /// With the object's weight given ([`crate::GraspProblem::with_load`]): a grasp is accepted
    /// only when its finger drives, within their torque limits, hold the object against gravity
    /// plus or minus an acceleration of this many g along each axis (lifting and carrying;
    /// `docs/planner.md`, issue #17). 0.5: the vertical load then reaches 1.5 times the weight,
    /// a margin also for the physics check's squeeze, which does not share the load among the
    /// fingers as the optimum does.
    pub hold_acceleration_g: f64,
    /// Validated grasps the caller's acceptance check (the pipeline's motion planner, and its
    /// physics check in the loop) may turn down before the run gives up: each costs a
    /// motion-planning attempt or a simulation, or nothing when the pipeline skips a candidate
    /// like one that did not hold. 8.
    pub max_acceptance_attempts: usize,
    /// The seed; the same seed gives the same grasp at any thread count.
    pub seed: u64,
    /// A caller's stop flag: once raised, no new batch starts and the run ends with
    /// [`PlannerError::Cancelled`] (Ctrl-C in Python). `None`: the run is never stopped.
    pub cancel: Option<Cancel>,
}

impl Default for PlannerParams {
    fn default() -> Self {
        PlannerParams {
            alpha: 0.005,
            beta: 0.1,
            branching: 6,
            normal_feature_weight: 0.5,
            min_start_nodes: 12,
            iterations_per_level: 30,
            global_jump_probability: 0.5,
            restarts_per_batch: 8,
            candidates_per_restart: 3,
            max_batches: 8,
            wall_clock_cap: None,
            min_contact_separation: 0.01,
            max_residual: 0.005,
            collision_tolerance: 0.001,
            max_pad_penetration: 0.012,
            min_epsilon: 0.005,
            arm_check: ArmCheck::InSearch,
            arm_penalty: 0.02,
            pregrasp_retreat_m: 0.10,
            hand_open_rad: std::f64::consts::PI,
            approach_tilt_steps: 2,
            max_acceptance_attempts: 8,
            hold_acceleration_g: 0.5,
            seed: 0,
            cancel: None,
        }
    }
}

impl PlannerParams {
    /// Checks every parameter, naming the first bad one.
    pub fn validate(&self) -> Result<(), PlannerError> {
        let bad = |name: &'static str, reason: String| Err(PlannerError::InvalidInput { name, reason });
        let non_negative = [
            ("alpha", self.alpha),
            ("beta", self.beta),
            ("normal_feature_weight", self.normal_feature_weight),
            ("min_contact_separation", self.min_contact_separation),
            ("collision_tolerance", self.collision_tolerance),
            ("max_pad_penetration", self.max_pad_penetration),
            ("min_epsilon", self.min_epsilon),
            ("arm_penalty", self.arm_penalty),
            ("pregrasp_retreat_m", self.pregrasp_retreat_m),
            ("hand_open_rad", self.hand_open_rad),
            ("hold_acceleration_g", self.hold_acceleration_g),
        ];
        for (name, v) in non_negative {
            if !(v.is_finite() && v >= 0.0) {
                return bad(name, format!("must be finite and ≥ 0, got {v}"));
            }
        }
        if self.alpha < 1e-4 {
            return bad(
                "alpha",
                format!("must be ≥ 1e-4 m so that O(γ) stays finite and below the search's score tiers, got {}", self.alpha),
            );
        }
        if !(self.max_residual.is_finite() && self.max_residual > 0.0) {
            return bad("max_residual", format!("must be finite and > 0, got {}", self.max_residual));
        }
        if !(0.0..=1.0).contains(&self.global_jump_probability) {
            return bad("global_jump_probability", format!("must be in [0, 1], got {}", self.global_jump_probability));
        }
        let positive = [
            ("branching", self.branching.saturating_sub(1)),
            ("min_start_nodes", self.min_start_nodes),
            ("restarts_per_batch", self.restarts_per_batch),
            ("candidates_per_restart", self.candidates_per_restart),
            ("max_batches", self.max_batches),
            ("max_acceptance_attempts", self.max_acceptance_attempts),
        ];
        for (name, v) in positive {
            if v == 0 {
                return bad(name, "must be at least 1 (branching at least 2)".into());
            }
        }
        Ok(())
    }
}
