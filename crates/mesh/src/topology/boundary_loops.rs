//! Boundary (external) edges chained into loops.

use super::vertex_half_edges::VertexRuns;
use crate::{Csr, HalfEdgeId, Mesh, VertexId};

/// Boundary loops as ordered vertex cycles, following the boundary half-edges' direction
/// (against it across faces of the other orientation).
///
/// Loops start at their lowest boundary half-edge and are listed in that order, so the result
/// does not depend on thread timing. Where a vertex has several outgoing boundary half-edges
/// (a non-manifold "bowtie" vertex) the loop takes the lowest unused one.
pub(crate) fn boundary_loops(mesh: &Mesh, out: &VertexRuns, edge_faces: &[u8]) -> Csr<VertexId> {
    let tri = &mesh.triangles;
    let origin = |h: HalfEdgeId| tri[h.face().idx()][h.corner() as usize];
    let is_boundary = |h: HalfEdgeId| edge_faces[h.idx()] == 1;

    // Boundary edges are a small fraction of a tube's edges; a sequential scan of the flag
    // array is cheaper than coordinating threads for the chaining.
    let mut used = vec![false; edge_faces.len()];
    let mut loops = Csr::with_capacity(4, 0);
    for start in 0..edge_faces.len() {
        let start = HalfEdgeId(start as u32);
        if !is_boundary(start) || used[start.idx()] {
            continue;
        }
        // Each step leaves `from` along a boundary edge to `to`. The edges are followed
        // their own way where they can be; where faces disagree on orientation a boundary
        // edge may point back at the loop, and is then walked against its direction.
        let (mut edge, mut from, mut to) = (start, origin(start), origin(start.next()));
        loop {
            used[edge.idx()] = true;
            loops.push_value(VertexId(from));
            let runs = out.half_edges(to as usize);
            let unused = |g: &HalfEdgeId| is_boundary(*g) && !used[g.idx()];
            let next = match runs.iter().copied().find(unused) {
                Some(g) => Some((g, origin(g.next()))),
                None => runs.iter().map(|g| g.prev()).find(unused).map(|g| (g, origin(g))),
            };
            match next {
                Some((g, far)) => (edge, from, to) = (g, to, far),
                // Back at the start, or an open chain at a bowtie already traced.
                None => break,
            }
        }
        loops.close_group();
    }
    loops
}
