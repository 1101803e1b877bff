//! Closed-form starts of the fingertip fit for one palm-axes hypothesis.
//!
//! With the palm axes fixed (see [`super::thumb_plane`]) and the swivel known, every finger is a
//! planar two-link arm. The target normal fixes the pad angle ψ = proximal + distal, hence the
//! distal axis point `D`; the proximal axis `P` sits on the line along palm z through the knuckle,
//! one link length `l` from `D`, and the proximal link leans less than 90° (its limits are ±π/2):
//! `D − P = l (d sin t₁ + z cos t₁)`, `d` the closing direction. So the palm origin's horizontal
//! position is where the three flexion planes contain their `D` (a 3 × 2 linear system, singular
//! along the direction the planes share near swivel 0); that direction and the palm height come
//! from the thumb's and a finger's reach circles `|D − P| = l`, the height alone from the mean of
//! the three fingers' circles. Flexions follow in closed form.

use super::thumb_plane::{AxisKnowledge, PalmPlanes};
use super::{FitState, Problem, START_CANDIDATES};
use crate::best_k::BestK;
use crate::sdh::Finger;
use nalgebra::{Matrix2, Matrix3, Rotation3, Vector2, Vector3};
use std::f64::consts::{FRAC_PI_2, PI};

/// The starts kept for refinement, lowest cost first.
pub(super) type Starts = BestK<FitState, START_CANDIDATES>;

/// Smallest eigenvalue of the flexion-plane system `Σ nᵢnᵢᵀ` (2 sin² swivel for the SDH) above
/// which the planes fix the palm's horizontal position ...
const PLANES_FIX_OFFSET: f64 = 0.02;
/// ... and below which the reach circles are used for it as well.
const CIRCLES_NEEDED: f64 = 0.2;
/// How far (radians) outside its limits a swivel read off a hypothesis may lie and still be
/// clamped and tried; further out, that sign of the palm axes is the wrong one.
const SWIVEL_MARGIN: f64 = 0.4;
/// Half-width (radians) of the search around a rough palm axis, the largest spacing of its
/// samples, and the golden-section steps after them (shrinking the bracket to ≈ 1e-4 rad).
const ROUGH_AXIS_SEARCH: f64 = 0.6;
const AXIS_SPACING: f64 = 0.2;
const AXIS_REFINED: usize = 2;
/// Sign choices whose unturned start costs at most this multiple of the best one's are searched.
const COMPETITIVE: f64 = 4.0;
const AXIS_GOLDEN_STEPS: usize = 16;
/// Below this summed horizontal length of fingers 1 and 2's unit target normals, their
/// directions say too little about the swivel, which is then searched for.
const RELIABLE_NORMALS: f64 = 0.5;
/// Samples and golden-section steps of that search over the swivel range.
const SWIVEL_SAMPLES: usize = 9;
const SWIVEL_GOLDEN_STEPS: usize = 10;
/// Newton steps polishing a reach-circle crossing.
const CROSSING_STEPS: usize = 3;

/// Cost and palm axes `(y, z)` of a start before any turn of its palm axis.
type UnturnedStart = (f64, Vector3<f64>, Vector3<f64>);

/// One finger's target in the local frame (palm axes, origin at the thumb target).
#[derive(Debug, Clone, Copy)]
struct PlanarTarget {
    /// Closing direction (palm xy, unit).
    direction: Vector2<f64>,
    /// Distal axis point minus the knuckle and proximal height: the proximal axis point's offset
    /// from it is the palm origin.
    distal: Vector3<f64>,
    /// Proximal + distal flexion that makes the pad face the target.
    pad_angle: f64,
    length: f64,
}

impl PlanarTarget {
    /// Signed reach along the closing direction for a palm origin at `offset` (palm xy).
    fn reach(&self, offset: &Vector2<f64>) -> f64 {
        self.direction.dot(&(self.distal.xy() - offset))
    }

    /// Palm origin height that puts the proximal axis one link length below the distal axis at
    /// horizontal `reach` (the link level with the palm where it cannot reach that far).
    fn palm_height(&self, reach: f64) -> f64 {
        self.distal.z - (self.length * self.length - reach * reach).max(0.0).sqrt()
    }
}

