//! A run killed mid-way (SIGKILL: no clean-up runs) leaves whole files or none, and `dataset`
//! and `batch` resume where they stopped.

use std::collections::BTreeMap;
use std::path::Path;
use std::process::{Command, Stdio};
use std::time::{Duration, Instant};

fn affgrasp() -> Command {
    Command::new(env!("CARGO_BIN_EXE_affgrasp"))
}

/// The folder's files by name (stray temporary files of a killed run left out).
fn finished_files(dir: &Path) -> BTreeMap<String, Vec<u8>> {
    std::fs::read_dir(dir)
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| !p.file_name().unwrap().to_string_lossy().contains(".partial-"))
        .map(|p| (p.file_name().unwrap().to_string_lossy().into_owned(), std::fs::read(&p).unwrap()))
        .collect()
}

fn dataset_args(out: &Path) -> Vec<String> {
    ["dataset", "--objects-per-class", "4", "--shard-size", "4", "--augmented-crops", "0", "--surface-points", "3000", "--json", "--out"]
        .iter()
        .map(|s| s.to_string())
        .chain([out.display().to_string()])
        .collect()
}

#[test]
fn a_dataset_run_killed_after_its_first_shard_leaves_whole_files_and_the_rerun_resumes_to_the_same_bytes() {
    let tmp = tempfile::tempdir().unwrap();
    let whole = tmp.path().join("whole");
    let done = affgrasp().args(dataset_args(&whole)).output().unwrap();
    assert!(done.status.success(), "{}", String::from_utf8_lossy(&done.stderr));

    let killed = tmp.path().join("killed");
    let mut child = affgrasp().args(dataset_args(&killed)).stdout(Stdio::null()).stderr(Stdio::null()).spawn().unwrap();
    let start = Instant::now();
    let first_record = killed.join("train-full-00000.done.json");
    while !first_record.exists() {
        assert!(start.elapsed() < Duration::from_secs(120), "no shard finished in 2 minutes");
        std::thread::sleep(Duration::from_millis(5));
    }
    child.kill().unwrap();
    child.wait().unwrap();
    let left = finished_files(&killed);
    assert!(!left.contains_key("index.json"), "killed before the end (the index comes last)");
    let expected = finished_files(&whole);
    for (name, bytes) in &left {
        assert_eq!(Some(bytes), expected.get(name), "{name} is whole: the same bytes as in the uninterrupted run");
    }

    let rerun = affgrasp().args(dataset_args(&killed)).output().unwrap();
    assert!(rerun.status.success(), "{}", String::from_utf8_lossy(&rerun.stderr));
    let summary: serde_json::Value = serde_json::from_slice(&rerun.stdout).unwrap();
    assert!(summary["kept_shards"].as_u64().unwrap() >= 1, "{summary}");
    assert_eq!(finished_files(&killed), expected, "the resumed folder is the uninterrupted one");
    assert_eq!(std::fs::read_dir(&killed).unwrap().count(), expected.len(), "no temporary file is left");
}

/// The name of the first temporary file of a write in progress in `dir`, if any.
fn partial_file(dir: &Path) -> Option<String> {
    std::fs::read_dir(dir)
        .ok()?
        .filter_map(|e| e.ok())
        .map(|e| e.file_name().to_string_lossy().into_owned())
        .find(|n| n.contains(".partial-"))
}

