//! A whole surface seen the way a real scan sees it: sparser, unevenly dense, with holes and
//! millimetres of noise. Real meshes and fused depth scans differ from a dense area-weighted
//! sample of a clean mesh in exactly these ways; training on such clouds (issue #18, item 2) is
//! meant to keep the networks' readings when the input is a scan rather than a generated object.
//!
//! From a seed, [`scan_like`] draws:
//! * the point count, uniform in [`ScanLike::points`] (a decimated or low-resolution scan);
//! * uneven density: each point kept with a probability rising linearly from
//!   [`ScanLike::min_keep`] to 1 along a random direction across the object (a scan that saw one
//!   side longer, or from nearer);
//! * holes: up to [`ScanLike::max_holes`] balls of radius uniform in [`ScanLike::hole_radius_m`]
//!   about random surface points, emptied (occlusions, dark or shiny patches);
//! * Gaussian noise of σ uniform in 0 … [`ScanLike::max_sigma_m`] on every coordinate (a
//!   consumer depth camera at arm's length: σ ≈ 1–3 mm).

use crate::{sample_surface, GeometryError, PointCloud, SurfaceSamples, TriMesh, Vector};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use rand_distr::{Distribution, StandardNormal};

/// The ranges the degradations are drawn from.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ScanLike {
    /// Points drawn on the surface before any is dropped: uniform in this range.
    pub points: [usize; 2],
    /// The keep probability at the sparse end of the density gradient.
    pub min_keep: f64,
    /// Holes cut: uniform in 0 ..= this.
    pub max_holes: usize,
    /// Hole radius (metres): uniform in this range.
    pub hole_radius_m: [f64; 2],
    /// Noise σ per coordinate (metres): uniform in 0 … this.
    pub max_sigma_m: f64,
}

impl Default for ScanLike {
    /// 5 000–30 000 points, density down to 30 % on one side, up to 3 holes of 1–2.5 cm, σ up to
    /// 2 mm (issue #18's "σ up to 2 mm").
    fn default() -> Self {
        ScanLike { points: [5_000, 30_000], min_keep: 0.3, max_holes: 3, hole_radius_m: [0.01, 0.025], max_sigma_m: 0.002 }
    }
}

impl ScanLike {
    fn check(&self) -> Result<(), GeometryError> {
        let bad = |name, reason: String| Err(GeometryError::Parameter { name, reason });
        let [p0, p1] = self.points;
        if !(1 <= p0 && p0 <= p1) {
            return bad("points", format!("[{p0}, {p1}] must be at least 1 and rising"));
        }
        if !(self.min_keep > 0.0 && self.min_keep <= 1.0) {
            return bad("min_keep", format!("{} must lie in (0, 1]", self.min_keep));
        }
        let [r0, r1] = self.hole_radius_m;
        if !(r0.is_finite() && r1.is_finite() && 0.0 <= r0 && r0 <= r1) {
            return bad("hole_radius_m", format!("[{r0}, {r1}] must be ≥ 0 and rising"));
        }
        if !(self.max_sigma_m.is_finite() && self.max_sigma_m >= 0.0) {
            return bad("max_sigma_m", format!("{} must be finite and ≥ 0", self.max_sigma_m));
        }
        Ok(())
    }
}

