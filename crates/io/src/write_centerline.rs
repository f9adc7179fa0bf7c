//! Centerline writers: CSV, PLY polyline and JSON with a summary.

use std::io::{self, Write};
use std::path::Path;

use lumen_centerline::Centerline;

use crate::atomic::write_atomic;
use crate::IoError;

/// How [`write_centerline_to`] encodes a centerline.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
#[non_exhaustive]
pub enum CenterlineFormat {
    /// `x,y,z,radius,arc_length,section_radius,tx,ty,tz,branch,parent`, one row per point
    /// from inlet to outlet, branch after branch (the first five columns never change; later
    /// ones are only ever appended). `parent` is the branch a branch leaves from, -1 for a
    /// root: a single tube is branch 0 with parent -1, and so is each piece of a mesh in
    /// several pieces.
    Csv,
    /// ASCII PLY: `double x y z radius section_radius` and `int branch` vertices, and an
    /// `edge` element joining neighbours within a branch.
    Ply,
    /// JSON: the first branch's `points`, `radii`, `section_radii`, `arc_length`,
    /// `tangents`; `branches`, each with those and its `parent`; and a `summary`.
    Json,
    /// SWC, the neuron-tracing tree format: `id type x y z radius parent` per point, ids from
    /// 1, each point's parent the one before it, -1 at each branch's first point; type 0
    /// (undefined), radius the inscribed radius.
    Swc,
    /// Wavefront OBJ: `v` per point and one `l` polyline per branch.
    Obj,
}

impl CenterlineFormat {
    /// The format named by a path's extension (`.csv`, `.ply`, `.json`, `.swc`, `.obj`, any
    /// case).
    pub fn from_path(path: &Path) -> Option<Self> {
        let ext = path.extension()?.to_str()?;
        [
            ("csv", Self::Csv),
            ("ply", Self::Ply),
            ("json", Self::Json),
            ("swc", Self::Swc),
            ("obj", Self::Obj),
        ]
        .into_iter()
        .find(|(name, _)| ext.eq_ignore_ascii_case(name))
        .map(|(_, format)| format)
    }
}

/// The size of the mesh a centerline came from, recorded in the JSON summary.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct InputCounts {
    /// Vertices of the input mesh.
    pub vertices: usize,
    /// Triangles of the input mesh.
    pub triangles: usize,
}

/// Writes a centerline to `path` atomically, in the format its extension names.
pub fn write_centerline(path: &Path, cl: &Centerline, input: &InputCounts) -> Result<(), IoError> {
    write_centerlines(path, std::slice::from_ref(cl), input)
}

/// Writes centerlines, one branch each, all roots (the pieces of a mesh in several pieces),
/// to `path` atomically, in the format its extension names.
pub fn write_centerlines(
    path: &Path,
    branches: &[Centerline],
    input: &InputCounts,
) -> Result<(), IoError> {
    let format = CenterlineFormat::from_path(path)
        .ok_or_else(|| IoError::UnknownFormat { path: path.into() })?;
    write_atomic(path, |w| write_centerlines_to(w, format, branches, input))
}

/// Writes a centerline to any writer.
pub fn write_centerline_to(
    w: &mut dyn Write,
    format: CenterlineFormat,
    cl: &Centerline,
    input: &InputCounts,
) -> io::Result<()> {
    write_centerlines_to(w, format, std::slice::from_ref(cl), input)
}

/// Writes centerlines (branches, all roots) to any writer.
pub fn write_centerlines_to(
    w: &mut dyn Write,
    format: CenterlineFormat,
    branches: &[Centerline],
    input: &InputCounts,
) -> io::Result<()> {
    for cl in branches {
        let n = cl.points.len();
        let lengths =
            [cl.radii.len(), cl.section_radii.len(), cl.arc_length.len(), cl.tangents.len()];
        if lengths.iter().any(|&l| l != n) {
            let message = "centerline buffers differ in length";
            return Err(io::Error::new(io::ErrorKind::InvalidInput, message));
        }
    }
    match format {
        CenterlineFormat::Csv => csv(w, branches),
        CenterlineFormat::Ply => ply(w, branches),
        CenterlineFormat::Json => json(w, branches, input),
        CenterlineFormat::Swc => swc(w, branches),
        CenterlineFormat::Obj => obj(w, branches),
    }
}

