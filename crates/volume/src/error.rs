//! The one error type of lumen-volume: reading, writing and meshing volumes, each variant
//! saying what and where (the file, the header line or field, the byte offset, the voxel).

use std::path::PathBuf;

use thiserror::Error;

/// What went wrong with a volume, and where.
///
/// Bad input is always one of these, never a panic. Header lines count from 1, byte offsets
/// from the start of the file (or of the inflated data, where that is said), voxel indices
/// from 0.
#[derive(Debug, Error)]
#[non_exhaustive]
pub enum VolumeError {
    /// The operating system refused to open, read or write a file.
    #[error("cannot read or write {}", path.display())]
    Io {
        /// The file concerned.
        path: PathBuf,
        /// The underlying error.
        #[source]
        source: std::io::Error,
    },
    /// Writing failed (lumen-io's atomic writer).
    #[error(transparent)]
    Write(#[from] lumen_io::IoError),
    /// Nothing to mesh: no voxel is selected. `present` lists what the volume holds (labels
    /// with their voxel counts, or segment names, or the value range).
    #[error("{selection}: no voxel selected; the volume holds {present}")]
    EmptySelection {
        /// The selection, as the user gave it (`label 3`, `non-zero`, `iso 0.5`).
        selection: String,
        /// What there is instead.
        present: String,
    },
    /// A label name that is neither a segment of the file nor a known class name.
    #[error("label `{name}`: not a segment of this file ({segments}) nor a TotalSegmentator class")]
    UnknownLabel {
        /// The name asked for.
        name: String,
        /// The file's segment names, or `none`.
        segments: String,
    },
    /// A selection that does not fit the data (`--iso` on labels, a fractional label, ...).
    #[error("{0}")]
    BadSelection(String),
    /// The surface would need more vertices than u32 indices address.
    #[error("the surface needs {vertices} vertices, more than a mesh can index")]
    TooManyVertices {
        /// Vertices it would need.
        vertices: u64,
    },
    /// The surface is not a valid mesh (a bug in meshing, reported rather than panicking).
    #[error(transparent)]
    Mesh(#[from] lumen_mesh::MeshError),
}
