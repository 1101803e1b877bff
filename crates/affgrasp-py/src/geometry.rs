//! `load_mesh`, `load_point_cloud`, `sample_surface`, `partial_view`, `viewpoint_on_sphere`, and
//! `DENSE_SURFACE_POINTS` (the surface sample count of a full view).

use crate::convert::{points_from, points_to, vectors_from, vectors_to, F64Array2, I64Array1, I64Array2, SurfaceArrays};
use crate::errors::OrPyErr;
use affgrasp_geometry::io;
use affgrasp_geometry::{CameraParams, PointCloud, TriMesh, Vector};
use numpy::ndarray::Array2;
use numpy::{IntoPyArray, PyReadonlyArray2};
use pyo3::prelude::*;
use std::path::PathBuf;

pub(crate) fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add("DENSE_SURFACE_POINTS", affgrasp_geometry::DENSE_SURFACE_POINTS)?;
    m.add_function(wrap_pyfunction!(load_mesh, m)?)?;
    m.add_function(wrap_pyfunction!(load_point_cloud, m)?)?;
    m.add_function(wrap_pyfunction!(sample_surface, m)?)?;
    m.add_function(wrap_pyfunction!(partial_view, m)?)?;
    m.add_function(wrap_pyfunction!(viewpoint_on_sphere, m)?)?;
    Ok(())
}

/// A mesh from numpy vertices (N×3 float64, metres) and faces (M×3 integer indices).
pub(crate) fn mesh_from(vertices: &PyReadonlyArray2<'_, f64>, faces: &PyReadonlyArray2<'_, i64>) -> PyResult<TriMesh> {
    let v = points_from(vertices, "vertices")?;
    let f = faces.as_array();
    if f.ncols() != 3 {
        return Err(crate::errors::GeometryInputError::new_err(format!("faces must be M×3, got {:?}", f.shape())));
    }
    let mut tris = Vec::with_capacity(f.nrows());
    for (i, r) in f.rows().into_iter().enumerate() {
        let mut tri = [0u32; 3];
        for k in 0..3 {
            tri[k] = u32::try_from(r[k])
                .map_err(|_| crate::errors::GeometryInputError::new_err(format!("face {i} has a negative or huge index {}", r[k])))?;
        }
        tris.push(tri);
    }
    TriMesh::new(v, tris).py_err()
}

pub(crate) fn faces_to<'py>(py: Python<'py>, faces: &[[u32; 3]]) -> I64Array2<'py> {
    let flat: Vec<i64> = faces.iter().flat_map(|f| f.map(i64::from)).collect();
    Array2::from_shape_vec((faces.len(), 3), flat).expect("M×3 shape").into_pyarray(py)
}

/// Loads an OBJ, STL or PLY mesh: returns `(vertices N×3 float64, faces M×3 int64)`.
#[pyfunction]
fn load_mesh(py: Python<'_>, path: PathBuf) -> PyResult<(F64Array2<'_>, I64Array2<'_>)> {
    let mesh = py.detach(|| io::load_mesh(&path)).py_err()?;
    Ok((points_to(py, mesh.vertices()), faces_to(py, mesh.faces())))
}

/// Loads a point cloud (PLY, XYZ, NPY, or a mesh's vertices): returns `(points, normals or None)`.
#[pyfunction]
fn load_point_cloud(py: Python<'_>, path: PathBuf) -> PyResult<(F64Array2<'_>, Option<F64Array2<'_>>)> {
    let cloud = py.detach(|| io::load_point_cloud(&path)).py_err()?;
    Ok((points_to(py, cloud.points()), cloud.normals().map(|n| vectors_to(py, n))))
}

/// Area-weighted surface samples: returns `(points N×3, outward normals N×3, face index N)`.
#[pyfunction]
#[pyo3(signature = (vertices, faces, count, *, seed=0))]
fn sample_surface<'py>(
    py: Python<'py>,
    vertices: PyReadonlyArray2<'py, f64>,
    faces: PyReadonlyArray2<'py, i64>,
    count: usize,
    seed: u64,
) -> PyResult<SurfaceArrays<'py>> {
    let mesh = mesh_from(&vertices, &faces)?;
    let s = py.detach(|| affgrasp_geometry::sample_surface(&mesh, count, seed)).py_err()?;
    Ok(cloud_to(py, &s.cloud, &s.faces))
}

fn cloud_to<'py>(py: Python<'py>, cloud: &PointCloud, faces: &[u32]) -> SurfaceArrays<'py> {
    let normals = cloud.normals().expect("sampled clouds carry normals");
    let faces: Vec<i64> = faces.iter().map(|&f| f as i64).collect();
    (points_to(py, cloud.points()), vectors_to(py, normals), faces.into_pyarray(py))
}

/// What a virtual depth camera sees: returns `(points, outward normals, face index, camera position)`.
/// `viewpoint` is the direction from the object centre to the camera (any length); `resolution`
/// rays per image side; `distance_radii` the camera distance in bounding-sphere radii.
#[pyfunction]
#[pyo3(signature = (vertices, faces, viewpoint, *, resolution=160, distance_radii=3.0, depth_noise_std=0.0, noise_seed=0))]
#[allow(clippy::too_many_arguments)]
fn partial_view<'py>(
    py: Python<'py>,
    vertices: PyReadonlyArray2<'py, f64>,
    faces: PyReadonlyArray2<'py, i64>,
    viewpoint: [f64; 3],
    resolution: usize,
    distance_radii: f64,
    depth_noise_std: f64,
    noise_seed: u64,
) -> PyResult<(F64Array2<'py>, F64Array2<'py>, I64Array1<'py>, [f64; 3])> {
    let mesh = mesh_from(&vertices, &faces)?;
    let params = CameraParams { resolution, distance_radii, depth_noise_std };
    let dir = Vector::from(viewpoint);
    let view = py.detach(|| affgrasp_geometry::partial_view(&mesh, &dir, &params, noise_seed)).py_err()?;
    let (p, n, f) = cloud_to(py, &view.cloud, &view.faces);
    Ok((p, n, f, [view.camera.x, view.camera.y, view.camera.z]))
}

/// A unit viewpoint direction drawn uniformly on the sphere from `seed`.
#[pyfunction]
fn viewpoint_on_sphere(seed: u64) -> [f64; 3] {
    let v = affgrasp_geometry::viewpoint_on_sphere(seed);
    [v.x, v.y, v.z]
}

/// A point cloud from an N×3 array and optional normals.
pub(crate) fn cloud_from(points: &PyReadonlyArray2<'_, f64>, normals: Option<&PyReadonlyArray2<'_, f64>>) -> PyResult<PointCloud> {
    let p = points_from(points, "points")?;
    match normals {
        Some(n) => PointCloud::with_normals(p, vectors_from(n, "normals")?).py_err(),
        None => PointCloud::new(p).py_err(),
    }
}
