//! Neighbourhoods of points in a cloud: a uniform hash grid for nearest-neighbour and radius
//! queries, and the plane fitted to a neighbourhood (normals, noise estimate, smoothing).

use affgrasp_geometry::{Point, Vector};
use nalgebra::{Matrix3, SymmetricEigen};
use std::collections::HashMap;

/// Points per grid cell the grid is sized for (on a surface).
const POINTS_PER_CELL: f64 = 16.0;

/// A uniform hash grid over the points for neighbour queries.
pub(crate) struct NeighbourGrid<'a> {
    points: &'a [Point],
    cell: f64,
    cells: HashMap<[i64; 3], Vec<usize>>,
}

impl<'a> NeighbourGrid<'a> {
    /// The grid over `points` (at least one).
    pub(crate) fn new(points: &'a [Point]) -> Self {
        let (lo, hi) = points.iter().fold((points[0], points[0]), |(lo, hi), p| (lo.inf(p), hi.sup(p)));
        let extent = (hi - lo).max().max(1e-9);
        // About POINTS_PER_CELL points per cell for a surface: cells ~ points / POINTS_PER_CELL
        // over the bounding box's largest face.
        let cell = extent / ((points.len() as f64 / POINTS_PER_CELL).sqrt().max(1.0));
        let mut cells: HashMap<[i64; 3], Vec<usize>> = HashMap::new();
        for (i, p) in points.iter().enumerate() {
            cells.entry(Self::key(cell, p)).or_default().push(i);
        }
        NeighbourGrid { points, cell, cells }
    }

    fn key(cell: f64, p: &Point) -> [i64; 3] {
        [(p.x / cell).floor() as i64, (p.y / cell).floor() as i64, (p.z / cell).floor() as i64]
    }

    /// Every point in the cells of ring `ring` (the shell of cells at Chebyshev distance `ring`)
    /// around `p`'s cell, with its squared distance to `p`.
    fn ring(&self, p: &Point, ring: i64, found: &mut Vec<(f64, usize)>) {
        let c = Self::key(self.cell, p);
        for dx in -ring..=ring {
            for dy in -ring..=ring {
                for dz in -ring..=ring {
                    if dx.abs().max(dy.abs()).max(dz.abs()) != ring {
                        continue;
                    }
                    if let Some(ids) = self.cells.get(&[c[0] + dx, c[1] + dy, c[2] + dz]) {
                        found.extend(ids.iter().map(|&i| ((self.points[i] - p).norm_squared(), i)));
                    }
                }
            }
        }
    }

    /// The `k` nearest points to `p` (itself included when it is one of the points), searching
    /// rings of cells outwards until the k-th distance is inside the searched box. Ties break by
    /// index (deterministic).
    pub(crate) fn nearest(&self, p: &Point, k: usize) -> Vec<usize> {
        let k = k.min(self.points.len());
        let mut found: Vec<(f64, usize)> = Vec::new();
        let mut ring = 0i64;
        loop {
            self.ring(p, ring, &mut found);
            found.sort_by(|a, b| a.0.total_cmp(&b.0).then(a.1.cmp(&b.1)));
            let covered = ring as f64 * self.cell;
            if found.len() >= k && found[k - 1].0.sqrt() <= covered || found.len() == self.points.len() {
                return found.iter().take(k).map(|&(_, i)| i).collect();
            }
            ring += 1;
        }
    }

    /// The points within `radius` of `p`, nearest first (ties by index), at least the `min`
    /// nearest and at most the `max` nearest.
    pub(crate) fn within(&self, p: &Point, radius: f64, min: usize, max: usize) -> Vec<usize> {
        let rings = (radius / self.cell).ceil() as i64;
        let r2 = radius * radius;
        let c = Self::key(self.cell, p);
        let mut found: Vec<(f64, usize)> = Vec::new();
        for dx in -rings..=rings {
            for dy in -rings..=rings {
                for dz in -rings..=rings {
                    if let Some(ids) = self.cells.get(&[c[0] + dx, c[1] + dy, c[2] + dz]) {
                        found.extend(ids.iter().map(|&i| ((self.points[i] - p).norm_squared(), i)).filter(|&(d2, _)| d2 <= r2));
                    }
                }
            }
        }
        if found.len() < min {
            return self.nearest(p, min);
        }
        let order = |a: &(f64, usize), b: &(f64, usize)| a.0.total_cmp(&b.0).then(a.1.cmp(&b.1));
        if found.len() > max {
            found.select_nth_unstable_by(max - 1, order);
            found.truncate(max);
        }
        found.sort_by(order);
        found.into_iter().map(|(_, i)| i).collect()
    }
}

/// The least-squares plane through a neighbourhood: its centroid, unit normal (direction
/// arbitrary) and the standard deviation of the points about it (metres).
pub(crate) struct LocalPlane {
    pub(crate) centroid: Point,
    pub(crate) normal: Vector,
    pub(crate) spread: f64,
}

/// The plane of `points[ids]` by principal component analysis: the eigenvector of the smallest
/// eigenvalue of their covariance.
pub(crate) fn local_plane(points: &[Point], ids: &[usize]) -> LocalPlane {
    let n = ids.len().max(1) as f64;
    let mean = ids.iter().map(|&i| points[i].coords).sum::<Vector>() / n;
    let mut cov = Matrix3::zeros();
    for &i in ids {
        let d = points[i].coords - mean;
        cov += d * d.transpose();
    }
    let eig = SymmetricEigen::new(cov / n);
    let k = eig.eigenvalues.imin();
    let normal: Vector = eig.eigenvectors.column(k).into_owned();
    let normal = normal.try_normalize(1e-12).unwrap_or_else(Vector::z);
    LocalPlane { centroid: Point::from(mean), normal, spread: eig.eigenvalues[k].max(0.0).sqrt() }
}
