//! The fast forward pass: exact, but with work proportional to the occupied part of the input.
//!
//! 1. [`conv1`]: occupied voxels → active pool1 cells → their deviation from `relu(b1)`
//!    (scatter-add of kernel columns, fused bias + ReLU + pool).
//! 2. [`conv2`]: precomputed conv2 of the empty input plus a sparse correction from the active cells
//!    (blocked matrix products, [`kernels`]).
//! 3. [`heads`]: ReLU + pool2, then the fully connected towers and softmax.
//!
//! An empty grid has no active cells, so its output is the same for every empty grid; it is
//! computed once at load time and returned without work.
//!
//! One grid is evaluated by one thread in a fixed order, so a batch gives bitwise the same
//! results whatever the number of threads that share it.

mod conv1;
mod conv2;
mod heads;
// The SIMD kernels are the one place in the workspace that needs `unsafe` (intrinsics behind
// runtime feature detection); the workspace denies it everywhere else.
#[allow(unsafe_code)]
mod kernels;
#[cfg(test)]
mod tests;

use crate::{Architecture, CnnError, NetworkWeights};
use conv1::{ActiveCells, Conv1Plan};
use conv2::{Conv2Plan, TapPairs};
use heads::HeadsPlan;
use kernels::Kernel;
use rayon::prelude::*;

/// A network prepared for fast evaluation.
#[derive(Debug, Clone)]
pub(crate) struct Engine {
    grid_side: usize,
    grid_voxels: usize,
    conv1: Conv1Plan,
    conv2: Conv2Plan,
    heads: HeadsPlan,
    kernel: Kernel,
    empty_output: Vec<Vec<f32>>,
}

/// Per-thread scratch buffers, reused across grids.
#[derive(Debug, Default)]
pub(crate) struct Workspace {
    cells: ActiveCells,
    pairs: TapPairs,
    conv2: Vec<f32>,
    features: Vec<f32>,
}

impl Engine {
    pub(crate) fn new(arch: &Architecture, weights: &NetworkWeights) -> Result<Self, CnnError> {
        Self::with_kernel(arch, weights, Kernel::detect())
    }

    pub(crate) fn with_kernel(arch: &Architecture, weights: &NetworkWeights, kernel: Kernel) -> Result<Self, CnnError> {
        let dims = arch.dims()?;
        let conv1 = Conv1Plan::new(arch, &dims, &weights.conv1_weight, &weights.conv1_bias)?;
        let conv2 = Conv2Plan::new(arch, &dims, &weights.conv2_weight, &weights.conv2_bias, conv1.relu_bias());
        let heads = HeadsPlan::new(arch, &dims, &weights.heads);
        let mut engine =
            Engine { grid_side: arch.grid_size, grid_voxels: arch.grid_voxels(), conv1, conv2, heads, kernel, empty_output: Vec::new() };
        let mut ws = Workspace::default();
        engine.empty_output = engine.evaluate_active_cells(&mut ws);
        Ok(engine)
    }

    /// Each head's probabilities for one grid (`index` names the grid in errors).
    pub(crate) fn forward(&self, grid: &[u8], index: usize, ws: &mut Workspace) -> Result<Vec<Vec<f32>>, CnnError> {
        if grid.len() != self.grid_voxels {
            return Err(CnnError::GridSize { index, expected: self.grid_voxels, found: grid.len(), side: self.grid_side });
        }
        if !self.conv1.scan(grid, index, &mut ws.cells)? {
            return Ok(self.empty_output.clone());
        }
        self.conv1.deviations(self.kernel, &mut ws.cells);
        Ok(self.evaluate_active_cells(ws))
    }

    /// Runs `forward` on every grid in parallel; the first failing grid (lowest index) is reported.
    pub(crate) fn forward_many<G: AsRef<[u8]> + Sync>(&self, grids: &[G]) -> Result<Vec<Vec<Vec<f32>>>, CnnError> {
        let results: Vec<Result<Vec<Vec<f32>>, CnnError>> =
            grids.par_iter().enumerate().map_init(Workspace::default, |ws, (i, grid)| self.forward(grid.as_ref(), i, ws)).collect();
        results.into_iter().collect()
    }

    fn evaluate_active_cells(&self, ws: &mut Workspace) -> Vec<Vec<f32>> {
        let cells = &ws.cells;
        self.conv2.output(self.kernel, &cells.coords, &cells.deviation, &mut ws.pairs, &mut ws.conv2);
        self.heads.pool(&ws.conv2, self.conv2.needed, self.conv2.stride, &mut ws.features);
        self.heads.evaluate(&ws.features)
    }
}
