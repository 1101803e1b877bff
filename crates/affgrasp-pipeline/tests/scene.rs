//! A grasp from a depth camera's scene: the bundled mug on the workcell's table, rendered with a
//! structured-light sensor's noise, segmented from the table and grasped.

use affgrasp_core::Task;
use affgrasp_geometry::io::load_mesh;
use affgrasp_geometry::{Intrinsics, SensorNoise, TriMesh};
use affgrasp_pipeline::{Completion, Observation, Pipeline, HALF_TURN_COPIES};
use affgrasp_robot::ObjectPlacement;
use affgrasp_scene::{render_table_scene, segmentation_iou, CameraView, Pick, RenderedScene, TableTop};

const MUG: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/../../assets/examples/mug.ply");

/// The mug resting at `placement` on the workcell's table, seen from `view`.
fn scene(pipeline: &Pipeline, placement: &ObjectPlacement, view: &CameraView, noise: &SensorNoise) -> (RenderedScene, TableTop) {
    let mesh = load_mesh(std::path::Path::new(MUG)).unwrap();
    let cell = &pipeline.robot().workcell;
    let pose = cell.object_pose(placement, mesh.vertices()).unwrap();
    let world = TriMesh::new(mesh.vertices().iter().map(|v| pose * v).collect(), mesh.faces().to_vec()).unwrap();
    let table = TableTop { center_xy_m: cell.table.center_xy_m, size_xy_m: cell.table.size_xy_m, top_z_m: cell.table.top_z_m };
    (render_table_scene(&world, &table, view, &Intrinsics::structured_light_vga(), noise, 7).unwrap(), table)
}

#[test]
fn a_mug_seen_by_a_noisy_depth_camera_is_segmented_from_the_table_classified_and_planned_the_same_twice() {
    let pipeline = Pipeline::bundled().unwrap();
    let placement = ObjectPlacement::new(0.55, 0.05, 30.0);
    let view = CameraView { distance_m: 0.7, elevation_deg: 40.0, azimuth_deg: 200.0 };
    let (rendered, table) = scene(&pipeline, &placement, &view, &SensorNoise::structured_light());
    let camera = nalgebra::Point3::from(rendered.pose.translation.vector);
    let (observation, segmented) =
        Observation::of_scene(&rendered.points, Some(&camera), Pick::Nearest, pipeline.config().shell_voxel, 0).unwrap();
    let iou = segmentation_iou(&segmented.object().indices, &rendered.on_object);
    assert!(iou >= 0.9, "segmentation IoU {iou}");
    assert!((segmented.table_z_m() - table.top_z_m).abs() < 2e-3, "table at {} m", segmented.table_z_m());
    let run = pipeline.grasp(&observation, Task::Pour, 0).unwrap();
    assert_eq!(run.classification.class.to_string(), "mug");
    let cleaning = observation.cleaning.as_ref().unwrap();
    assert!(cleaning.noise_estimate_mm > 0.5, "{cleaning:?}");
    assert!(cleaning.smoothed && cleaning.outliers_removed < cleaning.points_in / 20, "{cleaning:?}");
    assert_eq!(run.placement, placement_of(&segmented), "the object rests where the camera saw it");
    let again = pipeline.grasp(&observation, Task::Pour, 0).unwrap();
    assert_eq!(
        (run.reason(), run.grasp().map(|g| g.palm_pose)),
        (again.reason(), again.grasp().map(|g| g.palm_pose)),
        "same seed, same run"
    );
}

fn placement_of(scene: &affgrasp_scene::SegmentedScene) -> ObjectPlacement {
    let c = scene.object().centroid;
    ObjectPlacement::new(c.x, c.y, 0.0)
}

const CAN: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/../../assets/examples/can.ply");

