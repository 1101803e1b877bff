//! The `affgrasp` binary end to end: outputs, JSON, one-line errors and exit codes.

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

fn affgrasp(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_affgrasp")).args(args).output().expect("the binary runs")
}

fn stderr(o: &Output) -> String {
    String::from_utf8_lossy(&o.stderr).into_owned()
}

#[test]
fn synth_writes_a_labelled_ply_that_voxelizes() {
    let dir = tempfile::tempdir().unwrap();
    let ply = dir.path().join("knife.ply");
    let out = affgrasp(&["synth", "--class", "knife", "--seed", "3", "--out", ply.to_str().unwrap(), "--json"]);
    assert!(out.status.success(), "{}", stderr(&out));
    let summary: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    assert_eq!(summary["class"], "knife");
    let data = affgrasp::geometry::io::read_ply(&ply).unwrap();
    let labels = data.labels.unwrap();
    assert!(labels.contains(&1) && labels.contains(&3), "knife has cut (blade) and pound (handle) vertices");

    let grid = dir.path().join("knife.npy");
    let out = affgrasp(&["voxelize", ply.to_str().unwrap(), "--out", grid.to_str().unwrap(), "--json"]);
    assert!(out.status.success(), "{}", stderr(&out));
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    assert_eq!(v["windows"], 240);
    let array = affgrasp::geometry::io::read_npy(&grid).unwrap();
    assert_eq!(array.shape, vec![50, 50, 50]);

    let partial = dir.path().join("knife-partial.npy");
    let out = affgrasp(&["voxelize", ply.to_str().unwrap(), "--partial", "--view-seed", "2", "--out", partial.to_str().unwrap()]);
    assert!(out.status.success(), "{}", stderr(&out));
}

#[test]
fn obj_output_has_no_labels_but_loads() {
    let dir = tempfile::tempdir().unwrap();
    let obj = dir.path().join("mug.obj");
    let out = affgrasp(&["synth", "--class", "mug", "--out", obj.to_str().unwrap()]);
    assert!(out.status.success(), "{}", stderr(&out));
    assert!(affgrasp::geometry::io::load_mesh(&obj).unwrap().is_closed());
}

#[test]
fn errors_are_one_line_with_exit_code_one() {
    let dir = tempfile::tempdir().unwrap();
    let out = affgrasp(&["synth", "--class", "teapot", "--out", dir.path().join("t.ply").to_str().unwrap()]);
    assert_eq!(out.status.code(), Some(1));
    let msg = stderr(&out);
    assert_eq!(msg.trim().lines().count(), 1, "{msg}");
    assert!(msg.starts_with("error: unknown object class `teapot`"), "{msg}");

    let out = affgrasp(&["voxelize", "/no/such/file.obj", "--out", dir.path().join("x.npy").to_str().unwrap()]);
    assert_eq!(out.status.code(), Some(1));
    assert!(stderr(&out).contains("/no/such/file.obj"));

    let nan = dir.path().join("nan.xyz");
    std::fs::write(&nan, "0 0 0\n1 nan 0\n").unwrap();
    let out = affgrasp(&["voxelize", nan.to_str().unwrap(), "--out", dir.path().join("y.npy").to_str().unwrap()]);
    assert_eq!(out.status.code(), Some(1));
    assert!(stderr(&out).contains("non-finite"), "{}", stderr(&out));
}

#[test]
fn usage_errors_exit_with_two() {
    let dir = tempfile::tempdir().unwrap();
    let cloud = dir.path().join("cloud.xyz");
    std::fs::write(&cloud, "0 0 0\n0.1 0.1 0.1\n").unwrap();
    let out = affgrasp(&["voxelize", cloud.to_str().unwrap(), "--partial", "--out", dir.path().join("z.npy").to_str().unwrap()]);
    assert_eq!(out.status.code(), Some(2), "{}", stderr(&out));
    assert_eq!(affgrasp(&["frobnicate"]).status.code(), Some(2));
    let out = affgrasp(&["synth", "--class", "mug", "--out", dir.path().join("mug.stl").to_str().unwrap()]);
    assert_eq!(out.status.code(), Some(2));
}

