//! Every way a weight file, model card or input grid can be wrong yields a typed error that names
//! the problem.

mod support;

use affgrasp_cnn::card::sha256_hex;
use affgrasp_cnn::{CnnError, CnnModel, ModelCard, PoolRounding};
use safetensors::tensor::TensorView;
use safetensors::{Dtype, SafeTensors};
use support::fixture;

const TINY: &str = "tiny_aff_ceil";

fn tiny_card() -> ModelCard {
    ModelCard::from_json(&std::fs::read_to_string(fixture(&format!("{TINY}.json"))).unwrap()).unwrap()
}

fn tiny_weights() -> Vec<u8> {
    std::fs::read(fixture(&format!("{TINY}.safetensors"))).unwrap()
}

/// A tensor's dtype, shape and raw bytes.
type RawTensor = (Dtype, Vec<usize>, Vec<u8>);

/// The tiny fixture's tensors, each passed through `edit` (which may drop one by returning None).
fn rewritten(edit: impl Fn(&str, Dtype, Vec<usize>, Vec<u8>) -> Option<RawTensor>) -> Vec<u8> {
    let bytes = tiny_weights();
    let file = SafeTensors::deserialize(&bytes).unwrap();
    let tensors: Vec<(String, RawTensor)> = file
        .iter()
        .filter_map(|(name, view)| edit(name, view.dtype(), view.shape().to_vec(), view.data().to_vec()).map(|t| (name.to_string(), t)))
        .collect();
    let views: Vec<(String, TensorView)> =
        tensors.iter().map(|(n, (d, s, data))| (n.clone(), TensorView::new(*d, s.clone(), data).unwrap())).collect();
    safetensors::serialize(views, None).unwrap()
}

/// Loads `weights` with the tiny card, its sha256 updated to match (so only the content is tested).
fn load_with_card(mut card: ModelCard, weights: &[u8]) -> Result<CnnModel, CnnError> {
    card.weights.sha256 = sha256_hex(weights);
    CnnModel::from_card(&card, weights)
}

#[test]
fn truncated_safetensors_is_a_format_error() {
    let bytes = tiny_weights();
    let err = load_with_card(tiny_card(), &bytes[..bytes.len() - 17]).unwrap_err();
    assert!(matches!(err, CnnError::Safetensors(_)), "{err}");
}

#[test]
fn missing_tensor_is_named() {
    let bytes = rewritten(|name, d, s, data| (name != "conv2.bias").then_some((d, s, data)));
    let err = load_with_card(tiny_card(), &bytes).unwrap_err();
    assert!(matches!(&err, CnnError::MissingTensor { tensor } if tensor == "conv2.bias"), "{err}");
}

#[test]
fn extra_tensor_is_named() {
    let bytes = rewritten(|_, d, s, data| Some((d, s, data)));
    let file = SafeTensors::deserialize(&bytes).unwrap();
    let extra = vec![0u8; 8];
    let mut views: Vec<(String, TensorView)> = file.iter().map(|(n, v)| (n.to_string(), v)).collect();
    views.push(("affordance.fc3.weight".into(), TensorView::new(Dtype::F32, vec![2], &extra).unwrap()));
    let bytes = safetensors::serialize(views, None).unwrap();
    let err = load_with_card(tiny_card(), &bytes).unwrap_err();
    assert!(matches!(&err, CnnError::UnexpectedTensor { tensor } if tensor == "affordance.fc3.weight"), "{err}");
}

#[test]
fn card_that_disagrees_with_the_tensor_shapes_names_the_tensor() {
    let mut card = tiny_card();
    card.architecture.conv2.channels = 7;
    let err = load_with_card(card, &tiny_weights()).unwrap_err();
    assert!(
        matches!(&err, CnnError::ShapeMismatch { tensor, expected, found }
            if tensor == "conv2.weight" && expected[0] == 7 && found[0] == 6),
        "{err}"
    );
}

