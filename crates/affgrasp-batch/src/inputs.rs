//! What a batch runs on: folders, globs, manifests and files, resolved to object files.

use crate::BatchError;
use affgrasp_core::ObjectClass;
use affgrasp_eval::real_meshes::{parse_manifest, read_manifest, ManifestEntry};
use std::path::{Path, PathBuf};

/// The file extensions an object may have (meshes and point clouds, as `affgrasp grasp` reads
/// them).
pub const OBJECT_EXTENSIONS: [&str; 5] = ["obj", "stl", "ply", "xyz", "npy"];

/// One object of a batch.
#[derive(Debug, Clone, PartialEq, Eq, PartialOrd, Ord)]
pub struct BatchInput {
    /// The mesh or cloud file.
    pub path: PathBuf,
    /// The true class, when a manifest names it (rows then say whether the CO-CNN found it, and
    /// "afforded" tasks are the true class's).
    pub true_class: Option<ObjectClass>,
}

/// The objects `inputs` name, sorted by path, each once. An input is
/// * a folder with a `manifest.json` (as `../shared/meshes` has): the meshes it lists, with
///   their classes;
/// * another folder: every object file under it (recursively, hidden entries skipped);
/// * a `.json` file: a manifest, its paths relative to its folder;
/// * a pattern with `*`, `?` or `[`: the object files it matches (e.g. `scans/**/*.obj`);
/// * an object file.
pub fn resolve_inputs<S: AsRef<str>>(inputs: &[S]) -> Result<Vec<BatchInput>, BatchError> {
    let mut out = Vec::new();
    for input in inputs {
        let input = input.as_ref();
        let found = resolve_one(input)?;
        if found.is_empty() {
            return Err(BatchError::Input { input: input.into(), reason: "names no mesh or cloud file".into() });
        }
        out.extend(found);
    }
    out.sort();
    out.dedup_by(|a, b| a.path == b.path);
    if out.is_empty() {
        return Err(BatchError::Job("no input given".into()));
    }
    Ok(out)
}

fn resolve_one(input: &str) -> Result<Vec<BatchInput>, BatchError> {
    let bad = |reason: String| BatchError::Input { input: input.into(), reason };
    if input.contains(['*', '?', '[']) {
        let paths = glob::glob(input).map_err(|e| bad(format!("not a valid pattern: {e}")))?;
        let mut out = Vec::new();
        for path in paths {
            let path = path.map_err(|e| bad(e.to_string()))?;
            if path.is_file() && is_object_file(&path) {
                out.push(BatchInput { path, true_class: None });
            }
        }
        return Ok(out);
    }
    let path = Path::new(input);
    if path.is_dir() {
        if path.join("manifest.json").is_file() {
            return manifest_inputs(path, read_manifest(path)?, input);
        }
        let mut out = Vec::new();
        walk(path, &mut out).map_err(|e| bad(e.to_string()))?;
        return Ok(out);
    }
    if !path.is_file() {
        return Err(bad("no such file or folder".into()));
    }
    if path.extension().is_some_and(|e| e.eq_ignore_ascii_case("json")) {
        let text = std::fs::read_to_string(path).map_err(|e| bad(e.to_string()))?;
        let dir = path.parent().unwrap_or(Path::new(""));
        return manifest_inputs(dir, parse_manifest(&text, path)?, input);
    }
    if !is_object_file(path) {
        return Err(bad(format!("not a mesh or cloud file (expected one of .{})", OBJECT_EXTENSIONS.join(", ."))));
    }
    Ok(vec![BatchInput { path: path.to_path_buf(), true_class: None }])
}

fn manifest_inputs(dir: &Path, entries: Vec<ManifestEntry>, input: &str) -> Result<Vec<BatchInput>, BatchError> {
    entries
        .into_iter()
        .map(|entry| {
            let class = entry.class.parse::<ObjectClass>().map_err(|e| BatchError::Input { input: input.into(), reason: e.to_string() })?;
            Ok(BatchInput { path: dir.join(&entry.file), true_class: Some(class) })
        })
        .collect()
}

fn is_object_file(path: &Path) -> bool {
    path.extension().and_then(|e| e.to_str()).is_some_and(|e| OBJECT_EXTENSIONS.iter().any(|x| x.eq_ignore_ascii_case(e)))
}

fn walk(dir: &Path, out: &mut Vec<BatchInput>) -> std::io::Result<()> {
    for entry in std::fs::read_dir(dir)? {
        let path = entry?.path();
        if path.file_name().and_then(|n| n.to_str()).is_some_and(|n| n.starts_with('.')) {
            continue;
        }
        if path.is_dir() {
            walk(&path, out)?;
        } else if is_object_file(&path) {
            out.push(BatchInput { path, true_class: None });
        }
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_folder_without_manifest_gives_its_object_files_recursively_and_sorted() {
        let dir = tempfile::tempdir().unwrap();
        std::fs::create_dir(dir.path().join("b")).unwrap();
        for name in ["b/z.obj", "a.STL", "notes.txt", ".hidden.obj"] {
            std::fs::write(dir.path().join(name), "").unwrap();
        }
        let found = resolve_inputs(&[dir.path().to_str().unwrap()]).unwrap();
        let names: Vec<_> = found.iter().map(|i| i.path.strip_prefix(dir.path()).unwrap().to_str().unwrap().to_string()).collect();
        assert_eq!(names, ["a.STL", "b/z.obj"]);
    }

    #[test]
    fn a_manifest_gives_its_meshes_with_their_classes() {
        let dir = tempfile::tempdir().unwrap();
        let manifest = r#"{"meshes": [{"file": "m/cup.obj", "labels": "m/cup.ply", "class": "mug", "orientation_bin": 3}]}"#;
        std::fs::write(dir.path().join("manifest.json"), manifest).unwrap();
        let found = resolve_inputs(&[dir.path().to_str().unwrap()]).unwrap();
        assert_eq!(found, [BatchInput { path: dir.path().join("m/cup.obj"), true_class: Some(ObjectClass::Mug) }]);
    }

    #[test]
    fn inputs_that_name_nothing_are_refused_by_name() {
        let dir = tempfile::tempdir().unwrap();
        let missing = dir.path().join("missing.obj");
        let err = resolve_inputs(&[missing.to_str().unwrap()]).unwrap_err().to_string();
        assert!(err.contains("missing.obj") && err.contains("no such file"), "{err}");
        let pattern = format!("{}/*.obj", dir.path().display());
        let err = resolve_inputs(&[pattern.as_str()]).unwrap_err().to_string();
        assert!(err.contains("names no mesh"), "{err}");
        std::fs::write(dir.path().join("notes.txt"), "").unwrap();
        let err = resolve_inputs(&[dir.path().join("notes.txt").to_str().unwrap()]).unwrap_err().to_string();
        assert!(err.contains("not a mesh or cloud"), "{err}");
        let none: [&str; 0] = [];
        assert!(matches!(resolve_inputs(&none), Err(BatchError::Job(_))));
    }

    #[test]
    fn a_pattern_and_a_file_naming_the_same_object_give_it_once() {
        let dir = tempfile::tempdir().unwrap();
        std::fs::write(dir.path().join("a.obj"), "").unwrap();
        let file = dir.path().join("a.obj");
        let pattern = format!("{}/*.obj", dir.path().display());
        let found = resolve_inputs(&[file.to_str().unwrap(), pattern.as_str()]).unwrap();
        assert_eq!(found.len(), 1);
    }
}
