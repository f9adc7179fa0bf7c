//! Vertex welding: STL stores three positions per triangle; equal positions become one vertex.
//!
//! [`weld_corners`] welds a whole soup at once, in parallel, for binary STL; [`Welder`]
//! welds one corner at a time, for text formats read sequentially. Both number vertices in
//! order of first appearance.

use std::collections::HashMap;
use std::sync::atomic::{AtomicU32, Ordering};

use rayon::prelude::*;

/// The key of a position: its bit pattern, with -0.0 folded into 0.0 so that they weld.
#[inline]
fn key(p: [f32; 3]) -> [u32; 3] {
    p.map(|c| if c == 0.0 { 0 } else { c.to_bits() })
}

/// A fixed (seedless) mix of a key, so the partitioning is the same on every run.
#[inline]
fn hash(k: [u32; 3]) -> u64 {
    let mut h = (u64::from(k[0]) | u64::from(k[1]) << 32).wrapping_mul(0x9E37_79B9_7F4A_7C15);
    h ^= u64::from(k[2]).wrapping_mul(0xC2B2_AE3D_27D4_EB4F);
    h ^= h >> 29;
    h.wrapping_mul(0x1656_67B1_9E37_79F9) ^ (h >> 32)
}

/// Welds `n` corners (`corner(i)` gives corner i's position): the distinct positions in order
/// of first appearance, and each corner's vertex id; or the first corner with a non-finite
/// coordinate.
///
/// A single hash table over a million vertices misses the cache on nearly every one of the
/// three million lookups. Instead the corners are bucketed by hash (a counting sort) into
/// partitions small enough that each one's open-addressing table stays in cache, the
/// partitions are welded in parallel, and a prefix pass numbers the first corners.
pub(crate) fn weld_corners(
    n: usize,
    corner: impl Fn(usize) -> [f32; 3] + Sync,
) -> Result<(Vec<[f32; 3]>, Vec<u32>), usize> {
    const BITS: u32 = 8;
    let parts = 1usize << BITS;
    let part_of = |h: u64| (h >> (64 - BITS)) as usize;

    // Bucket the corners by partition, ascending within each; keys travel with their
    // corners, so each partition's work reads only its own slice.
    let chunk = n.div_ceil(rayon::current_num_threads().max(1)).max(1);
    let chunks: Vec<std::ops::Range<usize>> =
        (0..n.div_ceil(chunk)).map(|c| c * chunk..((c + 1) * chunk).min(n)).collect();
    // Non-finite coordinates are looked for in the same pass.
    let (counts, bad): (Vec<Vec<u32>>, Vec<Option<usize>>) = chunks
        .par_iter()
        .map(|r| {
            let mut count = vec![0u32; parts];
            let mut bad = None;
            for i in r.clone() {
                let p = corner(i);
                if bad.is_none() && !p.iter().all(|c| c.is_finite()) {
                    bad = Some(i);
                }
                count[part_of(hash(key(p)))] += 1;
            }
            (count, bad)
        })
        .unzip();
    if let Some(i) = bad.into_iter().flatten().min() {
        return Err(i);
    }
    let mut starts = vec![0usize; parts + 1];
    for p in 0..parts {
        starts[p + 1] = starts[p] + counts.iter().map(|c| c[p] as usize).sum::<usize>();
    }
    // Zeroed, not filled: a fresh allocation's zero pages come in where each is first written,
    // on every thread, rather than all at once on one (48 MB for a 1M-triangle STL).
    let mut order: Vec<Entry> = bytemuck::zeroed_vec(n);
    {
        // Each chunk writes its own disjoint slice of every partition; split `order` into
        // those slices up front so the writes need no synchronisation.
        let mut slices: Vec<Vec<&mut [Entry]>> = (0..chunks.len()).map(|_| Vec::new()).collect();
        let mut rest: &mut [Entry] = &mut order;
        for p in 0..parts {
            for (c, count) in counts.iter().enumerate() {
                let (head, tail) = rest.split_at_mut(count[p] as usize);
                slices[c].push(head);
                rest = tail;
            }
        }
        chunks.par_iter().zip(slices.par_iter_mut()).for_each(|(r, slices)| {
            let mut fill = vec![0usize; parts];
            for i in r.clone() {
                let key = key(corner(i));
                let p = part_of(hash(key));
                slices[p][fill[p]] = Entry { key, corner: i as u32 };
                fill[p] += 1;
            }
        });
    }

    // Per partition: the first corner with each position. `first[i] <= i` for every corner.
    // Relaxed atomics only so that partitions can store their disjoint corners directly.
    let first: Vec<AtomicU32> = bytemuck::zeroed_vec(n);
    (0..parts).into_par_iter().for_each(|p| {
        let members = &order[starts[p]..starts[p + 1]];
        let size = (2 * members.len()).next_power_of_two().max(2);
        // Slots hold positions in `members`.
        let mut table: Vec<u32> = vec![u32::MAX; size];
        for (m, e) in members.iter().enumerate() {
            let mut slot = hash(e.key) as usize & (size - 1);
            let rep = loop {
                let t = table[slot];
                if t == u32::MAX {
                    table[slot] = m as u32;
                    break e.corner;
                }
                let other = &members[t as usize];
                if other.key == e.key {
                    break other.corner;
                }
                slot = (slot + 1) & (size - 1);
            };
            first[e.corner as usize].store(rep, Ordering::Relaxed);
        }
    });
    drop(order);
    let mut first: Vec<u32> = first.into_iter().map(AtomicU32::into_inner).collect();

    // Number the first corners in order, in parallel: count them per chunk, give each chunk
    // its range of ids, then every corner takes its first corner's id.
    let news: Vec<usize> =
        chunks.par_iter().map(|r| r.clone().filter(|&i| first[i] as usize == i).count()).collect();
    let total: usize = news.iter().sum();
    let mut ids = vec![0u32; n];
    let mut positions = vec![[0f32; 3]; total];
    {
        let mut id_slices = Vec::with_capacity(chunks.len());
        let mut position_slices = Vec::with_capacity(chunks.len());
        let (mut ids_rest, mut positions_rest) = (&mut ids[..], &mut positions[..]);
        let mut base = 0;
        for (r, &k) in chunks.iter().zip(&news) {
            let (a, b) = ids_rest.split_at_mut(r.len());
            id_slices.push(a);
            ids_rest = b;
            let (a, b) = positions_rest.split_at_mut(k);
            position_slices.push((base, a));
            positions_rest = b;
            base += k;
        }
        chunks.par_iter().zip(id_slices).zip(position_slices).for_each(
            |((r, ids), (base, positions))| {
                let mut next = 0;
                for (slot, i) in r.clone().enumerate() {
                    if first[i] as usize == i {
                        ids[slot] = (base + next) as u32;
                        positions[next] = corner(i).map(|c| if c == 0.0 { 0.0 } else { c });
                        next += 1;
                    }
                }
            },
        );
    }
    // First corners have their ids now; every corner takes its first corner's, in place (a
    // fresh buffer would be 12 MB more pages to fault in at 1M triangles).
    first.par_iter_mut().with_min_len(1 << 14).for_each(|f| *f = ids[*f as usize]);
    Ok((positions, first))
}

