//! Fingertip inverse kinematics: fit the SDH (palm pose + 7 joints) to three target contacts.
//!
//! The fit is the reachability R of the planner's Eq. 5 and its palm axis is e(γ), so it is built
//! for speed: a closed-form initialisation (palm frame from the contact triangle, swivel from the
//! flexion planes, palm height by a 1-D search over per-finger planar two-link IK) followed by a
//! few projected Levenberg–Marquardt steps on all 13 variables with an analytic Jacobian.
//!
//! **Residual metric.** With `c_i` the pad contact, `m_i` the outward pad normal, `p_i` the target
//! point, `n_i` the target's outward object normal and `w` = [`FingertipIkOptions::normal_weight`]
//! (metres):
//!
//! `R = sqrt( (1/3) Σ_i ( |c_i − p_i|² + w² |m_i + n_i|² ) )`  (metres).
//!
//! A pad facing its target exactly has `m_i = −n_i`; `|m_i + n_i|² = 2(1 − cos angle)`. R = 0 means
//! the hand touches all three targets with pads facing them; R is the quantity minimised.

use crate::palm_frame;
use crate::sdh::{Finger, FingerGeometry, FingerState, HandJoints, Sdh};
use crate::RobotError;
use nalgebra::{Isometry3, Matrix3, Point3, Rotation3, SMatrix, SVector, Translation3, Unit, UnitQuaternion, Vector2, Vector3};

/// A contact the hand should make: a point on the object surface and the surface's outward normal.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ContactTarget {
    pub position: Point3<f64>,
    pub normal: Unit<Vector3<f64>>,
}

/// Tuning of [`Sdh::fit_fingertips`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FingertipIkOptions {
    /// Metres of residual per unit of normal mismatch `|m + n|`. The default 0.02 m (two thirds of
    /// the 0.031 m pad width) makes a pad tilted 30° (|m + n| ≈ 0.52) cost about 1 cm.
    pub normal_weight: f64,
    /// Levenberg–Marquardt iterations after the closed-form start.
    pub max_iterations: usize,
    /// Stop once the residual R falls below this (metres).
    pub tolerance: f64,
}

impl Default for FingertipIkOptions {
    fn default() -> Self {
        FingertipIkOptions { normal_weight: 0.02, max_iterations: 40, tolerance: 1e-7 }
    }
}

/// The fitted hand.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct HandFit {
    /// Palm frame in the targets' frame.
    pub palm_pose: Isometry3<f64>,
    /// The 7 joints (within limits; finger 2's swivel mimics `joints.swivel`).
    pub joints: HandJoints,
    /// R, see the module documentation (metres).
    pub residual: f64,
    /// RMS distance between pad contacts and targets (metres).
    pub position_rms: f64,
    /// Largest angle between a pad normal and its target's inward normal (radians).
    pub max_normal_angle: f64,
    /// Levenberg–Marquardt iterations used, over all starts tried.
    pub iterations: usize,
}

impl HandFit {
    /// The approach axis e(γ): the palm normal of the fitted pose.
    pub fn approach(&self) -> Unit<Vector3<f64>> {
        Sdh::approach_axis(&self.palm_pose)
    }
}

/// Palm pose and joint values being optimised.
#[derive(Debug, Clone, Copy)]
struct FitState {
    rotation: Rotation3<f64>,
    translation: Vector3<f64>,
    /// `HandJoints::to_array` order.
    joints: [f64; 7],
}

const VARIABLES: usize = 13;
/// Palm rotations from the scan that get a closed-form start.
const CANDIDATES: usize = 3;
/// Scan rotations closer than this (radians) count as one candidate.
const DISTINCT_ROTATIONS: f64 = 0.5;
/// A fit this good (metres of residual R) stops the trial of further starts.
const GOOD_FIT: f64 = 1e-4;
type Block = SMatrix<f64, 6, VARIABLES>;

struct Problem<'a> {
    fingers: &'a [FingerGeometry; 3],
    swivel_limits: (f64, f64),
    positions: [Vector3<f64>; 3],
    normals: [Vector3<f64>; 3],
    weight: f64,
}

