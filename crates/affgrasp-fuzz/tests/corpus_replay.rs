//! Every committed fuzz input, replayed through its target without a fuzzer: the minimised
//! corpora (`fuzz/corpus/<target>/`) and the inputs that once crashed (`fuzz/regressions/<target>/`).

use affgrasp_fuzz::{run, TARGETS};
use std::path::{Path, PathBuf};

fn fuzz_dir() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../../fuzz")
}

fn files_in(dir: &Path) -> Vec<PathBuf> {
    let Ok(entries) = std::fs::read_dir(dir) else { return Vec::new() };
    let mut files: Vec<PathBuf> = entries.map(|e| e.expect("a readable folder").path()).filter(|p| p.is_file()).collect();
    files.sort();
    files
}

/// Runs each file through `target`; returns the files whose run panicked.
fn replay(target: &str, files: &[PathBuf]) -> Vec<String> {
    files
        .iter()
        .filter_map(|file| {
            let data = std::fs::read(file).expect("a readable corpus file");
            let outcome = std::panic::catch_unwind(|| run(target, &data).expect("a known target"));
            outcome.is_err().then(|| file.display().to_string())
        })
        .collect()
}

/// The problems of `target`'s committed inputs: a missing or empty corpus, or the files whose
/// replay panicked.
fn replay_target(target: &str) -> Vec<String> {
    let corpus = files_in(&fuzz_dir().join("corpus").join(target));
    if corpus.is_empty() {
        return vec![format!("fuzz/corpus/{target}/ is empty or missing")];
    }
    let mut failures = replay(target, &corpus);
    failures.extend(replay(target, &files_in(&fuzz_dir().join("regressions").join(target))));
    failures
}

#[test]
fn every_target_has_a_committed_corpus_and_every_input_replays_without_a_panic() {
    // A thread per target, so that `detect` (the CNN on every input) replays alongside the rest.
    let failures: Vec<String> = std::thread::scope(|scope| {
        let replays: Vec<_> = TARGETS.iter().map(|&target| scope.spawn(move || replay_target(target))).collect();
        replays.into_iter().flat_map(|replay| replay.join().expect("a replay catches its inputs' panics")).collect()
    });
    assert!(failures.is_empty(), "inputs that panic: {failures:#?}");
}

#[test]
fn every_target_has_a_cargo_fuzz_binary() {
    for target in TARGETS {
        let source = fuzz_dir().join("fuzz_targets").join(format!("{target}.rs"));
        let text = std::fs::read_to_string(&source).unwrap_or_else(|e| panic!("{}: {e}", source.display()));
        assert!(text.contains(&format!("run(\"{target}\", data)")), "{} does not run target {target}", source.display());
    }
}

#[test]
fn an_unknown_target_is_an_error_that_lists_the_targets() {
    let err = run("gltf", b"").unwrap_err();
    assert!(err.to_string().contains("no fuzz target `gltf`") && err.to_string().contains("depth_png"), "{err}");
}
