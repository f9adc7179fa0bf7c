//! The layout nearly every binary PLY writer uses: little-endian `float x y z` vertices and
//! `list uchar int vertex_indices` triangles. Decoded in bulk, not property by property.

use rayon::prelude::*;

use super::binary::Faces;
use super::header::{Kind, Scalar};

/// Decodes a block of 12-byte `float x y z` little-endian records.
pub(super) fn vertices(block: &[u8]) -> Vec<[f32; 3]> {
    debug_assert_eq!(block.len() % 12, 0);
    if cfg!(target_endian = "little") {
        // The file bytes are not 4-byte aligned in general, so copy rather than cast in place;
        // in blocks on every thread, as the copy is where the file's pages and the fresh
        // buffer's are first touched.
        const BLOCK: usize = 12 << 14;
        let mut positions = vec![[0f32; 3]; block.len() / 12];
        bytemuck::cast_slice_mut::<[f32; 3], u8>(&mut positions)
            .par_chunks_mut(BLOCK)
            .zip(block.par_chunks(BLOCK))
            .for_each(|(to, from)| to.copy_from_slice(from));
        positions
    } else {
        block
            .chunks_exact(12)
            .map(|r| {
                let f = |k: usize| f32::from_le_bytes(r[4 * k..4 * k + 4].try_into().unwrap());
                [f(0), f(1), f(2)]
            })
            .collect()
    }
}

/// Decodes leading 13-byte triangle records (`3`, then three 32-bit indices) until one is
/// not a triangle, is out of range, or does not fit; the general decoder takes over after
/// the faces returned (and produces any error).
///
/// Records have a fixed size, so blocks of them are decoded in parallel, each up to its
/// first record that is not a plain triangle; the result ends at the first such record.
pub(super) fn faces(f: &Faces<'_>, bytes: &[u8], pos: &mut usize) -> Vec<[u32; 3]> {
    const CHUNK: usize = 1 << 15;
    let [property] = &f.element.properties[..] else { return Vec::new() };
    let Kind::List { count: Scalar::U8, item } = property.kind else { return Vec::new() };
    let limit = f.vertex_count.min(u64::from(u32::MAX)) as u32;
    let limit = match item {
        // Signed indices from 2^31 up are negative: keep them out of range.
        Scalar::I32 => limit.min(1 << 31),
        Scalar::U32 => limit,
        _ => return Vec::new(),
    };
    let count = usize::try_from(f.element.count).unwrap_or(usize::MAX);
    let fit = ((bytes.len() - *pos) / 13).min(count);
    let block = &bytes[*pos..*pos + 13 * fit];
    let mut out = vec![[0u32; 3]; fit];
    let done: Vec<usize> = out
        .par_chunks_mut(CHUNK)
        .zip(block.par_chunks(13 * CHUNK))
        .map(|(out, block)| {
            let mut done = 0;
            for (slot, r) in out.iter_mut().zip(block.chunks_exact(13)) {
                let a = u32::from_le_bytes([r[1], r[2], r[3], r[4]]);
                let b = u32::from_le_bytes([r[5], r[6], r[7], r[8]]);
                let c = u32::from_le_bytes([r[9], r[10], r[11], r[12]]);
                if r[0] != 3 || a >= limit || b >= limit || c >= limit {
                    break;
                }
                *slot = [a, b, c];
                done += 1;
            }
            done
        })
        .collect();
    let mut total = 0;
    for (k, &d) in done.iter().enumerate() {
        total += d;
        if d < CHUNK.min(fit - k * CHUNK) {
            break;
        }
    }
    out.truncate(total);
    *pos += 13 * total;
    out
}
