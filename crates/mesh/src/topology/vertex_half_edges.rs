//! Vertex to outgoing half-edges, by a parallel counting sort.

use std::sync::atomic::{AtomicU32, Ordering};

use rayon::prelude::*;

use super::shared_slots::SharedSlots;
use crate::{FaceId, HalfEdgeId, Mesh, MeshError, VertexId};

/// The half-edges leaving each vertex, with the face's two other corners: the vertex each
/// points to and the vertex before (the origin of the face's half-edge coming in). A
/// vertex's run then holds both directions of every edge at it, so twins are matched within
/// one contiguous run instead of searching the neighbour's.
///
/// Three parallel arrays rather than one of triples: the centerline front reads only the
/// targets, a third of the bytes.
#[derive(Clone, Debug, PartialEq)]
pub(crate) struct VertexRuns {
    offsets: Vec<u32>,
    pub targets: Vec<VertexId>,
    pub prevs: Vec<VertexId>,
    pub half_edges: Vec<HalfEdgeId>,
}

impl VertexRuns {
    /// Number of vertices.
    pub fn len(&self) -> usize {
        self.offsets.len() - 1
    }

    /// Where vertex `v`'s run lies in the three arrays.
    #[inline]
    pub fn range(&self, v: usize) -> std::ops::Range<usize> {
        self.offsets[v] as usize..self.offsets[v + 1] as usize
    }

    /// Where vertex `v`'s entry in the offsets is (for a prefetch; `v` may be out of range).
    #[inline]
    pub fn offsets_ptr(&self, v: usize) -> *const u32 {
        self.offsets.as_ptr().wrapping_add(v)
    }

    /// Where vertex `v`'s run of targets starts (for a prefetch).
    #[inline]
    pub fn targets_ptr(&self, v: usize) -> *const VertexId {
        match self.offsets.get(v) {
            Some(&o) => self.targets.as_ptr().wrapping_add(o as usize),
            None => self.targets.as_ptr(),
        }
    }

    #[inline]
    pub fn targets(&self, v: usize) -> &[VertexId] {
        &self.targets[self.range(v)]
    }

    #[inline]
    pub fn prevs(&self, v: usize) -> &[VertexId] {
        &self.prevs[self.range(v)]
    }

    #[inline]
    pub fn half_edges(&self, v: usize) -> &[HalfEdgeId] {
        &self.half_edges[self.range(v)]
    }
}

/// Half-edges leaving each vertex, ascending within a vertex.
///
/// Every corner of a triangle is the origin of one half-edge, so this is also the vertex to
/// face relation (`half_edge.face()`). Degenerate faces (a repeated vertex) are left out.
///
/// The faces are split into a few contiguous chunks, each counted and scattered by one task
/// with plain (non-atomic) counters: chunk k writes its entries for vertex v after those of
/// chunks 0..k, so every run comes out in ascending half-edge order whatever the timing.
///
/// Faces borrowed from the caller ([`Mesh::with_borrowed`]) are read twice, and another thread
/// could write them in between: there each write is checked against its chunk's range and
/// the ranges checked full, so a change is an error, never a write out of place.
///
/// The pass that counts the corners also checks them, as it reads every index anyway: the
/// first face with an index out of range is an error ([`MeshError::IndexOutOfRange`]), and
/// the degenerate faces are returned, ascending. The caller has checked that the faces'
/// half-edge ids fit in u32.
pub(crate) fn vertex_half_edges(mesh: &Mesh) -> Result<(VertexRuns, Vec<FaceId>), MeshError> {
    match mesh.triangles.is_borrowed() {
        true => build::<true>(mesh),
        false => build::<false>(mesh),
    }
}

/// One chunk's count of corners per vertex, its degenerate faces, and its first face with an
/// index out of range (with that index).
struct Counted {
    count: Vec<u32>,
    degenerate: Vec<FaceId>,
    out_of_range: Option<(u32, u32)>,
}