/// The mesh at `path` resting at `placement` on the workcell's table, seen from `view` by the
/// structured-light sensor and cut out of the scene (the largest object): the observation, the
/// segmentation, the mesh in the world and its pose.
fn seen_on_table(
    pipeline: &Pipeline,
    path: &str,
    placement: &ObjectPlacement,
    view: &CameraView,
) -> (Observation, affgrasp_scene::SegmentedScene, TriMesh, nalgebra::Isometry3<f64>) {
    let mesh = load_mesh(std::path::Path::new(path)).unwrap();
    let cell = &pipeline.robot().workcell;
    let pose = cell.object_pose(placement, mesh.vertices()).unwrap();
    let world = TriMesh::new(mesh.vertices().iter().map(|v| pose * v).collect(), mesh.faces().to_vec()).unwrap();
    let table = TableTop { center_xy_m: cell.table.center_xy_m, size_xy_m: cell.table.size_xy_m, top_z_m: cell.table.top_z_m };
    let rendered =
        render_table_scene(&world, &table, view, &Intrinsics::structured_light_vga(), &SensorNoise::structured_light(), 3).unwrap();
    let camera = nalgebra::Point3::from(rendered.pose.translation.vector);
    let (seen, segmented) =
        Observation::of_scene(&rendered.points, Some(&camera), Pick::Largest, pipeline.config().shell_voxel, 0).unwrap();
    (seen, segmented, world, pose)
}

#[test]
fn a_can_seen_from_one_side_is_turned_about_its_true_axis_and_grasped_where_it_stands() {
    let pipeline = Pipeline::bundled().unwrap();
    let view = CameraView { distance_m: 0.7, elevation_deg: 40.0, azimuth_deg: 200.0 };
    let (seen, segmented, world, _) = seen_on_table(&pipeline, CAN, &ObjectPlacement::new(0.55, 0.05, 30.0), &view);
    let completed = pipeline.completed(&seen).unwrap();
    let Some(Completion::Revolved { axis_xy_m, .. }) = completed.scene.as_ref().unwrap().completion else {
        panic!("{:?}", completed.scene)
    };
    // The can's true axis (the centre of its bounding box in the world) in the scene's object frame.
    let (lo, hi) = world.aabb();
    let c = segmented.object().centroid;
    let truth = [(lo.x + hi.x) / 2.0 - c.x, (lo.y + hi.y) / 2.0 - c.y];
    let off = (axis_xy_m[0] - truth[0]).hypot(axis_xy_m[1] - truth[1]);
    assert!(off < 0.005, "axis {axis_xy_m:?} vs {truth:?}: {off} m off");
    assert_eq!(completed.cloud.len(), HALF_TURN_COPIES * seen.cloud.len());
    let run = pipeline.grasp(&completed, Task::Pour, 0).unwrap();
    assert!(run.grasp().is_some(), "{}", run.reason());
    assert!(run.settle.as_ref().is_some_and(|s| s.success), "held in the physics check");
    let again = pipeline.grasp(&pipeline.completed(&seen).unwrap(), Task::Pour, 0).unwrap();
    assert_eq!(run.grasp().map(|g| g.palm_pose), again.grasp().map(|g| g.palm_pose), "same seed, same grasp");
}

