//! The table: the largest level plane of the scene, found by RANSAC and refined by least
//! squares on its inliers.

use crate::SceneError;
use affgrasp_geometry::{Point, Vector};
use nalgebra::{Matrix3, SymmetricEigen};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

/// How the table is searched for.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PlaneParams {
    /// A point this close to a plane lies on it (metres): a few σ of a depth camera's noise at
    /// arm's length.
    pub threshold_m: f64,
    /// Random three-point hypotheses tried.
    pub iterations: usize,
    /// Hypotheses whose normal is further than this from the world's +z are not tables (degrees).
    pub candidate_tilt_deg: f64,
    /// The refined table may be tilted at most this much from level, else the camera pose is
    /// wrong (degrees).
    pub max_tilt_deg: f64,
    /// The table holds at least this share of the scene's points.
    pub min_fraction: f64,
}

impl Default for PlaneParams {
    fn default() -> Self {
        PlaneParams { threshold_m: 0.005, iterations: 400, candidate_tilt_deg: 30.0, max_tilt_deg: 5.0, min_fraction: 0.1 }
    }
}

/// The table plane: n·p = `offset` with n the unit normal pointing up.
#[derive(Debug, Clone, PartialEq)]
pub struct TablePlane {
    /// Unit normal, n·z > 0.
    pub normal: Vector,
    /// n·p of the plane's points (metres).
    pub offset: f64,
    /// Indices of the scene points on it.
    pub inliers: Vec<usize>,
    /// Root-mean-square distance of the inliers from it (metres): the sensor's noise there.
    pub rms_m: f64,
}

impl TablePlane {
    /// Signed height of `p` above the plane (metres).
    pub fn height(&self, p: &Point) -> f64 {
        self.normal.dot(&p.coords) - self.offset
    }

    /// The plane's height at world (x, y) (metres).
    pub fn z_at(&self, x: f64, y: f64) -> f64 {
        (self.offset - self.normal.x * x - self.normal.y * y) / self.normal.z
    }

    /// Angle between the normal and +z (degrees).
    pub fn tilt_deg(&self) -> f64 {
        self.normal.z.clamp(-1.0, 1.0).acos().to_degrees()
    }
}

/// Stride of the points on which hypotheses are scored (all points decide the final inliers).
const SCORE_STRIDE: usize = 4;

/// The table of `points` (world frame, z up). Deterministic in `seed`.
pub fn find_table(points: &[Point], params: &PlaneParams, seed: u64) -> Result<TablePlane, SceneError> {
    check(params)?;
    if points.len() < 3 {
        return Err(SceneError::NoTable { inliers: 0, points: points.len(), needed: 3 });
    }
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let cos_candidate = params.candidate_tilt_deg.to_radians().cos();
    let scored: Vec<&Point> = points.iter().step_by(SCORE_STRIDE).collect();
    let mut best: Option<(usize, Vector, f64)> = None;
    for _ in 0..params.iterations {
        let [a, b, c] = [0; 3].map(|_| points[rng.random_range(0..points.len())]);
        let Some(mut n) = (b - a).cross(&(c - a)).try_normalize(1e-12) else { continue };
        if n.z < 0.0 {
            n = -n;
        }
        if n.z < cos_candidate {
            continue;
        }
        let d = n.dot(&a.coords);
        let count = scored.iter().filter(|p| (n.dot(&p.coords) - d).abs() <= params.threshold_m).count();
        if best.is_none_or(|(k, _, _)| count > k) {
            best = Some((count, n, d));
        }
    }
    let Some((_, mut n, mut d)) = best else {
        return Err(SceneError::NoTable { inliers: 0, points: points.len(), needed: needed(points.len(), params) });
    };
    let mut inliers = Vec::new();
    for _ in 0..3 {
        inliers = (0..points.len()).filter(|&i| (n.dot(&points[i].coords) - d).abs() <= params.threshold_m).collect();
        if inliers.len() < 3 {
            break;
        }
        (n, d) = least_squares_plane(points, &inliers);
    }
    let need = needed(points.len(), params);
    if inliers.len() < need {
        return Err(SceneError::NoTable { inliers: inliers.len(), points: points.len(), needed: need });
    }
    let rms_m = (inliers.iter().map(|&i| (n.dot(&points[i].coords) - d).powi(2)).sum::<f64>() / inliers.len() as f64).sqrt();
    let plane = TablePlane { normal: n, offset: d, inliers, rms_m };
    if plane.tilt_deg() > params.max_tilt_deg {
        return Err(SceneError::TableTilted { tilt_deg: plane.tilt_deg(), max_deg: params.max_tilt_deg });
    }
    Ok(plane)
}

