//! Rust errors as Python exceptions, chosen by the error's typed variant (never by its text).
//!
//! Every error of affgrasp's own is an `affgrasp.AffgraspError` (a `ValueError`), with one
//! subclass per domain. Three built-ins are used where Python users expect them: a missing file
//! is a `FileNotFoundError`, any other failed read or write an `OSError`, and an argument of the
//! wrong Python type (or an integer out of range for its parameter) is raised by PyO3 as a
//! `TypeError` (`OverflowError`). docs/python.md lists them.

use affgrasp_core::VocabularyError;
use affgrasp_geometry::GeometryError;
use affgrasp_voxel::VoxelError;
use pyo3::create_exception;
use pyo3::exceptions::{PyFileNotFoundError, PyOSError, PyValueError};
use pyo3::prelude::*;

create_exception!(affgrasp, AffgraspError, PyValueError, "Base class of every affgrasp error (a ValueError).");
create_exception!(affgrasp, GeometryInputError, AffgraspError, "A mesh or point cloud that cannot be used.");
create_exception!(affgrasp, VoxelGridError, AffgraspError, "A voxel grid, window or crop that cannot be built.");
create_exception!(affgrasp, SynthesisError, AffgraspError, "A procedural object that could not be generated.");
create_exception!(affgrasp, DatasetGenerationError, AffgraspError, "A dataset request that cannot be served.");
create_exception!(affgrasp, GraspQualityError, AffgraspError, "Contacts or parameters for which grasp quality is undefined.");
create_exception!(affgrasp, CnnModelError, AffgraspError, "A model file, card or input grid that the CNN engine cannot use.");
create_exception!(affgrasp, VocabularyInputError, AffgraspError, "An unknown class, task, label or orientation bin.");
create_exception!(
    affgrasp,
    PipelineError,
    AffgraspError,
    "A pipeline that cannot be loaded or configured, or a stage that failed on usable input."
);

create_exception!(
    affgrasp,
    EvaluationError,
    AffgraspError,
    "An evaluation or benchmark that cannot run: bad settings, a malformed mesh manifest, a plot that cannot be drawn."
);

create_exception!(
    affgrasp,
    BatchJobError,
    AffgraspError,
    "A batch that cannot run: an input that names no object, a task or seed list that cannot be read, an unwritable Parquet file."
);

pub(crate) fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    let py = m.py();
    m.add("AffgraspError", py.get_type::<AffgraspError>())?;
    m.add("GeometryInputError", py.get_type::<GeometryInputError>())?;
    m.add("VoxelGridError", py.get_type::<VoxelGridError>())?;
    m.add("VocabularyInputError", py.get_type::<VocabularyInputError>())?;
    m.add("SynthesisError", py.get_type::<SynthesisError>())?;
    m.add("CnnModelError", py.get_type::<CnnModelError>())?;
    m.add("GraspQualityError", py.get_type::<GraspQualityError>())?;
    m.add("DatasetGenerationError", py.get_type::<DatasetGenerationError>())?;
    m.add("PipelineError", py.get_type::<PipelineError>())?;
    m.add("EvaluationError", py.get_type::<EvaluationError>())?;
    m.add("BatchJobError", py.get_type::<BatchJobError>())?;
    Ok(())
}

/// Converts a library error into the matching Python exception.
pub(crate) trait IntoPyErr {
    fn into_py_err(self) -> PyErr;
}

/// `FileNotFoundError` for a missing file, `OSError` for any other I/O failure.
fn io_error(source: &std::io::Error, message: String) -> PyErr {
    if source.kind() == std::io::ErrorKind::NotFound {
        PyFileNotFoundError::new_err(message)
    } else {
        PyOSError::new_err(message)
    }
}

impl IntoPyErr for GeometryError {
    fn into_py_err(self) -> PyErr {
        match &self {
            GeometryError::Io { source, .. } => io_error(source, self.to_string()),
            _ => GeometryInputError::new_err(self.to_string()),
        }
    }
}

impl IntoPyErr for VoxelError {
    fn into_py_err(self) -> PyErr {
        match self {
            VoxelError::Geometry(g) => g.into_py_err(),
            other => VoxelGridError::new_err(other.to_string()),
        }
    }
}

