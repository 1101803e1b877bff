//! The hidden side of an object seen by one camera, completed by its symmetry (after Bohg et
//! al., *Mind the gap — robotic grasping under incomplete observation*, ICRA 2011): a camera sees
//! the front of an object on a table, and a three-finger grasp needs contacts on the back too.
//!
//! A bottle, can or wine glass stands on the table about a vertical axis, and its cross-section
//! is symmetric about that axis's point — a circle, but also a mustard bottle's oval, 95 by
//! 58 mm, which revolving would make a round bottle 95 mm across, on whose hidden side the fingers
//! close on air. Its axis is the median centre of ellipses fitted to horizontal slices of its side
//! points ([`crate::ellipse_fit`]: the algebraic ellipse refined to the points' least Sampson
//! distances; each slice fitted twice, the second time without the points off the first
//! ellipse), and the seen points are turned half a turn about it ([`HALF_TURN_COPIES`]), which
//! completes any such cross-section exactly; an ellipse fitted to an arc of a circle is that
//! circle. A mug is round, and its handle makes it asymmetric: its axis is the median centre of
//! geometric circles ([`crate::circle_fit`]) fitted to the slices the same way, the seen points
//! of its body are revolved about it in [`REVOLVED_COPIES`] steps, and what stands out of the
//! body (the handle: points further from the axis than their slice's body radius by 15 %, at
//! least 4 mm) is kept once, where it was seen.
//!
//! A tool lying on the table, seen from one side, has its far side hidden; the knife, pen,
//! screwdriver and spoon, and the pan, are mirror-symmetric about the vertical plane along their
//! long axis, part for part (their handle's far half is handle). That plane is the footprint's
//! long axis (the principal axis of the seen points' x, y), moved across to the median of the
//! slices' ridges: in each 1 cm slice across the long axis, the middle of the points within 2 mm of
//! the slice's top (the top is seen whole from above; the sides only on the camera's side). The
//! seen points are mirrored about it. A hammer's handle is too, but not its head: lying on its
//! side, the head's striking face (the part that pounds) lies on one side of that plane and the
//! claw on the other, so mirroring the head would put the face's label on the claw and the
//! claw's on the hidden half of the face (measured: two of the three hammer scenes then took
//! contacts on the true face). The head is the slices across the long axis more than
//! [`HEAD_WIDTH_RATIO`] times as wide as the median slice (the handle; a claw hammer's head is
//! three to five times as long as its handle is wide); their points are kept once, as seen. The
//! CO-CNN reads the class and orientation on the cloud as seen, before any completion
//! (docs/sensor.md).
//!
//! Completed points carry the index of the seen point they were made from, so detection's
//! scores and the ground truth follow them.

use crate::circle_fit::fit_circle;
use crate::ellipse_fit::{fit_ellipse, Ellipse};
use affgrasp_core::ObjectClass;
use affgrasp_geometry::{Point, Vector};
use nalgebra::{Rotation3, Vector2};
use serde::Serialize;

/// Copies of a mug's seen points around its axis (the seen ones included).
pub const REVOLVED_COPIES: usize = 8;
/// Copies of a bottle's, can's or wine glass's seen points: the seen ones and their half turn.
pub const HALF_TURN_COPIES: usize = 2;
/// Height of the slices whose circles locate the axis (metres).
const SLICE_M: f64 = 0.01;
/// A slice needs this many side points for its circle.
const SLICE_MIN_POINTS: usize = 30;
/// Side points: their normal at most this far (as |n_z|) from horizontal.
const SIDE_MAX_NZ: f64 = 0.7;

/// How the hidden side was completed.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
#[serde(tag = "kind", rename_all = "snake_case")]
pub enum Completion {
    /// Turned about a vertical axis: half a turn for a bottle, can or wine glass
    /// ([`HALF_TURN_COPIES`]), revolved for a mug's body ([`REVOLVED_COPIES`]).
    Revolved {
        /// The axis through (x, y) of the object frame (metres).
        axis_xy_m: [f64; 2],
        /// Copies of the seen points around it, the seen ones included.
        copies: usize,
    },
    /// Mirrored about a vertical plane along the long axis (knife, pen, screwdriver, spoon, pan,
    /// and a hammer's handle).
    Mirrored {
        /// A point of the plane, (x, y) of the object frame (metres).
        point_xy_m: [f64; 2],
        /// The plane's horizontal unit normal (x, y).
        normal_xy: [f64; 2],
    },
}

