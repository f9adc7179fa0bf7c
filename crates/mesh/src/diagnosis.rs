//! What is wrong with a mesh, for `lumen check`: each problem with the elements at fault.

use rayon::prelude::*;

use crate::{Components, FaceId, Mesh, Topology, VertexId};

/// The problems found in a mesh, each listing the elements at fault (ascending).
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Diagnosis {
    /// Edges shared by three or more faces, as ascending vertex pairs.
    pub non_manifold_edges: Vec<[VertexId; 2]>,
    /// Vertices whose faces do not form one fan across manifold edges: a bowtie, where fans
    /// meet only at the vertex, and the ends of every non-manifold edge.
    pub non_manifold_vertices: Vec<VertexId>,
    /// Faces with a repeated vertex index.
    pub degenerate_faces: Vec<FaceId>,
    /// Faces with three distinct vertices but no area (collinear or coincident corners).
    pub zero_area_faces: Vec<FaceId>,
    /// Faces on the same three vertices as an earlier face (the earlier one is not listed).
    pub duplicate_faces: Vec<FaceId>,
    /// Edges whose two faces run along them the same way: the orientation flips there.
    pub flipped_edges: Vec<[VertexId; 2]>,
    /// Vertices on no (non-degenerate) face.
    pub isolated_vertices: Vec<VertexId>,
    /// The connected components, largest first.
    pub components: Vec<ComponentSummary>,
}

/// One connected component's size and shape.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct ComponentSummary {
    /// Non-degenerate faces.
    pub faces: usize,
    /// Vertices on those faces.
    pub vertices: usize,
    /// Boundary loops.
    pub boundary_loops: usize,
    /// Handles (genus) from the Euler characteristic, V - E + F = 2 - 2 g - b; meaningful
    /// only where the component is manifold and consistently oriented.
    pub handles: usize,
}

impl Diagnosis {
    /// Finds every problem of `mesh` (with its `topology`).
    pub fn of(mesh: &Mesh, topology: &Topology) -> Self {
        Self {
            non_manifold_edges: topology.non_manifold_edges().to_vec(),
            non_manifold_vertices: non_manifold_vertices(mesh, topology),
            degenerate_faces: topology.degenerate_faces().to_vec(),
            zero_area_faces: zero_area_faces(mesh),
            duplicate_faces: duplicate_faces(mesh),
            flipped_edges: flipped_edges(mesh, topology),
            isolated_vertices: (0..mesh.vertex_count() as u32)
                .map(VertexId)
                .filter(|&v| !topology.is_used(v))
                .collect(),
            components: components(mesh, topology),
        }
    }

    /// Whether no element is at fault: no non-manifold, degenerate, zero-area, duplicated or
    /// flipped elements and no isolated vertices (the components and their handles are
    /// reported, not judged).
    pub fn is_clean(&self) -> bool {
        self.non_manifold_edges.is_empty()
            && self.non_manifold_vertices.is_empty()
            && self.degenerate_faces.is_empty()
            && self.zero_area_faces.is_empty()
            && self.duplicate_faces.is_empty()
            && self.flipped_edges.is_empty()
            && self.isolated_vertices.is_empty()
    }
}

/// Whether face `f`'s corners span no area, relative to its size (coincident corners
/// included).
pub(crate) fn has_zero_area(mesh: &Mesh, f: FaceId) -> bool {
    let [a, b, c] = mesh.triangle(f).map(|v| mesh.position(v).map(f64::from));
    let sub = |p: [f64; 3], q: [f64; 3]| [p[0] - q[0], p[1] - q[1], p[2] - q[2]];
    let norm2 = |u: [f64; 3]| u[0] * u[0] + u[1] * u[1] + u[2] * u[2];
    let (u, w) = (sub(b, a), sub(c, a));
    let cross = [u[1] * w[2] - u[2] * w[1], u[2] * w[0] - u[0] * w[2], u[0] * w[1] - u[1] * w[0]];
    let longest = norm2(u).max(norm2(w)).max(norm2(sub(c, b)));
    // No height to f32 precision: a point put on a segment rounds off it by a few units in
    // the last place of its coordinates, about 1e-7 of their size.
    let size = [a, b, c].iter().flatten().fold(0.0f64, |m, x| m.max(x.abs()));
    let height_sq = norm2(cross) / longest.max(f64::MIN_POSITIVE);
    height_sq <= (1e-6 * size).powi(2) || norm2(cross) <= 1e-14 * longest * longest
}

fn zero_area_faces(mesh: &Mesh) -> Vec<FaceId> {
    (0..mesh.face_count() as u32)
        .into_par_iter()
        .map(FaceId)
        .filter(|&f| {
            let [a, b, c] = mesh.triangle(f);
            a != b && b != c && c != a && has_zero_area(mesh, f)
        })
        .collect()
}

