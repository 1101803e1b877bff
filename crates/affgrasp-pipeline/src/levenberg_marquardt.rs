//! Levenberg–Marquardt descent for the small geometric fits of the completion
//! ([`crate::circle_fit`], [`crate::ellipse_fit`]): Marquardt's damping scaled by the normal
//! matrix's diagonal, so that parameters in metres and in radians step alike.

use nalgebra::{SMatrix, SVector};

/// The damping at the start, its factor after a step that lowers the cost and after one that
/// does not; a damping past [`MAX_DAMPING`] ends the descent.
const START_DAMPING: f64 = 1e-3;
const EASE: f64 = 1.0 / 3.0;
const STIFFEN: f64 = 4.0;
const MAX_DAMPING: f64 = 1e10;

/// From `start`, at most `iterations` steps that each lower `cost`, the sum of squared
/// residuals whose normal equations (JᵀJ, Jᵀr) at a point `normal_equations` gives. Stops where
/// no damped step lowers the cost any more.
pub(crate) fn descend<const N: usize>(
    start: SVector<f64, N>,
    iterations: usize,
    cost: impl Fn(&SVector<f64, N>) -> f64,
    normal_equations: impl Fn(&SVector<f64, N>) -> (SMatrix<f64, N, N>, SVector<f64, N>),
) -> SVector<f64, N> {
    let (mut x, mut current, mut damping) = (start, cost(&start), START_DAMPING);
    for _ in 0..iterations {
        let (normal, gradient) = normal_equations(&x);
        let mut improved = false;
        while damping < MAX_DAMPING {
            let damped = normal + SMatrix::<f64, N, N>::from_diagonal(&normal.diagonal()) * damping;
            let Some(step) = damped.cholesky().map(|c| c.solve(&-gradient)) else { break };
            let next = x + step;
            let next_cost = cost(&next);
            if next_cost < current {
                (x, current, damping, improved) = (next, next_cost, damping * EASE, true);
                break;
            }
            damping *= STIFFEN;
        }
        if !improved {
            break;
        }
    }
    x
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::{Matrix2, Vector2};

    #[test]
    fn a_linear_least_squares_problem_is_solved_and_a_minimum_is_kept() {
        // Residuals (x − 1, 2 (y + 3)): the least at (1, −3).
        let cost = |v: &Vector2<f64>| (v.x - 1.0).powi(2) + (2.0 * (v.y + 3.0)).powi(2);
        let normal = |v: &Vector2<f64>| (Matrix2::new(1.0, 0.0, 0.0, 4.0), Vector2::new(v.x - 1.0, 4.0 * (v.y + 3.0)));
        let at = descend(Vector2::new(5.0, 5.0), 50, cost, normal);
        assert!((at - Vector2::new(1.0, -3.0)).norm() < 1e-9, "{at:?}");
        assert_eq!(descend(Vector2::new(1.0, -3.0), 50, cost, normal), Vector2::new(1.0, -3.0), "no step from the least");
    }
}
