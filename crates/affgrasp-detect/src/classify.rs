use crate::heads::require_head;
use crate::DetectError;
use affgrasp_cnn::CnnModel;
use affgrasp_core::{ObjectClass, OrientationBin};
use affgrasp_voxel::VoxelGrid;

/// The CO-CNN's reading of an object: the most probable class and orientation bin, and both
/// distributions.
#[derive(Debug, Clone, PartialEq)]
pub struct Classification {
    pub class: ObjectClass,
    pub orientation: OrientationBin,
    /// In [`ObjectClass::ALL`] order.
    pub class_probabilities: Vec<f32>,
    /// Bin 0..36.
    pub orientation_probabilities: Vec<f32>,
}

/// Algorithm 1, line 13: FORWARD-PASS of the CO-CNN on the whole grid.
pub fn classify(model: &CnnModel, grid: &VoxelGrid) -> Result<Classification, DetectError> {
    let classes: Vec<String> = ObjectClass::ALL.iter().map(|c| c.name().to_string()).collect();
    let bins: Vec<String> = (0..OrientationBin::COUNT).map(|b| (b * 10).to_string()).collect();
    require_head(model, "a CO-CNN", "class", &classes)?;
    require_head(model, "a CO-CNN", "orientation", &bins)?;
    let out = model.forward(grid.cells())?;
    let names: Vec<&str> = model.architecture().heads.iter().map(|h| h.name.as_str()).collect();
    let head = |name: &'static str| -> Result<Vec<f32>, DetectError> {
        let i = names.iter().position(|n| *n == name).expect("checked above");
        let p = out[i].clone();
        if p.iter().all(|v| v.is_finite()) { Ok(p) } else { Err(DetectError::NonFinite { head: name }) }
    };
    let class_probabilities = head("class")?;
    let orientation_probabilities = head("orientation")?;
    Ok(Classification {
        class: ObjectClass::ALL[argmax(&class_probabilities)],
        orientation: OrientationBin::new(argmax(&orientation_probabilities) as u32).expect("36 bins"),
        class_probabilities,
        orientation_probabilities,
    })
}

/// Index of the largest value (the first on ties).
fn argmax(v: &[f32]) -> usize {
    (1..v.len()).fold(0, |best, i| if v[i] > v[best] { i } else { best })
}
