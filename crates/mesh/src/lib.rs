//! Flat triangle-mesh buffers and their topology, built in parallel.
//!
//! lumen keeps a mesh as two flat buffers ([`Mesh`]: positions and triangles; owned, or for
//! one call the caller's own memory, [`Mesh::with_borrowed`]) and derives
//! everything else once, in parallel, into a [`Topology`]: half-edges with twins, external
//! (boundary) edges chained into boundary loops, and vertex adjacency; [`Components`] labels
//! the connected components where they are needed.
//! One-to-many relations are [`Csr`] groups (offsets plus values); ids are typed
//! ([`VertexId`], [`FaceId`], [`HalfEdgeId`]) with `u32::MAX` as the "none" sentinel.
//!
//! [`Diagnosis`] lists what is wrong with a mesh (for `lumen check`) and [`repair`] fixes what
//! is safe to fix (for `lumen extract --repair`).
//!
//! This crate does no I/O; `lumen-io` fills a [`Mesh`] from files. [`HugePages`] is the
//! allocator lumen's programs install: the system's, with big buffers on huge pages.
//!
//! ```
//! use lumen_mesh::{Components, Mesh, Topology};
//!
//! // A square of two triangles: one boundary loop of four vertices.
//! let mesh = Mesh::new(
//!     vec![[0.0, 0.0, 0.0], [1.0, 0.0, 0.0], [1.0, 1.0, 0.0], [0.0, 1.0, 0.0]],
//!     vec![[0, 1, 2], [0, 2, 3]],
//! )?;
//! let topo = Topology::build(&mesh)?;
//! assert_eq!(topo.boundary_loops().len(), 1);
//! assert_eq!(topo.boundary_loops().group(0).len(), 4);
//! assert_eq!(Components::build(&mesh).count(), 1);
//! assert_eq!(topo.edge_count(), 5);
//! # Ok::<(), lumen_mesh::MeshError>(())
//! ```
#![deny(missing_docs)]

mod buffer;
mod components;
mod csr;
mod diagnosis;
mod error;
mod huge_pages;
mod ids;
pub mod marching_tets;
mod mesh;
mod repair;
mod topology;

pub use buffer::Buffer;
pub use components::Components;
pub use csr::Csr;
pub use diagnosis::{ComponentSummary, Diagnosis};
pub use error::MeshError;
pub use huge_pages::HugePages;
pub use ids::{FaceId, HalfEdgeId, VertexId};
pub use mesh::{first_where, Mesh};
pub use repair::{repair, RepairOptions, RepairReport};
pub use topology::Topology;
