//! Neighbourhoods of points in a cloud: a uniform hash grid for nearest-neighbour and radius
//! queries, and the plane fitted to a neighbourhood (normals, noise estimate, smoothing).

use affgrasp_geometry::{Point, Vector};
use nalgebra::{Matrix3, SymmetricEigen};
use std::collections::HashMap;
use std::hash::{BuildHasherDefault, Hasher};

/// Points per grid cell the grid is sized for (on a surface).
const POINTS_PER_CELL: f64 = 16.0;

/// The finest cell the grid refines to (a crowded cloud of points closer than this is scanned).
const MIN_CELL_M: f64 = 1e-5;

/// A uniform hash grid over the points for neighbour queries.
pub(crate) struct NeighbourGrid<'a> {
    points: &'a [Point],
    cell: f64,
    cells: HashMap<[i64; 3], Vec<usize>, CellHash>,
}

/// Cell keys are small integer triples that nobody outside chooses: a multiply–rotate hash is
/// enough, and SipHash (std's default, made to resist chosen keys) cost a tenth of a query.
type CellHash = BuildHasherDefault<CellHasher>;

#[derive(Default)]
struct CellHasher(u64);

impl Hasher for CellHasher {
    fn write(&mut self, bytes: &[u8]) {
        for chunk in bytes.chunks(8) {
            let mut word = [0u8; 8];
            word[..chunk.len()].copy_from_slice(chunk);
            self.write_u64(u64::from_le_bytes(word));
        }
    }

    fn write_u64(&mut self, word: u64) {
        self.0 = (self.0.rotate_left(5) ^ word).wrapping_mul(0x51_7c_c1_b7_27_22_0a_95);
    }

    fn write_i64(&mut self, word: i64) {
        self.write_u64(word as u64);
    }

    fn finish(&self) -> u64 {
        self.0
    }
}

impl<'a> NeighbourGrid<'a> {
    /// The grid over `points` (at least one).
    pub(crate) fn new(points: &'a [Point]) -> Self {
        let (lo, hi) = points.iter().fold((points[0], points[0]), |(lo, hi), p| (lo.inf(p), hi.sup(p)));
        let extent = (hi - lo).max().max(1e-9);
        // About POINTS_PER_CELL points per cell for a surface: cells ~ points / POINTS_PER_CELL
        // over the bounding box's largest face.
        let mut cell = extent / ((points.len() as f64 / POINTS_PER_CELL).sqrt().max(1.0));
        loop {
            let cells = Self::bin(points, cell);
            // Points that crowd into a few cells (a small object beside a far stray cluster, which
            // sizes the bounding box) would make every query read most of the cloud: finer cells
            // until the occupied ones hold a few times POINTS_PER_CELL on average. A query's
            // answer does not depend on the cell size, only its cost.
            let crowded = points.len() as f64 > 4.0 * POINTS_PER_CELL * cells.len() as f64;
            if !crowded || cell < MIN_CELL_M {
                return NeighbourGrid { points, cell, cells };
            }
            cell /= 2.0;
        }
    }

    fn bin(points: &[Point], cell: f64) -> HashMap<[i64; 3], Vec<usize>, CellHash> {
        let mut cells: HashMap<[i64; 3], Vec<usize>, CellHash> = HashMap::default();
        for (i, p) in points.iter().enumerate() {
            cells.entry(Self::key(cell, p)).or_default().push(i);
        }
        cells
    }

    fn key(cell: f64, p: &Point) -> [i64; 3] {
        [(p.x / cell).floor() as i64, (p.y / cell).floor() as i64, (p.z / cell).floor() as i64]
    }

    /// The points of the cell `d` cells from `c` (keys saturate: a point far beyond the grid's
    /// range has an extreme key, and its neighbour cells must not overflow).
    fn cell_at(&self, c: [i64; 3], d: [i64; 3]) -> Option<&Vec<usize>> {
        self.cells.get(&[c[0].saturating_add(d[0]), c[1].saturating_add(d[1]), c[2].saturating_add(d[2])])
    }

    /// Whether reading the cells of a cube `rings` cells from a centre would cost more than
    /// reading every point (a lone point far from the rest): then a query scans the points.
    fn scan_is_cheaper(&self, rings: i64) -> bool {
        let side = 2.0 * rings as f64 + 1.0;
        side * side * side > self.points.len() as f64
    }

