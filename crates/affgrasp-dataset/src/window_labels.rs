//! How often each AFF-CNN output is the label of a training window, per class: the label
//! frequencies behind the class prior of `affgrasp_detect::ClassPrior`.
//!
//! A window's label is the majority affordance of its occupied voxels ("none" for parts that
//! afford nothing), as the AFF-CNN is trained; every non-empty sliding window counts once.

use crate::{dataset_specs, make_sample, DatasetError, DatasetPlan, SampleParams, Split};
use affgrasp_core::{Affordance, Task};
use affgrasp_voxel::sliding_windows;
use rayon::prelude::*;

/// Output index of "none" (after the five tasks).
const NONE_OUTPUT: usize = 5;

/// Per class (in [`affgrasp_core::ObjectClass::ALL`] order), the share of the non-empty sliding windows of its
/// training objects whose label is each output (the five tasks in [`Task::ALL`] order, then
/// "none"): instances `0..objects_per_class` of the training split, each seen fully and in one
/// partial view (data epoch 0).
pub fn window_label_frequencies(objects_per_class: u64, params: &SampleParams) -> Result<[[f64; 6]; 10], DatasetError> {
    let specs: Vec<_> = [false, true]
        .into_iter()
        .flat_map(|partial| dataset_specs(&DatasetPlan { objects_per_class, split: Split::Train, partial, epoch: 0 }))
        .collect();
    let windows = sliding_windows();
    let counts = specs
        .par_iter()
        .map(|spec| {
            let sample = make_sample(spec, params)?;
            let mut counts = [[0u64; 6]; 10];
            for window in windows.iter().filter(|w| !w.is_empty_in(&sample.grid)) {
                let output = match window.majority_label(&sample.grid, &sample.labels)? {
                    Some(id) => Affordance::from_id(u32::from(id))?.task().map_or(NONE_OUTPUT, Task::index),
                    None => NONE_OUTPUT,
                };
                counts[spec.class.index()][output] += 1;
            }
            Ok::<_, DatasetError>(counts)
        })
        .try_reduce(
            || [[0u64; 6]; 10],
            |mut a, b| {
                for (row, other) in a.iter_mut().zip(b) {
                    for (x, y) in row.iter_mut().zip(other) {
                        *x += y;
                    }
                }
                Ok(a)
            },
        )?;
    Ok(std::array::from_fn(|c| {
        let total = counts[c].iter().sum::<u64>().max(1) as f64;
        counts[c].map(|n| n as f64 / total)
    }))
}
