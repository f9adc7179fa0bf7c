//! A Y-shaped bifurcation: a parent tube splitting into two children at a junction.

use glam::DVec3;

use crate::branch::BranchAxis;
use crate::branching::{check_common, check_length, mesh_tree, TreePlan};
use crate::error::check;
use crate::{SynthError, TreeTube};

/// A parent tube along `+z` from the origin (optionally bent towards `+x`) that splits at its
/// end, the junction, into two straight children in the plane of the bend, `angle` apart.
#[derive(Clone, Debug, PartialEq)]
pub struct YParams {
    /// Parent tube radius.
    pub radius: f64,
    /// Parent centerline length, inlet to junction.
    pub length: f64,
    /// How far the parent turns over its length (a circular arc), degrees; 0 for straight.
    pub bend: f64,
    /// Full angle between the two children's axes, degrees, in (10, 170); they leave the
    /// parent's end tangent at `±angle / 2`.
    pub angle: f64,
    /// Each child's radius over the parent's, in (0.3, 1]; the first child leans to `+x`.
    pub ratios: [f64; 2],
    /// Centerline length of each child, junction to outlet.
    pub child_length: f64,
    /// Requested triangle count (met within a few percent).
    pub triangles: usize,
    /// Seed of the voxel grid's random rotation and offset.
    pub seed: u64,
    /// Close the inlet and both outlets with hemispherical caps: a watertight surface.
    pub closed: bool,
}

impl Default for YParams {
    fn default() -> Self {
        Self {
            radius: 5.0,
            length: 40.0,
            bend: 0.0,
            angle: 70.0,
            ratios: [0.8, 0.8],
            child_length: 32.0,
            triangles: 50_000,
            seed: 0,
            closed: false,
        }
    }
}

impl YParams {
    fn validate(&self) -> Result<(), SynthError> {
        check_common(self.radius, self.angle, ("ratios", &self.ratios), self.triangles)?;
        check_length("length", self.length, self.radius)?;
        let thinnest = self.radius * self.ratios[0].min(self.ratios[1]);
        check_length("child_length", self.child_length, thinnest)?;
        check(
            self.bend.is_finite() && (0.0..=90.0).contains(&self.bend),
            "bend",
            self.bend,
            "must be in [0, 90] degrees",
        )?;
        check(
            self.bend.to_radians() * 2.0 * self.radius <= self.length,
            "bend",
            self.bend,
            "too tight: the parent's radius of curvature must be at least 2 radii",
        )
    }
}

/// A Y-shaped bifurcation meshed like a CT segmentation: the union of three tubes (a parent
/// and two children of radius `ratio · radius` whose axes start exactly at the parent's end,
/// the junction), extracted by marching tetrahedra on a randomly rotated grid as for
/// [`irregular_helix`](crate::irregular_helix).
///
/// The surface is the exact union: a crease where the walls meet, and round the junction the
/// parent's end sphere (of its radius) where the thinner children do not cover it. Open (the
/// default), the inlet and the two outlets are cut exactly by planes normal to their branch,
/// with one boundary loop each (Euler characteristic -1); closed, each ends in a hemisphere
/// (watertight, Euler characteristic 2). Branch 0 is the parent, 1 and 2 the children.
///
/// Children's walls must part before their outlets and stay apart: a too narrow angle for the
/// children's length gives [`SynthError::BranchesTouch`].
pub fn y_bifurcation(params: &YParams) -> Result<TreeTube, SynthError> {
    params.validate()?;
    let curvature = params.bend.to_radians() / params.length;
    let parent =
        BranchAxis::new(DVec3::ZERO, DVec3::Z, DVec3::X, curvature, params.length, params.radius);
    let junction = parent.end();
    let (t, n) = parent.frame(params.length);
    let (sin, cos) = (0.5 * params.angle.to_radians()).sin_cos();
    let binormal = t.cross(n);
    let children = [1.0, -1.0].into_iter().zip(params.ratios).map(|(side, ratio)| {
        BranchAxis::new(
            junction,
            cos * t + side * sin * n,
            binormal,
            0.0,
            params.child_length,
            ratio * params.radius,
        )
    });
    let axes = std::iter::once(parent).chain(children).collect();
    mesh_tree(TreePlan {
        axes,
        parents: vec![None, Some(0), Some(0)],
        bridges: Vec::new(),
        triangles: params.triangles,
        seed: params.seed,
        closed: params.closed,
    })
}
