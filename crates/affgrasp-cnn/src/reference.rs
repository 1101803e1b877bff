//! A naive, obviously-correct implementation of every layer, written straight from the layer
//! definitions with no shortcut. It is the yardstick for the fast engine in tests; it is slow
//! (a dense paper-size forward pass takes seconds).
//!
//! Sums are accumulated in `f64`; tensors are stored as `f32` like the weights.

use crate::architecture::{pool_window, pooled_len};
use crate::{Architecture, CnnError, NetworkWeights, PoolRounding, PoolSpec};

/// A dense cubic feature map, `[channel][x][y][z]` (PyTorch's C, D, H, W with D = x, H = y, W = z).
#[derive(Debug, Clone, PartialEq)]
pub struct Volume {
    /// Number of feature channels.
    pub channels: usize,
    /// Side length of each channel's cube.
    pub side: usize,
    /// `channels · side³` values, `[channel][x][y][z]`.
    pub data: Vec<f32>,
}

impl Volume {
    fn index(&self, c: usize, x: usize, y: usize, z: usize) -> usize {
        ((c * self.side + x) * self.side + y) * self.side + z
    }

    /// The value at channel `c`, position `(x, y, z)`.
    pub fn at(&self, c: usize, x: usize, y: usize, z: usize) -> f32 {
        self.data[self.index(c, x, y, z)]
    }

    /// A one-channel volume from a binary grid indexed `(x·n + y)·n + z`.
    pub fn from_grid(grid: &[u8], side: usize) -> Self {
        Volume { channels: 1, side, data: grid.iter().map(|&v| f32::from(v)).collect() }
    }
}

/// Stride-1 convolution, cubic kernel, zero padding `pad`. `weight` is `[out][in][k][k][k]`.
pub fn conv3d(input: &Volume, weight: &[f32], bias: &[f32], kernel: usize, pad: usize) -> Volume {
    let out_channels = bias.len();
    let side = input.side + 2 * pad + 1 - kernel;
    let mut out = Volume { channels: out_channels, side, data: vec![0.0; out_channels * side.pow(3)] };
    for o in 0..out_channels {
        for x in 0..side {
            for y in 0..side {
                for z in 0..side {
                    let mut sum = f64::from(bias[o]);
                    for c in 0..input.channels {
                        for kx in 0..kernel {
                            for ky in 0..kernel {
                                for kz in 0..kernel {
                                    // Input coordinate = output + kernel offset − padding.
                                    let (ix, iy, iz) = (x + kx, y + ky, z + kz);
                                    if ix < pad || iy < pad || iz < pad {
                                        continue;
                                    }
                                    let (ix, iy, iz) = (ix - pad, iy - pad, iz - pad);
                                    if ix >= input.side || iy >= input.side || iz >= input.side {
                                        continue;
                                    }
                                    let w = weight[(((o * input.channels + c) * kernel + kx) * kernel + ky) * kernel + kz];
                                    sum += f64::from(w) * f64::from(input.at(c, ix, iy, iz));
                                }
                            }
                        }
                    }
                    let i = out.index(o, x, y, z);
                    out.data[i] = sum as f32;
                }
            }
        }
    }
    out
}

/// Element-wise `max(0, v)`.
pub fn relu(mut input: Volume) -> Volume {
    input.data.iter_mut().for_each(|v| *v = v.max(0.0));
    input
}

/// Max pooling without padding; with [`PoolRounding::Ceil`] the last window is clipped to the input.
pub fn max_pool3d(input: &Volume, pool: PoolSpec, rounding: PoolRounding) -> Volume {
    let side = pooled_len(input.side, pool, rounding).expect("pooling window fits the input");
    let mut out = Volume { channels: input.channels, side, data: vec![0.0; input.channels * side.pow(3)] };
    for c in 0..input.channels {
        for x in 0..side {
            for y in 0..side {
                for z in 0..side {
                    let mut best = f32::NEG_INFINITY;
                    for ix in pool_window(x, input.side, pool) {
                        for iy in pool_window(y, input.side, pool) {
                            for iz in pool_window(z, input.side, pool) {
                                best = best.max(input.at(c, ix, iy, iz));
                            }
                        }
                    }
                    let i = out.index(c, x, y, z);
                    out.data[i] = best;
                }
            }
        }
    }
    out
}

