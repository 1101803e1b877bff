//! The timeline of a run: phases with their step counts, gravity, motor targets and the shake.

use crate::SettleParams;
use nalgebra::Vector3;
use std::f64::consts::PI;

/// What acts during a phase.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) enum PhaseKind {
    /// Gravity off; the fingers close and squeeze.
    Close,
    /// Gravity along this unit direction.
    Gravity(Vector3<f64>),
    /// Gravity along −z while the palm shakes.
    Shake,
}

/// One phase and its length in steps.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct Phase {
    pub name: &'static str,
    pub kind: PhaseKind,
    pub steps: usize,
}

/// Steps covering `seconds` (at least one).
fn steps(seconds: f64, dt: f64) -> usize {
    ((seconds / dt).round() as usize).max(1)
}

/// The phases in order: close (approach, squeeze, settle), gravity ±x, ±y, ±z, shake.
pub(crate) fn phases(params: &SettleParams) -> Vec<Phase> {
    let dt = params.timestep_s;
    let mut out =
        vec![Phase { name: "close", kind: PhaseKind::Close, steps: steps(params.close_s + params.squeeze_s + params.settle_s, dt) }];
    let directions = [
        ("gravity +x", Vector3::x()),
        ("gravity -x", -Vector3::x()),
        ("gravity +y", Vector3::y()),
        ("gravity -y", -Vector3::y()),
        ("gravity +z", Vector3::z()),
        ("gravity -z", -Vector3::z()),
    ];
    for (name, direction) in directions {
        out.push(Phase { name, kind: PhaseKind::Gravity(direction), steps: steps(params.hold_s, dt) });
    }
    out.push(Phase { name: "shake", kind: PhaseKind::Shake, steps: steps(params.shake_s, dt) });
    out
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
    fn phases_cover_close_six_directions_and_shake() {
        let p = SettleParams::default();
        let names: Vec<_> = phases(&p).iter().map(|ph| ph.name).collect();
        assert_eq!(names, ["close", "gravity +x", "gravity -x", "gravity +y", "gravity -y", "gravity +z", "gravity -z", "shake"]);
        let total: usize = phases(&p).iter().map(|ph| ph.steps).sum();
        assert_eq!(total, (p.total_s() / p.timestep_s).round() as usize);
    }
}
