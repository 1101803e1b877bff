//! Closed-form inverse kinematics of the KR5's structure: a vertical A1, a planar shoulder and
//! elbow (A2, A3 parallel), and a spherical wrist (A4, A5, A6 meeting at one point). The wrist
//! centre fixes A1–A3 (front or back, elbow up or down), the palm's rotation then fixes A4–A6
//! (wrist flipped or not): up to eight configurations per palm pose.
//!
//! The geometry is read from the chain at zero joints, so the solution follows the URDF; a chain
//! of another structure gets no closed form (the damped least squares still runs).

use crate::kr5::ChainStep;
use nalgebra::{Isometry3, Matrix3, Point3, UnitQuaternion, Vector2, Vector3};
use std::f64::consts::PI;

/// Geometric tolerance (metres, or unit-vector components) for the structure checks.
const STRUCTURE_TOLERANCE: f64 = 1e-9;
/// |sin A5| below which the wrist counts as singular (A4 and A6 aligned).
const WRIST_SINGULAR: f64 = 1e-9;

/// The KR5 geometry the closed form needs, all at zero joints.
#[derive(Debug, Clone, Copy)]
pub(crate) struct ClosedFormKr5 {
    /// A1's axis (vertical) crosses the horizontal plane here.
    base_xy: Vector2<f64>,
    /// A2's axis in the arm plane: (distance from A1's axis, height).
    shoulder: Vector2<f64>,
    /// A2 → A3 and A3 → wrist centre in the arm plane at zero joints (x along the arm, z up).
    upper_arm: Vector2<f64>,
    forearm: Vector2<f64>,
    /// The wrist centre in the palm frame (fixed: it lies on A6's axis).
    wrist_in_palm: Point3<f64>,
    /// The palm's rotation at zero joints.
    palm_rotation: UnitQuaternion<f64>,
    /// Axis signs: A1 = s·z; A2, A3, A5 = s·y; A4, A6 = s·x.
    signs: [f64; 6],
}

/// ±1 when `axis` is ±`unit`, else `None`.
fn sign_along(axis: &Vector3<f64>, unit: &Vector3<f64>) -> Option<f64> {
    [1.0, -1.0].into_iter().find(|s| (axis - unit * *s).norm() < STRUCTURE_TOLERANCE)
}

/// Rotation about +y by `angle` applied to a vector of the (x, z) plane.
fn rotate_in_plane(v: Vector2<f64>, angle: f64) -> Vector2<f64> {
    let (s, c) = angle.sin_cos();
    Vector2::new(v.x * c + v.y * s, -v.x * s + v.y * c)
}

/// `M = Rx(a) · Ry(b) · Rx(c)`: both (a, b, c) branches (b ≥ 0 and b ≤ 0); one when singular.
fn xyx_angles(m: &Matrix3<f64>) -> Vec<[f64; 3]> {
    let b = m[(0, 0)].clamp(-1.0, 1.0).acos();
    if b.sin().abs() < WRIST_SINGULAR {
        // A4 and A6 turn about the same axis: put the whole turn on A6.
        let c = if b < PI / 2.0 { m[(2, 1)].atan2(m[(1, 1)]) } else { (-m[(1, 2)]).atan2(m[(1, 1)]) };
        return vec![[0.0, b, c]];
    }
    [b, -b]
        .into_iter()
        .map(|b| {
            let sb = b.sin();
            [(m[(1, 0)] / sb).atan2(-m[(2, 0)] / sb), b, (m[(0, 1)] / sb).atan2(m[(0, 2)] / sb)]
        })
        .collect()
}