    /// Every point with its squared distance to `p`.
    fn all(&self, p: &Point) -> Vec<(f64, usize)> {
        self.points.iter().enumerate().map(|(i, q)| ((q - p).norm_squared(), i)).collect()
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
                    if let Some(ids) = self.cell_at(c, [dx, dy, dz]) {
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
            if self.scan_is_cheaper(ring) {
                found = self.all(p);
            } else {
                self.ring(p, ring, &mut found);
            }
            // Only the k nearest need ordering: select them (the order is total, distance then
            // index, so the set is the one a full sort would give), sort just those at the end.
            if found.len() >= k {
                found.select_nth_unstable_by(k - 1, nearer);
            }
            let covered = ring as f64 * self.cell;
            if found.len() >= k && found[k - 1].0.sqrt() <= covered || found.len() == self.points.len() {
                found.truncate(k);
                found.sort_by(nearer);
                return found.into_iter().map(|(_, i)| i).collect();
            }
            ring += 1;
        }
    }

    /// The points within `radius` of `p`, nearest first (ties by index): at least the `min`
    /// nearest, and where more than `max` lie in the ball, `max` of them spread evenly over it
    /// (every (n/`max`)-th by distance), so that the neighbourhood spans the whole radius however
    /// dense the cloud is. The `max` nearest would span a radius that shrinks with the density,
    /// and a noise estimate or smoothing over them would shrink with it.
    pub(crate) fn within(&self, p: &Point, radius: f64, min: usize, max: usize) -> Vec<usize> {
        let r2 = radius * radius;
        let rings = (radius / self.cell).ceil().min(i64::MAX as f64) as i64;
        let mut found: Vec<(f64, usize)> = if self.scan_is_cheaper(rings) {
            self.all(p)
        } else {
            let c = Self::key(self.cell, p);
            // Where p lies in its cell: a neighbour cell is read only when its box comes within
            // `radius` of p (the corner cells of the cube mostly do not).
            let offset = [p.x / self.cell - c[0] as f64, p.y / self.cell - c[1] as f64, p.z / self.cell - c[2] as f64];
            let gap = |d: i64, o: f64| match d {
                0 => 0.0,
                d if d > 0 => (d as f64 - o) * self.cell,
                d => (o - (d + 1) as f64) * self.cell,
            };
            let mut found = Vec::new();
            for dx in -rings..=rings {
                let gx = gap(dx, offset[0]).powi(2);
                for dy in -rings..=rings {
                    let gxy = gx + gap(dy, offset[1]).powi(2);
                    if gxy > r2 {
                        continue;
                    }
                    for dz in -rings..=rings {
                        if gxy + gap(dz, offset[2]).powi(2) > r2 {
                            continue;
                        }
                        if let Some(ids) = self.cell_at(c, [dx, dy, dz]) {
                            found.extend(ids.iter().map(|&i| ((self.points[i] - p).norm_squared(), i)));
                        }
                    }
                }
            }
            found
        };
        found.retain(|&(d2, _)| d2 <= r2);
        if found.len() < min {
            return self.nearest(p, min);
        }
        // The order is total (distance, then index), so an unstable sort is deterministic.
        found.sort_unstable_by(nearer);
        let n = found.len();
        if n > max {
            return (0..max).map(|k| found[k * n / max].1).collect();
        }
        found.into_iter().map(|(_, i)| i).collect()
    }
}

