//! The entry point: a mesh in, a centerline out.

use lumen_mesh::{Components, Mesh, Topology, VertexId};

use crate::{
    centroid_centerline, end_sections, far_ends, planar_centerline, sections, Centerline,
    CenterlineError, EndSections, Method,
};

/// How to extract a centerline.
#[derive(Clone, Debug, PartialEq)]
pub struct Options {
    /// The algorithm.
    pub method: Method,
    /// Swap inlet and outlet.
    pub reverse: bool,
    /// Which end the centerline starts from (by default the longer boundary loop, or the
    /// open end of a blind tube); applied before `reverse`.
    pub inlet: Option<Inlet>,
}

impl Default for Options {
    fn default() -> Self {
        Self { method: Method::Planar, reverse: false, inlet: None }
    }
}

/// A choice of inlet.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Inlet {
    /// The end containing boundary loop N (in the order of `Topology::boundary_loops`).
    Loop(usize),
    /// The end whose centroid is nearest this point.
    Near([f64; 3]),
}

/// `ends` with the end `choice` names as the inlet.
fn choose(
    mesh: &Mesh,
    loops: &lumen_mesh::Csr<VertexId>,
    ends: EndSections,
    choice: Inlet,
) -> Result<EndSections, CenterlineError> {
    let centroid = |vs: &[VertexId]| {
        let sum = vs.iter().fold([0.0f64; 3], |s, &v| {
            let p = mesh.position(v);
            [s[0] + p[0] as f64, s[1] + p[1] as f64, s[2] + p[2] as f64]
        });
        sum.map(|c| c / vs.len().max(1) as f64)
    };
    let swap = match choice {
        Inlet::Loop(n) => {
            let Some(&first) = (n < loops.len()).then(|| loops.group(n).first()).flatten() else {
                return Err(CenterlineError::InvalidParameter {
                    name: "inlet",
                    value: n as f64,
                    reason: "no such boundary loop (they are numbered from 0)",
                });
            };
            !ends.inlet.contains(&first)
        }
        Inlet::Near(p) => {
            let d = |q: [f64; 3]| (0..3).map(|k| (q[k] - p[k]).powi(2)).sum::<f64>();
            d(centroid(&ends.outlet)) < d(centroid(&ends.inlet))
        }
    };
    Ok(if swap { EndSections { inlet: ends.outlet, outlet: ends.inlet } } else { ends })
}

/// Extracts the centerline of a tubular mesh whose topology is already built.
pub fn extract_with_topology(
    mesh: &Mesh,
    topology: &Topology,
    options: &Options,
) -> Result<Centerline, CenterlineError> {
    if mesh.triangles.is_empty() {
        return Err(CenterlineError::EmptyMesh);
    }
    let loops = crate::external_vertices(topology);
    let unsupported = || CenterlineError::UnsupportedTopology {
        method: options.method.name(),
        boundary_loops: loops.len(),
        components: Components::build(mesh).count(),
    };
    let ends = match loops.len() {
        2 => end_sections(mesh, loops, false),
        0 | 1 => far_ends(mesh, topology, loops, false).ok_or_else(unsupported)?,
        _ => return Err(unsupported()),
    };
    let ends = match options.inlet {
        Some(choice) => choose(mesh, loops, ends, choice)?,
        None => ends,
    };
    let ends =
        if options.reverse { EndSections { inlet: ends.outlet, outlet: ends.inlet } } else { ends };
    let sections = sections(mesh, topology, &ends);
    // The front reaches every vertex on a face exactly when the mesh is one component.
    let on_faces = (0..mesh.vertex_count() as u32).filter(|&v| topology.is_used(VertexId(v)));
    if sections.vertex_count() != on_faces.count() {
        return Err(unsupported());
    }
    Ok(match options.method {
        Method::Paper => centroid_centerline(mesh, &sections, Method::Paper),
        Method::Planar => planar_centerline(mesh, topology, &ends, &sections),
    })
}

/// Builds the topology of `mesh` and extracts its centerline.
pub fn extract(mesh: &Mesh, options: &Options) -> Result<Centerline, CenterlineError> {
    let topology = Topology::build(mesh)?;
    extract_with_topology(mesh, &topology, options)
}
