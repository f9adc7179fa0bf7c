//! Mesh writers: PLY (binary either byte order, or ASCII), STL (binary or ASCII), OBJ and
//! VTK XML PolyData (appended raw binary).

use std::io::{self, Write};
use std::path::Path;

use lumen_mesh::Mesh;

use crate::atomic::write_atomic;
use crate::{Format, IoError};

/// How [`write_mesh_to`] encodes a mesh.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
#[non_exhaustive]
pub enum MeshEncoding {
    /// Binary little-endian PLY in the layout the reader decodes fastest:
    /// `float x y z` and `list uchar int vertex_indices`.
    PlyBinaryLittleEndian,
    /// The same layout, big-endian.
    PlyBinaryBigEndian,
    /// ASCII PLY, same properties.
    PlyAscii,
    /// Binary STL, with facet normals computed from the triangles.
    StlBinary,
    /// ASCII STL.
    StlAscii,
    /// Wavefront OBJ with `v` and `f` lines only.
    Obj,
    /// VTK XML PolyData (`.vtp`): float points and triangle polys, appended raw binary with
    /// 64-bit block headers, as VTK 9 and ParaView write it.
    Vtp,
}

impl MeshEncoding {
    /// The encoding [`write_mesh`] uses for a format: binary where there is a choice;
    /// `None` for legacy VTK, which is read only.
    pub fn for_format(format: Format) -> Option<Self> {
        match format {
            Format::Ply => Some(Self::PlyBinaryLittleEndian),
            Format::Stl => Some(Self::StlBinary),
            Format::Obj => Some(Self::Obj),
            Format::Vtp => Some(Self::Vtp),
            Format::Vtk => None,
        }
    }

    /// The encoding [`write_mesh`] uses for `path`, by its extension; `None` where it
    /// writes none.
    pub fn for_path(path: &Path) -> Option<Self> {
        Format::from_path(path).and_then(Self::for_format)
    }
}

/// Triangles encoded per write call: big chunks, bounded memory.
const CHUNK: usize = 1 << 15;

/// Writes a mesh to `path` atomically, in the format its extension names (binary PLY,
/// binary STL, OBJ or VTP).
pub fn write_mesh(path: &Path, mesh: &Mesh) -> Result<(), IoError> {
    write_mesh_in_frame(path, mesh, None)
}

/// [`write_mesh`], saying in the file which world frame (`"RAS"` or `"LPS"`) the coordinates
/// are in, as 3D Slicer does: `SPACE=RAS` in the header's comment (PLY, OBJ, STL), a `SPACE`
/// field-data string (VTP). [`crate::declared_frame`] reads it back.
pub fn write_mesh_in_frame(path: &Path, mesh: &Mesh, frame: Option<&str>) -> Result<(), IoError> {
    let encoding =
        MeshEncoding::for_path(path).ok_or_else(|| IoError::UnknownFormat { path: path.into() })?;
    write_atomic(path, |w| encode(w, encoding, mesh, frame))
}

/// Writes a mesh to any writer. Buffering is the caller's business.
pub fn write_mesh_to(w: &mut dyn Write, encoding: MeshEncoding, mesh: &Mesh) -> io::Result<()> {
    encode(w, encoding, mesh, None)
}

fn encode(
    w: &mut dyn Write,
    encoding: MeshEncoding,
    mesh: &Mesh,
    frame: Option<&str>,
) -> io::Result<()> {
    let note = frame.map_or(String::new(), |f| format!(" SPACE={f}"));
    match encoding {
        MeshEncoding::PlyBinaryLittleEndian => ply_binary(w, mesh, false, &note),
        MeshEncoding::PlyBinaryBigEndian => ply_binary(w, mesh, true, &note),
        MeshEncoding::PlyAscii => ply_ascii(w, mesh, &note),
        MeshEncoding::StlBinary => stl_binary(w, mesh, &note),
        MeshEncoding::StlAscii => stl_ascii(w, mesh, &note),
        MeshEncoding::Obj => obj(w, mesh, &note),
        MeshEncoding::Vtp => vtp(w, mesh, frame),
    }
}

