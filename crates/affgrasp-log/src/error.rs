use thiserror::Error;

/// Everything that can go wrong while writing a log.
#[derive(Debug, Error)]
pub enum LogError {
    /// Creating or writing the output file failed.
    #[error("cannot write log file {path}: {source}")]
    Io { path: String, source: std::io::Error },
    /// The MCAP writer rejected a record.
    #[error("MCAP writer failed on topic {topic:?}: {source}")]
    Mcap { topic: String, source: mcap::McapError },
    /// A value that must be a finite number (and, where sent as f32, within f32 range) is not.
    #[error("{what} is {value}, not a finite number")]
    NonFinite { what: String, value: f64 },
    /// A per-element field does not have one value per element.
    #[error("field {field:?} has {actual} values but there are {expected} elements")]
    FieldLength { field: String, expected: usize, actual: usize },
    /// A field name is empty, reserved or repeated.
    #[error("field name {name:?} is invalid: {reason}")]
    FieldName { name: String, reason: &'static str },
    /// A grid has a zero dimension or too many cells to address.
    #[error("voxel grid dimensions {dims:?} are invalid: {reason}")]
    GridShape { dims: [usize; 3], reason: &'static str },
    /// One topic was used with two different schemas.
    #[error("topic {topic:?} already carries schema {existing}, cannot log {requested} on it")]
    TopicSchemaConflict { topic: String, existing: String, requested: String },
    /// A message timestamp is earlier than the previous one on the same topic.
    #[error("timestamp {time_ns} ns on topic {topic:?} is earlier than the previous {previous_ns} ns")]
    TimeWentBack { topic: String, time_ns: u64, previous_ns: u64 },
    /// A custom JSON schema is not valid JSON.
    #[error("schema {name:?} is not valid JSON: {source}")]
    SchemaJson { name: String, source: serde_json::Error },
    /// The logger was used after [`crate::McapLogger::finish`] failed or completed.
    #[error("the log is already finished")]
    Finished,
}
