#![doc = include_str!("../README.md")]

mod error;
mod fingerprint;
mod grasp_row;
mod inputs;
mod jobs;
mod parquet_file;
mod row;
mod run;
mod store;
mod summary;

pub use error::BatchError;
pub use fingerprint::{fingerprint, settings_fingerprint, weights_digest};
pub use grasp_row::{grasp_row, log_name};
pub use inputs::{resolve_inputs, BatchInput, OBJECT_EXTENSIONS};
pub use jobs::{parse_seeds, plan_jobs, BatchJob, TaskSelection};
pub use parquet_file::{row_columns, ROWS_PARQUET};
pub use row::{BatchRow, RowKey, BATCH_ROW_VERSION};
pub use run::{run_batch, BatchConfig, BatchFiles, BatchReport, BATCH_REPORT_VERSION};
pub use store::ROWS_JSONL;
pub use summary::{BatchSummary, SummaryGroup};
