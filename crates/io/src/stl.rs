//! STL, binary and ASCII: a soup of triangles, welded into shared vertices.

use lumen_mesh::Mesh;

use crate::buffers::Buffers;
use crate::text::{parse_f32, show, Tokens};
use crate::weld::{weld_corners, Welder};
use crate::IoError;

const HEADER: usize = 84;
const RECORD: usize = 50;

/// Reads binary or ASCII STL, whichever `bytes` is.
pub(crate) fn read_stl(bytes: &[u8]) -> Result<Mesh, IoError> {
    let (positions, triangles) =
        if is_ascii(bytes) { read_ascii(bytes)? } else { read_binary(bytes)? };
    Ok(Mesh::new(positions, triangles)?)
}

/// Many binary files also begin with `solid`, so a binary file whose size matches its
/// triangle count wins; otherwise text needs `solid` and some STL keywords.
fn is_ascii(bytes: &[u8]) -> bool {
    if binary_count(bytes)
        .is_some_and(|n| (HEADER as u64 + RECORD as u64 * n) == bytes.len() as u64)
    {
        return false;
    }
    let start = bytes.iter().position(|b| !b.is_ascii_whitespace()).unwrap_or(bytes.len());
    bytes[start..].starts_with(b"solid")
        && (contains(bytes, b"facet") || contains(bytes, b"endsolid"))
}

fn contains(haystack: &[u8], needle: &[u8]) -> bool {
    haystack.windows(needle.len()).any(|w| w == needle)
}

fn binary_count(bytes: &[u8]) -> Option<u64> {
    let b = bytes.get(80..HEADER)?;
    Some(u64::from(u32::from_le_bytes([b[0], b[1], b[2], b[3]])))
}

fn read_binary(bytes: &[u8]) -> Result<Buffers, IoError> {
    let Some(n) = binary_count(bytes) else {
        return Err(IoError::Truncated { element: "header".to_owned(), index: 0, offset: 0 });
    };
    let fits = ((bytes.len() - HEADER) / RECORD) as u64;
    if n > fits {
        let offset = (HEADER + fits as usize * RECORD) as u64;
        return Err(IoError::Truncated { element: "triangle".to_owned(), index: fits, offset });
    }
    // Bytes past the last record are ignored: some exporters pad files.
    let records = &bytes[HEADER..HEADER + n as usize * RECORD];
    let corner = |i: usize| {
        let at = RECORD * (i / 3) + 12 + 12 * (i % 3);
        let c = |j: usize| {
            let b = &records[at + 4 * j..at + 4 * j + 4];
            f32::from_le_bytes([b[0], b[1], b[2], b[3]])
        };
        [c(0), c(1), c(2)]
    };
    let (positions, ids) = weld_corners(n as usize * 3, corner).map_err(|i| {
        let value = corner(i).into_iter().find(|c| !c.is_finite()).unwrap_or(f32::NAN);
        IoError::NonFinite { element: "triangle", index: (i / 3) as u64, value }
    })?;
    // The corners' ids are the triangles already, three to a record: the buffer is taken as
    // it is, not copied (12 MB on one thread at 1M triangles), unless its capacity is not a
    // whole number of triangles.
    let triangles = bytemuck::allocation::try_cast_vec(ids)
        .unwrap_or_else(|(_, ids)| ids.chunks_exact(3).map(|t| [t[0], t[1], t[2]]).collect());
    Ok((positions, triangles))
}

fn finite(p: [f32; 3], triangle: u64) -> Result<[f32; 3], IoError> {
    match p.iter().find(|c| !c.is_finite()) {
        Some(&value) => Err(IoError::NonFinite { element: "triangle", index: triangle, value }),
        None => Ok(p),
    }
}

fn read_ascii(bytes: &[u8]) -> Result<Buffers, IoError> {
    let mut t = Tokens::new(bytes, 0, 1);
    let mut welder = Welder::with_capacity(0);
    let mut triangles = Vec::new();
    let mut polygon: Vec<u32> = Vec::new();
    let mut facet = 0u64;
    let expect = |t: &mut Tokens<'_>, word: &[u8]| match t.next() {
        Some(w) if w == word => Ok(()),
        Some(w) => {
            Err(IoError::parse(t.line(), format!("expected `{}`, found `{}`", show(word), show(w))))
        }
        None => Err(IoError::parse(t.line(), format!("file ends before `{}`", show(word)))),
    };
    let mut in_solid = false;
    while let Some(word) = t.next() {
        match word {
            b"solid" if !in_solid => {
                in_solid = true;
                t.skip_line(); // the name may be anything
            }
            b"endsolid" if in_solid => {
                in_solid = false;
                t.skip_line(); // the name may be anything
            }
            b"facet" if in_solid => {
                expect(&mut t, b"normal")?;
                for _ in 0..3 {
                    let w = t.next().unwrap_or_default();
                    parse_f32(w, t.line(), &format!("normal of facet {facet}"))?;
                }
                expect(&mut t, b"outer")?;
                expect(&mut t, b"loop")?;
                polygon.clear();
            }
            b"vertex" if in_solid => {
                let mut p = [0f32; 3];
                for c in &mut p {
                    let w = t.next().unwrap_or_default();
                    *c = parse_f32(w, t.line(), &format!("vertex of facet {facet}"))?;
                }
                polygon.push(welder.id(finite(p, triangles.len() as u64)?));
            }
            b"endloop" if in_solid => {
                if polygon.len() < 3 {
                    return Err(IoError::BadFace { face: facet, count: polygon.len() as i64 });
                }
                for k in 2..polygon.len() {
                    triangles.push([polygon[0], polygon[k - 1], polygon[k]]);
                }
                polygon.clear();
            }
            b"endfacet" if in_solid => facet += 1,
            other => {
                return Err(IoError::parse(t.line(), format!("unexpected `{}`", show(other))));
            }
        }
    }
    Ok((welder.into_positions(), triangles))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn binary_starting_with_solid_is_binary() {
        let mut b = b"solid but binary".to_vec();
        b.resize(80, b' ');
        b.extend_from_slice(&1u32.to_le_bytes());
        b.extend_from_slice(&[0u8; 12]);
        for p in [[0f32, 0., 0.], [1., 0., 0.], [0., 1., 0.]] {
            for c in p {
                b.extend_from_slice(&c.to_le_bytes());
            }
        }
        b.extend_from_slice(&[0, 0]);
        assert!(!is_ascii(&b));
        let m = read_stl(&b).unwrap();
        assert_eq!(m.triangles, vec![[0, 1, 2]]);
    }

    #[test]
    fn ascii_polygon_and_errors() {
        let s = b"solid x y\nfacet normal 0 0 1\nouter loop\nvertex 0 0 0\nvertex 1 0 0\n\
vertex 1 1 0\nvertex 0 1 0\nendloop\nendfacet\nendsolid x y\n";
        let m = read_stl(s).unwrap();
        assert_eq!(m.triangles, vec![[0, 1, 2], [0, 2, 3]]);
        let bad = b"solid\nfacet normal 0 0 1\nouter loop\nvertex 0 0 0\nvertex 1 nan 0\n\
vertex 0 1 0\nendloop\nendfacet\nendsolid\n";
        assert!(matches!(read_stl(bad), Err(IoError::NonFinite { index: 0, .. })));
        let bad = b"solid\nfacet normal 0 0 1\nouter lop\n";
        assert!(matches!(read_stl(bad), Err(IoError::Parse { line: 3, .. })));
    }
}
