//! The pipeline on generated objects with the bundled weights.

use affgrasp_core::{ObjectClass, Task};
use affgrasp_geometry::{sample_surface, Point, PointCloud};
use affgrasp_pipeline::*;
use affgrasp_robot::Opening;
use std::sync::OnceLock;

fn pipeline() -> &'static Pipeline {
    static P: OnceLock<Pipeline> = OnceLock::new();
    P.get_or_init(|| Pipeline::bundled().expect("the bundled weights load"))
}

fn mug() -> affgrasp_geometry::TriMesh {
    affgrasp_synth::generate(ObjectClass::Mug, 11).unwrap().mesh
}

#[test]
fn a_full_view_of_a_mug_is_grasped_for_pouring_and_the_run_repeats_exactly() {
    let p = pipeline();
    let obs = Observation::of_mesh(&mug(), View::full(0), p.config().shell_voxel).unwrap();
    // Seed 1: a grasp of this mug at the workcell's default spot holds in physics (so it does at
    // each of seeds 1–5; at seed 0, since the fingertip fit asks for a hand clear of itself, the
    // climb takes another path and ends at grasps the arm has no motion to — `bench-grasp`
    // measures the rates, which rose with it).
    let run = p.grasp(&obs, Task::Pour, 1).unwrap();
    assert_eq!(run.classification.class, ObjectClass::Mug);
    let g = run.grasp().unwrap_or_else(|| panic!("no grasp: {}", run.reason()));
    assert!(g.epsilon > 0.0);
    assert_eq!(run.epsilon, p.config().affordance_thresholds.get(Task::Pour), "ψ = 0: A_t at pour's own ε");
    assert_eq!(run.contacts_in_allowed_region(), Some(true));
    let error = run.approach_error_deg().unwrap();
    assert!(error <= p.config().approach_tolerance_deg + 1e-9, "approach {error}° outside D");
    let settled = run.settle.as_ref().expect("a found grasp is settled");
    let names: Vec<&str> = settled.phases.iter().map(|ph| ph.name).collect();
    assert_eq!(names[..4], ["table settle", "approach", "close", "lift"]);
    assert_eq!(names.len(), 11, "then six gravity directions and the shake");
    assert!(run.arm_motion().is_some(), "a grasp is found only with the arm's motion to it");
    assert!(run.plan.as_ref().unwrap().progress.len() > 10, "the planner's progress is recorded");

    let again = p.grasp(&obs, Task::Pour, 1).unwrap();
    assert_eq!(again.grasp(), run.grasp());
    assert_eq!(again.arm_motion().map(|m| &m.trajectory), run.arm_motion().map(|m| &m.trajectory));
    assert_eq!(again.settle.as_ref().map(|s| (s.success, s.drift_m)), Some((settled.success, settled.drift_m)));
}

#[test]
fn simulation_in_the_loop_returns_only_a_grasp_that_held_and_lists_every_candidate_it_simulated() {
    let p = pipeline();
    let obs = Observation::of_mesh(&mug(), View::full(0), p.config().shell_voxel).unwrap();
    let run = p.grasp(&obs, Task::Pour, 1).unwrap(); // as above: seed 1
    let trials = &run.physics_trials;
    let most = Opening::LADDER.len() * p.config().physics_candidates;
    assert!(!trials.is_empty() && trials.len() <= most, "each candidate with each opening: {trials:?}");
    assert!(trials.windows(2).all(|w| w[1].candidate == w[0].candidate || w[1].candidate == w[0].candidate + 1), "{trials:?}");
    assert!(trials[0].candidate == 0 && trials.last().unwrap().candidate < p.config().physics_candidates, "{trials:?}");
    let (last, before) = trials.split_last().unwrap();
    assert!(last.held && last.failed_phase.is_none(), "the grasp returned is the one that held: {trials:?}");
    assert!(before.iter().all(|t| !t.held && t.failed_phase.is_some()), "every earlier one failed, and says where: {trials:?}");
    assert_eq!(run.settle.as_ref().map(|s| s.success), Some(true));
    assert!(p.plan(&obs, Task::Pour, 0).unwrap().physics_trials.is_empty(), "planning alone simulates nothing");

    // Pads without friction hold nothing: every candidate simulated fails, and the run says so
    // rather than returning a grasp the check dropped. Seed 1: the arm reaches two candidates
    // (at seed 0 only one), each with every opening it reaches.
    let mut config = p.config().clone();
    config.settle.friction = 0.01;
    config.physics_candidates = 2;
    let slippery = p.with_config(config).unwrap();
    let run = slippery.grasp(&obs, Task::Pour, 1).unwrap();
    assert!(run.grasp().is_none() && run.settle.is_none(), "no grasp that failed is returned");
    let simulated: Vec<usize> = run.physics_trials.iter().map(|t| t.candidate).collect();
    assert!(
        simulated.first() == Some(&0) && simulated.last() == Some(&1),
        "the budget of two candidates is spent: {:?}",
        run.physics_trials
    );
    assert!(simulated.len() <= 2 * Opening::LADDER.len(), "each with at most every opening: {:?}", run.physics_trials);
    assert!(run.physics_trials.iter().all(|t| !t.held));
    let reason = run.reason();
    assert!(reason.contains("none of the 2 candidates") && reason.contains("physics"), "{reason}");

    let mut config = p.config().clone();
    config.physics_candidates = 0;
    let e = p.with_config(config).unwrap_err().to_string();
    assert!(e.contains("physics_candidates"), "{e}");
}

