use thiserror::Error;

/// Everything that can go wrong while writing a log.
#[derive(Debug, Error)]
pub enum LogError {
    /// Creating or writing the output file failed.
    #[error("cannot write log file {path}: {source}")]
    Io {
        /// The log file (`"<log writer>"` when flushing the writer failed).
        path: String,
        /// The operating system's error.
        source: std::io::Error,
    },
    /// The MCAP writer rejected a record.
    #[error("MCAP writer failed on topic {topic:?}: {source}")]
    Mcap {
        /// The topic being written (empty for the file header and footer).
        topic: String,
        /// The MCAP library's error.
        source: mcap::McapError,
    },
    /// A value that must be a finite number (and, where sent as f32, within f32 range) is not.
    #[error("{what} is {value}, not a finite number")]
    NonFinite {
        /// Which value, for the message (e.g. `"arrow head length"`).
        what: String,
        /// The value itself.
        value: f64,
    },
    /// A per-element field does not have one value per element.
    #[error("field {field:?} has {actual} values but there are {expected} elements")]
    FieldLength {
        /// The field's name.
        field: String,
        /// How many values it needs (one per element, or the least accepted).
        expected: usize,
        /// How many it has.
        actual: usize,
    },
    /// A field name is empty, reserved or repeated.
    #[error("field name {name:?} is invalid: {reason}")]
    FieldName {
        /// The rejected name.
        name: String,
        /// Why it is rejected.
        reason: &'static str,
    },
    /// A grid has a zero dimension or too many cells to address.
    #[error("voxel grid dimensions {dims:?} are invalid: {reason}")]
    GridShape {
        /// Cells along x, y and z.
        dims: [usize; 3],
        /// Why the shape is rejected.
        reason: &'static str,
    },
    /// One topic was used with two different schemas.
    #[error("topic {topic:?} already carries schema {existing}, cannot log {requested} on it")]
    TopicSchemaConflict {
        /// The topic.
        topic: String,
        /// The schema the topic was first written with.
        existing: String,
        /// The schema of the rejected message.
        requested: String,
    },
    /// A message timestamp is earlier than the previous one on the same topic.
    #[error("timestamp {time_ns} ns on topic {topic:?} is earlier than the previous {previous_ns} ns")]
    TimeWentBack {
        /// The topic.
        topic: String,
        /// The rejected message's log time (ns).
        time_ns: u64,
        /// The log time of the topic's previous message (ns).
        previous_ns: u64,
    },
    /// A custom JSON schema is not valid JSON.
    #[error("schema {name:?} is not valid JSON: {source}")]
    SchemaJson {
        /// The schema's name.
        name: String,
        /// The JSON parser's error.
        source: serde_json::Error,
    },
    /// The logger was used after [`crate::McapLogger::finish`] failed or completed.
    #[error("the log is already finished")]
    Finished,
}