/// The completed cloud: every point (the seen ones first), its normal, and the seen point each
/// came from.
pub(crate) struct Completed {
    pub(crate) points: Vec<Point>,
    pub(crate) normals: Vec<Vector>,
    pub(crate) source: Vec<usize>,
    pub(crate) completion: Completion,
}

/// Points of a slice across the long axis that its ridge is read from.
const RIDGE_MIN_POINTS: usize = 10;
/// A hammer's slice this much wider than the median slice (its handle) is its head.
const HEAD_WIDTH_RATIO: f64 = 2.0;
/// The ridge: the points this close (metres) to their slice's top.
const RIDGE_DEPTH_M: f64 = 0.002;

/// Completes the seen `points` (with outward `normals`) of a `class` object resting on the
/// table; `None` when no axis or plane is found.
pub(crate) fn complete(points: &[Point], normals: &[Vector], class: ObjectClass) -> Option<Completed> {
    if points.len() < SLICE_MIN_POINTS {
        return None;
    }
    match class {
        ObjectClass::Knife | ObjectClass::Pen | ObjectClass::Screwdriver | ObjectClass::Spoon | ObjectClass::Pan => {
            return mirrored(points, normals, false)
        }
        ObjectClass::Hammer => return mirrored(points, normals, true),
        ObjectClass::Bottle | ObjectClass::Can | ObjectClass::WineGlass => {
            let axis = median_axis::<Ellipse>(points, normals).filter(|c| plausible_axis(points, c))?;
            return Some(revolved(points, normals, axis, HALF_TURN_COPIES, &vec![true; points.len()]));
        }
        ObjectClass::Mug => {}
    }
    let axis = median_axis::<Circle>(points, normals).filter(|axis| plausible_axis(points, axis))?;
    Some(revolved(points, normals, axis, REVOLVED_COPIES, &on_the_body(points, normals, &axis)))
}

/// The seen points and `copies` − 1 copies of them turned evenly about the vertical axis through
/// `axis`; a point off the body (a mug's handle) is kept where it was seen, once.
fn revolved(points: &[Point], normals: &[Vector], axis: Vector2<f64>, copies: usize, on_body: &[bool]) -> Completed {
    let centre = Vector::new(axis.x, axis.y, 0.0);
    let mut out = Completed {
        points: Vec::new(),
        normals: Vec::new(),
        source: Vec::new(),
        completion: Completion::Revolved { axis_xy_m: [axis.x, axis.y], copies },
    };
    for k in 0..copies {
        let turn = Rotation3::from_axis_angle(&Vector::z_axis(), std::f64::consts::TAU * k as f64 / copies as f64);
        for (i, (p, n)) in points.iter().zip(normals).enumerate() {
            if k > 0 && !on_body[i] {
                continue;
            }
            out.points.push(Point::from(turn * (p.coords - centre) + centre));
            out.normals.push(turn * n);
            out.source.push(i);
        }
    }
    out
}

/// The seen points' side slices (10 mm high, each with [`SLICE_MIN_POINTS`] side points or more).
fn side_slices(points: &[Point], normals: &[Vector]) -> Vec<Vec<Vector2<f64>>> {
    let mut slices: std::collections::BTreeMap<i64, Vec<Vector2<f64>>> = std::collections::BTreeMap::new();
    for (p, n) in points.iter().zip(normals) {
        if n.z.abs() <= SIDE_MAX_NZ {
            slices.entry((p.z / SLICE_M).floor() as i64).or_default().push(Vector2::new(p.x, p.y));
        }
    }
    slices.into_values().filter(|s| s.len() >= SLICE_MIN_POINTS).collect()
}