impl Sdh {
    /// Fits the hand to three targets, in [`Finger::ALL`] order (finger 1, finger 2, thumb).
    pub fn fit_fingertips(&self, targets: &[ContactTarget; 3], options: &FingertipIkOptions) -> Result<HandFit, RobotError> {
        let finite = targets.iter().all(|t| t.position.coords.iter().chain(t.normal.iter()).all(|v| v.is_finite()));
        if !finite {
            return Err(RobotError::InvalidInput { name: "targets", reason: "a contact position or normal is not finite".into() });
        }
        if !(options.normal_weight.is_finite() && options.normal_weight >= 0.0 && options.tolerance.is_finite()) {
            return Err(RobotError::InvalidInput {
                name: "options",
                reason: format!("normal_weight {} must be finite and ≥ 0, tolerance finite", options.normal_weight),
            });
        }
        let limits = self.swivel_limits();
        let problem = Problem {
            fingers: self.finger_geometry(),
            swivel_limits: (limits.lower, limits.upper),
            positions: targets.map(|t| t.position.coords),
            normals: targets.map(|t| t.normal.into_inner()),
            weight: options.normal_weight,
        };
        // Closed-form starts from the best-scoring palm rotations, tried best start first; later
        // ones only run while the fit is still poor.
        let triangle = palm_frame::triangle_candidates(&problem.positions);
        let mut starts: Vec<(f64, FitState)> = problem
            .candidate_rotations()
            .into_iter()
            .chain(triangle)
            .map(|r| {
                let start = problem.initial_guess(r);
                (problem.cost(&start), start)
            })
            .collect();
        starts.sort_by(|a, b| a.0.total_cmp(&b.0));
        let good_enough = 3.0 * GOOD_FIT * GOOD_FIT;
        let mut best: Option<(f64, FitState, usize)> = None;
        let mut iterations = 0;
        for (_, start) in starts {
            let (state, used) = problem.refine(start, options);
            iterations += used;
            let cost = problem.cost(&state);
            if best.as_ref().is_none_or(|b| cost < b.0) {
                best = Some((cost, state, used));
            }
            if cost <= good_enough {
                break;
            }
        }
        let (_, state, _) = best.expect("at least one candidate");
        Ok(problem.report(&state, iterations))
    }
}

