//! The general binary decoder: either byte order, any property layout, reading straight
//! from the file bytes without allocating per element.

use super::fast;
use super::header::{Element, Encoding, Header, Kind, Scalar};
use crate::buffers::Buffers;
use crate::IoError;

/// Decodes the data after a binary header into positions and triangles.
pub(super) fn read(h: &Header, bytes: &[u8]) -> Result<Buffers, IoError> {
    let big = h.encoding == Encoding::BinaryBigEndian;
    let mut pos = h.data_start;
    let mut positions = Vec::new();
    let mut triangles = Vec::new();
    for (i, element) in h.elements.iter().enumerate() {
        if i == h.vertex {
            positions = read_vertices(element, h.xyz, bytes, &mut pos, big)?;
        } else if let Some((_, list)) = h.face.filter(|&(f, _)| f == i) {
            let faces = Faces { element, list, big, vertex_count: h.vertex_count() };
            triangles = faces.read(bytes, &mut pos)?;
        } else {
            skip(element, bytes, &mut pos, big)?;
        }
    }
    Ok((positions, triangles))
}

/// Reads one scalar from the front of `b` (which the caller has checked is long enough).
#[inline]
pub(super) fn scalar_f64(b: &[u8], ty: Scalar, big: bool) -> f64 {
    macro_rules! get {
        ($t:ty, $n:literal) => {{
            let a: [u8; $n] = b[..$n].try_into().unwrap();
            if big {
                <$t>::from_be_bytes(a)
            } else {
                <$t>::from_le_bytes(a)
            }
        }};
    }
    match ty {
        Scalar::I8 => b[0] as i8 as f64,
        Scalar::U8 => b[0] as f64,
        Scalar::I16 => get!(i16, 2) as f64,
        Scalar::U16 => get!(u16, 2) as f64,
        Scalar::I32 => get!(i32, 4) as f64,
        Scalar::U32 => get!(u32, 4) as f64,
        Scalar::F32 => get!(f32, 4) as f64,
        Scalar::F64 => get!(f64, 8),
    }
}

/// Reads one integer scalar from the front of `b`; float types (never passed, the header
/// rejects them for counts and indices) truncate.
#[inline]
pub(super) fn scalar_i64(b: &[u8], ty: Scalar, big: bool) -> i64 {
    macro_rules! get {
        ($t:ty, $n:literal) => {{
            let a: [u8; $n] = b[..$n].try_into().unwrap();
            if big {
                <$t>::from_be_bytes(a)
            } else {
                <$t>::from_le_bytes(a)
            }
        }};
    }
    match ty {
        Scalar::I8 => b[0] as i8 as i64,
        Scalar::U8 => b[0] as i64,
        Scalar::I16 => get!(i16, 2) as i64,
        Scalar::U16 => get!(u16, 2) as i64,
        Scalar::I32 => get!(i32, 4) as i64,
        Scalar::U32 => get!(u32, 4) as i64,
        Scalar::F32 | Scalar::F64 => scalar_f64(b, ty, big) as i64,
    }
}

fn truncated(element: &Element, index: u64, offset: usize) -> IoError {
    IoError::Truncated { element: element.name.clone(), index, offset: offset as u64 }
}

/// For fixed-size records: the byte length of the whole block, or where it runs out.
fn fixed_block(element: &Element, stride: usize, len: usize, pos: usize) -> Result<usize, IoError> {
    let available = len - pos;
    let fits = available.checked_div(stride).map_or(u64::MAX, |f| f as u64);
    if element.count > fits {
        return Err(truncated(element, fits, pos + fits as usize * stride));
    }
    Ok(element.count as usize * stride)
}

/// Walks the records of an element with list properties one property at a time, calling
/// `visit(record, property, bytes_of_scalar_or_list_items, list_len)` for each.
fn walk_records(
    element: &Element,
    bytes: &[u8],
    pos: &mut usize,
    big: bool,
    first: u64,
    mut visit: impl FnMut(u64, usize, &[u8], i64) -> Result<(), IoError>,
) -> Result<(), IoError> {
    for record in first..element.count {
        let start = *pos;
        for (p, property) in element.properties.iter().enumerate() {
            match property.kind {
                Kind::Scalar(s) => {
                    let Some(b) = bytes.get(*pos..*pos + s.size()) else {
                        return Err(truncated(element, record, start));
                    };
                    *pos += s.size();
                    visit(record, p, b, 1)?;
                }
                Kind::List { count, item } => {
                    let Some(b) = bytes.get(*pos..*pos + count.size()) else {
                        return Err(truncated(element, record, start));
                    };
                    let n = scalar_i64(b, count, big);
                    *pos += count.size();
                    if n < 0 {
                        // The visitor names the error for the face list (a bad face).
                        visit(record, p, &[], n)?;
                        return Err(IoError::BadListCount {
                            element: element.name.clone(),
                            index: record,
                            offset: start as u64,
                            count: n,
                        });
                    }
                    let len = (n as u64).checked_mul(item.size() as u64);
                    let end = len.and_then(|l| (*pos as u64).checked_add(l));
                    let Some(items) = end.and_then(|e| bytes.get(*pos..usize::try_from(e).ok()?))
                    else {
                        return Err(truncated(element, record, start));
                    };
                    *pos += items.len();
                    visit(record, p, items, n)?;
                }
            }
        }
    }
    Ok(())
}

