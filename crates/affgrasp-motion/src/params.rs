//! The motion planner's documented parameters.

use crate::MotionError;

/// Everything that tunes [`crate::plan_motion`]. Distances in metres, angles in radians.
#[derive(Debug, Clone, PartialEq)]
pub struct MotionParams {
    /// How far the object is lifted straight up after closing.
    pub lift_m: f64,
    /// Spacing of the IK waypoints on the straight approach and lift lines (palm travel).
    pub line_step_m: f64,
    /// Largest joint change between two neighbouring line waypoints: a larger one means the IK
    /// changed branch or met a singularity, and the line is not followed.
    pub max_line_joint_step: f64,
    /// Edge checks sample every edge so that no point of the robot moves more than this between
    /// two samples (a bound from [`crate::LEVER_ARM_M`]).
    pub edge_step_m: f64,
    /// Clearance required at every sample in transit (home ↔ pre-grasp). With `edge_step_m`
    /// 4 mm and this 5 mm, every point between samples keeps at least 3 mm.
    pub transit_margin_m: f64,
    /// Clearance required on the approach and lift lines (negative: allowed penetration). The
    /// hand ends in contact with the object, so the planner's collision tolerance (1 mm) applies.
    pub line_margin_m: f64,
    /// RRT-Connect: longest step (Euclidean joint distance) of one tree extension.
    pub rrt_step_rad: f64,
    /// RRT-Connect: samples drawn before giving up (the budget counts work, not seconds).
    pub rrt_max_samples: usize,
    /// Shortcut attempts on the transit path.
    pub shortcut_attempts: usize,
    /// Fraction of the arm's axis speeds used ([`affgrasp_robot::Kr5Arm::speed_limits`], the
    /// URDF's velocities: KUKA's specification in the bundled model), a safety factor for a first
    /// execution.
    pub speed_fraction: f64,
    /// Time to reach the (reduced) axis speed from rest: sets each axis's acceleration limit.
    /// KUKA does not publish acceleration limits; ARTE assumes 0.1 s at full speed.
    pub accel_time_s: f64,
    /// Seeds the RRT and the shortcuts.
    pub seed: u64,
}

impl Default for MotionParams {
    fn default() -> Self {
        MotionParams {
            lift_m: 0.10,
            line_step_m: 0.01,
            max_line_joint_step: 0.2,
            edge_step_m: 0.004,
            transit_margin_m: 0.005,
            line_margin_m: -0.001,
            rrt_step_rad: 0.3,
            rrt_max_samples: 2000,
            shortcut_attempts: 40,
            speed_fraction: 0.5,
            accel_time_s: 0.2,
            seed: 0,
        }
    }
}

impl MotionParams {
    /// Checks every parameter, naming the first bad one.
    pub fn validate(&self) -> Result<(), MotionError> {
        let positive = [
            ("lift_m", self.lift_m),
            ("line_step_m", self.line_step_m),
            ("max_line_joint_step", self.max_line_joint_step),
            ("edge_step_m", self.edge_step_m),
            ("rrt_step_rad", self.rrt_step_rad),
            ("speed_fraction", self.speed_fraction),
            ("accel_time_s", self.accel_time_s),
        ];
        for (name, v) in positive {
            if !(v.is_finite() && v > 0.0) {
                return Err(MotionError::InvalidInput { name, reason: format!("must be finite and > 0, got {v}") });
            }
        }
        for (name, v) in [("transit_margin_m", self.transit_margin_m), ("line_margin_m", self.line_margin_m)] {
            if !v.is_finite() {
                return Err(MotionError::InvalidInput { name, reason: format!("must be finite, got {v}") });
            }
        }
        if self.speed_fraction > 1.0 {
            return Err(MotionError::InvalidInput {
                name: "speed_fraction", reason: format!("must be ≤ 1, got {}", self.speed_fraction)
            });
        }
        if self.rrt_max_samples == 0 {
            return Err(MotionError::InvalidInput { name: "rrt_max_samples", reason: "must be at least 1".into() });
        }
        Ok(())
    }

    /// Velocity limit of each axis (rad/s) for an arm whose axes turn at most at `speeds`.
    pub fn velocity_limits(&self, speeds: [f64; 6]) -> [f64; 6] {
        speeds.map(|v| v * self.speed_fraction)
    }

    /// Acceleration limit of each axis (rad/s²) for the same arm.
    pub fn acceleration_limits(&self, speeds: [f64; 6]) -> [f64; 6] {
        self.velocity_limits(speeds).map(|v| v / self.accel_time_s)
    }
}
