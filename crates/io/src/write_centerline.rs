//! Centerline writers: CSV, PLY polyline and JSON with a summary.

use std::io::{self, Write};
use std::path::Path;

use lumen_centerline::{Centerline, CenterlineTree};

use crate::atomic::write_atomic;
use crate::decimal::push_f64;
use crate::IoError;

/// How [`write_centerline_to`] encodes a centerline.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
#[non_exhaustive]
pub enum CenterlineFormat {
    /// `x,y,z,radius,arc_length,section_radius,tx,ty,tz,branch,parent,curvature,torsion,section_area`,
    /// one row per point from inlet to outlet, branch after branch (the first five columns never
    /// change; later ones are only ever appended). `parent` is the branch a branch leaves from, -1 for a
    /// root: a single tube is branch 0 with parent -1, and so is each piece of a mesh in
    /// several pieces.
    Csv,
    /// ASCII PLY: `double x y z radius section_radius` and `int branch` vertices, and an
    /// `edge` element joining neighbours within a branch and each parent's last point to its
    /// children's first (the same junction point).
    Ply,
    /// JSON: the first branch's `points`, `radii`, `section_radii`, `arc_length`,
    /// `tangents`; `branches`, each with those and its `parent`; `junctions`, each with its
    /// `point`, `parent` and `children`; and a `summary`.
    Json,
    /// SWC, the neuron-tracing tree format: `id type x y z radius parent` per point, ids from
    /// 1, each point's parent the one before it, -1 at a root's first point; a child branch's
    /// first point is its junction, already written as its parent's last, so it is left out
    /// and its second point's parent is that one. Type 0 (undefined), radius the inscribed
    /// radius.
    Swc,
    /// Wavefront OBJ: `v` per point and one `l` polyline per branch.
    Obj,
    /// VTK XML PolyData (ASCII), one line cell per branch, with the arrays VMTK's scripts
    /// read: point data `MaximumInscribedSphereRadius`, `SectionRadius`, `SectionArea`, `Abscissas`,
    /// `FrenetTangent`, `Curvature`, `Torsion`; cell data `CenterlineIds`, `ParentIds`,
    /// `Length`, `Tortuosity`.
    Vtp,
    /// 3D Slicer markups (`.mrk.json`): one `Curve` per branch, its control points the
    /// centerline's points, with a `Radius` measurement per point. Written as `LPS`, the
    /// system Slicer saves models in, with the mesh's coordinates unchanged.
    Markups,
}

impl CenterlineFormat {
    /// The format named by a path's extension (`.csv`, `.ply`, `.json`, `.swc`, `.obj`,
    /// `.vtp`, `.mrk.json`, any case).
    pub fn from_path(path: &Path) -> Option<Self> {
        let name = path.file_name()?.to_str()?.to_ascii_lowercase();
        if name.ends_with(".mrk.json") {
            return Some(Self::Markups);
        }
        let ext = path.extension()?.to_str()?;
        [
            ("csv", Self::Csv),
            ("ply", Self::Ply),
            ("json", Self::Json),
            ("swc", Self::Swc),
            ("obj", Self::Obj),
            ("vtp", Self::Vtp),
        ]
        .into_iter()
        .find(|(name, _)| ext.eq_ignore_ascii_case(name))
        .map(|(_, format)| format)
    }
}

/// The mesh a centerline came from, recorded in the JSON summary: its size, and the world
/// frame of its coordinates when it is a volume's surface.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct InputCounts {
    /// Vertices of the input mesh.
    pub vertices: usize,
    /// Triangles of the input mesh.
    pub triangles: usize,
    /// `"RAS"` or `"LPS"` for a volume's surface; `None` for a mesh, whose frame the file does
    /// not say (JSON and VTP then name none, and Slicer markups say LPS, the frame Slicer
    /// saves models in).
    pub frame: Option<&'static str>,
}

impl InputCounts {
    /// The counts of `mesh`, whose coordinates are in `frame` (`"RAS"`, `"LPS"` or `None`).
    pub fn of(mesh: &lumen_mesh::Mesh, frame: Option<&'static str>) -> Self {
        Self { vertices: mesh.vertex_count(), triangles: mesh.face_count(), frame }
    }
}

/// Writes a centerline to `path` atomically, in the format its extension names.
pub fn write_centerline(path: &Path, cl: &Centerline, input: &InputCounts) -> Result<(), IoError> {
    write_tree(path, &CenterlineTree::single(cl.clone()), input)
}

/// Writes a centerline tree (or forest) to `path` atomically, in the format its extension
/// names.
pub fn write_tree(path: &Path, tree: &CenterlineTree, input: &InputCounts) -> Result<(), IoError> {
    let format = CenterlineFormat::from_path(path)
        .ok_or_else(|| IoError::UnknownFormat { path: path.into() })?;
    write_atomic(path, |w| write_tree_to(w, format, tree, input))
}

