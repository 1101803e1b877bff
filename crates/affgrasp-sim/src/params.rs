//! The settling parameters and their documented defaults (reasons in `docs/sim.md`).

use crate::SimError;
use serde::Serialize;

/// Everything [`crate::settle`] and [`crate::settle_on_table`] can be tuned with. Units: SI (kg, m, s, rad, N·m).
///
/// The defaults are chosen so that a good planned grasp of a household object (0.05–0.5 kg)
/// passes and a grasp that does not enclose the object fails by a wide margin; the whole run
/// takes well under 0.5 s in release.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct SettleParams {
    /// Object density over the volume of its convex decomposition (kg/m³). 1000, water's: the
    /// hulls fill the cavities, so a container's hull volume is that of the container full, and
    /// the containers here are grasped to pour (full); solid tools of plastic and wood handles
    /// are near it too. `docs/sim.md` compares the masses it gives with the published masses of
    /// the YCB objects and measures the hold rate at half and twice this density.
    pub density: f64,
    /// The object's mass (kg), overriding `density` (which becomes the mass over the parts'
    /// volume); `None`: from `density`.
    pub mass_kg: Option<f64>,
    /// Coulomb friction coefficient of every hand–object contact; 0.5, the μ the quality crate
    /// uses for ε, so the simulation checks the grasp the planner scored.
    pub friction: f64,
    /// Physics step (s).
    pub timestep_s: f64,
    /// Velocity-solver iterations per step (rapier's default is 4; a grasp is a stiff loop of
    /// contacts and joints that needs more).
    pub solver_iterations: usize,
    /// Approach (s): the flexion joints move from open to the planned values along a smoothstep,
    /// so every finger reaches its planned values at the same instant and at zero speed.
    pub close_s: f64,
    /// Squeeze (s): the flexion targets then move `squeeze_rad` past the planned values, so the
    /// pads press with the torque the motors can give (bounded by each joint's effort in the
    /// hand's URDF: the SDH's 2.1 N·m proximal and 1.4 N·m distal in the bundled model).
    pub squeeze_s: f64,
    /// How far past the planned flexion the motors aim (rad).
    pub squeeze_rad: f64,
    /// Settling with the final targets before the reference pose for the drift is taken (s).
    pub settle_s: f64,
    /// How far the flexion joints start before the planned values (rad), clamped at the open
    /// limit. The default, π, is the full flexion range of the SDH: the fingers start at the
    /// open limit.
    pub open_rad: f64,
    /// Duration of each of the six gravity directions ±x, ±y, ±z (s).
    pub hold_s: f64,
    /// Gravity magnitude during the holds and the shake (m/s²).
    pub gravity: f64,
    /// Peak palm displacement of the shake along each world axis (m).
    pub shake_amplitude_m: f64,
    /// Shake frequency (Hz).
    pub shake_frequency_hz: f64,
    /// Shake duration (s); the sinusoid is faded in and out by a sin² window.
    pub shake_s: f64,
    /// Flexion motor stiffness (N·m/rad), force-based.
    pub finger_stiffness: f64,
    /// Flexion motor damping (N·m·s/rad), force-based.
    pub finger_damping: f64,
    /// Reflected rotor inertia of each flexion drive (kg·m²), added to the link's inertia about
    /// its joint axis. Geared finger drives have one of the order of 10⁻³ kg·m² (a rotor of
    /// ~10⁻⁷ kg·m² times a gear ratio of ~100 squared), several times the links' own inertia; it
    /// also keeps rapier's iterative solver from letting a squeezed object creep between light
    /// finger links (`docs/sim.md` has the measurements).
    pub joint_armature: f64,
    /// Success thresholds: the object's centre of mass may move at most this far in the palm
    /// frame after closing (m) ...
    pub max_drift_m: f64,
    /// ... and turn at most this much relative to the palm (degrees).
    pub max_rotation_deg: f64,
    /// VHACD voxel resolution along the object's longest side (coarse: speed matters more
    /// than a tight fit at the pads, see `docs/sim.md`).
    pub decomposition_resolution: u32,
    /// Most convex parts the decomposition may produce.
    pub max_convex_parts: u32,
    /// Interval between recorded [`crate::SimFrame`]s (s), rounded to whole steps.
    pub frame_interval_s: f64,
    /// [`crate::settle_on_table`] only: how long the object settles on the table under gravity
    /// before the hand moves (s).
    pub table_settle_s: f64,
    /// [`crate::settle_on_table`] only: damping of the object's linear and angular motion during
    /// the table settle (1/s; 0 in every later phase). rapier has no rolling resistance, and a
    /// convex decomposition of a round handle or a marker let go a degree off its balance rocks
    /// about its rest for seconds; a real one placed on a table is still before the robot moves.
    /// The damping lets a tip or a roll happen (only slower) and stills the rocking. 8/s: the
    /// rocking's speed falls by e^−2.4 ≈ 1/11 over the 0.3 s settle.
    pub rest_damping_per_s: f64,
    /// [`crate::settle_on_table`] only: from the table settle until the hand closes, the object
    /// falls asleep (rapier stops moving it) once no point of it moves faster than this (m/s)
    /// for `rest_time_s`, and the hand's first touch wakes it. rapier's contacts never quite
    /// still a decomposed object: the real wine glass, damped as above, still turned 5–8° on its
    /// foot while the hand approached 40 cm away, and the pads' targets on its bowl moved by more
    /// than 2 cm. 0.02 (a point 8 cm from the axis turning 14°/s): the glass and the standing
    /// bottle rest; a tool tipping off an unstable pose (the knife, the marker) moves faster and
    /// goes on, as a real one would.
    pub rest_speed_m_s: f64,
    /// [`crate::settle_on_table`] only: how long the object must move slower than
    /// `rest_speed_m_s` to fall asleep (s). 0.1.
    pub rest_time_s: f64,
    /// [`crate::settle_on_table`] only: the palm's straight approach from the pre-grasp pose to
    /// T, fingers open, along a smoothstep in time (s).
    pub approach_s: f64,
    /// [`crate::settle_on_table`] only: how far the palm rises (+z) after closing (m).
    pub lift_height_m: f64,
    /// [`crate::settle_on_table`] only: duration of the rise, along a smoothstep (s).
    pub lift_s: f64,
    /// [`crate::settle_on_table`] only: how long the palm then holds still before the lift is
    /// judged (s).
    pub lift_hold_s: f64,
    /// [`crate::settle_on_table`] only: the object's centre of mass must end the hold at least
    /// this far above its height at rest on the table (m); at most `lift_height_m`.
    pub lift_min_rise_m: f64,
    /// [`crate::settle_on_table`] only: during the lift and its hold the object's centre of
    /// mass may move at most this far in the palm frame from where it was after closing (m) ...
    pub lift_max_drift_m: f64,
    /// ... and turn at most this much relative to the palm (degrees).
    pub lift_max_rotation_deg: f64,
    /// End the run at the first phase that fails, and end a lift, hold or shake as soon as its
    /// drift or rotation passes the limit that fails it: the report then lists the phases up to
    /// that one, and `success` is what the whole run would have given. `false`: every phase is
    /// run and reported, for a diagnosis of which directions hold.
    pub stop_at_first_failure: bool,
}