#[test]
fn non_float32_tensor_is_refused() {
    let bytes = rewritten(|name, d, s, data| {
        if name == "affordance.fc2.bias" {
            let widened: Vec<u8> =
                data.chunks_exact(4).flat_map(|b| f64::from(f32::from_le_bytes(b.try_into().unwrap())).to_le_bytes()).collect();
            Some((Dtype::F64, s, widened))
        } else {
            Some((d, s, data))
        }
    });
    let err = load_with_card(tiny_card(), &bytes).unwrap_err();
    assert!(matches!(&err, CnnError::UnsupportedDtype { tensor, dtype } if tensor == "affordance.fc2.bias" && dtype == "F64"), "{err}");
}

#[test]
fn nan_weight_is_refused_with_its_position() {
    let bytes = rewritten(|name, d, s, mut data| {
        if name == "conv1.weight" {
            data[12..16].copy_from_slice(&f32::NAN.to_le_bytes());
        }
        Some((d, s, data))
    });
    let err = load_with_card(tiny_card(), &bytes).unwrap_err();
    assert!(matches!(&err, CnnError::NonFiniteWeight { tensor, index: 3, .. } if tensor == "conv1.weight"), "{err}");
}

#[test]
fn sha256_mismatch_is_refused() {
    let mut bytes = tiny_weights();
    let last = bytes.len() - 1;
    bytes[last] ^= 1; // still a valid file, but not the card's
    let err = CnnModel::from_card(&tiny_card(), &bytes).unwrap_err();
    assert!(matches!(&err, CnnError::Sha256Mismatch { file, .. } if file == "tiny_aff_ceil.safetensors"), "{err}");
}

#[test]
fn malformed_cards_are_refused() {
    let json = std::fs::read_to_string(fixture(&format!("{TINY}.json"))).unwrap();
    for bad in [
        json.replace("\"card_version\": 1", "\"card_version\": 2"),
        json.replace("\"pool_rounding\"", "\"pool_roundin\""),
        json.replace("\"ceil\"", "\"nearest\""),
        json.replacen("\"sha256\": \"", "\"sha256\": \"X", 1),
        json[..json.len() / 2].to_string(),
    ] {
        let err = ModelCard::from_json(&bad).unwrap_err();
        assert!(matches!(err, CnnError::InvalidCard(_)), "{err}");
    }
}

#[test]
fn card_whose_onnx_graph_is_another_network_is_refused() {
    let json = std::fs::read_to_string(fixture("paper_aff_ceil.json")).unwrap();
    let mut card = ModelCard::from_json(&json).unwrap();
    card.architecture.pool_rounding = PoolRounding::Floor;
    let onnx = std::fs::read(fixture("paper_aff_ceil.onnx")).unwrap();
    let err = CnnModel::from_card(&card, &onnx).unwrap_err();
    assert!(matches!(err, CnnError::InvalidCard(_)), "{err}");
}

#[test]
fn truncated_onnx_is_a_wire_error() {
    let bytes = std::fs::read(fixture(&format!("{TINY}.onnx"))).unwrap();
    for cut in [bytes.len() / 2, bytes.len() - 3] {
        let err = CnnModel::from_onnx(&bytes[..cut]).unwrap_err();
        assert!(matches!(&err, CnnError::OnnxWire(m) if m.contains("truncated")), "cut at {cut}: {err}");
    }
}

#[test]
fn nan_in_an_onnx_initializer_is_named_with_both_names() {
    let mut bytes = std::fs::read(fixture(&format!("{TINY}.onnx"))).unwrap();
    // Find conv2.bias's raw bytes via the safetensors copy of the same weights.
    let weights = tiny_weights();
    let file = SafeTensors::deserialize(&weights).unwrap();
    let bias = file.tensor("conv2.bias").unwrap().data().to_vec();
    let at = bytes.windows(bias.len()).position(|w| w == bias.as_slice()).expect("bias bytes in the ONNX file");
    bytes[at + 4..at + 8].copy_from_slice(&f32::INFINITY.to_le_bytes());
    let err = CnnModel::from_onnx(&bytes).unwrap_err();
    assert!(matches!(&err, CnnError::NonFiniteWeight { tensor, index: 1, .. } if tensor.starts_with("conv2.bias")), "{err}");
}