/// Writes a centerline to any writer.
pub fn write_centerline_to(
    w: &mut dyn Write,
    format: CenterlineFormat,
    cl: &Centerline,
    input: &InputCounts,
) -> io::Result<()> {
    write_tree_to(w, format, &CenterlineTree::single(cl.clone()), input)
}

/// Writes a centerline tree (or forest) to any writer.
pub fn write_tree_to(
    w: &mut dyn Write,
    format: CenterlineFormat,
    tree: &CenterlineTree,
    input: &InputCounts,
) -> io::Result<()> {
    let invalid = |message: &str| Err(io::Error::new(io::ErrorKind::InvalidInput, message));
    for cl in &tree.branches {
        let n = cl.points.len();
        let lengths =
            [cl.radii.len(), cl.section_radii.len(), cl.arc_length.len(), cl.tangents.len()]
                .into_iter()
                .chain([cl.section_areas.len()]);
        if lengths.into_iter().any(|l| l != n) {
            return invalid("centerline buffers differ in length");
        }
    }
    // Parents come before their children, so every child's junction is written first.
    let parents_first = tree.parents.iter().enumerate().all(|(b, p)| p.iter().all(|&p| p < b));
    if tree.parents.len() != tree.branches.len() || !parents_first {
        return invalid("a branch's parent must be an earlier branch");
    }
    match format {
        CenterlineFormat::Csv => csv(w, tree),
        CenterlineFormat::Ply => ply(w, tree),
        CenterlineFormat::Json => json(w, tree, input),
        CenterlineFormat::Swc => swc(w, tree),
        CenterlineFormat::Obj => obj(w, &tree.branches),
        CenterlineFormat::Vtp => vtp(w, tree, input.frame),
        CenterlineFormat::Markups => markups(w, tree, input.frame.unwrap_or("LPS")),
    }
}

/// The VTP field data naming the world frame (a VTK string array: its bytes and a zero), as
/// Slicer's own VTK files name it; nothing without a frame.
pub(crate) fn space_field(frame: Option<&str>) -> String {
    let Some(frame) = frame else { return String::new() };
    let bytes: Vec<String> = frame.bytes().chain([0]).map(|b| b.to_string()).collect();
    format!(
        "    <FieldData>\n      <Array type=\"String\" Name=\"SPACE\" NumberOfTuples=\"1\" \
         format=\"ascii\">\n        {}\n      </Array>\n    </FieldData>\n",
        bytes.join(" ")
    )
}

/// A branch's parent as written: -1 for a root.
fn parent_id(p: Option<usize>) -> i64 {
    p.map_or(-1, |p| p as i64)
}

