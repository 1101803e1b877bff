//! The objects standing on the table: the points above it, split into Euclidean clusters
//! (points closer than a radius belong together), and the one the user picks.

use crate::footprint::{convex_hull_xy, inside};
use crate::{SceneError, TablePlane};
use affgrasp_geometry::{Point, Vector};
use std::collections::HashMap;

/// How objects are cut out of the scene.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SegmentParams {
    /// Points at least this high above the table belong to objects (metres); raised to
    /// [`Self::above_noise_sigmas`] × the table's RMS when its noise is larger.
    pub above_m: f64,
    /// The same in units of the table points' RMS distance from their plane.
    pub above_noise_sigmas: f64,
    /// Points closer than this belong to the same object (metres).
    pub cluster_radius_m: f64,
    /// Clusters with fewer points are noise, not objects.
    pub min_points: usize,
    /// Below the objects' cut, points inside an object's footprint (the convex hull of its points
    /// seen from above, where the table itself is hidden) down to this height still belong to it
    /// — an object's lowest millimetres, a pan's base, a glass's foot (metres) …
    pub base_m: f64,
    /// … raised to this multiple of the table points' RMS when its noise is larger.
    pub base_noise_sigmas: f64,
}

impl Default for SegmentParams {
    fn default() -> Self {
        SegmentParams {
            above_m: 0.005,
            above_noise_sigmas: 3.5,
            cluster_radius_m: 0.01,
            min_points: 200,
            base_m: 0.002,
            base_noise_sigmas: 2.5,
        }
    }
}

/// Which object of the scene to grasp.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Pick {
    /// The object whose centroid is nearest the robot's base (the world origin, the A1 axis).
    Nearest,
    /// The object with the most points.
    Largest,
    /// The object whose centroid is nearest this world point.
    Near(Point),
}

impl std::str::FromStr for Pick {
    type Err = SceneError;

    /// `nearest`, `largest`, or `x,y,z` (metres, world frame).
    fn from_str(s: &str) -> Result<Self, SceneError> {
        match s {
            "nearest" => Ok(Pick::Nearest),
            "largest" => Ok(Pick::Largest),
            _ => {
                let bad = || SceneError::Invalid { name: "pick", reason: format!("{s:?} is not nearest, largest or x,y,z") };
                let v: Vec<f64> = s.split(',').map(|t| t.trim().parse::<f64>()).collect::<Result<_, _>>().map_err(|_| bad())?;
                match v[..] {
                    [x, y, z] if v.iter().all(|c| c.is_finite()) => Ok(Pick::Near(Point::new(x, y, z))),
                    _ => Err(bad()),
                }
            }
        }
    }
}

/// One object on the table.
#[derive(Debug, Clone, PartialEq)]
pub struct Cluster {
    /// Indices of its scene points, ascending.
    pub indices: Vec<usize>,
    /// Its centroid (world frame).
    pub centroid: Point,
}

/// The objects on `plane`: clusters of the points above it, largest first (ties: the one with
/// the lowest first index).
pub fn objects_on_table(points: &[Point], plane: &TablePlane, params: &SegmentParams) -> Result<Vec<Cluster>, SceneError> {
    check(params)?;
    let above = params.above_m.max(params.above_noise_sigmas * plane.rms_m);
    let ids: Vec<usize> = (0..points.len()).filter(|&i| plane.height(&points[i]) >= above).collect();
    let mut parent: Vec<usize> = (0..ids.len()).collect();
    let r = params.cluster_radius_m;
    let key = |p: &Point| [(p.x / r).floor() as i64, (p.y / r).floor() as i64, (p.z / r).floor() as i64];
    let mut cells: HashMap<[i64; 3], Vec<usize>> = HashMap::new();
    for (k, &i) in ids.iter().enumerate() {
        cells.entry(key(&points[i])).or_default().push(k);
    }
    for (k, &i) in ids.iter().enumerate() {
        let c = key(&points[i]);
        for dx in -1..=1 {
            for dy in -1..=1 {
                for dz in -1..=1 {
                    let Some(near) = cells.get(&[c[0].saturating_add(dx), c[1].saturating_add(dy), c[2].saturating_add(dz)]) else {
                        continue;
                    };
                    for &m in near.iter().filter(|&&m| m > k) {
                        if (points[ids[m]] - points[i]).norm_squared() <= r * r {
                            union(&mut parent, k, m);
                        }
                    }
                }
            }
        }
    }
    let mut groups: HashMap<usize, Vec<usize>> = HashMap::new();
    for (k, &i) in ids.iter().enumerate() {
        let root = find(&mut parent, k);
        groups.entry(root).or_default().push(i);
    }
    let mut clusters: Vec<Cluster> = groups
        .into_values()
        .filter(|g| g.len() >= params.min_points)
        .map(|indices| Cluster { centroid: centroid(points, &indices), indices })
        .collect();
    if clusters.is_empty() {
        return Err(SceneError::NoObject { above: ids.len(), min_points: params.min_points });
    }
    sort_largest_first(&mut clusters);
    let mut clusters = join_overlapping(points, clusters);
    add_bases(points, plane, params, above, &mut clusters);
    Ok(clusters)
}

