//! What a depth camera's cloud needs before detection: outliers removed, and the sensor's noise
//! smoothed away when there is noise to smooth.
//!
//! 1. **Outliers.** A point whose mean distance to its [`OUTLIER_NEIGHBOURS`] nearest neighbours
//!    exceeds [`OUTLIER_FACTOR`] × the cloud's median of that distance is dropped (a statistical
//!    outlier filter made robust: the median does not move with the outliers' share, and a
//!    surface point must sit in a region ~9× sparser than the cloud's typical one to go).
//! 2. **Noise estimate.** σ̂ is the median, over every [`NOISE_STRIDE`]-th point, of the standard
//!    deviation of its neighbours about their plane: first its [`NOISE_NEIGHBOURS`] nearest, then
//!    those within [`NOISE_RADIUS_SIGMAS`] σ̂, refined a few times. On a clean sampled surface
//!    this is the curvature's sagitta over a few millimetres (≈ 0.1 mm on a 1 cm handle); with
//!    Gaussian noise of σ per coordinate it approaches σ.
//! 3. **Smoothing** only when σ̂ > [`SMOOTH_ABOVE`]: each point is projected onto the plane
//!    fitted to its neighbours within [`SMOOTH_RADIUS_SIGMAS`] σ̂ (at least
//!    [`NOISE_NEIGHBOURS`], at most [`SMOOTH_MAX_NEIGHBOURS`]), twice — a first-order moving
//!    least-squares projection, which thins a noisy shell back to a surface so that the voxel
//!    grid and the normals see what a clean scan would. The normals of a smoothed cloud are
//!    fitted over the same neighbourhoods. A clean cloud is left as it is.
//!
//! Every neighbourhood of a radius spans that radius however dense the cloud is: where more
//! than [`SMOOTH_MAX_NEIGHBOURS`] points lie in it, an even spread of that many over the
//! distances is used, not the nearest (which would span a radius shrinking with the density, and
//! read a dense scan's noise as a fraction of what it is).
//!
//! A cloud of more than [`MAX_CLEANED_POINTS`] is first thinned evenly to that many (every
//! n/[`MAX_CLEANED_POINTS`]-th point in file order), so that cleaning costs the same for a 5 M-point
//! scan as for a 250 000-point one: the stages after it need far fewer (a 50³ grid, 1024 planner
//! points), and 250 000 points on the largest object of the ten classes are still several per
//! square millimetre.

use crate::neighbours::{local_plane, NeighbourGrid};
use affgrasp_geometry::Point;
use rayon::prelude::*;
use serde::Serialize;

/// Neighbours whose mean distance decides whether a point is an outlier.
pub const OUTLIER_NEIGHBOURS: usize = 16;
/// A point is an outlier beyond this multiple of the median mean-neighbour distance.
pub const OUTLIER_FACTOR: f64 = 3.0;
/// Neighbours of a plane fit for the noise estimate.
pub const NOISE_NEIGHBOURS: usize = 16;
/// Every how many points the noise is sampled.
pub const NOISE_STRIDE: usize = 7;
/// Radius of the noise estimate's refined neighbourhoods, in units of the previous σ̂.
pub const NOISE_RADIUS_SIGMAS: f64 = 4.0;
/// Refinements of the noise estimate.
const NOISE_REFINEMENTS: usize = 4;
/// Noise (metres) above which the cloud is smoothed.
pub const SMOOTH_ABOVE: f64 = 0.4e-3;
/// Radius of the smoothing neighbourhoods in units of σ̂.
pub const SMOOTH_RADIUS_SIGMAS: f64 = 3.0;
/// At most this many neighbours per plane fit (an even spread of those within the radius).
pub const SMOOTH_MAX_NEIGHBOURS: usize = 128;
/// Smoothing passes.
const SMOOTH_PASSES: usize = 2;
/// Larger clouds are thinned evenly to this many points before cleaning.
pub const MAX_CLEANED_POINTS: usize = 250_000;

