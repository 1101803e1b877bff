//! Documents across the boundary: Rust values and JSON text as Python dicts and lists (through
//! Python's `json`, so that numbers and nulls arrive as `json.loads` gives them), and back.

use pyo3::prelude::*;
use serde::{Deserialize, Serialize};

/// `json.loads(text)`.
pub(crate) fn json_to_py<'py>(py: Python<'py>, text: &str) -> PyResult<Bound<'py, PyAny>> {
    py.import("json")?.call_method1("loads", (text,))
}

/// `value` as Python data.
pub(crate) fn to_py<'py, T: Serialize>(py: Python<'py>, value: &T) -> PyResult<Bound<'py, PyAny>> {
    json_to_py(py, &serde_json::to_string(value).expect("documents are plain data"))
}

/// Python data as `T`; a value that is not one is `bad(message)`, the message naming `what`.
pub(crate) fn from_py<T: for<'de> Deserialize<'de>>(
    py: Python<'_>,
    value: &Bound<'_, PyAny>,
    what: &str,
    bad: impl FnOnce(String) -> PyErr,
) -> PyResult<T> {
    let text: String = py.import("json")?.call_method1("dumps", (value,))?.extract()?;
    serde_json::from_str(&text).map_err(|e| bad(format!("{what}: {e}")))
}
