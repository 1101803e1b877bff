//! `CnnModel`: the AFF-CNN / CO-CNN inference engine on numpy grids.

use crate::errors::{CnnModelError, OrPyErr};
use numpy::ndarray::Array2;
use numpy::{IntoPyArray, PyReadonlyArray4, PyUntypedArrayMethods};
use pyo3::prelude::*;
use pyo3::types::PyDict;
use std::path::PathBuf;

pub(crate) fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_class::<CnnModel>()?;
    Ok(())
}

/// A network loaded from a model card (`.json`, weights beside it) or an ONNX file.
#[pyclass(module = "affgrasp", frozen)]
pub struct CnnModel {
    inner: affgrasp_cnn::CnnModel,
}

#[pymethods]
impl CnnModel {
    /// Loads a model card (`.json`) with its safetensors/ONNX weights, or a bare `.onnx`.
    #[staticmethod]
    fn load(py: Python<'_>, path: PathBuf) -> PyResult<Self> {
        let inner = py.detach(|| affgrasp_cnn::CnnModel::load(&path)).py_err()?;
        Ok(Self { inner })
    }

    /// Voxels per side of the input grid.
    #[getter]
    fn grid_size(&self) -> usize {
        self.inner.grid_size()
    }

    /// Head names and their label names, in output order.
    #[getter]
    fn heads(&self) -> Vec<(String, Vec<String>)> {
        self.inner.architecture().heads.iter().map(|h| (h.name.clone(), h.labels.clone())).collect()
    }

    /// Runs `grids` ((N, n, n, n) uint8, 0/1, indexed [x, y, z]; read in place when
    /// C-contiguous) through the network: returns `{head name: (N, labels) float32
    /// probabilities}`. Releases the GIL; parallel over grids.
    fn forward<'py>(&self, py: Python<'py>, grids: PyReadonlyArray4<'py, u8>) -> PyResult<Bound<'py, PyDict>> {
        let n = self.inner.grid_size();
        let shape = grids.shape().to_vec();
        if shape[1..] != [n, n, n] {
            return Err(CnnModelError::new_err(format!("grids must have shape (N, {n}, {n}, {n}), got {shape:?}")));
        }
        let owned;
        let cells: &[u8] = match grids.as_slice() {
            Ok(s) => s,
            Err(_) => {
                owned = grids.as_array().iter().copied().collect::<Vec<u8>>();
                &owned
            }
        };
        let out = py.detach(|| self.inner.forward_stacked(cells)).py_err()?;
        let d = PyDict::new(py);
        for h in out.heads {
            let rows = Array2::from_shape_vec((out.grids, h.labels.len()), h.probabilities).expect("N × labels");
            d.set_item(h.name, rows.into_pyarray(py))?;
        }
        Ok(d)
    }
}
