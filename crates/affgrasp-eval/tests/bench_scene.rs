//! The scene benchmark end to end on a folder that holds one real mesh: the can of
//! `../shared/meshes`, seen on the table from every camera pose.

#[path = "../../../tests/support/shared_meshes.rs"]
mod shared;

use affgrasp_core::ObjectClass;
use affgrasp_eval::{run_scene_benchmark, NoProgress, SCENE_VIEWS};
use affgrasp_pipeline::Pipeline;
use serde_json::Value;
use std::path::Path;

/// A folder whose manifest lists only the entries of `class` from the real meshes' manifest,
/// their files reached through a link to the class's folder.
fn one_class_folder(meshes: &Path, class: &str) -> tempfile::TempDir {
    let mut manifest: Value = serde_json::from_str(&std::fs::read_to_string(meshes.join("manifest.json")).unwrap()).unwrap();
    let entries = manifest["meshes"].as_array_mut().unwrap();
    entries.retain(|e| e["class"] == class);
    assert_eq!(entries.len(), 1, "one {class} in the real meshes' manifest");
    let dir = tempfile::tempdir().unwrap();
    std::fs::write(dir.path().join("manifest.json"), manifest.to_string()).unwrap();
    std::os::unix::fs::symlink(meshes.join(class), dir.path().join(class)).unwrap();
    dir
}

/// The report without what the clock decides.
fn without_timings(mut v: Value) -> Value {
    for run in v["runs"].as_array_mut().unwrap() {
        run.as_object_mut().unwrap().remove("timings_s");
        if let Some(arm) = run.get_mut("arm").and_then(Value::as_object_mut) {
            arm.remove("planning_s");
        }
    }
    v
}

#[test]
fn the_scene_benchmark_of_one_mesh_segments_and_judges_every_camera_pose_the_same_way_twice() {
    let Some(meshes) = shared::shared_meshes() else { return };
    let folder = one_class_folder(&meshes, "can");
    let pipeline = Pipeline::bundled().unwrap();
    let report = run_scene_benchmark(&pipeline, folder.path(), 0, &NoProgress).unwrap();

    assert_eq!(report.runs.len(), SCENE_VIEWS.len(), "one scene per camera pose");
    for (run, &(distance_m, elevation_deg, azimuth_deg)) in report.runs.iter().zip(&SCENE_VIEWS) {
        assert_eq!(run.view, [distance_m, elevation_deg, azimuth_deg]);
        assert_eq!(run.run.true_class, ObjectClass::Can);
        assert!(0 < run.object_points && run.object_points < run.scene_points, "{} of {}", run.object_points, run.scene_points);
        // The target for segmentation, which the can meets from every pose.
        assert!((0.9..=1.0).contains(&run.iou), "IoU {} from {:?}", run.iou, run.view);
        // IoU ≤ the smaller of the segmented and the true point sets over the larger.
        let scene = run.run.report.scene.as_ref().expect("a scene input reports its scene");
        let (cut, truth) = (scene.object_points as f64, run.object_points as f64);
        assert!(cut.min(truth) / cut.max(truth) >= run.iou - 1e-12, "{cut} points cut out, {truth} true, IoU {}", run.iou);
        assert!(!run.run.report.found || run.run.report.grasp.is_some(), "a grasp found has a grasp");
    }
    let s = &report.summary;
    let share = |f: &dyn Fn(&affgrasp_eval::SceneRun) -> bool| Some(report.runs.iter().filter(|r| f(r)).count() as f64 / 3.0);
    assert_eq!(s.scenes, 3);
    assert_eq!(s.iou_at_least_0_9, share(&|r| r.iou >= 0.9));
    assert_eq!(s.class_correct, share(&|r| r.run.class_correct));
    assert_eq!(s.found, share(&|r| r.run.report.found));
    assert_eq!(s.held_with_task, share(&|r| r.run.held_with_task()));
    let mean = report.runs.iter().map(|r| r.iou).sum::<f64>() / 3.0;
    assert!((s.mean_iou.unwrap() - mean).abs() < 1e-12);

    // Same seed, same scenes, same verdicts.
    let again = run_scene_benchmark(&pipeline, folder.path(), 0, &NoProgress).unwrap();
    let json = |r: &affgrasp_eval::SceneBenchReport| without_timings(serde_json::to_value(r).unwrap());
    assert_eq!(json(&again), json(&report));
}

/// An object too small for the pipeline (an 8 mm cube: the pipeline refuses objects under 2 cm)
/// does not end the benchmark: each of its scenes is a scene without a grasp, with the error.
#[test]
fn a_scene_the_pipeline_refuses_is_an_error_scene_counted_in_every_rate() {
    let dir = tempfile::tempdir().unwrap();
    let cube = affgrasp_geometry::TriMesh::cuboid([0.004; 3]).unwrap();
    let cube = affgrasp_geometry::TriMesh::new(
        cube.vertices().iter().map(|p| p + nalgebra::Vector3::new(0.0, 0.0, 0.004)).collect(),
        cube.faces().to_vec(),
    )
    .unwrap();
    affgrasp_geometry::io::write_obj(dir.path().join("cube.obj"), &cube).unwrap();
    let labels = affgrasp_geometry::io::PlyData {
        points: cube.vertices().to_vec(),
        labels: Some(vec![4; cube.vertices().len()]),
        faces: Some(cube.faces().to_vec()),
        ..Default::default()
    };
    affgrasp_geometry::io::write_ply(dir.path().join("cube.ply"), &labels).unwrap();
    let manifest = serde_json::json!({"meshes": [{"file": "cube.obj", "labels": "cube.ply", "class": "can", "orientation_bin": null}]});
    std::fs::write(dir.path().join("manifest.json"), manifest.to_string()).unwrap();

    let report = run_scene_benchmark(&Pipeline::bundled().unwrap(), dir.path(), 0, &NoProgress).unwrap();
    let s = &report.summary;
    assert_eq!(report.runs.len() + report.errors.len(), SCENE_VIEWS.len(), "every camera pose is a scene");
    assert!(!report.errors.is_empty(), "{:?}", report.runs.iter().map(|r| &r.run.report.reason).collect::<Vec<_>>());
    assert!(report.errors.iter().all(|e| e.object == "cube.obj" && !e.error.is_empty()), "{:?}", report.errors);
    assert_eq!((s.scenes, s.errors), (SCENE_VIEWS.len(), report.errors.len()));
    let found = report.runs.iter().filter(|r| r.run.report.found).count();
    assert_eq!(s.found, Some(found as f64 / SCENE_VIEWS.len() as f64), "an error scene is a scene without a grasp");
    assert!(affgrasp_eval::Report::to_markdown(&report).contains("error: "));
}
