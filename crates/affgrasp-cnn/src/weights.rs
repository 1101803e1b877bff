//! Checked network weights, in PyTorch's layouts.
//!
//! Tensor names (the same in safetensors files written from a PyTorch `state_dict`):
//!
//! | tensor | shape |
//! | --- | --- |
//! | `conv1.weight` | `[c1, 1, k1, k1, k1]` (kernel axes = x, y, z) |
//! | `conv1.bias` | `[c1]` |
//! | `conv2.weight` | `[c2, c1, k2, k2, k2]` |
//! | `conv2.bias` | `[c2]` |
//! | `<head>.fc1.weight` | `[hidden, features]` |
//! | `<head>.fc1.bias` | `[hidden]` |
//! | `<head>.fc2.weight` | `[labels, hidden]` |
//! | `<head>.fc2.bias` | `[labels]` |

use crate::{Architecture, CnnError};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

/// One named tensor the architecture requires.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct TensorSlot {
    /// The tensor's name (`conv1.weight`, `<head>.fc2.bias`, ...).
    pub name: String,
    /// Its shape in PyTorch's layout.
    pub shape: Vec<usize>,
}

/// Weights of one output tower.
#[derive(Debug, Clone, PartialEq)]
pub struct HeadWeights {
    /// `[hidden][features]`.
    pub fc1_weight: Vec<f32>,
    /// `[hidden]`.
    pub fc1_bias: Vec<f32>,
    /// `[labels][hidden]`.
    pub fc2_weight: Vec<f32>,
    /// `[labels]`.
    pub fc2_bias: Vec<f32>,
}

/// All weights of a network, checked against its [`Architecture`]: every shape matches and every
/// value is finite.
#[derive(Debug, Clone, PartialEq)]
pub struct NetworkWeights {
    /// `[c1][k1][k1][k1]` (one input channel).
    pub conv1_weight: Vec<f32>,
    /// `[c1]`.
    pub conv1_bias: Vec<f32>,
    /// `[c2][c1][k2][k2][k2]`.
    pub conv2_weight: Vec<f32>,
    /// `[c2]`.
    pub conv2_bias: Vec<f32>,
    /// One per [`Architecture::heads`] entry, same order.
    pub heads: Vec<HeadWeights>,
}

/// The tensors `arch` needs, in a fixed order: trunk, then each head.
pub fn tensor_slots(arch: &Architecture) -> Result<Vec<TensorSlot>, CnnError> {
    let dims = arch.dims()?;
    let (c1, k1, c2, k2) = (arch.conv1.channels, arch.conv1.kernel, arch.conv2.channels, arch.conv2.kernel);
    let slot = |name: String, shape: Vec<usize>| TensorSlot { name, shape };
    let mut slots = vec![
        slot("conv1.weight".into(), vec![c1, 1, k1, k1, k1]),
        slot("conv1.bias".into(), vec![c1]),
        slot("conv2.weight".into(), vec![c2, c1, k2, k2, k2]),
        slot("conv2.bias".into(), vec![c2]),
    ];
    for head in &arch.heads {
        let n = &head.name;
        slots.push(slot(format!("{n}.fc1.weight"), vec![head.hidden, dims.features]));
        slots.push(slot(format!("{n}.fc1.bias"), vec![head.hidden]));
        slots.push(slot(format!("{n}.fc2.weight"), vec![head.labels.len(), head.hidden]));
        slots.push(slot(format!("{n}.fc2.bias"), vec![head.labels.len()]));
    }
    Ok(slots)
}

impl NetworkWeights {
    /// Builds the weights by asking `fetch` for each tensor of [`tensor_slots`]; `fetch` returns the
    /// tensor's shape and values, or `None` if it has no such tensor. Shapes and values are checked here.
    pub fn gather(
        arch: &Architecture,
        mut fetch: impl FnMut(&TensorSlot) -> Result<Option<(Vec<usize>, Vec<f32>)>, CnnError>,
    ) -> Result<Self, CnnError> {
        let mut tensors = Vec::new();
        for slot in tensor_slots(arch)? {
            let (shape, values) = fetch(&slot)?.ok_or_else(|| CnnError::MissingTensor { tensor: slot.name.clone() })?;
            check_tensor(&slot, &shape, &values)?;
            tensors.push(values);
        }
        let mut it = tensors.into_iter();
        let mut next = || it.next().expect("one tensor per slot");
        let (conv1_weight, conv1_bias, conv2_weight, conv2_bias) = (next(), next(), next(), next());
        let heads =
            arch.heads.iter().map(|_| HeadWeights { fc1_weight: next(), fc1_bias: next(), fc2_weight: next(), fc2_bias: next() }).collect();
        Ok(NetworkWeights { conv1_weight, conv1_bias, conv2_weight, conv2_bias, heads })
    }

    /// Random weights drawn like PyTorch's default initialisation of `Conv3d` and `Linear`
    /// (uniform in ±1/√fan_in for weights and biases), for benchmarks and tests.
    pub fn random(arch: &Architecture, seed: u64) -> Result<Self, CnnError> {
        let mut rng = ChaCha8Rng::seed_from_u64(seed);
        let mut fan_in = 1;
        Self::gather(arch, |slot| {
            if slot.shape.len() > 1 {
                fan_in = slot.shape[1..].iter().product();
            }
            let bound = 1.0 / (fan_in as f32).sqrt();
            let count = slot.shape.iter().product();
            let values = (0..count).map(|_| rng.random_range(-bound..bound)).collect();
            Ok(Some((slot.shape.clone(), values)))
        })
    }
}

fn check_tensor(slot: &TensorSlot, shape: &[usize], values: &[f32]) -> Result<(), CnnError> {
    if shape != slot.shape.as_slice() {
        return Err(CnnError::ShapeMismatch { tensor: slot.name.clone(), expected: slot.shape.clone(), found: shape.to_vec() });
    }
    let count: usize = shape.iter().product();
    if values.len() != count {
        return Err(CnnError::ShapeMismatch { tensor: slot.name.clone(), expected: slot.shape.clone(), found: vec![values.len()] });
    }
    if let Some((index, &value)) = values.iter().enumerate().find(|(_, v)| !v.is_finite()) {
        return Err(CnnError::NonFiniteWeight { tensor: slot.name.clone(), index, value });
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::PoolRounding;

    #[test]
    fn nan_weight_is_reported_with_its_tensor_and_index() {
        let arch = Architecture::aff_cnn(PoolRounding::Floor);
        let err = NetworkWeights::gather(&arch, |slot| {
            let mut values = vec![0.0; slot.shape.iter().product()];
            if slot.name == "conv2.bias" {
                values[7] = f32::NAN;
            }
            Ok(Some((slot.shape.clone(), values)))
        })
        .unwrap_err();
        assert!(matches!(err, CnnError::NonFiniteWeight { ref tensor, index: 7, .. } if tensor == "conv2.bias"), "{err}");
    }

    #[test]
    fn random_weights_are_reproducible_from_the_seed() {
        let arch = Architecture::aff_cnn(PoolRounding::Ceil);
        let a = NetworkWeights::random(&arch, 3).unwrap();
        assert_eq!(a, NetworkWeights::random(&arch, 3).unwrap());
        assert_ne!(a, NetworkWeights::random(&arch, 4).unwrap());
        let bound = 1.0 / (32.0f32 * 125.0).sqrt();
        assert!(a.conv2_weight.iter().all(|w| w.abs() <= bound));
    }
}
