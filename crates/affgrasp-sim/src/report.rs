//! What a settling run reports.

use nalgebra::Isometry3;
use serde::Serialize;

/// One phase of the run at its end. For `"close"` the drift is how far closing moved the object
/// in the palm frame (from its start pose) and `held` says that at least two fingers press on
/// the object; for the later phases the drift is measured from the pose at the end of closing
/// and `held` says that the largest drift during the phase stayed within the thresholds.
///
/// [`crate::settle_on_table`] adds phases before closing, measured in the world frame:
/// `"table settle"` (drift from the start pose) and `"approach"` (drift from the pose at rest
/// on the table); each is `held` unless the object moved more than `max_drift_m` or turned more
/// than `max_rotation_deg` (it tipped over, or the approaching hand knocked it away). Its
/// `"lift"` phase is measured like the later phases, against the lift thresholds, and is `held`
/// when the [`LiftResult`] succeeds.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct PhaseResult {
    /// `"table settle"`, `"approach"`, `"close"`, `"lift"`, `"gravity +x"`, `"gravity -x"`, `"gravity +y"`, `"gravity -y"`, `"gravity +z"`,
    /// `"gravity -z"` or `"shake"`.
    pub name: &'static str,
    /// Distance of the object's centre of mass from its reference, in the palm frame, at the end
    /// of the phase (m).
    pub drift_m: f64,
    /// Rotation of the object relative to the palm from its reference at the end of the phase
    /// (degrees).
    pub rotation_deg: f64,
    /// The largest drift during the phase (m).
    pub max_drift_m: f64,
    /// The largest rotation during the phase (degrees).
    pub max_rotation_deg: f64,
    /// For `"close"`: at least two fingers press on the object; for the later phases: the
    /// largest drift and rotation stayed within the thresholds.
    pub held: bool,
}

/// The outcome of [`crate::settle_on_table`]'s lift: the palm rises `lift_height_m` and holds.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct LiftResult {
    /// The object rose at least `lift_min_rise_m` and stayed within `lift_max_drift_m` and
    /// `lift_max_rotation_deg` of its pose in the palm frame after closing.
    pub success: bool,
    /// Rise of the object's centre of mass at the end of the hold over its height at rest on the
    /// table, at the end of `"table settle"` (m).
    pub raised_m: f64,
    /// The largest drift of the object's centre of mass in the palm frame during the lift and
    /// its hold, from its position after closing (m).
    pub max_drift_m: f64,
    /// The largest rotation of the object relative to the palm during the lift and its hold,
    /// from its orientation after closing (degrees).
    pub max_rotation_deg: f64,
}

/// The pose of one hand link (URDF link name) in the world = object frame.
#[derive(Debug, Clone, PartialEq)]
pub struct LinkPose {
    /// The link's name in the hand's URDF.
    pub name: String,
    /// The link frame's pose in the world = object frame.
    pub pose: Isometry3<f64>,
}

/// A recorded instant, for logging the settling over time.
#[derive(Debug, Clone, PartialEq)]
pub struct SimFrame {
    /// Simulated time (s) since the start of the run.
    pub t_s: f64,
    /// Object pose in the world = object frame (identity at t = 0).
    pub object: Isometry3<f64>,
    /// Every link of the hand model, in model order (links without geometry included).
    pub links: Vec<LinkPose>,
}

/// The outcome of [`crate::settle`] or [`crate::settle_on_table`]. Serialising it writes
/// everything but the frames (and, for [`crate::settle`], the table protocol's `None` fields).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct SettleReport {
    /// Every phase held: closing put at least two fingers on the object and every later phase
    /// held it within `max_drift_m` and `max_rotation_deg` (for [`crate::settle_on_table`]
    /// also: the object rested on the table, the approach did not knock it away, and the lift
    /// succeeded).
    pub success: bool,
    /// The largest drift of the object's centre of mass in the palm frame after closing (m).
    pub drift_m: f64,
    /// The largest rotation of the object relative to the palm after closing (degrees).
    pub rotation_deg: f64,
    /// `close`, the six gravity directions, `shake`, in that order ([`crate::settle_on_table`]:
    /// `table settle`, `approach`, `close`, `lift`, the six gravity directions, `shake`).
    pub phases: Vec<PhaseResult>,
    /// Fingers whose proximal or distal link pushes on the object at the end of closing.
    pub fingers_in_contact: usize,
    /// Contact force of each finger on the object at the end of closing (N), finger order
    /// finger 1, finger 2, thumb.
    pub finger_forces_n: [f64; 3],
    /// Object mass from the density over the decomposition's volume (kg).
    pub object_mass_kg: f64,
    /// Number of convex parts of the decomposition that gives the object its mass.
    pub convex_parts: usize,
    /// Number of convex pieces of the surface that the hand touches (the object's collider
    /// against the hand; the table meets the decomposition's parts).
    pub contact_pieces: usize,
    /// Physics steps taken.
    pub steps: usize,
    /// [`crate::settle_on_table`]: the lift; `None` for [`crate::settle`].
    #[serde(skip_serializing_if = "Option::is_none")]
    pub lift: Option<LiftResult>,
    /// [`crate::settle_on_table`]: how deep the kinematic palm's colliders reached below the
    /// table top at any step, the start at the pre-grasp pose included (m, 0 when never; reported, not judged: the
    /// kinematic palm gets no contact response from the static table). `None` for
    /// [`crate::settle`].
    #[serde(skip_serializing_if = "Option::is_none")]
    pub palm_table_penetration_m: Option<f64>,
    /// Subsampled poses over time (every `frame_interval_s`, plus the first and last step).
    #[serde(skip)]
    pub frames: Vec<SimFrame>,
}
