//! The ends of a tube with fewer than two boundary loops: a closed (watertight) surface, or a
//! blind-ended tube with one open end.

use std::cmp::Ordering;

use glam::DVec3;
use lumen_mesh::{Csr, Mesh, Topology, VertexId};

use crate::clustering::EndSections;
use crate::sections::sections_avoiding;
use crate::sections::Sections;

/// The two ends of a closed surface, or the far end of a blind-ended one, from breadth-first
/// hop counts: the vertex farthest from the boundary loop (one loop; the middle one of those
/// as far, not the numbering's choice), or the two ends of an approximate diameter (none: the
/// vertex farthest from an arbitrary one, then the vertex farthest from that). On a tube the
/// farthest vertices are at the tips of its ends, and hop counts follow length closely enough
/// to find them. `None` when the surface has no vertex on a face, or its ends are fewer than
/// two edges apart.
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
            let (far, hops) = farthest(mesh, topology, &lp, blocked, true)?;
            (hops >= MIN_HOPS).then_some((lp, vec![far]))?
        }
        _ => {
            let any = (0..mesh.vertex_count() as u32).map(VertexId).find(|&v| {
                topology.is_used(v) && !blocked.get(v.idx()).copied().unwrap_or(false)
            })?;
            // The lowest-numbered of each last layer: with the middle one, the start still
            // follows the numbering, and on the GCA large intestine as given the trunk then
            // ends at the caecum's pole, not the appendix (docs/accuracy.md).
            let (a, _) = farthest(mesh, topology, &[any], blocked, false)?;
            let (b, hops) = farthest(mesh, topology, &[a], blocked, false)?;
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

/// The vertex a breadth-first search from `from` reaches last, and its hop count, stepping
/// on no vertex marked in `blocked`. Of the last layer: with `middle`, the vertex nearest the
/// layer's centroid (the middle of a cap's last patch), whatever the vertices' numbering;
/// else the lowest-numbered.
fn farthest(
    mesh: &Mesh,
    topology: &Topology,
    from: &[VertexId],
    blocked: &[bool],
    middle: bool,
) -> Option<(VertexId, usize)> {
    let layers = layers(mesh, topology, from, blocked);
    let last = layers.len().checked_sub(1)?;
    let layer = layers.as_csr().group(last);
    let far = if middle { middle_vertex(mesh, layer) } else { layer.iter().copied().min() };
    far.map(|v| (v, last))
}

/// The vertex of `layer` nearest its centroid; of two as near, the first by position.
fn middle_vertex(mesh: &Mesh, layer: &[VertexId]) -> Option<VertexId> {
    let pos = |v: VertexId| DVec3::from(mesh.position(v).map(f64::from));
    let centre = layer.iter().map(|&v| pos(v)).sum::<DVec3>() / layer.len() as f64;
    let key = |v: VertexId| (pos(v).distance_squared(centre), pos(v).to_array());
    layer.iter().copied().min_by(|&a, &b| {
        let (ka, kb) = (key(a), key(b));
        ka.0.total_cmp(&kb.0).then(ka.1.partial_cmp(&kb.1).unwrap_or(Ordering::Equal))
    })
}

/// Breadth-first layers from `from`, stepping on no vertex marked in `blocked`: the moving
/// section's front with no outlet held back.
fn layers(mesh: &Mesh, topology: &Topology, from: &[VertexId], blocked: &[bool]) -> Sections {
    let ends = EndSections { inlet: from.to_vec(), outlet: Vec::new() };
    sections_avoiding(mesh, topology, &ends, blocked)
}