#[test]
fn a_three_times_heavier_copy_gets_another_grasp_or_none_never_one_the_check_drops() {
    let p = pipeline();
    let obs = Observation::of_mesh(&mug(), View::full(1), p.config().shell_voxel).unwrap();
    let light = p.grasp(&obs, Task::Pour, 1).unwrap();
    let mut config = p.config().clone();
    config.settle.density *= 3.0;
    let heavy = p.with_config(config).unwrap().grasp(&obs, Task::Pour, 1).unwrap();
    let light_load = light.load.unwrap().mass_kg;
    let heavy_load = heavy.load.unwrap().mass_kg;
    assert!((heavy_load / light_load - 3.0).abs() < 1e-5, "{light_load} kg vs {heavy_load} kg");
    match heavy.grasp() {
        Some(g) => {
            assert_eq!(heavy.settle.as_ref().map(|s| s.success), Some(true), "a grasp returned for the heavy copy held it");
            assert!(heavy.physics_trials.last().is_some_and(|t| t.held));
            if light.grasp() == Some(g) {
                assert!(light.settle.as_ref().is_some_and(|s| s.success), "the same grasp holds both");
            }
        }
        None => assert!(!heavy.reason().is_empty() && heavy.reason() != "found", "{}", heavy.reason()),
    }
}

#[test]
fn the_bundled_thresholds_are_those_of_the_shipped_file() {
    let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../../assets/weights").join(THRESHOLD_FILE);
    let shipped = ThresholdFile::read(&path).unwrap();
    assert_eq!(pipeline().config().affordance_thresholds, shipped.epsilon);
    assert!(Task::ALL.iter().any(|&t| shipped.epsilon.get(t) != shipped.epsilon.get(Task::Cut)), "one ε per task, not one for all");
}

