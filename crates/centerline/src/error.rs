//! The errors of centerline extraction.

use lumen_mesh::MeshError;
use thiserror::Error;

/// Why a centerline could not be extracted.
#[derive(Debug, Error, Clone, PartialEq)]
#[non_exhaustive]
pub enum CenterlineError {
    /// The mesh's buffers are invalid.
    #[error(transparent)]
    Mesh(#[from] MeshError),
    /// The mesh has no triangles.
    #[error("the mesh has no triangles")]
    EmptyMesh,
    /// The method needs one connected tubular surface whose ends are at least two edges
    /// apart.
    #[error(
        "method `{method}` needs one connected tubular surface; found {components} \
         component(s) and {boundary_loops} boundary loop(s)"
    )]
    UnsupportedTopology {
        /// The method asked for.
        method: &'static str,
        /// Boundary loops found.
        boundary_loops: usize,
        /// Connected components found.
        components: usize,
    },
    /// The surface branches, and a single centerline was asked for.
    #[error("the surface branches into {branches} branches: extract its tree instead")]
    Branching {
        /// Branches found.
        branches: usize,
    },
    /// A parameter is out of its range.
    #[error("invalid {name} = {value}: {reason}")]
    InvalidParameter {
        /// The parameter.
        name: &'static str,
        /// Its value.
        value: f64,
        /// What it must be.
        reason: &'static str,
    },
}
