//! The ends of a tube with fewer than two boundary loops: a closed (watertight) surface, or a
//! blind-ended tube with one open end.

use lumen_mesh::{Csr, Mesh, Topology, VertexId};

use crate::clustering::EndSections;
use crate::sections::sections_avoiding;
use crate::sections::Sections;

/// The two ends of a closed surface, or the far end of a blind-ended one, from breadth-first
/// hop counts: the vertex farthest from the boundary loop (one loop), or the two ends of an
/// approximate diameter (none: the vertex farthest from an arbitrary one, then the vertex
/// farthest from that). On a tube the farthest vertices are at the tips of its ends, and
/// hop counts follow length closely enough to find them. `None` when the surface has no
/// vertex on a face, or its ends are fewer than two edges apart.
pub fn far_ends(
    mesh: &Mesh,
    topology: &Topology,
    loops: &Csr<VertexId>,
    reverse: bool,
) -> Option<EndSections> {
    far_ends_avoiding(mesh, topology, loops, reverse, &[])
}

/// [`far_ends`] on the surface with the vertices marked in `blocked` taken out (none if it is
/// empty): a handle cut open, so that hop counts do not take a short cut through it.
pub(crate) fn far_ends_avoiding(
    mesh: &Mesh,
    topology: &Topology,
    loops: &Csr<VertexId>,
    reverse: bool,
    blocked: &[bool],
) -> Option<EndSections> {
    let (inlet, outlet) = match loops.len() {
        1 => {
            let lp = loops.group(0).to_vec();
            let (far, hops) = farthest(mesh, topology, &lp, blocked)?;
            (hops >= MIN_HOPS).then_some((lp, vec![far]))?
        }
        _ => {
            let any = (0..mesh.vertex_count() as u32).map(VertexId).find(|&v| {
                topology.is_used(v) && !blocked.get(v.idx()).copied().unwrap_or(false)
            })?;
            let (a, _) = farthest(mesh, topology, &[any], blocked)?;
            let (b, hops) = farthest(mesh, topology, &[a], blocked)?;
            (hops >= MIN_HOPS).then_some((vec![a], vec![b]))?
        }
    };
    Some(if reverse {
        EndSections { inlet: outlet, outlet: inlet }
    } else {
        EndSections { inlet, outlet }
    })
}

/// Fewest edges from one end to the other for a surface to be a tube at all (a triangle, a
/// tetrahedron are not).
const MIN_HOPS: usize = 2;

/// Fewest edges from `from` to any of `to`, stepping on no vertex marked in `blocked` (none
/// if it is empty); `None` if none is reached.
pub(crate) fn hops(
    mesh: &Mesh,
    topology: &Topology,
    from: &[VertexId],
    to: &[VertexId],
    blocked: &[bool],
) -> Option<usize> {
    let mut goal = vec![false; mesh.vertex_count()];
    to.iter().for_each(|v| goal[v.idx()] = true);
    layers(mesh, topology, from, blocked)
        .iter()
        .position(|layer| layer.iter().any(|v| goal[v.idx()]))
}

/// The vertex a breadth-first search from `from` reaches last (the lowest-numbered of the
/// last layer, so the result does not depend on the order of `from`), and its hop count,
/// stepping on no vertex marked in `blocked`.
fn farthest(
    mesh: &Mesh,
    topology: &Topology,
    from: &[VertexId],
    blocked: &[bool],
) -> Option<(VertexId, usize)> {
    let layers = layers(mesh, topology, from, blocked);
    let last = layers.len().checked_sub(1)?;
    layers.as_csr().group(last).iter().copied().min().map(|v| (v, last))
}

/// Breadth-first layers from `from`, stepping on no vertex marked in `blocked`: the moving
/// section's front with no outlet held back.
fn layers(mesh: &Mesh, topology: &Topology, from: &[VertexId], blocked: &[bool]) -> Sections {
    let ends = EndSections { inlet: from.to_vec(), outlet: Vec::new() };
    sections_avoiding(mesh, topology, &ends, blocked)
}