#[test]
fn regression_a_threshold_file_with_one_epsilon_for_all_tasks_is_an_error_naming_it() {
    let path = std::path::Path::new(env!("CARGO_TARGET_TMPDIR")).join("single_epsilon_threshold.json");
    std::fs::write(&path, r#"{"epsilon": 0.7, "chosen_by": "Youden's J", "command": "affgrasp eval"}"#).unwrap();
    let e = ThresholdFile::read(&path).unwrap_err().to_string();
    assert!(e.contains("single_epsilon_threshold.json") && e.contains("expected a map"), "{e}");
}

#[test]
fn a_threshold_file_with_a_field_it_does_not_know_is_an_error_naming_it() {
    let path = std::path::Path::new(env!("CARGO_TARGET_TMPDIR")).join("extra_field_threshold.json");
    let epsilon = r#"{"cut": 0.5, "poke": 0.2, "pound": 0.5, "pour": 0.8, "support": 0.8}"#;
    std::fs::write(&path, format!(r#"{{"epsilon": {epsilon}, "chosen_by": "F1", "command": "affgrasp eval", "epsilon_pour": 0.1}}"#))
        .unwrap();
    let e = ThresholdFile::read(&path).unwrap_err().to_string();
    assert!(e.contains("extra_field_threshold.json") && e.contains("unknown field `epsilon_pour`"), "{e}");
}

#[test]
fn a_task_the_detected_class_does_not_afford_is_a_reason_not_an_error() {
    let p = pipeline();
    let obs = Observation::of_mesh(&mug(), View::full(1), p.config().shell_voxel).unwrap();
    let run = p.plan(&obs, Task::Cut, 0).unwrap();
    assert!(run.grasp().is_none() && run.plan.is_none() && run.allowed.is_empty());
    assert_eq!(run.reason(), "the detected class mug does not afford cut");
}

#[test]
fn a_bare_cloud_and_a_partial_view_are_planned_on_what_was_seen() {
    let p = pipeline();
    let mesh = mug();
    let points = sample_surface(&mesh, 20_000, 3).unwrap().cloud.points().to_vec();
    let obs = Observation::of_cloud(PointCloud::new(points).unwrap(), p.config().shell_voxel).unwrap();
    assert_eq!(obs.collision_source, CollisionSource::VoxelShell);
    assert!(obs.cloud.normals().is_some(), "normals estimated");
    let run = p.plan(&obs, Task::Pour, 0).unwrap();
    assert_eq!(run.planner_points.len(), p.config().planner_points);
    assert_eq!(run.classification.class, ObjectClass::Mug);
    let g = run.grasp().unwrap_or_else(|| panic!("no grasp on the bare cloud: {}", run.reason()));
    assert_eq!(run.contacts_in_allowed_region(), Some(true));
    assert!(g.epsilon >= p.config().planner.min_epsilon);

    let partial = Observation::of_mesh(&mesh, View::Partial { view_seed: 2 }, p.config().shell_voxel).unwrap();
    assert!(partial.camera.is_some());
    assert_eq!(partial.physical_mesh.faces().len(), mesh.faces().len(), "physics holds the real mug");
    assert!(partial.cloud.len() < obs.cloud.len(), "a partial view sees less than the whole surface");
    let run = p.plan(&partial, Task::Pour, 0).unwrap();
    assert!(run.plan.is_some(), "the planner ran on the partial view: {}", run.reason());
    assert_eq!(run.planner_points.len(), p.config().planner_points.min(partial.cloud.len()));
    assert!(run.planner_points.iter().all(|&i| i < partial.cloud.len()), "the planner's points are points that were seen");
}

#[test]
fn a_file_becomes_an_observation_one_way_and_a_cloud_file_has_no_partial_view() {
    let dir = tempfile::tempdir().unwrap();
    let mesh = mug();
    let ply = dir.path().join("mug.ply");
    affgrasp_geometry::io::write_ply(
        &ply,
        &affgrasp_geometry::io::PlyData { points: mesh.vertices().to_vec(), faces: Some(mesh.faces().to_vec()), ..Default::default() },
    )
    .unwrap();
    let seen = Observation::from_file(&ply, View::full(1), 0.004).unwrap();
    assert_eq!(seen.collision_source, CollisionSource::Mesh);
    assert_eq!(seen.cloud.len(), affgrasp_geometry::DENSE_SURFACE_POINTS);
    let xyz = dir.path().join("mug.xyz");
    let text: String = seen.cloud.points().iter().map(|p| format!("{} {} {}\n", p.x, p.y, p.z)).collect();
    std::fs::write(&xyz, text).unwrap();
    let cloud = Observation::from_file(&xyz, View::full(1), 0.004).unwrap();
    assert_eq!(cloud.collision_source, CollisionSource::VoxelShell);
    let e = Observation::from_file(&xyz, View::Partial { view_seed: 0 }, 0.004).unwrap_err();
    assert!(matches!(e, PipelineError::PartialViewOfCloud { .. }) && e.to_string().contains("mug.xyz"), "{e}");
}

#[test]
fn the_grasp_report_is_the_run_and_repeats_byte_for_byte_but_for_timings() {
    let p = pipeline();
    let dir = tempfile::tempdir().unwrap();
    let ply = dir.path().join("mug.ply");
    let mesh = mug();
    affgrasp_geometry::io::write_ply(
        &ply,
        &affgrasp_geometry::io::PlyData { points: mesh.vertices().to_vec(), faces: Some(mesh.faces().to_vec()), ..Default::default() },
    )
    .unwrap();
    let request = GraspRequest { input: Some(&ply), task: Task::Pour, view: View::full(4), seed: 4, log: None, placement: None };
    let (run, mut report) = p.grasp_file(&request).unwrap();
    assert_eq!(report.version, GRASP_REPORT_VERSION);
    assert_eq!((report.found, report.class), (run.grasp().is_some(), run.classification.class));
    assert_eq!(report.epsilon, run.grasp().map(|g| g.epsilon));
    assert_eq!(report.grasp.as_ref().map(|g| g.joint_names), run.grasp().map(|_| affgrasp_robot::HandJoints::NAMES));
    assert_eq!(report.held(), run.settle.as_ref().is_some_and(|s| s.success));
    let (_, mut again) = p.grasp_file(&request).unwrap();
    // The wall-clock parts: the stage timings and the arm's planning time.
    report.timings_s = ReportTimings::default();
    again.timings_s = ReportTimings::default();
    report.arm.planning_s = None;
    again.arm.planning_s = None;
    assert_eq!(report.to_json(), again.to_json());
    let doc: serde_json::Value = serde_json::from_str(&report.to_json()).unwrap();
    assert_eq!(doc["task"], "pour");
    assert_eq!(doc["input"], ply.to_str().unwrap());
}

#[test]
fn bad_clouds_are_errors_naming_the_problem() {
    let p = pipeline();
    let e = PointCloud::new(vec![]).map_err(PipelineError::from).and_then(|c| Observation::of_cloud(c, 0.004)).unwrap_err();
    assert!(e.to_string().contains("empty"), "{e}");
    let nan = vec![Point::new(0.0, 0.0, 0.0), Point::new(f64::NAN, 0.0, 0.0), Point::new(0.0, 0.1, 0.0), Point::new(0.0, 0.0, 0.1)];
    let e = PointCloud::new(nan).map_err(PipelineError::from).and_then(|c| p.detect(&c).map(|_| ())).unwrap_err();
    assert!(e.to_string().to_lowercase().contains("finite") || e.to_string().contains("NaN"), "{e}");
    let e = TaskThresholds::new([0.5, 0.2, 0.5, 1.5, 0.8]).unwrap_err().to_string();
    assert_eq!(e, "invalid affordance threshold: pour: must lie in [0, 1), got 1.5");
}

#[test]
fn estimated_normals_of_a_sphere_point_outwards() {
    let points: Vec<Point> = (0..2000)
        .map(|i| {
            let z = 1.0 - 2.0 * (i as f64 + 0.5) / 2000.0;
            let phi = i as f64 * 2.399_963;
            let r = (1.0 - z * z).sqrt();
            Point::new(0.05 * r * phi.cos(), 0.05 * r * phi.sin(), 0.05 * z)
        })
        .collect();
    let normals = estimate_normals(&points, None).unwrap();
    for (p, n) in points.iter().zip(&normals) {
        assert!(n.dot(&p.coords.normalize()) > 0.98, "{p:?} {n:?}");
    }
}

#[test]
fn the_voxel_shell_of_a_solid_block_is_closed() {
    let mut points = Vec::new();
    for x in 0..10 {
        for y in 0..6 {
            for z in 0..4 {
                points.push(Point::new(x as f64 * 0.004 + 0.002, y as f64 * 0.004 + 0.002, z as f64 * 0.004 + 0.002));
            }
        }
    }
    let shell = voxel_shell(&points, 0.004).unwrap();
    assert!(shell.is_closed());
    assert_eq!(shell.faces().len(), 2 * 2 * (10 * 6 + 10 * 4 + 6 * 4), "two triangles per boundary square");
    assert!((shell.signed_volume() - 0.04 * 0.024 * 0.016).abs() < 1e-9, "outward and the block's volume");
}

#[test]
fn an_avoided_part_never_leaves_the_hand_nothing_to_hold() {
    let p = pipeline();
    let pan = affgrasp_synth::generate(ObjectClass::Pan, 5).unwrap().mesh;
    let obs = Observation::of_mesh(&pan, View::full(2), p.config().shell_voxel).unwrap();
    let run = p.plan(&obs, Task::Support, 0).unwrap();
    assert_eq!(run.classification.class, ObjectClass::Pan);
    let allowed = run.allowed.iter().filter(|&&a| a).count();
    assert!(run.epsilon >= p.config().affordance_thresholds.get(Task::Support));
    assert!(
        allowed as f64 >= p.config().min_allowed_fraction * run.planner_points.len() as f64 || run.epsilon >= 0.95,
        "{allowed} allowed at ε = {}",
        run.epsilon
    );
    assert!(run.allowed.iter().zip(&run.affords).all(|(a, f)| a != f), "ψ = −1: O_t is exactly the points that do not afford support");
}

/// The premise of `min_avoided_fraction`: on every generated training object of a class with a
/// part to avoid, that part covers more of the surface than the fraction below which the
/// threshold is lowered.
#[test]
fn every_avoided_part_is_larger_than_min_avoided_fraction() {
    use affgrasp_constraints::{psi, Preference};
    use affgrasp_dataset::{split_of, Split};
    let fraction = PipelineConfig::default().min_avoided_fraction;
    for class in ObjectClass::ALL {
        for task in Task::ALL.into_iter().filter(|&t| psi(t, class) == Ok(Preference::Avoid)) {
            let seeds = (0..60).filter(|&s| split_of(class, s) == Split::Train);
            for seed in seeds {
                let object = affgrasp_synth::generate(class, seed).unwrap();
                let areas: Vec<f64> = (0..object.mesh.faces().len()).map(|f| object.mesh.face_area(f)).collect();
                let on_part: f64 =
                    object.face_affordances().iter().zip(&areas).filter(|(l, _)| l.task() == Some(task)).map(|(_, a)| a).sum();
                let part = on_part / areas.iter().sum::<f64>();
                assert!(part > fraction, "{class} {seed}: its {task} part covers {part:.3} of the surface");
            }
        }
    }
}

#[test]
fn objects_far_outside_a_hands_scale_are_refused_naming_their_size() {
    let p = pipeline();
    let mug = mug();
    for (scale, size) in [(100.0, "m across"), (0.01, "m across")] {
        let scaled =
            affgrasp_geometry::TriMesh::new(mug.vertices().iter().map(|v| Point::from(v.coords * scale)).collect(), mug.faces().to_vec())
                .unwrap();
        let obs = Observation::of_mesh(&scaled, View::full(1), p.config().shell_voxel * scale).unwrap();
        for err in [p.plan(&obs, Task::Pour, 1).unwrap_err(), p.grasp(&obs, Task::Pour, 1).unwrap_err()] {
            let PipelineError::ObjectSize { extent_m, .. } = err else { panic!("×{scale}: {err}") };
            let text = err.to_string();
            assert!(text.contains(size) && text.contains(&format!("{extent_m:.4}")) && text.contains("units"), "{text}");
            assert!(!OBJECT_SIZE_RANGE_M.contains(&extent_m));
        }
    }
}

#[test]
fn the_class_probabilities_are_tempered_by_the_calibration_and_below_the_threshold_the_run_is_uncertain() {
    let p = pipeline();
    let obs = Observation::of_mesh(&mug(), View::full(1), p.config().shell_voxel).unwrap();
    let raw =
        p.with_config(PipelineConfig { class_calibration: affgrasp_detect::ClassCalibration::IDENTITY, ..p.config().clone() }).unwrap();
    let soft = affgrasp_detect::ClassCalibration::new(3.0).unwrap();
    let tempered = p.with_config(PipelineConfig { class_calibration: soft, ..p.config().clone() }).unwrap();
    let (r, t) = (raw.classify(&obs.cloud).unwrap(), tempered.classify(&obs.cloud).unwrap());
    assert_eq!((r.class, r.orientation), (t.class, t.orientation), "calibration never changes the reading");
    assert_eq!(t.class_probabilities, soft.apply(&r.class_probabilities));
    assert!(t.class_probabilities[t.class.index()] < r.class_probabilities[r.class.index()], "T > 1 softens");

    // A mug does not afford cutting: the run ends before the planner, with the class read.
    let with_threshold = |below: f32| {
        let q = p.with_config(PipelineConfig { uncertain_class_below: below, ..p.config().clone() }).unwrap();
        q.plan(&obs, Task::Cut, 0).unwrap()
    };
    let (sure, unsure) = (with_threshold(0.0), with_threshold(1.0));
    assert!(!sure.class_uncertain && unsure.class_uncertain);
    let request = GraspRequest { input: None, task: Task::Cut, view: View::full(1), seed: 0, log: None, placement: None };
    let report = GraspReport::new(&request, &unsure, 0.0, 0.0, 0.0);
    assert!(report.class_uncertain);
    assert_ne!(report.runner_up_class, report.class);
    assert!(report.runner_up_probability <= report.class_probability);
    let [read, opposite] = report.orientation_candidates.as_slice() else { panic!("a mug has an orientation: {report:?}") };
    assert_eq!(read.bin, report.orientation_bin);
    assert!((read.probability + opposite.probability - 1.0).abs() < 1e-4 && read.probability >= 0.5, "{read:?} {opposite:?}");
    assert!(PipelineConfig { uncertain_class_below: 1.5, ..PipelineConfig::default() }.validate().is_err());
}

#[test]
fn the_shipped_class_calibration_loads_and_a_bad_one_is_refused_naming_the_file() {
    let dir = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../../assets/weights");
    let shipped = ClassCalibrationFile::read(&dir.join(CLASS_CALIBRATION_FILE)).unwrap();
    assert_eq!(pipeline().config().class_calibration, shipped.calibration().unwrap());
    let e = ClassCalibrationFile::from_json(r#"{"temperature": -1, "chosen_by": "", "command": ""}"#, "t.json".as_ref()).unwrap_err();
    assert!(e.to_string().contains("t.json") && e.to_string().contains("temperature"), "{e}");
}
