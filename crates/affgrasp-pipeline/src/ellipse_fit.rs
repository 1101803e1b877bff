//! The least-squares ellipse through 2-D points: the conic a x² + b xy + c y² + d x + e y + f = 0
//! nearest the points in the algebraic sense under 4ac − b² = 1, which makes it an ellipse
//! whatever the points (Fitzgibbon, Pilu and Fisher, *Direct least square fitting of ellipses*,
//! TPAMI 1999), solved in the numerically stable form of Halíř and Flusser (WSCG 1998). Fitted to
//! an arc it still closes the ellipse, so the seen front of an oval bottle gives its centre.

use nalgebra::{Matrix2, Matrix3, Vector2, Vector3};

/// An ellipse fitted by [`fit_ellipse`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct Ellipse {
    /// Its centre.
    pub centre: Vector2<f64>,
    /// The conic's coefficients (a, b, c, d, e, f) in the points' own coordinates moved to
    /// `origin` and divided by `scale`.
    conic: [f64; 6],
    origin: Vector2<f64>,
    scale: f64,
}

impl Ellipse {
    /// The point's distance from the ellipse to first order (the Sampson distance: the conic's
    /// value over its gradient's length).
    pub fn distance(&self, p: &Vector2<f64>) -> f64 {
        let q = (p - self.origin) / self.scale;
        let [a, b, c, d, e, f] = self.conic;
        let value = a * q.x * q.x + b * q.x * q.y + c * q.y * q.y + d * q.x + e * q.y + f;
        let gradient = Vector2::new(2.0 * a * q.x + b * q.y + d, b * q.x + 2.0 * c * q.y + e);
        self.scale * value.abs() / gradient.norm().max(f64::MIN_POSITIVE)
    }
}

/// The ellipse through `points` (at least 6), when one is defined.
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
    let [a, b, c, d, e, _] = conic;
    let centre = Matrix2::new(2.0 * a, b, b, 2.0 * c).try_inverse()? * Vector2::new(-d, -e);
    centre.iter().all(|v| v.is_finite()).then_some(Ellipse { centre: origin + centre * scale, conic, origin, scale })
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
        assert!((e.centre - centre).norm() < 1e-9, "{:?}", e.centre);
        assert!(arc(centre, (0.0475, 0.029), 0.7, (2.0, 4.0)).iter().all(|p| e.distance(p) < 1e-9), "the hidden half is on it");
        // 1 cm beyond the end of the major axis.
        let off = centre + Vector2::new(0.7f64.cos(), 0.7f64.sin()) * 0.0575;
        assert!((e.distance(&off) - 0.01).abs() < 0.002, "a point 1 cm off reads {}", e.distance(&off));
    }

    #[test]
    fn an_arc_of_a_circle_fits_that_circle() {
        let e = fit_ellipse(&arc(Vector2::new(0.3, 0.1), (0.033, 0.033), 0.0, (0.5, 3.5))).unwrap();
        assert!((e.centre - Vector2::new(0.3, 0.1)).norm() < 1e-9, "{e:?}");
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
        assert!((e.centre - centre).norm() < 0.004, "{:?}", e.centre - centre);
    }

    #[test]
    fn too_few_or_collinear_points_fit_no_ellipse() {
        let line: Vec<_> = (0..10).map(|k| Vector2::new(f64::from(k), 2.0 * f64::from(k))).collect();
        assert!(fit_ellipse(&line).is_none());
        assert!(fit_ellipse(&line[..5]).is_none());
    }
}
