//! The convex programs solved with clarabel (`min ½xᵀPx + qᵀx  s.t.  Ax + s = b, s ∈ K`).

use crate::QualityError;
use clarabel::algebra::CscMatrix;
use clarabel::solver::{DefaultSettings, DefaultSettingsBuilder, DefaultSolver, IPSolver, SolverStatus, SupportedConeT};

/// Sparse matrix assembly in triplet form.
pub(crate) struct Triplets {
    rows: usize,
    cols: usize,
    i: Vec<usize>,
    j: Vec<usize>,
    v: Vec<f64>,
}

impl Triplets {
    pub fn new(rows: usize, cols: usize) -> Self {
        Self { rows, cols, i: Vec::new(), j: Vec::new(), v: Vec::new() }
    }

    pub fn push(&mut self, row: usize, col: usize, value: f64) {
        if value != 0.0 {
            self.i.push(row);
            self.j.push(col);
            self.v.push(value);
        }
    }

    fn into_csc(self) -> CscMatrix<f64> {
        CscMatrix::new_from_triplets(self.rows, self.cols, self.i, self.j, self.v)
    }
}

/// A solved program: primal solution, or `None` when clarabel certified primal infeasibility.
pub(crate) type Solution = Option<Vec<f64>>;

/// Tight tolerances: ε comparisons are made at 1e-7, clarabel's defaults are 1e-8.
pub(crate) fn settings() -> DefaultSettings<f64> {
    DefaultSettingsBuilder::default()
        .verbose(false)
        .tol_gap_abs(1e-10)
        .tol_gap_rel(1e-10)
        .tol_feas(1e-10)
        .max_iter(200)
        .build()
        .expect("the fixed clarabel settings are valid")
}

/// Solves the linear/conic program `min qᵀx s.t. Ax + s = b, s ∈ cones` (no quadratic term).
pub(crate) fn solve(
    problem: &'static str,
    q: &[f64],
    a: Triplets,
    b: &[f64],
    cones: &[SupportedConeT<f64>],
) -> Result<Solution, QualityError> {
    let n = q.len();
    let p = CscMatrix::<f64>::zeros((n, n));
    let a = a.into_csc();
    let mut solver =
        DefaultSolver::new(&p, q, &a, b, cones, settings()).map_err(|e| QualityError::SolverSetup { problem, message: e.to_string() })?;
    solver.solve();
    match solver.solution.status {
        SolverStatus::Solved | SolverStatus::AlmostSolved => Ok(Some(solver.solution.x.clone())),
        SolverStatus::PrimalInfeasible | SolverStatus::AlmostPrimalInfeasible => Ok(None),
        status => Err(QualityError::SolverFailed { problem, status: format!("{status:?}") }),
    }
}
