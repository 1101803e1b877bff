//! Projected Levenberg–Marquardt on all 13 variables of the fingertip fit, with the analytic
//! Jacobian of the closed-form finger kinematics. Stack-only: fixed-size matrices throughout.

use super::{FingertipIkOptions, FitState, Problem, VARIABLES};
use nalgebra::{Matrix3, Rotation3, SMatrix, SVector, Vector3};

/// A step that lowers the cost by less than this fraction of it ends the refinement (targets no
/// hand reaches exactly stall at a positive cost; exact ones fall far faster).
const STALLED: f64 = 1e-8;

/// Jacobian rows of one finger (3 position, 3 weighted normal residuals).
type Block = SMatrix<f64, 6, VARIABLES>;

impl Problem<'_> {
    /// Projected Levenberg–Marquardt with Marquardt scaling; returns the best state and iterations.
    pub(super) fn refine(&self, mut state: FitState, options: &FingertipIkOptions) -> (FitState, usize) {
        let mut cost = self.cost(&state);
        let target_cost = 3.0 * options.tolerance * options.tolerance;
        let mut damping = 1e-3;
        let mut iterations = 0;
        while iterations < options.max_iterations && cost > target_cost {
            iterations += 1;
            let (jtj, jtr) = self.normal_equations(&state);
            let mut accepted = false;
            for _ in 0..8 {
                let mut a = jtj;
                for k in 0..VARIABLES {
                    a[(k, k)] += damping * jtj[(k, k)].max(1e-12) + 1e-12;
                }
                let Some(chol) = a.cholesky() else {
                    damping *= 10.0;
                    continue;
                };
                let step = chol.solve(&(-jtr));
                let candidate = self.apply(&state, &step);
                let candidate_cost = self.cost(&candidate);
                if candidate_cost < cost {
                    let improvement = cost - candidate_cost;
                    state = candidate;
                    cost = candidate_cost;
                    damping = (damping / 3.0).max(1e-9);
                    accepted = true;
                    if improvement <= STALLED * cost {
                        return (state, iterations);
                    }
                    break;
                }
                damping *= 4.0;
            }
            if !accepted {
                break;
            }
        }
        (state, iterations)
    }

    fn apply(&self, s: &FitState, step: &SVector<f64, VARIABLES>) -> FitState {
        let omega = Vector3::new(step[3], step[4], step[5]);
        let mut joints = s.joints;
        for (k, value) in joints.iter_mut().enumerate() {
            *value += step[6 + k];
        }
        self.clamp(&mut joints);
        FitState {
            rotation: Rotation3::new(omega) * s.rotation,
            translation: s.translation + Vector3::new(step[0], step[1], step[2]),
            joints,
        }
    }

    /// JᵀJ and Jᵀr for the 18 residuals (per finger: 3 position, 3 weighted normal) and the 13
    /// variables (δt, δω with R ← exp(δω)·R, swivel, 6 flexions).
    fn normal_equations(&self, s: &FitState) -> (SMatrix<f64, VARIABLES, VARIABLES>, SVector<f64, VARIABLES>) {
        let states = self.states(s);
        let mut jtj = SMatrix::<f64, VARIABLES, VARIABLES>::zeros();
        let mut jtr = SVector::<f64, VARIABLES>::zeros();
        let w = self.weight;
        for (i, f) in states.iter().enumerate() {
            let r = &s.rotation;
            let c = r * f.contact.coords + s.translation;
            let m = r * f.normal;
            let mut block = Block::zeros();
            let mut residual = SVector::<f64, 6>::zeros();
            residual.fixed_rows_mut::<3>(0).copy_from(&(c - self.positions[i]));
            residual.fixed_rows_mut::<3>(3).copy_from(&((m + self.normals[i]) * w));
            block.fixed_view_mut::<3, 3>(0, 0).copy_from(&Matrix3::identity());
            block.fixed_view_mut::<3, 3>(0, 3).copy_from(&(-(c - s.translation).cross_matrix()));
            block.fixed_view_mut::<3, 3>(3, 3).copy_from(&(-m.cross_matrix() * w));
            let mut column = |col: usize, axis: Vector3<f64>, pivot: Vector3<f64>| {
                block.fixed_view_mut::<3, 1>(0, col).copy_from(&axis.cross(&(c - pivot)));
                block.fixed_view_mut::<3, 1>(3, col).copy_from(&(axis.cross(&m) * w));
            };
            column(6, r * f.swivel_axis, r * f.knuckle.coords + s.translation);
            let axis = r * f.flexion_axis;
            column(7 + 2 * i, axis, r * f.proximal.coords + s.translation);
            column(8 + 2 * i, axis, r * f.distal.coords + s.translation);
            jtj += block.transpose() * block;
            jtr += block.transpose() * residual;
        }
        (jtj, jtr)
    }
}