/// Faces whose sorted vertex triple repeats an earlier face's.
pub(crate) fn duplicate_faces(mesh: &Mesh) -> Vec<FaceId> {
    let mut keyed: Vec<([u32; 3], u32)> = mesh
        .triangles
        .par_iter()
        .enumerate()
        .map(|(f, t)| {
            let mut k = *t;
            k.sort_unstable();
            (k, f as u32)
        })
        .collect();
    keyed.par_sort_unstable();
    let mut out: Vec<FaceId> =
        keyed.windows(2).filter(|w| w[0].0 == w[1].0).map(|w| FaceId(w[1].1)).collect();
    out.sort_unstable();
    out
}

/// Edges whose two faces both run the same way along them: at the edge's origin the target
/// appears twice and never as a face's previous corner. Read from each vertex's own run (the
/// twin of every half-edge would be a lookup in its origin's run each).
fn flipped_edges(mesh: &Mesh, topology: &Topology) -> Vec<[VertexId; 2]> {
    let mut edges: Vec<[VertexId; 2]> = (0..mesh.vertex_count() as u32)
        .into_par_iter()
        .map(VertexId)
        .flat_map_iter(|v| {
            let (targets, prevs) = (topology.targets_from(v), topology.prevs_from(v));
            targets
                .iter()
                .enumerate()
                .filter(move |&(i, w)| {
                    !targets[..i].contains(w)
                        && targets.iter().filter(|&t| t == w).count() == 2
                        && !prevs.contains(w)
                })
                .map(move |(_, &w)| [v.min(w), v.max(w)])
        })
        .collect();
    edges.sort_unstable();
    edges
}

/// Vertices whose faces fall into more than one fan when joined across their shared edges:
/// two faces at `v` are joined across the edge to `w` when they are its only two faces, and
/// every face at `v` lists both its edges at `v` in `v`'s run (as target and as prev).
fn non_manifold_vertices(mesh: &Mesh, topology: &Topology) -> Vec<VertexId> {
    (0..mesh.vertex_count() as u32)
        .into_par_iter()
        .map(VertexId)
        .filter(|&v| {
            let (targets, prevs) = (topology.targets_from(v), topology.prevs_from(v));
            if targets.len() < 2 {
                return false;
            }
            // A union-find over the few faces around v.
            let mut parent: Vec<usize> = (0..targets.len()).collect();
            fn root(parent: &mut [usize], mut i: usize) -> usize {
                while parent[i] != i {
                    parent[i] = parent[parent[i]];
                    i = parent[i];
                }
                i
            }
            for &w in targets.iter().chain(prevs) {
                let mut on_edge = (0..targets.len()).filter(|&i| targets[i] == w || prevs[i] == w);
                if let (Some(i), Some(j), None) = (on_edge.next(), on_edge.next(), on_edge.next()) {
                    let (a, b) = (root(&mut parent, i), root(&mut parent, j));
                    parent[a] = b;
                }
            }
            let first = root(&mut parent, 0);
            (1..targets.len()).any(|i| root(&mut parent, i) != first)
        })
        .collect()
}

fn components(mesh: &Mesh, topology: &Topology) -> Vec<ComponentSummary> {
    let labels = Components::build(mesh);
    let n = labels.count();
    let (mut faces, mut vertices, mut loops) = (vec![0usize; n], vec![0usize; n], vec![0usize; n]);
    let mut edges = vec![0i64; n];
    for t in &mesh.triangles {
        // Degenerate faces (a repeated vertex) are not in the topology.
        if t[0] == t[1] || t[1] == t[2] || t[2] == t[0] {
            continue;
        }
        let Some(c) = labels.of(VertexId(t[0])) else { continue };
        faces[c as usize] += 1;
    }
    for v in (0..mesh.vertex_count() as u32).map(VertexId) {
        if let (true, Some(c)) = (topology.is_used(v), labels.of(v)) {
            vertices[c as usize] += 1;
            // Each edge once, at its lower end.
            edges[c as usize] += topology.neighbours(v).filter(|&w| w > v).count() as i64;
        }
    }
    for lp in topology.boundary_loops().iter() {
        if let Some(c) = lp.first().and_then(|&v| labels.of(v)) {
            loops[c as usize] += 1;
        }
    }
    let mut out: Vec<ComponentSummary> = (0..n)
        .map(|c| {
            let euler = vertices[c] as i64 - edges[c] + faces[c] as i64;
            let handles = ((2 - euler - loops[c] as i64) / 2).max(0) as usize;
            ComponentSummary {
                faces: faces[c],
                vertices: vertices[c],
                boundary_loops: loops[c],
                handles,
            }
        })
        .filter(|c| c.faces > 0)
        .collect();
    out.sort_by_key(|c| std::cmp::Reverse(c.faces));
    out
}
