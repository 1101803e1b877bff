//! conv1 → ReLU → pool1 on a binary grid, computed only where it differs from the empty grid.
//!
//! A conv1 output whose receptive field holds no occupied voxel is exactly `b1`, so a pool1 cell
//! (a pooling window of conv1 outputs) none of whose receptive fields holds an occupied voxel is
//! exactly `relu(b1)`. Only the *active* cells — those within reach of an occupied voxel — are
//! computed. The input is 0/1, so conv1 needs no multiplies: each output is `b1` plus the kernel
//! columns of the occupied taps. The zero-padded grid is kept as bit rows along z, and for each
//! kernel row `(kx, ky)` the sums of columns over all `2^k` occupancy patterns of its `k` taps are
//! tabulated at load time, so an output costs one table row per kernel row that touches an
//! occupied voxel. Bias, ReLU and the max-pool are fused. Each active cell yields its deviation
//! `D = pooled − relu(b1)` (one row of `c1` values), which conv2 consumes.

use super::kernels::{CellPatch, Kernel, MAX_CONV1_KERNEL};
use crate::architecture::pool_window;
use crate::{Architecture, CnnError, LayerDims};
use std::ops::Range;

/// Everything about conv1 and pool1 that does not depend on the input.
#[derive(Debug, Clone)]
pub(crate) struct Conv1Plan {
    grid: usize,
    kernel: usize,
    padding: usize,
    pub(crate) channels: usize,
    /// pool1 cells per axis.
    cells: usize,
    /// conv1 positions pooled by each cell (same on every axis).
    cell_windows: Vec<Range<usize>>,
    /// For each input coordinate, the inclusive range of cells whose receptive field contains it
    /// (`lo > hi` when none does).
    cells_of_coord: Vec<(usize, usize)>,
    /// `[kx][ky][pattern][c1]`: Σ of `W1[c][kx][ky][kz]` over the set bits `kz` of `pattern`.
    tap_table: Vec<f32>,
    bias: Vec<f32>,
    relu_bias: Vec<f32>,
    /// Side of the zero-padded grid, `n + 2·pad` (enough for every tap of every conv1 output).
    padded: usize,
    /// u64 words per bit row: the padded side plus one spare word, so any `kernel` bits can be
    /// read with two word loads.
    words_per_row: usize,
}

/// Per-input results: the active cells and their deviations.
#[derive(Debug, Default)]
pub(crate) struct ActiveCells {
    /// Coordinates of each active cell, in increasing flat-index order.
    pub(crate) coords: Vec<[usize; 3]>,
    /// `[active cell][c1]`: pooled conv1 output minus `relu(b1)`.
    pub(crate) deviation: Vec<f32>,
    occupied: Vec<[u16; 3]>,
    active_cell: Vec<bool>,
    /// The padded grid, `[x][y]` rows of bits along z.
    rows: Vec<u64>,
    /// The bits of the cell being computed (see [`CellPatch`]).
    patch: Vec<u64>,
    scratch: Vec<f32>,
}

impl Conv1Plan {
    pub(crate) fn new(arch: &Architecture, dims: &LayerDims, conv1_weight: &[f32], bias: &[f32]) -> Result<Self, CnnError> {
        let (kernel, padding, channels) = (arch.conv1.kernel, arch.conv1.padding, arch.conv1.channels);
        if dims.grid > usize::from(u16::MAX) || kernel > MAX_CONV1_KERNEL || arch.pool1.kernel + kernel - 1 > 64 {
            return Err(CnnError::InvalidArchitecture(format!(
                "the engine supports grids up to {}, conv1 kernels up to {MAX_CONV1_KERNEL} and \
                 pool1 kernel + conv1 kernel − 1 ≤ 64 (got grid {}, conv1 kernel {kernel}, pool1 kernel {})",
                u16::MAX,
                dims.grid,
                arch.pool1.kernel
            )));
        }
        let cell_windows: Vec<Range<usize>> = (0..dims.pool1).map(|i| pool_window(i, dims.conv1, arch.pool1)).collect();
        // conv1 position q reads input coordinates q − pad ..= q − pad + kernel − 1.
        let cells_of_coord = (0..dims.grid)
            .map(|x| {
                let reaches = |w: &Range<usize>| x + padding >= w.start && x + padding < w.end - 1 + kernel;
                match (cell_windows.iter().position(reaches), cell_windows.iter().rposition(reaches)) {
                    (Some(lo), Some(hi)) => (lo, hi),
                    _ => (1, 0),
                }
            })
            .collect();
        let patterns = 1usize << kernel;
        let mut tap_table = vec![0.0; kernel * kernel * patterns * channels];
        for kxy in 0..kernel * kernel {
            for pattern in 0..patterns {
                for c in 0..channels {
                    let taps = &conv1_weight[(c * kernel * kernel + kxy) * kernel..][..kernel];
                    let sum: f64 = (0..kernel).filter(|kz| pattern >> kz & 1 == 1).map(|kz| f64::from(taps[kz])).sum();
                    tap_table[(kxy * patterns + pattern) * channels + c] = sum as f32;
                }
            }
        }
        let padded = dims.grid + 2 * padding;
        Ok(Conv1Plan {
            grid: dims.grid,
            kernel,
            padding,
            channels,
            cells: dims.pool1,
            cell_windows,
            cells_of_coord,
            tap_table,
            bias: bias.to_vec(),
            relu_bias: bias.iter().map(|b| b.max(0.0)).collect(),
            padded,
            words_per_row: padded.div_ceil(64) + 1,
        })
    }

