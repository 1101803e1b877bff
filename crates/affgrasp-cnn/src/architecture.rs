//! The description of a network: layer sizes, pooling rounding and output heads.
//!
//! Both of the paper's networks share one shape (Fig. 6):
//!
//! ```text
//! binary grid n³ → conv1 (k1³ × c1, pad p1) → ReLU → max-pool1 → conv2 (k2³ × c2, pad p2) → ReLU
//!   → max-pool2 → flatten ─┬→ head 1: fc(hidden) → ReLU → fc(labels) → softmax
//!                          └→ head 2: ...
//! ```
//!
//! The AFF-CNN has one head (the five tasks); the CO-CNN shares the convolutional trunk up to the
//! first fully connected layer and has two towers (ten classes, 36 orientation bins).

use crate::CnnError;
use affgrasp_core::{ObjectClass, OrientationBin, Task};
use serde::{Deserialize, Serialize};

/// A stride-1 3D convolution with cubic kernel and the same zero padding on every side.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ConvSpec {
    /// Output channels.
    pub channels: usize,
    /// Kernel side length.
    pub kernel: usize,
    /// Zero padding added on each side of each axis.
    pub padding: usize,
}

/// A max-pooling layer with cubic window, without padding.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PoolSpec {
    /// Window side length.
    pub kernel: usize,
    /// Step between windows.
    pub stride: usize,
}

/// How a pooling layer counts its outputs when the windows do not tile the input exactly.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum PoolRounding {
    /// `⌊(len − kernel)/stride⌋ + 1` windows: PyTorch's and ONNX's default; trailing inputs dropped.
    Floor,
    /// `⌈(len − kernel)/stride⌉ + 1` windows, the last one clipped to the input: Caffe's rule (the
    /// paper trained in Caffe) and PyTorch's `ceil_mode=True`. A window that would start past the
    /// input is dropped, as both do.
    Ceil,
}

/// Which of the paper's two networks a description is.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
pub enum NetworkKind {
    /// Affordance detection: one head.
    #[serde(rename = "aff-cnn")]
    AffCnn,
    /// Joint class and orientation estimation: two heads on a shared trunk.
    #[serde(rename = "co-cnn")]
    CoCnn,
}

/// One output tower: `fc(hidden) → ReLU → fc(labels.len()) → softmax`.
#[derive(Debug, Clone, PartialEq, Eq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct HeadSpec {
    /// The head's name; also the prefix of its tensors (`<name>.fc1.weight`, ...).
    pub name: String,
    /// Width of the hidden fully connected layer.
    pub hidden: usize,
    /// The output labels, in output order.
    pub labels: Vec<String>,
}

/// A complete network description.
#[derive(Debug, Clone, PartialEq, Eq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Architecture {
    /// Which of the two networks this is; fixes the number of heads (1 or 2).
    pub kind: NetworkKind,
    /// Side length `n` of the cubic binary input grid.
    pub grid_size: usize,
    /// The first convolution (one input channel: the occupancy grid).
    pub conv1: ConvSpec,
    /// The max-pooling after conv1's ReLU.
    pub pool1: PoolSpec,
    /// The second convolution (`conv1.channels` input channels).
    pub conv2: ConvSpec,
    /// The max-pooling after conv2's ReLU, whose output is flattened into the heads.
    pub pool2: PoolSpec,
    /// Rounding of both pooling layers.
    pub pool_rounding: PoolRounding,
    /// The output towers, in output order (one for the AFF-CNN, two for the CO-CNN).
    pub heads: Vec<HeadSpec>,
}

/// The spatial side length after each layer, and the flattened feature count.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct LayerDims {
    /// The input grid's side.
    pub grid: usize,
    /// conv1's output side, `grid + 2·p1 − k1 + 1`.
    pub conv1: usize,
    /// pool1's output side.
    pub pool1: usize,
    /// conv2's output side, `pool1 + 2·p2 − k2 + 1`.
    pub conv2: usize,
    /// pool2's output side.
    pub pool2: usize,
    /// `conv2.channels · pool2³`: the input width of every head's first fully connected layer.
    pub features: usize,
}

