//! `rows.parquet`: the rows as one flat table (one column per [`BatchRow`] field, in order,
//! nullable where the field is optional), for pandas, polars, DuckDB or Spark.

use crate::{BatchError, BatchRow};
use affgrasp_geometry::io::write_atomically;
use parquet::basic::Compression;
use parquet::data_type::{BoolType, ByteArray, ByteArrayType, DoubleType, Int64Type};
use parquet::file::properties::WriterProperties;
use parquet::file::writer::SerializedFileWriter;
use parquet::schema::parser::parse_message_type;
use serde_json::Value;
use std::path::Path;
use std::sync::Arc;

/// The Parquet file's name in the output folder.
pub const ROWS_PARQUET: &str = "rows.parquet";

/// A column's type.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Kind {
    Text,
    Int,
    Float,
    Bool,
}

impl Kind {
    /// Parquet's physical type, and its logical annotation.
    fn parquet(self) -> (&'static str, &'static str) {
        match self {
            Kind::Text => ("binary", " (UTF8)"),
            Kind::Int => ("int64", ""),
            Kind::Float => ("double", ""),
            Kind::Bool => ("boolean", ""),
        }
    }

    /// Arrow's name of the same type.
    fn arrow(self) -> &'static str {
        match self {
            Kind::Text => "string",
            Kind::Int => "int64",
            Kind::Float => "double",
            Kind::Bool => "bool",
        }
    }
}

/// Every column of [`BatchRow`] in field order: its name, type and whether it may be null.
const COLUMNS: &[(&str, Kind, bool)] = &[
    ("input", Kind::Text, false),
    ("task", Kind::Text, false),
    ("seed", Kind::Int, false),
    ("true_class", Kind::Text, true),
    ("class_correct", Kind::Bool, true),
    ("class", Kind::Text, true),
    ("class_probability", Kind::Float, true),
    ("class_uncertain", Kind::Bool, true),
    ("p_bottle", Kind::Float, true),
    ("p_can", Kind::Float, true),
    ("p_hammer", Kind::Float, true),
    ("p_knife", Kind::Float, true),
    ("p_mug", Kind::Float, true),
    ("p_pan", Kind::Float, true),
    ("p_pen", Kind::Float, true),
    ("p_screwdriver", Kind::Float, true),
    ("p_spoon", Kind::Float, true),
    ("p_wine_glass", Kind::Float, true),
    ("orientation_bin", Kind::Int, true),
    ("orientation_deg", Kind::Float, true),
    ("found", Kind::Bool, false),
    ("reason", Kind::Text, false),
    ("error", Kind::Text, true),
    ("stage", Kind::Text, false),
    ("afforded_points", Kind::Int, true),
    ("allowed_points", Kind::Int, true),
    ("epsilon", Kind::Float, true),
    ("contacts_in_allowed_region", Kind::Bool, true),
    ("approach_error_deg", Kind::Float, true),
    ("approach_tilt_deg", Kind::Float, true),
    ("reached", Kind::Bool, false),
    ("ik_branch", Kind::Text, true),
    ("motion_duration_s", Kind::Float, true),
    ("lifted", Kind::Bool, false),
    ("held", Kind::Bool, false),
    ("drift_m", Kind::Float, true),
    ("rotation_deg", Kind::Float, true),
    ("physics_trials", Kind::Int, false),
    ("mass_kg", Kind::Float, true),
    ("palm_x_m", Kind::Float, true),
    ("palm_y_m", Kind::Float, true),
    ("palm_z_m", Kind::Float, true),
    ("palm_qx", Kind::Float, true),
    ("palm_qy", Kind::Float, true),
    ("palm_qz", Kind::Float, true),
    ("palm_qw", Kind::Float, true),
    ("hand_swivel_rad", Kind::Float, true),
    ("hand_finger1_proximal_rad", Kind::Float, true),
    ("hand_finger1_distal_rad", Kind::Float, true),
    ("hand_finger2_proximal_rad", Kind::Float, true),
    ("hand_finger2_distal_rad", Kind::Float, true),
    ("hand_thumb_proximal_rad", Kind::Float, true),
    ("hand_thumb_distal_rad", Kind::Float, true),
    ("arm_a1_rad", Kind::Float, true),
    ("arm_a2_rad", Kind::Float, true),
    ("arm_a3_rad", Kind::Float, true),
    ("arm_a4_rad", Kind::Float, true),
    ("arm_a5_rad", Kind::Float, true),
    ("arm_a6_rad", Kind::Float, true),
    ("observe_s", Kind::Float, false),
    ("voxelize_s", Kind::Float, false),
    ("detect_s", Kind::Float, false),
    ("classify_s", Kind::Float, false),
    ("constraints_s", Kind::Float, false),
    ("plan_s", Kind::Float, false),
    ("motion_s", Kind::Float, false),
    ("settle_s", Kind::Float, false),
    ("log_s", Kind::Float, false),
    ("total_s", Kind::Float, false),
    ("log", Kind::Text, true),
    ("row_version", Kind::Int, false),
    ("fingerprint", Kind::Text, false),
    ("digest", Kind::Text, false),
];

