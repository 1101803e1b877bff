//! numpy ↔ nalgebra conversions.

use crate::errors::GeometryInputError;
use affgrasp_geometry::{Point, Vector};
use numpy::ndarray::Array2;
use numpy::{IntoPyArray, PyArray1, PyArray2, PyReadonlyArray2};
use pyo3::prelude::*;

/// A 2-D float64 numpy array (points, vectors, vertices).
pub(crate) type F64Array2<'py> = Bound<'py, PyArray2<f64>>;
/// A 2-D int64 numpy array (faces, voxel indices, window starts).
pub(crate) type I64Array2<'py> = Bound<'py, PyArray2<i64>>;
/// A 1-D int64 numpy array (indices, ids).
pub(crate) type I64Array1<'py> = Bound<'py, PyArray1<i64>>;
/// Points, their normals and the face each lies on: what sampling and partial views return.
pub(crate) type SurfaceArrays<'py> = (F64Array2<'py>, F64Array2<'py>, I64Array1<'py>);

/// An N×3 float64 array as points (read in place; NaN is caught by the geometry types).
pub(crate) fn points_from(array: &PyReadonlyArray2<'_, f64>, what: &str) -> PyResult<Vec<Point>> {
    let view = array.as_array();
    if view.ncols() != 3 {
        return Err(GeometryInputError::new_err(format!("{what} must be an N×3 array, got shape {:?}", view.shape())));
    }
    Ok(view.rows().into_iter().map(|r| Point::new(r[0], r[1], r[2])).collect())
}

/// An N×3 float64 array as vectors.
pub(crate) fn vectors_from(array: &PyReadonlyArray2<'_, f64>, what: &str) -> PyResult<Vec<Vector>> {
    Ok(points_from(array, what)?.into_iter().map(|p| p.coords).collect())
}

/// Points as a new N×3 float64 array (the buffer moves to numpy).
pub(crate) fn points_to<'py>(py: Python<'py>, points: &[Point]) -> Bound<'py, PyArray2<f64>> {
    let flat: Vec<f64> = points.iter().flat_map(|p| [p.x, p.y, p.z]).collect();
    Array2::from_shape_vec((points.len(), 3), flat).expect("N×3 shape").into_pyarray(py)
}

/// Vectors as a new N×3 float64 array.
pub(crate) fn vectors_to<'py>(py: Python<'py>, vectors: &[Vector]) -> Bound<'py, PyArray2<f64>> {
    let flat: Vec<f64> = vectors.iter().flat_map(|v| [v.x, v.y, v.z]).collect();
    Array2::from_shape_vec((vectors.len(), 3), flat).expect("N×3 shape").into_pyarray(py)
}