fn centroid(points: &[Point], indices: &[usize]) -> Point {
    Point::from(indices.iter().map(|&i| points[i].coords).sum::<Vector>() / indices.len() as f64)
}

/// Largest first; ties: the one with the lowest first index (every cluster's indices ascending).
fn sort_largest_first(clusters: &mut [Cluster]) {
    clusters.sort_by(|a, b| b.indices.len().cmp(&a.indices.len()).then(a.indices[0].cmp(&b.indices[0])));
}

/// Joins clusters of which one's footprint holds the other's centroid (seen from above, within
/// [`FOOTPRINT_MARGIN_M`]) into one object. A camera above the table cannot see what an object
/// hides under itself: a wine glass seen from 40–60° shows its bowl and its foot but not the stem
/// between them, and the foot, more than a cluster radius from the bowl's points, came out as an
/// object of its own under the bowl (a sixth of the glass's points; IoU 0.77). Objects standing
/// side by side do not hold each other's centre; an object put inside another (a spoon in a pan)
/// joins it.
fn join_overlapping(points: &[Point], clusters: Vec<Cluster>) -> Vec<Cluster> {
    let hull = |c: &Cluster| convex_hull_xy(&c.indices.iter().map(|&i| &points[i]).collect::<Vec<_>>());
    let holds = |hull: &[[f64; 2]], p: &Point| inside(hull, p.x, p.y, FOOTPRINT_MARGIN_M);
    let mut joined: Vec<(Cluster, Vec<[f64; 2]>)> = Vec::with_capacity(clusters.len());
    for cluster in clusters {
        let own = hull(&cluster);
        match joined.iter_mut().find(|(other, other_hull)| holds(other_hull, &cluster.centroid) || holds(&own, &other.centroid)) {
            Some((other, other_hull)) => {
                other.indices.extend(cluster.indices);
                other.indices.sort_unstable();
                other.centroid = centroid(points, &other.indices);
                *other_hull = hull(other);
            }
            None => joined.push((cluster, own)),
        }
    }
    let mut clusters: Vec<Cluster> = joined.into_iter().map(|(c, _)| c).collect();
    sort_largest_first(&mut clusters);
    clusters
}

/// How far outside the convex hull of an object's points its footprint reaches (metres).
const FOOTPRINT_MARGIN_M: f64 = 0.003;

/// Gives each cluster the points below the cut inside its footprint (within 3 mm of the hull),
/// largest cluster first.
fn add_bases(points: &[Point], plane: &TablePlane, params: &SegmentParams, above: f64, clusters: &mut [Cluster]) {
    let low = params.base_m.max(params.base_noise_sigmas * plane.rms_m);
    if low >= above {
        return;
    }
    let mut candidates: Vec<usize> = (0..points.len()).filter(|&i| (low..above).contains(&plane.height(&points[i]))).collect();
    for cluster in clusters.iter_mut() {
        let hull = convex_hull_xy(&cluster.indices.iter().map(|&i| &points[i]).collect::<Vec<_>>());
        let (base, rest): (Vec<usize>, Vec<usize>) =
            candidates.into_iter().partition(|&i| inside(&hull, points[i].x, points[i].y, FOOTPRINT_MARGIN_M));
        candidates = rest;
        if !base.is_empty() {
            cluster.indices.extend(base);
            cluster.indices.sort_unstable();
            cluster.centroid = centroid(points, &cluster.indices);
        }
    }
}

/// The cluster `pick` names (`clusters` as [`objects_on_table`] returns them, not empty).
pub fn pick_object(clusters: &[Cluster], pick: Pick) -> &Cluster {
    let nearest_to = |target: Point| {
        clusters.iter().fold(&clusters[0], |best, c| if (c.centroid - target).norm() < (best.centroid - target).norm() { c } else { best })
    };
    match pick {
        Pick::Largest => &clusters[0],
        Pick::Nearest => {
            let horizontal = |c: &Cluster| c.centroid.x.hypot(c.centroid.y);
            clusters.iter().fold(&clusters[0], |best, c| if horizontal(c) < horizontal(best) { c } else { best })
        }
        Pick::Near(p) => nearest_to(p),
    }
}

fn find(parent: &mut [usize], mut k: usize) -> usize {
    while parent[k] != k {
        parent[k] = parent[parent[k]];
        k = parent[k];
    }
    k
}

/// Joins the sets of `a` and `b`, the smaller root becoming the parent (deterministic).
fn union(parent: &mut [usize], a: usize, b: usize) {
    let (ra, rb) = (find(parent, a), find(parent, b));
    if ra != rb {
        let (lo, hi) = (ra.min(rb), ra.max(rb));
        parent[hi] = lo;
    }
}