/// What cleaning did to a cloud (reported in the grasp document).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct CloudCleaning {
    /// Points given.
    pub points_in: usize,
    /// The number the cloud was thinned to before cleaning, when it had more than
    /// [`MAX_CLEANED_POINTS`] (`None`: every point was cleaned).
    pub thinned_to: Option<usize>,
    /// Points dropped as outliers.
    pub outliers_removed: usize,
    /// σ̂, the noise estimated on what was kept (millimetres).
    pub noise_estimate_mm: f64,
    /// Whether the points were smoothed (σ̂ above [`SMOOTH_ABOVE`]).
    pub smoothed: bool,
}

/// A cleaned cloud: the points kept (smoothed when noisy), the index of each in the input, and
/// the report.
pub(crate) struct Cleaned {
    pub(crate) points: Vec<Point>,
    /// The radius the normals of a smoothed cloud are fitted over (`None`: not smoothed).
    pub(crate) normal_radius: Option<f64>,
    pub(crate) kept: Vec<usize>,
    pub(crate) report: CloudCleaning,
}

/// Cleans `points` (finite, at least one) as the module documentation says.
pub(crate) fn clean_cloud(points: &[Point]) -> Cleaned {
    clean_at_most(points, MAX_CLEANED_POINTS)
}

/// [`clean_cloud`], thinning to `max_points` first.
fn clean_at_most(points: &[Point], max_points: usize) -> Cleaned {
    let chosen = evenly_thinned(points.len(), max_points);
    let thinned: Vec<Point> = chosen.iter().map(|&i| points[i]).collect();
    let kept_of_thinned = without_outliers(&thinned);
    let mut cleaned: Vec<Point> = kept_of_thinned.iter().map(|&i| thinned[i]).collect();
    let kept: Vec<usize> = kept_of_thinned.iter().map(|&i| chosen[i]).collect();
    let sigma = noise_estimate(&cleaned);
    let smoothed = sigma > SMOOTH_ABOVE;
    if smoothed {
        for _ in 0..SMOOTH_PASSES {
            cleaned = smooth(&cleaned, SMOOTH_RADIUS_SIGMAS * sigma);
        }
    }
    let report = CloudCleaning {
        points_in: points.len(),
        thinned_to: (thinned.len() < points.len()).then_some(thinned.len()),
        outliers_removed: thinned.len() - kept.len(),
        noise_estimate_mm: sigma * 1e3,
        smoothed,
    };
    Cleaned { points: cleaned, normal_radius: smoothed.then_some(SMOOTH_RADIUS_SIGMAS * sigma), kept, report }
}

/// Indices of `max_points` of `n` points spread evenly over them in order (all when `n` is no more).
fn evenly_thinned(n: usize, max_points: usize) -> Vec<usize> {
    if n <= max_points {
        return (0..n).collect();
    }
    (0..max_points).map(|i| i * n / max_points).collect()
}

/// Indices of the points that are not outliers, in order.
fn without_outliers(points: &[Point]) -> Vec<usize> {
    if points.len() <= OUTLIER_NEIGHBOURS {
        return (0..points.len()).collect();
    }
    let grid = NeighbourGrid::new(points);
    let mean_distance: Vec<f64> = points
        .par_iter()
        .map(|p| {
            let near = grid.nearest(p, OUTLIER_NEIGHBOURS + 1);
            near.iter().map(|&i| (points[i] - p).norm()).sum::<f64>() / OUTLIER_NEIGHBOURS as f64
        })
        .collect();
    let mut sorted = mean_distance.clone();
    sorted.sort_by(f64::total_cmp);
    let limit = OUTLIER_FACTOR * sorted[sorted.len() / 2];
    (0..points.len()).filter(|&i| mean_distance[i] <= limit).collect()
}

/// σ̂: the median spread of the points' neighbourhoods about their planes (metres), refined
/// [`NOISE_REFINEMENTS`] times with neighbourhoods of radius [`NOISE_RADIUS_SIGMAS`] σ̂ — the
/// 16 nearest neighbours of a noisy cloud lie within less than σ of a point, where the spread
/// underestimates σ.
fn noise_estimate(points: &[Point]) -> f64 {
    if points.len() < NOISE_NEIGHBOURS {
        return 0.0;
    }
    let grid = NeighbourGrid::new(points);
    let median_spread = |radius: f64| {
        let mut spreads: Vec<f64> = points
            .par_iter()
            .step_by(NOISE_STRIDE)
            .map(|p| local_plane(points, &grid.within(p, radius, NOISE_NEIGHBOURS, SMOOTH_MAX_NEIGHBOURS)).spread)
            .collect();
        spreads.sort_by(f64::total_cmp);
        spreads[spreads.len() / 2]
    };
    let mut sigma = median_spread(0.0);
    for _ in 0..NOISE_REFINEMENTS {
        sigma = median_spread(NOISE_RADIUS_SIGMAS * sigma);
    }
    sigma
}

