use crate::split::mix;
use crate::{DatasetError, Sample};
use affgrasp_core::Task;
use affgrasp_voxel::{part_crop, CropAugmentation, VoxelGrid};
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;

/// An AFF-CNN training example: a part's crop and the task the part affords.
#[derive(Debug, Clone)]
pub struct PartCrop {
    /// The part's bounding sub-volume rescaled to fill the grid (possibly augmented).
    pub grid: VoxelGrid,
    /// The task the part affords: the AFF-CNN's target for this crop.
    pub task: Task,
}

/// For every part of the sample that affords a task: one plain crop and `augmented` randomly
/// augmented ones, reproducible from the sample's spec and `seed`. Parts with no point in view
/// (possible in partial views) are skipped.
pub fn part_crops(sample: &Sample, augmented: usize, augmentation: &CropAugmentation, seed: u64) -> Result<Vec<PartCrop>, DatasetError> {
    let object = affgrasp_synth::generate(sample.spec.class, sample.spec.instance)?;
    let mut out = Vec::new();
    for (index, part) in object.parts.iter().enumerate() {
        let Some(task) = part.affordance.task() else { continue };
        let mask: Vec<bool> = sample.point_parts.iter().map(|&p| p as usize == index).collect();
        if !mask.iter().any(|&m| m) {
            continue;
        }
        out.push(PartCrop { grid: part_crop(&sample.points, &mask, &sample.transform, None)?, task });
        let mut rng =
            ChaCha8Rng::seed_from_u64(mix(seed ^ mix(sample.spec.instance) ^ mix(index as u64 + 31 * sample.spec.class.index() as u64)));
        for _ in 0..augmented {
            let grid = part_crop(&sample.points, &mask, &sample.transform, Some((augmentation, &mut rng)))?;
            out.push(PartCrop { grid, task });
        }
    }
    Ok(out)
}
