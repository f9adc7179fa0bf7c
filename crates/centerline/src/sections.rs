//! The moving section advanced as a breadth-first front (the paper's section 2.3).

use lumen_mesh::{Csr, Mesh, Topology, VertexId};

use crate::clustering::EndSections;
use crate::cycles::find;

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
            prefetch_ahead(topology, &queue, i, len);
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

/// What the front's pass learns about how its levels hang together, for
/// [`front_tree`](crate::front_tree::front_tree): indexed by position in the front's queue
/// (the sections less the held outlet), where each level is a contiguous run.
pub(crate) struct Joins {
    /// The queue position of each vertex (`NONE` outside the front: held, blocked or never
    /// reached).
    pub pos: Vec<u32>,
    /// Union-find over the queue by the edges within each level: a root is its piece's lowest
    /// position.
    pub dsu: Vec<u32>,
    /// The lowest and highest positions each touches in the level before (`NONE`, 0 for
    /// none).
    pub up: Vec<(u32, u32)>,
    /// Whether each level is one piece: every position's root is the level's first, which
    /// the front's tree then need not look for.
    pub whole: Vec<bool>,
}

const NONE: u32 = u32::MAX;
/// The room in the front's loop for a vertex's neighbours earlier in its level, listed for
/// its joins: it holds fewer than this many (a ring's vertex has one or two).
const SAME: usize = 16;
/// A vertex the front does not enter (held or blocked), until the end of the pass.
const HELD: u32 = NONE - 1;

/// [`sections_avoiding`] with the levels' pieces joined in the same pass: when a vertex is
/// taken from the queue, its level and the one before are complete, so its edges within the
/// level and to the level before are known then, and a second pass over every edge is saved.
pub(crate) fn joined_sections(
    mesh: &Mesh,
    topology: &Topology,
    ends: &EndSections,
    blocked: &[bool],
) -> (Sections, Joins) {
    let n = mesh.vertex_count();
    let mut pos = vec![NONE; n];
    for (v, _) in blocked.iter().enumerate().filter(|(_, &b)| b) {
        pos[v] = HELD;
    }
    let mut queue: Vec<VertexId> = vec![VertexId::NONE; n + 1];
    let mut len = 0;
    for &v in &ends.inlet {
        if pos[v.idx()] == NONE {
            pos[v.idx()] = len as u32;
            queue[len] = v;
            len += 1;
        }
    }
    let outlet: Vec<VertexId> = ends
        .outlet
        .iter()
        .copied()
        .filter(|v| {
            // A vertex of both ends stays where the inlet put it.
            let new = pos[v.idx()] == NONE;
            if new {
                pos[v.idx()] = HELD;
            }
            new
        })
        .collect();
    let mut dsu: Vec<u32> = Vec::with_capacity(n);
    let mut up: Vec<(u32, u32)> = Vec::with_capacity(n);
    let mut whole = Vec::new();
    let mut offsets: Vec<u32> = vec![0];
    let (mut before, mut start) = (0u32, 0);
    while start < len {
        let end = len;
        offsets.push(end as u32);
        let a = start as u32;
        // Each vertex comes in as a piece of its own, and each join of two roots is one less.
        let mut pieces = end - start;
        for i in a..end as u32 {
            prefetch_ahead(topology, &queue, i as usize, len);
            dsu.push(i);
            // The neighbour is written at the end of the queue whether new or not (a branch
            // on it is a coin toss); one in the level before counts without a branch too, and
            // one earlier in this level is listed for the joins after the loop: a branch on it
            // in the loop, mispredicted, threw away the loads the loop had in flight.
            let (mut lo, mut hi) = (NONE, 0);
            let mut same = [0u32; SAME];
            let mut count = 0;
            topology.for_each_neighbour(queue[i as usize], |w| {
                let j = pos[w.idx()];
                let new = j == NONE;
                pos[w.idx()] = if new { len as u32 } else { j };
                queue[len] = w;
                len += new as usize;
                let earlier = j.wrapping_sub(before) < a - before;
                lo = lo.min(if earlier { j } else { NONE });
                hi = hi.max(if earlier { j } else { 0 });
                same[count % SAME] = j;
                count += (j.wrapping_sub(a) < i - a) as usize;
            });
            up.push((lo, if lo == NONE { 0 } else { hi }));
            let mut root = i;
            let mut join = |j: u32| {
                let other = find(&mut dsu, j);
                dsu[root.max(other) as usize] = root.min(other);
                pieces -= usize::from(other != root);
                root = root.min(other);
            };
            // Every neighbour is written at `count`: once it reaches SAME, one that does not
            // count lands on the first listed.
            if count < SAME {
                same[..count].iter().for_each(|&j| join(j));
            } else {
                // As many as the list holds or more (a vertex of many faces): the same
                // neighbours, in the same order, again.
                let mut all = Vec::with_capacity(count);
                topology.for_each_neighbour(queue[i as usize], |w| {
                    let j = pos[w.idx()];
                    if j.wrapping_sub(a) < i - a {
                        all.push(j);
                    }
                });
                all.into_iter().for_each(join);
            }
        }
        whole.push(pieces == 1);
        (before, start) = (a, end);
    }
    queue.truncate(len);
    for &v in &outlet {
        pos[v.idx()] = NONE;
    }
    for (v, _) in blocked.iter().enumerate().filter(|(_, &b)| b) {
        pos[v] = NONE;
    }
    if !outlet.is_empty() {
        queue.extend_from_slice(&outlet);
        offsets.push(queue.len() as u32);
    }
    (Sections { sections: Csr::from_parts(offsets, queue) }, Joins { pos, dsu, up, whole })
}