impl Problem<'_> {
    /// Offers the closed-form start of every sign choice of `planes`' palm axes that gives a
    /// swivel within (or just outside) its limits. A rough palm axis is also searched around
    /// (turned about the thumb plane's normal) for the sign choices whose unturned start is
    /// competitive; an unknown one is searched for over the whole thumb plane.
    pub(super) fn offer_starts(&self, planes: &PalmPlanes, starts: &mut Starts) {
        let plane = planes.finger_two_plane_normal;
        if planes.axis == AxisKnowledge::Anywhere {
            for y_sign in [1.0, -1.0] {
                if let Some((cost, state)) = self.searched_start(&(planes.thumb_plane_normal * y_sign), &planes.palm_axis, None, PI) {
                    starts.push(cost, state);
                }
            }
            return;
        }
        // Cost and palm axes (y, z) of each sign choice's unturned start.
        let mut unturned: [Option<UnturnedStart>; 4] = [None; 4];
        for (k, (y_sign, z_sign)) in [(1.0, 1.0), (1.0, -1.0), (-1.0, 1.0), (-1.0, -1.0)].into_iter().enumerate() {
            let y = planes.thumb_plane_normal * y_sign;
            let z = planes.palm_axis * z_sign;
            if let Some((cost, state)) = self.start_for_axes(&y, &z, plane) {
                starts.push(cost, state);
                unturned[k] = Some((cost, y, z));
            }
        }
        if planes.axis == AxisKnowledge::Rough {
            let lowest = unturned.iter().flatten().map(|u| u.0).fold(f64::INFINITY, f64::min);
            for (cost, y, z) in unturned.iter().flatten() {
                if *cost <= COMPETITIVE * lowest {
                    if let Some((cost, state)) = self.searched_start(y, z, plane, ROUGH_AXIS_SEARCH) {
                        starts.push(cost, state);
                    }
                }
            }
        }
    }

    /// The closed-form start for palm axes `y`, `z` (unit, orthogonal), with the swivel read off
    /// finger 2's plane normal where known (`None` if that swivel is out of range) or else off
    /// the finger normals; and its cost.
    fn start_for_axes(&self, y: &Vector3<f64>, z: &Vector3<f64>, finger_two_plane_normal: Option<Vector3<f64>>) -> Option<(f64, FitState)> {
        let (lo, hi) = self.swivel_limits;
        let x = y.cross(z);
        let rotation = Rotation3::from_matrix_unchecked(Matrix3::from_columns(&[x, *y, *z]));
        let swivel = match finger_two_plane_normal {
            Some(n) => {
                let swivel = self.swivel_for_plane(Vector2::new(x.dot(&n), y.dot(&n)));
                if swivel < lo - SWIVEL_MARGIN || swivel > hi + SWIVEL_MARGIN {
                    return None;
                }
                swivel
            }
            None => self.swivel_from_normals(&rotation),
        };
        self.placement(&rotation, swivel.clamp(lo, hi))
    }

    /// The best closed-form start with the palm axis `z` turned about `y` by up to ±`half_width`
    /// (swivel as in [`Self::start_for_axes`]): a scan, then golden-section steps around its
    /// best samples.
    fn searched_start(
        &self,
        y: &Vector3<f64>,
        z: &Vector3<f64>,
        finger_two_plane_normal: Option<Vector3<f64>>,
        half_width: f64,
    ) -> Option<(f64, FitState)> {
        let x = y.cross(z);
        let mut best: BestK<FitState, 1> = BestK::new();
        let mut cost_at = |angle: f64| {
            let (s, c) = angle.sin_cos();
            match self.start_for_axes(y, &(z * c + x * s), finger_two_plane_normal) {
                Some((cost, state)) => {
                    best.push(cost, state);
                    cost
                }
                None => f64::INFINITY,
            }
        };
        let samples = (2.0 * half_width / AXIS_SPACING).ceil() as usize + 1;
        let spacing = 2.0 * half_width / (samples - 1) as f64;
        // The swivel read off the normals can jump between samples, so the cost need not be
        // unimodal: the two lowest samples each get a golden-section search.
        let mut lowest: BestK<f64, AXIS_REFINED> = BestK::new();
        for k in 0..samples {
            let angle = -half_width + spacing * k as f64;
            lowest.push(cost_at(angle), angle);
        }
        for (cost, angle) in lowest.iter() {
            if cost.is_finite() {
                golden_section(&mut cost_at, angle - spacing, angle + spacing, AXIS_GOLDEN_STEPS);
            }
        }
        best.first().copied()
    }

    /// The swivel representative (modulo a half turn) nearest the middle of its limits.
    fn nearest_swivel(&self, raw: f64) -> f64 {
        let middle = 0.5 * (self.swivel_limits.0 + self.swivel_limits.1);
        raw - PI * ((raw - middle) / PI).round()
    }

    /// The swivel at which finger 2 flexes in the plane with palm-frame normal `plane_normal`
    /// (horizontal components).
    fn swivel_for_plane(&self, plane_normal: Vector2<f64>) -> f64 {
        let finger = &self.fingers[Finger::Two.index()];
        let base = finger.closing_direction(0.0);
        let direction = plane_normal.y.atan2(plane_normal.x) + FRAC_PI_2;
        self.nearest_swivel((direction - base.y.atan2(base.x)) / finger.swivel_sign)
    }

    /// The swivel from fingers 1 and 2's target normals (their horizontal parts lie along the
    /// closing directions), weighted by how horizontal each is; where both are nearly vertical
    /// and say little, the swivel on which the fingers' positions agree best.
    fn swivel_from_normals(&self, rotation: &Rotation3<f64>) -> f64 {
        let (lo, hi) = self.swivel_limits;
        let (mut sum, mut weight) = (0.0, 0.0);
        for finger in [Finger::One, Finger::Two] {
            let f = &self.fingers[finger.index()];
            let inward = -(rotation.transpose() * self.normals[finger.index()]);
            let w = inward.x.hypot(inward.y);
            if w < 1e-6 {
                continue;
            }
            let base = f.closing_direction(0.0);
            let raw = (inward.y.atan2(inward.x) - base.y.atan2(base.x)) / f.swivel_sign;
            sum += w * self.nearest_swivel(raw).clamp(lo, hi);
            weight += w;
        }
        if weight >= RELIABLE_NORMALS {
            sum / weight
        } else {
            self.swivel_from_positions(rotation)
        }
    }

    /// The swivel minimising the fingers' [`disagreement`] on the palm offset: a scan of the
    /// range, then golden-section steps around its best sample.
    fn swivel_from_positions(&self, rotation: &Rotation3<f64>) -> f64 {
        let (lo, hi) = self.swivel_limits;
        let disagreement_at = |swivel: f64| self.best_offset(rotation, swivel).map_or(f64::INFINITY, |(d, _, _)| d);
        let spacing = (hi - lo) / (SWIVEL_SAMPLES - 1) as f64;
        let mut lowest = (f64::INFINITY, lo);
        for k in 0..SWIVEL_SAMPLES {
            let swivel = lo + spacing * k as f64;
            let d = disagreement_at(swivel);
            if d < lowest.0 {
                lowest = (d, swivel);
            }
        }
        let (swivel, _) = golden_section(disagreement_at, (lowest.1 - spacing).max(lo), (lowest.1 + spacing).min(hi), SWIVEL_GOLDEN_STEPS);
        if disagreement_at(swivel) < lowest.0 {
            swivel
        } else {
            lowest.1
        }
    }

    /// The palm placement (origin and flexions) for fixed palm axes and swivel, and its cost.
    fn placement(&self, rotation: &Rotation3<f64>, swivel: f64) -> Option<(f64, FitState)> {
        let (_, planar, offset) = self.best_offset(rotation, swivel)?;
        Some(self.placed(rotation, swivel, &planar, offset))
    }

    /// The fingers' planar targets for fixed palm axes and swivel, the palm's horizontal offset
    /// they agree on best, and their [`disagreement`] there.
    fn best_offset(&self, rotation: &Rotation3<f64>, swivel: f64) -> Option<(f64, [PlanarTarget; 3], Vector2<f64>)> {
        let rt = rotation.transpose();
        let origin = self.positions[Finger::Thumb.index()];
        let planar: [PlanarTarget; 3] = std::array::from_fn(|i| {
            let f = &self.fingers[i];
            let d = f.closing_direction(swivel);
            let point = rt * (self.positions[i] - origin);
            let inward = -(rt * self.normals[i]);
            let pad_angle = (-inward.z).atan2(inward.dot(&d));
            let (s, c) = pad_angle.sin_cos();
            let along = d * s + Vector3::z() * c;
            let outward = d * c - Vector3::z() * s;
            PlanarTarget {
                direction: d.xy(),
                distal: point - along * f.pad_z - outward * f.pad_x - f.base.translation.vector - Vector3::z() * f.proximal_height,
                pad_angle,
                length: f.proximal_length,
            }
        });
        // Each flexion plane contains its distal point: n · offset = n · D for n ⟂ d.
        let mut normal_matrix = Matrix2::zeros();
        let mut rhs = Vector2::zeros();
        for t in &planar {
            let n = Vector2::new(-t.direction.y, t.direction.x);
            normal_matrix += n * n.transpose();
            rhs += n * n.dot(&t.distal.xy());
        }
        let (a, b, c) = (normal_matrix[(0, 0)], normal_matrix[(0, 1)], normal_matrix[(1, 1)]);
        let mean = 0.5 * (a + c);
        let spread = (0.5 * (a - c)).hypot(b);
        let (strong_value, weak_value) = (mean + spread, mean - spread);
        // The candidate offsets compete on how well the three fingers agree (the cheap part of the
        // cost); only the winner is placed and scored in full.
        let mut best: BestK<Vector2<f64>, 1> = BestK::new();
        if weak_value > PLANES_FIX_OFFSET {
            if let Some(inverse) = normal_matrix.try_inverse() {
                let offset = inverse * rhs;
                best.push(disagreement(&planar, &offset), offset);
            }
        }
        if weak_value < CIRCLES_NEEDED && strong_value > 0.0 {
            let angle = 0.5 * (2.0 * b).atan2(a - c);
            let strong = Vector2::new(angle.cos(), angle.sin());
            let weak = Vector2::new(-strong.y, strong.x);
            let base = strong * (strong.dot(&rhs) / strong_value);
            let thumb = &planar[Finger::Thumb.index()];
            for finger in &planar[..2] {
                for along in reach_circle_crossings(thumb, finger, &base, &weak).into_iter().flatten() {
                    let offset = base + weak * along;
                    best.push(disagreement(&planar, &offset), offset);
                }
            }
        }
        best.first().map(|(disagreement, offset)| (*disagreement, planar, *offset))
    }

    /// The start with palm axes `rotation`, palm origin at horizontal `offset` (local frame) and
    /// the height and flexions that follow; and its cost.
    fn placed(&self, rotation: &Rotation3<f64>, swivel: f64, planar: &[PlanarTarget; 3], offset: Vector2<f64>) -> (f64, FitState) {
        let reach: [f64; 3] = std::array::from_fn(|i| planar[i].reach(&offset));
        let height = (0..3).map(|i| planar[i].palm_height(reach[i])).sum::<f64>() / 3.0;
        let mut joints = [swivel, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0];
        for (i, (t, f)) in planar.iter().zip(self.fingers.iter()).enumerate() {
            let proximal = f.limits[0].clamp(reach[i].atan2(t.distal.z - height));
            joints[1 + 2 * i] = proximal;
            joints[2 + 2 * i] = f.limits[1].clamp(t.pad_angle - proximal);
        }
        let origin = self.positions[Finger::Thumb.index()];
        let state = FitState { rotation: *rotation, translation: origin + rotation * Vector3::new(offset.x, offset.y, height), joints };
        (self.cost(&state), state)
    }
}

