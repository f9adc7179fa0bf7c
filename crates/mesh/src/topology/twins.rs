//! Twin half-edges and the number of faces on each edge, matched within each vertex's run:
//! counted once for the whole mesh, looked up one at a time where asked.

use rayon::prelude::*;

use super::neighbours::SLOW;
use super::vertex_half_edges::{is_degenerate, VertexRuns};
use crate::{HalfEdgeId, Mesh, VertexId};

/// What one pass over every vertex's run learns about the edges.
pub(crate) struct Census {
    /// Per vertex, [`SLOW`] where its outgoing targets alone are not its neighbours.
    pub vertex_flags: Vec<u8>,
    /// The half-edges of external edges (one face), ascending.
    pub boundary: Vec<HalfEdgeId>,
    /// Edges with three or more faces, as ascending vertex pairs, sorted and deduplicated.
    pub non_manifold: Vec<[VertexId; 2]>,
    /// Half-edges whose edge has exactly two faces.
    pub interior_half_edges: usize,
}

/// The twin of `h`, leaving `v` for `w`, and how many faces share its edge, from `v`'s run.
///
/// Each vertex's run lists, per face at the vertex, the half-edge leaving it (to `target`)
/// and, through `prev`, the half-edge of the same face coming in. So every half-edge on an
/// edge `{v, w}` is in `v`'s run: those `v -> w` as targets, those `w -> v` as prevs. An
/// edge with three or more faces is non-manifold: its half-edges get no twin rather than an
/// arbitrary one. Two faces whose half-edges run the same way (faces that disagree on
/// orientation) are each other's twins.
#[inline]
pub(crate) fn twin_in_run(
    out: &VertexRuns,
    v: usize,
    w: VertexId,
    h: HalfEdgeId,
) -> (HalfEdgeId, u32) {
    let (targets, prevs, half_edges) = (out.targets(v), out.prevs(v), out.half_edges(v));
    let same = targets.iter().filter(|&&t| t == w).count() as u32;
    let back = prevs.iter().filter(|&&p| p == w).count() as u32;
    let matched = |keys: &[VertexId], skip: HalfEdgeId| {
        keys.iter()
            .zip(half_edges)
            .find(|&(&k, &g)| k == w && g != skip)
            .map_or(HalfEdgeId::NONE, |(_, &g)| g)
    };
    let faces = same + back;
    let twin = match (faces, back) {
        // The face's half-edge coming in from w runs w -> v.
        (2, 1) => matched(prevs, HalfEdgeId::NONE).prev(),
        (2, _) => matched(targets, h),
        _ => HalfEdgeId::NONE,
    };
    (twin, faces)
}

/// [`twin_in_run`] for any half-edge of `mesh`: (NONE, 0) on a degenerate face.
#[inline]
pub(crate) fn twin(
    mesh: &Mesh,
    out: &VertexRuns,
    flags: &[u8],
    h: HalfEdgeId,
) -> (HalfEdgeId, u32) {
    let t = &mesh.triangles[h.face().idx()];
    if is_degenerate(t) {
        return (HalfEdgeId::NONE, 0);
    }
    let c = h.corner() as usize;
    let (v, w) = (t[c] as usize, VertexId(t[(c + 1) % 3]));
    match coming_in(out, flags, v, w) {
        Some(i) => (out.half_edges(v)[i].prev(), 2),
        None => twin_in_run(out, v, w, h),
    }
}

/// [`twin`] of `h`, which leaves `v` for `w` on a non-degenerate face, and the twin face's
/// third corner where it is known without loading that face (else `VertexId::NONE`).
///
/// Where [`coming_in`] finds the twin, the run entry that holds the twin's successor also
/// names its target, the twin face's corner off the edge. A walk across faces then needs no
/// face's indices: one dependent load fewer per face (the run's three arrays are asked for
/// together).
#[inline]
pub(crate) fn twin_and_apex(
    out: &VertexRuns,
    flags: &[u8],
    h: HalfEdgeId,
    v: usize,
    w: VertexId,
) -> (HalfEdgeId, VertexId) {
    let start = out.range(v).start;
    super::prefetch(out.targets.as_ptr().wrapping_add(start));
    super::prefetch(out.half_edges.as_ptr().wrapping_add(start));
    match coming_in(out, flags, v, w) {
        Some(i) => (out.half_edges[start + i].prev(), out.targets[start + i]),
        None => (twin_in_run(out, v, w, h).0, VertexId::NONE),
    }
}

/// Where in `v`'s run the face coming in from `w` is, at a vertex not flagged [`SLOW`]: there
/// every edge has two faces, one each way, so that face holds the twin of `v -> w`, found in
/// one scan. `None` elsewhere, or where no face comes in from `w` (faces that disagree on
/// orientation, a boundary edge): [`twin_in_run`] decides.
#[inline]
fn coming_in(out: &VertexRuns, flags: &[u8], v: usize, w: VertexId) -> Option<usize> {
    if flags[v] & SLOW != 0 {
        return None;
    }
    out.prevs(v).iter().position(|&p| p == w)
}

