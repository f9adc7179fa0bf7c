//! The native module `lumen._lumen` of the Python package `lumen` (python/).
//!
//! Each function takes the GIL only to read its arguments and build its result: the work
//! runs with the GIL released, on the thread pool the call asks for, and a panic comes back
//! as `lumen.LumenError` instead of crossing into Python. The Python layer (python/lumen/)
//! turns meshes of every kind into `(vertices, faces)` arrays and wraps the results.

// Big buffers on huge pages, as the CLI has them (lumen_mesh::HugePages).
#[global_allocator]
static ALLOCATOR: lumen_mesh::HugePages = lumen_mesh::HugePages;

mod arrays;
mod errors;
mod options;
mod threads;

use std::path::PathBuf;

use lumen_io::{summary, write_tree, InputCounts};
use lumen_pipeline::{extract, read_input, CheckReport, Extraction};
use lumen_volume::Frame;
use numpy::PyUntypedArray;
use pyo3::prelude::*;
use pyo3::types::PyDict;

use arrays::{mesh_to_arrays, tree_from_dict, tree_to_dict, Borrowed};
use errors::{detached, mesh_error, PyErrLater};

/// The message `lumen` prints for a file: `reading PATH: ...`.
fn about(doing: &str, path: &std::path::Path, e: &lumen_pipeline::PipelineError) -> PyErrLater {
    PyErrLater::Input(format!("{doing} {}: {}", path.display(), lumen_pipeline::message(e)))
}

/// What one extraction hands back to Python.
struct Done {
    extraction: Extraction,
    input: InputCounts,
}

fn result<'py>(py: Python<'py>, done: Done) -> PyResult<Bound<'py, PyDict>> {
    let Done { extraction: e, input } = done;
    let d = tree_to_dict(py, &e.tree)?;
    d.set_item("summary", summary(&e.tree, &input).to_string())?;
    d.set_item("input", (input.vertices, input.triangles, input.frame))?;
    let notes = e.notes();
    d.set_item("notes", notes)?;
    d.set_item("handles", e.handles)?;
    Ok(d)
}

/// Extracts the centerline of a mesh or volume file.
#[pyfunction]
fn extract_path<'py>(
    py: Python<'py>,
    path: PathBuf,
    options: &Bound<'py, PyDict>,
) -> PyResult<Bound<'py, PyDict>> {
    let o = options::from_dict(py, options)?;
    let done = detached(py, move || {
        threads::run(o.threads, || -> Result<Done, PyErrLater> {
            let read = read_input(&path, &o.volume).map_err(|e| about("reading", &path, &e))?;
            let input = InputCounts::of(&read.mesh, read.frame.map(|f| f.name()));
            let extraction =
                extract(&read.mesh, &o.extract).map_err(|e| about("extracting", &path, &e))?;
            Ok(Done { extraction, input })
        })
        .map_err(PyErrLater::Input)?
    })?;
    result(py, done)
}

/// Extracts the centerline of `(vertices, faces)` arrays.
#[pyfunction]
fn extract_arrays<'py>(
    py: Python<'py>,
    vertices: &Bound<'py, PyUntypedArray>,
    faces: &Bound<'py, PyUntypedArray>,
    options: &Bound<'py, PyDict>,
) -> PyResult<Bound<'py, PyDict>> {
    let o = options::from_dict(py, options)?;
    if o.volume.any() {
        return Err(mesh_error(py, "label, iso, frame and smooth are for volume files".into()));
    }
    let borrowed = Borrowed::new(vertices, faces).map_err(|m| mesh_error(py, m))?;
    let views = borrowed.views();
    // The arrays are read, converted and extracted without the GIL, on the pool asked for.
    let done = detached(py, move || {
        threads::run(o.threads, || {
            views.with_mesh(|mesh| -> Result<Done, PyErrLater> {
                let input = InputCounts::of(mesh, None);
                Ok(Done { extraction: extract(mesh, &o.extract)?, input })
            })
        })
        .and_then(|r| r)
        .map_err(PyErrLater::Input)?
    })?;
    result(py, done)
}

