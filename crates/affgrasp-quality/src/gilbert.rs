//! Gilbert's minimum-norm-point iteration over a point set: cheap approximations used to skip
//! work, never as a final answer.

use crate::linalg::{dot, norm, sub, W6};

/// Where the iteration stopped.
pub(crate) struct GilbertPoint {
    /// A point of conv(w) (it only moves toward generators), approaching the nearest one to
    /// the origin.
    pub point: W6,
    /// Whether `point` certifies the origin outside: point·w_i > tolerance·|point| for all i.
    pub separates: bool,
}

/// Up to `iterations` steps of x ← x + λ(w* − x), with w* the generator most opposed to x and
/// λ the exact line search. Stops early once x separates the origin from every generator with
/// a duality gap |x| − min_i x̂·w_i below `gap` (relative to |x|), or when x reaches the origin.
pub(crate) fn gilbert(
    w: &[W6],
    iterations: usize,
    tolerance: f64,
    gap: f64,
) -> Option<GilbertPoint> {
    let mut x = *w.iter().min_by(|a, b| norm(a).total_cmp(&norm(b)))?;
    for _ in 0..iterations {
        let len = norm(&x);
        if len <= tolerance {
            return Some(GilbertPoint {
                point: x,
                separates: false,
            });
        }
        let (lowest, value) = w
            .iter()
            .map(|p| (p, dot(&x, p)))
            .min_by(|a, b| a.1.total_cmp(&b.1))?;
        if value > tolerance * len && len - value / len <= gap * len {
            break;
        }
        let step = sub(lowest, &x);
        let step_len2 = dot(&step, &step);
        if step_len2 == 0.0 {
            break;
        }
        let lambda = (-dot(&x, &step) / step_len2).clamp(0.0, 1.0);
        if lambda == 0.0 {
            break;
        }
        for (xi, si) in x.iter_mut().zip(&step) {
            *xi += lambda * si;
        }
    }
    let len = norm(&x);
    let separates = len > tolerance && w.iter().all(|p| dot(&x, p) > tolerance * len);
    Some(GilbertPoint {
        point: x,
        separates,
    })
}
