//! Weights from a safetensors file (as written by `safetensors.torch.save_file(model.state_dict())`).

use crate::weights::tensor_slots;
use crate::{Architecture, CnnError, NetworkWeights};
use safetensors::{Dtype, SafeTensors};

/// Reads and checks the weights of `arch` from safetensors bytes. Every tensor in the file must
/// be one the architecture uses, in float32 (little-endian, as the format stores it).
pub fn weights_from_safetensors(arch: &Architecture, bytes: &[u8]) -> Result<NetworkWeights, CnnError> {
    let file = SafeTensors::deserialize(bytes).map_err(|e| CnnError::Safetensors(e.to_string()))?;
    let slots = tensor_slots(arch)?;
    let mut names = file.names();
    names.sort_unstable();
    if let Some(extra) = names.iter().find(|n| !slots.iter().any(|s| s.name == **n)) {
        return Err(CnnError::UnexpectedTensor { tensor: extra.to_string() });
    }
    NetworkWeights::gather(arch, |slot| {
        let Ok(view) = file.tensor(&slot.name) else {
            return Ok(None);
        };
        if view.dtype() != Dtype::F32 {
            return Err(CnnError::UnsupportedDtype { tensor: slot.name.clone(), dtype: format!("{:?}", view.dtype()) });
        }
        let values = view.data().chunks_exact(4).map(|b| f32::from_le_bytes([b[0], b[1], b[2], b[3]])).collect();
        Ok(Some((view.shape().to_vec(), values)))
    })
}
