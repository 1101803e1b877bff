//! Linear and second-order-cone programs over a wrench set, solved with clarabel.
//!
//! `W` is the n×6 matrix whose rows are the generator wrenches w_i.

use crate::conic::{solve, Triplets};
use crate::linalg::{dot, norm, W6};
use crate::support_program::support_min_norm;
use crate::wolfe::{wolfe, MinNormPoint};
use crate::wrench::Wrench;
use crate::QualityError;
use clarabel::solver::SupportedConeT::{NonnegativeConeT, SecondOrderConeT, ZeroConeT};

/// Below this, the force-closure LP's smallest weight t* counts as zero (clarabel answers to
/// about 1e-10; a grasp that needs a weight this small is on the boundary).
pub const FORCE_CLOSURE_WEIGHT_TOLERANCE: f64 = 1e-9;

pub(crate) fn to_w6(wrenches: &[Wrench]) -> Result<Vec<W6>, QualityError> {
    if wrenches.is_empty() {
        return Err(QualityError::InvalidWrenches("the wrench set is empty"));
    }
    wrenches
        .iter()
        .map(|w| {
            if w.iter().all(|v| v.is_finite()) {
                Ok([w[0], w[1], w[2], w[3], w[4], w[5]])
            } else {
                Err(QualityError::InvalidWrenches("a wrench has a non-finite coordinate"))
            }
        })
        .collect()
}

/// The force-closure LP: `max t  s.t.  Wᵀα = 0, 1ᵀα = 1, α_i ≥ t`. Returns t*, or `None`
/// when the origin is not in the hull at all. t* > 0 means some strictly positive
/// combination of all wrenches balances, i.e. the origin is in the relative interior.
pub(crate) fn balancing_weight(w: &[W6]) -> Result<Option<f64>, QualityError> {
    let n = w.len();
    let t = n;
    let mut q = vec![0.0; n + 1];
    q[t] = -1.0;
    let mut a = Triplets::new(7 + n, n + 1);
    let mut b = vec![0.0; 7 + n];
    for (i, wi) in w.iter().enumerate() {
        for (r, &v) in wi.iter().enumerate() {
            a.push(r, i, v);
        }
        a.push(6, i, 1.0);
        // slack α_i − t ≥ 0
        a.push(7 + i, i, -1.0);
        a.push(7 + i, t, 1.0);
    }
    b[6] = 1.0;
    let x = solve("force-closure", &q, a, &b, &[ZeroConeT(7), NonnegativeConeT(n)])?;
    Ok(x.map(|x| x[t]))
}

/// The ray-shooting LP `max t  s.t.  Wᵀα = t·u, α ≥ 0, 1ᵀα ≤ 1` for unit `u`: how far the ray
/// from the origin along `u` stays inside conv(W ∪ {0}). With the origin inside the hull this
/// is the distance to the hull boundary along `u`, at least ε and equal to ε along the normal
/// of the nearest facet.
pub(crate) fn ray_length(w: &[W6], u: &W6) -> Result<f64, QualityError> {
    let n = w.len();
    let t = n;
    let mut q = vec![0.0; n + 1];
    q[t] = -1.0;
    let mut a = Triplets::new(6 + n + 1, n + 1);
    let mut b = vec![0.0; 6 + n + 1];
    for (i, wi) in w.iter().enumerate() {
        for (r, &v) in wi.iter().enumerate() {
            a.push(r, i, v);
        }
        a.push(6 + i, i, -1.0);
        a.push(6 + n, i, 1.0);
    }
    for (r, &v) in u.iter().enumerate() {
        a.push(r, t, -v);
    }
    b[6 + n] = 1.0;
    let x = solve("ray-shooting", &q, a, &b, &[ZeroConeT(6), NonnegativeConeT(n + 1)])?;
    // α = 0, t = 0 is always feasible, so infeasibility is a solver failure.
    let x = x.ok_or(QualityError::SolverFailed { problem: "ray-shooting", status: "PrimalInfeasible".into() })?;
    Ok(x[t])
}

