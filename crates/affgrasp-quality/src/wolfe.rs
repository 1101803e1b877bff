//! Wolfe's minimum-norm-point algorithm over a 6-D point set (P. Wolfe, "Finding the nearest
//! point in a polytope", Math. Programming 11, 1976).
//!
//! It is an active-set method: it keeps a "corral" S of affinely independent points whose
//! affine hull's nearest point to the origin lies inside conv(S). A major cycle adds the point
//! most opposed to the current x; minor cycles drop points until the corral property holds
//! again. It ends in finitely many steps with the exact support of the nearest point (at most
//! 6 points when the origin is outside, 7 when it is inside). That support is what the clarabel
//! minimum-norm program is then solved on, and whether the origin is outside decides whether
//! the hull is needed at all. Nothing returned here is trusted without a check: the separation
//! certificate is verified against every point, and the clarabel answer on the support is
//! accepted only when it is feasible for all of them.

use crate::linalg::{dot, norm, W6};

/// At most this many points in a corral: a full-dimensional simplex of 6-D space.
const MAX_SUPPORT: usize = 7;

/// Stop when the duality gap |x|² − min_i x·w_i is below this, relative to max_i |w_i|².
const OPTIMALITY_GAP: f64 = 1e-14;

/// A barycentric weight at or below this counts as zero (the point leaves the corral).
const ZERO_WEIGHT: f64 = 1e-13;

/// A Cholesky pivot at or below this (relative to the largest squared difference) means the
/// corral is affinely dependent to working precision; the iteration stops there.
const DEPENDENT_PIVOT: f64 = 1e-20;

/// Major cycles before giving up on convergence (the answer is then still a point of the hull
/// and a valid, if loose, support; the callers verify everything they use).
const MAX_MAJOR_CYCLES: usize = 200;

/// Where Wolfe's iteration ended.
#[derive(Debug, Clone, Copy)]
pub(crate) struct MinNormPoint {
    /// The point of conv(w) nearest the origin (to working precision).
    pub point: W6,
    /// Indices into `w` of the final corral: `point` is a convex combination of these.
    support: [usize; MAX_SUPPORT],
    support_len: usize,
    /// Whether `point` certifies the origin outside: point·w_i > tolerance·|point| for all i,
    /// checked exactly against every point.
    pub separates: bool,
}

impl MinNormPoint {
    /// Indices of the points whose convex hull contains [`MinNormPoint::point`].
    pub fn support(&self) -> &[usize] {
        &self.support[..self.support_len]
    }
}

/// The corral: indices, their barycentric weights, and the point they combine to.
struct Corral {
    index: [usize; MAX_SUPPORT],
    weight: [f64; MAX_SUPPORT],
    len: usize,
}

impl Corral {
    fn combination(&self, w: &[W6], weights: &[f64]) -> W6 {
        let mut x = [0.0; 6];
        for (&i, &l) in self.index[..self.len].iter().zip(weights) {
            for (xc, wc) in x.iter_mut().zip(&w[i]) {
                *xc += l * wc;
            }
        }
        x
    }

    fn remove(&mut self, slot: usize) {
        self.index.copy_within(slot + 1..self.len, slot);
        self.weight.copy_within(slot + 1..self.len, slot);
        self.len -= 1;
    }

    /// Barycentric coordinates μ (Σμ = 1) of the point of the corral's affine hull nearest
    /// the origin, or `None` when the corral is affinely dependent to working precision.
    ///
    /// With d_k = w_{s_k} − w_{s_0}, the point is w_{s_0} + Σ c_k d_k with (DᵀD) c = −Dᵀw_{s_0},
    /// solved by Cholesky (at most 6×6).
    fn affine_minimizer(&self, w: &[W6], scale2: f64) -> Option<[f64; MAX_SUPPORT]> {
        let m = self.len - 1;
        let base = &w[self.index[0]];
        let mut d = [[0.0; 6]; MAX_SUPPORT - 1];
        for k in 0..m {
            let p = &w[self.index[k + 1]];
            d[k] = std::array::from_fn(|c| p[c] - base[c]);
        }
        let mut g = [[0.0; MAX_SUPPORT - 1]; MAX_SUPPORT - 1];
        let mut rhs = [0.0; MAX_SUPPORT - 1];
        for r in 0..m {
            for c in 0..=r {
                g[r][c] = dot(&d[r], &d[c]);
            }
            rhs[r] = -dot(&d[r], base);
        }
        // In-place Cholesky G = L Lᵀ (lower triangle).
        for r in 0..m {
            for c in 0..=r {
                let mut s = g[r][c];
                for (a, b) in g[r][..c].iter().zip(&g[c][..c]) {
                    s -= a * b;
                }
                if r == c {
                    if s.is_nan() || s <= DEPENDENT_PIVOT * scale2 {
                        return None;
                    }
                    g[r][r] = s.sqrt();
                } else {
                    g[r][c] = s / g[c][c];
                }
            }
        }
        let mut y = [0.0; MAX_SUPPORT - 1];
        for r in 0..m {
            let s: f64 = (0..r).map(|k| g[r][k] * y[k]).sum();
            y[r] = (rhs[r] - s) / g[r][r];
        }
        let mut c = [0.0; MAX_SUPPORT - 1];
        for r in (0..m).rev() {
            let s: f64 = (r + 1..m).map(|k| g[k][r] * c[k]).sum();
            c[r] = (y[r] - s) / g[r][r];
        }
        let mut mu = [0.0; MAX_SUPPORT];
        mu[0] = 1.0 - c[..m].iter().sum::<f64>();
        mu[1..=m].copy_from_slice(&c[..m]);
        Some(mu)
    }
}