impl IntoPyErr for VocabularyError {
    fn into_py_err(self) -> PyErr {
        VocabularyInputError::new_err(self.to_string())
    }
}

impl IntoPyErr for affgrasp_cnn::CnnError {
    fn into_py_err(self) -> PyErr {
        match &self {
            affgrasp_cnn::CnnError::Io { source, .. } => io_error(source, self.to_string()),
            _ => CnnModelError::new_err(self.to_string()),
        }
    }
}

/// Input problems keep their domain's exception (bad observed points are a `GeometryInputError`
/// whichever stage found them, an unwritable log an `OSError`); everything else is a
/// `PipelineError`.
impl IntoPyErr for affgrasp_pipeline::PipelineError {
    fn into_py_err(self) -> PyErr {
        use affgrasp_pipeline::PipelineError as E;
        match self {
            E::Geometry(g) => g.into_py_err(),
            E::Voxel(v) => v.into_py_err(),
            E::Points { .. } | E::PartialViewOfCloud { .. } => GeometryInputError::new_err(self.to_string()),
            E::Model { source: affgrasp_cnn::CnnError::Io { ref source, .. }, .. } => io_error(source, self.to_string()),
            E::Model { .. } => CnnModelError::new_err(self.to_string()),
            E::Cnn(c) => c.into_py_err(),
            E::Log(affgrasp_log::LogError::Io { ref source, .. }) => io_error(source, self.to_string()),
            other => PipelineError::new_err(other.to_string()),
        }
    }
}

/// The stages' errors keep their own exceptions (a pipeline error as above, an unreadable model
/// card a `CnnModelError` or `FileNotFoundError`, an unwritable report an `OSError`, a generator
/// or dataset failure a `SynthesisError` / `DatasetGenerationError`); the evaluation's own
/// problems, and the planner's, detector's and constraints' failures inside a benchmark, are an
/// `EvaluationError`.
impl IntoPyErr for affgrasp_eval::EvalError {
    fn into_py_err(self) -> PyErr {
        use affgrasp_eval::EvalError as E;
        match self {
            E::Pipeline(p) => p.into_py_err(),
            E::Geometry(g) => g.into_py_err(),
            E::Voxel(v) => v.into_py_err(),
            E::Vocabulary(v) => v.into_py_err(),
            E::Model { source: affgrasp_cnn::CnnError::Io { ref source, .. }, .. } => io_error(source, self.to_string()),
            E::Model { .. } => CnnModelError::new_err(self.to_string()),
            E::Write { ref source, .. } | E::PlotWrite { ref source, .. } => io_error(source, self.to_string()),
            E::Synth(_) => SynthesisError::new_err(self.to_string()),
            E::Dataset(_) => DatasetGenerationError::new_err(self.to_string()),
            other => EvaluationError::new_err(other.to_string()),
        }
    }
}

/// A manifest's errors keep the evaluation's exceptions, an unreadable or unwritable file is an
/// `OSError` (`FileNotFoundError`); the rest is a `BatchJobError`.
impl IntoPyErr for affgrasp_batch::BatchError {
    fn into_py_err(self) -> PyErr {
        use affgrasp_batch::BatchError as E;
        match self {
            E::Eval(e) => e.into_py_err(),
            E::Io { ref source, .. } => io_error(source, self.to_string()),
            other => BatchJobError::new_err(other.to_string()),
        }
    }
}

/// An unwritable folder or file is an `OSError`; the rest a `DatasetGenerationError`.
impl IntoPyErr for affgrasp_dataset::DatasetError {
    fn into_py_err(self) -> PyErr {
        match &self {
            affgrasp_dataset::DatasetError::Io { source, .. } => io_error(source, self.to_string()),
            _ => DatasetGenerationError::new_err(self.to_string()),
        }
    }
}

/// `result.map_err(IntoPyErr::into_py_err)` for short.
pub(crate) trait OrPyErr<T> {
    fn py_err(self) -> PyResult<T>;
}

impl<T, E: IntoPyErr> OrPyErr<T> for Result<T, E> {
    fn py_err(self) -> PyResult<T> {
        self.map_err(IntoPyErr::into_py_err)
    }
}
