//! Boundary (external) edges chained into loops.

use super::vertex_half_edges::VertexRuns;
use crate::{Csr, HalfEdgeId, Mesh, VertexId};

/// Boundary loops as ordered vertex cycles, following the boundary half-edges' direction
/// (against it across faces of the other orientation), from `boundary`: the external
/// half-edges, ascending.
///
/// Loops start at their lowest boundary half-edge and are listed in that order, so the result
/// does not depend on thread timing. Where a vertex has several outgoing boundary half-edges
/// (a non-manifold "bowtie" vertex) the loop takes the lowest unused one.
pub(crate) fn boundary_loops(
    mesh: &Mesh,
    out: &VertexRuns,
    boundary: &[HalfEdgeId],
) -> Csr<VertexId> {
    let tri = &mesh.triangles;
    let origin = |h: HalfEdgeId| tri[h.face().idx()][h.corner() as usize];
    // A boundary half-edge's place in the list, which is also its slot in `used`.
    let slot = |h: HalfEdgeId| boundary.binary_search(&h).ok();

    // Boundary edges are a small fraction of a tube's edges; chaining them on one thread is
    // cheaper than coordinating threads.
    let mut used = vec![false; boundary.len()];
    let mut loops = Csr::with_capacity(4, 0);
    for (first, &start) in boundary.iter().enumerate() {
        if used[first] {
            continue;
        }
        // Each step leaves `from` along a boundary edge to `to`. The edges are followed
        // their own way where they can be; where faces disagree on orientation a boundary
        // edge may point back at the loop, and is then walked against its direction.
        let (mut at, mut from, mut to) = (first, origin(start), origin(start.next()));
        loop {
            used[at] = true;
            loops.push_value(VertexId(from));
            let runs = out.half_edges(to as usize);
            let unused = |g: HalfEdgeId| slot(g).filter(|&s| !used[s]);
            let next = match runs.iter().find_map(|&g| unused(g).map(|s| (g, s))) {
                Some((g, s)) => Some((s, origin(g.next()))),
                None => {
                    runs.iter().map(|g| g.prev()).find_map(|g| unused(g).map(|s| (s, origin(g))))
                }
            };
            match next {
                Some((s, far)) => (at, from, to) = (s, to, far),
                // Back at the start, or an open chain at a bowtie already traced.
                None => break,
            }
        }
        loops.close_group();
    }
    loops
}
