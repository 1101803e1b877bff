#![doc = include_str!("../README.md")]

mod architecture;
pub mod card;
mod error;
mod fast;
mod model;
pub mod onnx;
pub mod reference;
mod safetensors_import;
mod weights;

pub use architecture::{pool_window, pooled_len, Architecture, ConvSpec, HeadSpec, LayerDims, NetworkKind, PoolRounding, PoolSpec};
pub use card::{ModelCard, WeightsFormat, WeightsRef};
pub use error::CnnError;
pub use model::{BatchOutput, CnnModel, HeadOutput};
pub use onnx::architecture_from_onnx;
pub use safetensors_import::weights_from_safetensors;
pub use weights::{tensor_slots, HeadWeights, NetworkWeights, TensorSlot};
