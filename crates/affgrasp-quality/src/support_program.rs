//! The minimum-norm point of a few wrenches (the support Wolfe's algorithm finds), solved with
//! clarabel as the QP `min ½‖x‖² s.t. x = Sᵀα, 1ᵀα = 1, α ≥ 0`.
//!
//! Keeping x as a variable (rather than minimising ½αᵀSSᵀα) leaves the cancellation of
//! far-away wrenches to a near point in the linear constraints, where it costs no precision.
//! The program's shape depends only on the number m of wrenches, so one clarabel solver per m
//! is kept per thread and only the wrench values of A are replaced between solves: clarabel's
//! setup (KKT assembly, AMD ordering, symbolic factorisation) is paid once, not per grasp.
//! Equilibration is off because it would be computed for the first problem of each size only;
//! the caller scales the wrenches so that the distance is about 1 instead.

use crate::conic::{settings, Solution};
use crate::linalg::W6;
use crate::QualityError;
use clarabel::algebra::CscMatrix;
use clarabel::solver::SupportedConeT::{NonnegativeConeT, ZeroConeT};
use clarabel::solver::{DefaultSolver, IPSolver, SolverStatus};
use std::cell::RefCell;

/// The largest support: a full-dimensional simplex of 6-D space.
const MAX_SUPPORT: usize = 7;

/// Stored entries of A per α column: six wrench coordinates, the 1 of 1ᵀα, the −1 of −α ≥ 0.
const ENTRIES_PER_WRENCH: usize = 8;

thread_local! {
    static SOLVERS: RefCell<[Option<DefaultSolver<f64>>; MAX_SUPPORT]> =
        RefCell::new(std::array::from_fn(|_| None));
}

/// The minimum-norm point of conv{w / unit : w ∈ support}, times `unit`: the point
/// Σ α_k w_k with clarabel's weights α. `Ok(None)` when clarabel reports the (always
/// feasible) program infeasible.
pub(crate) fn support_min_norm(support: &[W6], unit: f64) -> Result<Option<W6>, QualityError> {
    let m = support.len();
    if m == 0 || m > MAX_SUPPORT {
        return Err(QualityError::InvalidWrenches("a minimum-norm support has between 1 and 7 wrenches"));
    }
    let values = a_values(support, unit);
    let alpha = SOLVERS.with(|cell| -> Result<Solution, QualityError> {
        let mut solvers = cell.borrow_mut();
        let slot = &mut solvers[m - 1];
        let solver = match slot {
            Some(solver) => {
                solver.update_A(&values).map_err(|e| setup_error(e.to_string()))?;
                solver
            }
            None => slot.insert(new_solver(m, values)?),
        };
        solver.solve();
        match solver.solution.status {
            SolverStatus::Solved | SolverStatus::AlmostSolved => Ok(Some(solver.solution.x[..m].to_vec())),
            SolverStatus::PrimalInfeasible | SolverStatus::AlmostPrimalInfeasible => Ok(None),
            status => Err(QualityError::SolverFailed { problem: PROBLEM, status: format!("{status:?}") }),
        }
    })?;
    Ok(alpha.map(|alpha| {
        let mut x = [0.0; 6];
        for (w, &l) in support.iter().zip(&alpha) {
            for (xc, wc) in x.iter_mut().zip(w) {
                *xc += l * wc;
            }
        }
        x
    }))
}

const PROBLEM: &str = "support minimum-norm";

fn setup_error(message: String) -> QualityError {
    QualityError::SolverSetup { problem: PROBLEM, message }
}

/// A's stored values in column order: per α_k the wrench w_k / unit, 1, −1; then −1 per x_r.
fn a_values(support: &[W6], unit: f64) -> Vec<f64> {
    let mut v = Vec::with_capacity(ENTRIES_PER_WRENCH * support.len() + 6);
    for w in support {
        v.extend(w.iter().map(|c| c / unit));
        v.extend([1.0, -1.0]);
    }
    v.extend([-1.0; 6]);
    v
}

/// A clarabel solver for m support wrenches, variables [α (m), x (6)], rows
/// [x = Sᵀα (6), 1ᵀα = 1 (1), −α ≥ 0 (m)]. Every wrench coordinate is stored, zero or not, so
/// that later values fit the same sparsity pattern.
fn new_solver(m: usize, values: Vec<f64>) -> Result<DefaultSolver<f64>, QualityError> {
    let n = m + 6;
    let mut colptr = Vec::with_capacity(n + 1);
    let mut rowval = Vec::with_capacity(values.len());
    colptr.push(0);
    for k in 0..m {
        rowval.extend(0..7);
        rowval.push(7 + k);
        colptr.push(rowval.len());
    }
    for r in 0..6 {
        rowval.push(r);
        colptr.push(rowval.len());
    }
    let a = CscMatrix::new(7 + m, n, colptr, rowval, values);
    let p = CscMatrix::new(n, n, (0..=n).map(|c| c.saturating_sub(m)).collect(), (m..n).collect(), vec![1.0; 6]);
    let mut b = vec![0.0; 7 + m];
    b[6] = 1.0;
    let mut settings = settings();
    settings.equilibrate_enable = false;
    DefaultSolver::new(&p, &vec![0.0; n], &a, &b, &[ZeroConeT(7), NonnegativeConeT(m)], settings).map_err(|e| setup_error(e.to_string()))
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Solving sizes in turn on the kept solvers gives the same points as fresh solvers: the
    /// data update replaces everything that differs between grasps.
    #[test]
    fn reused_solvers_match_fresh_ones() {
        let tri: [W6; 3] = [[1.0, -1.0, 0.0, 0.5, 0.0, 0.0], [1.0, 1.0, 0.0, 0.0, 0.0, 0.0], [2.0, 0.0, 1.0, 0.0, 0.0, 0.0]];
        let seg: [W6; 3] = [[0.0, 3.0, 1.0, 0.0, 0.0, 0.0], [0.0, 3.0, -1.0, 0.0, 0.0, 0.0], [0.0, 4.0, 0.0, 0.0, 0.0, 2.0]];
        let first = support_min_norm(&tri, 1.0).unwrap().unwrap();
        let second = support_min_norm(&seg, 3.0).unwrap().unwrap();
        let again = support_min_norm(&tri, 1.0).unwrap().unwrap();
        assert_eq!(first, again);
        // the nearest point of the second set is (0, 3, 0, 0, 0, 0)
        assert!((second[1] - 3.0).abs() < 1e-8 && second[2].abs() < 1e-8, "{second:?}");
    }

    #[test]
    fn sizes_outside_one_to_seven_are_errors() {
        assert!(support_min_norm(&[], 1.0).is_err());
        assert!(support_min_norm(&[[1.0; 6]; 8], 1.0).is_err());
    }
}
