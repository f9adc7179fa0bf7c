//! The entry point: a mesh in, a centerline out.

use lumen_mesh::{Components, Mesh, Topology, VertexId};

use crate::{
    centroid_centerline, end_sections, far_ends, planar_centerline, sections, Centerline,
    CenterlineError, Method,
};

/// How to extract a centerline.
#[derive(Clone, Debug, PartialEq)]
pub struct Options {
    /// The algorithm.
    pub method: Method,
    /// Swap inlet and outlet.
    pub reverse: bool,
}

impl Default for Options {
    fn default() -> Self {
        Self { method: Method::Planar, reverse: false }
    }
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
        2 => end_sections(mesh, loops, options.reverse),
        0 | 1 => far_ends(mesh, topology, loops, options.reverse).ok_or_else(unsupported)?,
        _ => return Err(unsupported()),
    };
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
