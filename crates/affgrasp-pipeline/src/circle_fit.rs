//! The circle nearest 2-D points in the geometric sense: the sum of the points' squared
//! distances from it least. Kåsa's algebraic fit (*A circle fitting procedure and its error
//! analysis*, IEEE TIM 1976) starts a Levenberg–Marquardt descent on those distances: on the
//! arc of a round body a camera sees, the algebraic circle is pulled small and its centre toward
//! the camera, as the algebraic ellipse is ([`crate::ellipse_fit`]), though less: 1.1 mm (the
//! median over 20 draws) on a 120° arc of a circle of 33 mm radius with 1 mm of noise, 0.3 mm
//! geometric.

use crate::levenberg_marquardt::descend;
use nalgebra::{Matrix2, Matrix3, Vector2, Vector3};

/// Levenberg–Marquardt steps of the descent.
const ITERATIONS: usize = 40;

/// The centre and radius of the geometric circle through `q` (at least 3 points), when defined.
pub(crate) fn fit_circle(q: &[Vector2<f64>]) -> Option<(Vector2<f64>, f64)> {
    if q.len() < 3 {
        return None;
    }
    let start = kasa_centre(q)?;
    let cost = |c: &Vector3<f64>| q.iter().map(|p| ((p - c.xy()).norm() - c.z).powi(2)).sum::<f64>();
    let normal_equations = |c: &Vector3<f64>| {
        let (mut normal, mut gradient) = (Matrix3::zeros(), Vector3::zeros());
        for p in q {
            let d = p - c.xy();
            let rho = d.norm().max(f64::MIN_POSITIVE);
            let row = Vector3::new(-d.x / rho, -d.y / rho, -1.0);
            normal += row * row.transpose();
            gradient += row * (rho - c.z);
        }
        (normal, gradient)
    };
    let mean_radius = q.iter().map(|p| (p - start).norm()).sum::<f64>() / q.len() as f64;
    let c = descend(Vector3::new(start.x, start.y, mean_radius), ITERATIONS, cost, normal_equations);
    (c.iter().all(|v| v.is_finite()) && c.z > 0.0).then(|| (c.xy(), c.z))
}

/// The centre of the least-squares circle through `q` (Kåsa's algebraic fit), when defined.
pub(crate) fn kasa_centre(q: &[Vector2<f64>]) -> Option<Vector2<f64>> {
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

#[cfg(test)]
mod tests {
    use super::*;
    use rand::{Rng, SeedableRng};
    use rand_chacha::ChaCha8Rng;

    /// 300 points of a 120° arc of a 33 mm circle about `centre`, facing a camera on −x, with
    /// 1 mm of noise along the radius (the sum of four uniform draws).
    fn noisy_arc(centre: Vector2<f64>, seed: u64) -> Vec<Vector2<f64>> {
        let mut rng = ChaCha8Rng::seed_from_u64(seed);
        (0..300)
            .map(|_| {
                let a = std::f64::consts::PI + rng.random_range(-60f64..60.0).to_radians();
                let noise: f64 = (0..4).map(|_| rng.random_range(-0.00087..0.00087)).sum();
                centre + Vector2::new(a.cos(), a.sin()) * (0.033 + noise)
            })
            .collect()
    }

    #[test]
    fn an_exact_arc_gives_its_circle() {
        let q: Vec<_> = (0..40)
            .map(|k| Vector2::new(0.2, -0.1) + Vector2::new((0.05 * f64::from(k)).cos(), (0.05 * f64::from(k)).sin()) * 0.05)
            .collect();
        let (c, r) = fit_circle(&q).unwrap();
        assert!((c - Vector2::new(0.2, -0.1)).norm() < 1e-9 && (r - 0.05).abs() < 1e-9, "{c:?} {r}");
    }

    /// The algebraic circle on a noisy seen arc had its centre a median 1.1 mm toward the camera
    /// (the geometric one 0.3 mm).
    #[test]
    fn regression_a_noisy_arcs_centre_is_not_pulled_toward_the_camera() {
        let centre = Vector2::new(0.01, 0.02);
        let (mut algebraic, mut geometric) = (Vec::new(), Vec::new());
        for seed in 0..20 {
            let q = noisy_arc(centre, seed);
            algebraic.push((kasa_centre(&q).unwrap() - centre).norm());
            geometric.push((fit_circle(&q).unwrap().0 - centre).norm());
        }
        let median = |v: &mut Vec<f64>| {
            v.sort_by(f64::total_cmp);
            v[v.len() / 2]
        };
        let (algebraic, geometric) = (median(&mut algebraic), median(&mut geometric));
        assert!(geometric < 0.0005, "the geometric centre a median {:.2} mm off", geometric * 1e3);
        assert!(geometric < algebraic / 2.0, "{:.2} mm against the algebraic {:.2} mm", geometric * 1e3, algebraic * 1e3);
    }

    #[test]
    fn too_few_or_collinear_points_fit_no_circle() {
        assert!(fit_circle(&[Vector2::new(0.0, 0.0), Vector2::new(1.0, 0.0)]).is_none());
        let line: Vec<_> = (0..10).map(|k| Vector2::new(f64::from(k), 2.0 * f64::from(k))).collect();
        assert!(fit_circle(&line).is_none());
    }
}