    /// `relu(b1)`: the pooled conv1 output of every inactive cell.
    pub(crate) fn relu_bias(&self) -> &[f32] {
        &self.relu_bias
    }

    /// Reads `grid` (`index` names it in errors) into bit rows and finds its active cells.
    /// Returns `false` for an empty grid, leaving `out` without active cells.
    pub(crate) fn scan(&self, grid: &[u8], index: usize, out: &mut ActiveCells) -> Result<bool, CnnError> {
        let (n, p, wpr) = (self.grid, self.padding, self.words_per_row);
        out.occupied.clear();
        out.coords.clear();
        out.rows.clear();
        out.rows.resize(self.padded * self.padded * wpr, 0);
        for (row_index, row) in grid.chunks_exact(n).enumerate() {
            // Inputs are mostly empty: test eight voxels at a time.
            let mut chunks = row.chunks_exact(8);
            let all_zero = chunks.by_ref().all(|c| u64::from_ne_bytes(c.try_into().expect("8 bytes")) == 0);
            if all_zero && chunks.remainder().iter().all(|&v| v == 0) {
                continue;
            }
            let (x, y) = (row_index / n, row_index % n);
            let bits = &mut out.rows[((x + p) * self.padded + y + p) * wpr..][..wpr];
            for (z, &v) in row.iter().enumerate() {
                match v {
                    0 => {}
                    1 => {
                        out.occupied.push([x as u16, y as u16, z as u16]);
                        bits[(z + p) / 64] |= 1 << ((z + p) % 64);
                    }
                    value => return Err(CnnError::NonBinaryVoxel { index, voxel: row_index * n + z, value }),
                }
            }
        }
        if out.occupied.is_empty() {
            return Ok(false);
        }
        let m = self.cells;
        out.active_cell.clear();
        out.active_cell.resize(m * m * m, false);
        for voxel in &out.occupied {
            let [rx, ry, rz] = voxel.map(|v| {
                let (lo, hi) = self.cells_of_coord[usize::from(v)];
                lo..hi + 1
            });
            for ix in rx {
                for iy in ry.clone() {
                    for iz in rz.clone() {
                        out.active_cell[(ix * m + iy) * m + iz] = true;
                    }
                }
            }
        }
        out.coords.extend(out.active_cell.iter().enumerate().filter(|(_, &a)| a).map(|(cell, _)| [cell / (m * m), cell / m % m, cell % m]));
        Ok(true)
    }

    /// Computes the deviation row of every active cell.
    pub(crate) fn deviations(&self, kernel_impl: Kernel, out: &mut ActiveCells) {
        let (c1, k) = (self.channels, self.kernel);
        out.deviation.clear();
        out.deviation.resize(out.coords.len() * c1, 0.0);
        for (a, cell) in out.coords.iter().enumerate() {
            let windows = cell.map(|i| &self.cell_windows[i]);
            // The padded coordinate of tap k of conv1 output q is q + k: the cell reads padded
            // voxels origin .. origin + extent + k − 1 on each axis.
            let [side_x, side_y, span] = windows.map(|w| w.len() + k - 1);
            let span_mask = if span == 64 { u64::MAX } else { (1 << span) - 1 };
            out.patch.clear();
            for i in 0..side_x {
                for j in 0..side_y {
                    let row = ((windows[0].start + i) * self.padded + windows[1].start + j) * self.words_per_row;
                    out.patch.push(bits_from(&out.rows[row..row + self.words_per_row], windows[2].start) & span_mask);
                }
            }
            let patch = CellPatch { bits: &out.patch, side_y, extent: windows.map(|w| w.len()), kernel: k };
            let row = &mut out.deviation[a * c1..(a + 1) * c1];
            kernel_impl.conv1_cell_max(&patch, &self.tap_table, &self.bias, row, &mut out.scratch);
            row.iter_mut().zip(&self.relu_bias).for_each(|(r, rb)| *r = r.max(0.0) - rb);
        }
    }
}

/// The 64 bits of a bit row starting at bit `z`. Rows end with a spare zero word, so the second
/// word always exists. Branch-free: `(w << 1) << (63 − s)` is `w << (64 − s)` for `s > 0`, and
/// 0 for `s = 0`.
fn bits_from(row: &[u64], z: usize) -> u64 {
    let (word, shift) = (z / 64, z % 64);
    (row[word] >> shift) | ((row[word + 1] << 1) << (63 - shift))
}
