//! The CT-like tube pipeline shared by every irregular generator: choose the grid spacing for
//! the requested triangle count, extract the iso-surface, cut the ends, keep one component.

use lumen_mesh::Mesh;

use crate::clip::{clip, EndPlane};
use crate::compact::into_mesh;
use crate::field::{CurveField, TubeCurve};
use crate::implicit::{Implicit, OneTube};
use crate::isosurface::{extract, Band, Grid};
use crate::SynthError;

/// Triangles per unit area times h², measured for this extraction (random grid orientation):
/// marching tetrahedra on the Kuhn split emits about this many triangles per h² of surface.
const TRIANGLES_PER_AREA_H2: f64 = 8.85;
/// Re-extract with a corrected spacing when the count misses by more than this fraction.
const COUNT_TOLERANCE: f64 = 0.06;

/// What the pipeline needs to know about a tube besides its curve.
pub(crate) struct TubeSpec {
    /// Surface area of the part between the end planes.
    pub area: f64,
    /// Requested triangle count.
    pub triangles: usize,
    /// Seed of the grid's rotation and offset.
    pub seed: u64,
    /// Radius range and Lipschitz bound of the field.
    pub band: Band,
    /// Number of curve samples seeding closest-point queries (spacing below `r_min / 2`).
    pub samples: usize,
    /// The two end planes.
    pub ends: Vec<EndPlane>,
}

/// What the pipeline needs to know about any field it meshes.
pub(crate) struct MeshSpec<'a> {
    /// Surface area of the part kept (between the end planes).
    pub area: f64,
    /// Requested triangle count.
    pub triangles: usize,
    /// Seed of the grid's rotation and offset.
    pub seed: u64,
    /// The coarsest grid spacing that resolves the surface.
    pub max_spacing: f64,
    /// Why, for the error when the requested triangles need a coarser grid.
    pub too_coarse: &'static str,
    /// The end planes.
    pub ends: &'a [EndPlane],
}

/// The grid spacing and mesh of an irregular tube.
pub(crate) fn irregular_tube<C: TubeCurve>(
    curve: &C,
    spec: &TubeSpec,
) -> Result<(Mesh, f64), SynthError> {
    let tube = OneTube::new(CurveField::new(curve, spec.samples), spec.band);
    let mesh = MeshSpec {
        area: spec.area,
        triangles: spec.triangles,
        seed: spec.seed,
        // Coarser than this, the tube is too few voxels across to be a tube.
        max_spacing: spec.band.r_min / 0.8,
        too_coarse: "too few to resolve the tube (the grid spacing must be at most radius / 0.8)",
        ends: &spec.ends,
    };
    irregular_mesh(&tube, &mesh)
}

/// The grid spacing and mesh of the zero set of `field`, cut at the end planes.
pub(crate) fn irregular_mesh<F: Implicit>(
    field: &F,
    spec: &MeshSpec,
) -> Result<(Mesh, f64), SynthError> {
    let target = spec.triangles as f64;
    let mut h = (TRIANGLES_PER_AREA_H2 * spec.area / target).sqrt();
    let mut attempt = 0;
    loop {
        if h > spec.max_spacing {
            return Err(SynthError::InvalidParameter {
                name: "triangles",
                value: target,
                reason: spec.too_coarse,
            });
        }
        let grid = Grid::random(h, spec.seed);
        let mut surface = extract(field, &grid)?;
        clip(&mut surface, spec.ends, 0.01 * h);
        let got = surface.triangles.len() as f64;
        attempt += 1;
        if attempt >= 3 || (got / target - 1.0).abs() <= COUNT_TOLERANCE || got == 0.0 {
            return Ok((into_mesh(surface), h));
        }
        h *= (got / target).sqrt();
    }
}