/// Golden-section search for a minimum of `f` in `[lo, hi]`; returns the better final point and
/// its value.
fn golden_section(mut f: impl FnMut(f64) -> f64, mut lo: f64, mut hi: f64, steps: usize) -> (f64, f64) {
    let ratio = 0.5 * (5f64.sqrt() - 1.0);
    let (mut a, mut b) = (hi - ratio * (hi - lo), lo + ratio * (hi - lo));
    let (mut fa, mut fb) = (f(a), f(b));
    for _ in 0..steps {
        if fa < fb {
            (hi, b, fb) = (b, a, fa);
            a = hi - ratio * (hi - lo);
            fa = f(a);
        } else {
            (lo, a, fa) = (a, b, fb);
            b = lo + ratio * (hi - lo);
            fb = f(b);
        }
    }
    if fa < fb {
        (a, fa)
    } else {
        (b, fb)
    }
}

/// How far the fingers are from agreeing on a palm at horizontal `offset`: squared distances of
/// the distal points from their flexion planes plus the spread of the palm heights their reach
/// circles ask for.
fn disagreement(planar: &[PlanarTarget; 3], offset: &Vector2<f64>) -> f64 {
    let mut off_plane = 0.0;
    let heights: [f64; 3] = std::array::from_fn(|i| {
        let t = &planar[i];
        let across = Vector2::new(-t.direction.y, t.direction.x).dot(&(t.distal.xy() - offset));
        off_plane += across * across;
        let reach = t.reach(offset);
        // Out of reach: the shortfall counts like a height error.
        let shortfall = (reach.abs() - t.length).max(0.0);
        off_plane += shortfall * shortfall;
        t.palm_height(reach)
    });
    let mean = heights.iter().sum::<f64>() / 3.0;
    off_plane + heights.iter().map(|h| (h - mean).powi(2)).sum::<f64>()
}

