use crate::packed::{pack, PackedField};
use crate::time::Stamp;
use crate::wire::{pose, vector, Pose, Xyz};
use crate::LogError;
use nalgebra::{Isometry3, Vector3};
use serde::Serialize;

/// Where a voxel grid sits and how many cells it has.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct VoxelGridLayout {
    /// Pose of the grid's lower corner (the outer corner of cell (0, 0, 0)) in the frame; the grid's
    /// x, y, z axes are this pose's axes.
    pub corner: Isometry3<f64>,
    /// Cell edge lengths along x, y, z, metres (each > 0).
    pub cell_size: Vector3<f64>,
    /// Cells along x, y, z.
    pub dims: [usize; 3],
}

impl VoxelGridLayout {
    /// Number of cells.
    pub fn cell_count(&self) -> usize {
        self.dims.iter().product()
    }

    /// Position of cell `(x, y, z)` in a field's value slice: Foxglove's z-y-x order, x fastest.
    pub fn index(&self, cell: [usize; 3]) -> usize {
        (cell[2] * self.dims[1] + cell[1]) * self.dims[0] + cell[0]
    }
}

/// `foxglove.VoxelGrid` in JSON encoding.
#[derive(Serialize)]
pub(crate) struct VoxelGridMsg {
    timestamp: Stamp,
    frame_id: String,
    pose: Pose,
    row_count: u32,
    column_count: u32,
    cell_size: Xyz,
    slice_stride: u32,
    row_stride: u32,
    cell_stride: u32,
    fields: Vec<PackedField>,
    data: String,
}

impl VoxelGridMsg {
    /// Every cell carries each named f32 field; `fields` values are in [`VoxelGridLayout::index`] order.
    pub(crate) fn new(t_ns: u64, frame_id: &str, layout: &VoxelGridLayout, fields: &[(&str, &[f64])]) -> Result<Self, LogError> {
        let dims = layout.dims;
        if dims.contains(&0) {
            return Err(LogError::GridShape { dims, reason: "every dimension must be at least 1" });
        }
        if fields.is_empty() {
            return Err(LogError::GridShape { dims, reason: "a grid needs at least one field" });
        }
        for (axis, s) in ["x", "y", "z"].iter().zip(layout.cell_size.iter()) {
            if !(s.is_finite() && *s > 0.0) {
                return Err(LogError::NonFinite { what: format!("cell size along {axis} (must be > 0)"), value: *s });
            }
        }
        let cell_stride = 4 * fields.len() as u64;
        let row_stride = cell_stride * dims[0] as u64;
        let slice_stride = row_stride * dims[1] as u64;
        let total = slice_stride * dims[2] as u64;
        let too_big =
            |v: u64| u32::try_from(v).map_err(|_| LogError::GridShape { dims, reason: "more bytes than u32 strides can address" });
        too_big(total)?;
        let packed = pack(layout.cell_count(), fields)?;
        Ok(Self {
            timestamp: Stamp::from_nanos(t_ns),
            frame_id: frame_id.to_string(),
            pose: pose("voxel grid corner pose", &layout.corner)?,
            row_count: dims[1] as u32,
            column_count: dims[0] as u32,
            cell_size: vector("voxel cell size", &layout.cell_size)?,
            slice_stride: too_big(slice_stride)?,
            row_stride: too_big(row_stride)?,
            cell_stride: too_big(cell_stride)?,
            fields: packed.fields,
            data: packed.data_base64,
        })
    }
}
