//! The ASCII PLY encoding: the same records as whitespace-separated numbers.

use super::binary::capped;
use super::header::{Element, Header, Kind};
use crate::buffers::Buffers;
use crate::text::{parse_f32, parse_i64, Tokens};
use crate::IoError;

/// Decodes the data after an ASCII header into positions and triangles.
pub(super) fn read(h: &Header, bytes: &[u8]) -> Result<Buffers, IoError> {
    let mut tokens = Tokens::new(bytes, h.data_start, h.lines + 1);
    let mut positions = Vec::new();
    let mut triangles = Vec::new();
    for (i, element) in h.elements.iter().enumerate() {
        if element.properties.is_empty() {
            continue; // no tokens at all, however large the count
        }
        check_count(element, tokens.remaining())?;
        if i == h.vertex {
            positions = read_vertices(element, h.xyz, &mut tokens)?;
        } else if let Some((_, list)) = h.face.filter(|&(f, _)| f == i) {
            triangles = read_faces(element, list, h.vertex_count(), &mut tokens)?;
        } else {
            for record in 0..element.count {
                for p in 0..element.properties.len() {
                    skip_property(element, record, p, &mut tokens)?;
                }
            }
        }
    }
    Ok((positions, triangles))
}

/// Each property takes at least one token of at least one byte plus a separator, so a
/// larger count cannot be right; checked before anything is reserved for it.
fn check_count(element: &Element, remaining: usize) -> Result<(), IoError> {
    let tokens = (element.properties.len() as u64).saturating_mul(element.count);
    let too_large = element.name == "vertex" && element.count >= u64::from(u32::MAX);
    if too_large || tokens.saturating_mul(2) > remaining as u64 + 1 {
        return Err(IoError::CountTooLarge {
            element: element.name.clone(),
            count: element.count,
            available_bytes: remaining as u64,
        });
    }
    Ok(())
}

fn token<'a>(element: &Element, record: u64, t: &mut Tokens<'a>) -> Result<&'a [u8], IoError> {
    t.next().ok_or_else(|| {
        IoError::parse(t.line(), format!("data ends inside {} {record}", element.name))
    })
}

fn skip_property(
    element: &Element,
    record: u64,
    p: usize,
    t: &mut Tokens<'_>,
) -> Result<(), IoError> {
    let what = || format!("{} {record}", element.name);
    match element.properties[p].kind {
        Kind::Scalar(_) => {
            token(element, record, t)?;
        }
        Kind::List { .. } => {
            let n = parse_i64(token(element, record, t)?, t.line(), &what())?;
            if n < 0 {
                return Err(IoError::parse(t.line(), format!("{}: negative list length", what())));
            }
            for _ in 0..n {
                token(element, record, t)?;
            }
        }
    }
    Ok(())
}

fn read_vertices(
    element: &Element,
    xyz: [usize; 3],
    t: &mut Tokens<'_>,
) -> Result<Vec<[f32; 3]>, IoError> {
    let min_size = 2 * element.properties.len();
    let mut positions = Vec::with_capacity(capped(element.count, t.remaining(), min_size));
    for record in 0..element.count {
        let mut p = [0f32; 3];
        for q in 0..element.properties.len() {
            match xyz.iter().position(|&a| a == q) {
                Some(k) => {
                    let tok = token(element, record, t)?;
                    p[k] = parse_f32(tok, t.line(), &format!("vertex {record}"))?;
                }
                None => skip_property(element, record, q, t)?,
            }
        }
        positions.push(p);
    }
    Ok(positions)
}

fn read_faces(
    element: &Element,
    list: usize,
    vertex_count: u64,
    t: &mut Tokens<'_>,
) -> Result<Vec<[u32; 3]>, IoError> {
    // A triangle takes at least four tokens.
    let min_size = 2 * (element.properties.len() + 3);
    let mut triangles = Vec::with_capacity(capped(element.count, t.remaining(), min_size));
    for face in 0..element.count {
        for q in 0..element.properties.len() {
            if q != list {
                skip_property(element, face, q, t)?;
                continue;
            }
            let what = format!("face {face}");
            let count = parse_i64(token(element, face, t)?, t.line(), &what)?;
            if count < 3 {
                return Err(IoError::BadFace { face, count });
            }
            let mut index = || {
                let v = parse_i64(token(element, face, t)?, t.line(), &what)?;
                if v < 0 || v as u64 >= vertex_count {
                    return Err(IoError::IndexOutOfRange { face, vertex: v, vertex_count });
                }
                Ok(v as u32)
            };
            let first = index()?;
            let mut prev = index()?;
            for _ in 2..count {
                let v = index()?;
                triangles.push([first, prev, v]);
                prev = v;
            }
        }
    }
    Ok(triangles)
}