/// Where along `weak` (from `base`, palm xy) the thumb's and `finger`'s reach circles cross in
/// the (offset, height) plane: `(reach(offset))² + (D_z − height)² = l²` for both. Near swivel 0
/// both reaches change at almost unit rate along `weak`, so the circles are first crossed as
/// true circles, then the offset is polished by Newton steps on the height difference.
fn reach_circle_crossings(thumb: &PlanarTarget, finger: &PlanarTarget, base: &Vector2<f64>, weak: &Vector2<f64>) -> [Option<f64>; 2] {
    let rate = |t: &PlanarTarget| -t.direction.dot(weak);
    let (rate_thumb, rate_finger) = (rate(thumb), rate(finger));
    if rate_thumb.abs() < 0.5 || rate_finger.abs() < 0.5 {
        return [None, None];
    }
    // Circle centres (offset where the reach is zero, distal height) and radii in offset units.
    let centre = |t: &PlanarTarget, r: f64| Vector2::new(-t.reach(base) / r, t.distal.z);
    let (c0, c1) = (centre(thumb, rate_thumb), centre(finger, rate_finger));
    let (r0, r1) = (thumb.length / rate_thumb.abs(), finger.length / rate_finger.abs());
    let between = c1 - c0;
    let distance = between.norm();
    if distance < 1e-12 {
        return [None, None];
    }
    let along = ((r0 * r0 - r1 * r1 + distance * distance) / (2.0 * distance)).clamp(-r0, r0);
    let across = (r0 * r0 - along * along).max(0.0).sqrt();
    let unit = between / distance;
    let foot = c0 + unit * along;
    let height_gap = |x: f64| {
        let point = base + weak * x;
        let height = |t: &PlanarTarget| {
            let reach = t.reach(&point);
            let root = (t.length * t.length - reach * reach).max(1e-12).sqrt();
            // d(height)/dx = (d reach/dx) · reach / root, with d reach/dx = rate.
            (t.distal.z - root, rate(t) * reach / root)
        };
        let ((h0, d0), (h1, d1)) = (height(thumb), height(finger));
        (h0 - h1, d0 - d1)
    };
    [1.0, -1.0].map(|side| {
        let mut x = foot.x + side * across * (-unit.y);
        for _ in 0..CROSSING_STEPS {
            let (gap, slope) = height_gap(x);
            if slope.abs() < 1e-12 {
                break;
            }
            x -= gap / slope;
        }
        x.is_finite().then_some(x)
    })
}
