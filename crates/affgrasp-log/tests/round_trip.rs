//! Logs written by [`McapLogger`] read back with the `mcap` crate: the messages, schemas and
//! payloads expected, the same bytes for the same calls, and typed errors for bad input.

use affgrasp_core::{ObjectClass, OrientationBin};
use affgrasp_log::*;
use nalgebra::{Isometry3, Point3, Vector3};
use std::collections::BTreeMap;
use std::io::Cursor;

fn write_sample_log() -> Vec<u8> {
    let mut log = McapLogger::from_writer(Cursor::new(Vec::new())).unwrap();
    let pts = [Point3::new(0.0, 0.0, 0.0), Point3::new(0.1, 0.2, 0.3), Point3::new(-0.1, 0.0, 0.05)];
    log.log_point_cloud("/points", 0, "object", &pts, &[("score_cut", &[0.0, 0.5, 1.0])]).unwrap();
    let layout = VoxelGridLayout { corner: Isometry3::identity(), cell_size: Vector3::repeat(0.01), dims: [2, 3, 4] };
    log.log_voxel_grid("/voxels", 0, "object", &layout, &[("occupancy", &[1.0; 24])]).unwrap();
    let e = SceneEntity { id: "a".into(), frame_id: "object".into(), ..SceneEntity::default() };
    log.log_scene("/scene", 1, std::slice::from_ref(&e)).unwrap();
    log.log_scene("/scene", 2, &[e]).unwrap();
    log.log_frame_transforms("/tf", 3, &[FrameTransform { parent: "world".into(), child: "object".into(), pose: Isometry3::identity() }])
        .unwrap();
    log.log_classification(
        "/class",
        4,
        &Classification { class: ObjectClass::Pan, class_scores: vec![0.1; 10], orientation: OrientationBin::new(3).unwrap() },
    )
    .unwrap();
    for i in 0..3 {
        log.log_planner_progress(
            "/planner",
            5 + i,
            &PlannerProgress { iteration: i, best_objective: 0.1, best_quality: 0.05, evaluations: i },
        )
        .unwrap();
    }
    log.finish().unwrap().into_inner()
}

#[test]
fn round_trip_counts_messages_and_schema_names_per_topic() {
    let bytes = write_sample_log();
    let mut per_topic: BTreeMap<String, (usize, String)> = BTreeMap::new();
    for m in mcap::MessageStream::new(&bytes).unwrap() {
        let m = m.unwrap();
        assert_eq!(m.log_time, m.publish_time);
        assert_eq!(m.channel.message_encoding, "json");
        let schema = m.channel.schema.as_ref().unwrap();
        assert_eq!(schema.encoding, "jsonschema");
        let v: serde_json::Value = serde_json::from_slice(&m.data).unwrap();
        assert!(v.is_object());
        let entry = per_topic.entry(m.channel.topic.clone()).or_insert((0, schema.name.clone()));
        entry.0 += 1;
    }
    let expect = |t: &str, n: usize, s: &str| assert_eq!(per_topic[t], (n, s.to_string()), "{t}");
    expect("/points", 1, "foxglove.PointCloud");
    expect("/voxels", 1, "foxglove.VoxelGrid");
    expect("/scene", 2, "foxglove.SceneUpdate");
    expect("/tf", 1, "foxglove.FrameTransforms");
    expect("/class", 1, "affgrasp.Classification");
    expect("/planner", 3, "affgrasp.PlannerProgress");
    assert_eq!(per_topic.len(), 6);
}

#[test]
fn same_calls_write_identical_bytes() {
    assert_eq!(write_sample_log(), write_sample_log());
}

