//! conv2 as a fixed background plus a sparse correction.
//!
//! conv2's input is `relu(b1)` in every inactive pool1 cell and `relu(b1) + D` in an active one
//! (see [`super::conv1`]); outside the 13³ cells it is conv2's zero padding. Convolution is linear,
//! so `conv2(input) = conv2(background) + conv2(D)`, where `background` is `relu(b1)` on the cells
//! and 0 on the padding. The first term is the same for every input and is computed once, in `f64`,
//! at load time — near a border fewer kernel taps land on cells, which the per-position sum
//! accounts for exactly. The second term only involves the active cells: each kernel tap `k` maps
//! active cell `i` to output `i + pad − k`, and a block of cells is multiplied by the tap's
//! `[c1][c2]` weight slab and added straight into those (scattered) output rows.

use super::kernels::{Kernel, LANE_MULTIPLE};
use crate::{Architecture, LayerDims};

/// Everything about conv2 that does not depend on the input.
#[derive(Debug, Clone)]
pub(crate) struct Conv2Plan {
    kernel: usize,
    padding: usize,
    in_channels: usize,
    /// conv2's output channels rounded up to [`LANE_MULTIPLE`]; the extra lanes stay 0.
    pub(crate) stride: usize,
    /// Output positions per axis that pool2 reads (later ones are never pooled).
    pub(crate) needed: usize,
    /// `[kx][ky][kz][c1][stride]`.
    taps: Vec<f32>,
    /// `[x][y][z][stride]` over `needed³`: conv2 of the background, bias included.
    background: Vec<f32>,
}

/// Scratch for the correction: the (deviation row, output row) pairs of one tap.
#[derive(Debug, Default)]
pub(crate) struct TapPairs {
    rows: Vec<(usize, usize)>,
}

/// Rows a kernel block processes at once (the SIMD kernels keep a 6-row block in registers).
pub(crate) const BLOCK_ROWS: usize = 6;

impl Conv2Plan {
    pub(crate) fn new(arch: &Architecture, dims: &LayerDims, weight: &[f32], bias: &[f32], relu_b1: &[f32]) -> Self {
        let (kernel, padding, c1, c2) = (arch.conv2.kernel, arch.conv2.padding, arch.conv1.channels, arch.conv2.channels);
        let stride = c2.div_ceil(LANE_MULTIPLE) * LANE_MULTIPLE;
        let k3 = kernel.pow(3);
        let mut taps = vec![0.0; k3 * c1 * stride];
        for o in 0..c2 {
            for c in 0..c1 {
                for k in 0..k3 {
                    taps[(k * c1 + c) * stride + o] = weight[(o * c1 + c) * k3 + k];
                }
            }
        }
        let last_window = (dims.pool2 - 1) * arch.pool2.stride;
        let needed = (last_window + arch.pool2.kernel).min(dims.conv2);
        // Per tap, the response to relu(b1) on every input channel.
        let tap_response: Vec<f64> = (0..k3)
            .flat_map(|k| {
                let taps = &taps;
                (0..c2).map(move |o| (0..c1).map(|c| f64::from(taps[(k * c1 + c) * stride + o]) * f64::from(relu_b1[c])).sum::<f64>())
            })
            .collect();
        // Taps of output p that land on a cell (not on padding): cell = p − pad + k ∈ [0, cells).
        let taps_on_cells = |p: usize| {
            let lo = padding.saturating_sub(p);
            let hi = (dims.pool1 + padding).saturating_sub(p).min(kernel);
            lo..hi.max(lo)
        };
        let mut background = vec![0.0; needed.pow(3) * stride];
        for px in 0..needed {
            for py in 0..needed {
                for pz in 0..needed {
                    let row = ((px * needed + py) * needed + pz) * stride;
                    for o in 0..c2 {
                        let mut sum = f64::from(bias[o]);
                        for kx in taps_on_cells(px) {
                            for ky in taps_on_cells(py) {
                                for kz in taps_on_cells(pz) {
                                    sum += tap_response[((kx * kernel + ky) * kernel + kz) * c2 + o];
                                }
                            }
                        }
                        background[row + o] = sum as f32;
                    }
                }
            }
        }
        Conv2Plan { kernel, padding, in_channels: c1, stride, needed, taps, background }
    }

    /// conv2's output, `[x][y][z][stride]` over `needed³`, for the given active cells and deviations.
    pub(crate) fn output(&self, kernel_impl: Kernel, coords: &[[usize; 3]], deviation: &[f32], pairs: &mut TapPairs, out: &mut Vec<f32>) {
        out.clear();
        out.extend_from_slice(&self.background);
        let (k, pad, needed, c1, stride) = (self.kernel, self.padding, self.needed, self.in_channels, self.stride);
        for kx in 0..k {
            for ky in 0..k {
                for kz in 0..k {
                    let tap = (kx * k + ky) * k + kz;
                    pairs.rows.clear();
                    for (a, cell) in coords.iter().enumerate() {
                        // Output coordinate cell + pad − tap must lie in 0..needed on each axis.
                        let target = [cell[0] + pad, cell[1] + pad, cell[2] + pad];
                        let t = [kx, ky, kz];
                        if (0..3).all(|i| target[i] >= t[i] && target[i] - t[i] < needed) {
                            let [x, y, z] = [target[0] - kx, target[1] - ky, target[2] - kz];
                            pairs.rows.push((a * c1, ((x * needed + y) * needed + z) * stride));
                        }
                    }
                    let slab = &self.taps[tap * c1 * stride..(tap + 1) * c1 * stride];
                    for block in pairs.rows.chunks(BLOCK_ROWS) {
                        kernel_impl.accumulate_block(deviation, c1, block, slab, stride, out);
                    }
                }
            }
        }
    }
}
