//! The vocabulary of `affgrasp_core` as module constants: `CLASSES`, `TASKS`,
//! `SYMMETRIC_CLASSES`, `ORIENTATION_BIN_COUNT`, and the type aliases `Task` and `ObjectClass`
//! built from the same lists, so that the stub's `Literal[...]` can be checked against them.
//! Training code reads its labels from here.

use affgrasp_core::{ObjectClass, OrientationBin, Task};
use pyo3::prelude::*;
use pyo3::types::PyTuple;

pub(crate) fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    let py = m.py();
    let classes: Vec<&str> = ObjectClass::ALL.iter().map(|c| c.name()).collect();
    let tasks: Vec<&str> = Task::ALL.iter().map(|t| t.name()).collect();
    let symmetric: Vec<&str> = ObjectClass::ALL.iter().filter(|c| c.is_rotationally_symmetric()).map(|c| c.name()).collect();
    m.add("Task", literal_union(py, &tasks)?)?;
    m.add("ObjectClass", literal_union(py, &classes)?)?;
    m.add("CLASSES", classes)?;
    m.add("TASKS", tasks)?;
    m.add("SYMMETRIC_CLASSES", symmetric)?;
    m.add("ORIENTATION_BIN_COUNT", OrientationBin::COUNT)?;
    Ok(())
}

/// `Union[Literal[a], Literal[b], ...]`: what a type checker reads `Literal[a, b, ...]` as (and
/// what `mypy.stubtest` compares the stub's alias with); `typing.get_args` of each member gives
/// the names.
fn literal_union<'py>(py: Python<'py>, names: &[&str]) -> PyResult<Bound<'py, PyAny>> {
    let typing = py.import("typing")?;
    let literal = typing.getattr("Literal")?;
    let members = names.iter().map(|n| literal.get_item(*n)).collect::<PyResult<Vec<_>>>()?;
    typing.getattr("Union")?.get_item(PyTuple::new(py, members)?)
}