/// Number of pooling windows along an axis of length `len`, or `None` if not even one fits.
pub fn pooled_len(len: usize, pool: PoolSpec, rounding: PoolRounding) -> Option<usize> {
    if pool.kernel == 0 || pool.stride == 0 || len < pool.kernel {
        return None;
    }
    let span = len - pool.kernel;
    Some(match rounding {
        PoolRounding::Floor => span / pool.stride + 1,
        PoolRounding::Ceil => {
            let out = span.div_ceil(pool.stride) + 1;
            // A last window starting at or past the end would cover nothing.
            if (out - 1) * pool.stride >= len {
                out - 1
            } else {
                out
            }
        }
    })
}

/// Half-open range of input positions covered by pooling window `index` along an axis.
pub fn pool_window(index: usize, len: usize, pool: PoolSpec) -> std::ops::Range<usize> {
    let start = index * pool.stride;
    start..(start + pool.kernel).min(len)
}

fn conv_len(len: usize, conv: ConvSpec) -> Option<usize> {
    (len + 2 * conv.padding).checked_sub(conv.kernel).map(|l| l + 1)
}

impl Architecture {
    /// The paper's AFF-CNN (Fig. 6) with the given pooling rounding; labels in [`Task::ALL`] order.
    pub fn aff_cnn(pool_rounding: PoolRounding) -> Self {
        Self::paper_trunk(
            NetworkKind::AffCnn,
            pool_rounding,
            vec![HeadSpec { name: "affordance".into(), hidden: 64, labels: Task::ALL.iter().map(|t| t.name().to_string()).collect() }],
        )
    }

    /// The paper's CO-CNN with the given pooling rounding: head `class` (labels in
    /// [`ObjectClass::ALL`] order) and head `orientation` (labels are the bins' degrees, `0` .. `350`).
    pub fn co_cnn(pool_rounding: PoolRounding) -> Self {
        let bins = (0..OrientationBin::COUNT).map(|b| format!("{}", b as f64 * OrientationBin::DEGREES_PER_BIN)).collect();
        Self::paper_trunk(
            NetworkKind::CoCnn,
            pool_rounding,
            vec![
                HeadSpec { name: "class".into(), hidden: 64, labels: ObjectClass::ALL.iter().map(|c| c.name().to_string()).collect() },
                HeadSpec { name: "orientation".into(), hidden: 64, labels: bins },
            ],
        )
    }

    fn paper_trunk(kind: NetworkKind, pool_rounding: PoolRounding, heads: Vec<HeadSpec>) -> Self {
        Architecture {
            kind,
            grid_size: 50,
            conv1: ConvSpec { channels: 32, kernel: 5, padding: 3 },
            pool1: PoolSpec { kernel: 4, stride: 4 },
            conv2: ConvSpec { channels: 64, kernel: 5, padding: 3 },
            pool2: PoolSpec { kernel: 4, stride: 4 },
            pool_rounding,
            heads,
        }
    }

    /// Number of voxels of one input grid (`grid_size³`).
    pub fn grid_voxels(&self) -> usize {
        self.grid_size.pow(3)
    }

