//! Rust errors and panics as the Python package's exceptions.

use std::panic::{catch_unwind, AssertUnwindSafe};

use pyo3::prelude::*;

/// `lumen.errors.MeshError` (a `LumenError` and a `ValueError`): bad input, with lumen's
/// message.
pub fn mesh_error(py: Python<'_>, message: String) -> PyErr {
    raise(py, "MeshError", message)
}

/// `lumen.errors.LumenError`: something that is lumen's fault.
pub fn lumen_error(py: Python<'_>, message: String) -> PyErr {
    raise(py, "LumenError", message)
}

fn raise(py: Python<'_>, class: &str, message: String) -> PyErr {
    // The classes live in Python, for their two bases; a failure to find them is itself
    // an error worth seeing.
    match py.import("lumen.errors").and_then(|m| m.getattr(class)) {
        Ok(class) => match class.call1((message,)) {
            Ok(value) => PyErr::from_value(value),
            Err(e) => e,
        },
        Err(e) => e,
    }
}

/// Runs `work` with the GIL released, a panic caught and raised as `LumenError`.
pub fn detached<T: Send>(
    py: Python<'_>,
    work: impl FnOnce() -> Result<T, PyErrLater> + Send,
) -> PyResult<T> {
    let outcome = py.detach(|| catch_unwind(AssertUnwindSafe(work)));
    match outcome {
        Ok(Ok(value)) => Ok(value),
        Ok(Err(PyErrLater::Input(message))) => Err(mesh_error(py, message)),
        Err(panic) => {
            let what = panic
                .downcast_ref::<&str>()
                .map(|s| s.to_string())
                .or_else(|| panic.downcast_ref::<String>().cloned())
                .unwrap_or_else(|| "a panic".into());
            Err(lumen_error(
                py,
                format!("internal error, a bug in lumen (please report it with the input): {what}"),
            ))
        }
    }
}

/// An error made without the GIL, raised once it is held again.
pub enum PyErrLater {
    /// Bad input: `MeshError` with this message.
    Input(String),
}

impl From<lumen_pipeline::PipelineError> for PyErrLater {
    fn from(e: lumen_pipeline::PipelineError) -> Self {
        Self::Input(lumen_pipeline::message(&e))
    }
}

impl From<lumen_io::IoError> for PyErrLater {
    fn from(e: lumen_io::IoError) -> Self {
        Self::Input(lumen_pipeline::message(&e))
    }
}
