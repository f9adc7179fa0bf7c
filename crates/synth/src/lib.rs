//! Parametric tubular test meshes with known centerlines, and accuracy metrics.
//!
//! Every single-tube generator returns a [`Tube`]: a triangle mesh ([`lumen_mesh::Mesh`]) that
//! is one connected, consistently oriented (outward) 2-manifold, open with exactly two boundary
//! loops lying in the end planes (or closed by caps), and its [`Truth`], the dense centerline
//! polyline it was built around, with radius and arc length per point.
//! The branching generators return a [`TreeTube`]: the mesh of the union of the branch tubes
//! (one boundary loop per open end), a [`Truth`] per branch, each branch's parent and the
//! junctions; its [`BranchLocator`] gives a point's distance to the nearest branch centerline
//! in that branch's radii and whether it is near a junction.
//!
//! - [`structured_helix`]: rings of vertices joined by near-equilateral triangles.
//! - [`irregular_helix`]: the same helix meshed like a CT segmentation (marching tetrahedra on a
//!   randomly rotated voxel grid), then cut exactly at the end planes; [`capped_helix`] closes
//!   one or both ends with hemispherical caps.
//! - [`colon`]: a seeded, smooth, self-avoiding random centerline hundreds of millimetres long
//!   with haustral folds (a periodic radius), meshed the same CT-like way; [`closed_colon`]
//!   is the capped, watertight version.
//! - [`y_bifurcation`]: a parent tube (optionally bent) splitting at a junction into two
//!   children at a given angle and radius ratio, the union meshed the same CT-like way; open
//!   (an inlet and two outlets cut by planes) or closed.
//! - [`binary_tree`]: three levels (root, 2 children, 4 grandchildren), each level's
//!   bifurcation plane turned 90 degrees; open (an inlet and four outlets) or closed.
//! - [`hairpin`]: a tube folded back on itself, a thin tunnel joining its legs (one handle, as
//!   where two loops of a bowel touch in a segmentation); open or closed, one [`Truth`]
//!   round the fold.
//!
//! [`HelixParams`], [`ColonParams`], [`YParams`], [`TreeParams`] and [`HairpinParams`] set the shape and the
//! requested triangle count, met within a few percent.
//! Generation is deterministic for given parameters (the seed included), on every platform.
//!
//! The metrics compare an extracted centerline with the truth: [`centerline_error`] (error in
//! tube radii over all points and the core, and coverage), [`circle_fit_xy`] and [`pitch_fit`]
//! (the helix radius and rise the centerline implies, with 95% confidence intervals).
//! Bad parameters give a [`SynthError`].
//!
//! ```
//! use lumen_synth::{centerline_error, irregular_helix, y_bifurcation, HelixParams, YParams};
//!
//! let params = HelixParams { triangles: 20_000, seed: 7, ..HelixParams::default() };
//! let tube = irregular_helix(&params)?;
//! let n = tube.mesh.face_count() as f64;
//! assert!((n / 20_000.0 - 1.0).abs() < 0.15);
//!
//! // The truth itself scores perfectly.
//! let errors = centerline_error(&tube.truth.points, &tube.truth, 2.0 * params.radius);
//! assert!(errors.all.max < 1e-9 && errors.coverage > 0.999);
//!
//! // A Y: the children's centerlines start at the junction, the parent's ends there.
//! let y = y_bifurcation(&YParams { triangles: 20_000, ..YParams::default() })?;
//! assert_eq!(y.branches[1].points[0], y.junctions[0]);
//! let at = y.locator().locate([0.0, 4.0, 20.0], 1.5);
//! assert!(at.branch == 0 && (at.distance - 0.8).abs() < 1e-9 && at.junction.is_none());
//! # Ok::<(), lumen_synth::SynthError>(())
//! ```
#![deny(missing_docs)]

mod bifurcation;
mod binary_tree;
mod branch;
mod branching;
mod clip;
mod colon;
mod compact;
mod error;
mod field;
mod hairpin;
mod helix;
mod implicit;
mod irregular;
mod isosurface;
mod metrics;
mod rng;
mod spline;
mod tree_tube;
mod truth;
mod tube;
mod union;
mod voxelize;

pub use bifurcation::{y_bifurcation, YParams};
pub use binary_tree::{binary_tree, TreeParams};
pub use colon::{closed_colon, colon, ColonParams};
pub use error::SynthError;
pub use hairpin::{hairpin, HairpinParams};
pub use helix::{capped_helix, irregular_helix, structured_helix, Caps, HelixParams};
pub use metrics::{
    centerline_error, circle_fit_xy, pitch_fit, CircleFit, ErrorStats, Errors, PitchFit,
};
pub use tree_tube::{BranchLocator, BranchPoint, TreeTube};
pub use truth::Truth;
pub use tube::Tube;
pub use voxelize::{ct_colon, voxelize, LabelVolume, VoxelGrid};
