//! What `Pipeline` methods accept as an object: an (N, 3) array (a cloud), a
//! `(vertices, faces)` pair (a mesh) or a path to a mesh or cloud file, and how each is observed
//! (by `affgrasp_pipeline::Observation`, as the command-line tool observes it).

use crate::convert::{points_from, vectors_from};
use crate::errors::{GeometryInputError, OrPyErr};
use crate::geometry::mesh_from;
use affgrasp_geometry::{PointCloud, TriMesh};
use affgrasp_pipeline::{Observation, View};
use numpy::{PyArrayDescrMethods, PyReadonlyArray2, PyUntypedArray, PyUntypedArrayMethods};
use pyo3::exceptions::PyTypeError;
use pyo3::prelude::*;
use pyo3::types::PyTuple;
use std::path::{Path, PathBuf};

/// The object as given, before it is observed.
pub(crate) enum Object {
    Cloud(PointCloud),
    Mesh(TriMesh),
    /// A file, read when the GIL is released.
    File(PathBuf),
}

/// How the object is to be observed: the keyword arguments `seed`, `partial` and `view_seed`
/// shared by every method.
#[derive(Clone, Copy)]
pub(crate) struct ViewRequest {
    /// Seed of a full view's surface sampling (and of the planner).
    pub seed: u64,
    pub partial: bool,
    pub view_seed: u64,
}

impl ViewRequest {
    /// The pipeline's view: [`View::full`] with `seed`, or a partial view from `view_seed`.
    pub(crate) fn view(self) -> View {
        if self.partial {
            View::Partial { view_seed: self.view_seed }
        } else {
            View::full(self.seed)
        }
    }
}

impl Object {
    /// Reads the Python argument `mesh_or_points` (and the optional `normals` of a cloud).
    pub(crate) fn from_py(object: &Bound<'_, PyAny>, normals: Option<&Bound<'_, PyAny>>) -> PyResult<Self> {
        if let Ok(tuple) = object.cast::<PyTuple>() {
            if tuple.len() != 2 {
                return Err(GeometryInputError::new_err(format!(
                    "a mesh is a (vertices, faces) pair, got a tuple of {} items (of affgrasp.synth's result pass [:2])",
                    tuple.len()
                )));
            }
            no_normals(normals, "a mesh")?;
            let vertices = real_array(&tuple.get_item(0)?, "vertices")?;
            let faces = index_array(&tuple.get_item(1)?)?;
            return Ok(Object::Mesh(mesh_from(&vertices, &faces)?));
        }
        if object.cast::<PyUntypedArray>().is_ok() {
            let points = points_from(&real_array(object, "points")?, "points")?;
            let cloud = match normals {
                Some(n) => PointCloud::with_normals(points, vectors_from(&real_array(n, "normals")?, "normals")?),
                None => PointCloud::new(points),
            };
            return Ok(Object::Cloud(cloud.py_err()?));
        }
        if let Ok(path) = object.extract::<PathBuf>() {
            no_normals(normals, "a file")?;
            return Ok(Object::File(path));
        }
        Err(PyTypeError::new_err(format!(
            "expected an (N, 3) float64 array, a (vertices, faces) tuple or a path to a mesh or cloud file, got {}",
            object.get_type().name()?
        )))
    }

    /// The file the object came from, if any (recorded in the grasp report).
    pub(crate) fn path(&self) -> Option<&Path> {
        match self {
            Object::File(path) => Some(path),
            Object::Cloud(_) | Object::Mesh(_) => None,
        }
    }

    /// The observation the planner works on (normals estimated for a cloud without them): a
    /// file through [`Observation::from_file`], a mesh through [`Observation::of_mesh`], a cloud
    /// as it is. Call without the GIL: reading, sampling, rendering and the voxel shell take time.
    pub(crate) fn observe(&self, view: ViewRequest, shell_voxel: f64) -> PyResult<Observation> {
        match self {
            Object::File(path) => Observation::from_file(path, view.view(), shell_voxel).py_err(),
            Object::Mesh(mesh) => Observation::of_mesh(mesh, view.view(), shell_voxel).py_err(),
            Object::Cloud(_) if view.partial => Err(partial_needs_mesh()),
            Object::Cloud(cloud) => Observation::of_cloud(cloud.clone(), shell_voxel).py_err(),
        }
    }

    /// Only the observed cloud O (what detection and classification read), as [`Self::observe`]
    /// would see it (a bare cloud cleaned: [`Observation::cloud_as_observed`]).
    pub(crate) fn observed_cloud(self, view: ViewRequest, shell_voxel: f64) -> PyResult<PointCloud> {
        match self {
            Object::Cloud(_) if view.partial => Err(partial_needs_mesh()),
            Object::Cloud(cloud) => Observation::cloud_as_observed(cloud).py_err(),
            other => Ok(other.observe(view, shell_voxel)?.cloud),
        }
    }
}

/// A partial view asked of an in-memory cloud (a cloud file is the pipeline's
/// `PipelineError::PartialViewOfCloud`): a `GeometryInputError` as well.
fn partial_needs_mesh() -> PyErr {
    GeometryInputError::new_err(
        "partial=True renders a mesh from a virtual camera, but a point cloud was given (pass a mesh or a mesh file)",
    )
}

fn no_normals(normals: Option<&Bound<'_, PyAny>>, what: &str) -> PyResult<()> {
    match normals {
        Some(_) => Err(GeometryInputError::new_err(format!("normals apply to a point cloud only, but {what} was given"))),
        None => Ok(()),
    }
}

/// A 2-D numpy array of real numbers as float64 (cast when it holds another real dtype).
fn real_array<'py>(object: &Bound<'py, PyAny>, what: &str) -> PyResult<PyReadonlyArray2<'py, f64>> {
    let array = typed_2d(object, what, b"fiu", "real numbers")?;
    match array.extract::<PyReadonlyArray2<'py, f64>>() {
        Ok(a) => Ok(a),
        Err(_) => Ok(array.call_method1("astype", ("float64",))?.extract()?),
    }
}

/// A 2-D numpy array of integers as int64 (cast when it holds another integer dtype).
fn index_array<'py>(object: &Bound<'py, PyAny>) -> PyResult<PyReadonlyArray2<'py, i64>> {
    let array = typed_2d(object, "faces", b"iu", "integer vertex indices")?;
    match array.extract::<PyReadonlyArray2<'py, i64>>() {
        Ok(a) => Ok(a),
        Err(_) => Ok(array.call_method1("astype", ("int64",))?.extract()?),
    }
}

/// Checks that `object` is a 2-D numpy array whose dtype kind is one of `kinds`.
fn typed_2d<'a, 'py>(object: &'a Bound<'py, PyAny>, what: &str, kinds: &[u8], holds: &str) -> PyResult<&'a Bound<'py, PyUntypedArray>> {
    let array = object
        .cast::<PyUntypedArray>()
        .map_err(|_| GeometryInputError::new_err(format!("{what} must be a numpy array, got {}", type_name(object))))?;
    if array.ndim() != 2 {
        return Err(GeometryInputError::new_err(format!("{what} must be an N×3 array, got shape {:?}", array.shape())));
    }
    let dtype = array.dtype();
    if !kinds.contains(&dtype.kind()) {
        return Err(GeometryInputError::new_err(format!("{what} must hold {holds}, got dtype {dtype}")));
    }
    Ok(array)
}

fn type_name(object: &Bound<'_, PyAny>) -> String {
    object.get_type().name().map_or_else(|_| "an unknown type".into(), |n| n.to_string())
}