#[test]
fn demo_runs_on_the_bundled_examples() {
    let dir = tempfile::tempdir().unwrap();
    let out_dir = dir.path().join("demo");
    let out = affgrasp(&["demo", "--out", out_dir.to_str().unwrap(), "--json"]);
    assert!(out.status.success(), "{}", stderr(&out));
    let doc: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    let results = doc["results"].as_array().unwrap();
    assert_eq!(results.len(), 10, "one grasp per bundled example");
    for r in results {
        for key in GRASP_KEYS {
            assert!(r.get(key).is_some(), "missing {key}: {r}");
        }
        assert!(std::fs::metadata(r["log"].as_str().unwrap()).unwrap().len() > 1000, "a log per object");
    }
    assert_eq!(doc["grasped"].as_u64().unwrap() as usize, results.iter().filter(|r| r["found"] == true).count());
}

/// A weights folder in `parent` laid out like assets/weights, made of the CNN engine's test
/// fixtures (random weights: the numbers mean nothing, the plumbing is what is tested).
fn fixture_weights(parent: &Path) -> PathBuf {
    let fixtures = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../affgrasp-cnn/tests/fixtures");
    let dir = parent.join("weights");
    std::fs::create_dir_all(&dir).unwrap();
    for (card, name) in [("reduced_aff_floor", "aff_cnn"), ("reduced_co_ceil", "co_cnn")] {
        std::fs::copy(fixtures.join(format!("{card}.json")), dir.join(format!("{name}.json"))).unwrap();
        std::fs::copy(fixtures.join(format!("{card}.safetensors")), dir.join(format!("{card}.safetensors"))).unwrap();
    }
    // The reduced networks are not calibrated: T = 1.
    std::fs::write(dir.join("class_calibration.json"), r#"{"temperature": 1.0, "chosen_by": "none (test fixture)", "command": "none"}"#)
        .unwrap();
    dir
}

#[test]
fn detect_writes_per_point_scores_and_classify_reports_a_class() {
    let dir = tempfile::tempdir().unwrap();
    let weights = fixture_weights(dir.path());
    let mesh = dir.path().join("spoon.ply");
    assert!(affgrasp(&["synth", "--class", "spoon", "--out", mesh.to_str().unwrap()]).status.success());
    let scores = dir.path().join("scores.npy");
    let out =
        affgrasp(&["detect", mesh.to_str().unwrap(), "--out", scores.to_str().unwrap(), "--weights", weights.to_str().unwrap(), "--json"]);
    assert!(out.status.success(), "{}", stderr(&out));
    let array = affgrasp::geometry::io::read_npy(&scores).unwrap();
    assert_eq!(array.shape, vec![affgrasp::geometry::DENSE_SURFACE_POINTS, 5]);
    let detected: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    assert!(detected["class"].is_string() && detected["class_probability"].as_f64().unwrap() > 0.0, "{detected}");
    let ply = dir.path().join("scores.ply");
    let out =
        affgrasp(&["detect", mesh.to_str().unwrap(), "--partial", "--out", ply.to_str().unwrap(), "--weights", weights.to_str().unwrap()]);
    assert!(out.status.success(), "{}", stderr(&out));

    let out = affgrasp(&["classify", mesh.to_str().unwrap(), "--weights", weights.to_str().unwrap(), "--json"]);
    assert!(out.status.success(), "{}", stderr(&out));
    let doc: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    assert!(doc["class"].is_string() && doc["class_probability"].as_f64().unwrap() > 0.0);
    assert_eq!(doc["class"], detected["class"], "detect scores with the class classify reads");
    let (p, runner_up) = (doc["class_probability"].as_f64().unwrap(), doc["runner_up_probability"].as_f64().unwrap());
    assert!(runner_up <= p && doc["runner_up_class"] != doc["class"], "{doc}");
    assert_eq!(doc["class_uncertain"], p < 0.8, "{doc}");
    let candidates = doc["orientation_candidates"].as_array().unwrap();
    assert_eq!(candidates.len(), 2, "a spoon has an orientation: {doc}");
    assert_eq!(candidates[0]["bin"], doc["orientation_bin"]);

    std::fs::remove_file(weights.join("class_calibration.json")).unwrap();
    let out = affgrasp(&["classify", mesh.to_str().unwrap(), "--weights", weights.to_str().unwrap()]);
    assert_eq!(out.status.code(), Some(1));
    assert!(stderr(&out).contains("class_calibration.json"), "{}", stderr(&out));

    let out = affgrasp(&["classify", mesh.to_str().unwrap(), "--weights", "/nowhere"]);
    assert_eq!(out.status.code(), Some(1));
    assert!(stderr(&out).contains("/nowhere/co_cnn.json"), "{}", stderr(&out));
}

#[test]
fn bench_planner_reports_success_rate_and_times() {
    // The planner's budget is work, so the rate depends on the seed, not on how busy the machine is.
    let out = affgrasp(&["bench-planner", "--instances", "1", "--rotations", "1", "--no-ablations", "--json"]);
    assert!(out.status.success(), "{}", stderr(&out));
    let r: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    assert_eq!(r["runs"], 13, "one run per defined (class, task) pair");
    for key in ["success_rate", "median_s", "p95_s"] {
        assert!(r[key].as_f64().is_some(), "{key} missing");
    }
    // The planner alone, the arm checked only at the end (the design the 0.8 was set for) ...
    assert!(r["arm_at_end"]["success_rate"].as_f64().unwrap() >= 0.8, "{}", r["arm_at_end"]);
    // ... and with the arm in the search, every grasp found is one the arm reaches.
    assert!(r["success_rate"].as_f64().is_some());
    assert_eq!(r["arm_reachable_rate"].as_f64(), Some(1.0), "{}", r["arm_reachable_rate"]);

    let out = affgrasp(&["bench-planner", "--instances", "0"]);
    assert_eq!(out.status.code(), Some(1));
    assert!(stderr(&out).contains("need at least one instance"), "{}", stderr(&out));
}

/// `grasp --json` of `args` at `threads` rayon threads, with its timings (the one part that
/// depends on the machine: `timings_s` and the arm's `planning_s`) taken out.
fn grasp_document_without_timings(args: &[&str], threads: &str) -> String {
    let out = Command::new(env!("CARGO_BIN_EXE_affgrasp")).args(args).env("RAYON_NUM_THREADS", threads).output().expect("the binary runs");
    assert!(out.status.success(), "{}", stderr(&out));
    let mut d: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    d.as_object_mut().unwrap().remove("timings_s");
    d["arm"].as_object_mut().unwrap().remove("planning_s");
    d.to_string()
}

#[test]
fn the_same_seed_gives_the_same_grasp_document_at_one_and_two_threads_and_under_load() {
    // The bundled mug at seed 3: the KR5 reaches it after the nominal D was tilted (the hammer,
    // this test's object before the arm joined the search, has no grasp the arm executes at the
    // default spot at seed 3).
    let args = ["grasp", "../../assets/examples/mug.ply", "--task", "pour", "--seed", "3", "--json"];
    let one = grasp_document_without_timings(&args, "1");
    let two = grasp_document_without_timings(&args, "2");
    assert_eq!(one, two, "1 vs 2 threads");
    let path = &serde_json::from_str::<serde_json::Value>(&one).unwrap()["arm"]["path"];
    assert!(path.as_array().is_some_and(|p| p.len() >= 3), "the same arm path, home to lift: {path}");
    // Two busy threads beside the run: a wall-clock budget would now cut the search short.
    let stop = std::sync::Arc::new(std::sync::atomic::AtomicBool::new(false));
    let busy: Vec<_> = (0..2)
        .map(|_| {
            let stop = stop.clone();
            std::thread::spawn(move || {
                let mut x = 0u64;
                while !stop.load(std::sync::atomic::Ordering::Relaxed) {
                    x = std::hint::black_box(x.wrapping_mul(6364136223846793005).wrapping_add(1));
                }
            })
        })
        .collect();
    let loaded = grasp_document_without_timings(&args, "2");
    stop.store(true, std::sync::atomic::Ordering::Relaxed);
    busy.into_iter().for_each(|t| t.join().unwrap());
    assert_eq!(two, loaded, "idle vs loaded machine");
}

#[test]
fn openings_simulated_side_by_side_give_the_document_of_one_after_another() {
    // The bundled can at seed 2: its first grasp fails with the full and the distal opening and
    // holds with the narrow one, so at two threads the distal opening is simulated beside the
    // full one and the narrow one after them.
    let args = ["grasp", "../../assets/examples/can.ply", "--task", "pour", "--seed", "2", "--json"];
    let one = grasp_document_without_timings(&args, "1");
    let two = grasp_document_without_timings(&args, "2");
    assert_eq!(one, two, "1 vs 2 threads");
    let d: serde_json::Value = serde_json::from_str(&two).unwrap();
    let trials: Vec<(u64, &str, bool)> = d["physics_trials"]
        .as_array()
        .unwrap()
        .iter()
        .map(|t| (t["candidate"].as_u64().unwrap(), t["hand_opening"].as_str().unwrap(), t["held"].as_bool().unwrap()))
        .collect();
    assert_eq!(trials, [(0, "full", false), (0, "distal", false), (0, "narrow", true)], "the scene this test needs");
}

/// The keys the grasp JSON document promises (docs/grasp-json.md).
const GRASP_KEYS: [&str; 13] = [
    "version",
    "load",
    "found",
    "class",
    "orientation_bin",
    "epsilon",
    "contacts_in_allowed_region",
    "approach_error_deg",
    "arm_reachable",
    "approach_tilt_deg",
    "arm",
    "settle",
    "timings_s",
];

#[test]
fn grasp_prints_the_versioned_document_and_writes_a_log() {
    let dir = tempfile::tempdir().unwrap();
    let log = dir.path().join("logs/mug.mcap");
    let out =
        affgrasp(&["grasp", "../../assets/examples/mug.ply", "--task", "pour", "--seed", "0", "--log", log.to_str().unwrap(), "--json"]);
    // Deterministic in the seed: the bundled mug at seed 0 is grasped and reached.
    assert_eq!(out.status.code(), Some(0), "{}", stderr(&out));
    let d: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    for key in GRASP_KEYS {
        assert!(d.get(key).is_some(), "missing {key}: {d}");
    }
    assert_eq!(d["version"], 8);
    assert!(["full", "distal"].contains(&d["arm"]["hand_opening"].as_str().unwrap_or_default()), "the grasp says how the hand opens: {d}");
    assert!(d["class_uncertain"].is_boolean() && d["runner_up_class"] != d["class"], "{d}");
    assert_eq!(d["orientation_candidates"].as_array().map(Vec::len), Some(2), "a mug has an orientation: {d}");
    assert_eq!(d["found"], true);
    let trials = d["physics_trials"].as_array().unwrap();
    assert_eq!(trials.last().unwrap()["held"], true, "simulation in the loop returns a grasp that held: {trials:?}");
    let drive_load = d["grasp"]["drive_load"].as_f64().unwrap();
    assert!(drive_load > 0.0 && drive_load <= 1.0, "the hold check passed: {drive_load}");
    assert!(d["load"]["mass_kg"].as_f64().is_some_and(|m| m > 0.0), "{}", d["load"]);
    assert_eq!(d["arm"]["reachable"], true);
    assert!(d["arm"]["ik_branch"].as_str().is_some_and(|b| b.contains("elbow")), "{}", d["arm"]);
    let path = d["arm"]["path"].as_array().unwrap();
    assert_eq!(path.last().unwrap()["phase"], "lift");
    assert!(path.windows(2).all(|w| w[0]["t"].as_f64() < w[1]["t"].as_f64()), "time runs forward");
    assert!(d["arm"]["duration_s"].as_f64().unwrap() > 0.0);
    assert!(d["settle"]["lift"]["raised_m"].as_f64().is_some());
    assert!(d["epsilon"].as_f64().unwrap() > 0.0);
    assert!(d["settle"]["drift_m"].as_f64().is_some());
    assert_eq!(d["grasp"]["contacts"].as_array().unwrap().len(), 3);
    assert_eq!(d["grasp"]["joint_names"][0], "swivel");
    for stage in ["detect", "classify", "plan", "settle", "total"] {
        assert!(d["timings_s"][stage].as_f64().is_some(), "timing of {stage}");
    }
    let bytes = std::fs::read(&log).unwrap();
    assert!(bytes.starts_with(b"\x89MCAP0\r\n"), "an MCAP file");
}

#[test]
fn grasp_rejects_bad_arguments_with_clear_messages() {
    let dir = tempfile::tempdir().unwrap();
    let out = affgrasp(&["grasp", "../../assets/examples/mug.ply", "--task", "stab"]);
    assert_eq!(out.status.code(), Some(2), "clap rejects an unknown task: {}", stderr(&out));
    assert!(stderr(&out).contains("stab"));

    let cloud = dir.path().join("cloud.xyz");
    std::fs::write(&cloud, "0 0 0\n0.1 0 0\n0 0.1 0\n0 0 0.1\n").unwrap();
    let out = affgrasp(&["grasp", cloud.to_str().unwrap(), "--task", "pour", "--partial"]);
    assert_eq!(out.status.code(), Some(2), "{}", stderr(&out));
    assert!(stderr(&out).contains("is a point cloud"), "{}", stderr(&out));

    let nan = dir.path().join("nan.xyz");
    std::fs::write(&nan, "0 0 0\nnan 0 0\n0 0.1 0\n0 0 0.1\n").unwrap();
    let out = affgrasp(&["grasp", nan.to_str().unwrap(), "--task", "pour"]);
    assert_eq!(out.status.code(), Some(1), "{}", stderr(&out));
    assert_eq!(stderr(&out).trim().lines().count(), 1);
}

#[test]
fn an_object_beyond_the_arms_reach_exits_with_three_and_says_so() {
    // On the table, 1.25 m in front of the robot: the KR5 sixx R850 reaches 0.85 m.
    let out = affgrasp(&["grasp", "../../assets/examples/mug.ply", "--task", "pour", "--object-pose", "1.25,0,0"]);
    assert_eq!(out.status.code(), Some(3), "{}", stderr(&out));
    let message = stderr(&out) + &String::from_utf8_lossy(&out.stdout);
    assert!(message.contains("the arm reaches none"), "{message}");
}

#[test]
fn bad_object_poses_are_clear_errors() {
    for (pose, expected) in [("nan,0,0", "finite"), ("2.0,0,0", "beyond the table"), ("0.05,0,0", "keep-out")] {
        let out = affgrasp(&["grasp", "../../assets/examples/mug.ply", "--task", "pour", "--object-pose", pose]);
        assert_eq!(out.status.code(), Some(1), "{pose}");
        assert!(stderr(&out).contains(expected), "{pose}: {}", stderr(&out));
        assert_eq!(stderr(&out).trim().lines().count(), 1, "{pose}: one line");
    }
    let out = affgrasp(&["grasp", "../../assets/examples/mug.ply", "--task", "pour", "--object-pose", "0.5,0"]);
    assert_eq!(out.status.code(), Some(2), "a malformed pose is a usage error");
    assert!(stderr(&out).contains("three numbers"), "{}", stderr(&out));
}

#[test]
fn bad_masses_are_clear_errors() {
    for (flag, value, expected) in [("--mass", "-1", "mass_kg"), ("--mass", "nan", "mass_kg"), ("--density", "0", "density")] {
        let out = affgrasp(&["grasp", "../../assets/examples/mug.ply", "--task", "pour", flag, value]);
        assert_eq!(out.status.code(), Some(1), "{flag} {value}");
        assert!(stderr(&out).contains(expected), "{flag} {value}: {}", stderr(&out));
        assert_eq!(stderr(&out).trim().lines().count(), 1, "{flag} {value}: one line");
    }
    let out = affgrasp(&["grasp", "../../assets/examples/mug.ply", "--task", "pour", "--mass", "0.3", "--density", "900"]);
    assert_eq!(out.status.code(), Some(2), "mass and density at once is a usage error");
}

#[test]
fn regression_a_closed_stdout_ends_the_tool_quietly_instead_of_a_panic() {
    use std::io::Read;
    use std::process::Stdio;
    let dir = tempfile::tempdir().unwrap();
    let mesh = dir.path().join("mug.ply");
    let mut child = Command::new(env!("CARGO_BIN_EXE_affgrasp"))
        .args(["synth", "--class", "mug", "--out", mesh.to_str().unwrap()])
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    drop(child.stdout.take()); // the reader goes away before the tool prints (`| head -c 0`)
    let status = child.wait().unwrap();
    let mut err = String::new();
    child.stderr.take().unwrap().read_to_string(&mut err).unwrap();
    assert!(!err.contains("panicked"), "{err}");
    assert!(status.success(), "{status:?}: {err}");
}

#[test]
fn a_rendered_depth_scene_is_segmented_and_its_object_planned_with_the_table_found() {
    let dir = tempfile::tempdir().unwrap();
    let out_dir = dir.path().join("scene");
    let render = affgrasp(&["render-scene", "../../assets/examples/mug.ply", "--out", out_dir.to_str().unwrap(), "--seed", "1"]);
    assert_eq!(render.status.code(), Some(0), "{}", stderr(&render));
    for file in ["depth.png", "intrinsics.json", "camera_pose.json", "scene.ply"] {
        assert!(out_dir.join(file).exists(), "{file} written");
    }
    let file = |f: &str| out_dir.join(f).to_str().unwrap().to_string();
    let (png, info, pose) = (file("depth.png"), file("intrinsics.json"), file("camera_pose.json"));
    let out = affgrasp(&["grasp", &png, "--intrinsics", &info, "--camera-pose", &pose, "--task", "pour", "--json"]);
    assert!(matches!(out.status.code(), Some(0 | 3)), "{}", stderr(&out));
    let d: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    assert_eq!(d["class"], "mug");
    assert_eq!(d["scene"]["objects"], 1, "{}", d["scene"]);
    assert!(d["scene"]["table_z_m"].as_f64().unwrap().abs() < 0.002, "the workcell's table top is at z = 0: {}", d["scene"]);
    assert_eq!(d["cleaning"]["smoothed"], true, "a depth camera's noise is smoothed: {}", d["cleaning"]);
    // The same scene as a cloud (float32, not rounded to the PNG's millimetres): the same object.
    let cloud = affgrasp(&["grasp", &file("scene.ply"), "--scene", "--camera-pose", &pose, "--task", "pour", "--json"]);
    let c: serde_json::Value = serde_json::from_slice(&cloud.stdout).unwrap();
    assert_eq!((&c["class"], &c["scene"]["objects"]), (&d["class"], &d["scene"]["objects"]));
    let (from_cloud, from_png) = (c["scene"]["object_points"].as_f64().unwrap(), d["scene"]["object_points"].as_f64().unwrap());
    assert!((from_cloud - from_png).abs() <= 0.005 * from_png, "{from_cloud} vs {from_png} object points");
}

#[test]
fn scene_options_that_do_not_belong_together_are_usage_errors() {
    let no_pose = affgrasp(&["grasp", "x.png", "--intrinsics", "i.json", "--task", "pour"]);
    assert_eq!(no_pose.status.code(), Some(2), "{}", stderr(&no_pose));
    let pose_alone = affgrasp(&["grasp", "../../assets/examples/mug.ply", "--camera-pose", "p.json", "--task", "pour"]);
    assert_eq!(pose_alone.status.code(), Some(2), "{}", stderr(&pose_alone));
    let pick_alone = affgrasp(&["grasp", "../../assets/examples/mug.ply", "--pick", "largest", "--task", "pour"]);
    assert_eq!(pick_alone.status.code(), Some(2), "a --pick without a scene is not silently ignored: {}", stderr(&pick_alone));
    assert!(stderr(&pick_alone).contains("--pick"), "{}", stderr(&pick_alone));
    let bad_pick = affgrasp(&["grasp", "s.ply", "--scene", "--pick", "1,2", "--task", "pour"]);
    assert_eq!(bad_pick.status.code(), Some(2), "{}", stderr(&bad_pick));
    let missing = affgrasp(&["grasp", "missing.png", "--intrinsics", "missing.json", "--camera-pose", "p.json", "--task", "pour"]);
    assert_eq!(missing.status.code(), Some(1));
    assert!(stderr(&missing).contains("missing.json"), "{}", stderr(&missing));
}

#[test]
fn a_depth_scene_of_the_can_gives_the_same_grasp_document_at_one_and_two_threads() {
    let dir = tempfile::tempdir().unwrap();
    let out_dir = dir.path().join("can");
    let render = affgrasp(&["render-scene", "../../assets/examples/can.ply", "--out", out_dir.to_str().unwrap()]);
    assert_eq!(render.status.code(), Some(0), "{}", stderr(&render));
    let file = |f: &str| out_dir.join(f).to_str().unwrap().to_string();
    let (png, info, pose) = (file("depth.png"), file("intrinsics.json"), file("camera_pose.json"));
    // The can seen from the robot's side is cleaned, revolved and grasped (exit 0).
    let args = ["grasp", &png, "--intrinsics", &info, "--camera-pose", &pose, "--task", "pour", "--json"];
    let one = grasp_document_without_timings(&args, "1");
    assert_eq!(one, grasp_document_without_timings(&args, "2"), "1 vs 2 threads");
    let d: serde_json::Value = serde_json::from_str(&one).unwrap();
    assert!(d["scene"]["completion"]["axis_xy_m"].is_array(), "{}", d["scene"]);
}
