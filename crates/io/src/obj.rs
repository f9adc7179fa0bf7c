//! Wavefront OBJ: `v` positions and `f` polygons; everything else is ignored.

use lumen_mesh::Mesh;

use crate::buffers::finish_mesh;
use crate::text::{parse_f32, parse_i64, show};
use crate::IoError;

/// Reads the vertices and faces of an OBJ file.
pub(crate) fn read_obj(bytes: &[u8]) -> Result<Mesh, IoError> {
    let mut positions: Vec<[f32; 3]> = Vec::new();
    let mut triangles: Vec<[u32; 3]> = Vec::new();
    let mut polygon: Vec<u32> = Vec::new();
    // Positive indices may refer to vertices defined further down; the largest is checked
    // once all are known, reported at the first line that used it.
    let mut largest: Option<(u32, u64)> = None;
    for (n, line) in bytes.split(|&b| b == b'\n').enumerate() {
        let line_no = n as u64 + 1;
        let line = line.split(|&b| b == b'#').next().unwrap_or_default();
        let mut words = line.split(|b| b.is_ascii_whitespace()).filter(|w| !w.is_empty());
        match words.next() {
            Some(b"v") => {
                let mut p = [0f32; 3];
                for c in &mut p {
                    let Some(w) = words.next() else {
                        return Err(IoError::parse(line_no, "vertex needs three coordinates"));
                    };
                    *c = parse_f32(w, line_no, "vertex")?;
                }
                positions.push(p);
            }
            Some(b"f") => {
                polygon.clear();
                for w in words {
                    let v = resolve(w, positions.len(), line_no)?;
                    if v as usize >= positions.len() && !matches!(largest, Some((l, _)) if l >= v) {
                        largest = Some((v, line_no));
                    }
                    polygon.push(v);
                }
                if polygon.len() < 3 {
                    let message = format!("face has {} vertices; it needs 3", polygon.len());
                    return Err(IoError::parse(line_no, message));
                }
                for k in 2..polygon.len() {
                    triangles.push([polygon[0], polygon[k - 1], polygon[k]]);
                }
            }
            _ => {} // vt, vn, g, o, s, usemtl, mtllib, l, blank lines, ...
        }
    }
    if let Some((v, line)) = largest.filter(|&(v, _)| v as usize >= positions.len()) {
        let message = format!(
            "face refers to vertex {}, but the file has {} vertices",
            u64::from(v) + 1,
            positions.len()
        );
        return Err(IoError::parse(line, message));
    }
    finish_mesh(positions, triangles)
}

/// The 0-based vertex of a face corner `v`, `v/vt`, `v//vn` or `v/vt/vn`, where `v` counts
/// from 1, or back from the last vertex defined so far if negative.
fn resolve(word: &[u8], defined: usize, line: u64) -> Result<u32, IoError> {
    let v = word.split(|&b| b == b'/').next().unwrap_or_default();
    let k = parse_i64(v, line, "face")?;
    let index = match k {
        0 => None,
        k if k > 0 => Some(k - 1),
        k => Some(defined as i64 + k).filter(|&i| i >= 0),
    };
    match index.and_then(|i| u32::try_from(i).ok()).filter(|&i| i < u32::MAX) {
        Some(i) => Ok(i),
        None => Err(IoError::parse(
            line,
            format!("face index `{}` is out of range ({defined} vertices so far)", show(word)),
        )),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn face_syntaxes_and_relative_indices() {
        let s = b"# cube corner\nv 0 0 0\nv 1 0 0 1.0\nv 1 1 0\r\nv 0 1 0\nvt 0 0\nvn 0 0 1\n\
g grp\ns off\nusemtl m\nf 1 2/1 3//1\nf -4/1/1 -2 -1 # quad-less\nf 1 2 3 4\n";
        let m = read_obj(s).unwrap();
        assert_eq!(m.positions.len(), 4);
        assert_eq!(m.triangles, vec![[0, 1, 2], [0, 2, 3], [0, 1, 2], [0, 2, 3]]);
    }

    #[test]
    fn errors_carry_lines() {
        let cases: &[(&[u8], u64)] = &[
            (b"v 0 0 0\nv 1 0 0\nf 1 2\n", 3),
            (b"v 0 0 0\nf 1 2 3\n\n", 2),
            (b"v 0 0 0\n\nf 0 1 1\n", 3),
            (b"v 0 0 0\nf -2 1 1\n", 2),
            (b"v 0 0\n", 1),
            (b"v 0 x 0\n", 1),
        ];
        for (s, line) in cases {
            match read_obj(s) {
                Err(IoError::Parse { line: l, .. }) => assert_eq!(l, *line),
                other => panic!("{:?}: {other:?}", String::from_utf8_lossy(s)),
            }
        }
        assert!(matches!(
            read_obj(b"v 0 0 nan\nv 0 0 0\n"),
            Err(IoError::NonFinite { element: "vertex", index: 0, .. })
        ));
    }

    #[test]
    fn forward_references_resolve() {
        let m = read_obj(b"f 1 2 3\nv 0 0 0\nv 1 0 0\nv 0 1 0\n").unwrap();
        assert_eq!(m.triangles, vec![[0, 1, 2]]);
    }
}