/// The scan-like cloud of `mesh` drawn from `seed`: its points (with the normal of the face each
/// was drawn from, before the noise) and those faces. Deterministic in `seed`. Fails when the
/// holes leave nothing, which the default ranges never do for an object larger than a few
/// centimetres.
pub fn scan_like(mesh: &TriMesh, scan: &ScanLike, seed: u64) -> Result<SurfaceSamples, GeometryError> {
    scan.check()?;
    let mut rng = ChaCha8Rng::seed_from_u64(seed ^ 0x5CA7_11CE);
    let [p0, p1] = scan.points;
    let count = rng.random_range(p0..=p1);
    let dense = sample_surface(mesh, count, seed)?;
    let points = dense.cloud.points();
    let normals = dense.cloud.normals().unwrap_or(&[]);
    // Density gradient along a random direction, over the cloud's extent along it.
    let direction = random_unit(&mut rng);
    let along: Vec<f64> = points.iter().map(|p| p.coords.dot(&direction)).collect();
    let (lo, hi) = along.iter().fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), &x| (a.min(x), b.max(x)));
    let span = (hi - lo).max(1e-9);
    let holes: Vec<(usize, f64)> = (0..rng.random_range(0..=scan.max_holes))
        .map(|_| {
            let [r0, r1] = scan.hole_radius_m;
            (rng.random_range(0..points.len()), r0 + (r1 - r0) * rng.random::<f64>())
        })
        .collect();
    let sigma = scan.max_sigma_m * rng.random::<f64>();
    let mut kept = Vec::new();
    let mut kept_normals = Vec::new();
    let mut faces = Vec::new();
    for (i, p) in points.iter().enumerate() {
        let keep = scan.min_keep + (1.0 - scan.min_keep) * (along[i] - lo) / span;
        let in_hole = holes.iter().any(|&(c, r)| (points[c] - p).norm_squared() < r * r);
        if rng.random::<f64>() >= keep || in_hole {
            continue;
        }
        let noise = Vector::new(gauss(&mut rng), gauss(&mut rng), gauss(&mut rng)) * sigma;
        kept.push(p + noise);
        kept_normals.push(normals[i]);
        faces.push(dense.faces[i]);
    }
    if kept.is_empty() {
        return Err(GeometryError::TooSmall { what: "scan-like cloud", count: 0, unit: "points", min: 1 });
    }
    Ok(SurfaceSamples { cloud: PointCloud::with_normals(kept, kept_normals)?, faces })
}

fn gauss(rng: &mut ChaCha8Rng) -> f64 {
    StandardNormal.sample(rng)
}

fn random_unit(rng: &mut ChaCha8Rng) -> Vector {
    let z: f64 = rng.random_range(-1.0..1.0);
    let phi: f64 = rng.random_range(0.0..std::f64::consts::TAU);
    let r = (1.0 - z * z).sqrt();
    Vector::new(r * phi.cos(), r * phi.sin(), z)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::test_shapes::cube;

    #[test]
    fn the_cloud_is_sparser_than_drawn_and_stays_within_the_noise_of_the_surface() {
        let mesh = cube(0.1);
        let scan = ScanLike::default();
        for seed in 0..8 {
            let s = scan_like(&mesh, &scan, seed).unwrap();
            let n = s.cloud.len();
            assert!(n < scan.points[1] && n > scan.points[0] / 10, "seed {seed}: {n} points");
            // Off a face of the box by at most ~5 σ of 2 mm along its normal.
            for p in s.cloud.points() {
                let off = p.coords.abs().max() - 0.05;
                assert!(off.abs() < 0.011, "seed {seed}: a point {off} m off the surface");
            }
            assert_eq!(s.faces.len(), n);
        }
    }

    #[test]
    fn the_same_seed_gives_the_same_cloud_and_another_seed_another() {
        let mesh = cube(0.08);
        let a = scan_like(&mesh, &ScanLike::default(), 5).unwrap();
        let b = scan_like(&mesh, &ScanLike::default(), 5).unwrap();
        let c = scan_like(&mesh, &ScanLike::default(), 6).unwrap();
        assert_eq!(a.cloud.points(), b.cloud.points());
        assert_ne!(a.cloud.points(), c.cloud.points());
    }

    #[test]
    fn no_degradation_is_the_dense_sample() {
        let mesh = cube(0.1);
        let exact = ScanLike { points: [2000, 2000], min_keep: 1.0, max_holes: 0, hole_radius_m: [0.0, 0.0], max_sigma_m: 0.0 };
        let s = scan_like(&mesh, &exact, 1).unwrap();
        assert_eq!(s.cloud.points(), sample_surface(&mesh, 2000, 1).unwrap().cloud.points());
    }

    #[test]
    fn bad_ranges_are_refused() {
        let mesh = cube(0.1);
        let bad = ScanLike { min_keep: 0.0, ..ScanLike::default() };
        assert!(matches!(scan_like(&mesh, &bad, 0), Err(GeometryError::Parameter { name: "min_keep", .. })));
        let bad = ScanLike { points: [10, 5], ..ScanLike::default() };
        assert!(matches!(scan_like(&mesh, &bad, 0), Err(GeometryError::Parameter { name: "points", .. })));
    }
}