fn needed(points: usize, params: &PlaneParams) -> usize {
    ((points as f64 * params.min_fraction).ceil() as usize).max(3)
}

fn check(params: &PlaneParams) -> Result<(), SceneError> {
    let bad = |reason: String| Err(SceneError::Invalid { name: "plane parameters", reason });
    if !(params.threshold_m.is_finite() && params.threshold_m > 0.0) {
        return bad(format!("threshold {} m must be positive", params.threshold_m));
    }
    if params.iterations == 0 {
        return bad("at least one RANSAC iteration is needed".into());
    }
    if !((0.0..90.0).contains(&params.candidate_tilt_deg) && (0.0..90.0).contains(&params.max_tilt_deg)) {
        return bad("tilts must lie in 0 … 90°".into());
    }
    if !(0.0..=1.0).contains(&params.min_fraction) {
        return bad(format!("table share {} is not in 0 … 1", params.min_fraction));
    }
    Ok(())
}

/// The plane through `ids` by principal component analysis, normal up.
fn least_squares_plane(points: &[Point], ids: &[usize]) -> (Vector, f64) {
    let mean = ids.iter().map(|&i| points[i].coords).sum::<Vector>() / ids.len() as f64;
    let mut cov = Matrix3::zeros();
    for &i in ids {
        let d = points[i].coords - mean;
        cov += d * d.transpose();
    }
    let eig = SymmetricEigen::new(cov);
    let mut n: Vector = eig.eigenvectors.column(eig.eigenvalues.imin()).into_owned();
    if n.z < 0.0 {
        n = -n;
    }
    let n = n.try_normalize(1e-12).unwrap_or_else(Vector::z);
    (n, n.dot(&mean))
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A noisy 1 m² table at height `z` and a box of points standing on it.
    fn scene(z: f64, seed: u64) -> Vec<Point> {
        let mut rng = ChaCha8Rng::seed_from_u64(seed);
        let mut points: Vec<Point> = (0..20_000)
            .map(|_| Point::new(rng.random_range(-0.5..0.5), rng.random_range(-0.5..0.5), z + rng.random_range(-0.002..0.002)))
            .collect();
        points.extend(
            (0..5_000).map(|_| Point::new(rng.random_range(0.0..0.1), rng.random_range(0.0..0.1), z + rng.random_range(0.01..0.2))),
        );
        points
    }

    #[test]
    fn the_table_is_found_at_its_height_with_its_points() {
        let points = scene(0.75, 1);
        let plane = find_table(&points, &PlaneParams::default(), 0).unwrap();
        assert!((plane.z_at(0.0, 0.0) - 0.75).abs() < 1e-3, "{plane:?}");
        assert!(plane.tilt_deg() < 0.5);
        assert!(plane.inliers.len() >= 19_900 && plane.inliers.iter().all(|&i| i < 20_000 || points[i].z < 0.755));
        assert_eq!(plane, find_table(&points, &PlaneParams::default(), 0).unwrap(), "same seed, same plane");
    }

    #[test]
    fn a_scene_without_a_level_plane_or_with_a_tilted_one_says_so() {
        let mut rng = ChaCha8Rng::seed_from_u64(2);
        let blob: Vec<Point> = (0..2000).map(|_| Point::new(rng.random(), rng.random(), rng.random())).collect();
        assert!(matches!(find_table(&blob, &PlaneParams::default(), 0), Err(SceneError::NoTable { .. })));
        // A table seen through a camera pose 10° off: its plane is tilted.
        let tilt = 10f64.to_radians();
        let tilted: Vec<Point> = scene(0.0, 3).iter().take(20_000).map(|p| Point::new(p.x, p.y, p.z + p.x * tilt.tan())).collect();
        assert!(matches!(find_table(&tilted, &PlaneParams::default(), 0), Err(SceneError::TableTilted { .. })));
    }
}