impl ClosedFormKr5 {
    /// Reads the geometry from the base → palm chain, or `None` if the chain is not of the
    /// KR5's structure (every arm frame aligned with the base at zero joints, axes as above,
    /// the arm in one vertical plane, the wrist axes meeting at one point).
    pub(crate) fn from_chain(chain: &[ChainStep]) -> Option<Self> {
        let mut pose = Isometry3::identity();
        let mut points = Vec::new();
        let mut axes = Vec::new();
        for step in chain {
            pose *= step.origin;
            if let Some(i) = step.arm_index {
                let aligned = pose.rotation.angle() < STRUCTURE_TOLERANCE;
                if i != points.len() || !aligned {
                    return None;
                }
                points.push(pose.translation.vector);
                axes.push(step.axis);
            }
        }
        if points.len() != 6 {
            return None;
        }
        let (x, y, z) = (Vector3::x(), Vector3::y(), Vector3::z());
        let units = [z, y, y, x, y, x];
        let mut signs = [0.0; 6];
        for i in 0..6 {
            signs[i] = sign_along(&axes[i], &units[i])?;
        }
        let planar = points.iter().all(|p| (p.y - points[0].y).abs() < STRUCTURE_TOLERANCE);
        let wrist_meets =
            (points[3].z - points[4].z).abs() < STRUCTURE_TOLERANCE && (points[5].z - points[4].z).abs() < STRUCTURE_TOLERANCE;
        if !planar || !wrist_meets {
            return None;
        }
        let wrist = points[4];
        let plane = |v: Vector3<f64>| Vector2::new(v.x, v.z);
        Some(ClosedFormKr5 {
            base_xy: Vector2::new(points[0].x, points[0].y),
            shoulder: Vector2::new(points[1].x - points[0].x, points[1].z),
            upper_arm: plane(points[2] - points[1]),
            forearm: plane(wrist - points[2]),
            wrist_in_palm: pose.inverse_transform_point(&Point3::from(wrist)),
            palm_rotation: pose.rotation,
            signs,
        })
    }

    /// Every configuration (up to eight, joint limits not applied) that puts the palm at
    /// `target`, with its branch, in a fixed order: A1 toward the wrist centre, then away; elbow
    /// branches; wrist branches.
    pub(crate) fn solve(&self, target: &Isometry3<f64>) -> Vec<(IkBranch, [f64; 6])> {
        let wrist = target * self.wrist_in_palm;
        let offset = Vector2::new(wrist.x, wrist.y) - self.base_xy;
        let azimuth = offset.y.atan2(offset.x);
        let (e, f) = (self.upper_arm, self.forearm);
        let mut out = Vec::new();
        for (turn, radius) in [(azimuth, offset.norm()), (azimuth + PI, -offset.norm())] {
            // In the arm plane, the wrist centre relative to A2.
            let d = Vector2::new(radius, wrist.z) - self.shoulder;
            // |e + Ry(θ3) f|² = |d|²  ⇔  A cos θ3 + B sin θ3 = K.
            let (a, b) = (e.dot(&f), e.x * f.y - e.y * f.x);
            let k = (d.norm_squared() - e.norm_squared() - f.norm_squared()) / 2.0;
            let r = a.hypot(b);
            if r == 0.0 || k.abs() > r * (1.0 + 1e-12) {
                continue;
            }
            let spread = (k / r).clamp(-1.0, 1.0).acos();
            for theta3 in [b.atan2(a) + spread, b.atan2(a) - spread] {
                let g = e + rotate_in_plane(f, theta3);
                let theta2 = g.y.atan2(g.x) - d.y.atan2(d.x);
                // The elbow lies above the shoulder → wrist line when it is on the line's upper side.
                let elbow = rotate_in_plane(e, theta2);
                let side = (d.x * elbow.y - d.y * elbow.x) * if d.x < 0.0 { -1.0 } else { 1.0 };
                let upper = UnitQuaternion::from_axis_angle(&Vector3::z_axis(), turn)
                    * UnitQuaternion::from_axis_angle(&Vector3::y_axis(), theta2 + theta3);
                let wrist_rotation = (upper.inverse() * target.rotation * self.palm_rotation.inverse()).to_rotation_matrix();
                for [a4, a5, a6] in xyx_angles(wrist_rotation.matrix()) {
                    let s = self.signs;
                    let joints = [s[0] * turn, s[1] * theta2, s[2] * theta3, s[3] * a4, s[4] * a5, s[5] * a6];
                    let branch = IkBranch { front: radius >= 0.0, elbow_up: side > 0.0, wrist_positive: joints[4] >= 0.0 };
                    out.push((branch, joints));
                }
            }
        }
        out
    }
}