/// `weight · input + bias`, `weight` being `[out][in]`.
pub fn linear(input: &[f32], weight: &[f32], bias: &[f32]) -> Vec<f32> {
    bias.iter()
        .enumerate()
        .map(|(o, &b)| {
            let row = &weight[o * input.len()..(o + 1) * input.len()];
            let sum: f64 = row.iter().zip(input).map(|(&w, &x)| f64::from(w) * f64::from(x)).sum();
            (sum + f64::from(b)) as f32
        })
        .collect()
}

/// `exp(v_i) / Σ exp(v_j)`, computed stably.
pub fn softmax(logits: &[f32]) -> Vec<f32> {
    let max = logits.iter().copied().fold(f32::NEG_INFINITY, f32::max);
    let exps: Vec<f64> = logits.iter().map(|&v| (f64::from(v) - f64::from(max)).exp()).collect();
    let total: f64 = exps.iter().sum();
    exps.iter().map(|e| (e / total) as f32).collect()
}

/// The trunk's output flattened in PyTorch order (`[channel][x][y][z]`).
pub fn trunk_features(arch: &Architecture, weights: &NetworkWeights, grid: &[u8]) -> Vec<f32> {
    let input = Volume::from_grid(grid, arch.grid_size);
    let h = relu(conv3d(&input, &weights.conv1_weight, &weights.conv1_bias, arch.conv1.kernel, arch.conv1.padding));
    let h = max_pool3d(&h, arch.pool1, arch.pool_rounding);
    let h = relu(conv3d(&h, &weights.conv2_weight, &weights.conv2_bias, arch.conv2.kernel, arch.conv2.padding));
    max_pool3d(&h, arch.pool2, arch.pool_rounding).data
}

/// The whole network on one grid: each head's softmax probabilities, in head order.
pub fn forward(arch: &Architecture, weights: &NetworkWeights, grid: &[u8]) -> Result<Vec<Vec<f32>>, CnnError> {
    arch.dims()?;
    if grid.len() != arch.grid_voxels() {
        return Err(CnnError::GridSize { index: 0, expected: arch.grid_voxels(), found: grid.len(), side: arch.grid_size });
    }
    let features = trunk_features(arch, weights, grid);
    Ok(weights
        .heads
        .iter()
        .map(|head| {
            let hidden: Vec<f32> = linear(&features, &head.fc1_weight, &head.fc1_bias).into_iter().map(|v| v.max(0.0)).collect();
            softmax(&linear(&hidden, &head.fc2_weight, &head.fc2_bias))
        })
        .collect())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn conv3d_of_a_single_voxel_places_the_flipped_kernel() {
        // 1 channel, 3³ input with one voxel at the centre, kernel 3, pad 1: output(x) = w[2 − x] (cross-correlation).
        let mut grid = vec![0u8; 27];
        grid[13] = 1;
        let weight: Vec<f32> = (0..27).map(|i| i as f32).collect();
        let out = conv3d(&Volume::from_grid(&grid, 3), &weight, &[0.5], 3, 1);
        assert_eq!(out.side, 3);
        assert_eq!(out.at(0, 0, 0, 0), 26.5);
        assert_eq!(out.at(0, 2, 1, 0), 5.5); // kernel (0, 1, 2) = 0·9 + 1·3 + 2
    }

    #[test]
    fn ceil_pooling_takes_the_max_of_the_clipped_last_window() {
        let input = Volume { channels: 1, side: 3, data: (0..27).map(|i| i as f32).collect() };
        let pool = PoolSpec { kernel: 2, stride: 2 };
        let floor = max_pool3d(&input, pool, PoolRounding::Floor);
        let ceil = max_pool3d(&input, pool, PoolRounding::Ceil);
        assert_eq!((floor.side, ceil.side), (1, 2));
        assert_eq!(floor.data, vec![13.0]);
        assert_eq!(ceil.at(0, 1, 1, 1), 26.0);
        assert_eq!(ceil.at(0, 1, 0, 0), 9.0 * 2.0 + 3.0 + 1.0);
    }

    #[test]
    fn softmax_sums_to_one_and_survives_large_logits() {
        let p = softmax(&[1000.0, 1000.0, -1000.0]);
        assert!((p[0] - 0.5).abs() < 1e-7 && (p[1] - 0.5).abs() < 1e-7 && p[2] == 0.0);
    }
}
