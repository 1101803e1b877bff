//! Small fixed-size 6-D linear algebra for the hull (plain arrays: no allocation, easy to inline).

/// A point or vector of wrench space.
pub(crate) type W6 = [f64; 6];

#[inline]
pub(crate) fn dot(a: &W6, b: &W6) -> f64 {
    a[0] * b[0] + a[1] * b[1] + a[2] * b[2] + a[3] * b[3] + a[4] * b[4] + a[5] * b[5]
}

#[inline]
pub(crate) fn sub(a: &W6, b: &W6) -> W6 {
    [a[0] - b[0], a[1] - b[1], a[2] - b[2], a[3] - b[3], a[4] - b[4], a[5] - b[5]]
}

#[inline]
pub(crate) fn norm(a: &W6) -> f64 {
    dot(a, a).sqrt()
}

/// The unit normal of the hyperplane through six points, up to sign, or `None` when the
/// points are affinely dependent to working precision (a zero pivot).
///
/// Gaussian elimination with full pivoting on the 5×6 matrix of differences `p_i − p_0`; the
/// column that is left without a pivot is the free variable of the null vector.
pub(crate) fn hyperplane_normal(points: &[&W6; 6]) -> Option<W6> {
    let mut m = [[0.0; 6]; 5];
    for r in 0..5 {
        m[r] = sub(points[r + 1], points[0]);
    }
    let mut columns = [0usize, 1, 2, 3, 4, 5];
    for k in 0..5 {
        let (mut best_r, mut best_c, mut best) = (k, k, 0.0);
        for (r, row) in m.iter().enumerate().skip(k) {
            for (c, v) in row.iter().enumerate().skip(k) {
                if v.abs() > best {
                    (best_r, best_c, best) = (r, c, v.abs());
                }
            }
        }
        if !(best > 0.0 && best.is_finite()) {
            return None;
        }
        m.swap(k, best_r);
        if best_c != k {
            for row in m.iter_mut() {
                row.swap(k, best_c);
            }
            columns.swap(k, best_c);
        }
        let pivot_row = m[k];
        for row in m.iter_mut().skip(k + 1) {
            let f = row[k] / pivot_row[k];
            if f != 0.0 {
                for c in k..6 {
                    row[c] -= f * pivot_row[c];
                }
            }
        }
    }
    let mut x = [0.0; 6];
    x[5] = 1.0;
    for k in (0..5).rev() {
        let mut acc = 0.0;
        for c in k + 1..6 {
            acc += m[k][c] * x[c];
        }
        x[k] = -acc / m[k][k];
    }
    let mut normal = [0.0; 6];
    for (c, &col) in columns.iter().enumerate() {
        normal[col] = x[c];
    }
    let len = norm(&normal);
    if !(len > 0.0 && len.is_finite()) {
        return None;
    }
    Some(normal.map(|v| v / len))
}

/// Greedily picks affinely independent points: first the point farthest from the centroid,
/// then repeatedly the point farthest from the affine hull of those picked. Stops at 7 points
/// (a full-dimensional simplex) or when no point is farther than `flat_tolerance`.
/// Returns the picked indices and their count; fewer than 7 means the set is flat (its affine
/// dimension is the count minus one).
pub(crate) fn spanning_simplex(points: &[W6], flat_tolerance: f64) -> ([usize; 7], usize) {
    let mut picked = [0usize; 7];
    if points.is_empty() {
        return (picked, 0);
    }
    let mut centroid = [0.0; 6];
    for p in points {
        for (c, v) in centroid.iter_mut().zip(p) {
            *c += v;
        }
    }
    let inv = 1.0 / points.len() as f64;
    centroid = centroid.map(|c| c * inv);
    let first = farthest(points, |p| norm(&sub(p, &centroid)));
    picked[0] = first;
    let origin = points[first];
    let mut basis = [[0.0; 6]; 6];
    let mut rank = 0;
    while rank < 6 {
        let residual_of = |p: &W6| -> W6 {
            let mut r = sub(p, &origin);
            // Two Gram–Schmidt sweeps keep the residual orthogonal to working precision.
            for _ in 0..2 {
                for b in &basis[..rank] {
                    let d = dot(&r, b);
                    for (ri, bi) in r.iter_mut().zip(b) {
                        *ri -= d * bi;
                    }
                }
            }
            r
        };
        let next = farthest(points, |p| norm(&residual_of(p)));
        let r = residual_of(&points[next]);
        let len = norm(&r);
        if len <= flat_tolerance {
            break;
        }
        basis[rank] = r.map(|v| v / len);
        rank += 1;
        picked[rank] = next;
    }
    (picked, rank + 1)
}

fn farthest(points: &[W6], distance: impl Fn(&W6) -> f64) -> usize {
    let mut best = (0, f64::NEG_INFINITY);
    for (i, p) in points.iter().enumerate() {
        let d = distance(p);
        if d > best.1 {
            best = (i, d);
        }
    }
    best.0
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn normal_of_a_coordinate_hyperplane() {
        let pts: Vec<W6> = (0..6)
            .map(|i| {
                let mut p = [0.0; 6];
                if i > 0 {
                    p[i - 1] = 1.0 + i as f64;
                }
                p[5] = 2.0;
                p
            })
            .collect();
        let refs = [&pts[0], &pts[1], &pts[2], &pts[3], &pts[4], &pts[5]];
        let n = hyperplane_normal(&refs).unwrap();
        assert!((n[5].abs() - 1.0).abs() < 1e-15, "{n:?}");
    }

    #[test]
    fn dependent_points_have_no_normal() {
        let pts: Vec<W6> = (0..6).map(|i| [i as f64, 2.0 * i as f64, 0.0, 0.0, 0.0, 0.0]).collect();
        let refs = [&pts[0], &pts[1], &pts[2], &pts[3], &pts[4], &pts[5]];
        assert!(hyperplane_normal(&refs).is_none());
    }

    #[test]
    fn flat_sets_stop_early() {
        let pts: Vec<W6> = (0..10).map(|i| [i as f64, (i * i) as f64, 1.0, 0.0, 0.0, 0.0]).collect();
        assert_eq!(spanning_simplex(&pts, 1e-9).1, 3);
    }
}
