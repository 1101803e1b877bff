//! The timeline of a run: phases with their step counts, gravity, motor targets and the palm's
//! motions (approach, lift, shake).

use crate::SettleParams;
use nalgebra::{Isometry3, Translation3, Vector3};
use std::f64::consts::PI;

/// What acts during a phase (gravity is the phase's own field).
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) enum PhaseKind {
    /// The object settles on the table; the hand waits open at the pre-grasp pose.
    TableSettle,
    /// The palm moves from the pre-grasp pose to T, fingers open.
    Approach,
    /// The fingers close and squeeze; the palm is still at T.
    Close,
    /// The palm rises `lift_height_m` and holds.
    Lift,
    /// Nothing moves but what gravity moves.
    Hold,
    /// The palm shakes.
    Shake,
}

/// One phase, its gravity and its length in steps.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct Phase {
    pub name: &'static str,
    pub kind: PhaseKind,
    /// Gravitational acceleration during the phase (m/s², world frame).
    pub gravity: Vector3<f64>,
    pub steps: usize,
}

/// Steps covering `seconds` (at least one).
fn steps(seconds: f64, dt: f64) -> usize {
    ((seconds / dt).round() as usize).max(1)
}

/// [`crate::settle`]'s phases in order: close (approach, squeeze, settle) with gravity off,
/// gravity ±x, ±y, ±z, shake.
pub(crate) fn phases(params: &SettleParams) -> Vec<Phase> {
    let mut out = vec![close(params, Vector3::zeros())];
    holds_and_shake(params, &mut out);
    out
}

/// [`crate::settle_on_table`]'s phases in order: table settle, approach, close and lift under
/// gravity −z, then the same holds and shake as [`phases`].
pub(crate) fn table_phases(params: &SettleParams) -> Vec<Phase> {
    let dt = params.timestep_s;
    let down = -Vector3::z() * params.gravity;
    let mut out = vec![
        Phase { name: "table settle", kind: PhaseKind::TableSettle, gravity: down, steps: steps(params.table_settle_s, dt) },
        Phase { name: "approach", kind: PhaseKind::Approach, gravity: down, steps: steps(params.approach_s, dt) },
        close(params, down),
        Phase { name: "lift", kind: PhaseKind::Lift, gravity: down, steps: steps(params.lift_s, dt) + steps(params.lift_hold_s, dt) },
    ];
    holds_and_shake(params, &mut out);
    out
}

fn close(params: &SettleParams, gravity: Vector3<f64>) -> Phase {
    let seconds = params.close_s + params.squeeze_s + params.settle_s;
    Phase { name: "close", kind: PhaseKind::Close, gravity, steps: steps(seconds, params.timestep_s) }
}

/// Appends gravity along ±x, ±y, ±z for `hold_s` each, then the shake with gravity along −z.
fn holds_and_shake(params: &SettleParams, out: &mut Vec<Phase>) {
    let dt = params.timestep_s;
    let directions = [
        ("gravity +x", Vector3::x()),
        ("gravity -x", -Vector3::x()),
        ("gravity +y", Vector3::y()),
        ("gravity -y", -Vector3::y()),
        ("gravity +z", Vector3::z()),
        ("gravity -z", -Vector3::z()),
    ];
    for (name, direction) in directions {
        out.push(Phase { name, kind: PhaseKind::Hold, gravity: direction * params.gravity, steps: steps(params.hold_s, dt) });
    }
    out.push(Phase { name: "shake", kind: PhaseKind::Shake, gravity: -Vector3::z() * params.gravity, steps: steps(params.shake_s, dt) });
}

/// 3x² − 2x³ on [0, 1], clamped: zero slope at both ends.
fn smoothstep(x: f64) -> f64 {
    let x = x.clamp(0.0, 1.0);
    x * x * (3.0 - 2.0 * x)
}

/// A flexion motor's target at time `t` since the start: open → planned over `close_s`, then
/// planned → planned + `squeeze_rad` over `squeeze_s`, then held.
pub(crate) fn flexion_target(open: f64, planned: f64, t: f64, params: &SettleParams) -> f64 {
    if t < params.close_s {
        open + (planned - open) * smoothstep(t / params.close_s)
    } else {
        planned + params.squeeze_rad * smoothstep((t - params.close_s) / params.squeeze_s)
    }
}

/// The palm on the approach, a fraction `s` of its steps done: translation linear and rotation
/// slerped from `from` to `to` along a smoothstep, exactly `to` at `s` ≥ 1.
pub(crate) fn approach_pose(from: &Isometry3<f64>, to: &Isometry3<f64>, s: f64) -> Isometry3<f64> {
    if s >= 1.0 {
        *to
    } else {
        from.lerp_slerp(to, smoothstep(s))
    }
}

