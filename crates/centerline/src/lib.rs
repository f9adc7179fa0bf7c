//! Centerline extraction from tubular triangle meshes.
//!
//! The method is 3D-MCE (Yahya-Zoubir, Hamami, Saadaoui and Ouared, *Information Technology
//! and Control* 45(2), 2016): parameter-free, on the mesh alone.
//!
//! 1. [`external_vertices`]: the vertices of edges that bound one triangle, by boundary loop.
//! 2. [`end_sections`]: those split in two by single-linkage hierarchical clustering, the
//!    inlet (moving section) and the outlet (reference section).
//!    A closed or blind-ended tube (no or one boundary loop) gets its ends from [`far_ends`]
//!    instead: the far ends of the vertex graph.
//! 3. [`sections`]: the moving section advanced as a breadth-first front until the mesh is
//!    used up, into [`Sections`].
//! 4. [`centroid_centerline`]: the sections' centroids, in order, form the [`Centerline`].
//!
//! [`extract`] runs all four with [`Options`].
//!
//! ```
//! use lumen_centerline::{extract, Options};
//! use lumen_mesh::Mesh;
//!
//! // An open cylinder along z: 5 rings of 16 vertices, radius 1, joined by quads.
//! let (rings, m) = (5u32, 16u32);
//! let positions = (0..rings * m)
//!     .map(|i| {
//!         let t = (i % m) as f32 / m as f32 * std::f32::consts::TAU;
//!         [t.cos(), t.sin(), (i / m) as f32]
//!     })
//!     .collect();
//! let mut triangles = Vec::new();
//! for r in 0..rings - 1 {
//!     for j in 0..m {
//!         let (a, b) = (r * m + j, r * m + (j + 1) % m);
//!         triangles.push([a, b, b + m]);
//!         triangles.push([a, b + m, a + m]);
//!     }
//! }
//! let centerline = extract(&Mesh::new(positions, triangles)?, &Options::default())?;
//! assert_eq!(centerline.len(), 5);
//! assert!(centerline.points.iter().all(|p| p[0].hypot(p[1]) < 1e-6));
//! assert!((centerline.length() - 4.0).abs() < 1e-6);
//! # Ok::<(), Box<dyn std::error::Error>>(())
//! ```
//!
//! A branching surface gives a tree ([`extract_tree`]): branches joined at junctions.
//!
//! ```
//! use lumen_centerline::{extract_tree, Options};
//! use lumen_synth::{y_bifurcation, YParams};
//!
//! let tube = y_bifurcation(&YParams { triangles: 20_000, ..YParams::default() })?;
//! let tree = extract_tree(&tube.mesh, &Options::default())?;
//! assert_eq!((tree.len(), tree.junctions.len()), (3, 1));
//! assert_eq!(tree.parents, [None, Some(0), Some(0)]);
//! // The junction is where the true branches meet, to a fraction of the radius (5).
//! let (ours, truth) = (tree.junctions[0].point, tube.junctions[0]);
//! let d = (0..3).map(|k| (ours[k] - truth[k]).powi(2)).sum::<f64>().sqrt();
//! assert!(d < 0.5 * 5.0, "{d}");
//! # Ok::<(), Box<dyn std::error::Error>>(())
//! ```
#![deny(missing_docs)]

mod centerline;
mod centroids;
mod chords;
mod clustering;
mod cycles;
mod error;
mod external;
mod extract;
mod far_ends;
mod front_tree;
mod geometry;
mod holes;
mod inscribed;
mod junction;
mod pieces;
mod planar;
mod plane_cut;
mod raw_line;
mod reroute;
mod revisits;
mod sections;
mod smooth;
mod tree;
mod wall;

pub use centerline::{Centerline, Method};
pub use centroids::centroid_centerline;
pub use clustering::{end_sections, EndSections};
pub use error::CenterlineError;
pub use external::external_vertices;
pub use extract::{
    extract, extract_tree, extract_tree_with_topology, extract_with_topology, Inlet, Options,
};
pub use far_ends::far_ends;
pub use geometry::{BranchGeometry, PointGeometry};
pub use pieces::{chained, merge_pieces};
pub use planar::planar_centerline;
pub use plane_cut::{cross_section, CrossSection, Plane};
pub use sections::{sections, Sections};
pub use tree::{CenterlineTree, Junction};
