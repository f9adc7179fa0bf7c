//! Holes are not openings. A fin (a face standing on an edge, its rim a boundary loop) is
//! dropped; a boundary loop of a few vertices left by a repair (a dropped face) is judged by
//! its size against the tube's radius there: such loops are closed by a fan, the centerline is
//! extracted, and a loop narrower than half the section radius of the centerline beside it
//! stays closed, while one that is not (the end of a tube meshed very coarsely) is an opening
//! after all.

use glam::DVec3;
use lumen_mesh::{Csr, FaceId, HalfEdgeId, Mesh, Topology, VertexId};

use crate::{CenterlineError, CenterlineTree};

/// Loops of at most this many vertices are judged; larger ones are openings.
pub(crate) const SMALL_LOOP: usize = 8;

/// A judged loop is a hole when its diameter is under this fraction of the section radius
/// of the centerline point nearest it.
const HOLE: f64 = 0.5;

/// The fins on loops `which`: faces with two external edges whose third edge bounds three or
/// more faces (a triangle a repair left standing on an edge), ascending.
pub(crate) fn fins(
    mesh: &Mesh,
    topology: &Topology,
    loops: &Csr<VertexId>,
    which: &[usize],
) -> Vec<FaceId> {
    let mut fins: Vec<FaceId> = which
        .iter()
        .flat_map(|&l| loops.group(l))
        .flat_map(|&v| topology.half_edges_from(v).iter().map(|h| h.face()))
        .filter(|&f| {
            let edges = [0, 1, 2].map(|k| HalfEdgeId::new(f, k));
            let open = edges.map(|h| topology.is_boundary(h));
            open.iter().filter(|&&b| b).count() == 2
                && edges
                    .iter()
                    .zip(open)
                    .any(|(&h, b)| !b && topology.edge_face_count(mesh, h) >= 3)
        })
        .collect();
    fins.sort_unstable();
    fins.dedup();
    fins
}

/// `mesh` less the faces `fins` (ascending).
pub(crate) fn without(mesh: &Mesh, fins: &[FaceId]) -> Result<Mesh, CenterlineError> {
    let triangles = (0..mesh.triangles.len())
        .filter(|&f| fins.binary_search(&FaceId(f as u32)).is_err())
        .map(|f| mesh.triangles[f])
        .collect();
    Ok(Mesh::new(mesh.positions.clone(), triangles)?)
}

/// Whether loop `l` can be filled: at least three distinct vertices, and closed (the walk
/// along the boundary comes back to its start: it stops short at a non-manifold edge, and a
/// bowtie vertex would be met twice).
pub(crate) fn fillable(topology: &Topology, loops: &Csr<VertexId>, l: usize) -> bool {
    let ring = loops.group(l);
    let (first, last) = (ring[0], ring[ring.len() - 1]);
    let closes = topology
        .half_edges_from(last)
        .iter()
        .zip(topology.targets_from(last))
        .any(|(&h, &t)| t == first && topology.is_boundary(h));
    let mut sorted = ring.to_vec();
    sorted.sort_unstable();
    sorted.dedup();
    ring.len() >= 3 && closes && sorted.len() == ring.len()
}

/// `mesh` with each of the loops `which` (each [`fillable`]) closed by a fan from a vertex
/// added at its centroid, the new faces wound as the faces beside them.
pub(crate) fn filled(
    mesh: &Mesh,
    loops: &Csr<VertexId>,
    which: &[usize],
) -> Result<Mesh, CenterlineError> {
    let mut positions = mesh.positions.clone();
    let mut triangles = mesh.triangles.clone();
    for &l in which {
        let ring = loops.group(l);
        let n = ring.len();
        let c = ring
            .iter()
            .map(|&v| DVec3::from(mesh.positions[v.idx()].map(f64::from)))
            .sum::<DVec3>()
            / n as f64;
        let centre = positions.len() as u32;
        positions.push(c.as_vec3().to_array());
        // The loop runs along its boundary half-edges: each new face takes the edge back.
        for i in 0..n {
            triangles.push([ring[(i + 1) % n].0, ring[i].0, centre]);
        }
    }
    Ok(Mesh::new(positions, triangles)?)
}

/// Whether the loop `ring` is a hole beside `tree`: narrower than [`HOLE`] times the section
/// radius of the tree's point nearest its centroid.
pub(crate) fn is_hole(mesh: &Mesh, ring: &[VertexId], tree: &CenterlineTree) -> bool {
    let at = |v: VertexId| DVec3::from(mesh.positions[v.idx()].map(f64::from));
    let c = ring.iter().map(|&v| at(v)).sum::<DVec3>() / ring.len() as f64;
    let diameter = ring
        .iter()
        .flat_map(|&a| ring.iter().map(move |&b| at(a).distance(at(b))))
        .fold(0.0, f64::max);
    let nearest =
        tree.branches.iter().flat_map(|b| b.points.iter().zip(&b.section_radii)).min_by(|x, y| {
            c.distance_squared((*x.0).into()).total_cmp(&c.distance_squared((*y.0).into()))
        });
    nearest.is_some_and(|(_, &r)| diameter < HOLE * r)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::{Centerline, Method};

    /// An open cylinder of radius 1 along z: `rings` rings of `m` vertices, `dz` apart; and
    /// its axis, of section radius 1.
    fn cylinder(rings: u32, m: u32, dz: f32) -> (Mesh, CenterlineTree) {
        let positions = (0..rings * m)
            .map(|i| {
                let t = (i % m) as f32 / m as f32 * std::f32::consts::TAU;
                [t.cos(), t.sin(), (i / m) as f32 * dz]
            })
            .collect();
        let mut triangles = Vec::new();
        for r in 0..rings - 1 {
            for j in 0..m {
                let (a, b) = (r * m + j, r * m + (j + 1) % m);
                triangles.push([a, b, b + m]);
                triangles.push([a, b + m, a + m]);
            }
        }
        let axis = Centerline::new(
            (0..rings).map(|i| [0.0, 0.0, (i as f32 * dz) as f64]).collect(),
            vec![1.0; rings as usize],
            Method::Planar,
        );
        (Mesh::new(positions, triangles).unwrap(), CenterlineTree::single(axis))
    }

    #[test]
    fn a_coarse_tubes_ends_are_openings() {
        let (mesh, tree) = cylinder(12, 6, 0.5);
        let topology = Topology::build(&mesh).unwrap();
        let loops = topology.boundary_loops();
        assert_eq!(loops.len(), 2);
        assert!((0..2).all(|l| loops.group(l).len() == 6 && !is_hole(&mesh, loops.group(l), &tree)));
    }

    #[test]
    fn a_dropped_face_is_a_hole_and_is_filled_as_its_neighbours_are_wound() {
        let (mut mesh, tree) = cylinder(40, 48, 0.1);
        mesh.triangles.remove(48 * 2 * 20);
        let topology = Topology::build(&mesh).unwrap();
        let loops = topology.boundary_loops();
        let hole: Vec<usize> = (0..loops.len()).filter(|&l| loops.group(l).len() == 3).collect();
        assert_eq!((loops.len(), hole.len()), (3, 1));
        assert!(is_hole(&mesh, loops.group(hole[0]), &tree));
        let patched = filled(&mesh, loops, &hole).unwrap();
        let t = Topology::build(&patched).unwrap();
        assert_eq!(t.boundary_loops().len(), 2);
        assert!(lumen_mesh::Diagnosis::of(&patched, &t).flipped_edges.is_empty());
    }
}