/// Each point projected onto the plane of its neighbours within `radius`.
fn smooth(points: &[Point], radius: f64) -> Vec<Point> {
    let grid = NeighbourGrid::new(points);
    points
        .par_iter()
        .map(|p| {
            let plane = local_plane(points, &grid.within(p, radius, NOISE_NEIGHBOURS, SMOOTH_MAX_NEIGHBOURS));
            p - plane.normal * plane.normal.dot(&(p - plane.centroid))
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;
    use affgrasp_geometry::Vector;
    use rand::{Rng, SeedableRng};
    use rand_chacha::ChaCha8Rng;

    /// `n` points on a sphere of radius `r` (seeded), with their true normals.
    fn sphere(n: usize, r: f64, seed: u64) -> (Vec<Point>, Vec<Vector>) {
        let mut rng = ChaCha8Rng::seed_from_u64(seed);
        let normals: Vec<Vector> = (0..n)
            .map(|_| {
                let z: f64 = rng.random_range(-1.0..1.0);
                let phi: f64 = rng.random_range(0.0..std::f64::consts::TAU);
                let s = (1.0 - z * z).sqrt();
                Vector::new(s * phi.cos(), s * phi.sin(), z)
            })
            .collect();
        (normals.iter().map(|n| Point::from(n * r)).collect(), normals)
    }

    fn noisy(points: &[Point], sigma: f64, seed: u64) -> Vec<Point> {
        let mut rng = ChaCha8Rng::seed_from_u64(seed);
        let gauss = rand_distr::Normal::new(0.0, sigma).unwrap();
        points.iter().map(|p| p + Vector::from_fn(|_, _| rand_distr::Distribution::sample(&gauss, &mut rng))).collect()
    }

    fn rms_off_sphere(points: &[Point], r: f64) -> f64 {
        (points.iter().map(|p| (p.coords.norm() - r).powi(2)).sum::<f64>() / points.len() as f64).sqrt()
    }

    #[test]
    fn a_cloud_above_the_limit_is_thinned_evenly_then_cleaned_with_indices_into_the_input() {
        assert_eq!(evenly_thinned(10, 4), vec![0, 2, 5, 7]);
        assert_eq!(evenly_thinned(3, 4), vec![0, 1, 2]);
        let (clean, _) = sphere(20_000, 0.04, 6);
        let seen = noisy(&clean, 2e-3, 7);
        let c = clean_at_most(&seen, 5_000);
        assert_eq!(c.report.thinned_to, Some(5_000));
        assert_eq!(c.report.points_in, 20_000);
        assert_eq!(c.points.len(), c.kept.len());
        assert_eq!(c.kept.len() + c.report.outliers_removed, 5_000);
        assert!(c.kept.windows(2).all(|w| w[0] < w[1]) && c.kept.iter().all(|&i| i < 20_000));
        assert!(c.report.smoothed && (c.report.noise_estimate_mm - 2.0).abs() < 0.6, "{:?}", c.report);
        assert!(rms_off_sphere(&c.points, 0.04) < rms_off_sphere(&seen, 0.04) / 2.0);
    }

    #[test]
    fn a_clean_cloud_is_left_as_it_is() {
        let (points, _) = sphere(20_000, 0.04, 1);
        let c = clean_cloud(&points);
        assert!(!c.report.smoothed, "{:?}", c.report);
        assert!(c.report.noise_estimate_mm < 0.2, "{:?}", c.report);
        assert!(c.report.outliers_removed <= 20, "{:?}", c.report);
        assert_eq!(c.report.thinned_to, None);
        assert!(c.kept.iter().all(|&i| c.points.contains(&points[i])));
    }

    #[test]
    fn two_millimetres_of_noise_are_estimated_and_smoothed_to_under_a_third() {
        let (clean, _) = sphere(20_000, 0.04, 2);
        let seen = noisy(&clean, 2e-3, 3);
        let c = clean_cloud(&seen);
        assert!((c.report.noise_estimate_mm - 2.0).abs() < 0.6, "{:?}", c.report);
        assert!(c.report.smoothed);
        let before = rms_off_sphere(&seen, 0.04);
        let after = rms_off_sphere(&c.points, 0.04);
        assert!(after < before / 3.0, "rms off the sphere {before} → {after}");
    }

    /// Regression: the neighbourhoods were the 128 nearest points, whose extent shrinks as the
    /// cloud gets denser; 4 mm of noise read as 2.0 mm on a 60 000-point sphere and as 2.7 mm
    /// on a 20 000-point one, and a 100 000-point scan's smoothing left 2.5 of the 4 mm.
    #[test]
    fn regression_the_noise_estimate_and_the_smoothing_do_not_weaken_as_the_cloud_gets_denser() {
        let cleaned = |n: usize| {
            let (clean, _) = sphere(n, 0.04, 10);
            let seen = noisy(&clean, 4e-3, 11);
            let c = clean_cloud(&seen);
            (c.report.noise_estimate_mm, rms_off_sphere(&seen, 0.04), rms_off_sphere(&c.points, 0.04))
        };
        let (sparse, _, _) = cleaned(20_000);
        let (dense, before, after) = cleaned(60_000);
        assert!(dense > 0.8 * sparse && dense > 2.5, "σ̂ {sparse:.2} mm on 20 000 points, {dense:.2} mm on 60 000");
        assert!(after < before / 3.0, "rms off the sphere {before} → {after} on 60 000 points");
    }

    #[test]
    fn outliers_in_the_box_around_the_object_are_removed_and_the_surface_kept() {
        let (mut points, _) = sphere(20_000, 0.04, 4);
        let mut rng = ChaCha8Rng::seed_from_u64(5);
        for _ in 0..1000 {
            let p = Point::new(rng.random_range(-0.06..0.06), rng.random_range(-0.06..0.06), rng.random_range(-0.06..0.06));
            // Only those clearly off the surface count as outliers to find.
            if (p.coords.norm() - 0.04).abs() > 0.008 {
                points.push(p);
            }
        }
        let outliers = points.len() - 20_000;
        let c = clean_cloud(&points);
        let surface_kept = c.kept.iter().filter(|&&i| i < 20_000).count();
        let outliers_kept = c.kept.len() - surface_kept;
        assert!(outliers_kept * 20 <= outliers, "{outliers_kept} of {outliers} outliers kept");
        assert!(surface_kept >= 19_900, "{surface_kept} of 20000 surface points kept");
    }

    /// Mean angle (degrees) between the normals estimated on `points` and the true normal of the
    /// input point each came from.
    fn normal_error_deg(points: &[Point], kept: &[usize], truth: &[Vector], radius: f64) -> f64 {
        let normals = crate::normals::normals_within(points, None, radius).unwrap();
        normals.iter().zip(kept).map(|(n, &i)| n.angle(&truth[i]).to_degrees()).sum::<f64>() / normals.len() as f64
    }

    #[test]
    fn normals_of_a_sphere_with_two_millimetres_of_noise_come_within_ten_degrees_once_cleaned() {
        let (clean, truth) = sphere(20_000, 0.04, 8);
        let seen = noisy(&clean, 2e-3, 9);
        let identity: Vec<usize> = (0..seen.len()).collect();
        let raw = normal_error_deg(&seen, &identity, &truth, 0.0);
        let c = clean_cloud(&seen);
        let cleaned = normal_error_deg(&c.points, &c.kept, &truth, c.normal_radius.unwrap());
        assert!(cleaned < 10.0 && cleaned < raw / 2.0, "mean normal error {raw:.1}° raw → {cleaned:.1}° cleaned");
        let exact = normal_error_deg(&clean, &identity, &truth, 0.0);
        assert!(exact < 2.0, "on the clean sphere {exact:.2}°");
    }

    #[test]
    fn cleaning_is_deterministic() {
        let (clean, _) = sphere(5_000, 0.03, 6);
        let seen = noisy(&clean, 1e-3, 7);
        let (a, b) = (clean_cloud(&seen), clean_cloud(&seen));
        assert_eq!((a.points, a.kept, a.report), (b.points, b.kept, b.report));
    }
}