#[test]
fn a_scene_runs_log_shows_the_scene_in_the_world_with_each_points_role_and_the_table_plane() {
    let pipeline = Pipeline::bundled().unwrap();
    let placement = ObjectPlacement::new(0.55, 0.0, 0.0);
    let view = CameraView { distance_m: 0.6, elevation_deg: 50.0, azimuth_deg: 180.0 };
    let (rendered, _) = scene(&pipeline, &placement, &view, &SensorNoise::exact());
    let camera = nalgebra::Point3::from(rendered.pose.translation.vector);
    let (seen, segmented) =
        Observation::of_scene(&rendered.points, Some(&camera), Pick::Nearest, pipeline.config().shell_voxel, 0).unwrap();
    let run = pipeline.plan(&seen, Task::Pour, 0).unwrap();
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("scene.mcap");
    pipeline.write_log(&path, &seen, &run).unwrap();
    let bytes = std::fs::read(&path).unwrap();
    let mut cloud = None;
    let mut plane = None;
    for m in mcap::MessageStream::new(&bytes).unwrap() {
        let m = m.unwrap();
        let data: serde_json::Value = serde_json::from_slice(&m.data).unwrap();
        match m.channel.topic.as_str() {
            "/scene/points" => cloud = Some(data),
            "/scene/table_plane" => plane = Some(data),
            _ => {}
        }
    }
    let cloud = cloud.expect("/scene/points is logged");
    assert_eq!(cloud["frame_id"], "world");
    let fields: Vec<&str> = cloud["fields"].as_array().unwrap().iter().map(|f| f["name"].as_str().unwrap()).collect();
    assert_eq!(fields, ["x", "y", "z", "role"]);
    // Every point of the scene: the base64 data's bytes over the stride.
    let data = cloud["data"].as_str().unwrap();
    let bytes = data.len() / 4 * 3 - data.chars().rev().take_while(|&c| c == '=').count();
    assert_eq!(bytes / cloud["point_stride"].as_u64().unwrap() as usize, rendered.points.len());
    let plane = plane.expect("/scene/table_plane is logged");
    let z = plane["entities"][0]["cubes"][0]["pose"]["position"]["z"].as_f64().unwrap();
    assert!((z - segmented.table_z_m()).abs() < 0.005, "the plane drawn at the table found: {z}");
}

const SCREWDRIVER: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/../../assets/examples/screwdriver.ply");

/// A tool lying on the table, seen from one side, is mirrored about the vertical plane along its
/// long axis: the plane passes through the tool's true axis, and the far side the camera does not
/// see is there (issue #19).
#[test]
fn a_screwdriver_seen_from_one_side_is_mirrored_about_the_plane_through_its_axis() {
    let pipeline = Pipeline::bundled().unwrap();
    let view = CameraView { distance_m: 0.7, elevation_deg: 40.0, azimuth_deg: 180.0 };
    let (seen, segmented, _, pose) = seen_on_table(&pipeline, SCREWDRIVER, &ObjectPlacement::new(0.55, 0.0, 30.0), &view);
    let completed = pipeline.completed(&seen).unwrap();
    let Some(Completion::Mirrored { point_xy_m, normal_xy }) = completed.scene.as_ref().unwrap().completion else {
        panic!("{:?}", completed.scene)
    };
    // The screwdriver's long axis is the nominal frame's x, turned by the placement's 30°.
    let long = [30f64.to_radians().cos(), 30f64.to_radians().sin()];
    assert!((normal_xy[0] * long[0] + normal_xy[1] * long[1]).abs() < 0.1, "the plane holds the long axis: {normal_xy:?}");
    // The true axis passes through the mesh's bounding-box centre (its frame's origin, the
    // generator's), which lies at the pose's x, y in the world.
    let c = segmented.object().centroid;
    let truth = [pose.translation.x - c.x, pose.translation.y - c.y];
    let off = ((point_xy_m[0] - truth[0]) * normal_xy[0] + (point_xy_m[1] - truth[1]) * normal_xy[1]).abs();
    assert!(off < 0.003, "the plane {off} m off the true axis");
    assert_eq!(completed.cloud.len(), 2 * seen.cloud.len());
    let across = |p: &nalgebra::Point3<f64>| (p.x - truth[0]) * normal_xy[0] + (p.y - truth[1]) * normal_xy[1];
    let (seen_lo, seen_hi) = seen.cloud.points().iter().map(across).fold((f64::MAX, f64::MIN), |(a, b), v| (a.min(v), b.max(v)));
    let (lo, hi) = completed.cloud.points().iter().map(across).fold((f64::MAX, f64::MIN), |(a, b), v| (a.min(v), b.max(v)));
    assert!(lo < seen_lo - 0.002 || hi > seen_hi + 0.002, "the hidden side is there: seen {seen_lo}..{seen_hi}, completed {lo}..{hi}");
}
