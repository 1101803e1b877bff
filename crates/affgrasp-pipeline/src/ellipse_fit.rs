//! The least-squares ellipse through 2-D points: the conic a x² + b xy + c y² + d x + e y + f = 0
//! nearest the points in the algebraic sense under 4ac − b² = 1, which makes it an ellipse
//! whatever the points (Fitzgibbon, Pilu and Fisher, *Direct least square fitting of ellipses*,
//! TPAMI 1999), solved in the numerically stable form of Halíř and Flusser (WSCG 1998). Fitted to
//! an arc it still closes the ellipse, so the seen front of an oval bottle gives its centre.
//!
//! The algebraic fit is pulled toward small ellipses, and on the arc a camera sees that pull
//! moves the centre toward the camera: with 0.5 mm of noise on 300 points of a circle of 33 mm
//! radius, the centre came out a median 3.4 mm off on a 150° arc and 11 mm on a 120° one (a
//! numpy simulation, 50 draws: `docs/sensor/section_fit_bias.py`). So the algebraic ellipse only
//! starts a Levenberg–Marquardt descent on the points' Sampson distances (their first-order
//! geometric distances), which brings those medians to 0.8 and 1.5 mm, the way geometric fits do
//! (Zhang, *Parameter estimation techniques: a tutorial with application to conic fitting*,
//! 1997).

use crate::levenberg_marquardt::descend;
use nalgebra::{Matrix2, Matrix3, SMatrix, SVector, Vector2, Vector3};

/// An ellipse fitted by [`fit_ellipse`]: its [`Parameters`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct Ellipse(Parameters);

impl Ellipse {
    /// Its centre.
    pub fn centre(&self) -> Vector2<f64> {
        Vector2::new(self.0[0], self.0[1])
    }

    /// The point's distance from the ellipse to first order (the Sampson distance: the conic's
    /// value over its gradient's length).
    pub fn distance(&self, p: &Vector2<f64>) -> f64 {
        sampson(&self.0, p).abs()
    }
}

/// (centre x, centre y, semi-axis x, semi-axis y, turn).
type Parameters = SVector<f64, 5>;

/// The signed Sampson distance of `p` from the ellipse of `e`: u²/a² + v²/b² − 1 over its
/// gradient's length, with (u, v) the point in the ellipse's own frame.
fn sampson(e: &Parameters, p: &Vector2<f64>) -> f64 {
    let (s, c) = e[4].sin_cos();
    let d = p - Vector2::new(e[0], e[1]);
    let (u, v) = (c * d.x + s * d.y, -s * d.x + c * d.y);
    let (a2, b2) = (e[2] * e[2], e[3] * e[3]);
    let value = u * u / a2 + v * v / b2 - 1.0;
    let gradient = 2.0 * (u * u / (a2 * a2) + v * v / (b2 * b2)).sqrt();
    value / gradient.max(f64::MIN_POSITIVE)
}

/// Levenberg–Marquardt steps of the refinement.
const REFINE_ITERATIONS: usize = 40;
/// A refined ellipse with a semi-axis this many times the points' RMS spread is not taken: the
/// descent ran off along a nearly straight slice.
const MAX_SEMI_AXIS_SPREADS: f64 = 10.0;

/// `start` moved to the least sum of the points' squared Sampson distances (numeric Jacobian,
/// central differences); `None` when the descent leaves the ellipses of the points' size.
fn refined(start: Parameters, points: &[Vector2<f64>], spread: f64) -> Option<Parameters> {
    let cost = |e: &Parameters| points.iter().map(|p| sampson(e, p).powi(2)).sum::<f64>();
    let normal_equations = |e: &Parameters| {
        let (mut normal, mut gradient) = (SMatrix::<f64, 5, 5>::zeros(), Parameters::zeros());
        for p in points {
            let mut row = Parameters::zeros();
            for k in 0..5 {
                let h = 1e-6 * spread.max(e[k].abs());
                let (mut up, mut down) = (*e, *e);
                up[k] += h;
                down[k] -= h;
                row[k] = (sampson(&up, p) - sampson(&down, p)) / (2.0 * h);
            }
            normal += row * row.transpose();
            gradient += row * sampson(e, p);
        }
        (normal, gradient)
    };
    let e = descend(start, REFINE_ITERATIONS, cost, normal_equations);
    let sane = e.iter().all(|v| v.is_finite()) && (e[2].abs().max(e[3].abs()) <= MAX_SEMI_AXIS_SPREADS * spread);
    sane.then(|| Parameters::new(e[0], e[1], e[2].abs(), e[3].abs(), e[4]))
}