fn swc(w: &mut dyn Write, tree: &CenterlineTree) -> io::Result<()> {
    writeln!(w, "# lumen centerline: id type x y z radius parent")?;
    let mut id = 0i64;
    // The id of each branch's last point, for its children.
    let mut last = vec![-1i64; tree.len()];
    for (b, cl) in tree.branches.iter().enumerate() {
        let parent = tree.parents[b];
        let skip = usize::from(parent.is_some() && cl.len() > 1);
        let mut before = parent.map_or(-1, |p| last[p]);
        for ([x, y, z], r) in cl.points.iter().zip(&cl.radii).skip(skip) {
            id += 1;
            writeln!(w, "{id} 0 {x} {y} {z} {r} {before}")?;
            before = id;
        }
        last[b] = before;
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

fn csv(w: &mut dyn Write, tree: &CenterlineTree) -> io::Result<()> {
    writeln!(
        w,
        "x,y,z,radius,arc_length,section_radius,tx,ty,tz,branch,parent,curvature,torsion,\
         section_area"
    )?;
    let mut line = Vec::with_capacity(512);
    for (b, cl) in tree.branches.iter().enumerate() {
        let parent = parent_id(tree.parents[b]);
        let g = cl.point_geometry();
        for i in 0..cl.len() {
            let ([x, y, z], [tx, ty, tz]) = (cl.points[i], cl.tangents[i]);
            let (r, s, q) = (cl.radii[i], cl.arc_length[i], cl.section_radii[i]);
            let (k, t, a) = (g.curvature[i], g.torsion[i], cl.section_areas[i]);
            line.clear();
            for v in [x, y, z, r, s, q, tx, ty, tz] {
                push_f64(&mut line, v);
                line.push(b',');
            }
            write!(line, "{b},{parent},")?;
            for v in [k, t] {
                push_f64(&mut line, v);
                line.push(b',');
            }
            push_f64(&mut line, a);
            line.push(b'\n');
            w.write_all(&line)?;
        }
    }
    Ok(())
}

fn ply(w: &mut dyn Write, tree: &CenterlineTree) -> io::Result<()> {
    let branches = &tree.branches;
    let mut first = vec![0usize; branches.len() + 1];
    for (b, cl) in branches.iter().enumerate() {
        first[b + 1] = first[b] + cl.len();
    }
    // Within each branch, then each child's first point to its parent's last.
    let mut edges: Vec<(usize, usize)> = Vec::new();
    for (b, cl) in branches.iter().enumerate() {
        edges.extend((first[b] + 1..first[b] + cl.len()).map(|i| (i - 1, i)));
        if let Some(p) = tree.parents[b].filter(|&p| !branches[p].is_empty() && !cl.is_empty()) {
            edges.push((first[p + 1] - 1, first[b]));
        }
    }
    let n = first[branches.len()];
    let method = branches.first().map_or("none", |cl| cl.method.name());
    write!(
        w,
        "ply\nformat ascii 1.0\ncomment lumen centerline, method {method}\nelement vertex {n}\n\
property double x\nproperty double y\nproperty double z\nproperty double radius\n\
property double section_radius\nproperty int branch\n\
element edge {}\nproperty int vertex1\nproperty int vertex2\nend_header\n",
        edges.len()
    )?;
    for (b, cl) in branches.iter().enumerate() {
        for (([x, y, z], r), q) in cl.points.iter().zip(&cl.radii).zip(&cl.section_radii) {
            writeln!(w, "{x} {y} {z} {r} {q} {b}")?;
        }
    }
    for (a, b) in edges {
        writeln!(w, "{a} {b}")?;
    }
    Ok(())
}

/// The `summary` of the JSON output: length, counts, each branch's geometry, the method,
/// the input's size and frame.
pub fn summary(tree: &CenterlineTree, input: &InputCounts) -> serde_json::Value {
    let branches = &tree.branches;
    serde_json::json!({
        "length": tree.length(),
        "point_count": tree.point_count(),
        "branch_count": branches.len(),
        "junction_count": tree.junctions.len(),
        "cycles_cut": tree.cycles_cut,
        "branch_geometry": branches.iter().map(|cl| {
            let g = cl.branch_geometry();
            serde_json::json!({
                "length": g.length,
                "tortuosity": g.tortuosity,
                "mean_curvature": g.mean_curvature,
            })
        }).collect::<Vec<_>>(),
        "method": branches.first().map_or("none", |cl| cl.method.name()),
        "input": { "vertices": input.vertices, "triangles": input.triangles },
        "frame": input.frame,
    })
}

fn json(w: &mut dyn Write, tree: &CenterlineTree, input: &InputCounts) -> io::Result<()> {
    let branches = &tree.branches;
    let arrays = |cl: &Centerline, parent: Option<usize>| {
        let g = cl.point_geometry();
        let b = cl.branch_geometry();
        serde_json::json!({
            "curvature": g.curvature,
            "torsion": g.torsion,
            "length": b.length,
            "tortuosity": b.tortuosity,
            "mean_curvature": b.mean_curvature,
            "points": cl.points,
            "radii": cl.radii,
            "section_radii": cl.section_radii,
            "section_areas": cl.section_areas,
            "arc_length": cl.arc_length,
            "tangents": cl.tangents,
            "parent": parent_id(parent),
        })
    };
    let mut value = branches.first().map_or(serde_json::json!({}), |cl| arrays(cl, None));
    value.as_object_mut().expect("an object").remove("parent");
    value["branches"] = branches.iter().zip(&tree.parents).map(|(cl, &p)| arrays(cl, p)).collect();
    value["junctions"] = tree
        .junctions
        .iter()
        .map(|j| serde_json::json!({"point": j.point, "parent": j.parent, "children": j.children}))
        .collect();
    value["summary"] = summary(tree, input);
    serde_json::to_writer_pretty(&mut *w, &value)?;
    writeln!(w)
}

fn vtp(w: &mut dyn Write, tree: &CenterlineTree, frame: Option<&str>) -> io::Result<()> {
    let branches = &tree.branches;
    let n: usize = branches.iter().map(Centerline::len).sum();
    let geometry: Vec<_> = branches.iter().map(|cl| cl.point_geometry()).collect();
    writeln!(w, "<?xml version=\"1.0\"?>")?;
    writeln!(w, "<VTKFile type=\"PolyData\" version=\"1.0\" byte_order=\"LittleEndian\">")?;
    writeln!(w, "  <PolyData>")?;
    write!(w, "{}", space_field(frame))?;
    writeln!(
        w,
        "    <Piece NumberOfPoints=\"{n}\" NumberOfVerts=\"0\" NumberOfLines=\"{}\" \
         NumberOfStrips=\"0\" NumberOfPolys=\"0\">",
        branches.len()
    )?;
    writeln!(w, "      <PointData Scalars=\"MaximumInscribedSphereRadius\">")?;
    let per_point = |w: &mut dyn Write, name: &str, f: &dyn Fn(usize, usize) -> f64| {
        array(
            w,
            "Float64",
            name,
            1,
            branches.iter().enumerate().flat_map(|(b, cl)| (0..cl.len()).map(move |i| f(b, i))),
        )
    };
    per_point(w, "MaximumInscribedSphereRadius", &|b, i| branches[b].radii[i])?;
    per_point(w, "SectionRadius", &|b, i| branches[b].section_radii[i])?;
    per_point(w, "SectionArea", &|b, i| branches[b].section_areas[i])?;
    per_point(w, "Abscissas", &|b, i| branches[b].arc_length[i])?;
    per_point(w, "Curvature", &|b, i| geometry[b].curvature[i])?;
    per_point(w, "Torsion", &|b, i| geometry[b].torsion[i])?;
    let tangents = branches.iter().flat_map(|cl| cl.tangents.iter().flatten().copied());
    array(w, "Float64", "FrenetTangent", 3, tangents)?;
    writeln!(w, "      </PointData>")?;
    writeln!(w, "      <CellData Scalars=\"CenterlineIds\">")?;
    array(w, "Int32", "CenterlineIds", 1, (0..branches.len()).map(|b| b as f64))?;
    array(w, "Int32", "ParentIds", 1, tree.parents.iter().map(|&p| parent_id(p) as f64))?;
    let shapes: Vec<_> = branches.iter().map(Centerline::branch_geometry).collect();
    array(w, "Float64", "Length", 1, shapes.iter().map(|g| g.length))?;
    array(w, "Float64", "Tortuosity", 1, shapes.iter().map(|g| g.tortuosity))?;
    writeln!(w, "      </CellData>")?;
    writeln!(w, "      <Points>")?;
    let points = branches.iter().flat_map(|cl| cl.points.iter().flatten().copied());
    array(w, "Float64", "Points", 3, points)?;
    writeln!(w, "      </Points>")?;
    writeln!(w, "      <Lines>")?;
    array(w, "Int64", "connectivity", 1, (0..n).map(|i| i as f64))?;
    let mut end = 0;
    let offsets = branches.iter().map(|cl| {
        end += cl.len();
        end as f64
    });
    array(w, "Int64", "offsets", 1, offsets)?;
    writeln!(w, "      </Lines>")?;
    writeln!(w, "    </Piece>")?;
    writeln!(w, "  </PolyData>")?;
    writeln!(w, "</VTKFile>")
}

/// One ASCII `DataArray`, six values to a line (integer types hold whole numbers, which
/// print without a fraction).
fn array(
    w: &mut dyn Write,
    kind: &str,
    name: &str,
    components: usize,
    values: impl Iterator<Item = f64>,
) -> io::Result<()> {
    write!(
        w,
        "        <DataArray type=\"{kind}\" Name=\"{name}\" NumberOfComponents=\"{components}\" \
         format=\"ascii\">"
    )?;
    for (i, v) in values.enumerate() {
        let sep = if i % 6 == 0 { "\n          " } else { " " };
        write!(w, "{sep}{v}")?;
    }
    writeln!(w, "\n        </DataArray>")
}

fn markups(w: &mut dyn Write, tree: &CenterlineTree, frame: &str) -> io::Result<()> {
    let curves: Vec<serde_json::Value> = tree
        .branches
        .iter()
        .enumerate()
        .map(|(b, cl)| {
            let points: Vec<serde_json::Value> = cl
                .points
                .iter()
                .enumerate()
                .map(|(i, p)| {
                    serde_json::json!({
                        "id": (i + 1).to_string(),
                        "label": format!("B{b}-{}", i + 1),
                        "position": p,
                        "positionStatus": "defined",
                    })
                })
                .collect();
            serde_json::json!({
                "type": "Curve",
                "name": format!("Centerline branch {b}"),
                "coordinateSystem": frame,
                "coordinateUnits": "mm",
                "controlPoints": points,
                "measurements": [{
                    "name": "Radius",
                    "enabled": false,
                    "units": "mm",
                    "controlPointValues": cl.radii,
                }],
            })
        })
        .collect();
    let value = serde_json::json!({
        "@schema": "https://raw.githubusercontent.com/slicer/slicer/master/Modules/Loadable/Markups/Resources/Schema/markups-schema-v1.0.3.json#",
        "markups": curves,
    });
    serde_json::to_writer_pretty(&mut *w, &value)?;
    writeln!(w)
}