/// Every column of `rows.parquet` in order: its name, its Arrow type name (`string`, `int64`,
/// `double` or `bool`) and whether it may be null — for building the same table elsewhere (the
/// Python package's Ray rows).
pub fn row_columns() -> Vec<(&'static str, &'static str, bool)> {
    COLUMNS.iter().map(|&(name, kind, nullable)| (name, kind.arrow(), nullable)).collect()
}

/// The schema in Parquet's message syntax.
fn message_type() -> String {
    let fields: String = COLUMNS
        .iter()
        .map(|&(name, kind, nullable)| {
            let (physical, logical) = kind.parquet();
            format!("  {} {physical} {name}{logical};\n", if nullable { "optional" } else { "required" })
        })
        .collect();
    format!("message batch_row {{\n{fields}}}")
}

/// Writes `rows` (in their order) to `dir/rows.parquet`, one row group.
pub(crate) fn write_parquet(dir: &Path, rows: &[BatchRow]) -> Result<std::path::PathBuf, BatchError> {
    let path = dir.join(ROWS_PARQUET);
    let bad = |e: parquet::errors::ParquetError| BatchError::Parquet { path: path.clone(), reason: e.to_string() };
    let objects: Vec<serde_json::Map<String, Value>> = rows
        .iter()
        .map(|r| match serde_json::to_value(r).expect("rows are plain data") {
            Value::Object(map) => map,
            _ => unreachable!("a row serialises to an object"),
        })
        .collect();
    let schema = Arc::new(parse_message_type(&message_type()).map_err(bad)?);
    let properties = Arc::new(WriterProperties::builder().set_compression(Compression::SNAPPY).build());
    let mut bytes = Vec::new();
    let mut writer = SerializedFileWriter::new(&mut bytes, schema, properties).map_err(bad)?;
    let mut group = writer.next_row_group().map_err(bad)?;
    for &(name, kind, nullable) in COLUMNS {
        let values: Vec<&Value> = objects.iter().map(|o| o.get(name).unwrap_or(&Value::Null)).collect();
        let levels: Vec<i16> = values.iter().map(|v| i16::from(!v.is_null())).collect();
        let levels = nullable.then_some(levels.as_slice());
        let present = values.iter().filter(|v| !v.is_null());
        let mut column = group.next_column().map_err(bad)?.expect("one writer per schema column");
        let written = match kind {
            Kind::Text => {
                let data: Vec<ByteArray> =
                    present.map(|v| ByteArray::from(v.as_str().expect("a text column").as_bytes().to_vec())).collect();
                column.typed::<ByteArrayType>().write_batch(&data, levels, None)
            }
            Kind::Int => {
                let data: Vec<i64> = present.map(|v| v.as_i64().expect("an integer column")).collect();
                column.typed::<Int64Type>().write_batch(&data, levels, None)
            }
            Kind::Float => {
                let data: Vec<f64> = present.map(|v| v.as_f64().expect("a float column")).collect();
                column.typed::<DoubleType>().write_batch(&data, levels, None)
            }
            Kind::Bool => {
                let data: Vec<bool> = present.map(|v| v.as_bool().expect("a boolean column")).collect();
                column.typed::<BoolType>().write_batch(&data, levels, None)
            }
        };
        written.map_err(bad)?;
        column.close().map_err(bad)?;
    }
    group.close().map_err(bad)?;
    writer.close().map_err(bad)?;
    write_atomically(&path, &bytes).map_err(BatchError::io(&path))?;
    Ok(path)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::RowKey;
    use affgrasp_core::Task;
    use parquet::file::reader::{FileReader, SerializedFileReader};

    #[test]
    fn the_schema_lists_every_field_of_a_row() {
        let row = BatchRow::from_error(&RowKey { input: "a.obj".into(), task: Task::Cut, seed: 0 }, None, "boom", 0.0, "f");
        let Value::Object(map) = serde_json::to_value(&row).unwrap() else { panic!("an object") };
        let keys: Vec<&str> = map.keys().map(String::as_str).collect();
        let mut names: Vec<&str> = COLUMNS.iter().map(|c| c.0).collect();
        names.sort_unstable();
        let mut sorted_keys = keys.clone();
        sorted_keys.sort_unstable();
        assert_eq!(sorted_keys, names);
    }

    #[test]
    fn written_rows_read_back_with_their_nulls() {
        let dir = tempfile::tempdir().unwrap();
        let rows: Vec<BatchRow> = (0..3)
            .map(|s| BatchRow::from_error(&RowKey { input: format!("o{s}.obj"), task: Task::Poke, seed: s }, None, "x", 0.5, "f"))
            .collect();
        let path = write_parquet(dir.path(), &rows).unwrap();
        let reader = SerializedFileReader::new(std::fs::File::open(path).unwrap()).unwrap();
        assert_eq!(reader.metadata().file_metadata().num_rows(), 3);
        assert_eq!(reader.metadata().file_metadata().schema_descr().num_columns(), COLUMNS.len());
        let first = reader.get_row_iter(None).unwrap().next().unwrap().unwrap();
        let text = first.to_string();
        assert!(text.contains("input: \"o0.obj\"") && text.contains("epsilon: null"), "{text}");
    }
}