/// Whether the prevs of a run are its targets in some order, each once: the faces round the
/// vertex close up, consistently oriented, and every edge at it has two faces. The common case,
/// checked without a branch per entry for runs of up to [`FAN`] (a branch on each comparison
/// mispredicts often enough to dominate the census).
#[inline]
fn closed_fan(targets: &[VertexId], prevs: &[VertexId]) -> bool {
    let d = targets.len();
    if d > FAN || prevs.len() != d {
        return false;
    }
    let mut t = [u32::MAX; FAN];
    t.iter_mut().zip(targets).for_each(|(x, v)| *x = v.0);
    // Each prev equals exactly one target and together they cover all: then no target repeats
    // (a prev equal to it would match twice, and without one it stays uncovered) and no prev
    // does (d prevs with one bit each cover d targets only if they are distinct).
    let (mut covered, mut single) = (0u32, true);
    for p in prevs {
        let hits = t.iter().enumerate().fold(0u32, |m, (k, &x)| m | (((x == p.0) as u32) << k));
        single &= hits.count_ones() == 1;
        covered |= hits;
    }
    single && covered == (1u32 << d) - 1
}

/// Longest run [`closed_fan`] checks; longer ones take the general path. A vertex has six
/// neighbours on average, and at most 2% of any real surface's in `../shared` have more than
/// eight; sixteen lanes took the census twice as long.
const FAN: usize = 8;

/// Every vertex's run read once, in parallel: which vertices need the slow neighbour walk,
/// the external and non-manifold edges, the interior ones counted.
///
/// Nothing is written per half-edge: a table of twins would be written in half-edge order,
/// scattered across the vertices' runs, and the centerline needs twins only on the faces its
/// cuts visit ([`twin`] finds those in the run).
pub(crate) fn census(out: &VertexRuns) -> Census {
    const BLOCK: usize = 4096;
    let nv = out.len();
    let mut vertex_flags = vec![0u8; nv];
    let found = vertex_flags
        .par_chunks_mut(BLOCK)
        .enumerate()
        .map(|(block, flags)| {
            let (mut boundary, mut non_manifold, mut interior) = (Vec::new(), Vec::new(), 0);
            for (i, flag) in flags.iter_mut().enumerate() {
                let v = block * BLOCK + i;
                let (targets, prevs, half_edges) =
                    (out.targets(v), out.prevs(v), out.half_edges(v));
                if closed_fan(targets, prevs) {
                    interior += targets.len();
                    continue;
                }
                let distinct = |keys: &[VertexId]| {
                    keys.iter().enumerate().all(|(i, k)| !keys[..i].contains(k))
                };
                if distinct(targets) && distinct(prevs) {
                    // The common case: each edge at v once each way at most, so an edge has
                    // two faces exactly when its target is also some face's prev.
                    let mut backs = 0;
                    for (&w, &h) in targets.iter().zip(half_edges) {
                        if prevs.contains(&w) {
                            backs += 1;
                        } else {
                            boundary.push(h);
                        }
                    }
                    interior += backs;
                    // Every prev is among the targets exactly when each target found one;
                    // a prev that is not (a boundary edge, or faces that disagree on
                    // orientation) is a neighbour the targets miss.
                    if backs != targets.len() {
                        *flag |= SLOW;
                    }
                    continue;
                }
                *flag |= SLOW;
                for (&w, &h) in targets.iter().zip(half_edges) {
                    match twin_in_run(out, v, w, h).1 {
                        1 => boundary.push(h),
                        2 => interior += 1,
                        _ => {
                            let v = VertexId(v as u32);
                            non_manifold.push([v.min(w), v.max(w)]);
                        }
                    }
                }
            }
            (boundary, non_manifold, interior)
        })
        .reduce(
            || (Vec::new(), Vec::new(), 0),
            |mut a, b| {
                a.0.extend(b.0);
                a.1.extend(b.1);
                (a.0, a.1, a.2 + b.2)
            },
        );
    let (mut boundary, mut non_manifold, interior_half_edges) = found;
    boundary.sort_unstable();
    non_manifold.sort_unstable();
    non_manifold.dedup();
    Census { vertex_flags, boundary, non_manifold, interior_half_edges }
}

#[cfg(test)]
mod tests {
    use proptest::prelude::*;

    use super::{closed_fan, FAN};
    use crate::VertexId;

    proptest! {
        /// Against its definition by sorting: the prevs are the targets reordered, no vertex
        /// twice, and the run short enough.
        #[test]
        fn closed_fan_is_a_permutation_without_repeats(
            targets in prop::collection::vec(0u32..12, 0..20),
            shuffle in prop::collection::vec(0usize..20, 0..20),
            change in prop::option::of((0usize..20, 0u32..12)),
        ) {
            let mut prevs = targets.clone();
            for (i, &j) in shuffle.iter().enumerate() {
                if !prevs.is_empty() {
                    let n = prevs.len();
                    prevs.swap(i % n, j % n);
                }
            }
            if let (Some((i, v)), false) = (change, prevs.is_empty()) {
                let n = prevs.len();
                prevs[i % n] = v;
            }
            let (mut a, mut b) = (targets.clone(), prevs.clone());
            a.sort_unstable();
            b.sort_unstable();
            let distinct = a.windows(2).all(|w| w[0] != w[1]);
            let expected = targets.len() <= FAN && distinct && a == b;
            let ids = |x: &[u32]| x.iter().map(|&v| VertexId(v)).collect::<Vec<_>>();
            prop_assert_eq!(closed_fan(&ids(&targets), &ids(&prevs)), expected);
        }
    }
}