/// Nearer first, ties by index.
fn nearer(a: &(f64, usize), b: &(f64, usize)) -> std::cmp::Ordering {
    a.0.total_cmp(&b.0).then(a.1.cmp(&b.1))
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

#[cfg(test)]
mod tests {
    use super::*;
    use rand::{Rng, SeedableRng};

    fn brute_nearest(points: &[Point], p: &Point, k: usize) -> Vec<usize> {
        let mut all: Vec<(f64, usize)> = points.iter().enumerate().map(|(i, q)| ((q - p).norm_squared(), i)).collect();
        all.sort_by(nearer);
        all.into_iter().take(k).map(|(_, i)| i).collect()
    }

    /// What `within` answers, by a scan of every point.
    fn brute_within(points: &[Point], p: &Point, r: f64, min: usize, max: usize) -> Vec<usize> {
        let inside: Vec<usize> = brute_nearest(points, p, points.len()).into_iter().filter(|&i| (points[i] - p).norm() <= r).collect();
        match inside.len() {
            n if n < min => brute_nearest(points, p, min),
            n if n > max => (0..max).map(|k| inside[k * n / max]).collect(),
            _ => inside,
        }
    }

    fn cloud(seed: u64, n: usize, scale: f64) -> Vec<Point> {
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(seed);
        (0..n).map(|_| Point::new(rng.random::<f64>() * scale, rng.random::<f64>() * scale, rng.random::<f64>() * 0.01 * scale)).collect()
    }

    #[test]
    fn nearest_and_within_answer_what_a_scan_of_every_point_answers() {
        let mut points = cloud(1, 3000, 0.1);
        points.push(Point::new(5.0, 5.0, 5.0)); // a lone point far from the rest
        let grid = NeighbourGrid::new(&points);
        for p in points.iter().step_by(97).chain([&Point::new(5.0, 5.0, 5.0), &Point::new(-1.0, 2.0, 0.5)]) {
            assert_eq!(grid.nearest(p, 9), brute_nearest(&points, p, 9));
            for (r, max) in [(0.006, 40), (0.012, 40)] {
                assert_eq!(grid.within(p, r, 5, max), brute_within(&points, p, r, 5, max), "r = {r}");
            }
        }
    }

    /// Regression: with exactly k candidates gathered, `nearest` judged whether the search could
    /// stop by whichever candidate came last instead of the farthest, and returned too early.
    #[test]
    fn regression_nearest_stops_only_when_the_farthest_of_k_lies_inside_the_searched_box() {
        for seed in 0..20 {
            let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(seed);
            let points: Vec<Point> = (0..300).map(|_| Point::new(rng.random(), rng.random(), rng.random())).collect();
            let grid = NeighbourGrid::new(&points);
            for p in &points {
                for k in 1..=12 {
                    assert_eq!(grid.nearest(p, k), brute_nearest(&points, p, k), "seed {seed}, k {k}");
                }
            }
        }
    }

    /// `within` skips the cells of its cube that do not reach the ball: at every radius, from
    /// inside a cell and across its faces, it still answers what a scan of every point answers.
    #[test]
    fn within_skips_only_cells_beyond_the_ball() {
        let points = cloud(4, 4000, 0.08);
        let grid = NeighbourGrid::new(&points);
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(5);
        for _ in 0..300 {
            let p = Point::new(rng.random::<f64>() * 0.08, rng.random::<f64>() * 0.08, rng.random::<f64>() * 0.002);
            let r = 0.0005 + rng.random::<f64>() * 0.02;
            assert_eq!(grid.within(&p, r, 3, 200), brute_within(&points, &p, r, 3, 200), "r = {r}");
        }
    }

    #[test]
    fn regression_a_small_object_beside_a_far_stray_cluster_is_not_read_as_one_cell() {
        // 40 000 points on a 10 cm patch and 20 strays 65 m away: the bounding box alone would size
        // a cell of half a metre, holding the whole object, and each query would sort every point.
        let mut points = cloud(2, 40_000, 0.1);
        points.extend(cloud(3, 20, 0.01).into_iter().map(|p| p + Vector::new(65.0, 0.0, 0.0)));
        let grid = NeighbourGrid::new(&points);
        assert!(grid.cells.len() > 1000, "{} cells", grid.cells.len());
        for p in points.iter().step_by(1999) {
            assert_eq!(grid.nearest(p, 9), brute_nearest(&points, p, 9));
        }
    }

    /// Regression: `within` kept the `max` nearest of the ball, whose extent shrinks as the cloud
    /// gets denser; on a 100 000-point scan the noise estimate over them read 4 mm of noise as
    /// 1.7 mm and the smoothing left most of it.
    #[test]
    fn regression_within_a_dense_cloud_spans_the_whole_radius() {
        let points = cloud(6, 40_000, 0.1);
        let grid = NeighbourGrid::new(&points);
        let (r, max) = (0.01, 128);
        for p in points.iter().step_by(4999) {
            let ids = grid.within(p, r, 16, max);
            assert_eq!(ids.len(), max);
            let farthest = ids.iter().map(|&i| (points[i] - p).norm()).fold(0.0, f64::max);
            assert!(farthest > 0.95 * r && farthest <= r, "the farthest of {max} lies {farthest} from p");
        }
    }

    #[test]
    fn regression_a_cloud_far_from_the_origin_has_neighbour_cells_without_overflow() {
        let points: Vec<Point> = (0..50).map(|i| Point::new(1e20, f64::from(i) * 0.02, 0.0)).collect();
        let grid = NeighbourGrid::new(&points);
        assert_eq!(grid.nearest(&points[0], 3).len(), 3);
        assert!(!grid.within(&points[0], 0.05, 2, 10).is_empty());
    }
}