fn read_vertices(
    element: &Element,
    xyz: [usize; 3],
    bytes: &[u8],
    pos: &mut usize,
    big: bool,
) -> Result<Vec<[f32; 3]>, IoError> {
    let available = bytes.len() - *pos;
    if element.count >= u64::from(u32::MAX) {
        return Err(IoError::CountTooLarge {
            element: element.name.clone(),
            count: element.count,
            available_bytes: available as u64,
        });
    }
    let types = xyz.map(|p| match element.properties[p].kind {
        Kind::Scalar(s) => s,
        Kind::List { .. } => unreachable!("the header rejects list coordinates"),
    });
    if let Some(stride) = element.fixed_size() {
        let len = fixed_block(element, stride, bytes.len(), *pos)?;
        let block = &bytes[*pos..*pos + len];
        *pos += len;
        if !big && stride == 12 && xyz == [0, 1, 2] && types == [Scalar::F32; 3] {
            return Ok(fast::vertices(block));
        }
        let offsets = xyz.map(|p| element.properties[..p].iter().map(|q| size_of(q.kind)).sum());
        let get = |r: &[u8], k: usize| scalar_f64(&r[offsets[k]..], types[k], big) as f32;
        return Ok(block.chunks_exact(stride).map(|r| [get(r, 0), get(r, 1), get(r, 2)]).collect());
    }
    // Lists in the vertex element (rare): walk each record.
    let mut positions = Vec::with_capacity(capped(element.count, available, element.min_size()));
    let mut current = [0f32; 3];
    let mut seen = 0;
    walk_records(element, bytes, pos, big, 0, |_, p, b, _| {
        if let Some(k) = xyz.iter().position(|&q| q == p) {
            current[k] = scalar_f64(b, types[k], big) as f32;
            seen += 1;
            if seen == 3 {
                positions.push(current);
                seen = 0;
            }
        }
        Ok(())
    })?;
    Ok(positions)
}

fn size_of(kind: Kind) -> usize {
    match kind {
        Kind::Scalar(s) => s.size(),
        Kind::List { .. } => unreachable!("only called for fixed-size records"),
    }
}

/// A reservation no larger than what the remaining bytes could hold.
pub(super) fn capped(count: u64, available: usize, min_size: usize) -> usize {
    count.min((available / min_size.max(1)) as u64) as usize
}

/// The face element and what is needed to turn its index lists into triangles.
pub(super) struct Faces<'h> {
    pub(super) element: &'h Element,
    /// Index of the vertex index list among the face properties.
    pub(super) list: usize,
    pub(super) big: bool,
    pub(super) vertex_count: u64,
}

impl Faces<'_> {
    fn read(&self, bytes: &[u8], pos: &mut usize) -> Result<Vec<[u32; 3]>, IoError> {
        let Kind::List { item, .. } = self.element.properties[self.list].kind else {
            unreachable!("the header checks the face list");
        };
        let available = bytes.len() - *pos;
        let per_triangle = self.element.min_size() + 3 * item.size();
        let mut triangles = if self.big {
            Vec::with_capacity(capped(self.element.count, available, per_triangle))
        } else {
            fast::faces(self, bytes, pos)
        };
        let first = triangles.len() as u64;
        let n = self.vertex_count;
        walk_records(self.element, bytes, pos, self.big, first, |face, p, b, count| {
            if p != self.list {
                return Ok(());
            }
            if count < 3 {
                return Err(IoError::BadFace { face, count });
            }
            let index = |k: usize| {
                let v = scalar_i64(&b[k * item.size()..], item, self.big);
                if v < 0 || v as u64 >= n {
                    return Err(IoError::IndexOutOfRange { face, vertex: v, vertex_count: n });
                }
                Ok(v as u32)
            };
            let first = index(0)?;
            let mut prev = index(1)?;
            for k in 2..count as usize {
                let v = index(k)?;
                triangles.push([first, prev, v]);
                prev = v;
            }
            Ok(())
        })?;
        Ok(triangles)
    }
}

/// Steps over an element the mesh does not need.
fn skip(element: &Element, bytes: &[u8], pos: &mut usize, big: bool) -> Result<(), IoError> {
    if let Some(stride) = element.fixed_size() {
        *pos += fixed_block(element, stride, bytes.len(), *pos)?;
        return Ok(());
    }
    walk_records(element, bytes, pos, big, 0, |_, _, _, _| Ok(()))
}
