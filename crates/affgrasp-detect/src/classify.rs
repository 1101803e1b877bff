use crate::heads::require_head;
use crate::DetectError;
use affgrasp_cnn::CnnModel;
use affgrasp_core::{ObjectClass, OrientationBin};
use affgrasp_voxel::VoxelGrid;

/// The CO-CNN's reading of an object: the most probable class and orientation bin, and both
/// distributions.
#[derive(Debug, Clone, PartialEq)]
pub struct Classification {
    /// The most probable class.
    pub class: ObjectClass,
    /// The most probable orientation bin (meaningless for rotationally symmetric classes).
    pub orientation: OrientationBin,
    /// In [`ObjectClass::ALL`] order.
    pub class_probabilities: Vec<f32>,
    /// Bin 0..36.
    pub orientation_probabilities: Vec<f32>,
}

/// The CO-CNN's readings of one grid: the paper's single forward pass, and the mean over the
/// grid and its three quarter turns about z that [`classify`] returns.
#[derive(Debug, Clone, PartialEq)]
pub struct Readings {
    /// Algorithm 1, line 13 as the paper runs it: one forward pass on the grid.
    pub single_pass: Classification,
    /// The four-pose mean ([`classify`]).
    pub quarter_turns: Classification,
}

/// Orientation bins per quarter turn (90° of 10° bins).
const BINS_PER_QUARTER_TURN: usize = OrientationBin::COUNT / 4;

/// Algorithm 1, line 13: the CO-CNN's class and orientation of the object in `grid`.
///
/// The CO-CNN reads the grid in four poses, turned by 0, 90, 180 and 270° about the vertical axis
/// ([`VoxelGrid::quarter_turns`], exact on the grid), and the four distributions are averaged, each
/// orientation distribution turned back first (a quarter turn adds 9 bins). One pose can hide what
/// tells the orientation apart (a mug's handle seen end-on, a partial view's missing side); on the
/// held-out partial views this lifts orientation accuracy by about 5 points over the single pass
/// (`affgrasp eval` reports both). It costs three more CO-CNN passes per object.
pub fn classify(model: &CnnModel, grid: &VoxelGrid) -> Result<Classification, DetectError> {
    Ok(classify_readings(model, grid)?.quarter_turns)
}

/// Both readings of `grid` from one batch of four forward passes (the unturned grid's is the
/// single pass).
pub fn classify_readings(model: &CnnModel, grid: &VoxelGrid) -> Result<Readings, DetectError> {
    let classes: Vec<String> = ObjectClass::ALL.iter().map(|c| c.name().to_string()).collect();
    let bins: Vec<String> = (0..OrientationBin::COUNT).map(|b| (b * 10).to_string()).collect();
    require_head(model, "a CO-CNN", "class", &classes)?;
    require_head(model, "a CO-CNN", "orientation", &bins)?;
    let poses: Vec<VoxelGrid> = (0..4).map(|turns| grid.quarter_turns(turns)).collect();
    let cells: Vec<&[u8]> = poses.iter().map(|g| g.cells()).collect();
    let out = model.forward_batch(&cells)?;
    // (class, orientation) probabilities of each pose, checked once.
    let mut poses_out: Vec<(&[f32], &[f32])> = Vec::with_capacity(4);
    for pose in 0..4 {
        let [class, orientation] = ["class", "orientation"].map(|name| out.head(name).expect("checked above").row(pose));
        for (name, p) in [("class", class), ("orientation", orientation)] {
            if !p.iter().all(|v| v.is_finite()) {
                return Err(DetectError::NonFinite { head: name });
            }
        }
        poses_out.push((class, orientation));
    }
    let single_pass = reading(poses_out[0].0.to_vec(), poses_out[0].1.to_vec());
    let mut class_mean = vec![0.0f32; classes.len()];
    let mut orientation_mean = vec![0.0f32; bins.len()];
    for (pose, (class, turned)) in poses_out.iter().enumerate() {
        for (m, p) in class_mean.iter_mut().zip(*class) {
            *m += p / 4.0;
        }
        // The object turned by `pose` quarter turns sits `pose × 9` bins further on.
        for (b, m) in orientation_mean.iter_mut().enumerate() {
            *m += turned[(b + pose * BINS_PER_QUARTER_TURN) % bins.len()] / 4.0;
        }
    }
    Ok(Readings { single_pass, quarter_turns: reading(class_mean, orientation_mean) })
}

fn reading(class_probabilities: Vec<f32>, orientation_probabilities: Vec<f32>) -> Classification {
    Classification {
        class: ObjectClass::ALL[argmax(&class_probabilities)],
        orientation: OrientationBin::new(argmax(&orientation_probabilities) as u32).expect("36 bins"),
        class_probabilities,
        orientation_probabilities,
    }
}

/// Index of the largest value (the first on ties).
fn argmax(v: &[f32]) -> usize {
    (1..v.len()).fold(0, |best, i| if v[i] > v[best] { i } else { best })
}
