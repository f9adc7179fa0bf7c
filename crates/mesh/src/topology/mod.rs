//! Mesh topology, built once from the index buffer.
//!
//! - [`vertex_half_edges`]: vertex to outgoing half-edges (and so to faces), a counting sort.
//! - [`twins`]: the edges counted (external, non-manifold), and the twin of a half-edge
//!   found in its origin's run when asked.
//! - [`boundary_loops`]: external edges chained into ordered vertex cycles.
//! - [`neighbours`]: vertex adjacency, from the outgoing runs plus what they miss.

mod boundary_loops;
mod neighbours;
mod shared_slots;
mod twins;
mod vertex_half_edges;

use crate::{Csr, FaceId, HalfEdgeId, Mesh, MeshError, VertexId};

/// Everything the centerline algorithms need to know about how a mesh is connected.
///
/// Built by [`Topology::build`] in parallel. Every relation is a flat buffer indexed by id.
#[derive(Clone, Debug, PartialEq)]
pub struct Topology {
    vertex_half_edges: vertex_half_edges::VertexRuns,
    boundary_half_edges: Vec<HalfEdgeId>,
    interior_half_edges: usize,
    boundary_loops: Csr<VertexId>,
    vertex_flags: Vec<u8>,
    non_manifold_edges: Vec<[VertexId; 2]>,
    degenerate_faces: Vec<FaceId>,
}

impl Topology {
    /// Builds the topology of `mesh` from its index buffer, checking the indices first.
    ///
    /// Non-manifold edges (three or more faces) are reported by
    /// [`Topology::non_manifold_edges`] and left without twins, never linked arbitrarily;
    /// faces with a repeated vertex are reported by [`Topology::degenerate_faces`] and take
    /// no part in the topology.
    pub fn build(mesh: &Mesh) -> Result<Self, MeshError> {
        // Half-edge ids are 3 * face + corner.
        if mesh.triangles.len() >= (u32::MAX / 3) as usize {
            return Err(MeshError::TooLarge { what: "face", count: mesh.triangles.len() });
        }
        let (vertex_half_edges, degenerate_faces) = vertex_half_edges::vertex_half_edges(mesh)?;
        let census = twins::census(&vertex_half_edges);
        let boundary_loops =
            boundary_loops::boundary_loops(mesh, &vertex_half_edges, &census.boundary);
        Ok(Self {
            vertex_half_edges,
            boundary_half_edges: census.boundary,
            interior_half_edges: census.interior_half_edges,
            boundary_loops,
            vertex_flags: census.vertex_flags,
            non_manifold_edges: census.non_manifold,
            degenerate_faces,
        })
    }

    /// Half-edges leaving vertex `v`, ascending; their faces are the faces around `v`.
    #[inline]
    pub fn half_edges_from(&self, v: VertexId) -> &[HalfEdgeId] {
        self.vertex_half_edges.half_edges(v.idx())
    }

    /// The vertices the half-edges of [`Topology::half_edges_from`] point to, in the same
    /// order.
    #[inline]
    pub fn targets_from(&self, v: VertexId) -> &[VertexId] {
        self.vertex_half_edges.targets(v.idx())
    }

    /// The faces' corners before `v` for the half-edges of [`Topology::half_edges_from`], in
    /// the same order: the origins of the half-edges coming in to `v`.
    #[inline]
    pub fn prevs_from(&self, v: VertexId) -> &[VertexId] {
        self.vertex_half_edges.prevs(v.idx())
    }

    /// The twin of `h` (a half-edge of `mesh`, the mesh this was built from): the half-edge
    /// of the other face on the same edge, or [`HalfEdgeId::NONE`] on a boundary or
    /// non-manifold edge or a degenerate face.
    ///
    /// Found in the run of `h`'s origin, a few entries: O(degree).
    #[inline]
    pub fn twin(&self, mesh: &Mesh, h: HalfEdgeId) -> HalfEdgeId {
        twins::twin(mesh, &self.vertex_half_edges, &self.vertex_flags, h).0
    }

    /// [`Topology::twin`] of `h`, which leaves `origin` for `target` (its face not degenerate),
    /// with the twin face's third corner (the vertex off the edge) where the faces agree on
    /// orientation and it can be read from `origin`'s run, else [`VertexId::NONE`]: a walk
    /// from face to face then never loads a face's indices.
    #[inline]
    pub fn twin_and_apex(
        &self,
        h: HalfEdgeId,
        origin: VertexId,
        target: VertexId,
    ) -> (HalfEdgeId, VertexId) {
        twins::twin_and_apex(&self.vertex_half_edges, &self.vertex_flags, h, origin.idx(), target)
    }