/// Which of the closed form's configurations an arm solution is.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub struct IkBranch {
    /// A1 turns the arm toward the wrist centre (`false`: away from it, reaching over backwards).
    pub front: bool,
    /// The elbow (A3) lies above the line from the shoulder (A2) to the wrist centre.
    pub elbow_up: bool,
    /// A5 ≥ 0 (the two wrist solutions differ in A5's sign).
    pub wrist_positive: bool,
}

impl std::fmt::Display for IkBranch {
    /// `front/elbow-up/wrist-positive` and the like.
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        let shoulder = if self.front { "front" } else { "back" };
        let elbow = if self.elbow_up { "elbow-up" } else { "elbow-down" };
        let wrist = if self.wrist_positive { "wrist-positive" } else { "wrist-negative" };
        write!(f, "{shoulder}/{elbow}/{wrist}")
    }
}

/// `angle` + 2πk inside `[lower, upper]`, the one nearest zero; `None` if there is none.
pub(crate) fn within_limits(angle: f64, (lower, upper): (f64, f64)) -> Option<f64> {
    let base = (angle + PI).rem_euclid(2.0 * PI) - PI;
    (-3..=3).map(|k| base + 2.0 * PI * k as f64).filter(|a| *a >= lower && *a <= upper).min_by(|a, b| a.abs().total_cmp(&b.abs()))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::Kr5Arm;
    use rand::{Rng, SeedableRng};
    use rand_chacha::ChaCha8Rng;

    #[test]
    fn every_closed_form_solution_reproduces_the_palm_pose_exactly() {
        let arm = Kr5Arm::new().unwrap();
        let closed = arm.closed_form().expect("the bundled KR5 has the closed-form structure");
        let limits = arm.arm_limits();
        let mut rng = ChaCha8Rng::seed_from_u64(11);
        for _ in 0..200 {
            let q: [f64; 6] = std::array::from_fn(|i| rng.random_range(limits[i].0..limits[i].1));
            let target = arm.palm_pose(&q).unwrap();
            let solutions: Vec<[f64; 6]> = closed.solve(&target).into_iter().map(|(_, q)| q).collect();
            assert!(!solutions.is_empty());
            for s in &solutions {
                let pose = arm.palm_pose_unchecked(s);
                assert!((pose.translation.vector - target.translation.vector).norm() < 1e-9, "{q:?} → {s:?}");
                assert!(pose.rotation.angle_to(&target.rotation) < 1e-9, "{q:?} → {s:?}");
            }
            // The configuration the pose came from is one of them (angles modulo 2π), unless the
            // wrist is near its singularity, where A4 and A6 trade angles.
            if q[4].sin().abs() < 1e-3 {
                continue;
            }
            let same = |s: &[f64; 6]| (0..6).all(|i| ((s[i] - q[i] + PI).rem_euclid(2.0 * PI) - PI).abs() < 1e-7);
            assert!(solutions.iter().any(same), "{q:?} not among {solutions:?}");
        }
    }

    #[test]
    fn within_limits_picks_the_turn_nearest_zero() {
        assert_eq!(within_limits(0.5, (-1.0, 1.0)), Some(0.5));
        assert!((within_limits(0.5 + 2.0 * PI, (-1.0, 1.0)).unwrap() - 0.5).abs() < 1e-12);
        assert!((within_limits(-5.0, (-6.1, 6.1)).unwrap() - (2.0 * PI - 5.0)).abs() < 1e-12);
        assert_eq!(within_limits(2.0, (-1.0, 1.0)), None);
    }
}
