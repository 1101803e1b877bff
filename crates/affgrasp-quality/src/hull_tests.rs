use super::*;
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

/// Every hyperplane through 6 of the points with all points on one side and whose points on it
/// span 5-D (a facet, not a lower face that a dependent subset happens to support),
/// deduplicated: (unit normal, offset) pairs.
fn brute_force_hyperplanes(points: &[W6], tolerance: f64) -> Vec<(W6, f64)> {
    let n = points.len();
    let mut planes: Vec<(W6, f64)> = Vec::new();
    let mut idx = [0usize, 1, 2, 3, 4, 5];
    loop {
        let refs = idx.map(|i| &points[i]);
        if let Some(normal) = hyperplane_normal(&refs) {
            let offset = dot(&normal, &points[idx[0]]);
            let (mut above, mut below) = (0, 0);
            for p in points {
                let d = dot(&normal, p) - offset;
                above += (d > tolerance) as usize;
                below += (d < -tolerance) as usize;
            }
            let residual = refs.iter().map(|p| (dot(&normal, p) - offset).abs()).fold(0.0, f64::max);
            let on_plane: Vec<W6> = points.iter().filter(|p| (dot(&normal, p) - offset).abs() <= tolerance).copied().collect();
            if residual < tolerance && (above == 0 || below == 0) && spanning_simplex(&on_plane, 1e-9).1 == 6 {
                let (normal, offset) = if above == 0 { (normal, offset) } else { (normal.map(|v| -v), -offset) };
                if !planes.iter().any(|(m, o)| same_plane(m, *o, &normal, offset)) {
                    planes.push((normal, offset));
                }
            }
        }
        // next 6-subset in lexicographic order
        let mut i = 6;
        loop {
            if i == 0 {
                return planes;
            }
            i -= 1;
            if idx[i] < n - 6 + i {
                break;
            }
        }
        idx[i] += 1;
        for j in i + 1..6 {
            idx[j] = idx[j - 1] + 1;
        }
        if idx[5] >= n {
            return planes;
        }
    }
}

fn same_plane(a: &W6, oa: f64, b: &W6, ob: f64) -> bool {
    (0..6).all(|i| (a[i] - b[i]).abs() < 1e-7) && (oa - ob).abs() < 1e-7
}

fn hull_hyperplanes(ws: &HullWorkspace) -> Vec<(W6, f64)> {
    let mut planes: Vec<(W6, f64)> = Vec::new();
    for f in ws.facets() {
        if !planes.iter().any(|(m, o)| same_plane(m, *o, &f.normal, f.offset)) {
            planes.push((f.normal, f.offset));
        }
    }
    planes
}

fn check_invariants(ws: &HullWorkspace, points: &[W6], tolerance: f64) {
    for (id, f) in ws.facets.iter().enumerate().filter(|(_, f)| f.alive) {
        for &v in &f.vertices {
            let d = f.distance(&points[v as usize]);
            assert!(d.abs() < 1e-12, "facet {id} misses its vertex {v} by {d}");
        }
        for p in points {
            assert!(f.distance(p) <= tolerance, "a point is above facet {id}");
        }
        for (s, &nb) in f.neighbours.iter().enumerate() {
            let other = &ws.facets[nb as usize];
            assert!(other.alive, "facet {id} slot {s} points at a dead facet");
            assert!(other.neighbours.contains(&(id as u32)), "neighbour {nb} of {id} does not point back");
        }
    }
}

fn assert_same_planes(mut ours: Vec<(W6, f64)>, brute: Vec<(W6, f64)>) {
    assert_eq!(ours.len(), brute.len(), "facet hyperplane count differs from brute force");
    for (n, o) in &brute {
        let pos = ours.iter().position(|(m, p)| same_plane(m, *p, n, *o)).expect("a brute-force facet is missing");
        ours.swap_remove(pos);
    }
}

#[test]
fn random_points_match_brute_force_facets() {
    let mut rng = ChaCha8Rng::seed_from_u64(11);
    for _ in 0..5 {
        let points: Vec<W6> = (0..12).map(|_| std::array::from_fn(|_| rng.random_range(-1.0..1.0))).collect();
        let mut ws = HullWorkspace::default();
        assert_eq!(ws.build(&points, 1e-11).unwrap(), HullShape::Full);
        check_invariants(&ws, &points, 1e-11);
        assert_same_planes(hull_hyperplanes(&ws), brute_force_hyperplanes(&points, 1e-9));
    }
}