#[test]
fn point_cloud_data_decodes_to_the_points_and_fields() {
    let mut log = McapLogger::from_writer(Cursor::new(Vec::new())).unwrap();
    let pts = [Point3::new(1.0, 2.0, 3.0), Point3::new(4.0, 5.0, 6.0)];
    log.log_point_cloud("/p", 10, "f", &pts, &[("s", &[0.25, 0.75])]).unwrap();
    let bytes = log.finish().unwrap().into_inner();
    let m = mcap::MessageStream::new(&bytes).unwrap().next().unwrap().unwrap();
    let v: serde_json::Value = serde_json::from_slice(&m.data).unwrap();
    assert_eq!(v["point_stride"], 16);
    assert_eq!(v["timestamp"]["nsec"], 10);
    use base64::Engine;
    let data = base64::engine::general_purpose::STANDARD.decode(v["data"].as_str().unwrap()).unwrap();
    let floats: Vec<f32> = data.chunks(4).map(|c| f32::from_le_bytes(c.try_into().unwrap())).collect();
    assert_eq!(floats, [1.0, 2.0, 3.0, 0.25, 4.0, 5.0, 6.0, 0.75]);
}

#[test]
fn voxel_grid_strides_follow_foxglove_z_y_x_order() {
    let mut log = McapLogger::from_writer(Cursor::new(Vec::new())).unwrap();
    let layout = VoxelGridLayout { corner: Isometry3::identity(), cell_size: Vector3::repeat(0.5), dims: [2, 3, 4] };
    let values: Vec<f64> = (0..24).map(f64::from).collect();
    log.log_voxel_grid("/v", 0, "f", &layout, &[("value", &values)]).unwrap();
    let bytes = log.finish().unwrap().into_inner();
    let m = mcap::MessageStream::new(&bytes).unwrap().next().unwrap().unwrap();
    let v: serde_json::Value = serde_json::from_slice(&m.data).unwrap();
    assert_eq!((v["column_count"].as_u64(), v["row_count"].as_u64()), (Some(2), Some(3)));
    assert_eq!((v["cell_stride"].as_u64(), v["row_stride"].as_u64(), v["slice_stride"].as_u64()), (Some(4), Some(8), Some(24)));
    assert_eq!(layout.index([1, 2, 3]), 23);
}

#[test]
fn bad_inputs_are_typed_errors() {
    let mut log = McapLogger::from_writer(Cursor::new(Vec::new())).unwrap();
    let pts = [Point3::new(0.0, f64::NAN, 0.0)];
    assert!(matches!(log.log_point_cloud("/p", 0, "f", &pts, &[]), Err(LogError::NonFinite { .. })));
    let pts = [Point3::origin()];
    assert!(matches!(
        log.log_point_cloud("/p", 0, "f", &pts, &[("s", &[1.0, 2.0])]),
        Err(LogError::FieldLength { expected: 1, actual: 2, .. })
    ));
    assert!(matches!(log.log_point_cloud("/p", 0, "f", &pts, &[("x", &[1.0])]), Err(LogError::FieldName { .. })));
    assert!(matches!(log.log_point_cloud("/p", 0, "f", &pts, &[("s", &[1e300])]), Err(LogError::NonFinite { .. })));
    let layout = VoxelGridLayout { corner: Isometry3::identity(), cell_size: Vector3::repeat(0.5), dims: [0, 1, 1] };
    assert!(matches!(log.log_voxel_grid("/v", 0, "f", &layout, &[("a", &[])]), Err(LogError::GridShape { .. })));
    log.log_point_cloud("/p", 5, "f", &pts, &[]).unwrap();
    assert!(matches!(log.log_point_cloud("/p", 4, "f", &pts, &[]), Err(LogError::TimeWentBack { .. })));
    assert!(matches!(log.log_scene("/p", 6, &[]), Err(LogError::TopicSchemaConflict { .. })));
    assert!(matches!(log.log_json("/j", 0, "x.Y", "{not json", &serde_json::json!({})), Err(LogError::SchemaJson { .. })));
    let scores = vec![f64::INFINITY; 10];
    let c = Classification { class: ObjectClass::Mug, class_scores: scores, orientation: OrientationBin::new(0).unwrap() };
    assert!(matches!(log.log_classification("/c", 0, &c), Err(LogError::NonFinite { .. })));
}
