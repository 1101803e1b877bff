//! The engine against PyTorch's outputs on the committed fixtures (see tests/fixtures/make_fixtures.py).

mod support;

use affgrasp_cnn::{reference, CnnError, CnnModel, NetworkKind, PoolRounding};
use support::{expected, fixture, input_grids, max_abs_diff};

const TOLERANCE: f32 = 1e-5;

fn check_against_pytorch(model: &CnnModel, fixture_name: &str) {
    let grids = input_grids(fixture_name);
    let out = model.forward_batch(&grids).unwrap();
    assert_eq!(out.grids, grids.len());
    for head in &out.heads {
        let (want, labels) = expected(fixture_name, &head.name);
        assert_eq!(labels, head.labels.len(), "{fixture_name}/{}", head.name);
        let diff = max_abs_diff(&head.probabilities, &want);
        assert!(diff <= TOLERANCE, "{fixture_name}/{}: max |Δ| = {diff:e}", head.name);
    }
}

#[test]
fn safetensors_and_onnx_fixtures_match_pytorch() {
    for name in ["tiny_aff_ceil", "tiny_co_floor", "reduced_aff_floor", "reduced_co_ceil"] {
        let from_card = CnnModel::load(fixture(&format!("{name}.json"))).unwrap();
        check_against_pytorch(&from_card, name);
        let from_onnx = CnnModel::load(fixture(&format!("{name}.onnx"))).unwrap();
        check_against_pytorch(&from_onnx, name);
        // Both files hold the same network: the ONNX import recovers the card's architecture.
        assert_eq!(from_onnx.architecture(), from_card.architecture(), "{name}");
        assert_eq!(from_onnx.weights(), from_card.weights(), "{name}");
    }
}

#[test]
fn the_paper_size_network_matches_pytorch_and_the_reference() {
    let model = CnnModel::load(fixture("paper_aff_ceil.json")).unwrap();
    let dims = model.architecture().dims().unwrap();
    assert_eq!((dims.pool2, dims.features), (4, 4096), "Caffe rounding");
    check_against_pytorch(&model, "paper_aff_ceil");
    let grid = &input_grids("paper_aff_ceil")[0];
    let naive = reference::forward(model.architecture(), model.weights(), grid).unwrap();
    let fast = model.forward(grid).unwrap();
    assert!(max_abs_diff(&fast[0], &naive[0]) <= TOLERANCE);
}

#[test]
fn hand_built_onnx_with_matmul_reshape_and_swapped_relu_matches_pytorch() {
    let model = CnnModel::load(fixture("tiny_aff_ceil.matmul.onnx")).unwrap();
    assert_eq!(model.architecture().pool_rounding, PoolRounding::Ceil);
    // No label metadata in this file: labels are the output indices.
    assert_eq!(model.architecture().heads[0].labels, ["0", "1", "2", "3", "4"]);
    check_against_pytorch(&model, "tiny_aff_ceil");
}

#[test]
fn onnx_metadata_supplies_head_names_and_labels() {
    let model = CnnModel::load(fixture("tiny_co_floor.onnx")).unwrap();
    let arch = model.architecture();
    assert_eq!(arch.kind, NetworkKind::CoCnn);
    assert_eq!(arch.heads[0].name, "class");
    assert_eq!(arch.heads[0].labels[9], "wine_glass");
    assert_eq!(arch.heads[1].labels.len(), 36);
    assert_eq!(arch.pool_rounding, PoolRounding::Floor);
}

#[test]
fn float64_onnx_weights_are_refused_naming_the_tensor() {
    let err = CnnModel::load(fixture("tiny_aff_ceil.float64.onnx")).unwrap_err();
    assert!(matches!(&err, CnnError::UnsupportedDtype { tensor, dtype } if tensor == "conv1.weight" && dtype == "DOUBLE"), "{err}");
}

#[test]
fn regression_flatten_read_by_two_heads_imports_as_co_cnn() {
    // The first ONNX importer asked for a single reader of the flattened features and refused
    // every CO-CNN export, whose Flatten output feeds both towers.
    let model = CnnModel::from_onnx(&std::fs::read(fixture("reduced_co_ceil.onnx")).unwrap()).unwrap();
    let names: Vec<&str> = model.architecture().heads.iter().map(|h| h.name.as_str()).collect();
    assert_eq!(names, ["class", "orientation"]);
}
