//! Holes are not openings. A fin (a face standing on an edge, its rim a boundary loop) is
//! dropped; a boundary loop of a few vertices (faces a repair dropped) is judged on the
//! surface around it, a hole in a wall or the opening of a tube (even a coarsely meshed one),
//! and a hole is closed by a fan before the centerline is extracted.

use glam::DVec3;
use lumen_mesh::{Csr, FaceId, HalfEdgeId, Mesh, Topology, VertexId};

use crate::error::CenterlineError;

/// Loops of at most this many vertices are judged; larger ones are openings.
pub(crate) const SMALL_LOOP: usize = 16;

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
    Ok(Mesh::new(mesh.positions.to_vec(), triangles)?)
}

/// A boundary loop as simple cycles: a walk through a bowtie vertex (two holes meeting at a
/// corner) meets it twice, and is cut there.
fn cycles(ring: &[VertexId]) -> Vec<Vec<VertexId>> {
    let mut out = Vec::new();
    let mut path: Vec<VertexId> = Vec::with_capacity(ring.len());
    for &v in ring {
        if let Some(j) = path.iter().position(|&u| u == v) {
            out.push(path.split_off(j));
        }
        path.push(v);
    }
    out.push(path);
    out
}

/// Whether loop `l` can be filled: closed (the walk along the boundary comes back to its
/// start; it stops short at a non-manifold edge) and, cut at bowtie vertices, cycles of three
/// vertices or more.
pub(crate) fn fillable(topology: &Topology, loops: &Csr<VertexId>, l: usize) -> bool {
    let ring = loops.group(l);
    let (first, last) = (ring[0], ring[ring.len() - 1]);
    let closes = topology
        .half_edges_from(last)
        .iter()
        .zip(topology.targets_from(last))
        .any(|(&h, &t)| t == first && topology.is_boundary(h));
    closes && cycles(ring).iter().all(|c| c.len() >= 3)
}

/// `mesh` with each cycle of the loops `which` (each [`fillable`]) closed by a fan from a
/// vertex added at its centroid, the new faces wound as the faces beside them.
pub(crate) fn filled(
    mesh: &Mesh,
    loops: &Csr<VertexId>,
    which: &[usize],
) -> Result<Mesh, CenterlineError> {
    let mut positions = mesh.positions.to_vec();
    let mut triangles = mesh.triangles.to_vec();
    for cycle in which.iter().flat_map(|&l| cycles(loops.group(l))) {
        let n = cycle.len();
        let c = cycle.iter().map(|&v| at(mesh, v)).sum::<DVec3>() / n as f64;
        let centre = positions.len() as u32;
        positions.push(c.as_vec3().to_array());
        // The cycle runs along its boundary half-edges: each new face takes the edge back.
        for i in 0..n {
            triangles.push([cycle[(i + 1) % n].0, cycle[i].0, centre]);
        }
    }
    Ok(Mesh::new(positions, triangles)?)
}

fn at(mesh: &Mesh, v: VertexId) -> DVec3 {
    DVec3::from(mesh.positions[v.idx()].map(f64::from))
}

/// Whether the loop `ring` is holes in a wall rather than an opening of a tube, judged on
/// the surface around each of its cycles against the cycle's size: beside a hole the wall
/// goes on across it and faces one way, while the wall round an opening faces out all round
/// the tube. So the faces within `REACH` times the cycle's radius of its centre are looked
/// at: round a hole their normals nearly agree (their mean, area-weighted, is more than
/// `COHERENT` of their mean length), round an opening they cancel out. A hole in a tube's
/// wall qualifies while its width is under about two thirds of the tube's radius, whatever
/// the mesh's density, and the staircase of a mesh made from voxels averages out.
///
/// `marks`, one per vertex, must be all false; they are left so.
pub(crate) fn is_hole(
    mesh: &Mesh,
    topology: &Topology,
    ring: &[VertexId],
    marks: &mut [bool],
) -> bool {
    cycles(ring).iter().all(|cycle| {
        let n = cycle.len();
        let c = cycle.iter().map(|&v| at(mesh, v)).sum::<DVec3>() / n as f64;
        let width = cycle.iter().map(|&v| at(mesh, v).distance(c)).fold(0.0, f64::max);
        let reach = REACH * width;
        // The surface within reach of the centre, joined to the cycle through it.
        let mut seen: Vec<VertexId> = cycle.clone();
        seen.iter().for_each(|v| marks[v.idx()] = true);
        let mut stack: Vec<VertexId> = cycle.clone();
        let (mut sum, mut total) = (DVec3::ZERO, 0.0);
        while let Some(v) = stack.pop() {
            // Each face counted once for each of its corners in reach.
            for &h in topology.half_edges_from(v) {
                let [a, b, d] = mesh.triangles[h.face().idx()].map(|i| at(mesh, VertexId(i)));
                let area = (b - a).cross(d - a);
                sum += area;
                total += area.length();
            }
            topology.for_each_neighbour(v, |u| {
                if at(mesh, u).distance(c) <= reach && !marks[u.idx()] {
                    marks[u.idx()] = true;
                    seen.push(u);
                    stack.push(u);
                }
            });
            if seen.len() > MAX_LOOKED_AT {
                break;
            }
        }
        seen.iter().for_each(|v| marks[v.idx()] = false);
        sum.length() > COHERENT * total
    })
}