impl Problem<'_> {
    fn states(&self, s: &FitState) -> [FingerState; 3] {
        std::array::from_fn(|i| self.fingers[i].state(s.joints[0], s.joints[1 + 2 * i], s.joints[2 + 2 * i]))
    }

    /// Sum of squared residuals.
    fn cost(&self, s: &FitState) -> f64 {
        let states = self.states(s);
        (0..3)
            .map(|i| {
                let c = s.rotation * states[i].contact.coords + s.translation;
                let m = s.rotation * states[i].normal;
                (c - self.positions[i]).norm_squared() + self.weight * self.weight * (m + self.normals[i]).norm_squared()
            })
            .sum()
    }

    fn clamp(&self, joints: &mut [f64; 7]) {
        joints[0] = joints[0].clamp(self.swivel_limits.0, self.swivel_limits.1);
        for (i, finger) in self.fingers.iter().enumerate() {
            for k in 0..2 {
                joints[1 + 2 * i + k] = finger.limits[k].clamp(joints[1 + 2 * i + k]);
            }
        }
    }

    /// Projected Levenberg–Marquardt with Marquardt scaling; returns the best state and iterations.
    fn refine(&self, mut state: FitState, options: &FingertipIkOptions) -> (FitState, usize) {
        let mut cost = self.cost(&state);
        let target_cost = 3.0 * options.tolerance * options.tolerance;
        let mut damping = 1e-3;
        let mut iterations = 0;
        while iterations < options.max_iterations && cost > target_cost {
            iterations += 1;
            let (jtj, jtr) = self.normal_equations(&state);
            let mut accepted = false;
            for _ in 0..8 {
                let mut a = jtj;
                for k in 0..VARIABLES {
                    a[(k, k)] += damping * jtj[(k, k)].max(1e-12) + 1e-12;
                }
                let Some(chol) = a.cholesky() else {
                    damping *= 10.0;
                    continue;
                };
                let step = chol.solve(&(-jtr));
                let candidate = self.apply(&state, &step);
                let candidate_cost = self.cost(&candidate);
                if candidate_cost < cost {
                    let improvement = cost - candidate_cost;
                    state = candidate;
                    cost = candidate_cost;
                    damping = (damping / 3.0).max(1e-9);
                    accepted = true;
                    if improvement < 1e-14 * (1.0 + cost) {
                        return (state, iterations);
                    }
                    break;
                }
                damping *= 4.0;
            }
            if !accepted {
                break;
            }
        }
        (state, iterations)
    }

    fn apply(&self, s: &FitState, step: &SVector<f64, VARIABLES>) -> FitState {
        let omega = Vector3::new(step[3], step[4], step[5]);
        let mut joints = s.joints;
        for (k, value) in joints.iter_mut().enumerate() {
            *value += step[6 + k];
        }
        self.clamp(&mut joints);
        FitState {
            rotation: Rotation3::new(omega) * s.rotation,
            translation: s.translation + Vector3::new(step[0], step[1], step[2]),
            joints,
        }
    }

    /// JᵀJ and Jᵀr for the 18 residuals (per finger: 3 position, 3 weighted normal) and the 13
    /// variables (δt, δω with R ← exp(δω)·R, swivel, 6 flexions).
    fn normal_equations(&self, s: &FitState) -> (SMatrix<f64, VARIABLES, VARIABLES>, SVector<f64, VARIABLES>) {
        let states = self.states(s);
        let mut jtj = SMatrix::<f64, VARIABLES, VARIABLES>::zeros();
        let mut jtr = SVector::<f64, VARIABLES>::zeros();
        let w = self.weight;
        for (i, f) in states.iter().enumerate() {
            let r = &s.rotation;
            let c = r * f.contact.coords + s.translation;
            let m = r * f.normal;
            let mut block = Block::zeros();
            let mut residual = SVector::<f64, 6>::zeros();
            residual.fixed_rows_mut::<3>(0).copy_from(&(c - self.positions[i]));
            residual.fixed_rows_mut::<3>(3).copy_from(&((m + self.normals[i]) * w));
            block.fixed_view_mut::<3, 3>(0, 0).copy_from(&Matrix3::identity());
            block.fixed_view_mut::<3, 3>(0, 3).copy_from(&(-(c - s.translation).cross_matrix()));
            block.fixed_view_mut::<3, 3>(3, 3).copy_from(&(-m.cross_matrix() * w));
            let mut column = |col: usize, axis: Vector3<f64>, pivot: Vector3<f64>| {
                block.fixed_view_mut::<3, 1>(0, col).copy_from(&axis.cross(&(c - pivot)));
                block.fixed_view_mut::<3, 1>(3, col).copy_from(&(axis.cross(&m) * w));
            };
            column(6, r * f.swivel_axis, r * f.knuckle.coords + s.translation);
            let axis = r * f.flexion_axis;
            column(7 + 2 * i, axis, r * f.proximal.coords + s.translation);
            column(8 + 2 * i, axis, r * f.distal.coords + s.translation);
            jtj += block.transpose() * block;
            jtr += block.transpose() * residual;
        }
        (jtj, jtr)
    }

    fn report(&self, s: &FitState, iterations: usize) -> HandFit {
        let states = self.states(s);
        let mut position_sq = 0.0;
        let mut max_angle: f64 = 0.0;
        for (i, f) in states.iter().enumerate() {
            let c = s.rotation * f.contact.coords + s.translation;
            let m = s.rotation * f.normal;
            position_sq += (c - self.positions[i]).norm_squared();
            max_angle = max_angle.max((-m.dot(&self.normals[i])).clamp(-1.0, 1.0).acos());
        }
        HandFit {
            palm_pose: Isometry3::from_parts(
                Translation3::from(s.translation),
                UnitQuaternion::from_rotation_matrix(&s.rotation),
            ),
            joints: HandJoints::from_array(s.joints),
            residual: (self.cost(s) / 3.0).sqrt(),
            position_rms: (position_sq / 3.0).sqrt(),
            max_normal_angle: max_angle,
            iterations,
        }
    }
}

/// Per-finger data of the closed-form start, in the provisional palm axes.
struct FingerTarget {
    /// Target relative to the contact centroid.
    point: Vector3<f64>,
    /// Inward (pad-facing) normal.
    inward: Vector3<f64>,
}