/// A slice's cross-section fitted by least squares: a circle (a mug's body) or an ellipse.
trait SectionFit: Sized {
    fn fit(points: &[Vector2<f64>]) -> Option<Self>;
    fn centre(&self) -> Vector2<f64>;
    /// How far `q` lies off the fitted curve, in a slice whose points lie a median `size` from
    /// its centre.
    fn off(&self, q: &Vector2<f64>, size: f64) -> f64;
}

/// The geometric circle ([`fit_circle`]); its radius is the slice's median distance from the
/// centre.
struct Circle(Vector2<f64>);

impl SectionFit for Circle {
    fn fit(points: &[Vector2<f64>]) -> Option<Self> {
        fit_circle(points).map(|(centre, _)| Circle(centre))
    }
    fn centre(&self) -> Vector2<f64> {
        self.0
    }
    fn off(&self, q: &Vector2<f64>, size: f64) -> f64 {
        ((q - self.0).norm() - size).abs()
    }
}

impl SectionFit for Ellipse {
    fn fit(points: &[Vector2<f64>]) -> Option<Self> {
        fit_ellipse(points)
    }
    fn centre(&self) -> Vector2<f64> {
        Ellipse::centre(self)
    }
    fn off(&self, q: &Vector2<f64>, _: f64) -> f64 {
        self.distance(q)
    }
}

/// The median centre of the sections fitted to the side slices, each fitted twice: the second
/// time without the points off the first fit by more than [`body_tolerance`] (a handle, a label).
fn median_axis<S: SectionFit>(points: &[Point], normals: &[Vector]) -> Option<Vector2<f64>> {
    let (mut xs, mut ys) = (Vec::new(), Vec::new());
    for slice in side_slices(points, normals) {
        let Some(first) = S::fit(&slice) else { continue };
        let size = median(&mut slice.iter().map(|q| (q - first.centre()).norm()).collect::<Vec<_>>());
        let near: Vec<Vector2<f64>> = slice.iter().copied().filter(|q| first.off(q, size) <= body_tolerance(size)).collect();
        if let Some(fitted) = (near.len() >= SLICE_MIN_POINTS).then(|| S::fit(&near)).flatten() {
            xs.push(fitted.centre().x);
            ys.push(fitted.centre().y);
        }
    }
    (!xs.is_empty()).then(|| Vector2::new(median(&mut xs), median(&mut ys)))
}

/// The seen points and their mirror images about the vertical plane along the long axis through
/// the median ridge (see the module documentation); with `keep_head`, a hammer's, the points of
/// slices wider than [`HEAD_WIDTH_RATIO`] times the median are not mirrored.
fn mirrored(points: &[Point], normals: &[Vector], keep_head: bool) -> Option<Completed> {
    let mean = points.iter().map(|p| Vector2::new(p.x, p.y)).sum::<Vector2<f64>>() / points.len() as f64;
    let (mut sxx, mut sxy, mut syy) = (0.0, 0.0, 0.0);
    for p in points {
        let (u, v) = (p.x - mean.x, p.y - mean.y);
        sxx += u * u;
        sxy += u * v;
        syy += v * v;
    }
    let angle = 0.5 * (2.0 * sxy).atan2(sxx - syy);
    let long = Vector2::new(angle.cos(), angle.sin());
    let across = Vector2::new(-long.y, long.x);
    // Each point's slice across the long axis, and the slices' (across, z).
    let mut keys = Vec::with_capacity(points.len());
    let mut slices: std::collections::BTreeMap<i64, Vec<(f64, f64)>> = std::collections::BTreeMap::new();
    for p in points {
        let q = Vector2::new(p.x, p.y) - mean;
        let key = (q.dot(&long) / SLICE_M).floor() as i64;
        keys.push(key);
        slices.entry(key).or_default().push((q.dot(&across), p.z));
    }
    let mut ridges: Vec<f64> = slices
        .values()
        .filter(|s| s.len() >= RIDGE_MIN_POINTS)
        .map(|s| {
            let top = s.iter().map(|&(_, z)| z).fold(f64::NEG_INFINITY, f64::max);
            median(&mut s.iter().filter(|&&(_, z)| z >= top - RIDGE_DEPTH_M).map(|&(a, _)| a).collect::<Vec<_>>())
        })
        .collect();
    if ridges.is_empty() {
        return None;
    }
    let head = if keep_head { head_slices(&slices) } else { std::collections::BTreeSet::new() };
    let on_plane = mean + across * median(&mut ridges);
    let normal = Vector::new(across.x, across.y, 0.0);
    let origin = Vector::new(on_plane.x, on_plane.y, 0.0);
    let mut out = Completed {
        points: points.to_vec(),
        normals: normals.to_vec(),
        source: (0..points.len()).collect(),
        completion: Completion::Mirrored { point_xy_m: [on_plane.x, on_plane.y], normal_xy: [across.x, across.y] },
    };
    for (i, (p, n)) in points.iter().zip(normals).enumerate() {
        if head.contains(&keys[i]) {
            continue;
        }
        out.points.push(Point::from(p.coords - normal * (2.0 * (p.coords - origin).dot(&normal))));
        out.normals.push(n - normal * (2.0 * n.dot(&normal)));
        out.source.push(i);
    }
    Some(out)
}

