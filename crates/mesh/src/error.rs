//! The errors of building a mesh and its topology.

use thiserror::Error;

/// What can be wrong with a mesh's buffers.
#[derive(Debug, Error, Clone, PartialEq)]
#[non_exhaustive]
pub enum MeshError {
    /// A triangle refers to a vertex that does not exist.
    #[error("face {face} refers to vertex {vertex}, but the mesh has {vertex_count} vertices")]
    IndexOutOfRange {
        /// The offending face.
        face: u32,
        /// The vertex index it holds.
        vertex: u32,
        /// How many vertices there are.
        vertex_count: u32,
    },
    /// A vertex coordinate is NaN or infinite.
    #[error("vertex {vertex} has a non-finite coordinate {value}")]
    NonFiniteVertex {
        /// The offending vertex.
        vertex: u32,
        /// The first non-finite coordinate found.
        value: f32,
    },
    /// The faces changed while they were read: another thread wrote the caller's buffer
    /// that [`Mesh::with_borrowed`](crate::Mesh::with_borrowed) reads in place.
    #[error("the faces changed while lumen read them (at vertex {vertex}): another thread wrote the array")]
    ChangedWhileRead {
        /// A vertex whose corners the two reads counted differently.
        vertex: u32,
    },
    /// More vertices or faces than u32 ids can hold.
    #[error("{what} count {count} exceeds the u32 index range")]
    TooLarge {
        /// "vertex" or "face".
        what: &'static str,
        /// The count given.
        count: usize,
    },
}
