//! Parametric tubular test meshes with known centerlines, and accuracy metrics.
//!
//! Every generator returns a [`Tube`]: an open triangle mesh ([`lumen_mesh::Mesh`]) that is one
//! connected, consistently oriented (outward) 2-manifold with exactly two boundary loops lying
//! in the end planes, and its [`Truth`], the dense centerline polyline it was built around,
//! with radius and arc length per point.
//!
//! - [`structured_helix`]: rings of vertices joined by near-equilateral triangles.
//! - [`irregular_helix`]: the same helix meshed like a CT segmentation (marching tetrahedra on a
//!   randomly rotated voxel grid), then cut exactly at the end planes.
//! - [`colon`]: a seeded, smooth, self-avoiding random centerline hundreds of millimetres long
//!   with haustral folds (a periodic radius), meshed the same CT-like way.
//!
//! [`HelixParams`] and [`ColonParams`] set the shape and the requested triangle count, met
//! within a few percent.
//! Generation is deterministic for given parameters (the seed included), on every platform.
//!
//! The metrics compare an extracted centerline with the truth: [`centerline_error`] (error in
//! tube radii over all points and the core, and coverage), [`circle_fit_xy`] and [`pitch_fit`]
//! (the helix radius and rise the centerline implies, with 95% confidence intervals).
//! Bad parameters give a [`SynthError`].
//!
//! ```
//! use lumen_synth::{centerline_error, irregular_helix, HelixParams};
//!
//! let params = HelixParams { triangles: 20_000, seed: 7, ..HelixParams::default() };
//! let tube = irregular_helix(&params)?;
//! let n = tube.mesh.face_count() as f64;
//! assert!((n / 20_000.0 - 1.0).abs() < 0.15);
//!
//! // The truth itself scores perfectly.
//! let errors = centerline_error(&tube.truth.points, &tube.truth, 2.0 * params.radius);
//! assert!(errors.all.max < 1e-9 && errors.coverage > 0.999);
//! # Ok::<(), lumen_synth::SynthError>(())
//! ```
#![deny(missing_docs)]

mod clip;
mod colon;
mod compact;
mod error;
mod field;
mod helix;
mod irregular;
mod isosurface;
mod marching_tets;
mod metrics;
mod rng;
mod spline;
mod truth;
mod tube;

pub use colon::{closed_colon, colon, ColonParams};
pub use error::SynthError;
pub use helix::{capped_helix, irregular_helix, structured_helix, Caps, HelixParams};
pub use metrics::{
    centerline_error, circle_fit_xy, pitch_fit, CircleFit, ErrorStats, Errors, PitchFit,
};
pub use truth::Truth;
pub use tube::Tube;