/// How many vertices ahead of the front's current one the start of its run, and then the run
/// itself, are asked for: the front visits the vertices in no order the memory knows, and
/// without the hint each vertex waits for its loads in turn (1M colon, whole process: 0.93
/// of the time; the pairs from 12 and 4 to 64 and 32 tried in the same run gave 0.90-0.93).
const START_AHEAD: usize = 16;
const RUN_AHEAD: usize = 8;

/// Prefetches for the vertices `RUN_AHEAD` and `START_AHEAD` after position `i` of `queue`,
/// where those are queued already (before `len`).
#[inline]
fn prefetch_ahead(topology: &Topology, queue: &[VertexId], i: usize, len: usize) {
    if i + START_AHEAD < len {
        topology.prefetch_run_start(queue[i + START_AHEAD]);
    }
    if i + RUN_AHEAD < len {
        topology.prefetch_run(queue[i + RUN_AHEAD]);
    }
}

#[cfg(test)]
mod tests {
    use lumen_mesh::{Mesh, Topology, VertexId};

    use super::{joined_sections, sections, NONE, SAME};
    use crate::clustering::EndSections;
    use crate::cycles::find;
    use crate::holes::tests::cylinder;

    #[test]
    fn the_joins_are_each_levels_pieces_and_each_vertexs_span_in_the_level_before() {
        // Spikes v_j on a loop u_j, joined to one another through c alone (each by a face
        // with a vertex x_j beyond); c comes last into their level, from the last u, with
        // about n of them before it: as many as the front's list holds, and fewer and more.
        let mut earlier_counts = Vec::new();
        for n in (SAME as u32 - 2..=SAME as u32 + 3).chain([3 * SAME as u32]) {
            earlier_counts.push(check_joins_on_spikes(n));
        }
        assert!(earlier_counts.contains(&(SAME - 1)), "{earlier_counts:?}");
        assert!(earlier_counts.contains(&SAME), "{earlier_counts:?}");
        assert!(earlier_counts.iter().any(|&c| c > SAME), "{earlier_counts:?}");
    }