/// The palm's rise (world +z) at time `t` since the start of the lift: `lift_height_m` along a
/// smoothstep over `lift_s`, then held.
pub(crate) fn lift_offset(t: f64, params: &SettleParams) -> Translation3<f64> {
    Translation3::new(0.0, 0.0, params.lift_height_m * smoothstep(t / params.lift_s))
}

/// The palm's displacement (world frame) at time `t` since the start of the shake: a sinusoid
/// along each world axis, a third of a period apart, faded in and out by sin²(π t / shake_s).
pub(crate) fn shake_offset(t: f64, params: &SettleParams) -> Vector3<f64> {
    let t = t.clamp(0.0, params.shake_s);
    let window = (PI * t / params.shake_s).sin().powi(2);
    let phase = 2.0 * PI * params.shake_frequency_hz * t;
    let third = 2.0 * PI / 3.0;
    params.shake_amplitude_m * window * Vector3::new(phase.sin(), (phase + third).sin(), (phase + 2.0 * third).sin())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn flexion_target_starts_open_reaches_the_plan_then_squeezes() {
        let p = SettleParams::default();
        assert_eq!(flexion_target(-1.0, 0.5, 0.0, &p), -1.0);
        assert!((flexion_target(-1.0, 0.5, p.close_s, &p) - 0.5).abs() < 1e-12);
        let end = flexion_target(-1.0, 0.5, p.close_s + p.squeeze_s + 1.0, &p);
        assert!((end - (0.5 + p.squeeze_rad)).abs() < 1e-12);
        let mid = flexion_target(-1.0, 0.5, 0.5 * p.close_s, &p);
        assert!((mid - (-0.25)).abs() < 1e-12, "smoothstep is symmetric: {mid}");
    }

    #[test]
    fn shake_is_still_at_both_ends_and_reaches_its_amplitude() {
        let p = SettleParams::default();
        assert!(shake_offset(0.0, &p).norm() < 1e-15);
        assert!(shake_offset(p.shake_s, &p).norm() < 1e-12);
        let peak = (0..1000).map(|i| shake_offset(p.shake_s * i as f64 / 1000.0, &p).amax()).fold(0.0, f64::max);
        assert!(peak > 0.8 * p.shake_amplitude_m && peak <= p.shake_amplitude_m + 1e-15, "peak {peak}");
    }

    #[test]
    fn approach_and_lift_start_still_and_end_exactly_on_target() {
        let p = SettleParams::default();
        let from = Isometry3::new(Vector3::new(0.1, 0.2, 0.5), Vector3::new(0.3, 0.0, 0.0));
        let to = Isometry3::new(Vector3::new(0.0, 0.0, 0.2), Vector3::new(0.0, 3.0, 0.0));
        assert!((approach_pose(&from, &to, 0.0).translation.vector - from.translation.vector).norm() < 1e-15);
        assert_eq!(approach_pose(&from, &to, 1.0), to);
        let mid = approach_pose(&from, &to, 0.5);
        assert!((mid.translation.vector - 0.5 * (from.translation.vector + to.translation.vector)).norm() < 1e-12);
        let half = from.rotation.angle_to(&mid.rotation);
        assert!((half - 0.5 * from.rotation.angle_to(&to.rotation)).abs() < 1e-9, "slerp halfway: {half}");
        assert_eq!(lift_offset(0.0, &p).vector, Vector3::zeros());
        assert_eq!(lift_offset(p.lift_s + 0.3, &p).vector, Vector3::new(0.0, 0.0, p.lift_height_m));
    }

    #[test]
    fn table_phases_add_settle_approach_and_lift_around_the_same_close_and_holds() {
        let p = SettleParams::default();
        let table = table_phases(&p);
        let names: Vec<_> = table.iter().map(|ph| ph.name).collect();
        let tail = ["gravity +x", "gravity -x", "gravity +y", "gravity -y", "gravity +z", "gravity -z", "shake"];
        assert_eq!(names[..4], ["table settle", "approach", "close", "lift"]);
        assert_eq!(names[4..], tail);
        assert_eq!(table[2].gravity, -Vector3::z() * p.gravity);
        assert_eq!(phases(&p)[0].gravity, Vector3::zeros());
        assert_eq!(table[2].steps, phases(&p)[0].steps);
        assert_eq!(table[4..], phases(&p)[1..]);
        let total: usize = table.iter().map(|ph| ph.steps).sum();
        assert_eq!(total, (p.table_total_s() / p.timestep_s).round() as usize);
    }

    #[test]
    fn phases_cover_close_six_directions_and_shake() {
        let p = SettleParams::default();
        let names: Vec<_> = phases(&p).iter().map(|ph| ph.name).collect();
        assert_eq!(names, ["close", "gravity +x", "gravity -x", "gravity +y", "gravity -y", "gravity +z", "gravity -z", "shake"]);
        let total: usize = phases(&p).iter().map(|ph| ph.steps).sum();
        assert_eq!(total, (p.total_s() / p.timestep_s).round() as usize);
    }
}
