//! What can be wrong with the inputs of a picture.

use std::path::PathBuf;

/// A mesh, centerline file or option that cannot be drawn.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum RenderError {
    /// The mesh has no triangles to draw.
    #[error("the mesh has no triangles")]
    EmptyMesh,
    /// A vertex of the mesh is not a finite point.
    #[error("vertex {vertex} of the mesh is not finite")]
    NonFiniteVertex {
        /// Index of the vertex.
        vertex: usize,
    },
    /// A row of a centerline file could not be read.
    #[error("{}: line {line}: {message}", path.display())]
    CenterlineLine {
        /// The centerline file.
        path: PathBuf,
        /// The line, counted from 1.
        line: usize,
        /// What is wrong with it.
        message: String,
    },
    /// A centerline file could not be read, not at one line.
    #[error("{}: {message}", path.display())]
    Centerline {
        /// The centerline file.
        path: PathBuf,
        /// What is wrong with it.
        message: String,
    },
    /// The centerline's extension names no format we read.
    #[error("{}: unknown centerline format (known: .csv, .json, .ply, .vtp, .vtk)", path.display())]
    UnknownCenterlineFormat {
        /// The centerline file.
        path: PathBuf,
    },
    /// The output's extension names no image format we write.
    #[error("{}: unknown image format (known: .png, .svg, .html)", path.display())]
    UnknownImageFormat {
        /// The output path.
        path: PathBuf,
    },
    /// A file could not be read or written.
    #[error(transparent)]
    Io(#[from] lumen_io::IoError),
    /// The requested image width is out of range.
    #[error("--size {width}: give a width from {min} to {max} pixels")]
    Width {
        /// The width asked for.
        width: usize,
        /// The smallest width drawn.
        min: usize,
        /// The largest width drawn.
        max: usize,
    },
}
