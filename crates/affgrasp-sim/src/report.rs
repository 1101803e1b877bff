//! What a settling run reports.

use nalgebra::Isometry3;
use serde::Serialize;

/// One phase of the run at its end. For `"close"` the drift is how far closing moved the object
/// in the palm frame (from its start pose) and `held` says that at least two fingers press on
/// the object; for the later phases the drift is measured from the pose at the end of closing
/// and `held` says that the largest drift during the phase stayed within the thresholds.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct PhaseResult {
    /// `"close"`, `"gravity +x"`, `"gravity -x"`, `"gravity +y"`, `"gravity -y"`, `"gravity +z"`,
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
    /// Simulated time (s) since the hand was placed.
    pub t_s: f64,
    /// Object pose in the world = object frame (identity at t = 0).
    pub object: Isometry3<f64>,
    /// Every link of the hand model, in model order (links without geometry included).
    pub links: Vec<LinkPose>,
}

/// The outcome of [`crate::settle`]. Serialising it writes everything but the frames.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct SettleReport {
    /// Closing put at least two fingers on the object and every later phase held it within
    /// `max_drift_m` and `max_rotation_deg`.
    pub success: bool,
    /// The largest drift of the object's centre of mass in the palm frame after closing (m).
    pub drift_m: f64,
    /// The largest rotation of the object relative to the palm after closing (degrees).
    pub rotation_deg: f64,
    /// `close`, the six gravity directions, `shake`, in that order.
    pub phases: Vec<PhaseResult>,
    /// Fingers whose proximal or distal link pushes on the object at the end of closing.
    pub fingers_in_contact: usize,
    /// Contact force of each finger on the object at the end of closing (N), finger order
    /// finger 1, finger 2, thumb.
    pub finger_forces_n: [f64; 3],
    /// Object mass from the density over the decomposition's volume (kg).
    pub object_mass_kg: f64,
    /// Number of convex parts of the object's collider.
    pub convex_parts: usize,
    /// Physics steps taken.
    pub steps: usize,
    /// Subsampled poses over time (every `frame_interval_s`, plus the first and last step).
    #[serde(skip)]
    pub frames: Vec<SimFrame>,
}