/// The distance from the origin to conv(W): the minimum-norm point problem
/// `min ‖Wᵀα‖ s.t. α ≥ 0, 1ᵀα = 1`, solved with clarabel in its dual form
/// `max t  s.t.  u·w_i ≤ −t ∀i, ‖u‖ ≤ 1` (a unit direction −u that all wrenches lie at least t
/// along). Strong duality makes t* the distance when the origin is outside and 0 (at u = 0)
/// when it is inside.
///
/// Clarabel's time grows with the number of wrenches, and only the few that support the
/// nearest point matter, so the program is first solved on the support `nearest` found by
/// Wolfe's algorithm (at most 7 wrenches): as the primal QP of [`support_min_norm`] when Wolfe
/// separated the origin, in the dual form above when it did not (distance about zero). Its
/// value t is the distance to a sub-hull, hence an upper bound of the full distance. It is kept when it is at most `accept_below` (a caller that
/// only needs to know the distance is that small), or when its direction u is feasible for
/// **all** wrenches, which makes t also a lower bound, hence exact. Otherwise the full program
/// is solved.
pub(crate) fn hull_distance_from(w: &[W6], nearest: &MinNormPoint, accept_below: f64) -> Result<f64, QualityError> {
    let scale = w.iter().map(norm).fold(0.0, f64::max);
    let support = nearest.support();
    if support.len() < w.len() {
        if let Some(t) = support_distance(w, nearest, accept_below, scale) {
            return Ok(t);
        }
    }
    Ok(dual_min_norm(w)?.1.max(0.0))
}

/// The distance to the hull of the support when it is accepted (see [`hull_distance_from`]),
/// `None` when the full program is needed: the answer is not certified, or clarabel did not
/// solve the small program.
fn support_distance(w: &[W6], nearest: &MinNormPoint, accept_below: f64, scale: f64) -> Option<f64> {
    let support = nearest.support();
    let mut sub = [[0.0; 6]; 7];
    for (s, &i) in sub.iter_mut().zip(support) {
        *s = w[i];
    }
    let sub = &sub[..support.len()];
    if nearest.separates {
        // Solved on the support scaled to a distance of about 1, so that clarabel's absolute
        // tolerances are relative to the distance.
        let x = support_min_norm(sub, norm(&nearest.point)).ok()??;
        let t = norm(&x);
        let lowest = w.iter().map(|p| dot(&x, p)).fold(f64::INFINITY, f64::min);
        (t <= accept_below || lowest / t >= t - CERTIFICATE_TOLERANCE * scale).then_some(t)
    } else {
        // The origin is on (or within the tolerance of) the hull: the distance is about zero,
        // which the dual program gives to clarabel's absolute accuracy.
        let (u, t) = dual_min_norm(sub).ok()?;
        let t = t.max(0.0);
        let feasible = || w.iter().all(|p| dot(&u, p) <= -t + CERTIFICATE_TOLERANCE * scale);
        (t <= accept_below || feasible()).then_some(t)
    }
}

/// [`hull_distance_from`] with its own Wolfe iteration, accepting only exact answers.
pub(crate) fn hull_distance(w: &[W6]) -> Result<f64, QualityError> {
    let scale = w.iter().map(norm).fold(0.0, f64::max);
    match wolfe(w, 1e-12 * scale) {
        Some(nearest) => hull_distance_from(w, &nearest, f64::NEG_INFINITY),
        None => Err(QualityError::InvalidWrenches("the wrench set is empty")),
    }
}

/// How far (relative to the largest wrench norm) a wrench may violate the sub-problem's
/// certificate and still count as satisfying it: clarabel's own accuracy.
const CERTIFICATE_TOLERANCE: f64 = 1e-9;

