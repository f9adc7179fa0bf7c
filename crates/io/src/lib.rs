//! Reading triangle meshes and writing centerlines for lumen.
//!
//! [`read_mesh`] loads PLY (ASCII and binary of either byte order), STL (binary and ASCII),
//! OBJ, legacy VTK (`.vtk`, ASCII and binary) and VTK XML PolyData (`.vtp`: ASCII, base64,
//! appended, zlib-compressed) into a [`lumen_mesh::Mesh`], choosing the format by
//! extension. Files of 64 KiB and more are memory-mapped ([`FileBytes`]), and the binary
//! PLY layout nearly every tool writes (`float x y z`, `list uchar int vertex_indices`) is
//! decoded in bulk. STL's per-triangle corners are welded into shared vertices by exact
//! position. Every problem with the input is an [`IoError`] naming the line, byte offset or
//! element index where it was found; bad input never panics, and no header count is trusted
//! for an allocation before it is checked against the bytes that remain.
//!
//! [`read_polydata`] reads a VTK file whole into a [`PolyData`]: points, vertex, line,
//! polygon and strip cells as flat groups, and named point arrays, as VMTK's and Gmsh's
//! centerlines (`.vtp`, `.vtk`) carry their radii.
//!
//! On the way out, [`write_mesh`] and [`write_centerline`] write atomically (temporary file,
//! then rename) in the format the extension names: PLY, STL or OBJ for meshes; CSV, PLY or
//! JSON, SWC or OBJ for a [`lumen_centerline::Centerline`] or a
//! [`lumen_centerline::CenterlineTree`]. The `_to` variants write to any
//! [`std::io::Write`].
//!
//! ```
//! use lumen_io::{read_mesh_bytes, write_mesh_to, Format, MeshEncoding};
//! use lumen_mesh::Mesh;
//!
//! let square = Mesh::new(
//!     vec![[0.0, 0.0, 0.0], [1.0, 0.0, 0.0], [1.0, 1.0, 0.0], [0.0, 1.0, 0.0]],
//!     vec![[0, 1, 2], [0, 2, 3]],
//! )?;
//! let mut bytes = Vec::new();
//! write_mesh_to(&mut bytes, MeshEncoding::PlyBinaryLittleEndian, &square)?;
//! assert_eq!(read_mesh_bytes(&bytes, Format::Ply)?, square);
//!
//! let quad = b"v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nf 1 2 3 4\n";
//! assert_eq!(read_mesh_bytes(quad, Format::Obj)?, square);
//! # Ok::<(), Box<dyn std::error::Error>>(())
//! ```
#![deny(missing_docs)]

mod atomic;
mod buffers;
mod decimal;
mod error;
mod frame;
mod mmap;
mod obj;
mod ply;
mod read;
mod stl;
mod text;
mod vtk;
mod weld;
mod write_centerline;
mod write_mesh;

pub use atomic::write_atomic;
pub use error::{IoError, GZIP_RATIO};
pub use frame::declared_frame;
pub use mmap::FileBytes;
pub use read::{read_mesh, read_mesh_bytes, Format};
pub use vtk::polydata::{DataArray, PolyData};
pub use vtk::{read_polydata, read_polydata_bytes};
pub use write_centerline::{
    summary, write_centerline, write_centerline_to, write_tree, write_tree_to, CenterlineFormat,
    InputCounts,
};
pub use write_mesh::{write_mesh, write_mesh_in_frame, write_mesh_to, MeshEncoding};
