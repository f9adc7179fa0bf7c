//! What every format's reader hands back, and the one check that turns it into a mesh.

use lumen_mesh::{Mesh, MeshError};

use crate::IoError;

/// What a reader decodes: positions and triangles, not yet checked as a mesh.
pub(crate) type Buffers = (Vec<[f32; 3]>, Vec<[u32; 3]>);

/// Builds the mesh, reporting a non-finite coordinate as the reader's error for that vertex.
/// Readers check indices as they decode, where they can still name the face in the file's
/// own numbering; `Mesh::new` checks both again in one pass each.
pub(crate) fn finish_mesh(
    positions: Vec<[f32; 3]>,
    triangles: Vec<[u32; 3]>,
) -> Result<Mesh, IoError> {
    Mesh::new(positions, triangles).map_err(|e| match e {
        MeshError::NonFiniteVertex { vertex, value } => {
            IoError::NonFinite { element: "vertex", index: u64::from(vertex), value }
        }
        e => IoError::Mesh(e),
    })
}