#[test]
fn onnx_that_is_not_this_network_is_refused() {
    // A protobuf that parses but whose graph is empty.
    let err = CnnModel::from_onnx(&[0x3a, 0x00]).unwrap_err();
    assert!(matches!(err, CnnError::UnsupportedGraph(_)), "{err}");
}

#[test]
fn bad_grids_are_reported_by_index() {
    let model = CnnModel::load(fixture(&format!("{TINY}.json"))).unwrap();
    let good = vec![0u8; 16 * 16 * 16];
    let short = [0u8; 100];
    let mut non_binary = good.clone();
    non_binary[77] = 2;
    let err = model.forward_batch(&[&good[..], &short[..], &non_binary[..]]).unwrap_err();
    assert!(matches!(err, CnnError::GridSize { index: 1, expected: 4096, found: 100, side: 16 }), "{err}");
    let err = model.forward_batch(&[&good[..], &non_binary[..], &short[..]]).unwrap_err();
    assert!(matches!(err, CnnError::NonBinaryVoxel { index: 1, voxel: 77, value: 2 }), "{err}");
    let err = model.forward_stacked(&good[..4000]).unwrap_err();
    assert!(matches!(err, CnnError::GridSize { index: 0, found: 4000, .. }), "{err}");
}

#[test]
fn missing_and_unknown_files_are_refused() {
    let err = CnnModel::load(fixture("no_such_model.json")).unwrap_err();
    assert!(matches!(err, CnnError::Io { .. }), "{err}");
    let err = CnnModel::load(fixture(&format!("{TINY}.safetensors"))).unwrap_err();
    assert!(matches!(err, CnnError::UnknownModelFile { .. }), "{err}");
}

#[test]
fn conv1_kernels_beyond_the_engines_tap_table_are_refused() {
    let mut arch = affgrasp_cnn::Architecture::aff_cnn(PoolRounding::Ceil);
    arch.conv1.kernel = 7;
    let weights = affgrasp_cnn::NetworkWeights::random(&arch, 1).unwrap();
    let err = CnnModel::new(arch, weights).unwrap_err();
    assert!(matches!(&err, CnnError::InvalidArchitecture(m) if m.contains("conv1 kernel 7")), "{err}");
}

/// Regression (fuzz target `onnx`, fuzz/regressions/onnx/node_without_output.onnx): a node with
/// no outputs was indexed at its first output.
#[test]
fn regression_an_onnx_node_without_outputs_is_an_unsupported_graph_not_a_panic() {
    let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../../fuzz/regressions/onnx/node_without_output.onnx");
    let err = CnnModel::from_onnx(&std::fs::read(path).unwrap()).unwrap_err();
    assert!(matches!(&err, CnnError::UnsupportedGraph(m) if m.contains("has no output")), "{err}");
}

/// Regression (fuzz target `onnx`, fuzz/regressions/onnx/weight_shape_disagrees_with_data.onnx):
/// a dense layer's weight whose dims promise more values than its data holds was transposed out
/// of bounds.
#[test]
fn regression_an_onnx_weight_whose_shape_disagrees_with_its_data_is_a_wire_error_not_a_panic() {
    let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../../fuzz/regressions/onnx/weight_shape_disagrees_with_data.onnx");
    let err = CnnModel::from_onnx(&std::fs::read(path).unwrap()).unwrap_err();
    assert!(matches!(&err, CnnError::OnnxWire(m) if m.contains("has shape") && m.contains("but holds")), "{err}");
}
