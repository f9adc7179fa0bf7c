//! The moving section advanced as a breadth-first front (the paper's section 2.3).

use lumen_mesh::{Csr, Mesh, Topology, VertexId};

use crate::clustering::EndSections;

/// The sections in order from inlet to outlet: each a set of vertices.
///
/// Stored flat (offsets plus vertices); every vertex reached is in exactly one section.
#[derive(Clone, Debug, PartialEq)]
pub struct Sections {
    sections: Csr<VertexId>,
}

impl Sections {
    pub(crate) fn from_csr(sections: Csr<VertexId>) -> Self {
        Self { sections }
    }

    /// The sections as groups of vertices.
    pub fn as_csr(&self) -> &Csr<VertexId> {
        &self.sections
    }

    /// Number of sections.
    pub fn len(&self) -> usize {
        self.sections.len()
    }

    /// Whether there are none.
    pub fn is_empty(&self) -> bool {
        self.sections.is_empty()
    }

    /// Vertices in all sections together (each vertex is in at most one).
    pub fn vertex_count(&self) -> usize {
        self.sections.values().len()
    }

    /// Iterates over the sections from inlet to outlet.
    pub fn iter(&self) -> impl ExactSizeIterator<Item = &[VertexId]> + '_ {
        self.sections.iter()
    }
}

/// Advances the moving section from the inlet until no vertex is left, then ends with the
/// reference section (the outlet).
///
/// The paper removes the moving section from the mesh and takes the new boundary, less the
/// reference section, as the next moving section. Read literally (drop every triangle that
/// touches the section) that skips the vertices whose every triangle touches the section: on
/// irregular meshes they end up in no section at all. lumen takes the breadth-first reading
/// instead: the next section is every unvisited neighbour of the current one, outlet
/// vertices excepted. Each section then comes from the previous one and the visited marks
/// alone, every vertex of the component lands in exactly one section, and the whole front
/// costs O(V + E): it is one BFS queue cut into levels.
pub fn sections(mesh: &Mesh, topology: &Topology, ends: &EndSections) -> Sections {
    sections_avoiding(mesh, topology, ends, &[])
}

/// [`sections`] on the surface with the vertices marked in `blocked` taken out (none if it is
/// empty): a handle cut open.
pub(crate) fn sections_avoiding(
    mesh: &Mesh,
    topology: &Topology,
    ends: &EndSections,
    blocked: &[bool],
) -> Sections {
    let n = mesh.vertex_count();
    let mut visited = if blocked.is_empty() { vec![false; n] } else { blocked.to_vec() };
    // The queue itself is the flat section buffer: level k is queue[offsets[k]..offsets[k+1]].
    // Every vertex enters it at most once, so n slots (plus one scratch slot) are enough. A
    // loop through a bowtie vertex lists it twice, and the two ends may share one: each end
    // keeps only the vertices not taken yet.
    let mut queue: Vec<VertexId> = vec![VertexId::NONE; n + 1];
    let mut len = 0;
    for &v in &ends.inlet {
        if !std::mem::replace(&mut visited[v.idx()], true) {
            queue[len] = v;
            len += 1;
        }
    }
    let outlet: Vec<VertexId> = ends
        .outlet
        .iter()
        .copied()
        .filter(|v| !std::mem::replace(&mut visited[v.idx()], true))
        .collect();
    let mut offsets: Vec<u32> = vec![0];
    let mut start = 0;
    while start < len {
        let end = len;
        offsets.push(end as u32);
        for i in start..end {
            // Branch-free: the neighbour is always written at the end of the queue and the
            // queue only grows when it was new. Whether a neighbour is new is a coin toss,
            // and a mispredicted branch per edge cost more than the whole rest of the loop.
            topology.for_each_neighbour(queue[i], |w| {
                let new = !visited[w.idx()];
                visited[w.idx()] = true;
                queue[len] = w;
                len += new as usize;
            });
        }
        start = end;
    }
    queue.truncate(len);
    if !outlet.is_empty() {
        queue.extend_from_slice(&outlet);
        offsets.push(queue.len() as u32);
    }
    Sections { sections: Csr::from_parts(offsets, queue) }
}
