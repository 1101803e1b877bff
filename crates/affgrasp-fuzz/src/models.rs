//! The networks' files: the model card (JSON), safetensors weights, ONNX models (our own protobuf
//! reader).

use affgrasp_cnn::{tensor_slots, weights_from_safetensors, Architecture, CnnModel, ModelCard};
use std::sync::OnceLock;

/// The card of the small AFF-CNN whose safetensors file seeds the `safetensors` corpus.
const TINY_CARD: &str = include_str!("../../affgrasp-cnn/tests/fixtures/tiny_aff_ceil.json");

/// Largest input side the `onnx` target runs a forward pass on (larger models only parse).
const FORWARD_MAX_GRID: usize = 16;

fn tiny_architecture() -> &'static Architecture {
    static ARCH: OnceLock<Architecture> = OnceLock::new();
    ARCH.get_or_init(|| ModelCard::from_json(TINY_CARD).expect("the fixture's card is valid").architecture)
}

pub(crate) fn model_card(data: &[u8]) {
    let Ok(text) = std::str::from_utf8(data) else { return };
    if let Ok(card) = ModelCard::from_json(text) {
        // A card that parsed describes a network whose tensors can be listed.
        tensor_slots(&card.architecture).expect("a valid card's tensors are listed");
    }
}

pub(crate) fn safetensors(data: &[u8]) {
    let arch = tiny_architecture();
    if let Ok(weights) = weights_from_safetensors(arch, data) {
        // Weights that import fit their architecture, and run.
        let model = CnnModel::new(arch.clone(), weights).expect("imported weights fit the architecture");
        forward_on_empty_grid(&model);
    }
}

pub(crate) fn onnx(data: &[u8]) {
    if let Ok(model) = CnnModel::from_onnx(data) {
        if model.grid_size() <= FORWARD_MAX_GRID {
            forward_on_empty_grid(&model);
        }
    }
}

/// A forward pass on an empty grid: an error (non-finite weights) is fine, a panic is not; every
/// head answers with one row of its labels' width.
fn forward_on_empty_grid(model: &CnnModel) {
    let grid = vec![0u8; model.architecture().grid_voxels()];
    if let Ok(out) = model.forward(&grid) {
        for (head, row) in model.architecture().heads.iter().zip(&out) {
            assert_eq!(row.len(), head.labels.len(), "head {} has a probability per label", head.name);
        }
    }
}
