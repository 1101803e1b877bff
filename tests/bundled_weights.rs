//! The bundled weights in assets/weights load and do their job on generated objects of the
//! held-out test split.

use affgrasp::cnn::CnnModel;
use affgrasp::core::{ObjectClass, Task};
use affgrasp::dataset::{instances, make_sample, SampleParams, SampleSpec, Split, View};
use affgrasp::detect::{affordance_scores, classify, classify_readings};
use affgrasp::voxel::VoxelGrid;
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

/// Pins the direction of [`classify`]'s turn-back: a grid turned a quarter turn shows the object
/// 9 bins further on, read by one forward pass of the bundled CO-CNN.
#[test]
fn bundled_co_cnn_reads_a_quarter_turned_object_nine_bins_further_on() {
    let co = weights("co_cnn.json");
    let (mut near, mut total) = (0, 0);
    for class in [ObjectClass::Mug, ObjectClass::Hammer, ObjectClass::Pan] {
        for &seed in instances(class, 20, Split::Test).iter().take(3) {
            let spec = SampleSpec::new(class, seed, (seed * 5 % 36) as u32, View::Full).unwrap();
            let sample = make_sample(&spec, &SampleParams::default()).unwrap();
            let turned = classify_readings(&co, &sample.grid.quarter_turns(1)).unwrap().single_pass;
            let expected = (spec.orientation.index() + 9) % 36;
            let off = (turned.orientation.index() + 36 - expected) % 36;
            total += 1;
            if off <= 1 || off == 35 {
                near += 1;
            } else {
                eprintln!(
                    "{class} #{seed} at bin {}: turned, read as bin {} (expected {expected})",
                    spec.orientation.index(),
                    turned.orientation.index()
                );
            }
        }
    }
    assert!(near >= 8, "{near}/{total} turned objects read within one bin of 9 bins on");
}

#[test]
fn bundled_aff_cnn_scores_the_functional_part_above_the_rest() {
    let aff = weights("aff_cnn.json");
    // (class, task): the part affording the task against the object's other parts. (A mug's
    // handle is too small for any window to show it without the body: it scores as pour.)
    for (class, task) in [(ObjectClass::Hammer, Task::Pound), (ObjectClass::Pan, Task::Support), (ObjectClass::Knife, Task::Cut)] {
        let (mut on, mut off) = ((0.0f64, 0usize), (0.0f64, 0usize));
        for seed in instances(class, 20, Split::Test).into_iter().take(2) {
            let sample = make_sample(&SampleSpec::new(class, seed, 4, View::Full).unwrap(), &SampleParams::default()).unwrap();
            let scores = affordance_scores(&aff, &sample.grid).unwrap();
            for v in sample.grid.occupied() {
                let voxel = scores.voxel(v);
                let total: f32 = voxel.iter().sum();
                assert!(voxel.iter().all(|s| (0.0..=1.0).contains(s)) && total <= 1.0 + 1e-4, "voxel {v:?}: {voxel:?}");
                let s = f64::from(voxel[task.index()]);
                let slot = if sample.labels[VoxelGrid::index(v)] == task.affordance().id() { &mut on } else { &mut off };
                slot.0 += s;
                slot.1 += 1;
            }
        }
        let (mean_on, mean_off) = (on.0 / on.1 as f64, off.0 / off.1 as f64);
        assert!(mean_on > mean_off + 0.2, "{class} {task}: mean score {mean_on:.2} on the part, {mean_off:.2} elsewhere");
    }
}
