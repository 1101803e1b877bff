//! ReLU → pool2 → flatten, and the fully connected towers.

use crate::architecture::pool_window;
use crate::reference::softmax;
use crate::{Architecture, HeadWeights, LayerDims};
use std::ops::Range;

/// pool2 and the heads, prepared for fast evaluation.
#[derive(Debug, Clone)]
pub(crate) struct HeadsPlan {
    channels: usize,
    pooled: usize,
    windows: Vec<Range<usize>>,
    heads: Vec<PreparedHead>,
}

#[derive(Debug, Clone)]
struct PreparedHead {
    hidden: usize,
    /// fc1 transposed to `[features][hidden]`: a zero feature (common after ReLU) is skipped whole.
    fc1_by_feature: Vec<f32>,
    fc1_bias: Vec<f32>,
    fc2_weight: Vec<f32>,
    fc2_bias: Vec<f32>,
}

impl HeadsPlan {
    pub(crate) fn new(arch: &Architecture, dims: &LayerDims, heads: &[HeadWeights]) -> Self {
        let prepared = arch
            .heads
            .iter()
            .zip(heads)
            .map(|(spec, w)| {
                let (hidden, features) = (spec.hidden, dims.features);
                let mut fc1_by_feature = vec![0.0; features * hidden];
                for h in 0..hidden {
                    for f in 0..features {
                        fc1_by_feature[f * hidden + h] = w.fc1_weight[h * features + f];
                    }
                }
                PreparedHead {
                    hidden,
                    fc1_by_feature,
                    fc1_bias: w.fc1_bias.clone(),
                    fc2_weight: w.fc2_weight.clone(),
                    fc2_bias: w.fc2_bias.clone(),
                }
            })
            .collect();
        HeadsPlan {
            channels: arch.conv2.channels,
            pooled: dims.pool2,
            windows: (0..dims.pool2).map(|i| pool_window(i, dims.conv2, arch.pool2)).collect(),
            heads: prepared,
        }
    }

    /// ReLU + max-pool of conv2's output (`[x][y][z][stride]` over `needed³`) into `features`,
    /// flattened in PyTorch order `[channel][x][y][z]`.
    pub(crate) fn pool(&self, conv2: &[f32], needed: usize, stride: usize, features: &mut Vec<f32>) {
        let m = self.pooled;
        features.clear();
        features.resize(self.channels * m * m * m, 0.0);
        let mut best = vec![0.0f32; self.channels];
        for (jx, wx) in self.windows.iter().enumerate() {
            for (jy, wy) in self.windows.iter().enumerate() {
                for (jz, wz) in self.windows.iter().enumerate() {
                    // Starting at 0 is the ReLU: max(0, max window) = max over relu(window).
                    best.iter_mut().for_each(|b| *b = 0.0);
                    for x in wx.clone() {
                        for y in wy.clone() {
                            for z in wz.clone() {
                                let row = &conv2[((x * needed + y) * needed + z) * stride..][..self.channels];
                                best.iter_mut().zip(row).for_each(|(b, &v)| *b = b.max(v));
                            }
                        }
                    }
                    let cell = (jx * m + jy) * m + jz;
                    for (c, &b) in best.iter().enumerate() {
                        features[c * m * m * m + cell] = b;
                    }
                }
            }
        }
    }

    /// Every head's softmax probabilities for one feature vector.
    pub(crate) fn evaluate(&self, features: &[f32]) -> Vec<Vec<f32>> {
        self.heads
            .iter()
            .map(|head| {
                let mut hidden = head.fc1_bias.clone();
                for (f, &value) in features.iter().enumerate() {
                    if value != 0.0 {
                        let column = &head.fc1_by_feature[f * head.hidden..(f + 1) * head.hidden];
                        hidden.iter_mut().zip(column).for_each(|(h, &w)| *h += value * w);
                    }
                }
                hidden.iter_mut().for_each(|h| *h = h.max(0.0));
                let logits: Vec<f32> = head
                    .fc2_bias
                    .iter()
                    .enumerate()
                    .map(|(o, &b)| {
                        let row = &head.fc2_weight[o * head.hidden..(o + 1) * head.hidden];
                        b + row.iter().zip(&hidden).map(|(w, h)| w * h).sum::<f32>()
                    })
                    .collect();
                softmax(&logits)
            })
            .collect()
    }
}