/// Reads a mesh file, or meshes a volume file, as `(vertices, faces, frame)`.
#[pyfunction]
fn read_mesh<'py>(
    py: Python<'py>,
    path: PathBuf,
    options: &Bound<'py, PyDict>,
) -> PyResult<(Bound<'py, PyAny>, Bound<'py, PyAny>, Option<&'static str>)> {
    let o = options::from_dict(py, options)?;
    let input = detached(py, move || {
        threads::run(o.threads, || {
            read_input(&path, &o.volume).map_err(|e| about("reading", &path, &e))
        })
        .map_err(PyErrLater::Input)?
    })?;
    let frame = input.frame.map(|f| f.name());
    let (v, f) = mesh_to_arrays(py, input.mesh)?;
    Ok((v, f, frame))
}

/// `lumen check --json`'s document for a file, as a JSON string.
#[pyfunction]
fn check_path(py: Python<'_>, path: PathBuf, options: &Bound<'_, PyDict>) -> PyResult<String> {
    let o = options::from_dict(py, options)?;
    let file = path.display().to_string();
    detached(py, move || {
        let read = read_input(&path, &o.volume).map_err(|e| about("reading", &path, &e))?;
        Ok(CheckReport::of(&read.mesh)?.to_json(Some(&file)).to_string())
    })
}

/// `lumen check --json`'s document for `(vertices, faces)` arrays, as a JSON string.
#[pyfunction]
fn check_arrays(
    py: Python<'_>,
    vertices: &Bound<'_, PyUntypedArray>,
    faces: &Bound<'_, PyUntypedArray>,
) -> PyResult<String> {
    let borrowed = Borrowed::new(vertices, faces).map_err(|m| mesh_error(py, m))?;
    let views = borrowed.views();
    detached(py, move || {
        views
            .with_mesh(|mesh| Ok(CheckReport::of(mesh)?.to_json(None).to_string()))
            .map_err(PyErrLater::Input)?
    })
}

/// Writes a centerline (the dict `extract_*` returned, with `branch_parents`) to `path`,
/// in the format its extension names, atomically.
#[pyfunction]
#[pyo3(signature = (path, data, vertices, triangles, frame=None))]
fn write_centerline(
    py: Python<'_>,
    path: PathBuf,
    data: &Bound<'_, PyDict>,
    vertices: usize,
    triangles: usize,
    frame: Option<String>,
) -> PyResult<()> {
    let tree = tree_from_dict(data)?;
    let frame = match frame {
        None => None,
        Some(f) => match Frame::from_name(&f) {
            Some(f) => Some(f.name()),
            None => return Err(mesh_error(py, format!("frame `{f}`: RAS or LPS"))),
        },
    };
    let input = InputCounts { vertices, triangles, frame };
    detached(py, move || Ok(write_tree(&path, &tree, &input)?))
}

/// Each branch's true points, radii and parent (-1 for the root).
type TruthRows = Vec<(Vec<[f64; 3]>, Vec<f64>, i64)>;

