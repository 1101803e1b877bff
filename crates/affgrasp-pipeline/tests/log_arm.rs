//! The arm in a grasp run's MCAP log, read back with the `mcap` crate: the `world` frame, the
//! workcell, the trajectory sampled at 30 Hz in a stage of its own, and the settling after it.

use affgrasp_core::Task;
use affgrasp_pipeline::{settle_start_ns, GraspRequest, Pipeline, View};
use nalgebra::{Isometry3, Quaternion, Translation3, UnitQuaternion, Vector3};
use serde_json::Value;
use std::path::Path;

const MUG: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/../../assets/examples/mug.ply");

struct Message {
    topic: String,
    t_ns: u64,
    data: Value,
}

fn read_log(path: &Path) -> Vec<Message> {
    let bytes = std::fs::read(path).unwrap();
    mcap::MessageStream::new(&bytes)
        .unwrap()
        .map(|m| {
            let m = m.unwrap();
            Message { topic: m.channel.topic.clone(), t_ns: m.log_time, data: serde_json::from_slice(&m.data).unwrap() }
        })
        .collect()
}

/// `(parent, child)` of every transform of a `/tf` message.
fn frames(m: &Message) -> Vec<(String, String)> {
    m.data["transforms"]
        .as_array()
        .unwrap()
        .iter()
        .map(|t| (t["parent_frame_id"].as_str().unwrap().to_string(), t["child_frame_id"].as_str().unwrap().to_string()))
        .collect()
}

/// The pose of `arm/<link>` in `world` in a `/tf` message.
fn arm_pose(m: &Message, link: &str) -> Isometry3<f64> {
    let t = m.data["transforms"].as_array().unwrap().iter().find(|t| t["child_frame_id"] == format!("arm/{link}").as_str()).unwrap();
    let f = |v: &Value, k: &str| v[k].as_f64().unwrap();
    let (p, q) = (&t["translation"], &t["rotation"]);
    let rotation = UnitQuaternion::from_quaternion(Quaternion::new(f(q, "w"), f(q, "x"), f(q, "y"), f(q, "z")));
    Isometry3::from_parts(Translation3::new(f(p, "x"), f(p, "y"), f(p, "z")), rotation)
}

/// Where a fingertip is in the palm's frame: moves only when the hand opens or closes.
fn fingertip_in_palm(m: &Message) -> Vector3<f64> {
    (arm_pose(m, "sdh_palm").inverse() * arm_pose(m, "sdh_finger_1_distal")).translation.vector
}

fn arm_frame_count(m: &Message) -> usize {
    frames(m).iter().filter(|(p, c)| p == "world" && c.starts_with("arm/")).count()
}

