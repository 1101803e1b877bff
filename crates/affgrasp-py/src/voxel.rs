//! `voxelize`, `voxel_of`, `sliding_windows`, `extract_windows`, `window_labels`.

use crate::convert::points_from;
use crate::errors::{OrPyErr, VoxelGridError};
use crate::geometry::cloud_from;
use affgrasp_geometry::Point;
use affgrasp_voxel::{sliding_windows as windows, GridTransform, VoxelGrid, GRID};
use numpy::ndarray::{Array1, Array2, Array3, Array4};
use numpy::{IntoPyArray, PyArray1, PyArray2, PyArray3, PyArray4, PyReadonlyArray2, PyReadonlyArray3};
use pyo3::prelude::*;

pub(crate) fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add("GRID", GRID)?;
    m.add_function(wrap_pyfunction!(voxelize, m)?)?;
    m.add_function(wrap_pyfunction!(voxel_of, m)?)?;
    m.add_function(wrap_pyfunction!(sliding_windows, m)?)?;
    m.add_function(wrap_pyfunction!(extract_windows, m)?)?;
    m.add_function(wrap_pyfunction!(window_labels, m)?)?;
    Ok(())
}

/// Every window rescaled to 50³, and which windows are empty.
type WindowArrays<'py> = (Bound<'py, PyArray4<u8>>, Bound<'py, PyArray1<bool>>);

/// A grid as a `(50, 50, 50)` uint8 array indexed `[x, y, z]` (the buffer moves to numpy).
pub(crate) fn grid_to<'py>(py: Python<'py>, cells: Vec<u8>) -> Bound<'py, PyArray3<u8>> {
    Array3::from_shape_vec((GRID, GRID, GRID), cells).expect("GRID³ cells").into_pyarray(py)
}

pub(crate) fn grid_from(array: &PyReadonlyArray3<'_, u8>) -> PyResult<VoxelGrid> {
    let view = array.as_array();
    if view.shape() != [GRID, GRID, GRID] {
        return Err(VoxelGridError::new_err(format!("grid must have shape (50, 50, 50), got {:?}", view.shape())));
    }
    VoxelGrid::from_cells(view.iter().copied().collect()).ok_or_else(|| VoxelGridError::new_err("grid cells must be 0 or 1"))
}

/// VOXELIZE: returns `(grid (50,50,50) uint8, origin [x,y,z], voxel_size)`.
#[pyfunction]
fn voxelize<'py>(py: Python<'py>, points: PyReadonlyArray2<'py, f64>) -> PyResult<(Bound<'py, PyArray3<u8>>, [f64; 3], f64)> {
    let cloud = cloud_from(&points, None)?;
    let v = py.detach(|| affgrasp_voxel::voxelize(&cloud)).py_err()?;
    let o = v.transform.origin;
    Ok((grid_to(py, v.grid.cells().to_vec()), [o.x, o.y, o.z], v.transform.voxel_size))
}

/// GET-VOXEL for many points: an N×3 int64 array of voxel indices, −1 rows for points outside.
#[pyfunction]
fn voxel_of<'py>(
    py: Python<'py>,
    points: PyReadonlyArray2<'py, f64>,
    origin: [f64; 3],
    voxel_size: f64,
) -> PyResult<Bound<'py, PyArray2<i64>>> {
    let pts = points_from(&points, "points")?;
    if !(voxel_size > 0.0 && voxel_size.is_finite()) {
        return Err(VoxelGridError::new_err(format!("voxel_size {voxel_size} must be positive")));
    }
    let t = GridTransform { origin: Point::from(origin), voxel_size };
    let flat: Vec<i64> = pts.iter().flat_map(|p| t.voxel_of(p).map_or([-1; 3], |v| v.map(|c| c as i64))).collect();
    Ok(Array2::from_shape_vec((pts.len(), 3), flat).expect("N×3").into_pyarray(py))
}

/// The 240 windows as `(sizes (W,) int64, starts (W,3) int64)`, in the engine's order.
#[pyfunction]
fn sliding_windows(py: Python<'_>) -> (Bound<'_, PyArray1<i64>>, Bound<'_, PyArray2<i64>>) {
    let w = windows();
    let sizes: Array1<i64> = w.iter().map(|w| w.size as i64).collect();
    let starts: Vec<i64> = w.iter().flat_map(|w| w.start.map(|s| s as i64)).collect();
    (sizes.into_pyarray(py), Array2::from_shape_vec((w.len(), 3), starts).expect("W×3").into_pyarray(py))
}

/// Every window of `grid` rescaled to 50³: returns `(windows (W,50,50,50) uint8, empty (W,) bool)`.
#[pyfunction]
fn extract_windows<'py>(py: Python<'py>, grid: PyReadonlyArray3<'py, u8>) -> PyResult<WindowArrays<'py>> {
    let grid = grid_from(&grid)?;
    let (cells, empty) = py.detach(|| {
        let w = windows();
        let mut cells = Vec::with_capacity(w.len() * GRID * GRID * GRID);
        let mut empty = Vec::with_capacity(w.len());
        for win in &w {
            cells.extend(win.extract(&grid));
            empty.push(win.is_empty_in(&grid));
        }
        (cells, empty)
    });
    let n = empty.len();
    let arr = Array4::from_shape_vec((n, GRID, GRID, GRID), cells).expect("W×GRID³");
    Ok((arr.into_pyarray(py), Array1::from(empty).into_pyarray(py)))
}

/// The majority affordance id of each window's occupied voxels (`Window::majority_label`, the
/// AFF-CNN's window target), −1 for empty windows: a `(W,)` int64 array in `sliding_windows` order.
/// `labels` holds one affordance id per voxel of `grid`.
#[pyfunction]
fn window_labels<'py>(
    py: Python<'py>,
    grid: PyReadonlyArray3<'py, u8>,
    labels: PyReadonlyArray3<'py, u8>,
) -> PyResult<Bound<'py, PyArray1<i64>>> {
    let grid = grid_from(&grid)?;
    let view = labels.as_array();
    if view.shape() != [GRID, GRID, GRID] {
        return Err(VoxelGridError::new_err(format!("labels must have shape (50, 50, 50), got {:?}", view.shape())));
    }
    let labels: Vec<u8> = view.iter().copied().collect();
    let ids = py
        .detach(|| {
            windows().iter().map(|w| w.majority_label(&grid, &labels).map(|id| id.map_or(-1, i64::from))).collect::<Result<Vec<_>, _>>()
        })
        .py_err()?;
    Ok(Array1::from(ids).into_pyarray(py))
}