fn build<const CHECKED: bool>(mesh: &Mesh) -> Result<(VertexRuns, Vec<FaceId>), MeshError> {
    let n = mesh.vertex_count();
    let tri = &mesh.triangles;
    let chunks = rayon::current_num_threads().clamp(1, 8);
    let chunk_len = tri.len().div_ceil(chunks).max(1);

    let counted: Vec<Counted> = tri
        .par_chunks(chunk_len)
        .enumerate()
        .map(|(k, part)| {
            let first_face = k * chunk_len;
            let mut count = vec![0u32; n];
            let mut degenerate = Vec::new();
            // Each face copied, read once: borrowed faces can change under another thread.
            for (i, &t) in part.iter().enumerate() {
                let f = (first_face + i) as u32;
                if let Some(&v) = t.iter().find(|&&v| v as usize >= n) {
                    return Counted { count, degenerate, out_of_range: Some((f, v)) };
                }
                if is_degenerate(&t) {
                    degenerate.push(FaceId(f));
                    continue;
                }
                for v in t {
                    // Checked above; guarded all the same, so that no panic rests on the copy.
                    if let Some(c) = count.get_mut(v as usize) {
                        *c += 1;
                    }
                }
            }
            Counted { count, degenerate, out_of_range: None }
        })
        .collect();
    if let Some((face, vertex)) = counted.iter().find_map(|c| c.out_of_range) {
        return Err(MeshError::IndexOutOfRange { face, vertex, vertex_count: n as u32 });
    }
    let degenerate: Vec<FaceId> =
        counted.iter().flat_map(|c| c.degenerate.iter().copied()).collect();
    let mut cursors: Vec<Vec<u32>> = counted.into_iter().map(|c| c.count).collect();

    // Turn the per-chunk counts into per-chunk write cursors and the shared offsets. In
    // parallel blocks (one pass over every vertex on one thread was a sixth of the build):
    // each block's corners counted, then each block's running total from those before it.
    const BLOCK: usize = 1 << 15;
    let blocks = n.div_ceil(BLOCK);
    let sums: Vec<u32> = (0..blocks)
        .into_par_iter()
        .map(|b| {
            let range = b * BLOCK..((b + 1) * BLOCK).min(n);
            cursors.iter().map(|c| c[range.clone()].iter().sum::<u32>()).sum()
        })
        .collect();
    let mut starts = Vec::with_capacity(blocks);
    let mut total = 0u32;
    for s in sums {
        starts.push(total);
        total += s;
    }
    let mut offsets = vec![0u32; n + 1];
    let mut parts: Vec<Vec<&mut [u32]>> = (0..blocks).map(|_| Vec::new()).collect();
    for c in cursors.iter_mut() {
        c.chunks_mut(BLOCK).zip(parts.iter_mut()).for_each(|(block, part)| part.push(block));
    }
    parts.into_par_iter().zip(offsets[1..].par_chunks_mut(BLOCK)).zip(starts).for_each(
        |((mut part, out), mut total)| {
            for (i, end) in out.iter_mut().enumerate() {
                for c in part.iter_mut() {
                    let k = c[i];
                    c[i] = total;
                    total += k;
                }
                *end = total;
            }
        },
    );
    debug_assert_eq!(total, offsets[n]);

    // Where chunk k's writes for vertex v must end: where chunk k + 1's start, or the run's end.
    let ends: Vec<Vec<u32>> = match CHECKED {
        true => (0..cursors.len())
            .map(|k| match cursors.get(k + 1) {
                Some(next) => next.clone(),
                None => offsets[1..].to_vec(),
            })
            .collect(),
        false => Vec::new(),
    };
    // A vertex a write for which was refused past its chunk's range.
    let overran = AtomicU32::new(u32::MAX);

    // Left uninitialised: every slot is written exactly once below, so filling it first would
    // only add a pass (and its page faults, all on one thread) over the largest buffers.
    let total = total as usize;
    let mut targets: Vec<VertexId> = Vec::with_capacity(total);
    let mut prevs: Vec<VertexId> = Vec::with_capacity(total);
    let mut half_edges: Vec<HalfEdgeId> = Vec::with_capacity(total);
    let slots = (
        SharedSlots::new(targets.as_mut_ptr()),
        SharedSlots::new(prevs.as_mut_ptr()),
        SharedSlots::new(half_edges.as_mut_ptr()),
    );
    tri.par_chunks(chunk_len).zip(cursors.par_iter_mut()).enumerate().for_each(
        |(k, (part, cursor))| {
            let first_face = (k * chunk_len) as u32;
            for (i, t) in part.iter().enumerate().filter(|(_, t)| !is_degenerate(t)) {
                let f = first_face + i as u32;
                for c in 0..3 {
                    let v = t[c] as usize;
                    if CHECKED && (v >= n || cursor[v] >= ends[k][v]) {
                        overran.store(v as u32, Ordering::Relaxed);
                        continue;
                    }
                    let slot = cursor[v] as usize;
                    cursor[v] += 1;
                    // SAFETY: the cursors of different chunks cover disjoint slot ranges (built
                    // above from their own counts), each slot is below `total` (the capacity),
                    // and the buffers outlive this loop, so every slot is written once by one
                    // thread.
                    unsafe {
                        slots.0.write(slot, VertexId(t[(c + 1) % 3]));
                        slots.1.write(slot, VertexId(t[(c + 2) % 3]));
                        slots.2.write(slot, HalfEdgeId(3 * f + c as u32));
                    }
                }
            }
        },
    );
    if CHECKED {
        let overran = Some(overran.into_inner()).filter(|&v| v != u32::MAX);
        if let Some(vertex) = overran.or_else(|| first_unfilled(&cursors, &ends)) {
            return Err(MeshError::ChangedWhileRead { vertex });
        }
    }
    // SAFETY: the counts and the scatter visit the same corners (for borrowed faces, checked
    // just above: every chunk's cursors ended where its range does), so all `total` slots of
    // the three buffers were written above.
    unsafe {
        targets.set_len(total);
        prevs.set_len(total);
        half_edges.set_len(total);
    }
    Ok((VertexRuns { offsets, targets, prevs, half_edges }, degenerate))
}

/// A vertex whose range some chunk did not fill (its cursor short of the range's end).
fn first_unfilled(cursors: &[Vec<u32>], ends: &[Vec<u32>]) -> Option<u32> {
    let short = |(c, e): (&Vec<u32>, &Vec<u32>)| c.iter().zip(e).position(|(a, b)| a != b);
    cursors.iter().zip(ends).find_map(short).map(|v| v as u32)
}

/// A triangle with a repeated vertex index has no area and no well-defined edges.
#[inline]
pub(crate) fn is_degenerate(t: &[u32; 3]) -> bool {
    t[0] == t[1] || t[1] == t[2] || t[0] == t[2]
}

#[cfg(test)]
mod tests {
    use super::first_unfilled;

    #[test]
    fn a_range_left_short_names_its_vertex() {
        let ends = vec![vec![2, 5, 9], vec![4, 7, 12]];
        assert_eq!(first_unfilled(&ends.clone(), &ends), None);
        let mut cursors = ends.clone();
        cursors[1][2] = 11;
        assert_eq!(first_unfilled(&cursors, &ends), Some(2));
    }
}