fn vtp(w: &mut dyn Write, mesh: &Mesh, frame: Option<&str>) -> io::Result<()> {
    let (n, t) = (mesh.positions.len() as u64, mesh.triangles.len() as u64);
    // Three blocks, each a u64 byte count then its bytes: points, connectivity, offsets.
    let (points, connectivity, offsets) = (12 * n, 24 * t, 8 * t);
    let at = [0, 8 + points, 16 + points + connectivity];
    write!(
        w,
        "<?xml version=\"1.0\"?>\n\
<VTKFile type=\"PolyData\" version=\"1.0\" byte_order=\"LittleEndian\" header_type=\"UInt64\">\n\
  <PolyData>\n{}\
    <Piece NumberOfPoints=\"{n}\" NumberOfVerts=\"0\" NumberOfLines=\"0\" NumberOfStrips=\"0\" NumberOfPolys=\"{t}\">\n\
      <Points>\n\
        <DataArray type=\"Float32\" Name=\"Points\" NumberOfComponents=\"3\" format=\"appended\" offset=\"{}\"/>\n\
      </Points>\n\
      <Polys>\n\
        <DataArray type=\"Int64\" Name=\"connectivity\" format=\"appended\" offset=\"{}\"/>\n\
        <DataArray type=\"Int64\" Name=\"offsets\" format=\"appended\" offset=\"{}\"/>\n\
      </Polys>\n\
    </Piece>\n\
  </PolyData>\n\
  <AppendedData encoding=\"raw\">\n_",
        crate::write_centerline::space_field(frame),
        at[0],
        at[1],
        at[2]
    )?;
    w.write_all(&points.to_le_bytes())?;
    let mut buf = Vec::with_capacity(CHUNK * 12);
    for chunk in mesh.positions.chunks(CHUNK) {
        buf.clear();
        buf.extend(chunk.iter().flatten().flat_map(|c| c.to_le_bytes()));
        w.write_all(&buf)?;
    }
    w.write_all(&connectivity.to_le_bytes())?;
    for chunk in mesh.triangles.chunks(CHUNK) {
        buf.clear();
        buf.extend(chunk.iter().flatten().flat_map(|&v| u64::from(v).to_le_bytes()));
        w.write_all(&buf)?;
    }
    w.write_all(&offsets.to_le_bytes())?;
    for start in (0..t).step_by(CHUNK) {
        buf.clear();
        buf.extend((start..(start + CHUNK as u64).min(t)).flat_map(|f| (3 * f + 3).to_le_bytes()));
        w.write_all(&buf)?;
    }
    w.write_all(b"\n  </AppendedData>\n</VTKFile>\n")
}

fn ply_header(w: &mut dyn Write, mesh: &Mesh, format: &str, note: &str) -> io::Result<()> {
    write!(
        w,
        "ply\nformat {format} 1.0\ncomment written by lumen{note}\nelement vertex {}\n\
property float x\nproperty float y\nproperty float z\nelement face {}\n\
property list uchar int vertex_indices\nend_header\n",
        mesh.positions.len(),
        mesh.triangles.len()
    )
}

fn ply_binary(w: &mut dyn Write, mesh: &Mesh, big: bool, note: &str) -> io::Result<()> {
    let format = if big { "binary_big_endian" } else { "binary_little_endian" };
    ply_header(w, mesh, format, note)?;
    let word = |x: u32| if big { x.to_be_bytes() } else { x.to_le_bytes() };
    if !big && cfg!(target_endian = "little") {
        w.write_all(bytemuck::cast_slice(&mesh.positions))?;
    } else {
        let mut buf = Vec::with_capacity(CHUNK * 12);
        for chunk in mesh.positions.chunks(CHUNK) {
            buf.clear();
            buf.extend(chunk.iter().flatten().flat_map(|c| word(c.to_bits())));
            w.write_all(&buf)?;
        }
    }
    let mut buf = Vec::with_capacity(CHUNK * 13);
    for chunk in mesh.triangles.chunks(CHUNK) {
        buf.clear();
        for t in chunk {
            buf.push(3);
            for &v in t {
                buf.extend_from_slice(&word(v));
            }
        }
        w.write_all(&buf)?;
    }
    Ok(())
}