impl Default for SettleParams {
    fn default() -> Self {
        SettleParams {
            density: 1000.0,
            mass_kg: None,
            friction: 0.5,
            timestep_s: 1.0 / 400.0,
            solver_iterations: 8,
            close_s: 0.4,
            squeeze_s: 0.1,
            squeeze_rad: 0.1,
            settle_s: 0.1,
            open_rad: std::f64::consts::PI,
            hold_s: 0.3,
            gravity: 9.81,
            shake_amplitude_m: 0.01,
            shake_frequency_hz: 4.0,
            shake_s: 0.5,
            finger_stiffness: 20.0,
            finger_damping: 0.5,
            joint_armature: 3.0e-3,
            max_drift_m: 0.02,
            max_rotation_deg: 15.0,
            decomposition_resolution: 32,
            max_convex_parts: 16,
            frame_interval_s: 1.0 / 30.0,
            table_settle_s: 0.3,
            rest_damping_per_s: 8.0,
            rest_speed_m_s: 0.02,
            rest_time_s: 0.1,
            approach_s: 0.5,
            lift_height_m: 0.10,
            lift_s: 1.0,
            lift_hold_s: 1.0,
            lift_min_rise_m: 0.08,
            lift_max_drift_m: 0.02,
            lift_max_rotation_deg: 15.0,
            stop_at_first_failure: false,
        }
    }
}

