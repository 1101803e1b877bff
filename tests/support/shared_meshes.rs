// The real meshes beside the repository, for the tests of any crate that checks against them:
// included with `#[path]` (or `include!` from a module inside src/), so the rule lives once.

use std::path::PathBuf;

/// `../shared/meshes` beside the repository. When it is missing: a panic under CI (`CI=true`),
/// where the real-mesh checks must run; elsewhere `None`, after a note on stderr that the calling
/// test is skipped.
pub fn shared_meshes() -> Option<PathBuf> {
    let dir = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../../shared/meshes");
    if dir.is_dir() {
        return Some(dir);
    }
    if std::env::var("CI").is_ok_and(|ci| ci == "true") {
        panic!("CI=true, but the real meshes folder ../shared/meshes ({}) is missing", dir.display());
    }
    eprintln!("skipped: the real meshes folder ../shared/meshes ({}) is missing", dir.display());
    None
}
