//! The hidden side of an object seen by one camera, completed by its symmetry (after Bohg et
//! al., *Mind the gap — robotic grasping under incomplete observation*, ICRA 2011): a camera sees
//! the front of an object on a table, and a three-finger grasp needs contacts on the back too.
//!
//! A rotationally symmetric class (bottle, can, wine glass) stands on the table about a vertical
//! axis: its axis is the median centre of circles fitted to horizontal slices of its side points
//! (each fitted twice, the second time without the points off the first circle), and the seen
//! points are revolved about it in [`REVOLVED_COPIES`] steps. A mug's body is such a surface too:
//! it is revolved the same way, and what stands out of it (the handle: points further from the
//! axis than their slice's body radius by 15 %, at least 4 mm) is kept once, where it was seen.
//! Other classes are not
//! completed: mirroring the tools about the vertical plane along their footprint's long axis was
//! measured (docs/sensor.md) and made the class read on the completed cloud worse (93 → 77 % of
//! the scenes) without one more grasp found.
//!
//! Completed points carry the index of the seen point they were made from, so detection's
//! scores and the ground truth follow them.

use affgrasp_core::ObjectClass;
use affgrasp_geometry::{Point, Vector};
use nalgebra::{Matrix2, Rotation3, Vector2};
use serde::Serialize;

/// Copies of the seen points around a symmetric object's axis (the seen ones included).
pub const REVOLVED_COPIES: usize = 8;
/// Height of the slices whose circles locate the axis (metres).
const SLICE_M: f64 = 0.01;
/// A slice needs this many side points for its circle.
const SLICE_MIN_POINTS: usize = 30;
/// Side points: their normal at most this far (as |n_z|) from horizontal.
const SIDE_MAX_NZ: f64 = 0.7;

/// How the hidden side was completed: revolved about a vertical axis.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Completion {
    /// The axis through (x, y) of the object frame (metres).
    pub axis_xy_m: [f64; 2],
    /// Copies of the seen points around it, the seen ones included.
    pub copies: usize,
}

/// The completed cloud: every point (the seen ones first), its normal, and the seen point each
/// came from.
pub(crate) struct Completed {
    pub(crate) points: Vec<Point>,
    pub(crate) normals: Vec<Vector>,
    pub(crate) source: Vec<usize>,
    pub(crate) completion: Completion,
}

/// Completes the seen `points` (with outward `normals`) of a `class` object standing on the
/// table; `None` for a class without a body of revolution, or when no axis is found.
pub(crate) fn complete(points: &[Point], normals: &[Vector], class: ObjectClass) -> Option<Completed> {
    if points.len() < SLICE_MIN_POINTS {
        return None;
    }
    if !(class.is_rotationally_symmetric() || class == ObjectClass::Mug) {
        return None;
    }
    let axis = vertical_axis(points, normals).filter(|axis| plausible_axis(points, axis))?;
    let centre = Vector::new(axis.x, axis.y, 0.0);
    let on_body = on_the_body(points, normals, &axis);
    let mut out = Completed {
        points: Vec::new(),
        normals: Vec::new(),
        source: Vec::new(),
        completion: Completion { axis_xy_m: [axis.x, axis.y], copies: REVOLVED_COPIES },
    };
    for k in 0..REVOLVED_COPIES {
        let turn = Rotation3::from_axis_angle(&Vector::z_axis(), std::f64::consts::TAU * k as f64 / REVOLVED_COPIES as f64);
        for (i, (p, n)) in points.iter().zip(normals).enumerate() {
            // What stands out of the body (a mug's handle) is kept where it was seen, once.
            if k > 0 && !on_body[i] {
                continue;
            }
            out.points.push(Point::from(turn * (p.coords - centre) + centre));
            out.normals.push(turn * n);
            out.source.push(i);
        }
    }
    Some(out)
}

