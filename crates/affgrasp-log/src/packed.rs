//! Packed little-endian f32 element buffers shared by `foxglove.PointCloud` and
//! `foxglove.VoxelGrid` (`fields` + base64 `data`).

use crate::wire::finite_f32;
use crate::LogError;
use base64::Engine;
use serde::Serialize;

/// `foxglove.NumericType` FLOAT32.
const FLOAT32: u8 = 7;

/// `foxglove.PackedElementField`.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub(crate) struct PackedField {
    pub name: String,
    pub offset: u32,
    #[serde(rename = "type")]
    pub numeric_type: u8,
}

/// Fields, stride and base64 data of `count` elements, each `columns` f32 values in order.
pub(crate) struct PackedBuffer {
    pub fields: Vec<PackedField>,
    pub stride: u32,
    pub data_base64: String,
}

/// Packs named f64 columns (each of length `count`) as f32, element by element, in column order.
pub(crate) fn pack(count: usize, columns: &[(&str, &[f64])]) -> Result<PackedBuffer, LogError> {
    for (i, (name, values)) in columns.iter().enumerate() {
        if name.is_empty() {
            return Err(LogError::FieldName { name: name.to_string(), reason: "empty" });
        }
        if columns[..i].iter().any(|(other, _)| other == name) {
            return Err(LogError::FieldName { name: name.to_string(), reason: "given twice" });
        }
        if values.len() != count {
            return Err(LogError::FieldLength { field: name.to_string(), expected: count, actual: values.len() });
        }
    }
    let stride = 4 * columns.len();
    let mut bytes = Vec::with_capacity(count * stride);
    for e in 0..count {
        for (name, values) in columns {
            let v = finite_f32(&format!("field {name:?} of element {e}"), values[e])?;
            bytes.extend_from_slice(&v.to_le_bytes());
        }
    }
    let fields = columns
        .iter()
        .enumerate()
        .map(|(i, (name, _))| PackedField { name: name.to_string(), offset: 4 * i as u32, numeric_type: FLOAT32 })
        .collect();
    Ok(PackedBuffer { fields, stride: stride as u32, data_base64: base64::engine::general_purpose::STANDARD.encode(bytes) })
}