/// Cone-edge wrenches of one contact are coplanar in 2-D: facets come out non-simplicial.
#[test]
fn degenerate_wrench_sets_match_brute_force_facets() {
    let contacts = [[1.0, 0.0, 0.0], [-0.5, 0.8660254037844386, 0.0], [-0.5, -0.8660254037844386, 0.0]];
    let mut points = Vec::new();
    for p in contacts {
        let n = [-p[0], -p[1], -p[2]];
        let t1 = [0.0, 0.0, 1.0];
        let t2 = [n[1] * t1[2] - n[2] * t1[1], n[2] * t1[0] - n[0] * t1[2], n[0] * t1[1] - n[1] * t1[0]];
        for j in 0..6 {
            let th = std::f64::consts::TAU * j as f64 / 6.0;
            let f: [f64; 3] = std::array::from_fn(|i| n[i] + 0.5 * (th.cos() * t1[i] + th.sin() * t2[i]));
            let tau = [p[1] * f[2] - p[2] * f[1], p[2] * f[0] - p[0] * f[2], p[0] * f[1] - p[1] * f[0]];
            points.push([f[0], f[1], f[2], tau[0], tau[1], tau[2]]);
        }
    }
    let mut ws = HullWorkspace::default();
    assert_eq!(ws.build(&points, 1e-11).unwrap(), HullShape::Full);
    check_invariants(&ws, &points, 1e-11);
    assert_same_planes(hull_hyperplanes(&ws), brute_force_hyperplanes(&points, 1e-9));
}

#[test]
fn points_in_a_hyperplane_are_flat() {
    let mut rng = ChaCha8Rng::seed_from_u64(3);
    let points: Vec<W6> = (0..20)
        .map(|_| {
            let mut p: W6 = std::array::from_fn(|_| rng.random_range(-1.0..1.0));
            p[4] = 0.25;
            p
        })
        .collect();
    let mut ws = HullWorkspace::default();
    assert_eq!(ws.build(&points, 1e-11).unwrap(), HullShape::Flat { dimension: 5 });
}

#[test]
fn duplicate_points_are_harmless() {
    let mut rng = ChaCha8Rng::seed_from_u64(5);
    let mut points: Vec<W6> = (0..12).map(|_| std::array::from_fn(|_| rng.random_range(-1.0..1.0))).collect();
    points.extend_from_within(0..12);
    let mut ws = HullWorkspace::default();
    ws.build(&points, 1e-11).unwrap();
    check_invariants(&ws, &points, 1e-11);
    assert_same_planes(hull_hyperplanes(&ws), brute_force_hyperplanes(&points[..12], 1e-9));
}

#[test]
fn many_points_stay_consistent() {
    let mut rng = ChaCha8Rng::seed_from_u64(9);
    let points: Vec<W6> = (0..300).map(|_| std::array::from_fn(|_| rng.random_range(-1.0..1.0))).collect();
    let mut ws = HullWorkspace::default();
    ws.build(&points, 1e-11).unwrap();
    check_invariants(&ws, &points, 1e-11);
}

/// min over the full hull's facets of the support value h(n_f).
fn full_min_support(points: &[W6]) -> f64 {
    let mut ws = HullWorkspace::default();
    assert_eq!(ws.build(points, 1e-11).unwrap(), HullShape::Full);
    ws.facets().map(|f| points.iter().map(|p| dot(&f.normal, p)).fold(f64::NEG_INFINITY, f64::max)).fold(f64::INFINITY, f64::min)
}

#[test]
fn nearest_facet_support_equals_the_full_hulls_minimum() {
    let mut rng = ChaCha8Rng::seed_from_u64(23);
    for trial in 0..40 {
        // origin inside for small shifts, outside for large ones
        let shift = if trial % 2 == 0 { 0.1 } else { 1.5 };
        let offset: W6 = std::array::from_fn(|_| shift * rng.random_range(-1.0..1.0));
        let points: Vec<W6> = (0..30).map(|_| std::array::from_fn(|i| offset[i] + rng.random_range(-1.0..1.0))).collect();
        let lazy = HullWorkspace::default().nearest_facet_support(&points, 1e-11).unwrap().unwrap();
        let full = full_min_support(&points);
        if full > 0.0 {
            assert!((lazy - full).abs() < 1e-10, "trial {trial}: lazy {lazy}, full {full}");
        } else {
            // outside: both are negative (the separating facet may differ)
            assert!(lazy < 1e-10, "trial {trial}: lazy {lazy}, full {full}");
        }
    }
}

#[test]
fn nearest_facet_support_of_a_flat_set_is_none() {
    let points: Vec<W6> = (0..10).map(|i| [i as f64, (i * i) as f64, 1.0, 0.0, 0.0, 0.0]).collect();
    assert_eq!(HullWorkspace::default().nearest_facet_support(&points, 1e-11).unwrap(), None);
}