    /// Asks the cache for `v`'s position in `mesh`.
    #[inline]
    pub fn prefetch_position(&self, mesh: &Mesh, v: VertexId) {
        prefetch(mesh.positions.as_ptr().wrapping_add(v.idx()));
    }

    /// Asks the cache for `v`'s position in `mesh` and its whole run (all three arrays): what
    /// a walk across faces reads at a new vertex. Reads where the run starts, so `v` must be
    /// a vertex of the mesh.
    #[inline]
    pub fn prefetch_vertex(&self, mesh: &Mesh, v: VertexId) {
        self.prefetch_position(mesh, v);
        prefetch(self.vertex_flags.as_ptr().wrapping_add(v.idx()));
        let runs = &self.vertex_half_edges;
        let start = runs.range(v.idx()).start;
        prefetch(runs.prevs.as_ptr().wrapping_add(start));
        prefetch(runs.targets.as_ptr().wrapping_add(start));
        prefetch(runs.half_edges.as_ptr().wrapping_add(start));
    }

    /// How many faces share the edge of `h` (0 on a degenerate face).
    #[inline]
    pub fn edge_face_count(&self, mesh: &Mesh, h: HalfEdgeId) -> u32 {
        twins::twin(mesh, &self.vertex_half_edges, &self.vertex_flags, h).1
    }

    /// Whether `h` lies on an external edge: an edge that bounds exactly one triangle.
    #[inline]
    pub fn is_boundary(&self, h: HalfEdgeId) -> bool {
        self.boundary_half_edges.binary_search(&h).is_ok()
    }

    /// Boundary loops: each an ordered cycle of external vertices.
    pub fn boundary_loops(&self) -> &Csr<VertexId> {
        &self.boundary_loops
    }

    /// The distinct neighbours of vertex `v`: the vertices it shares an edge with.
    #[inline]
    pub fn neighbours(&self, v: VertexId) -> impl Iterator<Item = VertexId> + '_ {
        neighbours::neighbours(&self.vertex_half_edges, &self.vertex_flags, v)
    }

    /// Calls `f` with each distinct neighbour of `v`, in the order of [`Topology::neighbours`].
    ///
    /// The same as iterating those, but with the common case as a plain loop: the front of
    /// the centerline methods spends most of its time here.
    #[inline]
    pub fn for_each_neighbour(&self, v: VertexId, mut f: impl FnMut(VertexId)) {
        if self.vertex_flags[v.idx()] & neighbours::SLOW == 0 {
            for &w in self.vertex_half_edges.targets(v.idx()) {
                f(w);
            }
        } else {
            self.neighbours(v).for_each(f);
        }
    }

    /// Asks the cache for where `v`'s run of neighbours starts (and its flags), a few
    /// vertices before the front reaches it: a breadth-first front visits the vertices in no
    /// order the memory knows, and waits on each of these loads otherwise.
    #[inline]
    pub fn prefetch_run_start(&self, v: VertexId) {
        prefetch(self.vertex_half_edges.offsets_ptr(v.idx()));
        prefetch(self.vertex_flags.as_ptr().wrapping_add(v.idx()));
    }

    /// Asks the cache for `v`'s run of neighbours itself (after [`Topology::prefetch_run_start`]
    /// has had time to bring its start in).
    #[inline]
    pub fn prefetch_run(&self, v: VertexId) {
        prefetch(self.vertex_half_edges.targets_ptr(v.idx()));
    }

    /// Whether `v` is on at least one (non-degenerate) face.
    #[inline]
    pub fn is_used(&self, v: VertexId) -> bool {
        !self.vertex_half_edges.range(v.idx()).is_empty()
    }

    /// Edges shared by three or more faces, as ascending vertex pairs, sorted.
    pub fn non_manifold_edges(&self) -> &[[VertexId; 2]] {
        &self.non_manifold_edges
    }

    /// Faces with a repeated vertex index, left out of the topology.
    pub fn degenerate_faces(&self) -> &[FaceId] {
        &self.degenerate_faces
    }

    /// The number of distinct edges (non-degenerate faces only).
    pub fn edge_count(&self) -> usize {
        self.boundary_half_edges.len()
            + self.interior_half_edges / 2
            + self.non_manifold_edges.len()
    }
}

/// A hint to load the cache line holding `p`; no-op off x86-64. Never faults, whatever `p`.
#[inline(always)]
pub(crate) fn prefetch<T>(p: *const T) {
    #[cfg(target_arch = "x86_64")]
    // SAFETY: a prefetch is a hint: it does not read `p` in the language's sense and never
    // faults, whatever the address.
    unsafe {
        std::arch::x86_64::_mm_prefetch(p.cast::<i8>(), std::arch::x86_64::_MM_HINT_T0);
    }
    #[cfg(not(target_arch = "x86_64"))]
    let _ = p;
}