impl Problem<'_> {
    /// Closed-form start: palm axes from the contact triangle, swivel and in-plane palm offset from
    /// the flexion planes, palm height by a 1-D search over planar two-link IK of each finger.
    /// Palm rotations worth a closed-form start, best plane score first: the `CANDIDATES`
    /// best-scoring mutually distinct rotations of the scan in [`palm_frame`], each with its twin
    /// turned half a turn about palm y. The plane score cannot tell the twins apart (both share
    /// every flexion plane); the palm height search can.
    fn candidate_rotations(&self) -> [Rotation3<f64>; 2 * CANDIDATES] {
        let [p0, p1, p2] = self.positions;
        let centroid = (p0 + p1 + p2) / 3.0;
        let thumb_inward = -self.normals[2];
        let fallback = (p0 + p1) / 2.0 - p2;
        let mut scored: Vec<(f64, Rotation3<f64>)> = Vec::with_capacity(palm_frame::DIRECTIONS);
        for z in palm_frame::hemisphere_directions() {
            for x_sign in [1.0, -1.0] {
                let rotation = palm_frame::axes(&z, x_sign, &thumb_inward, &fallback);
                scored.push((self.rotation_score(&rotation, &centroid), rotation));
            }
        }
        scored.sort_by(|a, b| a.0.total_cmp(&b.0));
        let mut chosen: Vec<Rotation3<f64>> = Vec::with_capacity(CANDIDATES);
        for (_, r) in &scored {
            if chosen.len() == CANDIDATES {
                break;
            }
            if chosen.iter().all(|c| c.angle_to(r) > DISTINCT_ROTATIONS) {
                chosen.push(*r);
            }
        }
        let twin = Rotation3::from_axis_angle(&Vector3::y_axis(), std::f64::consts::PI);
        std::array::from_fn(|k| {
            let r = chosen[(k / 2).min(chosen.len() - 1)];
            if k % 2 == 0 { r } else { r * twin }
        })
    }

    /// How well the flexion planes fit the targets for palm `rotation` (see [`palm_frame`]):
    /// swivel from the finger normals, in-plane offset by least squares, squared misfit returned.
    fn rotation_score(&self, rotation: &Rotation3<f64>, centroid: &Vector3<f64>) -> f64 {
        const RIDGE: f64 = 1e-3;
        let local: [(Vector3<f64>, Vector3<f64>); 3] = std::array::from_fn(|i| {
            (rotation.transpose() * (self.positions[i] - centroid), -(rotation.transpose() * self.normals[i]))
        });
        // Swivel: the closing direction is parallel to the inward normal's horizontal part.
        let (lo, hi) = self.swivel_limits;
        let (mut sum, mut weight) = (0.0, 0.0);
        for i in 0..2 {
            let f = &self.fingers[i];
            let nu = local[i].1;
            let w = nu.x.hypot(nu.y);
            if f.swivel_sign == 0.0 || w < 1e-6 {
                continue;
            }
            let base = f.base.rotation * Vector3::x();
            let raw = (nu.y.atan2(nu.x) - base.y.atan2(base.x)) / f.swivel_sign;
            // The normal fixes the direction only up to a half turn: take the representative nearest the limits.
            let wrapped = raw - std::f64::consts::PI * ((raw - 0.5 * (lo + hi)) / std::f64::consts::PI).round();
            sum += w * wrapped.clamp(lo, hi);
            weight += w;
        }
        let swivel = if weight > 0.0 { sum / weight } else { 0.5 * (lo + hi) };
        let mut normal = nalgebra::Matrix2::identity() * RIDGE;
        let mut rhs = Vector2::zeros();
        let mut rows = [(Vector2::zeros(), 0.0); 3];
        let mut out_of_plane = 0.0;
        for (i, (point, inward)) in local.iter().enumerate() {
            let (d, knuckle) = self.closing_direction(i, swivel);
            let plane_normal = Vector2::new(-d.y, d.x);
            let b = plane_normal.dot(&(point.xy() - knuckle));
            normal += plane_normal * plane_normal.transpose();
            rhs += plane_normal * b;
            rows[i] = (plane_normal, b);
            out_of_plane += plane_normal.dot(&inward.xy()).powi(2);
        }
        let offset = normal.try_inverse().map_or(Vector2::zeros(), |inv| inv * rhs);
        rows.iter().map(|(n, b)| (n.dot(&offset) - b).powi(2)).sum::<f64>()
            + RIDGE * offset.norm_squared()
            + self.weight * self.weight * out_of_plane
    }

    fn initial_guess(&self, rotation: Rotation3<f64>) -> FitState {
        let [p0, p1, p2] = self.positions;
        let centroid = (p0 + p1 + p2) / 3.0;
        let targets: [FingerTarget; 3] = std::array::from_fn(|i| FingerTarget {
            point: rotation.transpose() * (self.positions[i] - centroid),
            inward: -(rotation.transpose() * self.normals[i]),
        });
        let (swivel, offset) = self.swivel_and_offset(&targets);
        let (height, flexion) = self.height_and_flexion(&targets, swivel, offset);
        let mut joints = [swivel, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0];
        for (i, f) in flexion.iter().enumerate() {
            joints[1 + 2 * i] = f[0];
            joints[2 + 2 * i] = f[1];
        }
        FitState { rotation, translation: centroid + rotation * Vector3::new(offset.x, offset.y, -height), joints }
    }

    /// Finger `i`'s closing direction (unit, palm xy) at `swivel`, and its knuckle (palm xy).
    fn closing_direction(&self, i: usize, swivel: f64) -> (Vector2<f64>, Vector2<f64>) {
        let f = &self.fingers[i];
        let d = f.base.rotation * UnitQuaternion::from_axis_angle(&Vector3::z_axis(), f.swivel_sign * swivel) * Vector3::x();
        let t = f.base.translation.vector;
        (Vector2::new(d.x, d.y).normalize(), Vector2::new(t.x, t.y))
    }

    /// The swivel whose three flexion planes best contain the targets, and the in-plane palm
    /// offset (relative to the centroid) that goes with it. The offset is lightly pulled toward 0
    /// so that it stays defined when the planes are parallel (swivel 0).
    fn swivel_and_offset(&self, targets: &[FingerTarget; 3]) -> (f64, Vector2<f64>) {
        const SAMPLES: usize = 13;
        const RIDGE: f64 = 1e-3;
        let (lo, hi) = self.swivel_limits;
        let evaluate = |swivel: f64| {
            let mut normal = nalgebra::Matrix2::identity() * RIDGE;
            let mut rhs = Vector2::zeros();
            let mut rows = [(Vector2::zeros(), 0.0); 3];
            for (i, t) in targets.iter().enumerate() {
                let (d, knuckle) = self.closing_direction(i, swivel);
                let plane_normal = Vector2::new(-d.y, d.x);
                let b = plane_normal.dot(&(t.point.xy() - knuckle));
                normal += plane_normal * plane_normal.transpose();
                rhs += plane_normal * b;
                rows[i] = (plane_normal, b);
            }
            let offset = normal.try_inverse().map_or(Vector2::zeros(), |inv| inv * rhs);
            let misfit: f64 = rows.iter().map(|(n, b)| (n.dot(&offset) - b).powi(2)).sum::<f64>() + RIDGE * offset.norm_squared();
            (misfit, offset)
        };
        let step = (hi - lo) / (SAMPLES - 1) as f64;
        let mut best = (f64::INFINITY, lo, Vector2::zeros());
        let mut values = [0.0; SAMPLES];
        for (k, value) in values.iter_mut().enumerate() {
            let swivel = lo + step * k as f64;
            let (misfit, offset) = evaluate(swivel);
            *value = misfit;
            if misfit < best.0 {
                best = (misfit, swivel, offset);
            }
        }
        let k = ((best.1 - lo) / step).round() as usize;
        if k > 0 && k + 1 < SAMPLES {
            let (a, b, c) = (values[k - 1], values[k], values[k + 1]);
            let curvature = a - 2.0 * b + c;
            if curvature > 0.0 {
                let swivel = best.1 + 0.5 * step * (a - c) / curvature;
                let (misfit, offset) = evaluate(swivel);
                if misfit < best.0 {
                    best = (misfit, swivel, offset);
                }
            }
        }
        (best.1, best.2)
    }

    /// Palm height below the centroid and per-finger flexion minimising the planar misfit.
    fn height_and_flexion(&self, targets: &[FingerTarget; 3], swivel: f64, offset: Vector2<f64>) -> (f64, [[f64; 2]; 3]) {
        let planar: [PlanarFinger; 3] = std::array::from_fn(|i| {
            let f = &self.fingers[i];
            let (d, knuckle) = self.closing_direction(i, swivel);
            let t = &targets[i];
            let rel = t.point.xy() - offset - knuckle;
            PlanarFinger {
                along: d.dot(&rel),
                across: Vector2::new(-d.y, d.x).dot(&rel),
                height: t.point.z - f.base.translation.vector.z - f.proximal_height,
                inward_along: d.dot(&t.inward.xy()),
                inward_up: t.inward.z,
                geometry: *f,
            }
        });
        let evaluate = |h: f64| -> (f64, [[f64; 2]; 3]) {
            let mut total = 0.0;
            let mut flexion = [[0.0; 2]; 3];
            for (i, p) in planar.iter().enumerate() {
                let (cost, angles) = p.solve(h, self.weight);
                total += cost;
                flexion[i] = angles;
            }
            (total, flexion)
        };
        let reach = self.fingers.iter().map(|f| f.proximal_length + f.pad_x.hypot(f.pad_z)).fold(0.0, f64::max);
        let axis_height = self.fingers.iter().map(|f| f.base.translation.vector.z + f.proximal_height).sum::<f64>() / 3.0;
        let (mut lo, mut hi) = (axis_height - 0.2 * reach, axis_height + reach);
        const SCAN: usize = 9;
        let mut best = (f64::INFINITY, lo);
        for k in 0..SCAN {
            let h = lo + (hi - lo) * k as f64 / (SCAN - 1) as f64;
            let (cost, _) = evaluate(h);
            if cost < best.0 {
                best = (cost, h);
            }
        }
        let spacing = (hi - lo) / (SCAN - 1) as f64;
        lo = best.1 - spacing;
        hi = best.1 + spacing;
        // Golden-section search in the bracket around the best sample.
        let ratio = 0.5 * (5f64.sqrt() - 1.0);
        let (mut a, mut b) = (hi - ratio * (hi - lo), lo + ratio * (hi - lo));
        let (mut fa, mut fb) = (evaluate(a).0, evaluate(b).0);
        for _ in 0..10 {
            if fa < fb {
                hi = b;
                b = a;
                fb = fa;
                a = hi - ratio * (hi - lo);
                fa = evaluate(a).0;
            } else {
                lo = a;
                a = b;
                fa = fb;
                b = lo + ratio * (hi - lo);
                fb = evaluate(b).0;
            }
        }
        let h = if fa < fb { a } else { b };
        let (cost, flexion) = evaluate(h);
        if cost <= best.0 {
            (h, flexion)
        } else {
            (best.1, evaluate(best.1).1)
        }
    }
}

