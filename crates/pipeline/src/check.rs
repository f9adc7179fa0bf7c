//! What `lumen check` reports of a mesh: each problem with the elements at fault, and the
//! components.

use lumen_mesh::{Diagnosis, FaceId, Mesh, Topology, VertexId};
use serde_json::{json, Value};

use crate::PipelineError;

/// One kind of problem: its name, how many, and the elements at fault (vertex and face
/// indices, or `[a, b]` edges; `null` for a problem that is only counted).
#[derive(Clone, Debug, PartialEq)]
pub struct Problem {
    pub name: &'static str,
    pub count: usize,
    pub at: Value,
}

/// The check of one mesh.
#[derive(Clone, Debug, PartialEq)]
pub struct CheckReport {
    /// Every kind of problem checked, found or not.
    pub problems: Vec<Problem>,
    pub diagnosis: Diagnosis,
    pub vertices: usize,
    pub triangles: usize,
}

impl CheckReport {
    /// Checks `mesh`.
    pub fn of(mesh: &Mesh) -> Result<Self, PipelineError> {
        let topology = Topology::build(mesh)?;
        let d = Diagnosis::of(mesh, &topology);
        let handles: usize = d.components.iter().map(|c| c.handles).sum();
        let listed = |name, ids: Vec<Value>| Problem { name, count: ids.len(), at: json!(ids) };
        let vertices = |v: &[VertexId]| v.iter().map(|v| json!(v.0)).collect();
        let faces = |f: &[FaceId]| f.iter().map(|f| json!(f.0)).collect();
        let pairs = |e: &[[VertexId; 2]]| e.iter().map(|[a, b]| json!([a.0, b.0])).collect();
        let counted = |name, count| Problem { name, count, at: Value::Null };
        let problems = vec![
            listed("non-manifold edges", pairs(&d.non_manifold_edges)),
            listed("non-manifold vertices", vertices(&d.non_manifold_vertices)),
            listed("degenerate faces", faces(&d.degenerate_faces)),
            listed("zero-area faces", faces(&d.zero_area_faces)),
            listed("duplicated faces", faces(&d.duplicate_faces)),
            listed("flipped edges", pairs(&d.flipped_edges)),
            listed("isolated vertices", vertices(&d.isolated_vertices)),
            counted("no triangles", usize::from(d.components.is_empty())),
            counted("extra components", d.components.len().saturating_sub(1)),
            counted("handles", handles),
        ];
        Ok(Self {
            problems,
            diagnosis: d,
            vertices: mesh.vertex_count(),
            triangles: mesh.face_count(),
        })
    }

    /// The problems found.
    pub fn found(&self) -> impl Iterator<Item = &Problem> {
        self.problems.iter().filter(|p| p.count > 0)
    }

    /// Clean: no problem found (at least one triangle, one component, no handles).
    pub fn is_clean(&self) -> bool {
        self.found().next().is_none()
    }

    /// `lumen check --json`'s document: `problems` by snake-case name, each with `count` and
    /// `at`; `components`; `summary`; and `file` when given.
    pub fn to_json(&self, file: Option<&str>) -> Value {
        let mut report = serde_json::Map::new();
        for p in &self.problems {
            report.insert(p.name.replace([' ', '-'], "_"), json!({ "count": p.count, "at": p.at }));
        }
        let components: Vec<_> = self
            .diagnosis
            .components
            .iter()
            .map(|c| {
                json!({ "faces": c.faces, "vertices": c.vertices,
                        "boundary_loops": c.boundary_loops, "handles": c.handles })
            })
            .collect();
        let mut value = json!({
            "problems": report,
            "components": components,
            "summary": { "clean": self.is_clean(), "problems": self.found().count(),
                         "vertices": self.vertices, "triangles": self.triangles },
        });
        if let Some(file) = file {
            value["file"] = json!(file);
        }
        value
    }
}