/// The median centre of the circles fitted to the side points of each horizontal slice.
fn vertical_axis(points: &[Point], normals: &[Vector]) -> Option<Vector2<f64>> {
    let mut slices: std::collections::BTreeMap<i64, Vec<Vector2<f64>>> = std::collections::BTreeMap::new();
    for (p, n) in points.iter().zip(normals) {
        if n.z.abs() <= SIDE_MAX_NZ {
            slices.entry((p.z / SLICE_M).floor() as i64).or_default().push(Vector2::new(p.x, p.y));
        }
    }
    let mut xs = Vec::new();
    let mut ys = Vec::new();
    for slice in slices.values().filter(|s| s.len() >= SLICE_MIN_POINTS) {
        // Fit, drop what lies off the circle (a handle), fit again.
        let Some(first) = circle_centre(slice) else { continue };
        let radius = median(&mut slice.iter().map(|q| (q - first).norm()).collect::<Vec<_>>());
        let near: Vec<Vector2<f64>> =
            slice.iter().copied().filter(|q| ((q - first).norm() - radius).abs() <= body_tolerance(radius)).collect();
        if let Some(c) = (near.len() >= SLICE_MIN_POINTS).then(|| circle_centre(&near)).flatten() {
            xs.push(c.x);
            ys.push(c.y);
        }
    }
    if xs.is_empty() {
        return None;
    }
    Some(Vector2::new(median(&mut xs), median(&mut ys)))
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

/// The centre of the least-squares circle through `q` (Kåsa's algebraic fit), when defined.
fn circle_centre(q: &[Vector2<f64>]) -> Option<Vector2<f64>> {
    // x² + y² + D x + E y + F = 0, solved in the least-squares sense.
    let mean = q.iter().sum::<Vector2<f64>>() / q.len() as f64;
    let (mut suu, mut suv, mut svv, mut suuu, mut svvv, mut suvv, mut svuu) = (0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0);
    for p in q {
        let (u, v) = (p.x - mean.x, p.y - mean.y);
        suu += u * u;
        suv += u * v;
        svv += v * v;
        suuu += u * u * u;
        svvv += v * v * v;
        suvv += u * v * v;
        svuu += v * u * u;
    }
    let a = Matrix2::new(suu, suv, suv, svv);
    let b = Vector2::new(suuu + suvv, svvv + svuu) / 2.0;
    let c = a.try_inverse()? * b;
    c.iter().all(|v| v.is_finite()).then(|| mean + c)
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
    fn a_seen_half_cylinder_is_revolved_about_its_true_axis_into_a_whole_one() {
        let (points, normals) = half_cylinder();
        let c = complete(&points, &normals, ObjectClass::Can).unwrap();
        let axis_xy_m = c.completion.axis_xy_m;
        assert!((axis_xy_m[0] - 0.01).abs() < 1e-6 && (axis_xy_m[1] - 0.02).abs() < 1e-6, "{axis_xy_m:?}");
        assert_eq!(c.points.len(), REVOLVED_COPIES * points.len());
        assert!(c.points.iter().any(|p| p.y > 0.045), "the hidden back is there");
        assert!(c
            .points
            .iter()
            .zip(&c.normals)
            .all(|(p, n)| ((p.x - 0.01).hypot(p.y - 0.02) - 0.03).abs() < 1e-9 && n.dot(&Vector::new(p.x - 0.01, p.y - 0.02, 0.0)) > 0.0));
        assert!(c.source.iter().all(|&s| s < points.len()));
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
        assert!((c.completion.axis_xy_m[0] - 0.01).abs() < 1e-3 && (c.completion.axis_xy_m[1] - 0.02).abs() < 1e-3, "{:?}", c.completion);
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
        assert!(vertical_axis(&points, &normals).is_some_and(|a| a.y > 4.0), "the slices fit the far centre");
        assert!(complete(&points, &normals, ObjectClass::Can).is_none(), "but it is no axis of what was seen");
    }

    #[test]
    fn a_tool_is_not_completed() {
        let (points, normals) = half_cylinder();
        assert!(complete(&points, &normals, ObjectClass::Hammer).is_none());
    }
}
