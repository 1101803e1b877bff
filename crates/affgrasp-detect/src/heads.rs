//! Checks that a loaded model has the heads and label order this crate relies on.

use crate::DetectError;
use affgrasp_cnn::CnnModel;
use affgrasp_voxel::GRID;

/// Fails unless `model` takes `GRID³` grids and has a head `name` whose labels are `labels`.
pub(crate) fn require_head(model: &CnnModel, expected: &'static str, name: &str, labels: &[String]) -> Result<(), DetectError> {
    let wrong = |reason: String| DetectError::WrongModel { expected, reason };
    if model.grid_size() != GRID {
        return Err(wrong(format!("it takes {}³ grids, not {GRID}³", model.grid_size())));
    }
    let head = model.architecture().heads.iter().find(|h| h.name == name).ok_or_else(|| wrong(format!("it has no `{name}` head")))?;
    if head.labels != labels {
        return Err(wrong(format!("its `{name}` labels are {:?}, expected {:?}", head.labels, labels)));
    }
    Ok(())
}