/// The slices across the long axis (keyed as in [`mirrored`]; (across, z) of their points) of a
/// hammer's head: those of at least [`RIDGE_MIN_POINTS`] points, more than [`HEAD_WIDTH_RATIO`]
/// times as wide across as the median of them (the handle's).
fn head_slices(slices: &std::collections::BTreeMap<i64, Vec<(f64, f64)>>) -> std::collections::BTreeSet<i64> {
    let widths: Vec<(i64, f64)> = slices
        .iter()
        .filter(|(_, s)| s.len() >= RIDGE_MIN_POINTS)
        .map(|(&k, s)| {
            let (lo, hi) = s.iter().fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), &(a, _)| (lo.min(a), hi.max(a)));
            (k, hi - lo)
        })
        .collect();
    if widths.is_empty() {
        return std::collections::BTreeSet::new();
    }
    let handle = median(&mut widths.iter().map(|&(_, w)| w).collect::<Vec<_>>());
    widths.into_iter().filter(|&(_, w)| w > HEAD_WIDTH_RATIO * handle).map(|(k, _)| k).collect()
}

/// Whether `axis` is one the seen points can have come from: inside their xy bounding box grown
/// by its longest side on every side (the hidden half of a body lies behind what is seen, no
/// further than the body is wide). A nearly straight slice — a flat face of an object the CO-CNN
/// took for a container — fits a circle whose centre lies metres away.
fn plausible_axis(points: &[Point], axis: &Vector2<f64>) -> bool {
    let (lo, hi) = points.iter().fold((points[0], points[0]), |(lo, hi), p| (lo.inf(p), hi.sup(p)));
    let margin = (hi.x - lo.x).max(hi.y - lo.y);
    (lo.x - margin..=hi.x + margin).contains(&axis.x) && (lo.y - margin..=hi.y + margin).contains(&axis.y)
}

/// How far beyond its slice's radius a point may lie and still be on the body (metres).
fn body_tolerance(radius: f64) -> f64 {
    (0.15 * radius).max(0.004)
}

/// Per point: whether it lies on the body of revolution about `axis` — not further from it than
/// its slice's side points' median distance by [`body_tolerance`] (a slice without side points
/// has no radius to compare with: all its points are on the body).
fn on_the_body(points: &[Point], normals: &[Vector], axis: &Vector2<f64>) -> Vec<bool> {
    let slice = |p: &Point| (p.z / SLICE_M).floor() as i64;
    let distance = |p: &Point| (Vector2::new(p.x, p.y) - axis).norm();
    let mut radii: std::collections::BTreeMap<i64, Vec<f64>> = std::collections::BTreeMap::new();
    for (p, n) in points.iter().zip(normals) {
        if n.z.abs() <= SIDE_MAX_NZ {
            radii.entry(slice(p)).or_default().push(distance(p));
        }
    }
    let radius: std::collections::BTreeMap<i64, f64> = radii.into_iter().map(|(k, mut r)| (k, median(&mut r))).collect();
    points.iter().map(|p| radius.get(&slice(p)).is_none_or(|&r| distance(p) <= r + body_tolerance(r))).collect()
}

