//! The compiled core of the `affgrasp` Python package (`affgrasp._affgrasp`).
//!
//! Arrays cross the boundary without copies where numpy allows: inputs are read in place as
//! C-contiguous views, outputs hand their Rust buffers to numpy. Heavy calls release the GIL.

mod cnn;
mod convert;
mod dataset;
mod errors;
mod geometry;
mod pipeline;
mod quality;
mod synth;
mod voxel;

use pyo3::prelude::*;

#[pymodule]
fn _affgrasp(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add("__version__", env!("CARGO_PKG_VERSION"))?;
    errors::register(m)?;
    geometry::register(m)?;
    voxel::register(m)?;
    synth::register(m)?;
    dataset::register(m)?;
    quality::register(m)?;
    cnn::register(m)?;
    pipeline::register(m)?;
    Ok(())
}
