#![doc = include_str!("../README.md")]

mod crops;
mod error;
mod resume;
mod sample;
mod shards;
mod split;
mod window_labels;

pub use crops::{part_crops, PartCrop};
pub use error::DatasetError;
pub use sample::{make_sample, Sample, SampleParams, SampleSpec, View};
pub use shards::{
    make_shard, plan_shards, prepare_dataset_dir, write_index, write_shards, ShardEntry, ShardIndex, ShardOptions, ShardPlan,
};
pub use split::{
    calibration_specs, dataset_specs, instances, scan_view_specs, split_of, DatasetPlan, ScanView, Split, CALIBRATION_FIRST_INSTANCE,
};
pub use window_labels::window_label_frequencies;