fn swc(w: &mut dyn Write, branches: &[Centerline]) -> io::Result<()> {
    writeln!(w, "# lumen centerline: id type x y z radius parent")?;
    let mut id = 0usize;
    for cl in branches {
        for (i, ([x, y, z], r)) in cl.points.iter().zip(&cl.radii).enumerate() {
            id += 1;
            let parent = if i == 0 { -1 } else { id as i64 - 1 };
            writeln!(w, "{id} 0 {x} {y} {z} {r} {parent}")?;
        }
    }
    Ok(())
}

fn obj(w: &mut dyn Write, branches: &[Centerline]) -> io::Result<()> {
    writeln!(w, "# lumen centerline, one polyline per branch")?;
    for cl in branches {
        for [x, y, z] in &cl.points {
            writeln!(w, "v {x} {y} {z}")?;
        }
    }
    let mut first = 1;
    for cl in branches {
        if cl.len() >= 2 {
            let ids: Vec<String> = (first..first + cl.len()).map(|i| i.to_string()).collect();
            writeln!(w, "l {}", ids.join(" "))?;
        }
        first += cl.len();
    }
    Ok(())
}

/// The parent of every branch written: they are all roots until trees come.
const ROOT: i64 = -1;

fn csv(w: &mut dyn Write, branches: &[Centerline]) -> io::Result<()> {
    writeln!(w, "x,y,z,radius,arc_length,section_radius,tx,ty,tz,branch,parent")?;
    for (b, cl) in branches.iter().enumerate() {
        for i in 0..cl.len() {
            let ([x, y, z], [tx, ty, tz]) = (cl.points[i], cl.tangents[i]);
            let (r, s, q) = (cl.radii[i], cl.arc_length[i], cl.section_radii[i]);
            writeln!(w, "{x},{y},{z},{r},{s},{q},{tx},{ty},{tz},{b},{ROOT}")?;
        }
    }
    Ok(())
}

fn ply(w: &mut dyn Write, branches: &[Centerline]) -> io::Result<()> {
    let n: usize = branches.iter().map(|cl| cl.len()).sum();
    let edges: usize = branches.iter().map(|cl| cl.len().saturating_sub(1)).sum();
    let method = branches.first().map_or("none", |cl| cl.method.name());
    write!(
        w,
        "ply\nformat ascii 1.0\ncomment lumen centerline, method {method}\nelement vertex {n}\n\
property double x\nproperty double y\nproperty double z\nproperty double radius\n\
property double section_radius\nproperty int branch\n\
element edge {edges}\nproperty int vertex1\nproperty int vertex2\nend_header\n",
    )?;
    for (b, cl) in branches.iter().enumerate() {
        for (([x, y, z], r), q) in cl.points.iter().zip(&cl.radii).zip(&cl.section_radii) {
            writeln!(w, "{x} {y} {z} {r} {q} {b}")?;
        }
    }
    let mut first = 0;
    for cl in branches {
        for i in first + 1..first + cl.len() {
            writeln!(w, "{} {i}", i - 1)?;
        }
        first += cl.len();
    }
    Ok(())
}

fn json(w: &mut dyn Write, branches: &[Centerline], input: &InputCounts) -> io::Result<()> {
    let arrays = |cl: &Centerline| {
        serde_json::json!({
            "points": cl.points,
            "radii": cl.radii,
            "section_radii": cl.section_radii,
            "arc_length": cl.arc_length,
            "tangents": cl.tangents,
            "parent": ROOT,
        })
    };
    let mut value = branches.first().map_or(serde_json::json!({}), arrays);
    value.as_object_mut().expect("an object").remove("parent");
    value["branches"] = branches.iter().map(arrays).collect();
    value["summary"] = serde_json::json!({
        "length": branches.iter().map(Centerline::length).sum::<f64>(),
        "point_count": branches.iter().map(Centerline::len).sum::<usize>(),
        "branch_count": branches.len(),
        "method": branches.first().map_or("none", |cl| cl.method.name()),
        "input": { "vertices": input.vertices, "triangles": input.triangles },
    });
    serde_json::to_writer_pretty(&mut *w, &value)?;
    writeln!(w)
}