/// The ellipse through `points` (at least 6), when one is defined: the algebraic fit, refined
/// (see the module documentation; the algebraic one where the refinement runs off).
pub(crate) fn fit_ellipse(points: &[Vector2<f64>]) -> Option<Ellipse> {
    if points.len() < 6 {
        return None;
    }
    // Centred and scaled to unit RMS radius, so that the scatter matrices are well conditioned.
    let origin = points.iter().sum::<Vector2<f64>>() / points.len() as f64;
    let scale = (points.iter().map(|p| (p - origin).norm_squared()).sum::<f64>() / points.len() as f64).sqrt();
    if !(scale.is_finite() && scale > 0.0) {
        return None;
    }
    let (mut s1, mut s2, mut s3) = (Matrix3::zeros(), Matrix3::zeros(), Matrix3::zeros());
    for p in points {
        let q = (p - origin) / scale;
        let quadratic = Vector3::new(q.x * q.x, q.x * q.y, q.y * q.y);
        let linear = Vector3::new(q.x, q.y, 1.0);
        s1 += quadratic * quadratic.transpose();
        s2 += quadratic * linear.transpose();
        s3 += linear * linear.transpose();
    }
    let t = -(s3.try_inverse()? * s2.transpose());
    let m = s1 + s2 * t;
    // The constraint matrix's inverse applied to m: rows (m₂ / 2, −m₁, m₀ / 2).
    let reduced = Matrix3::from_rows(&[m.row(2) / 2.0, -m.row(1), m.row(0) / 2.0]);
    let quadratic = reduced
        .complex_eigenvalues()
        .iter()
        .filter(|l| l.im.abs() <= 1e-9 * l.re.abs().max(1.0))
        .filter_map(|l| null_vector(&(reduced - Matrix3::identity() * l.re)))
        .find(|v| 4.0 * v.x * v.z - v.y * v.y > 0.0)?;
    let linear = t * quadratic;
    let conic = [quadratic.x, quadratic.y, quadratic.z, linear.x, linear.y, linear.z];
    let [a, b, c, d, e, f] = conic;
    let centre = Matrix2::new(2.0 * a, b, b, 2.0 * c).try_inverse()? * Vector2::new(-d, -e);
    // (q − centre)ᵀ A (q − centre) = −(the conic's value at the centre): the semi-axes and turn.
    let at_centre = a * centre.x * centre.x + b * centre.x * centre.y + c * centre.y * centre.y + d * centre.x + e * centre.y + f;
    let eigen = Matrix2::new(a, b / 2.0, b / 2.0, c).symmetric_eigen();
    let semi_axes = eigen.eigenvalues.map(|l| (-at_centre / l).sqrt());
    let turn = eigen.eigenvectors[(1, 0)].atan2(eigen.eigenvectors[(0, 0)]);
    let start = Parameters::new(origin.x + centre.x * scale, origin.y + centre.y * scale, semi_axes.x * scale, semi_axes.y * scale, turn);
    if !start.iter().all(|v| v.is_finite()) {
        return None;
    }
    let e = refined(start, points, scale).unwrap_or(start);
    Some(Ellipse(e))
}