    /// Checks the description and returns every layer's size.
    pub fn dims(&self) -> Result<LayerDims, CnnError> {
        let bad = |what: String| Err(CnnError::InvalidArchitecture(what));
        if self.grid_size == 0 {
            return bad("grid_size is 0".into());
        }
        for (name, conv) in [("conv1", self.conv1), ("conv2", self.conv2)] {
            if conv.channels == 0 || conv.kernel == 0 {
                return bad(format!("{name} has {} channels and kernel {}", conv.channels, conv.kernel));
            }
        }
        let conv1 =
            conv_len(self.grid_size, self.conv1).ok_or_else(|| CnnError::InvalidArchitecture("conv1 output would be empty".into()))?;
        let pool1 = pooled_len(conv1, self.pool1, self.pool_rounding)
            .ok_or_else(|| CnnError::InvalidArchitecture(format!("pool1 {:?} does not fit conv1's {conv1}³ output", self.pool1)))?;
        let conv2 = conv_len(pool1, self.conv2).ok_or_else(|| CnnError::InvalidArchitecture("conv2 output would be empty".into()))?;
        let pool2 = pooled_len(conv2, self.pool2, self.pool_rounding)
            .ok_or_else(|| CnnError::InvalidArchitecture(format!("pool2 {:?} does not fit conv2's {conv2}³ output", self.pool2)))?;
        let expected_heads = match self.kind {
            NetworkKind::AffCnn => 1,
            NetworkKind::CoCnn => 2,
        };
        if self.heads.len() != expected_heads {
            return bad(format!("{:?} needs {expected_heads} head(s), the description has {}", self.kind, self.heads.len()));
        }
        for (i, head) in self.heads.iter().enumerate() {
            if head.name.is_empty() || head.name.contains('.') {
                return bad(format!("head {i} name {:?} must be non-empty and contain no '.'", head.name));
            }
            if self.heads[..i].iter().any(|h| h.name == head.name) {
                return bad(format!("two heads are named {:?}", head.name));
            }
            if head.hidden == 0 || head.labels.is_empty() {
                return bad(format!("head {:?} needs a hidden width and at least one label", head.name));
            }
        }
        Ok(LayerDims { grid: self.grid_size, conv1, pool1, conv2, pool2, features: self.conv2.channels * pool2.pow(3) })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn caffe_rounding_gives_the_papers_4096_features() {
        let dims = Architecture::aff_cnn(PoolRounding::Ceil).dims().unwrap();
        assert_eq!((dims.conv1, dims.pool1, dims.conv2, dims.pool2), (52, 13, 15, 4));
        assert_eq!(dims.features, 4096);
    }

    #[test]
    fn floor_rounding_gives_pytorchs_1728_features() {
        let dims = Architecture::co_cnn(PoolRounding::Floor).dims().unwrap();
        assert_eq!((dims.conv1, dims.pool1, dims.conv2, dims.pool2), (52, 13, 15, 3));
        assert_eq!(dims.features, 1728);
    }

    #[test]
    fn ceil_drops_a_window_that_would_start_past_the_input() {
        // len 5, kernel 2, stride 4: ceil((5-2)/4)+1 = 2, the second window starts at 4 < 5: kept.
        let pool = PoolSpec { kernel: 2, stride: 4 };
        assert_eq!(pooled_len(5, pool, PoolRounding::Ceil), Some(2));
        // len 4, kernel 1, stride 3 → ceil(3/3)+1 = 2, second starts at 3 < 4: kept; len 3 kernel 1 stride 3
        // → ceil(2/3)+1 = 2, second would start at 3 ≥ 3: dropped.
        let pool = PoolSpec { kernel: 1, stride: 3 };
        assert_eq!(pooled_len(3, pool, PoolRounding::Ceil), Some(1));
        assert_eq!(pool_window(1, 5, PoolSpec { kernel: 2, stride: 4 }), 4..5);
    }

    #[test]
    fn a_pool_larger_than_its_input_is_rejected() {
        let mut arch = Architecture::aff_cnn(PoolRounding::Floor);
        arch.grid_size = 2;
        arch.conv1.padding = 0;
        assert!(matches!(arch.dims(), Err(CnnError::InvalidArchitecture(_))));
    }

    #[test]
    fn co_cnn_with_one_head_is_rejected() {
        let mut arch = Architecture::co_cnn(PoolRounding::Ceil);
        arch.heads.pop();
        assert!(matches!(arch.dims(), Err(CnnError::InvalidArchitecture(_))));
    }
}
