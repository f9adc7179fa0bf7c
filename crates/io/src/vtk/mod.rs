//! VTK: legacy `.vtk` and XML PolyData `.vtp`, both read into a [`PolyData`].
//!
//! - [`polydata`]: what is read (points, cells, point arrays) and its triangles.
//! - [`scalar`]: the number types of both formats.
//! - [`legacy`]: the legacy format, ASCII and binary.
//! - [`xml`]: the XML format, every encoding VTK writes.

mod legacy;
pub(crate) mod polydata;
mod scalar;
mod xml;

use std::path::Path;

use lumen_mesh::Mesh;

use crate::read::{bytes_of, Format};
use crate::IoError;
use polydata::PolyData;

/// How much of a file the caller needs.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) enum Want {
    /// Points, polygons and strips: a surface. Lines, vertices and point data are stepped
    /// over, unchecked.
    Surface,
    /// Everything [`PolyData`] holds.
    Everything,
}

/// Reads a VTK file (`.vtk` or `.vtp`, optionally `.gz`) with its lines and point arrays, as
/// for reference centerlines. Other mesh formats read as their triangles.
pub fn read_polydata(path: &Path) -> Result<PolyData, IoError> {
    let format =
        Format::from_path(path).ok_or_else(|| IoError::UnknownFormat { path: path.into() })?;
    read_polydata_bytes(&bytes_of(path)?, format)
}

/// Reads [`PolyData`] from the bytes of a file in `format`. PLY, STL and OBJ give their
/// vertices as points and their triangles as polygons.
pub fn read_polydata_bytes(bytes: &[u8], format: Format) -> Result<PolyData, IoError> {
    match format {
        Format::Vtk => legacy::read(bytes, Want::Everything),
        Format::Vtp => xml::read(bytes, Want::Everything),
        other => Ok(PolyData::from(crate::read_mesh_bytes(bytes, other)?)),
    }
}

/// The triangle mesh of a legacy VTK file.
pub(crate) fn read_vtk_mesh(bytes: &[u8]) -> Result<Mesh, IoError> {
    legacy::read(bytes, Want::Surface)?.to_mesh()
}

/// The triangle mesh of a VTP file.
pub(crate) fn read_vtp_mesh(bytes: &[u8]) -> Result<Mesh, IoError> {
    xml::read(bytes, Want::Surface)?.to_mesh()
}
