//! Normals for clouds that come without them: a plane fitted to each point's neighbours.

use crate::PipelineError;
use affgrasp_geometry::{Point, Vector};
use nalgebra::{Matrix3, SymmetricEigen};
use std::collections::HashMap;

/// Neighbours per plane fit: enough for a stable fit on noisy scans, few enough to stay local.
const NEIGHBOURS: usize = 16;

/// Unit normals of `points` by principal component analysis of each point's `NEIGHBOURS` nearest
/// neighbours (the eigenvector of the smallest eigenvalue of their covariance), turned towards
/// `viewpoint` when the camera is known, else away from the cloud's centroid. Fails on fewer
/// than 4 points or on a non-finite coordinate.
pub fn estimate_normals(points: &[Point], viewpoint: Option<&Point>) -> Result<Vec<Vector>, PipelineError> {
    if points.len() < 4 {
        return Err(PipelineError::Points { reason: format!("need at least 4 points to estimate normals, got {}", points.len()) });
    }
    if let Some(i) = points.iter().position(|p| !p.coords.iter().all(|c| c.is_finite())) {
        return Err(PipelineError::Points { reason: format!("point {i} has a non-finite coordinate") });
    }
    let centroid = Point::from(points.iter().map(|p| p.coords).sum::<Vector>() / points.len() as f64);
    let grid = NeighbourGrid::new(points);
    Ok(points
        .iter()
        .map(|p| {
            let near = grid.nearest(points, p, NEIGHBOURS);
            let mean = near.iter().map(|&i| points[i].coords).sum::<Vector>() / near.len() as f64;
            let mut cov = Matrix3::zeros();
            for &i in &near {
                let d = points[i].coords - mean;
                cov += d * d.transpose();
            }
            let eig = SymmetricEigen::new(cov);
            let k = eig.eigenvalues.imin();
            let mut n: Vector = eig.eigenvectors.column(k).into_owned();
            if n.norm() < 1e-12 {
                n = Vector::z();
            }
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

/// A uniform hash grid over the points for nearest-neighbour queries.
struct NeighbourGrid {
    cell: f64,
    cells: HashMap<[i64; 3], Vec<usize>>,
}

impl NeighbourGrid {
    fn new(points: &[Point]) -> Self {
        let (lo, hi) = points.iter().fold((points[0], points[0]), |(lo, hi), p| (lo.inf(p), hi.sup(p)));
        let extent = (hi - lo).max().max(1e-9);
        // About NEIGHBOURS points per cell for a surface: cells ~ points / NEIGHBOURS over the
        // bounding box's largest face.
        let cell = extent / ((points.len() as f64 / NEIGHBOURS as f64).sqrt().max(1.0));
        let mut cells: HashMap<[i64; 3], Vec<usize>> = HashMap::new();
        for (i, p) in points.iter().enumerate() {
            cells.entry(Self::key(cell, p)).or_default().push(i);
        }
        NeighbourGrid { cell, cells }
    }

    fn key(cell: f64, p: &Point) -> [i64; 3] {
        [(p.x / cell).floor() as i64, (p.y / cell).floor() as i64, (p.z / cell).floor() as i64]
    }

    /// The `k` nearest points to `p` (itself included), searching rings of cells outwards until
    /// the k-th distance is inside the searched box. Ties break by index (deterministic).
    fn nearest(&self, points: &[Point], p: &Point, k: usize) -> Vec<usize> {
        let k = k.min(points.len());
        let c = Self::key(self.cell, p);
        let mut found: Vec<(f64, usize)> = Vec::new();
        let mut ring = 0i64;
        loop {
            for dx in -ring..=ring {
                for dy in -ring..=ring {
                    for dz in -ring..=ring {
                        if dx.abs().max(dy.abs()).max(dz.abs()) != ring {
                            continue;
                        }
                        if let Some(ids) = self.cells.get(&[c[0] + dx, c[1] + dy, c[2] + dz]) {
                            found.extend(ids.iter().map(|&i| ((points[i] - p).norm_squared(), i)));
                        }
                    }
                }
            }
            found.sort_by(|a, b| a.0.total_cmp(&b.0).then(a.1.cmp(&b.1)));
            let covered = ring as f64 * self.cell;
            if found.len() >= k && found[k - 1].0.sqrt() <= covered || found.len() == points.len() {
                return found.iter().take(k).map(|&(_, i)| i).collect();
            }
            ring += 1;
        }
    }
}