/// One finger's target in its flexion plane, relative to the centroid-based palm placement.
struct PlanarFinger {
    /// Target along the closing direction from the knuckle.
    along: f64,
    /// Target distance from the flexion plane (cannot be fixed by flexion).
    across: f64,
    /// Target height above the proximal axis when the palm is at height 0 below the centroid.
    height: f64,
    inward_along: f64,
    inward_up: f64,
    geometry: FingerGeometry,
}

impl PlanarFinger {
    /// Planar two-link IK of the pad point for palm height `h` (both elbow branches, clamped to the
    /// limits); returns the better branch's squared misfit and its `[proximal, distal]` angles.
    fn solve(&self, h: f64, weight: f64) -> (f64, [f64; 2]) {
        let g = &self.geometry;
        let (u, w) = (self.along, self.height + h);
        let l1 = g.proximal_length;
        let r = g.pad_x.hypot(g.pad_z);
        let alpha = g.pad_x.atan2(g.pad_z);
        let cos_beta = ((u * u + w * w - l1 * l1 - r * r) / (2.0 * l1 * r)).clamp(-1.0, 1.0);
        let beta = cos_beta.acos();
        let mut best = (f64::INFINITY, [0.0, 0.0]);
        for b in [beta, -beta] {
            let t1 = g.limits[0].clamp(u.atan2(w) - (r * b.sin()).atan2(l1 + r * b.cos()));
            let t2 = g.limits[1].clamp(b - alpha);
            let psi = t1 + t2;
            let (s1, c1) = t1.sin_cos();
            let (sp, cp) = (psi + alpha).sin_cos();
            let du = l1 * s1 + r * sp - u;
            let dw = l1 * c1 + r * cp - w;
            let (s, c) = psi.sin_cos();
            let normal_misfit = 2.0 - 2.0 * (c * self.inward_along - s * self.inward_up);
            let cost = du * du + dw * dw + self.across * self.across + weight * weight * normal_misfit;
            if cost < best.0 {
                best = (cost, [t1, t2]);
            }
        }
        best
    }
}

/// The targets a given hand pose and configuration produce: the pad contacts, with the outward
/// object normal taken opposite the pad normal. Used to test and to seed callers' searches.
pub fn targets_from_hand(sdh: &Sdh, palm_pose: &Isometry3<f64>, joints: &HandJoints) -> [ContactTarget; 3] {
    let contacts = sdh.contacts(joints);
    Finger::ALL.map(|f| {
        let c = contacts[f.index()];
        ContactTarget { position: palm_pose * c.position, normal: -(palm_pose.rotation * c.normal) }
    })
}
