//! numpy arrays to lumen's buffers and back.

use std::borrow::Cow;

use lumen_centerline::{Centerline, CenterlineTree, Junction, Method};
use lumen_mesh::{first_where, Mesh};
use numpy::ndarray::{Array1, Array2, ArrayView2};
use numpy::{
    IntoPyArray, PyArray2, PyArrayMethods, PyReadonlyArray2, PyUntypedArray, PyUntypedArrayMethods,
};
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyList};
use rayon::prelude::*;

/// Rows of an `(n, 3)` view as `[T; 3]`, converted by `f`; one pass, in parallel when the
/// view is contiguous (no copy beyond this one into lumen's buffer).
fn rows<S: Copy + Sync, T: Send>(
    view: ArrayView2<'_, S>,
    f: impl Fn(usize, [S; 3]) -> Result<T, String> + Sync,
) -> Result<Vec<T>, String> {
    let in_order =
        || view.outer_iter().enumerate().map(|(i, r)| f(i, [r[0], r[1], r[2]])).collect();
    match view.as_slice() {
        Some(flat) => {
            let rows: Result<Vec<T>, String> = flat
                .par_chunks_exact(3)
                .enumerate()
                .map(|(i, c)| f(i, [c[0], c[1], c[2]]))
                .collect();
            // A parallel collect stops at whichever bad row it meets; the error names the
            // first, as a reader would.
            rows.or_else(|_| in_order())
        }
        None => in_order(),
    }
}

fn shape_of(array: &Bound<'_, PyUntypedArray>, what: &str) -> Result<(), String> {
    match array.shape() {
        [_, 3] => Ok(()),
        shape => Err(format!("{what} must be an array of shape (n, 3), not {shape:?}")),
    }
}

/// A `(vertices, faces)` pair borrowed from numpy, read-only while this lives; its
/// [`Views`] are read into a mesh without the GIL.
pub struct Borrowed<'py> {
    vertices: VertexArray<'py>,
    faces: FaceArray<'py>,
}

/// The arrays of a [`Borrowed`] pair, which other threads may read.
pub struct Views<'a> {
    vertices: VertexView<'a>,
    faces: FaceView<'a>,
}

enum VertexArray<'py> {
    F32(PyReadonlyArray2<'py, f32>),
    F64(PyReadonlyArray2<'py, f64>),
}

enum VertexView<'a> {
    F32(ArrayView2<'a, f32>),
    F64(ArrayView2<'a, f64>),
}

/// The face arrays of every integer dtype, borrowed and viewed.
macro_rules! face_types {
    ($($variant:ident: $t:ty),*) => {
        enum FaceArray<'py> { $($variant(PyReadonlyArray2<'py, $t>)),* }
        enum FaceView<'a> { $($variant(ArrayView2<'a, $t>)),* }

        fn borrow_faces<'py>(array: &Bound<'py, PyUntypedArray>) -> Option<FaceArray<'py>> {
            $(if let Ok(a) = array.cast::<PyArray2<$t>>() {
                return Some(FaceArray::$variant(a.readonly()));
            })*
            None
        }

        impl FaceArray<'_> {
            fn view(&self) -> FaceView<'_> {
                match self { $(FaceArray::$variant(a) => FaceView::$variant(a.as_array())),* }
            }
        }

        impl FaceView<'_> {
            /// Any integer dtype, any strides; an index that is negative or past u32 names
            /// its face (the range against the vertex count is [`Mesh::new`]'s check).
            /// uint32 and int32 in C order are read where they are (the topology's build
            /// checks what it reads twice there: another Python thread could write them).
            fn triangles(&self) -> Result<Cow<'_, [[u32; 3]]>, String> {
                match self {
                    FaceView::U32(v) => if let Some(t) = in_place(v) {
                        return Ok(Cow::Borrowed(t));
                    },
                    FaceView::I32(v) => if let Some(t) = in_place(v) {
                        // Non-negative int32 is uint32 bit for bit.
                        return match first_where(t, |t| t.iter().any(|&i| i < 0)) {
                            Some(f) => Err(index_triple(f, t[f]).err().unwrap_or_else(|| {
                                format!("face {f} changed while lumen read it")
                            })),
                            None => Ok(Cow::Borrowed(bytemuck::cast_slice(t))),
                        };
                    },
                    _ => {}
                }
                match self { $(FaceView::$variant(v) => rows(v.view(), index_triple).map(Cow::Owned)),* }
            }
        }
    };
}

face_types!(U32: u32, I64: i64, I32: i32, U64: u64, U16: u16, I16: i16, U8: u8, I8: i8);

fn index_triple<I: TryInto<u32> + Copy + std::fmt::Display>(
    face: usize,
    t: [I; 3],
) -> Result<[u32; 3], String> {
    let mut out = [0u32; 3];
    for (o, v) in out.iter_mut().zip(t) {
        *o = v.try_into().ok().filter(|&v| v < u32::MAX).ok_or_else(|| {
            format!("face {face} refers to vertex {v}, which is not a vertex index")
        })?;
    }
    Ok(out)
}

