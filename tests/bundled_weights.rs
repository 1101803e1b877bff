//! The bundled weights in assets/weights load and do their job on generated objects of the
//! held-out test split.

use affgrasp::cnn::CnnModel;
use affgrasp::core::ObjectClass;
use affgrasp::dataset::{instances, make_sample, SampleParams, SampleSpec, Split, View};
use affgrasp::detect::{affordance_scores, classify};
use std::path::PathBuf;

fn weights(name: &str) -> CnnModel {
    let path = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../assets/weights").join(name);
    CnnModel::load(&path).unwrap_or_else(|e| panic!("{}: {e}", path.display()))
}

#[test]
fn bundled_co_cnn_classifies_test_objects_of_every_class() {
    let co = weights("co_cnn.json");
    let mut correct = 0;
    let mut total = 0;
    for class in ObjectClass::ALL {
        for &seed in instances(class, 20, Split::Test).iter().take(3) {
            let spec = SampleSpec::new(class, seed, (seed * 7 % 36) as u32, View::Full).unwrap();
            let sample = make_sample(&spec, &SampleParams::default()).unwrap();
            let c = classify(&co, &sample.grid).unwrap();
            total += 1;
            if c.class == class {
                correct += 1;
            } else {
                eprintln!("{class} #{seed} classified as {}", c.class);
            }
        }
    }
    assert_eq!(total, 30);
    assert!(correct >= 27, "{correct}/{total} held-out objects classified right");
}

#[test]
fn bundled_aff_cnn_scores_every_occupied_voxel() {
    let aff = weights("aff_cnn.json");
    let seed = instances(ObjectClass::Mug, 20, Split::Test)[0];
    let sample = make_sample(&SampleSpec::new(ObjectClass::Mug, seed, 4, View::Full).unwrap(), &SampleParams::default()).unwrap();
    let scores = affordance_scores(&aff, &sample.grid).unwrap();
    for v in sample.grid.occupied() {
        let total: f32 = scores.voxel(v).iter().sum();
        assert!((total - 1.0).abs() < 1e-4, "voxel {v:?}: scores sum to {total}");
    }
}
