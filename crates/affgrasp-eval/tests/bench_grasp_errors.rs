//! A mesh the pipeline cannot read does not end the grasping benchmark: its runs count as runs
//! without a grasp, at the failure stage `error`, with the pipeline's error, and the next mesh
//! is run.

#[path = "../../../tests/support/shared_meshes.rs"]
mod shared;

use affgrasp_core::{ObjectClass, Task};
use affgrasp_eval::{run_grasp_benchmark, FailureStage, GraspBenchConfig, NoProgress, Report};
use affgrasp_pipeline::Pipeline;
use serde_json::json;

#[test]
fn a_broken_mesh_is_an_error_run_and_the_benchmark_goes_on_with_the_next_mesh() {
    let Some(meshes) = shared::shared_meshes() else { return };
    let dir = tempfile::tempdir().unwrap();
    std::os::unix::fs::symlink(meshes.join("can"), dir.path().join("can")).unwrap();
    std::fs::create_dir(dir.path().join("broken")).unwrap();
    std::fs::write(dir.path().join("broken/broken.obj"), "v 0 0 0\nv 1 0 0\nf 1 2 3\n").unwrap();
    let can = |file: &str| json!({"file": file, "labels": "can/ycb_005_tomato_soup_can.ply", "class": "can", "orientation_bin": null});
    let manifest = json!({"meshes": [can("broken/broken.obj"), can("can/ycb_005_tomato_soup_can.obj")]});
    std::fs::write(dir.path().join("manifest.json"), manifest.to_string()).unwrap();

    let config = GraspBenchConfig { meshes: dir.path().into(), seeds: 1, instances: 0, arm_ablation: false, ..GraspBenchConfig::default() };
    let report = run_grasp_benchmark(&Pipeline::bundled().unwrap(), &config, &NoProgress).unwrap();

    let [error] = report.errors.as_slice() else { panic!("one error run: {:?}", report.errors) };
    assert_eq!((error.task, error.seed, error.true_class), (Task::Pour, 0, ObjectClass::Can));
    assert!(error.input.ends_with("broken/broken.obj") && error.error.contains("broken.obj"), "the error names the file: {error:?}");
    assert_eq!(report.real_meshes.len(), 1, "the can after it was run");
    let r = &report.summary.real_meshes;
    assert_eq!((r.meshes, r.runs, r.errors, r.arm_in_search.runs), (2, 2, 1, 2));
    assert_eq!(r.failures[&ObjectClass::Can][&FailureStage::Error], 1);
    assert_eq!(r.failures[&ObjectClass::Can].values().sum::<usize>(), 2, "every run counted once");
    let found = usize::from(report.real_meshes[0].run.report.found);
    assert_eq!(r.arm_in_search.found, Some(found as f64 / 2.0), "the error run is a run without a grasp");
    assert!(report.to_markdown().contains("| broken.obj | pour | 0 | arm in the search |"), "{}", report.to_markdown());
}