fn check(params: &SegmentParams) -> Result<(), SceneError> {
    let positive = |v: f64| v.is_finite() && v > 0.0;
    let factor = |v: f64| v.is_finite() && v >= 0.0;
    if !(positive(params.above_m)
        && factor(params.above_noise_sigmas)
        && positive(params.cluster_radius_m)
        && positive(params.base_m)
        && factor(params.base_noise_sigmas))
    {
        return Err(SceneError::Invalid { name: "segmentation parameters", reason: "heights and radius must be positive".into() });
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::{Rng, SeedableRng};
    use rand_chacha::ChaCha8Rng;

    fn level_table() -> TablePlane {
        TablePlane { normal: Vector::z(), offset: 0.0, inliers: Vec::new(), rms_m: 0.001 }
    }

    /// `n` points in a box of side `s` standing on the table at (x, y).
    fn block(rng: &mut ChaCha8Rng, x: f64, y: f64, s: f64, n: usize) -> Vec<Point> {
        (0..n).map(|_| Point::new(x + rng.random_range(0.0..s), y + rng.random_range(0.0..s), rng.random_range(0.0..s))).collect()
    }

    #[test]
    fn two_objects_on_the_table_are_two_clusters_and_each_pick_names_the_right_one() {
        let mut rng = ChaCha8Rng::seed_from_u64(1);
        let mut points = block(&mut rng, 0.6, 0.0, 0.05, 3000);
        points.extend(block(&mut rng, 0.3, 0.2, 0.08, 6000));
        points.extend((0..50).map(|_| Point::new(rng.random_range(0.0..1.0), rng.random_range(0.0..1.0), rng.random_range(0.05..0.3))));
        let clusters = objects_on_table(&points, &level_table(), &SegmentParams::default()).unwrap();
        assert_eq!(clusters.len(), 2, "stray points are not objects");
        assert!(pick_object(&clusters, Pick::Largest).indices.iter().all(|&i| (3000..9000).contains(&i)));
        assert!(pick_object(&clusters, Pick::Nearest).indices.iter().all(|&i| (3000..9000).contains(&i)));
        let near_first = pick_object(&clusters, Pick::Near(Point::new(0.62, 0.02, 0.0)));
        assert!(near_first.indices.iter().all(|&i| i < 3000) && near_first.indices.len() > 2500);
    }

    #[test]
    fn a_glass_whose_stem_the_camera_cannot_see_is_one_object_with_its_foot() {
        let mut rng = ChaCha8Rng::seed_from_u64(2);
        // A bowl 8 cm wide from 6 to 14 cm up, and a foot ring 7 cm wide 5–8 mm up under it,
        // nothing seen between them; beside them a block standing clear of the bowl.
        let ring = |rng: &mut ChaCha8Rng, radius: f64| {
            let (a, r): (f64, f64) = (rng.random_range(0.0..std::f64::consts::TAU), rng.random_range(0.5 * radius..radius));
            (0.5 + r * a.cos(), r * a.sin())
        };
        let mut points: Vec<Point> = (0..4000)
            .map(|_| {
                let (x, y) = ring(&mut rng, 0.04);
                Point::new(x, y, rng.random_range(0.06..0.14))
            })
            .collect();
        points.extend((0..1500).map(|_| {
            let (x, y) = ring(&mut rng, 0.035);
            Point::new(x, y, rng.random_range(0.005..0.008))
        }));
        points.extend(block(&mut rng, 0.6, 0.0, 0.04, 2000));
        let clusters = objects_on_table(&points, &level_table(), &SegmentParams::default()).unwrap();
        assert_eq!(clusters.len(), 2, "{:?}", clusters.iter().map(|c| c.indices.len()).collect::<Vec<_>>());
        assert!(clusters[0].indices.iter().copied().eq(0..5500), "the glass is its bowl and its foot");
        let block_points = &clusters[1].indices;
        assert!(block_points.iter().all(|i| (5500..7500).contains(i)) && block_points.len() > 1700, "the block beside it stands alone");
    }

    #[test]
    fn picks_parse_and_an_empty_table_says_so() {
        assert_eq!("nearest".parse::<Pick>().unwrap(), Pick::Nearest);
        assert_eq!("0.5,0,0.8".parse::<Pick>().unwrap(), Pick::Near(Point::new(0.5, 0.0, 0.8)));
        assert!("0.5,x".parse::<Pick>().is_err() && "1,2".parse::<Pick>().is_err() && "nan,0,0".parse::<Pick>().is_err());
        let flat: Vec<Point> = (0..100).map(|i| Point::new(i as f64 * 0.01, 0.0, 0.001)).collect();
        assert!(matches!(objects_on_table(&flat, &level_table(), &SegmentParams::default()), Err(SceneError::NoObject { .. })));
    }

    #[test]
    fn regression_points_far_beyond_the_cluster_grid_have_neighbour_cells_without_overflow() {
        let far: Vec<Point> = (0..300).map(|i| Point::new(1e30, i as f64 * 0.002, 0.05)).collect();
        let clusters = objects_on_table(&far, &level_table(), &SegmentParams::default()).unwrap();
        assert_eq!(clusters.iter().map(|c| c.indices.len()).sum::<usize>(), 300);
    }
}