/// The minimum-norm point of conv(`w`) by Wolfe's algorithm; `None` for an empty set.
/// `tolerance` (absolute) is the distance below which the origin counts as reached and the
/// margin of the separation certificate.
pub(crate) fn wolfe(w: &[W6], tolerance: f64) -> Option<MinNormPoint> {
    let first = (0..w.len()).min_by(|&a, &b| norm(&w[a]).total_cmp(&norm(&w[b])))?;
    let scale2 = w.iter().map(|p| dot(p, p)).fold(0.0, f64::max);
    let mut corral = Corral { index: [0; MAX_SUPPORT], weight: [0.0; MAX_SUPPORT], len: 1 };
    corral.index[0] = first;
    corral.weight[0] = 1.0;
    let mut x = w[first];
    'major: for _ in 0..MAX_MAJOR_CYCLES {
        let len2 = dot(&x, &x);
        if len2.sqrt() <= tolerance || corral.len == MAX_SUPPORT {
            break;
        }
        let (entering, value) = w.iter().enumerate().map(|(i, p)| (i, dot(&x, p))).min_by(|a, b| a.1.total_cmp(&b.1))?;
        if len2 - value <= OPTIMALITY_GAP * scale2 || corral.index[..corral.len].contains(&entering) {
            break;
        }
        let previous = (corral.index, corral.weight, corral.len);
        corral.index[corral.len] = entering;
        corral.weight[corral.len] = 0.0;
        corral.len += 1;
        loop {
            let Some(mu) = corral.affine_minimizer(w, scale2) else {
                (corral.index, corral.weight, corral.len) = previous;
                break 'major;
            };
            if mu[..corral.len].iter().all(|&m| m > ZERO_WEIGHT) {
                corral.weight[..corral.len].copy_from_slice(&mu[..corral.len]);
                break;
            }
            // Move from the weights toward μ until the first weight reaches zero, then drop
            // every point whose weight is (numerically) zero; the one that hit zero first
            // always goes, so each minor cycle shrinks the corral.
            let len = corral.len;
            let (mut theta, mut blocking) = (f64::INFINITY, 0);
            for (k, (&l, &m)) in corral.weight[..len].iter().zip(&mu).enumerate() {
                if m <= ZERO_WEIGHT {
                    // l ≤ m means the weight is already (numerically) zero: no step at all.
                    let step = if l > m { l / (l - m) } else { 0.0 };
                    if step < theta {
                        (theta, blocking) = (step, k);
                    }
                }
            }
            for (l, &m) in corral.weight[..len].iter_mut().zip(&mu) {
                *l += theta * (m - *l);
            }
            corral.weight[blocking] = 0.0;
            let mut k = 0;
            while k < corral.len {
                if corral.weight[k] <= ZERO_WEIGHT {
                    corral.remove(k);
                } else {
                    k += 1;
                }
            }
            let total: f64 = corral.weight[..corral.len].iter().sum();
            for l in &mut corral.weight[..corral.len] {
                *l /= total;
            }
        }
        x = corral.combination(w, &corral.weight[..corral.len]);
    }
    let len = norm(&x);
    let separates = len > tolerance && w.iter().all(|p| dot(&x, p) > tolerance * len);
    Some(MinNormPoint { point: x, support: corral.index, support_len: corral.len, separates })
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The nearest point of the segment from (1, −1, 0…) to (1, 1, 0…) is (1, 0, 0…), with
    /// both end points in the support.
    #[test]
    fn nearest_point_of_a_segment() {
        let w = [[1.0, -1.0, 0.0, 0.0, 0.0, 0.0], [1.0, 1.0, 0.0, 0.0, 0.0, 0.0], [3.0, 0.0, 1.0, 0.0, 0.0, 0.0]];
        let m = wolfe(&w, 1e-12).unwrap();
        assert!(m.separates);
        assert!((m.point[0] - 1.0).abs() < 1e-14 && norm(&m.point) < 1.0 + 1e-14);
        let mut s = m.support().to_vec();
        s.sort_unstable();
        assert_eq!(s, vec![0, 1]);
    }

    /// ±e_i: the origin is inside, Wolfe reaches it with a full simplex and does not separate.
    #[test]
    fn origin_inside_is_reached() {
        let mut w = Vec::new();
        for i in 0..6 {
            for s in [1.0, -1.0] {
                let mut p = [0.0; 6];
                p[i] = s;
                w.push(p);
            }
        }
        let m = wolfe(&w, 1e-11).unwrap();
        assert!(!m.separates);
        assert!(norm(&m.point) <= 1e-11);
    }

    /// The nearest point of the standard simplex conv(e_1..e_6) is its centroid (1/6, …),
    /// whose support is all six vertices.
    #[test]
    fn nearest_point_of_a_face_is_its_centroid() {
        let w: Vec<W6> = (0..6).map(|i| std::array::from_fn(|c| if c == i { 1.0 } else { 0.0 })).collect();
        let m = wolfe(&w, 1e-12).unwrap();
        assert!(m.point.iter().all(|&v| (v - 1.0 / 6.0).abs() < 1e-14), "{:?}", m.point);
        assert_eq!(m.support().len(), 6);
    }
}
