//! The pipeline's error: the error of the stage that failed, or an option out of range.

use std::path::PathBuf;

use lumen_centerline::CenterlineError;
use lumen_io::IoError;
use lumen_mesh::MeshError;
use lumen_volume::VolumeError;

/// Everything here is about the input or the options: the stages' own errors pass through
/// unchanged, so their messages (the line, byte, face or voxel at fault) reach the user.
/// Wrapping variants say where and keep the cause as their `source`; show the whole chain
/// (anyhow's `{:#}`, or [`crate::message`]).
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum PipelineError {
    /// Reading or writing a file failed.
    #[error(transparent)]
    Io(#[from] IoError),
    /// The mesh is invalid (an index out of range, a non-finite coordinate, too large).
    #[error(transparent)]
    Mesh(#[from] MeshError),
    /// The extraction failed on this surface.
    #[error(transparent)]
    Centerline(#[from] CenterlineError),
    /// Reading or meshing a volume failed.
    #[error(transparent)]
    Volume(#[from] VolumeError),
    /// Repairing the mesh failed.
    #[error("repairing")]
    Repair(#[source] MeshError),
    /// One piece of a mesh in several failed.
    #[error("piece {piece} of {count} ({triangles} triangles)")]
    Piece {
        /// 1-based, largest first.
        piece: usize,
        /// Pieces in the mesh, tiny ones included.
        count: usize,
        triangles: usize,
        #[source]
        source: CenterlineError,
    },
    /// An option out of its range.
    #[error("{option} {value}: {message}")]
    Option { option: &'static str, value: String, message: &'static str },
    /// Volume options given for a mesh file.
    #[error("--label, --iso, --frame and --smooth are for volumes (.nii, .nii.gz, .nrrd, .nhdr, .mha, .mhd)")]
    VolumeOptionsOnMesh { path: PathBuf },
}
