//! Normals for clouds that come without them: a plane fitted to each point's neighbours.

use crate::neighbours::{local_plane, NeighbourGrid};
use crate::{PipelineError, SMOOTH_MAX_NEIGHBOURS};
use affgrasp_geometry::{Point, Vector};
use rayon::prelude::*;

/// Neighbours per plane fit: enough for a stable fit on noisy scans, few enough to stay local.
const NEIGHBOURS: usize = 16;

/// Unit normals of `points` by principal component analysis of each point's `NEIGHBOURS` nearest
/// neighbours (the eigenvector of the smallest eigenvalue of their covariance), turned towards
/// `viewpoint` when the camera is known, else away from the cloud's centroid. Fails on fewer
/// than 4 points or on a non-finite coordinate.
pub fn estimate_normals(points: &[Point], viewpoint: Option<&Point>) -> Result<Vec<Vector>, PipelineError> {
    normals_within(points, viewpoint, 0.0)
}

/// [`estimate_normals`] with each plane fitted to the neighbours within `radius` (at least the
/// `NEIGHBOURS` nearest, at most [`SMOOTH_MAX_NEIGHBOURS`] spread over the radius): wider planes
/// for a noisy cloud.
pub(crate) fn normals_within(points: &[Point], viewpoint: Option<&Point>, radius: f64) -> Result<Vec<Vector>, PipelineError> {
    if points.len() < 4 {
        return Err(PipelineError::Points { reason: format!("need at least 4 points to estimate normals, got {}", points.len()) });
    }
    if let Some(i) = points.iter().position(|p| !p.coords.iter().all(|c| c.is_finite())) {
        return Err(PipelineError::Points { reason: format!("point {i} has a non-finite coordinate") });
    }
    let centroid = Point::from(points.iter().map(|p| p.coords).sum::<Vector>() / points.len() as f64);
    let grid = NeighbourGrid::new(points);
    Ok(points
        .par_iter()
        .map(|p| {
            let mut n = local_plane(points, &grid.within(p, radius, NEIGHBOURS, SMOOTH_MAX_NEIGHBOURS)).normal;
            let outward = match viewpoint {
                Some(v) => v - p,
                None => p - centroid,
            };
            if n.dot(&outward) < 0.0 {
                n = -n;
            }
            n.normalize()
        })
        .collect())
}
