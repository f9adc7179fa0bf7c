//! The maximum inscribed sphere's radius at a centerline point: its distance to the wall.

use glam::DVec3;
use lumen_mesh::{Mesh, Topology, VertexId};

/// Most steps one point's descent takes (a pathological mesh only: on a tube it takes about
/// as many as there are edges from the section to the nearest wall).
const MAX_STEPS: usize = 1 << 16;

/// The distance from `p` to the nearest vertex of the surface, descending from the nearest
/// of `candidates` (vertices around `p`, such as its section's): the radius of the largest
/// sphere about `p` that the surface's points leave empty, VMTK's
/// MaximumInscribedSphereRadius, which is measured to the vertices too. (The flat faces
/// between them come nearer by up to their sagitta: a few percent of the radius on a
/// 20k-triangle tube, 0.02% at a million; the vertices lie on the true wall.)
///
/// A steepest descent over the vertex graph: each step moves to the neighbour nearest `p`
/// while that is nearer, so the cost is the path to the nearest wall, whatever the mesh's
/// size (a test checks it against all the vertices). Being a descent it finds the nearest
/// wall of the valley it starts in: where two folds are nearly as close it may stop at the
/// further one, and a separate part of the surface pressed close (a neighbouring loop of a
/// colon) is not looked at.
pub(crate) fn wall_distance(
    mesh: &Mesh,
    topology: &Topology,
    p: DVec3,
    candidates: impl IntoIterator<Item = VertexId>,
) -> f64 {
    nearest_vertex(mesh, topology, p, candidates).map_or(f64::INFINITY, |(_, d)| d)
}

/// The vertex [`wall_distance`]'s descent ends at, and its distance from `p`; `None` without
/// candidates.
pub(crate) fn nearest_vertex(
    mesh: &Mesh,
    topology: &Topology,
    p: DVec3,
    candidates: impl IntoIterator<Item = VertexId>,
) -> Option<(VertexId, f64)> {
    let distance = |v: VertexId| DVec3::from(mesh.position(v).map(f64::from)).distance(p);
    let (mut v, mut nearest) =
        candidates.into_iter().map(|v| (v, distance(v))).min_by(|a, b| a.1.total_cmp(&b.1))?;
    for _ in 0..MAX_STEPS {
        let mut next = None;
        topology.for_each_neighbour(v, |w| {
            let d = distance(w);
            if d < nearest {
                (nearest, next) = (d, Some(w));
            }
        });
        match next {
            Some(w) => v = w,
            None => break,
        }
    }
    Some((v, nearest))
}