impl<'py> Borrowed<'py> {
    /// Borrows the pair, checking shapes and dtypes: vertices float32 (taken as they are) or
    /// float64 (rounded to float32, as every mesh reader does), faces of any integer dtype.
    pub fn new(
        vertices: &Bound<'py, PyUntypedArray>,
        faces: &Bound<'py, PyUntypedArray>,
    ) -> Result<Self, String> {
        shape_of(vertices, "vertices")?;
        shape_of(faces, "faces")?;
        let vertices = if let Ok(a) = vertices.cast::<PyArray2<f32>>() {
            VertexArray::F32(a.readonly())
        } else if let Ok(a) = vertices.cast::<PyArray2<f64>>() {
            VertexArray::F64(a.readonly())
        } else {
            return Err(format!(
                "vertices must be float32 or float64, not {}",
                dtype_name(vertices)
            ));
        };
        let Some(faces_array) = borrow_faces(faces) else {
            return Err(format!("faces must be an integer array, not {}", dtype_name(faces)));
        };
        Ok(Self { vertices, faces: faces_array })
    }

    /// Views of the arrays, for another thread.
    pub fn views(&self) -> Views<'_> {
        let vertices = match &self.vertices {
            VertexArray::F32(a) => VertexView::F32(a.as_array()),
            VertexArray::F64(a) => VertexView::F64(a.as_array()),
        };
        Views { vertices, faces: self.faces.view() }
    }
}

impl Views<'_> {
    /// Runs `f` on the mesh of the arrays, checked as every reader's meshes are. Arrays
    /// already in lumen's layout (float32 vertices, uint32 or int32 faces, C order;
    /// `_input.py` has made them aligned) are read where they are; any other is converted in
    /// one pass, in parallel on the current thread pool.
    pub fn with_mesh<R>(&self, f: impl FnOnce(&Mesh) -> R) -> Result<R, String> {
        let positions = match &self.vertices {
            VertexView::F32(v) => match in_place(v) {
                Some(p) => Cow::Borrowed(p),
                None => Cow::Owned(rows(v.view(), |_, p| Ok(p))?),
            },
            VertexView::F64(v) => Cow::Owned(rows(v.view(), |_, p| Ok(p.map(|c| c as f32)))?),
        };
        let triangles = self.faces.triangles()?;
        Mesh::with_borrowed(positions, triangles, f).map_err(|e| lumen_pipeline::message(&e))
    }
}

/// The rows of an `(n, 3)` view in C order, in place.
fn in_place<'a, T: bytemuck::Pod>(view: &ArrayView2<'a, T>) -> Option<&'a [[T; 3]]> {
    bytemuck::try_cast_slice(view.to_slice()?).ok()
}

fn dtype_name(array: &Bound<'_, PyUntypedArray>) -> String {
    array.dtype().str().map(|s| s.to_string()).unwrap_or_else(|_| "this dtype".into())
}

/// A mesh as `(vertices, faces)`: float32 `(n, 3)` and uint32 `(m, 3)`.
pub fn mesh_to_arrays<'py>(
    py: Python<'py>,
    mesh: Mesh,
) -> PyResult<(Bound<'py, PyAny>, Bound<'py, PyAny>)> {
    let (nv, nf) = (mesh.positions.len(), mesh.triangles.len());
    let flat_v: Vec<f32> = mesh.positions.into_vec().into_iter().flatten().collect();
    let flat_f: Vec<u32> = mesh.triangles.into_vec().into_iter().flatten().collect();
    let v = Array2::from_shape_vec((nv, 3), flat_v).expect("n by 3");
    let f = Array2::from_shape_vec((nf, 3), flat_f).expect("m by 3");
    Ok((v.into_pyarray(py).into_any(), f.into_pyarray(py).into_any()))
}