fn median(v: &mut [f64]) -> f64 {
    v.sort_by(f64::total_cmp);
    v[v.len() / 2]
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The front half (y < 0.02, facing a camera on −y) of a cylinder of radius 3 cm about
    /// (0.01, 0.02), 10 cm tall, with its outward normals.
    fn half_cylinder() -> (Vec<Point>, Vec<Vector>) {
        let mut points = Vec::new();
        let mut normals = Vec::new();
        for k in 0..60 {
            for h in 0..40 {
                let a = std::f64::consts::PI * (1.0 + k as f64 / 60.0);
                let n = Vector::new(a.cos(), a.sin(), 0.0);
                points.push(Point::new(0.01 + 0.03 * n.x, 0.02 + 0.03 * n.y, h as f64 * 0.0025));
                normals.push(n);
            }
        }
        (points, normals)
    }

    #[test]
    fn a_seen_half_cylinder_is_turned_about_its_true_axis_into_a_whole_one() {
        let (points, normals) = half_cylinder();
        let c = complete(&points, &normals, ObjectClass::Can).unwrap();
        let Completion::Revolved { axis_xy_m, copies } = c.completion else { panic!("{:?}", c.completion) };
        assert!((axis_xy_m[0] - 0.01).abs() < 1e-6 && (axis_xy_m[1] - 0.02).abs() < 1e-6, "{axis_xy_m:?}");
        assert_eq!((copies, c.points.len()), (HALF_TURN_COPIES, HALF_TURN_COPIES * points.len()));
        assert!(c.points.iter().any(|p| p.y > 0.045), "the hidden back is there");
        assert!(c
            .points
            .iter()
            .zip(&c.normals)
            .all(|(p, n)| ((p.x - 0.01).hypot(p.y - 0.02) - 0.03).abs() < 1e-9 && n.dot(&Vector::new(p.x - 0.01, p.y - 0.02, 0.0)) > 0.0));
        assert!(c.source.iter().all(|&s| s < points.len()));
    }

    /// The mustard bottle's case: the front (y < 0) of an elliptic cylinder 95 by 58 mm about
    /// (0.01, 0.02), its long axis 30° from x, 10 cm tall, with its outward normals. Revolved, its
    /// thin side would come out 95 mm across.
    #[test]
    fn regression_an_oval_bottle_is_completed_as_the_oval_it_is_not_revolved_round() {
        let (a, b, turn) = (0.0475, 0.029, 30f64.to_radians());
        let (s, c) = turn.sin_cos();
        let (mut points, mut normals) = (Vec::new(), Vec::new());
        for k in 0..120 {
            let t = std::f64::consts::TAU * k as f64 / 120.0;
            let (x, y) = (a * t.cos(), b * t.sin());
            let (nx, ny) = (t.cos() / a, t.sin() / b);
            let p = Vector2::new(0.01 + c * x - s * y, 0.02 + s * x + c * y);
            let n = Vector2::new(c * nx - s * ny, s * nx + c * ny).normalize();
            if n.y > 0.0 {
                continue;
            }
            for h in 0..40 {
                points.push(Point::new(p.x, p.y, h as f64 * 0.0025));
                normals.push(Vector::new(n.x, n.y, 0.0));
            }
        }
        let done = complete(&points, &normals, ObjectClass::Bottle).unwrap();
        let Completion::Revolved { axis_xy_m, copies } = done.completion else { panic!("{:?}", done.completion) };
        assert!((axis_xy_m[0] - 0.01).abs() < 1e-6 && (axis_xy_m[1] - 0.02).abs() < 1e-6, "{axis_xy_m:?}");
        assert_eq!(copies, HALF_TURN_COPIES);
        // Every completed point lies on the oval, its normal outward.
        let on_oval = |p: &Point| {
            let (u, v) = (p.x - 0.01, p.y - 0.02);
            let (x, y) = (c * u + s * v, -s * u + c * v);
            ((x / a).powi(2) + (y / b).powi(2) - 1.0).abs() < 1e-9
        };
        assert!(done.points.iter().all(on_oval));
        assert!(done.points.iter().zip(&done.normals).all(|(p, n)| n.dot(&Vector::new(p.x - 0.01, p.y - 0.02, 0.0)) > 0.0));
        assert!(done.points.iter().any(|p| p.y > 0.02 + 0.9 * (a * s).hypot(b * c)), "the hidden back is there");
    }

    #[test]
    fn a_mugs_body_is_revolved_and_its_handle_kept_once_where_it_was_seen() {
        let (mut points, mut normals) = half_cylinder();
        let body = points.len();
        // A handle: a bar 2.5 cm out from the body on the seen side (−y), 4 to 8 cm up.
        for h in 0..20 {
            for w in 0..5 {
                points.push(Point::new(0.01 + (w as f64 - 2.0) * 0.002, 0.02 - 0.055, 0.04 + h as f64 * 0.002));
                normals.push(-Vector::y());
            }
        }
        let c = complete(&points, &normals, ObjectClass::Mug).unwrap();
        let Completion::Revolved { axis_xy_m, .. } = c.completion else { panic!("{:?}", c.completion) };
        assert!((axis_xy_m[0] - 0.01).abs() < 1e-3 && (axis_xy_m[1] - 0.02).abs() < 1e-3, "{:?}", c.completion);
        assert_eq!(c.points.len(), REVOLVED_COPIES * body + 100, "the handle once, the body in every copy");
        assert!(c.points.iter().any(|p| p.y > 0.045), "the hidden back of the body is there");
        assert!(
            c.points.iter().filter(|p| (p.x - 0.01).hypot(p.y - 0.02) > 0.04).all(|p| (p.y + 0.035).abs() < 1e-9),
            "no copy of the handle elsewhere"
        );
    }

    #[test]
    fn regression_a_nearly_flat_face_is_not_revolved_about_a_far_away_axis() {
        // A 6 cm wide face bowed like a 5 m circle: its slices fit a centre 5 m behind it.
        let (mut points, mut normals) = (Vec::new(), Vec::new());
        for k in 0..60 {
            for h in 0..40 {
                let a = -std::f64::consts::FRAC_PI_2 + (k as f64 - 30.0) * 0.0002;
                let n = Vector::new(a.cos(), a.sin(), 0.0);
                points.push(Point::new(5.0 * n.x, 5.0 + 5.0 * n.y, h as f64 * 0.0025));
                normals.push(n);
            }
        }
        assert!(median_axis::<Circle>(&points, &normals).is_some_and(|a| a.y > 4.0), "the slices fit the far centre");
        assert!(complete(&points, &normals, ObjectClass::Can).is_none(), "but it is no axis of what was seen");
    }

    /// The half a camera sees of a rod of radius 1 cm lying along the direction 30° from x through
    /// (0.01, 0.02, 0.01), 10 cm long, with its outward normals.
    fn seen_rod() -> (Vec<Point>, Vec<Vector>) {
        let (long, across) = (Vector::new(0.866, 0.5, 0.0), Vector::new(-0.5, 0.866, 0.0));
        let centre = Vector::new(0.01, 0.02, 0.01);
        let (mut points, mut normals) = (Vec::new(), Vec::new());
        for k in 0..48 {
            // What a camera 40° up on the −across side sees: from 50° (the far side of the top)
            // round the near side to 230° (under it).
            let a = (50.0 + 180.0 * k as f64 / 48.0).to_radians();
            let n = across * a.cos() + Vector::z() * a.sin();
            for s in 0..50 {
                points.push(Point::from(centre + long * (s as f64 * 0.002 - 0.05) + n * 0.01));
                normals.push(n);
            }
        }
        (points, normals)
    }

    #[test]
    fn a_tool_seen_from_one_side_is_mirrored_about_the_vertical_plane_along_its_axis() {
        let (points, normals) = seen_rod();
        let c = complete(&points, &normals, ObjectClass::Pen).unwrap();
        let Completion::Mirrored { point_xy_m, normal_xy } = c.completion else { panic!("{:?}", c.completion) };
        assert!((normal_xy[0] * 0.866 + normal_xy[1] * 0.5).abs() < 1e-3, "the plane holds the long axis: {normal_xy:?}");
        let off = ((point_xy_m[0] - 0.01) * normal_xy[0] + (point_xy_m[1] - 0.02) * normal_xy[1]).abs();
        assert!(off < 1e-3, "the plane through the rod's axis, {off} m off");
        assert_eq!(c.points.len(), 2 * points.len());
        let across = Vector::new(-0.5, 0.866, 0.0);
        let rel = |p: &Point| (p.coords - Vector::new(0.01, 0.02, 0.01)).dot(&across);
        assert!(c.points.iter().any(|p| rel(p) > 0.009), "the hidden far side is there");
        assert!(
            c.points.iter().zip(&c.normals).all(|(p, n)| {
                let d = p.coords - Vector::new(0.01, 0.02, 0.01);
                let radial = d - Vector::new(0.866, 0.5, 0.0) * d.dot(&Vector::new(0.866, 0.5, 0.0));
                (radial.norm() - 0.01).abs() < 2e-3 && n.dot(&radial) > 0.0
            }),
            "every point on the rod, its normal outward"
        );
        assert!(c.source.iter().all(|&s| s < points.len()));
    }

    /// Lying on its side, a hammer's head has its striking face on one side of the plane along
    /// its handle and the claw on the other: mirrored whole, the face's label landed on the
    /// claw and the claw's on the hidden half of the face, where the planner then put contacts.
    #[test]
    fn regression_a_hammers_handle_is_mirrored_and_its_head_kept_as_seen() {
        let (mut points, mut normals) = seen_rod();
        let handle = points.len();
        // The head's top at one end of the handle: 2.4 cm along it, from 6 cm on one side of
        // the axis (the claw) to 3 cm on the other (the face).
        let (long, across) = (Vector::new(0.866, 0.5, 0.0), Vector::new(-0.5, 0.866, 0.0));
        for s in 0..12 {
            for t in 0..45 {
                let at = Vector::new(0.01, 0.02, 0.02) + long * (0.052 + s as f64 * 0.002) + across * (t as f64 * 0.002 - 0.06);
                points.push(Point::from(at));
                normals.push(Vector::z());
            }
        }
        let c = complete(&points, &normals, ObjectClass::Hammer).unwrap();
        let Completion::Mirrored { point_xy_m, normal_xy } = c.completion else { panic!("{:?}", c.completion) };
        let off = ((point_xy_m[0] - 0.01) * normal_xy[0] + (point_xy_m[1] - 0.02) * normal_xy[1]).abs();
        // The head's footprint turns the principal axis a little off the handle's.
        assert!(off < 2e-3, "the plane through the handle's axis, {off} m off");
        assert!(c.source[points.len()..].iter().all(|&s| s < handle), "the head's points are kept once, as seen");
        // The slice shared with the head is the head's (and the slices run along the footprint's
        // principal axis, a little off the handle's); every handle point further from the head
        // has its mirror image.
        let along = |p: &Point| (p.coords - Vector::new(0.01, 0.02, 0.0)).dot(&long);
        let mirrored: std::collections::BTreeSet<usize> = c.source[points.len()..].iter().copied().collect();
        assert!((0..handle).filter(|&i| along(&points[i]) < 0.052 - 1.5 * SLICE_M).all(|i| mirrored.contains(&i)));
        assert!(mirrored.len() > handle * 3 / 4, "{} of {handle} handle points mirrored", mirrored.len());
    }
}