fn ply_ascii(w: &mut dyn Write, mesh: &Mesh, note: &str) -> io::Result<()> {
    ply_header(w, mesh, "ascii", note)?;
    for [x, y, z] in &mesh.positions {
        writeln!(w, "{x} {y} {z}")?;
    }
    for [a, b, c] in &mesh.triangles {
        writeln!(w, "3 {a} {b} {c}")?;
    }
    Ok(())
}

fn corners(mesh: &Mesh, t: &[u32; 3]) -> [[f32; 3]; 3] {
    t.map(|v| mesh.positions[v as usize])
}

/// Unit normal by the right-hand rule; zero for a degenerate triangle.
fn normal([a, b, c]: [[f32; 3]; 3]) -> [f32; 3] {
    let u = [b[0] - a[0], b[1] - a[1], b[2] - a[2]];
    let v = [c[0] - a[0], c[1] - a[1], c[2] - a[2]];
    let n = [u[1] * v[2] - u[2] * v[1], u[2] * v[0] - u[0] * v[2], u[0] * v[1] - u[1] * v[0]];
    let len = (n[0] * n[0] + n[1] * n[1] + n[2] * n[2]).sqrt();
    if len > 0.0 && len.is_finite() {
        n.map(|c| c / len)
    } else {
        [0.0; 3]
    }
}

fn stl_binary(w: &mut dyn Write, mesh: &Mesh, note: &str) -> io::Result<()> {
    // Must not start with "solid", or naive readers take it for ASCII.
    let mut header = [b' '; 80];
    let text = format!("binary STL from lumen{note}\n\0");
    header[..text.len()].copy_from_slice(text.as_bytes());
    w.write_all(&header)?;
    let count = u32::try_from(mesh.triangles.len())
        .map_err(|_| io::Error::new(io::ErrorKind::InvalidInput, "too many triangles for STL"))?;
    w.write_all(&count.to_le_bytes())?;
    let mut buf = Vec::with_capacity(CHUNK * 50);
    for chunk in mesh.triangles.chunks(CHUNK) {
        buf.clear();
        for t in chunk {
            let p = corners(mesh, t);
            for c in normal(p).iter().chain(p.iter().flatten()) {
                buf.extend_from_slice(&c.to_le_bytes());
            }
            buf.extend_from_slice(&[0, 0]);
        }
        w.write_all(&buf)?;
    }
    Ok(())
}

fn stl_ascii(w: &mut dyn Write, mesh: &Mesh, note: &str) -> io::Result<()> {
    writeln!(w, "solid lumen{note}")?;
    for t in &mesh.triangles {
        let p = corners(mesh, t);
        let [i, j, k] = normal(p);
        writeln!(w, "  facet normal {i} {j} {k}\n    outer loop")?;
        for [x, y, z] in p {
            writeln!(w, "      vertex {x} {y} {z}")?;
        }
        writeln!(w, "    endloop\n  endfacet")?;
    }
    writeln!(w, "endsolid lumen")
}

fn obj(w: &mut dyn Write, mesh: &Mesh, note: &str) -> io::Result<()> {
    writeln!(w, "# written by lumen{note}")?;
    for [x, y, z] in &mesh.positions {
        writeln!(w, "v {x} {y} {z}")?;
    }
    for [a, b, c] in &mesh.triangles {
        writeln!(w, "f {} {} {}", a + 1, b + 1, c + 1)?;
    }
    Ok(())
}