    /// The joins on the spikes of `n` checked against a search over each level's own edges;
    /// returns the most neighbours earlier in its level any vertex has.
    fn check_joins_on_spikes(n: u32) -> usize {
        let (u, v, x, c, y) =
            (|j: u32| j % n, |j: u32| n + j, |j: u32| 2 * n + j, 3 * n, 3 * n + 1);
        let mut triangles: Vec<[u32; 3]> = (0..n).map(|j| [u(j), u(j + 1), v(j)]).collect();
        triangles.extend((0..n).map(|j| [v(j), c, x(j)]));
        triangles.push([u(n - 1), c, y]);
        let positions = (0..3 * n + 2).map(|i| [i as f32, (i * i) as f32, 0.0]).collect();
        let mesh = Mesh::new(positions, triangles).unwrap();
        let topology = Topology::build(&mesh).unwrap();
        let ends = EndSections { inlet: (0..n).map(VertexId).collect(), outlet: Vec::new() };
        let (s, mut joins) = joined_sections(&mesh, &topology, &ends, &[]);
        let front = &s.as_csr().values()[..joins.dsu.len()];
        let offsets = s.as_csr().offsets();
        let pos = |v: VertexId| front.iter().position(|&w| w == v).map(|i| i as u32);
        let mut most_earlier = 0;
        for k in 0..offsets.len() - 1 {
            let (a, b) = (offsets[k], offsets[k + 1].min(front.len() as u32));
            let within = |v: VertexId| pos(v).filter(|&j| (a..b).contains(&j));
            // The level's pieces by a search over its own edges: each root is the piece's
            // lowest position.
            let mut root = vec![NONE; (b - a) as usize];
            for start in a..b {
                if root[(start - a) as usize] != NONE {
                    continue;
                }
                let mut stack = vec![start];
                root[(start - a) as usize] = start;
                while let Some(i) = stack.pop() {
                    topology.for_each_neighbour(front[i as usize], |w| {
                        if let Some(j) = within(w) {
                            if root[(j - a) as usize] == NONE {
                                root[(j - a) as usize] = start;
                                stack.push(j);
                            }
                        }
                    });
                }
            }
            assert_eq!(joins.whole[k], root.iter().all(|&r| r == a), "level {k}");
            for i in a..b {
                assert_eq!(find(&mut joins.dsu, i), root[(i - a) as usize], "position {i}");
                let (mut lo, mut hi, mut earlier) = (NONE, 0, 0);
                topology.for_each_neighbour(front[i as usize], |w| {
                    let j = pos(w).unwrap_or(NONE);
                    if k > 0 && (offsets[k - 1]..a).contains(&j) {
                        (lo, hi) = (lo.min(j), hi.max(j));
                    }
                    earlier += usize::from((a..i).contains(&j));
                });
                assert_eq!(joins.up[i as usize], (lo, if lo == NONE { 0 } else { hi }), "{i}");
                most_earlier = most_earlier.max(earlier);
            }
        }
        assert_eq!(find(&mut joins.dsu, pos(VertexId(c)).unwrap()), offsets[1], "one piece");
        // The loop and the spikes with c are whole; the x beyond them are not.
        assert_eq!(&joins.whole[..3], [true, true, false]);
        most_earlier
    }

    #[test]
    fn the_joined_front_keeps_the_plain_fronts_levels_and_positions() {
        let mesh = cylinder(9, 12, 1.0);
        let topology = Topology::build(&mesh).unwrap();
        let ring = |r: u32| (r * 12..r * 12 + 12).map(VertexId).collect::<Vec<_>>();
        // The second end shares a vertex with the first (as a seam left open does), and lists
        // one twice; a blocked vertex is never entered.
        let mut outlet = ring(8);
        outlet.extend([VertexId(0), VertexId(100)]);
        let ends = EndSections { inlet: ring(0), outlet };
        for blocked in [vec![], (0..108).map(|v| v == 50).collect()] {
            let (s, joins) = joined_sections(&mesh, &topology, &ends, &blocked);
            if blocked.is_empty() {
                assert_eq!(s, sections(&mesh, &topology, &ends));
            }
            let front = &s.as_csr().values()[..joins.dsu.len()];
            for v in 0..mesh.vertex_count() {
                match front.iter().position(|w| w.idx() == v) {
                    Some(i) => assert_eq!(joins.pos[v], i as u32, "vertex {v}"),
                    None => assert_eq!(joins.pos[v], NONE, "vertex {v}"),
                }
            }
            assert_eq!(front.contains(&VertexId(50)), blocked.is_empty());
        }
    }
}