/// The per-point arrays of a tree, branch after branch, as the CSV's columns; the branches'
/// point ranges; the junctions; the method.
pub fn tree_to_dict<'py>(py: Python<'py>, tree: &CenterlineTree) -> PyResult<Bound<'py, PyDict>> {
    let n = tree.point_count();
    let d = PyDict::new(py);
    let per_point = |f: &dyn Fn(&Centerline) -> &[f64]| -> Vec<f64> {
        tree.branches.iter().flat_map(|cl| f(cl).iter().copied()).collect()
    };
    let triples = |f: &dyn Fn(&Centerline) -> &[[f64; 3]]| {
        let flat: Vec<f64> =
            tree.branches.iter().flat_map(|cl| f(cl).iter().flatten().copied()).collect();
        Array2::from_shape_vec((n, 3), flat).expect("n by 3")
    };
    d.set_item("points", triples(&|cl| &cl.points).into_pyarray(py))?;
    d.set_item("tangent", triples(&|cl| &cl.tangents).into_pyarray(py))?;
    d.set_item("radius", Array1::from(per_point(&|cl| &cl.radii)).into_pyarray(py))?;
    d.set_item(
        "section_radius",
        Array1::from(per_point(&|cl| &cl.section_radii)).into_pyarray(py),
    )?;
    d.set_item("section_area", Array1::from(per_point(&|cl| &cl.section_areas)).into_pyarray(py))?;
    d.set_item("arc_length", Array1::from(per_point(&|cl| &cl.arc_length)).into_pyarray(py))?;
    let geometry: Vec<_> = tree.branches.iter().map(|cl| cl.point_geometry()).collect();
    let curvature: Vec<f64> = geometry.iter().flat_map(|g| g.curvature.iter().copied()).collect();
    let torsion: Vec<f64> = geometry.iter().flat_map(|g| g.torsion.iter().copied()).collect();
    d.set_item("curvature", Array1::from(curvature).into_pyarray(py))?;
    d.set_item("torsion", Array1::from(torsion).into_pyarray(py))?;
    let mut branch = Vec::with_capacity(n);
    let mut parent = Vec::with_capacity(n);
    let mut starts = vec![0usize];
    for (b, (cl, p)) in tree.branches.iter().zip(&tree.parents).enumerate() {
        branch.extend(std::iter::repeat_n(b as i64, cl.len()));
        parent.extend(std::iter::repeat_n(p.map_or(-1, |p| p as i64), cl.len()));
        starts.push(starts[b] + cl.len());
    }
    d.set_item("branch", Array1::from(branch).into_pyarray(py))?;
    d.set_item("parent", Array1::from(parent).into_pyarray(py))?;
    d.set_item("starts", starts)?;
    let junctions = PyList::empty(py);
    for j in &tree.junctions {
        junctions.append((j.point, j.parent, j.children.clone()))?;
    }
    d.set_item("junctions", junctions)?;
    d.set_item("method", tree.branches.first().map_or("none", |cl| cl.method.name()))?;
    d.set_item("cycles_cut", tree.cycles_cut)?;
    d.set_item("open_ends", tree.open_ends.clone())?;
    Ok(d)
}

/// The inverse of [`tree_to_dict`], for the writers.
pub fn tree_from_dict(d: &Bound<'_, PyDict>) -> PyResult<CenterlineTree> {
    let get = |key: &str| -> PyResult<Bound<'_, PyAny>> {
        d.get_item(key)?.ok_or_else(|| pyo3::exceptions::PyKeyError::new_err(key.to_string()))
    };
    let column = |key: &str| -> PyResult<Vec<f64>> { get(key)?.extract() };
    let triples = |key: &str| -> PyResult<Vec<[f64; 3]>> { get(key)?.extract() };
    let points = triples("points")?;
    let tangents = triples("tangent")?;
    let radii = column("radius")?;
    let section_radii = column("section_radius")?;
    let section_areas = column("section_area")?;
    let arc_length = column("arc_length")?;
    let starts: Vec<usize> = get("starts")?.extract()?;
    let parents: Vec<i64> = get("branch_parents")?.extract()?;
    // An empty tree's method is "none": any method will do for no branches.
    let method = Method::from_name(&get("method")?.extract::<String>()?).unwrap_or(Method::Planar);
    let n = points.len();
    let lengths =
        [tangents.len(), radii.len(), section_radii.len(), section_areas.len(), arc_length.len()];
    let ordered = starts.first() == Some(&0)
        && starts.last() == Some(&n)
        && starts.windows(2).all(|w| w[0] <= w[1])
        && parents.len() + 1 == starts.len();
    if lengths.iter().any(|&l| l != n) || !ordered {
        return Err(pyo3::exceptions::PyValueError::new_err(
            "a centerline's arrays differ in length or its branch ranges do not cover them",
        ));
    }
    let branches = starts
        .windows(2)
        .map(|w| {
            let r = w[0]..w[1];
            Centerline {
                points: points[r.clone()].to_vec(),
                radii: radii[r.clone()].to_vec(),
                section_radii: section_radii[r.clone()].to_vec(),
                section_areas: section_areas[r.clone()].to_vec(),
                arc_length: arc_length[r.clone()].to_vec(),
                tangents: tangents[r].to_vec(),
                method,
            }
        })
        .collect();
    let junctions: Vec<([f64; 3], usize, Vec<usize>)> = get("junctions")?.extract()?;
    Ok(CenterlineTree {
        branches,
        parents: parents.iter().map(|&p| usize::try_from(p).ok()).collect(),
        junctions: junctions
            .into_iter()
            .map(|(point, parent, children)| Junction { point, parent, children })
            .collect(),
        cycles_cut: get("cycles_cut")?.extract()?,
        open_ends: get("open_ends")?.extract()?,
    })
}