/// The dual minimum-norm SOCP over `w`: returns (u, t*).
fn dual_min_norm(w: &[W6]) -> Result<(W6, f64), QualityError> {
    let n = w.len();
    // x = [u (6), t]; minimise −t.
    let mut q = [0.0; 7];
    q[6] = -1.0;
    let mut a = Triplets::new(n + 7, 7);
    let mut b = vec![0.0; n + 7];
    for (i, wi) in w.iter().enumerate() {
        // slack −u·w_i − t ≥ 0
        for (c, &v) in wi.iter().enumerate() {
            a.push(i, c, v);
        }
        a.push(i, 6, 1.0);
    }
    // (1, u) in the second-order cone
    b[n] = 1.0;
    for c in 0..6 {
        a.push(n + 1 + c, c, -1.0);
    }
    let x = solve("minimum-norm", &q, a, &b, &[NonnegativeConeT(n), SecondOrderConeT(7)])?;
    let x = x.ok_or(QualityError::SolverFailed { problem: "minimum-norm", status: "PrimalInfeasible".into() })?;
    Ok(([x[0], x[1], x[2], x[3], x[4], x[5]], x[6]))
}

/// Boundary distance of conv(W ∪ {0}) along `direction` (normalised here), by the
/// ray-shooting LP. Equals the distance to the hull boundary along `direction` when the origin
/// is inside the hull.
pub fn ray_shoot(wrenches: &[Wrench], direction: &Wrench) -> Result<f64, QualityError> {
    let w = to_w6(wrenches)?;
    let len = direction.norm();
    if !(len.is_finite() && len > 0.0) {
        return Err(QualityError::InvalidDirection);
    }
    let u = direction / len;
    ray_length(&w, &[u[0], u[1], u[2], u[3], u[4], u[5]])
}

/// Distance from the origin to the convex hull of `wrenches` (0 when the origin is inside),
/// by the minimum-norm-point SOCP.
pub fn distance_to_hull(wrenches: &[Wrench]) -> Result<f64, QualityError> {
    hull_distance(&to_w6(wrenches)?)
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::{Rng, SeedableRng};
    use rand_chacha::ChaCha8Rng;

    /// Random sets pushed away from the origin: the program on Wolfe's support must be
    /// accepted (certified against every wrench) and agree with the full program.
    #[test]
    fn support_distance_is_accepted_and_equals_the_full_program() {
        let mut rng = ChaCha8Rng::seed_from_u64(17);
        let mut separated = 0;
        for _ in 0..30 {
            let shift: W6 = std::array::from_fn(|_| rng.random_range(-1.0..1.0));
            let w: Vec<W6> = (0..24).map(|_| std::array::from_fn(|i| shift[i] + 0.6 * rng.random_range(-1.0..1.0))).collect();
            let scale = w.iter().map(norm).fold(0.0, f64::max);
            let nearest = wolfe(&w, 1e-12 * scale).unwrap();
            separated += usize::from(nearest.separates);
            let full = dual_min_norm(&w).unwrap().1.max(0.0);
            let fast = support_distance(&w, &nearest, f64::NEG_INFINITY, scale).expect("the support program is certified");
            assert!((full - fast).abs() < 1e-8, "full {full}, restricted {fast}");
            assert!((hull_distance(&w).unwrap() - full).abs() < 1e-8);
        }
        assert!(separated > 10, "only {separated} sets with the origin outside");
    }

    /// The nearest point of a segment from (1, −1, 0…) to (1, 1, 0…) is (1, 0, 0…).
    #[test]
    fn distance_to_a_segment() {
        let w = [[1.0, -1.0, 0.0, 0.0, 0.0, 0.0], [1.0, 1.0, 0.0, 0.0, 0.0, 0.0]];
        assert!((hull_distance(&w).unwrap() - 1.0).abs() < 1e-8);
        let w = [[3.0, 4.0, 0.0, 0.0, 0.0, 0.0]];
        assert!((hull_distance(&w).unwrap() - 5.0).abs() < 1e-8);
    }

    #[test]
    fn origin_inside_is_at_distance_zero() {
        let mut w = Vec::new();
        for i in 0..6 {
            for s in [1.0, -1.0] {
                let mut p = [0.0; 6];
                p[i] = s;
                w.push(p);
            }
        }
        assert!(hull_distance(&w).unwrap() < 1e-8);
    }
}
