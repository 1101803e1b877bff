use crate::packed::{pack, PackedField};
use crate::time::Stamp;
use crate::wire::{Pose, IDENTITY_POSE};
use crate::LogError;
use nalgebra::Point3;
use serde::Serialize;

/// `foxglove.PointCloud` in JSON encoding.
#[derive(Serialize)]
pub(crate) struct PointCloudMsg {
    timestamp: Stamp,
    frame_id: String,
    pose: Pose,
    point_stride: u32,
    fields: Vec<PackedField>,
    data: String,
}

/// Names the point position uses; per-point fields may not reuse them.
const POSITION_FIELDS: [&str; 3] = ["x", "y", "z"];

impl PointCloudMsg {
    /// Points as f32 `x, y, z` followed by each named per-point field (f32, one value per point).
    pub(crate) fn new(t_ns: u64, frame_id: &str, points: &[Point3<f64>], fields: &[(&str, &[f64])]) -> Result<Self, LogError> {
        if let Some((name, _)) = fields.iter().find(|(n, _)| POSITION_FIELDS.contains(n)) {
            return Err(LogError::FieldName { name: name.to_string(), reason: "x, y and z hold the point position" });
        }
        let coords: Vec<Vec<f64>> = (0..3).map(|a| points.iter().map(|p| p[a]).collect()).collect();
        let mut columns: Vec<(&str, &[f64])> = POSITION_FIELDS.iter().zip(&coords).map(|(n, c)| (*n, c.as_slice())).collect();
        columns.extend_from_slice(fields);
        let packed = pack(points.len(), &columns)?;
        Ok(Self {
            timestamp: Stamp::from_nanos(t_ns),
            frame_id: frame_id.to_string(),
            pose: IDENTITY_POSE,
            point_stride: packed.stride,
            fields: packed.fields,
            data: packed.data_base64,
        })
    }
}
