//! PLY: the header, then the element data in one of three encodings.
//!
//! - [`header`]: parses and checks the text header into a list of elements.
//! - [`binary`]: the general binary decoder, either byte order, any element layout.
//! - [`fast`]: the common little-endian `float x y z` / `uchar int` layout, decoded in bulk.
//! - [`ascii`]: the text encoding.

mod ascii;
mod binary;
mod fast;
mod header;

use lumen_mesh::Mesh;

use crate::buffers::finish_mesh;
use crate::IoError;

use header::Encoding;

/// Reads a PLY file of any of the three encodings from its bytes.
pub(crate) fn read_ply(bytes: &[u8]) -> Result<Mesh, IoError> {
    let header = header::parse(bytes)?;
    let (positions, triangles) = match header.encoding {
        Encoding::Ascii => ascii::read(&header, bytes)?,
        Encoding::BinaryLittleEndian | Encoding::BinaryBigEndian => binary::read(&header, bytes)?,
    };
    finish_mesh(positions, triangles)
}