/// Of the loops `small`, those to close by a fan: [`fillable`] holes ([`is_hole`]).
pub(crate) fn holes_among(
    mesh: &Mesh,
    topology: &Topology,
    loops: &Csr<VertexId>,
    small: &[usize],
) -> Vec<usize> {
    let mut marks = vec![false; if small.is_empty() { 0 } else { mesh.vertex_count() }];
    small
        .iter()
        .copied()
        .filter(|&l| {
            fillable(topology, loops, l) && is_hole(mesh, topology, loops.group(l), &mut marks)
        })
        .collect()
}

/// How far round a small loop the surface is looked at, in the loop's radii.
const REACH: f64 = 3.0;
/// How nearly the normals round a hole agree: the length of their mean against their mean
/// length (1 on a plane; 0.61 and more round lumen-synth colons' holes, 0.32 at most round
/// the outlets of Gmsh's cerebral tree).
const COHERENT: f64 = 0.5;
/// Vertices looked at round one loop at most (a loop of 16 vertices on an even mesh has a
/// few hundred within reach).
const MAX_LOOKED_AT: usize = 1 << 14;

#[cfg(test)]
pub(crate) mod tests {
    use super::*;

    /// An open cylinder of radius 1 along z: `rings` rings of `m` vertices, `dz` apart.
    pub(crate) fn cylinder(rings: u32, m: u32, dz: f32) -> Mesh {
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
        Mesh::new(positions, triangles).unwrap()
    }

    #[test]
    fn a_loop_through_a_bowtie_vertex_is_cut_into_its_cycles() {
        let v = |i: u32| VertexId(i);
        let ring = [v(9), v(1), v(2), v(9), v(3), v(4)];
        assert_eq!(cycles(&ring), [vec![v(9), v(1), v(2)], vec![v(9), v(3), v(4)]]);
        assert_eq!(cycles(&ring[..3]), [vec![v(9), v(1), v(2)]]);
    }

    #[test]
    fn a_coarse_tubes_ends_are_openings() {
        let mesh = cylinder(12, 6, 0.5);
        let topology = Topology::build(&mesh).unwrap();
        let loops = topology.boundary_loops();
        assert_eq!(loops.len(), 2);
        let mut marks = vec![false; mesh.vertex_count()];
        for l in 0..2 {
            assert_eq!(loops.group(l).len(), 6);
            assert!(
                fillable(&topology, loops, l)
                    && !is_hole(&mesh, &topology, loops.group(l), &mut marks)
            );
        }
    }

    #[test]
    fn a_dropped_face_is_a_hole_and_is_filled_as_its_neighbours_are_wound() {
        let mut mesh = cylinder(40, 48, 0.1);
        mesh.triangles.to_mut().remove(48 * 2 * 20);
        let topology = Topology::build(&mesh).unwrap();
        let loops = topology.boundary_loops();
        let hole: Vec<usize> = (0..loops.len()).filter(|&l| loops.group(l).len() == 3).collect();
        assert_eq!((loops.len(), hole.len()), (3, 1));
        let mut marks = vec![false; mesh.vertex_count()];
        assert!(is_hole(&mesh, &topology, loops.group(hole[0]), &mut marks));
        // The two ends (48 vertices each), judged the same way, are openings.
        let ends = (0..3).filter(|l| !hole.contains(l));
        assert!(ends.into_iter().all(|l| !is_hole(&mesh, &topology, loops.group(l), &mut marks)));
        assert!(!marks.contains(&true), "the marks are left as they were");
        assert_eq!(holes_among(&mesh, &topology, loops, &[0, 1, 2]), hole);
        let patched = filled(&mesh, loops, &hole).unwrap();
        let t = Topology::build(&patched).unwrap();
        assert_eq!(t.boundary_loops().len(), 2);
        assert!(lumen_mesh::Diagnosis::of(&patched, &t).flipped_edges.is_empty());
    }
}