#[test]
fn the_log_has_the_world_the_workcell_and_the_arm_motion_before_the_settling() {
    let pipeline = Pipeline::bundled().unwrap();
    let dir = tempfile::tempdir().unwrap();
    let log_path = dir.path().join("mug.mcap");
    let request =
        GraspRequest { input: Some(Path::new(MUG)), task: Task::Pour, view: View::full(0), seed: 0, log: Some(&log_path), placement: None };
    let (run, report) = pipeline.grasp_file(&request).unwrap();
    let duration = report.arm.duration_s.expect("the mug is grasped and the arm reaches it");
    assert!(run.settle.is_some());
    let messages = read_log(&log_path);

    // 1. `world` → `object` at the start, the arm at home with it.
    let tf: Vec<&Message> = messages.iter().filter(|m| m.topic == "/tf").collect();
    let first = tf.iter().min_by_key(|m| m.t_ns).unwrap();
    assert_eq!(first.t_ns, 0);
    let t = first.data["transforms"].as_array().unwrap().iter().find(|t| t["child_frame_id"] == "object").unwrap();
    assert_eq!(t["parent_frame_id"], "world");
    let p = run.object_pose.translation.vector;
    for (axis, v) in ["x", "y", "z"].iter().zip(p.iter()) {
        assert!((t["translation"][axis].as_f64().unwrap() - v).abs() < 1e-9, "{axis}");
    }
    let links = arm_frame_count(first);
    assert!(links > 10, "every KR5 + SDH link at home: {links}");

    // 2. The table in `world` and the arm's boxes frame-locked to `arm/<link>`.
    let table: Vec<&Message> = messages.iter().filter(|m| m.topic == "/workcell/table").collect();
    assert_eq!(table.len(), 1);
    let entities = table[0].data["entities"].as_array().unwrap();
    let t = entities.iter().find(|e| e["id"] == "table").unwrap();
    assert_eq!(t["frame_id"], "world");
    assert_eq!(t["cubes"].as_array().unwrap().len(), 1);
    let arm: Vec<&Value> = entities.iter().filter(|e| e["frame_id"].as_str().unwrap().starts_with("arm/")).collect();
    assert!(arm.len() > 6 && arm.len() < links, "the links with collision shapes: {}", arm.len());
    assert!(arm.iter().all(|e| e["frame_locked"] == true && !e["cubes"].as_array().unwrap().is_empty()));

    // 3. The motion: every link at 30 Hz over the trajectory's duration, then the settling.
    let motion: Vec<&Message> = tf.iter().copied().filter(|m| m.t_ns > 0 && arm_frame_count(m) > 0).collect();
    assert!(motion.iter().all(|m| arm_frame_count(m) == links && frames(m).len() == links));
    let (start, end) = (motion.first().unwrap().t_ns, motion.last().unwrap().t_ns);
    let span_s = (end - start) as f64 * 1e-9;
    assert!((span_s - duration).abs() <= 1.0 / 30.0, "span {span_s} s vs duration {duration} s");
    assert!(motion.windows(2).all(|w| w[1].t_ns > w[0].t_ns && w[1].t_ns - w[0].t_ns <= 1_000_000_000 / 30 + 1));
    assert_eq!(motion.len(), (duration * 30.0).ceil() as usize + 1);
    // Open on the way in, closed from the grasp waypoint (the last `Approach` one) on.
    let (arm_motion, grasp) = (run.arm_motion().unwrap(), run.grasp().unwrap());
    let k = arm_motion.phases.iter().rposition(|p| *p == affgrasp_motion::PathPhase::Approach).unwrap();
    let t_grasp = arm_motion.trajectory.points()[k].t;
    let (opened, closed): (Vec<&Message>, Vec<&Message>) =
        motion.iter().copied().partition(|m| ((m.t_ns - start) as f64 * 1e-9) < t_grasp - 1e-6);
    assert!(!opened.is_empty() && !closed.is_empty());
    let (open_tip, closed_tip) = (fingertip_in_palm(opened[0]), fingertip_in_palm(closed[0]));
    assert!(opened.iter().all(|m| (fingertip_in_palm(m) - open_tip).norm() < 1e-6));
    assert!(closed.iter().all(|m| (fingertip_in_palm(m) - closed_tip).norm() < 1e-6));
    assert!((open_tip - closed_tip).norm() > 0.01, "the hand closes: {open_tip} → {closed_tip}");
    let planned = pipeline.robot().sdh.link_poses(&grasp.palm_pose, &grasp.joints).unwrap();
    let names: Vec<&str> = pipeline.robot().sdh.model().links().iter().map(|l| l.name.as_str()).collect();
    let at = |name: &str| planned[names.iter().position(|n| *n == name).unwrap()];
    let planned_tip = (at("sdh_palm").inverse() * at("sdh_finger_1_distal")).translation.vector;
    assert!((planned_tip - closed_tip).norm() < 1e-6, "closed on the planned joints");

    let path: Vec<&Message> = messages.iter().filter(|m| m.topic == "/arm/path").collect();
    assert_eq!(path.len(), 1);
    assert_eq!(path[0].t_ns, start);
    let line = &path[0].data["entities"][0];
    assert_eq!(line["frame_id"], "world");
    assert_eq!(line["lines"][0]["points"].as_array().unwrap().len(), motion.len());

    let before = ["/object/points", "/detect/classification", "/planner/progress", "/hand/links", "/grasp/contacts"];
    assert!(messages.iter().filter(|m| before.contains(&m.topic.as_str())).all(|m| m.t_ns < start));
    let settling: Vec<&Message> = messages.iter().filter(|m| m.topic.starts_with("/sim/")).collect();
    assert!(!settling.is_empty());
    assert!(settling.iter().all(|m| m.t_ns > end && m.t_ns >= settle_start_ns(&run)));
    assert_eq!(settling.iter().map(|m| m.t_ns).min(), Some(settle_start_ns(&run)));
}
