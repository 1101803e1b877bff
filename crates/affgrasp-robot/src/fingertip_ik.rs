//! Fingertip inverse kinematics: fit the SDH (palm pose + 7 joints) to three target contacts.
//!
//! The fit is the reachability R of the planner's Eq. 5 and its palm axis is e(γ), so it is built
//! for speed and determinism, allocation-free:
//!
//! 1. Palm axes from the hand's mirror symmetry (`thumb_plane`): the thumb's flexion plane
//!    mirrors finger 1's onto finger 2's, which makes finger 2's target normal line coplanar with
//!    finger 1's mirrored one — a degree-2 trigonometric equation in the thumb plane's angle,
//!    solved by scan and Newton steps. Its roots give the palm axes up to sign, and the swivel.
//! 2. Closed-form starts for each sign choice (`start`): planar two-link IK of every finger,
//!    the palm offset from the flexion planes and reach circles. Each start is scored by the cost.
//! 3. Projected Levenberg–Marquardt (`refine`) on all 13 variables with an analytic Jacobian,
//!    from the best start where it is already close.
//! 4. Contacts no hand makes exactly (sampled on a real surface) leave the fit poor; then palm
//!    axes scanned over a hemisphere add closed-form starts, and the best starts of both kinds are
//!    refined in turn until one fits well. See `docs/robots.md` for the details and figures.
//!
//! **Residual metric.** With `c_i` the pad contact, `m_i` the outward pad normal, `p_i` the target
//! point, `n_i` the target's outward object normal and `w` = [`FingertipIkOptions::normal_weight`]
//! (metres):
//!
//! `R = sqrt( (1/3) Σ_i ( |c_i − p_i|² + w² |m_i + n_i|² ) )`  (metres).
//!
//! A pad facing its target exactly has `m_i = −n_i`; `|m_i + n_i|² = 2(1 − cos angle)`. R = 0 means
//! the hand touches all three targets with pads facing them; R is the quantity minimised.

use crate::best_k::BestK;
use crate::sdh::{Finger, FingerGeometry, FingerState, HandJoints, Sdh};
use crate::RobotError;
use nalgebra::{Isometry3, Point3, Rotation3, Translation3, Unit, UnitQuaternion, Vector3};

mod refine;
mod start;
mod thumb_plane;

/// A contact the hand should make: a point on the object surface and the surface's outward normal.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ContactTarget {
    /// The surface point (metres, the object's frame; the fitted palm pose is in this frame too).
    pub position: Point3<f64>,
    /// The surface's outward unit normal there; the pad's normal should oppose it.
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
/// Closed-form starts kept (lowest cost first) for refinement.
const START_CANDIDATES: usize = 4;
/// A fit this good (metres of residual R) stops the refinement of further starts.
const GOOD_FIT: f64 = 1e-4;
/// An exact-hypothesis start this good (residual R, metres) is refined before any scan.
const NEAR_EXACT_START: f64 = 2e-3;

/// The targets of one fit, in the order of [`Finger::ALL`].
struct Problem<'a> {
    fingers: &'a [FingerGeometry; 3],
    swivel_limits: (f64, f64),
    positions: [Vector3<f64>; 3],
    /// Outward object normals (unit).
    normals: [Vector3<f64>; 3],
    weight: f64,
}

/// A fit and whether the caller's check took it ([`Sdh::fit_fingertips_accepting`]).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CheckedFit {
    /// The best fit the check took, or the best of all where it took none.
    pub fit: HandFit,
    /// Whether the check took `fit`.
    pub accepted: bool,
}

impl Sdh {
    /// Fits the hand to three targets, in [`Finger::ALL`] order (finger 1, finger 2, thumb).
    /// Deterministic: the same targets and options always give the same fit.
    pub fn fit_fingertips(&self, targets: &[ContactTarget; 3], options: &FingertipIkOptions) -> Result<HandFit, RobotError> {
        Ok(self.fit_fingertips_accepting(targets, options, &mut |_| Ok(true))?.fit)
    }

    /// [`Self::fit_fingertips`] for the fits `accept` takes (e.g. a hand clear of itself): the
    /// starts are refined in turn, as there, until one fits well **and** is taken, and the best
    /// fit taken is returned; where `accept` takes none, the best fit of all, marked so.
    ///
    /// The same targets often have several hand shapes that fit them (the starts of the palm
    /// axes' sign choices and scanned orientations refine to different shapes); on a thin part
    /// lying on the table the best-fitting one can put one finger's distal link through
    /// another's while another start fits nearly as well without. `accept` is asked only about
    /// fits better than the best taken so far. Deterministic as [`Self::fit_fingertips`] where
    /// `accept` is.
    pub fn fit_fingertips_accepting(
        &self,
        targets: &[ContactTarget; 3],
        options: &FingertipIkOptions,
        accept: &mut dyn FnMut(&HandFit) -> Result<bool, RobotError>,
    ) -> Result<CheckedFit, RobotError> {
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
        // Exact hypotheses first: contacts a hand pose really makes are fitted from them at once.
        let mut starts = start::Starts::new();
        thumb_plane::exact_hypotheses(&problem.positions, &problem.normals, |planes| problem.offer_starts(planes, &mut starts));
        let good_enough = 3.0 * GOOD_FIT * GOOD_FIT;
        let mut best = Fits { all: BestK::new(), accepted: None };
        let mut iterations = 0;
        // Refines a start; `true` once a fit good enough has been taken.
        let mut refine = |start: &FitState, best: &mut Fits| -> Result<bool, RobotError> {
            let (state, used) = problem.refine(*start, options);
            iterations += used;
            let cost = problem.cost(&state);
            best.all.push(cost, state);
            if best.accepted.is_some_and(|(taken, _)| cost >= taken) || cost.is_nan() {
                return Ok(false);
            }
            if accept(&problem.report(&state, iterations))? {
                best.accepted = Some((cost, state));
                return Ok(cost <= good_enough);
            }
            Ok(false)
        };
        let near_exact = starts.iter().next().filter(|(cost, _)| *cost <= 3.0 * NEAR_EXACT_START * NEAR_EXACT_START);
        let mut done = false;
        if let Some((_, start)) = near_exact {
            done = refine(start, &mut best)?;
        }
        if !done {
            // Otherwise scan palm orientations, and refine the best starts of both kinds.
            thumb_plane::scanned_hypotheses(&problem.normals[Finger::Thumb.index()], |planes| problem.offer_starts(planes, &mut starts));
            for (_, start) in starts.iter() {
                if refine(start, &mut best)? {
                    break;
                }
            }
        }
        let (state, accepted) = match (best.accepted, best.all.first()) {
            (Some((_, state)), _) => (state, true),
            (None, Some((_, state))) => (*state, false),
            (None, None) => {
                return Err(RobotError::InvalidInput {
                    name: "targets",
                    reason: "the fit produced no finite cost (targets too far out of numeric range)".into(),
                })
            }
        };
        Ok(CheckedFit { fit: problem.report(&state, iterations), accepted })
    }
}

/// The fits refined so far: the best of all, and the best the caller's check took.
struct Fits {
    all: BestK<FitState, 1>,
    accepted: Option<(f64, FitState)>,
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
            palm_pose: Isometry3::from_parts(Translation3::from(s.translation), UnitQuaternion::from_rotation_matrix(&s.rotation)),
            joints: HandJoints::from_array(s.joints),
            residual: (self.cost(s) / 3.0).sqrt(),
            position_rms: (position_sq / 3.0).sqrt(),
            max_normal_angle: max_angle,
            iterations,
        }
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