#[test]
fn a_grasp_killed_at_any_moment_leaves_its_earlier_log_or_a_whole_new_one() {
    let tmp = tempfile::tempdir().unwrap();
    let log = tmp.path().join("mug.mcap");
    let args = ["grasp", "../../assets/examples/mug.ply", "--task", "pour", "--seed", "0", "--json", "--log", log.to_str().unwrap()];
    let first = affgrasp().args(args).output().unwrap();
    assert!(first.status.success(), "{}", String::from_utf8_lossy(&first.stderr));
    let earlier = std::fs::read(&log).unwrap();
    let remove_strays = || {
        while let Some(name) = partial_file(tmp.path()) {
            std::fs::remove_file(tmp.path().join(name)).unwrap();
        }
    };
    let start = Instant::now();
    let full_run = {
        let o = affgrasp().args(args).output().unwrap();
        assert!(o.status.success());
        start.elapsed()
    };
    // Killed half-way, before the log is started: the earlier log is untouched.
    let mut child = affgrasp().args(args).stdout(Stdio::null()).stderr(Stdio::null()).spawn().unwrap();
    std::thread::sleep(full_run / 2);
    child.kill().unwrap();
    child.wait().unwrap();
    assert_eq!(std::fs::read(&log).unwrap(), earlier, "killed half-way: the log is the earlier one");
    remove_strays();

    // Killed while the log is being written (its temporary file is there): the earlier log, or
    // — when the kill came after the rename — the new one, which has the same bytes (same seed).
    // A run is caught mid-write when its temporary file outlives it.
    let mut caught = 0;
    for _ in 0..8 {
        let mut child = affgrasp().args(args).stdout(Stdio::null()).stderr(Stdio::null()).spawn().unwrap();
        let start = Instant::now();
        while partial_file(tmp.path()).is_none() && start.elapsed() < 3 * full_run {
            std::thread::sleep(Duration::from_micros(200));
        }
        let _ = child.kill(); // it may have ended by itself
        child.wait().unwrap();
        assert_eq!(std::fs::read(&log).unwrap(), earlier, "killed while writing the log: the log is whole, the earlier one");
        if partial_file(tmp.path()).is_some() {
            caught += 1;
            remove_strays();
        }
        if caught == 2 {
            break;
        }
    }
    assert!(caught >= 1, "no run was killed while it wrote the log (8 tries)");
    assert!(partial_file(tmp.path()).is_none() && std::fs::read_dir(tmp.path()).unwrap().count() == 1, "only mug.mcap is left");
}

fn batch_args(out: &Path) -> Vec<String> {
    let objects = ["../../assets/examples/knife.ply", "../../assets/examples/can.ply"];
    ["batch"]
        .into_iter()
        .chain(objects)
        .chain(["--tasks", "cut,pour", "--seeds", "0", "--json", "--out"])
        .map(String::from)
        .chain([out.display().to_string()])
        .collect()
}

/// `rows.jsonl`'s rows without their wall-clock timings and digests (which cover the timings).
fn untimed_rows(out: &Path) -> Vec<serde_json::Value> {
    let text = std::fs::read_to_string(out.join("rows.jsonl")).unwrap();
    text.lines()
        .map(|line| {
            let mut row: serde_json::Map<String, serde_json::Value> = serde_json::from_str(line).unwrap();
            row.retain(|k, _| k != "digest" && (!k.ends_with("_s") || k == "motion_duration_s"));
            serde_json::Value::Object(row)
        })
        .collect()
}

#[test]
fn a_batch_killed_after_its_first_row_resumes_to_the_rows_of_the_uninterrupted_run() {
    let tmp = tempfile::tempdir().unwrap();
    let whole = tmp.path().join("whole");
    let done = affgrasp().args(batch_args(&whole)).output().unwrap();
    assert!(done.status.success(), "{}", String::from_utf8_lossy(&done.stderr));

    let killed = tmp.path().join("killed");
    let mut child = affgrasp().args(batch_args(&killed)).stdout(Stdio::null()).stderr(Stdio::null()).spawn().unwrap();
    let start = Instant::now();
    let journal = killed.join("rows.jsonl");
    while std::fs::read(&journal).map_or(0, |b| b.iter().filter(|&&c| c == b'\n').count()) < 1 {
        assert!(start.elapsed() < Duration::from_secs(120), "no row finished in 2 minutes");
        std::thread::sleep(Duration::from_millis(5));
    }
    child.kill().unwrap();
    child.wait().unwrap();
    assert!(!killed.join("rows.parquet").exists(), "killed before the end (the Parquet file comes last)");

    let rerun = affgrasp().args(batch_args(&killed)).output().unwrap();
    assert!(rerun.status.success(), "{}", String::from_utf8_lossy(&rerun.stderr));
    let report: serde_json::Value = serde_json::from_slice(&rerun.stdout).unwrap();
    let resumed = report["resumed"].as_u64().unwrap();
    assert!(resumed >= 1 && report["rows"] == 4 && report["computed"].as_u64() == Some(4 - resumed), "{report}");
    assert_eq!(untimed_rows(&killed), untimed_rows(&whole), "every row once, as in the uninterrupted run");
    assert!(killed.join("rows.parquet").exists() && partial_file(&killed).is_none());
}