/// lumen-synth's tubes: `(vertices, faces, truth)`, the truth a list of `(points, radii,
/// parent)` per branch.
#[pyfunction]
#[pyo3(signature = (kind, triangles, seed, closed=false))]
fn synth<'py>(
    py: Python<'py>,
    kind: &str,
    triangles: usize,
    seed: u64,
    closed: bool,
) -> PyResult<(Bound<'py, PyAny>, Bound<'py, PyAny>, TruthRows)> {
    use lumen_synth::{
        closed_colon, colon, irregular_helix, y_bifurcation, ColonParams, HelixParams, YParams,
    };
    let kind = kind.to_string();
    let made = detached(py, move || {
        let single = |t: lumen_synth::Tube| (t.mesh, vec![(t.truth.points, t.truth.radii, -1)]);
        let err = |e: lumen_synth::SynthError| PyErrLater::Input(e.to_string());
        Ok(match kind.as_str() {
            "helix" => {
                let p = HelixParams { triangles, seed, ..HelixParams::default() };
                single(irregular_helix(&p).map_err(err)?)
            }
            "colon" => {
                let p = ColonParams { triangles, seed, ..ColonParams::default() };
                single(if closed { closed_colon(&p) } else { colon(&p) }.map_err(err)?)
            }
            "y" => {
                let p = YParams { triangles, seed, closed, ..YParams::default() };
                let t = y_bifurcation(&p).map_err(err)?;
                let parents = t.parents.iter().map(|p| p.map_or(-1, |p| p as i64));
                let truth = t.branches.into_iter().zip(parents);
                (t.mesh, truth.map(|(b, p)| (b.points, b.radii, p)).collect())
            }
            other => return Err(PyErrLater::Input(format!("`{other}`: helix, colon or y"))),
        })
    })?;
    let (v, f) = mesh_to_arrays(py, made.0)?;
    Ok((v, f, made.1))
}

/// `NAME_centerline.EXT` for `path`, the name `lumen extract --out-dir` gives its output.
#[pyfunction]
fn output_name(path: PathBuf, ext: &str) -> String {
    lumen_pipeline::output_name(&path, ext).to_string_lossy().into_owned()
}

/// Makes later calls without `threads=` use this many threads (`None`: one per core).
#[pyfunction]
#[pyo3(signature = (threads=None))]
fn set_num_threads(py: Python<'_>, threads: Option<usize>) -> PyResult<()> {
    if threads == Some(0) {
        return Err(mesh_error(py, "threads: at least 1".into()));
    }
    threads::set_default(threads).map_err(|e| errors::lumen_error(py, e))
}

/// Raises a Rust panic inside the native code, to test that it comes back as `LumenError`.
#[pyfunction]
fn _panic_for_test(py: Python<'_>) -> PyResult<()> {
    detached(py, || -> Result<(), PyErrLater> { panic!("a deliberate panic") })
}

/// Where the mesh lumen reads from these arrays keeps its positions and triangles: the
/// arrays' own addresses when they are read in place.
#[pyfunction]
fn _mesh_addresses_for_test(
    py: Python<'_>,
    vertices: &Bound<'_, PyUntypedArray>,
    faces: &Bound<'_, PyUntypedArray>,
) -> PyResult<(usize, usize)> {
    let borrowed = Borrowed::new(vertices, faces).map_err(|m| mesh_error(py, m))?;
    let views = borrowed.views();
    detached(py, move || {
        views
            .with_mesh(|m| (m.positions.as_ptr() as usize, m.triangles.as_ptr() as usize))
            .map_err(PyErrLater::Input)
    })
}

#[pymodule]
fn _lumen(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add("__version__", env!("CARGO_PKG_VERSION"))?;
    m.add_function(wrap_pyfunction!(extract_path, m)?)?;
    m.add_function(wrap_pyfunction!(extract_arrays, m)?)?;
    m.add_function(wrap_pyfunction!(read_mesh, m)?)?;
    m.add_function(wrap_pyfunction!(check_path, m)?)?;
    m.add_function(wrap_pyfunction!(check_arrays, m)?)?;
    m.add_function(wrap_pyfunction!(write_centerline, m)?)?;
    m.add_function(wrap_pyfunction!(synth, m)?)?;
    m.add_function(wrap_pyfunction!(set_num_threads, m)?)?;
    m.add_function(wrap_pyfunction!(output_name, m)?)?;
    m.add_function(wrap_pyfunction!(_mesh_addresses_for_test, m)?)?;
    m.add_function(wrap_pyfunction!(_panic_for_test, m)?)?;
    Ok(())
}