/// A unit vector `v` with `m v` = 0 for a rank-2 matrix: the longest cross product of two rows.
fn null_vector(m: &Matrix3<f64>) -> Option<Vector3<f64>> {
    let rows = [m.row(0).transpose(), m.row(1).transpose(), m.row(2).transpose()];
    let v = [rows[0].cross(&rows[1]), rows[0].cross(&rows[2]), rows[1].cross(&rows[2])]
        .into_iter()
        .max_by(|a, b| a.norm().total_cmp(&b.norm()))?;
    (v.norm() > 0.0).then(|| v.normalize())
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::{Rng, SeedableRng};
    use rand_chacha::ChaCha8Rng;

    /// Points of the ellipse with semi-axes `a` ≥ `b` about `centre`, its major axis at `turn`
    /// (radians), over the angles `from` to `to` (radians, in its own frame).
    fn arc(centre: Vector2<f64>, (a, b): (f64, f64), turn: f64, (from, to): (f64, f64)) -> Vec<Vector2<f64>> {
        let (s, c) = turn.sin_cos();
        (0..=60)
            .map(|k| {
                let t = from + (to - from) * f64::from(k) / 60.0;
                let (x, y) = (a * t.cos(), b * t.sin());
                centre + Vector2::new(c * x - s * y, s * x + c * y)
            })
            .collect()
    }

    #[test]
    fn the_front_half_of_an_oval_gives_its_centre_and_its_hidden_half() {
        let centre = Vector2::new(0.01, -0.02);
        // The mustard bottle's cross-section, 95 by 58 mm, turned 40°: the half a camera sees.
        let e = fit_ellipse(&arc(centre, (0.0475, 0.029), 0.7, (-1.2, 1.9))).unwrap();
        assert!((e.centre() - centre).norm() < 1e-9, "{:?}", e.centre());
        assert!(arc(centre, (0.0475, 0.029), 0.7, (2.0, 4.0)).iter().all(|p| e.distance(p) < 1e-9), "the hidden half is on it");
        // 1 cm beyond the end of the major axis.
        let off = centre + Vector2::new(0.7f64.cos(), 0.7f64.sin()) * 0.0575;
        assert!((e.distance(&off) - 0.01).abs() < 0.002, "a point 1 cm off reads {}", e.distance(&off));
    }

    #[test]
    fn an_arc_of_a_circle_fits_that_circle() {
        let e = fit_ellipse(&arc(Vector2::new(0.3, 0.1), (0.033, 0.033), 0.0, (0.5, 3.5))).unwrap();
        assert!((e.centre() - Vector2::new(0.3, 0.1)).norm() < 1e-9, "{e:?}");
        assert!(arc(Vector2::new(0.3, 0.1), (0.033, 0.033), 0.0, (3.6, 6.7)).iter().all(|p| e.distance(p) < 1e-9));
    }

    #[test]
    fn noise_moves_the_centre_of_a_half_oval_by_little() {
        // 1 mm of deterministic jitter across the arc.
        let centre = Vector2::new(-0.05, 0.02);
        let mut points = arc(centre, (0.0475, 0.029), 2.0, (0.0, 3.3));
        for (k, p) in points.iter_mut().enumerate() {
            *p += (*p - centre).normalize() * 0.001 * (k as f64 * 2.4).sin();
        }
        let e = fit_ellipse(&points).unwrap();
        assert!((e.centre() - centre).norm() < 0.004, "{:?}", e.centre() - centre);
    }

    /// The algebraic fit alone put the centre of a noisy seen part of an oval a median 4.3 mm
    /// toward the camera.
    #[test]
    fn regression_the_centre_of_a_noisy_seen_oval_is_not_pulled_toward_the_camera() {
        let centre = Vector2::new(0.02, -0.01);
        let mut errors: Vec<f64> = (0..20u64)
            .map(|seed| {
                let mut rng = ChaCha8Rng::seed_from_u64(seed);
                let turn = rng.random_range(0.0..std::f64::consts::PI);
                // 300 points of a 150° arc facing a camera on −x, 0.5 mm of noise across it.
                let points: Vec<_> = (0..300)
                    .map(|_| {
                        let t = std::f64::consts::PI + rng.random_range(-75f64..75.0).to_radians();
                        let p = arc(centre, (0.0475, 0.029), turn, (t, t))[0];
                        // The sum of four uniform draws, σ = 0.5 mm.
                        let noise: f64 = (0..4).map(|_| rng.random_range(-0.000435..0.000435)).sum();
                        p + (p - centre).normalize() * noise
                    })
                    .collect();
                (fit_ellipse(&points).unwrap().centre() - centre).norm()
            })
            .collect();
        errors.sort_by(f64::total_cmp);
        assert!(errors[10] < 0.002, "the centre a median {:.2} mm off", errors[10] * 1e3);
    }

    #[test]
    fn too_few_or_collinear_points_fit_no_ellipse() {
        let line: Vec<_> = (0..10).map(|k| Vector2::new(f64::from(k), 2.0 * f64::from(k))).collect();
        assert!(fit_ellipse(&line).is_none());
        assert!(fit_ellipse(&line[..5]).is_none());
    }
}