impl SettleParams {
    /// Checks every field: finite, and positive where zero makes no sense (the squeeze may be 0).
    pub fn validate(&self) -> Result<(), SimError> {
        let positive = [
            ("density", self.density),
            ("friction", self.friction),
            ("timestep_s", self.timestep_s),
            ("close_s", self.close_s),
            ("squeeze_s", self.squeeze_s),
            ("settle_s", self.settle_s),
            ("open_rad", self.open_rad),
            ("hold_s", self.hold_s),
            ("gravity", self.gravity),
            ("shake_amplitude_m", self.shake_amplitude_m),
            ("shake_frequency_hz", self.shake_frequency_hz),
            ("shake_s", self.shake_s),
            ("finger_stiffness", self.finger_stiffness),
            ("finger_damping", self.finger_damping),
            ("joint_armature", self.joint_armature),
            ("max_drift_m", self.max_drift_m),
            ("max_rotation_deg", self.max_rotation_deg),
            ("frame_interval_s", self.frame_interval_s),
            ("table_settle_s", self.table_settle_s),
            ("rest_speed_m_s", self.rest_speed_m_s),
            ("rest_time_s", self.rest_time_s),
            ("approach_s", self.approach_s),
            ("lift_height_m", self.lift_height_m),
            ("lift_s", self.lift_s),
            ("lift_hold_s", self.lift_hold_s),
            ("lift_min_rise_m", self.lift_min_rise_m),
            ("lift_max_drift_m", self.lift_max_drift_m),
            ("lift_max_rotation_deg", self.lift_max_rotation_deg),
        ];
        for (name, value) in positive {
            if !(value.is_finite() && value > 0.0) {
                return Err(invalid(name, format!("must be finite and > 0, got {value}")));
            }
        }
        if !(self.rest_damping_per_s.is_finite() && self.rest_damping_per_s >= 0.0) {
            return Err(invalid("rest_damping_per_s", format!("must be finite and ≥ 0, got {}", self.rest_damping_per_s)));
        }
        if let Some(m) = self.mass_kg {
            if !(m.is_finite() && m > 0.0) {
                return Err(invalid("mass_kg", format!("must be finite and > 0, got {m}")));
            }
        }
        if !(self.squeeze_rad.is_finite() && self.squeeze_rad >= 0.0) {
            return Err(invalid("squeeze_rad", format!("must be finite and ≥ 0, got {}", self.squeeze_rad)));
        }
        if self.timestep_s > 0.02 {
            return Err(invalid("timestep_s", format!("{} s is too coarse for finger contacts (at most 0.02 s)", self.timestep_s)));
        }
        for (name, value) in [("max_rotation_deg", self.max_rotation_deg), ("lift_max_rotation_deg", self.lift_max_rotation_deg)] {
            if value > 180.0 {
                return Err(invalid(name, format!("an angle between orientations is at most 180°, got {value}")));
            }
        }
        if self.lift_min_rise_m > self.lift_height_m {
            return Err(invalid(
                "lift_min_rise_m",
                format!("{} m can never be reached by a lift of lift_height_m = {} m", self.lift_min_rise_m, self.lift_height_m),
            ));
        }
        if self.solver_iterations == 0 || self.solver_iterations > 100 {
            return Err(invalid("solver_iterations", format!("must be in 1..=100, got {}", self.solver_iterations)));
        }
        if !(4..=256).contains(&self.decomposition_resolution) {
            return Err(invalid("decomposition_resolution", format!("must be in 4..=256, got {}", self.decomposition_resolution)));
        }
        if self.max_convex_parts == 0 || self.max_convex_parts > 1024 {
            return Err(invalid("max_convex_parts", format!("must be in 1..=1024, got {}", self.max_convex_parts)));
        }
        self.check_step_count(self.total_s())
    }

    /// Simulated time of the whole [`crate::settle`] run (s).
    pub fn total_s(&self) -> f64 {
        self.close_s + self.squeeze_s + self.settle_s + 6.0 * self.hold_s + self.shake_s
    }

    /// Simulated time of the whole [`crate::settle_on_table`] run (s): table settle, approach,
    /// the [`Self::total_s`] phases and the lift with its hold.
    pub fn table_total_s(&self) -> f64 {
        self.table_settle_s + self.approach_s + self.total_s() + self.lift_s + self.lift_hold_s
    }

    /// Rejects a run of `total_s` seconds that would take more than [`MAX_STEPS`] steps.
    pub(crate) fn check_step_count(&self, total_s: f64) -> Result<(), SimError> {
        let steps = total_s / self.timestep_s;
        if steps > MAX_STEPS {
            return Err(invalid("timestep_s", format!("the run would take {steps:.0} steps (at most {MAX_STEPS})")));
        }
        Ok(())
    }
}

/// Bound on the step count, so a parameter typo cannot make one call run for hours.
const MAX_STEPS: f64 = 1.0e6;

fn invalid(name: &'static str, reason: String) -> SimError {
    SimError::InvalidParam { name, reason }
}