#[derive(Clone, Copy, bytemuck::Zeroable)]
struct Entry {
    key: [u32; 3],
    corner: u32,
}

/// Numbers distinct positions in order of first appearance.
pub(crate) struct Welder {
    ids: HashMap<[u32; 3], u32, ahash::RandomState>,
    positions: Vec<[f32; 3]>,
}

impl Welder {
    /// A welder expecting about `vertices` distinct positions.
    pub(crate) fn with_capacity(vertices: usize) -> Self {
        Self {
            ids: HashMap::with_capacity_and_hasher(vertices, ahash::RandomState::new()),
            positions: Vec::with_capacity(vertices),
        }
    }

    /// The vertex id of a (finite) position, new if it has not been seen before.
    #[inline]
    pub(crate) fn id(&mut self, p: [f32; 3]) -> u32 {
        let key = key(p);
        let next = self.positions.len() as u32;
        *self.ids.entry(key).or_insert_with(|| {
            self.positions.push(p.map(|c| if c == 0.0 { 0.0 } else { c }));
            next
        })
    }

    pub(crate) fn into_positions(self) -> Vec<[f32; 3]> {
        self.positions
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The parallel partitioned weld against the one-at-a-time reference.
    #[test]
    fn parallel_weld_matches_sequential() {
        let mut state = 12345u64;
        let mut next = || {
            state = state.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
            (state >> 33) as u32
        };
        // Few distinct values, so most corners repeat; signed zeros included.
        let mut corners: Vec<[f32; 3]> = Vec::new();
        for _ in 0..30_000 {
            corners.push([0; 3].map(|_: i32| [0.0, -0.0, 1.5, 2.0, -3.0][(next() % 5) as usize]));
        }
        for _ in 0..30_000 {
            corners.push([0; 3].map(|_: i32| (next() % 40) as f32 * 0.25));
        }
        let (positions, ids) = weld_corners(corners.len(), |i| corners[i]).unwrap();
        let mut w = Welder::with_capacity(0);
        let expected: Vec<u32> = corners.iter().map(|&p| w.id(p)).collect();
        assert_eq!(ids, expected);
        assert_eq!(positions, w.into_positions());
        assert!(positions.len() < 70_000 && positions.len() > 1000, "{}", positions.len());
    }

    #[test]
    fn welds_exact_duplicates_and_signed_zero() {
        let mut w = Welder::with_capacity(0);
        assert_eq!(w.id([0.0, 1.0, 2.0]), 0);
        assert_eq!(w.id([1.0, 1.0, 2.0]), 1);
        assert_eq!(w.id([-0.0, 1.0, 2.0]), 0);
        assert_eq!(w.id([1.0, 1.0, 2.000001]), 2);
        assert_eq!(w.into_positions().len(), 3);
    }
}
