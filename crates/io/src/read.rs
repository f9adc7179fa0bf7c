//! Choosing a reader by format and finishing what it decodes into a checked mesh.

use std::path::Path;

use lumen_mesh::Mesh;

use crate::error::GZIP_RATIO;
use crate::{mmap::FileBytes, IoError};

/// A mesh file format.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
#[non_exhaustive]
pub enum Format {
    /// Stanford PLY: ASCII or binary of either byte order.
    Ply,
    /// STL: binary or ASCII, told apart by content.
    Stl,
    /// Wavefront OBJ.
    Obj,
    /// Legacy VTK: `POLYDATA` or `UNSTRUCTURED_GRID`, ASCII or binary.
    Vtk,
    /// VTK XML PolyData, any encoding VTK writes.
    Vtp,
}

impl Format {
    /// The format named by a path's extension (`.ply`, `.stl`, `.obj`, `.vtk`, `.vtp`, any
    /// case), also under a `.gz`.
    pub fn from_path(path: &Path) -> Option<Self> {
        let path = if gzipped(path) { Path::new(path.file_stem()?) } else { path };
        let ext = path.extension()?.to_str()?;
        let formats = [
            ("ply", Self::Ply),
            ("stl", Self::Stl),
            ("obj", Self::Obj),
            ("vtk", Self::Vtk),
            ("vtp", Self::Vtp),
        ];
        formats
            .into_iter()
            .find(|(name, _)| ext.eq_ignore_ascii_case(name))
            .map(|(_, format)| format)
    }
}

/// Reads a mesh file, choosing the format by extension. Large files are memory-mapped;
/// `.gz` files are inflated first, to at most [`GZIP_RATIO`] times their size.
pub fn read_mesh(path: &Path) -> Result<Mesh, IoError> {
    let format =
        Format::from_path(path).ok_or_else(|| IoError::UnknownFormat { path: path.into() })?;
    read_mesh_bytes(&bytes_of(path)?, format)
}

/// A file's bytes: mapped or read, or inflated if it is `.gz`.
pub(crate) fn bytes_of(path: &Path) -> Result<Bytes, IoError> {
    let bytes = FileBytes::open(path)?;
    if gzipped(path) {
        return Ok(Bytes::Inflated(inflate(&bytes, path)?));
    }
    Ok(Bytes::File(bytes))
}

/// What [`bytes_of`] gives.
pub(crate) enum Bytes {
    File(FileBytes),
    Inflated(Vec<u8>),
}

impl std::ops::Deref for Bytes {
    type Target = [u8];

    fn deref(&self) -> &[u8] {
        match self {
            Self::File(f) => f,
            Self::Inflated(v) => v,
        }
    }
}

fn gzipped(path: &Path) -> bool {
    path.extension().and_then(|e| e.to_str()).is_some_and(|e| e.eq_ignore_ascii_case("gz"))
}

/// The inflated bytes of a gzip file (every member of a multi-member one), refused past
/// [`GZIP_RATIO`] times the compressed size.
fn inflate(compressed: &[u8], path: &Path) -> Result<Vec<u8>, IoError> {
    use std::io::Read;
    let limit = GZIP_RATIO * compressed.len() as u64;
    let mut out = Vec::new();
    flate2::read::MultiGzDecoder::new(compressed)
        .take(limit + 1)
        .read_to_end(&mut out)
        .map_err(|source| IoError::Io { path: path.into(), source })?;
    if out.len() as u64 > limit {
        return Err(IoError::Inflated { path: path.into(), limit });
    }
    Ok(out)
}

/// Reads a mesh from the bytes of a file in `format`.
pub fn read_mesh_bytes(bytes: &[u8], format: Format) -> Result<Mesh, IoError> {
    match format {
        Format::Ply => crate::ply::read_ply(bytes),
        Format::Stl => crate::stl::read_stl(bytes),
        Format::Obj => crate::obj::read_obj(bytes),
        Format::Vtk => crate::vtk::read_vtk_mesh(bytes),
        Format::Vtp => crate::vtk::read_vtp_mesh(bytes),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn format_from_extension() {
        assert_eq!(Format::from_path(Path::new("a/b.PLY")), Some(Format::Ply));
        assert_eq!(Format::from_path(Path::new("b.Stl")), Some(Format::Stl));
        assert_eq!(Format::from_path(Path::new("b.obj")), Some(Format::Obj));
        assert_eq!(Format::from_path(Path::new("b.off")), None);
        assert_eq!(Format::from_path(Path::new("b.VTK")), Some(Format::Vtk));
        assert_eq!(Format::from_path(Path::new("b.vtp.gz")), Some(Format::Vtp));
        assert_eq!(Format::from_path(Path::new("c.ply.GZ")), Some(Format::Ply));
        assert_eq!(Format::from_path(Path::new("c.gz")), None);
        assert_eq!(Format::from_path(Path::new("ply")), None);
        assert!(matches!(read_mesh(Path::new("x.off")), Err(IoError::UnknownFormat { .. })));
    }
}
