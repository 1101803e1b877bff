//! The compiled core of the `affgrasp` Python package (`affgrasp._affgrasp`).
//!
//! How arrays cross the boundary: an input array is read through a numpy view (no numpy-side
//! copy when it already has the expected dtype; other real or integer dtypes are cast first) and
//! converted once into the Rust types (points, meshes, grids); only `CnnModel.forward` reads a
//! C-contiguous uint8 array in place. Every output is a new numpy array that takes over a freshly
//! built Rust buffer without a further copy. Heavy calls release the GIL.
//!
//! Signatures follow one style: the object (mesh, cloud, path, grid) and, where there is one, the
//! task are positional; every option is keyword-only, in the order `normals, seed, partial,
//! view_seed, log` wherever these are shared. Errors: see [`errors`].

mod cnn;
mod convert;
mod dataset;
mod dataset_shards;
mod errors;
mod evaluation;
mod evaluation_parts;
mod geometry;
mod interrupt;
mod json;
mod pipeline;
mod quality;
mod synth;
mod vocabulary;
mod voxel;

use pyo3::prelude::*;

#[pymodule]
fn _affgrasp(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add("__version__", env!("CARGO_PKG_VERSION"))?;
    errors::register(m)?;
    vocabulary::register(m)?;
    geometry::register(m)?;
    voxel::register(m)?;
    synth::register(m)?;
    dataset::register(m)?;
    dataset_shards::register(m)?;
    quality::register(m)?;
    cnn::register(m)?;
    pipeline::register(m)?;
    evaluation::register(m)?;
    evaluation_parts::register(m)?;
    Ok(())
}
