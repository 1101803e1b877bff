//! Finding and loading the bundled networks.

use super::CliError;
use affgrasp::cnn::CnnModel;
use std::path::{Path, PathBuf};

/// The bundled weights folder: `assets/weights` from the working directory, else from this
/// crate's place in the repository.
pub fn default_weights_dir() -> PathBuf {
    let here = PathBuf::from("assets/weights");
    if here.is_dir() {
        here
    } else {
        Path::new(env!("CARGO_MANIFEST_DIR")).join("../../assets/weights")
    }
}

/// Loads `name` (a model card) from `dir`, naming the file in the error.
pub fn load(dir: &Path, name: &str) -> Result<CnnModel, CliError> {
    let path = dir.join(name);
    CnnModel::load(&path).map_err(|e| CliError::Model(format!("{}: {e}", path.display())))
}
